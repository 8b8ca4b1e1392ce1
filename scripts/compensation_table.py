"""The closed-loop walk on each bundled robot with and without the compensations of
the multibody ZMP compensation of the plan (planner.multibody_compensation),
and three for the compliant ground: the sole-sink compensation of the resolver
(robot.sole_sink_compensation), the stance sole's tilt read from the IMU
(robot.sole_tilt_compensation) and the foot force difference control
(controller.foot_force_difference_gain).

    python scripts/compensation_table.py --out DIR [--robots humanoid g1 ...]
                                         [--workers N] [--quick]

Runs the 10-step walk of each robot's gait with the paper's gains in the six
combinations (DIR/<robot>-<combination>/, each a `drake-walk walk` output folder) and
prints the Markdown table of docs/design/compensations.md: ZMP RMS error compared at the same instant
(zmp_rms_error_m) and at the plant step's start (zmp_rms_error_step_aligned_m), CoM RMS
error, steps landed. --quick: the humanoid only, 2 steps (a smoke test).
"""

import argparse
import json
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from drake_walk.runs.walk import run_walk
from drake_walk.robots import bundled_robots
from drake_walk.config.scenario import default_scenario

# name -> (multibody_compensation, sole_sink_compensation, sole_tilt_compensation,
#          foot force difference control)
COMBINATIONS = {
    "neither": (False, False, False, False),
    "multibody": (True, False, False, False),
    "sole sink": (False, True, False, False),
    "multibody + sole sink": (True, True, False, False),
    "ground (sink, tilt, force)": (False, True, True, True),
    "all": (True, True, True, True),
}
FOOT_FORCE_DIFFERENCE_GAIN = 5e-5  # [m/(N s)], when the force control is on (compensated.yaml)


def run_one(robot: str, combination: str, out: Path, steps: int | None = None) -> dict:
    scenario = default_scenario(robot)  # the robot's own gait and servo gains
    multibody, sink, tilt, force = COMBINATIONS[combination]
    scenario.planner.multibody_compensation = multibody
    scenario.robot.sole_sink_compensation = sink
    scenario.robot.sole_tilt_compensation = tilt
    scenario.controller.foot_force_difference_gain = (
        FOOT_FORCE_DIFFERENCE_GAIN if force else 0.0)
    name = combination.split(" (")[0].replace(" + ", "_").replace(" ", "_")
    folder = out / f"{robot}-{name}"
    if not (folder / "metrics.json").exists():
        run_walk(scenario, folder, steps=steps, replay=False)
    return json.loads((folder / "metrics.json").read_text())


def _cm(pair) -> str:
    return "-" if pair is None else ", ".join(f"{100 * value:.2f}" for value in pair)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True, type=Path)
    parser.add_argument("--robots", nargs="+", default=None)
    parser.add_argument("--workers", type=int, default=1)
    parser.add_argument("--quick", action="store_true",
                        help="the humanoid only, 2 steps")
    args = parser.parse_args()
    robots = args.robots or sorted(bundled_robots(), key=lambda name: name != "humanoid")
    if args.quick:
        robots = ["humanoid"]
    steps = 2 if args.quick else None
    args.out.mkdir(parents=True, exist_ok=True)
    jobs = [(robot, combination) for robot in robots for combination in COMBINATIONS]
    with ProcessPoolExecutor(max_workers=max(1, args.workers)) as pool:
        results = list(pool.map(run_one, *zip(*jobs), [args.out] * len(jobs),
                                [steps] * len(jobs)))
    print("| robot | compensation | steps landed | ZMP RMS x, y [cm], same instant "
          "| ZMP RMS x, y [cm], step start | CoM RMS x, y [cm] |")
    print("| --- | --- | --- | --- | --- | --- |")
    for (robot, combination), m in zip(jobs, results):
        print(f"| {robot} | {combination} | {m['steps_completed']}/{m['steps_planned']}"
              f"{', fell' if m['fell'] else ''} | {_cm(m['zmp_rms_error_m'])} | "
              f"{_cm(m.get('zmp_rms_error_step_aligned_m'))} | "
              f"{_cm(m['com_rms_error_m'])} |")
    (args.out / "table.json").write_text(json.dumps(
        [dict(robot=r, combination=c, **{k: m[k] for k in (
            "steps_completed", "fell", "zmp_rms_error_m", "zmp_rms_error_step_aligned_m",
            "com_rms_error_m")}) for (r, c), m in zip(jobs, results)], indent=1))


if __name__ == "__main__":
    main()
