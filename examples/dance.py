"""The paper's first experiment: the arms dance, the legs keep the CoM where it stands.

    python examples/dance.py [ROBOT] [OUT_DIR]

Run it twice, with and without the compensation, to see what the CoM Jacobian with
embedded motion buys.
"""

import sys

import drake_walk as dw


def main(robot: str = "humanoid", out_dir: str = "runs/example_dance",
         duration: float = 12.0) -> dict:
    scenario = dw.load_scenario(robot=robot)
    scenario.dance.duration = duration
    scenario.dance.ramp_time = min(scenario.dance.ramp_time, duration / 2)
    figures = {}
    for compensate in (True, False):
        folder = f"{out_dir}/{'compensated' if compensate else 'legs_still'}"
        metrics = dw.run_dance(scenario, folder, compensate=compensate, replay=False)
        figures[compensate] = metrics["com_max_horizontal_deviation_m"]
    print(f"{robot}: the CoM moves {1000 * figures[True]:.2f} mm with the legs "
          f"compensating, {1000 * figures[False]:.1f} mm with them held still")
    return figures


if __name__ == "__main__":
    main(*sys.argv[1:3])
