"""The exact ZMP and CoM plan of a walk, and the ZMP equation it realises.

    python examples/plan_gait.py [OUT_PNG]

The planner solves each ZMP segment's pendulum equation in closed form, so the planned
CoM's ZMP, c - cddot / omega_n^2, is the desired ZMP to round-off.
"""

import sys

import matplotlib.pyplot as plt
import numpy as np

import drake_walk as dw


def main(out_png: str = "runs/example_plan.png", steps: int = 6) -> float:
    scenario = dw.load_scenario()  # the paper's Sec. VI values
    footsteps, plan = dw.make_gait_plan(scenario, steps)
    t = np.arange(0.0, plan.duration, 0.005)
    zmp, com, com_acceleration = plan.zmp(t), plan.com(t), plan.com_acceleration(t)
    omega_n_squared = 9.81 / scenario.gait.com_height
    residual = np.abs(zmp - (com[:, :2] - com_acceleration[:, :2] / omega_n_squared)).max()
    print(f"{len(footsteps.steps)} steps over {plan.duration:.1f} s; the plan's ZMP "
          f"equation holds to {residual:.1e} m")
    figure, axes = plt.subplots(2, 1, sharex=True, figsize=(8, 5))
    for axis, name in enumerate("xy"):
        axes[axis].plot(t, zmp[:, axis], label=f"ZMP {name}")
        axes[axis].plot(t, com[:, axis], label=f"CoM {name}")
        axes[axis].set_ylabel(f"{name} [m]")
        axes[axis].legend(loc="upper left")
    axes[1].set_xlabel("t [s]")
    figure.tight_layout()
    figure.savefig(out_png)
    plt.close(figure)
    return residual


if __name__ == "__main__":
    main(*sys.argv[1:2])
