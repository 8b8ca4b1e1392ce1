"""Measure the multibody ZMP error of a gait plan and its exact compensation.

    python scripts/multibody_zmp.py [--scenario FILE] [--steps N] [--walk] [--sole-sink]
                                    [--out DIR] [--quick]

Prints and writes DIR/multibody_zmp.json: the multibody ZMP error (whole-robot ZMP of
the plan's resolved motion minus the desired ZMP; max and RMS per axis) before and
after compensation, the passes and how fast they converge, the planning cost with and
without compensation, and with --walk the closed-loop walk's metrics without and with
the compensated plan. DIR/multibody_zmp_error.png plots the error before and after.
"""

import argparse
import copy
import json
import time
from pathlib import Path

import numpy as np

from drake_walk.planning.multibody_plan import compensated_plan
from drake_walk.planning.gait_plan import make_footstep_plan
from drake_walk.gait import plan_zmp_and_com
from drake_walk.kinematics import error_statistics, multibody_zmp_of_states
from drake_walk.robots import make_robot_plant
from drake_walk.config.scenario import load_scenario


def plain_planning_seconds(scenario, repeats: int = 200) -> float:
    """The plain plan's cost: the footsteps and their closed-form ZMP/CoM plan."""
    start = time.perf_counter()
    for _ in range(repeats):
        plan_zmp_and_com(make_footstep_plan(scenario), scenario.gait)
    return (time.perf_counter() - start) / repeats


def zmp_error_by_phase(log, footsteps) -> dict:
    """Where the closed-loop ZMP error (measured - desired) comes from: per class of
    samples, its share of the time and of the squared error per axis, and its RMS."""
    t, support = log["t"], log["support"][:, 0]
    error = log["zmp_measured"] - log["zmp_desired"]
    finite = np.isfinite(error).all(axis=1)
    liftoff = [step.liftoff_time for step in footsteps.steps]
    touchdown = [step.touchdown_time for step in footsteps.steps]
    classes = np.where(support != 0, "single support core", "stands and shifts").astype(object)
    for up, down in zip(liftoff, touchdown):
        classes[(t >= up) & (t < up + 0.1)] = "100 ms after liftoff"
        classes[(t >= down - 0.1) & (t < down)] = "100 ms before touchdown"
        classes[(t >= down) & (t < down + 0.2)] = "double support after touchdown"
    total = np.sum(error[finite] ** 2, axis=0)
    out = {}
    for name in sorted(set(classes.tolist())):
        mask = finite & (classes == name)
        if mask.any():
            out[name] = dict(time_fraction=float(mask.mean()),
                             squared_error_share=(np.sum(error[mask] ** 2, axis=0)
                                                  / total).tolist(),
                             rms_m=np.sqrt(np.mean(error[mask] ** 2, axis=0)).tolist())
    return out


def contact_force_check(log, description) -> dict:
    """Independent check of the momentum ZMP on a simulated walk: the multibody ZMP of
    the plant's true state (logged q, v; momentum rates by finite differences) against
    the ZMP of the sole contact forces (ZmpEstimator), raw and averaged over 50 ms."""
    plant, _ = make_robot_plant(description)
    t = log["t"]
    zmp = multibody_zmp_of_states(plant, t, log["q"], log["v"])
    contact = log["zmp_measured"]
    kernel = np.ones(5) / 5

    def smooth(x):
        return np.column_stack([np.convolve(x[:, i], kernel, mode="same") for i in (0, 1)])

    inside = (t > 0.1) & (t < t[-1] - 0.1) & np.isfinite(contact).all(axis=1)
    return dict(raw=error_statistics((zmp - contact)[inside]),
                averaged_50ms=error_statistics((smooth(zmp) - smooth(contact))[inside]),
                contact_minus_desired=error_statistics(
                    (contact - log["zmp_desired"])[inside]))


def closed_loop(scenario, compensate: bool, out: Path) -> dict:
    """The walk's metrics, planned with or without planner.multibody_compensation (and
    with the scenario's robot.sole_sink_compensation, which --sole-sink sets)."""
    from drake_walk.analysis import load_log
    from drake_walk.runs.walk import run_walk

    scenario = copy.deepcopy(scenario)
    scenario.planner.multibody_compensation = compensate
    metrics = run_walk(scenario, out, replay=False)
    keys = ("zmp_rms_error_m", "zmp_rms_error_step_aligned_m", "com_rms_error_m", "zmp_max_error_m", "com_max_error_m",
            "steps_completed", "fell", "distance_travelled_m")
    result = {key: metrics[key] for key in keys}
    log = load_log(out)
    result["zmp_error_by_phase"] = zmp_error_by_phase(log, make_footstep_plan(scenario))
    result["momentum_vs_contact_zmp_m"] = contact_force_check(
        log, scenario.robot_description())
    return result


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default=None, help="scenario YAML (default: paper)")
    parser.add_argument("--steps", type=int, default=None, help="override the steps")
    parser.add_argument("--walk", action="store_true",
                        help="also simulate the closed-loop walk without and with it")
    parser.add_argument("--sole-sink", action="store_true",
                        help="walk with robot.sole_sink_compensation (the soles commanded "
                             "as deep as the ground lets them sink)")
    parser.add_argument("--out", default="multibody_zmp", help="output folder")
    parser.add_argument("--quick", action="store_true", help="a 2-step plan (for tests)")
    args = parser.parse_args()
    scenario = load_scenario(args.scenario)
    if args.sole_sink:
        scenario.robot.sole_sink_compensation = True
    if args.quick:
        scenario.walk.steps = 2
    elif args.steps is not None:
        scenario.walk.steps = args.steps
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    footsteps = make_footstep_plan(scenario)
    plan = plan_zmp_and_com(footsteps, scenario.gait)
    _, model = make_robot_plant(scenario.robot_description())
    result = compensated_plan(scenario, footsteps, plan, model=model)
    plain = plain_planning_seconds(scenario)
    maxima = result.max_errors
    report = dict(
        steps=scenario.walk.steps,
        error_before_m=error_statistics(result.error_before),
        error_after_m=error_statistics(result.error_after),
        passes=result.passes,
        max_error_per_evaluation_m=maxima,
        reduction_per_pass=[b / a for a, b in zip(maxima, maxima[1:])],
        com_change_max_m=np.abs(result.plan.com(result.t) - plan.com(result.t))
        .max(axis=0)[:2].tolist(),
        plain_planning_s=plain,
        compensated_planning_s=result.seconds,
        planning_cost_ratio=result.seconds / plain,
    )
    if args.walk and not args.quick:
        report["sole_sink_compensation"] = scenario.robot.sole_sink_compensation
        report["walk_plain"] = closed_loop(scenario, False, out / "walk_plain")
        report["walk_compensated"] = closed_loop(scenario, True, out / "walk_compensated")
    (out / "multibody_zmp.json").write_text(json.dumps(report, indent=2))

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(2, 1, sharex=True, figsize=(10, 6))
    for i, (ax, name) in enumerate(zip(axes, "xy")):
        ax.plot(result.t, 1000 * result.error_before[:, i], lw=0.8, label="rolling-sphere plan")
        ax.plot(result.t, 1000 * result.error_after[:, i], lw=0.8,
                label=f"compensated ({result.passes} passes)")
        ax.set_ylabel(f"{name} error [mm]")
        ax.grid(True)
    axes[0].legend()
    axes[0].set_title("Multibody ZMP of the plan minus the desired ZMP")
    axes[1].set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(out / "multibody_zmp_error.png", dpi=100)

    def mm(values):
        return "[" + ", ".join(f"{1000 * v:.2f}" for v in values) + "] mm"

    print(f"multibody ZMP error before: max {mm(report['error_before_m']['max'])}, RMS "
          f"{mm(report['error_before_m']['rms'])}; after {result.passes} passes: max "
          f"{mm(report['error_after_m']['max'])}, RMS {mm(report['error_after_m']['rms'])}")
    print("max error per evaluation " + mm(maxima) + "; reduction per pass "
          + ", ".join(f"{r:.3f}" for r in report["reduction_per_pass"]))
    print(f"planning: plain {1e3 * plain:.3f} ms, compensated {result.seconds:.2f} s "
          f"(x{report['planning_cost_ratio']:.0f})")
    for key in ("walk_plain", "walk_compensated"):
        if key in report:
            w = report[key]
            print(f"{key}: ZMP RMS {mm(w['zmp_rms_error_m'])}, CoM RMS "
                  f"{mm(w['com_rms_error_m'])}, {w['steps_completed']} steps")
            check = w["momentum_vs_contact_zmp_m"]
            print(f"    momentum ZMP of the true state - contact-force ZMP: RMS "
                  f"{mm(check['raw']['rms'])} raw, {mm(check['averaged_50ms']['rms'])} "
                  f"averaged over 50 ms (contact ZMP - desired: RMS "
                  f"{mm(check['contact_minus_desired']['rms'])})")
            for name, part in w["zmp_error_by_phase"].items():
                share = ", ".join(f"{100 * v:.0f}%" for v in part["squared_error_share"])
                print(f"    {name}: {100 * part['time_fraction']:.0f}% of the time, "
                      f"{share} of the squared error, RMS {mm(part['rms_m'])}")
    print(f"wrote {out}/multibody_zmp.json and multibody_zmp_error.png")


if __name__ == "__main__":
    main()
