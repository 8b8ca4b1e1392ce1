"""Plan a walk and replay its desired ZMP and CoM through Drake systems (paper Fig. 3).

    python scripts/plan_gait.py [--steps N] [--out DIR] [--quick]

The plan is closed form (drake_walk.com_plan); FootstepZmpPlanner and ComPlanner are
time-driven LeafSystems over it, so a Simulator with loggers samples it exactly as the
walking controller will see it.
"""

import argparse
from pathlib import Path

from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput

from drake_walk.analysis import plot_top_view, plot_zmp_com_against_time
from drake_walk.planning import make_gait_plan
from drake_walk.gait import footstep_array
from drake_walk.robots import SoleSize
from drake_walk.config.scenario import Scenario
from drake_walk.systems import ComPlanner, FootstepZmpPlanner


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=6, help="number of steps")
    parser.add_argument("--out", default="plan_gait", help="output folder")
    parser.add_argument("--quick", action="store_true", help="a 2-step plan (for tests)")
    args = parser.parse_args()
    steps = 2 if args.quick else args.steps

    # The paper's gait (T = 1 s, t_d = 0.1 s, A = 0.09 m, B = 0.1 m, c_z = 0.687 m),
    # from a standing start to a standing stop.
    scenario = Scenario()
    footsteps, plan = make_gait_plan(scenario, steps)

    # The planners of the paper's Fig. 4, each a source; a logger on each signal.
    builder = DiagramBuilder()
    zmp_planner = builder.AddNamedSystem("zmp_planner", FootstepZmpPlanner(plan))
    com_planner = builder.AddNamedSystem("com_planner", ComPlanner(plan))
    period = 0.01  # [s]
    zmp_log = LogVectorOutput(zmp_planner.GetOutputPort("zmp_desired"), builder, period)
    zmp_log.set_name("zmp_desired_logger")
    com_log = LogVectorOutput(com_planner.GetOutputPort("com_desired"), builder, period)
    com_log.set_name("com_desired_logger")
    diagram = builder.Build()
    diagram.set_name("gait_planning")

    # Nothing here has state: simulating only advances time, and the loggers sample.
    simulator = Simulator(diagram)
    simulator.AdvanceTo(plan.duration)
    context = simulator.get_context()
    zmp = zmp_log.FindLog(context)
    com = com_log.FindLog(context)

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    t = zmp.sample_times()
    plot_zmp_com_against_time(out / "zmp_com.png", t, com.data().T, zmp.data().T,
                              title=f"Desired ZMP and CoM, {steps} steps")
    plot_top_view(out / "top_view.png", footstep_array(footsteps), zmp.data().T,
                  com.data().T,
                  [SoleSize(leg.sole.length, leg.sole.width)
                   for leg in scenario.robot_description().legs],
                  title="Footprints, desired ZMP and CoM")
    print(f"plan_gait: {steps} steps in {plan.duration:.2f} s, CoM ends at x = "
          f"{com.data()[0, -1]:.3f} m; wrote {out}/zmp_com.png and top_view.png")


if __name__ == "__main__":
    main()
