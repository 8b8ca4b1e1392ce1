"""Walk a bundled robot and read its figures.

    python examples/walk.py [ROBOT] [OUT_DIR]

ROBOT is one of `drake-walk robots` (default g1). The run writes what `drake-walk walk`
writes: log.npz, metrics.json, plots, replay.html.
"""

import sys

import drake_walk as dw


def main(robot: str = "g1", out_dir: str = "runs/example_walk", steps: int = 6) -> dict:
    scenario = dw.load_scenario(robot=robot)  # the robot's own gait, the paper's gains
    scenario.walk.steps = steps
    metrics = dw.run_walk(scenario, out_dir, replay=False)
    zmp_x, zmp_y = metrics["zmp_rms_error_m"]
    print(f"{robot}: {metrics['steps_completed']}/{steps} steps, fell: {metrics['fell']}; "
          f"ZMP RMS error {100 * zmp_x:.2f}, {100 * zmp_y:.2f} cm; wrote {out_dir}")
    return metrics


if __name__ == "__main__":
    main(*sys.argv[1:3])
