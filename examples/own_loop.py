"""Build the walking diagram, simulate it yourself, and read its loggers.

    python examples/own_loop.py [ROBOT]

`build_walk_diagram` returns the Drake diagram of the paper's Fig. 4 with the handles a
caller needs (plant, loggers, plan, initial posture); `simulate` runs it under the
scenario's simulator settings and returns every logger's samples.
"""

import sys

import numpy as np

import drake_walk as dw


def main(robot: str = "humanoid", steps: int = 2) -> float:
    scenario = dw.load_scenario(robot=robot)
    walk = dw.build_walk_diagram(scenario, steps=steps)
    print("systems:", ", ".join(s.get_name() for s in walk.diagram.GetSystems()))
    run = dw.simulate(walk.diagram, walk.plant, walk.initial_q, walk.duration, scenario,
                      walk.loggers)
    error = run.signals["com_desired"][:, :2] - run.signals["com_estimated"][:, :2]
    rms = float(np.sqrt(np.mean(error ** 2)))
    print(f"{len(run.times)} samples over {run.sim_time_s:.1f} s at "
          f"{run.real_time_factor:.2f}x real time; estimated CoM error RMS "
          f"{1000 * rms:.1f} mm")
    return rms


if __name__ == "__main__":
    main(*sys.argv[1:2])
