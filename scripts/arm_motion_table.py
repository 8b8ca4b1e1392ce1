"""The walk with embedded arm motion on each bundled robot: the figures of
docs/arm-motion.md and the free-moment plot with and without arm swing.

    python scripts/arm_motion_table.py --out DIR [--robots humanoid g1 ...] [--reuse]
                                       [--quick]

Runs, one after the other, the 10-step walk of each robot with each arm-motion scenario
(drake_walk/config/scenarios/arms_still.yaml, walk_and_wave.yaml,
walk_and_wave_uncompensated.yaml, arm_swing.yaml, carry.yaml) into
DIR/<robot>-<scenario>/ (each a `drake-walk walk --no-replay` output folder; --reuse
keeps the run of a folder that has its log.npz and recomputes its report, as
`drake-walk report` does), prints the Markdown table and writes
DIR/free_moment_<robot>.png (arms still against arm swing). --quick: the humanoid
only, 1 step, arms still and arm swing (a smoke test).
"""

import argparse
import json
from pathlib import Path

from drake_walk.analysis.arm_metrics import plot_free_moment
from drake_walk.analysis.report import load_log, write_report
from drake_walk.config.scenario import load_scenario
from drake_walk.robots import bundled_robots
from drake_walk.runs.preflight import check_runnable
from drake_walk.runs.walk import run_walk

SCENARIOS_DIR = Path(__file__).resolve().parent.parent / "drake_walk/config/scenarios"
SCENARIOS = ["arms_still", "walk_and_wave", "walk_and_wave_uncompensated", "arm_swing",
             "carry"]


def run(out: Path, robot: str, name: str, steps: int | None, reuse: bool) -> dict:
    folder = out / f"{robot}-{name}"
    if reuse and (folder / "log.npz").is_file():
        return write_report(load_log(folder), folder)  # its metrics, recomputed
    scenario = load_scenario(SCENARIOS_DIR / f"{name}.yaml", robot)
    check_runnable(scenario, "walk", steps=steps)
    run_walk(scenario, folder, steps=steps, replay=False)
    return json.loads((folder / "metrics.json").read_text())


def cm(pair) -> str:
    return ", ".join(f"{100 * x:.2f}" for x in pair)


def rows(robot: str, metrics: dict) -> list[str]:
    still = metrics["arms_still"]
    lines = []
    for name, m in metrics.items():
        hands = m.get("hand_tasks", {})
        carry = ", ".join(f"{1000 * h['position_rms_error_m']:.2f}"
                          for h in hands.values() if h["kind"] == "pose")
        drop = 100 * (m["support_free_moment_peak_nm"]
                      / still["support_free_moment_peak_nm"] - 1)
        against = "reference" if name == "arms_still" else f"{drop:+.0f} %"
        gain = m["scenario"]["walk"]["arm_motion"]["swing"]["gain"]
        lines.append(
            f"| {robot} | {name}{f' (gain {gain:.2f})' if name == 'arm_swing' else ''} | "
            f"{m['steps_completed']}/{m['steps_planned']} | {cm(m['com_rms_error_m'])} | "
            f"{cm(m['zmp_rms_error_m'])} | {m['support_free_moment_peak_nm']:.2f} "
            f"({against}) | {m['support_free_moment_rms_nm']:.2f} | "
            f"{1e3 * m['support_yaw_slip_max_rad']:.3f} | {carry or '-'} |")
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", required=True, type=Path)
    parser.add_argument("--robots", nargs="*", default=sorted(bundled_robots()))
    parser.add_argument("--reuse", action="store_true",
                        help="keep the runs of folders that hold log.npz (their "
                             "reports recomputed)")
    parser.add_argument("--quick", action="store_true",
                        help="the humanoid, 1 step, arms still and arm swing")
    args = parser.parse_args()
    robots = ["humanoid"] if args.quick else args.robots
    names = ["arms_still", "arm_swing"] if args.quick else SCENARIOS
    steps = 1 if args.quick else None
    args.out.mkdir(parents=True, exist_ok=True)
    print("| robot | scenario | steps | CoM RMS x, y [cm] | ZMP RMS x, y [cm] | "
          "peak free moment [N m] (vs still) | RMS free moment [N m] | "
          "max yaw slip [mrad] | carry: hand RMS, left, right [mm] |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for robot in robots:
        metrics = {name: run(args.out, robot, name, steps, args.reuse) for name in names}
        for line in rows(robot, metrics):
            print(line)
        plot_free_moment(args.out / f"free_moment_{robot}.png", {
            label: load_log(args.out / f"{robot}-{name}")
            for label, name in (("arms still", "arms_still"),
                                ("arm swing", "arm_swing"))})


if __name__ == "__main__":
    main()
