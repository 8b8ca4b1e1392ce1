"""A walk steered by commands: forward, then turning left, then stopping.

    python examples/steered_walk.py [ROBOT] [OUT_DIR]

The footsteps are made online from the commands and the CoM plan is replanned exactly
at every step; `drake-walk steer` does the same from Meshcat sliders.
"""

import sys

import drake_walk as dw


def main(robot: str = "humanoid", out_dir: str = "runs/example_steered",
         seconds_each: float = 3.0) -> dict:
    scenario = dw.load_scenario(robot=robot)
    scenario.walk.commands = [
        dw.WalkCommand(time=0.0, forward=0.15),
        dw.WalkCommand(time=seconds_each, forward=0.1, yaw_rate=0.2),
        dw.WalkCommand(time=2 * seconds_each),  # stop
    ]
    metrics = dw.run_walk(scenario, out_dir, replay=False)
    print(f"{robot}: {metrics['steps_completed']} steps from the commands, fell: "
          f"{metrics['fell']}; wrote {out_dir}")
    return metrics


if __name__ == "__main__":
    main(*sys.argv[1:3])
