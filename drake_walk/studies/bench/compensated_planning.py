"""Part 1 of `drake-walk bench`, the cost of the compensated plan.

The plan compensated for the multibody ZMP (`planning.multibody_plan.compensated_plan`:
the robot's kinematic model built, then the resolver run over the plan once per
evaluation of the multibody ZMP) against the plain closed-form plan of the same
footsteps (`com_plan.plan_zmp_and_com`), on the scenario's walk (the default: 10 steps
of the robot's gait). Interleaved: each compensated plan is paired with the median of
PLAIN_REPEATS plain plans timed just before it. The target: <= 10x.

The breakdown times the pieces of one compensated plan apart (model, one resolver run
over the plan, one multibody ZMP from its samples), so that the report can say where
the seconds go.
"""

import numpy as np

from drake_walk.planning.multibody_plan import COM_GAIN, compensated_plan, phase_boundaries
from drake_walk.planning.gait_plan import make_footstep_plan
from drake_walk.planning.resolved_plan import resolve_plan
from drake_walk.studies.bench.common import (
    Stopwatch,
    fmt_number,
    fmt_spread,
    met_text,
    summary,
    target,
)
from drake_walk.gait.com_plan import plan_zmp_and_com
from drake_walk.kinematics.multibody_zmp import momentum_of_positions, zmp_from_momentum
from drake_walk.robots import make_robot_plant, nominal_posture

COMPENSATION_COST_TARGET = 10.0  # compensated planning <= 10x the plain plan
PLAIN_REPEATS = 21  # plain plans timed before each compensated one (their median)


def time_compensated_planning(scenario, repeats: int) -> dict:
    """The compensated and the plain plan of the scenario's walk, timed in pairs, and
    the breakdown of one compensated plan."""
    gait = scenario.gait
    footsteps = make_footstep_plan(scenario)
    base = plan_zmp_and_com(footsteps, gait)
    plain, compensated, iteration, result = [], [], [], None
    with Stopwatch() as sw:
        for _ in range(max(1, repeats)):
            around = [sw.time(plan_zmp_and_com, footsteps, gait)[1]
                      for _ in range(PLAIN_REPEATS)]
            plain.append(float(np.median(around)))
            result, seconds = sw.time(compensated_plan, scenario, footsteps, base)
            compensated.append(seconds)
            iteration.append(result.seconds)
        breakdown = _breakdown(sw, scenario, footsteps, base)
    ratios = np.divide(compensated, plain)
    errors = np.abs(result.error_after).max(axis=0)
    return dict(
        robot=scenario.robot_description().name, steps=len(footsteps.steps),
        duration_s=base.duration,
        plain_ms=summary(plain, 1e3), compensated_ms=summary(compensated, 1e3),
        iteration_ms=summary(iteration, 1e3), ratio=summary(ratios),
        evaluations=len(result.max_errors), passes=result.passes,
        stop_reason=result.stop_reason,
        max_error_per_evaluation_m=result.max_errors,
        error_before_max_m=np.abs(result.error_before).max(axis=0).tolist(),
        error_after_max_m=errors.tolist(), breakdown=breakdown)


def _breakdown(sw, scenario, footsteps, base) -> dict:
    gait = scenario.gait
    description = sw.time(scenario.robot_description)[1]
    (_, model), plant_s = sw.time(make_robot_plant, scenario.robot_description())
    q0 = nominal_posture(model, gait.com_height, gait.half_step_width)
    (t, q, com), loop_s = sw.time(lambda: resolve_plan(
        model, q0, footsteps, base, scenario.control_period,
        step_height=scenario.walk.step_height, gains=scenario.resolver, com_gain=COM_GAIN))
    breaks = phase_boundaries(footsteps)

    def zmp():
        _, momentum = momentum_of_positions(model.plant, t, q, breaks, com=com)
        return zmp_from_momentum(momentum, breaks)

    zmp_s = sw.time(zmp)[1]
    return dict(description_s=description, model_s=plant_s, resolver_run_s=loop_s,
                ticks=len(t) - 1, resolver_us_per_tick=1e6 * loop_s / (len(t) - 1),
                multibody_zmp_s=zmp_s)


def compensation_target(figures: dict) -> dict:
    return target("compensated planning cost / plain plan", figures["ratio"]["median"],
                  COMPENSATION_COST_TARGET, "max", "x",
                  note=f"{figures['robot']}, {figures['steps']} steps, "
                       f"{figures['evaluations']} resolver runs")


def summary_row(figures: dict, met) -> str:
    return (f"| compensated plan (multibody ZMP), {figures['steps']} steps, "
            f"{figures['robot']} [ms] | {fmt_spread(figures['compensated_ms'])} | "
            f"plain plan {fmt_spread(figures['plain_ms'], 2)} | "
            f"{fmt_number(figures['ratio']['median'])}x the plain | <= 10x | "
            f"{met_text(met)} |")


def markdown(figures: dict) -> list[str]:
    b = figures["breakdown"]
    runs = figures["evaluations"]
    per_run = b["resolver_run_s"] + b["multibody_zmp_s"]
    errors = " -> ".join(f"{1e3 * m:.2f}" for m in figures["max_error_per_evaluation_m"])
    return [
        f"### Compensated planning (multibody ZMP), {figures['robot']}",
        "",
        f"`compensated_plan` of the {figures['steps']}-step walk "
        f"({figures['duration_s']:.2f} s): {fmt_spread(figures['compensated_ms'])} ms "
        f"(the iteration alone {fmt_spread(figures['iteration_ms'])} ms) against "
        f"{fmt_spread(figures['plain_ms'], 2)} ms for the plain plan of the same "
        f"footsteps: {fmt_spread(figures['ratio'])} times (target <= 10x). "
        f"{runs} evaluations of the multibody ZMP ({figures['passes']} passes, stopped: "
        f"{figures['stop_reason']}); max error per evaluation {errors} mm.",
        "",
        "| piece (measured apart) | ms | count in one plan |",
        "| --- | --- | --- |",
        f"| robot description (YAML) | {1e3 * b['description_s']:.1f} | 1 |",
        f"| kinematic model (make_robot_plant) | {1e3 * b['model_s']:.1f} | 1 |",
        f"| resolver over the plan ({b['ticks']} ticks, "
        f"{b['resolver_us_per_tick']:.0f} us each) | {1e3 * b['resolver_run_s']:.0f} | "
        f"{runs} |",
        f"| multibody ZMP of its samples (momenta, differences) | "
        f"{1e3 * b['multibody_zmp_s']:.0f} | {runs} |",
        "",
        "Met." if figures["ratio"]["median"] <= COMPENSATION_COST_TARGET else
        f"Why the target is missed: an exact multibody ZMP needs the resolver's whole "
        f"motion of each candidate plan, tick by tick (each tick's CoM velocity command "
        f"depends on the configuration the last one reached), and a tick's kinematics "
        f"(the whole-body CoM Jacobian, the legs' Jacobians, the damped solves) cost "
        f"~{b['resolver_us_per_tick']:.0f} us in Python over Drake: "
        f"{runs} x {1e3 * per_run:.0f} ms against a plain plan of "
        f"{fmt_number(figures['plain_ms']['median'], 2)} ms.",
    ]
