"""`drake-walk plan`: sample a gait plan (or the paper's periodic solution) to files."""

import json
from pathlib import Path

import numpy as np

from drake_walk.analysis.plots import (
    plot_multibody_zmp_error,
    plot_top_view,
    plot_zmp_com_against_time,
)
from drake_walk.planning.gait_plan import make_footstep_plan, make_gait_plan
from drake_walk.common.errors import InputError
from drake_walk.gait.com_plan import plan_zmp_and_com
from drake_walk.gait.footsteps import footstep_array
from drake_walk.kinematics.multibody_zmp import error_statistics
from drake_walk.gait.parameters import natural_frequency
from drake_walk.gait.periodic import periodic_footsteps, periodic_reference
from drake_walk.runs.output_folder import atomic_output_dir
from drake_walk.robots import SoleSize
from drake_walk.config.scenario import Scenario

MAX_SAMPLES = 10_000_000


def _check_sample_count(duration: float, dt: float) -> None:
    if duration / dt > MAX_SAMPLES:
        raise InputError(
            f"--dt {dt!r}: {duration:g} s would take {duration / dt:.3g} samples; "
            f"choose dt >= {duration / MAX_SAMPLES:.3g} s")


def sample_plan(scenario: Scenario, steps: int | None, periodic: bool, dt: float,
                gait_plan=None) -> dict[str, np.ndarray]:
    """The arrays of plan.npz, sampled every `dt` seconds; `gait_plan` (footsteps, plan)
    replaces make_gait_plan's. A compensated plan adds zmp_sphere, the rolling-sphere
    ZMP its CoM is planned for (zmp_desired is the whole-body ZMP it should produce)."""
    gait = scenario.gait
    omega_n = natural_frequency(gait.com_height)
    if periodic:
        periods = scenario.walk.steps if steps is None else steps
        _check_sample_count(periods * gait.step_period, dt)
        t = np.arange(0.0, periods * gait.step_period - 0.5 * dt, dt)
        sample = periodic_reference(gait, t)
        height = np.full((len(t), 1), gait.com_height)
        zeros = np.zeros((len(t), 1))
        return dict(
            t=t, zmp_desired=sample.zmp,
            com_desired=np.hstack([sample.com, height]),
            com_velocity_desired=np.hstack([sample.com_velocity, zeros]),
            com_acceleration_desired=np.hstack([sample.com_acceleration, zeros]),
            footsteps=periodic_footsteps(gait, periods), omega_n=np.float64(omega_n))
    footsteps, plan = make_gait_plan(scenario, steps) if gait_plan is None else gait_plan
    _check_sample_count(plan.duration, dt)
    t = np.arange(0.0, plan.duration + 0.5 * dt, dt)
    t = t[t <= plan.duration]
    arrays = dict(
        t=t, zmp_desired=plan.zmp(t), com_desired=plan.com(t),
        com_velocity_desired=plan.com_velocity(t),
        com_acceleration_desired=plan.com_acceleration(t),
        footsteps=footstep_array(footsteps), omega_n=np.float64(omega_n))
    if hasattr(plan, "sphere_zmp"):
        arrays["zmp_sphere"] = plan.sphere_zmp(t)
    return arrays


def multibody_zmp_summary(result) -> dict:
    """What `drake-walk plan` reports of a CompensationResult (multibody_zmp.json)."""
    maxima = result.max_errors
    return dict(
        error_before_m=error_statistics(result.error_before),
        error_after_m=error_statistics(result.error_after),
        passes=result.passes,
        max_error_per_evaluation_m=maxima,
        reduction_per_pass=[b / a for a, b in zip(maxima, maxima[1:]) if a > 0],
        com_step_per_candidate_m=result.com_steps,
        stop_reason=result.stop_reason,
        seconds=result.seconds)


def plan_sole_sizes(scenario: Scenario):
    """The scenario's robot's (left, right) sole rectangles, as top views draw them."""
    return tuple(SoleSize(leg.sole.length, leg.sole.width)
                 for leg in scenario.robot_description().legs)


def write_plan(scenario: Scenario, out_dir: str | Path, steps: int | None = None,
               periodic: bool = False, dt: float = 0.005, multibody: bool = False
               ) -> dict[str, np.ndarray]:
    """Writes DIR/plan.npz, plan_zmp_com.png (like Fig. 3) and plan_top_view.png.

    With `multibody` or the scenario's planner.multibody_compensation (footstep plans
    only), also the multibody ZMP error of the plan before and after compensation:
    DIR/multibody_zmp.json, multibody_zmp_error.png, and in plan.npz multibody_t,
    multibody_zmp_error_before and _after; the returned dict then holds the summary
    under 'multibody_zmp'. The plan written is the compensated one only if the scenario
    compensates.
    """
    summary, result, gait_plan = None, None, None
    if not periodic and (multibody or scenario.planner.multibody_compensation):
        from drake_walk.planning.multibody_plan import compensated_plan

        footsteps = make_footstep_plan(scenario, steps)
        base = plan_zmp_and_com(footsteps, scenario.gait)
        result = compensated_plan(scenario, footsteps, base)
        gait_plan = (footsteps, result.plan if scenario.planner.multibody_compensation
                     else base)
        summary = dict(multibody_zmp_summary(result),
                       compensated=scenario.planner.multibody_compensation)
    arrays = sample_plan(scenario, steps, periodic, dt, gait_plan)
    if result is not None:
        arrays.update(multibody_t=result.t,
                      multibody_zmp_error_before=result.error_before,
                      multibody_zmp_error_after=result.error_after)
    kind = "periodic solution, Eq. (4)-(13)" if periodic else "footstep plan"
    with atomic_output_dir(out_dir) as staging:
        np.savez(staging / "plan.npz", **arrays)
        if result is not None:
            (staging / "multibody_zmp.json").write_text(json.dumps(summary, indent=2))
            plot_multibody_zmp_error(
                staging / "multibody_zmp_error.png", result.t, result.error_before,
                result.error_after, result.passes,
                title="Whole-body ZMP of the plan minus the desired ZMP")
        plot_zmp_com_against_time(
            staging / "plan_zmp_com.png", arrays["t"], arrays["com_desired"],
            arrays["zmp_desired"], title=f"Desired ZMP and CoM ({kind})")
        plot_top_view(
            staging / "plan_top_view.png", arrays["footsteps"], arrays["zmp_desired"],
            arrays["com_desired"], plan_sole_sizes(scenario),
            title=f"Footprints, ZMP and CoM ({kind})")
    if summary is not None:
        arrays["multibody_zmp"] = summary
    return arrays


def plan_summary(arrays: dict, out_dir) -> str:
    """What `drake-walk plan` prints: the plan's size, the ZMP equation's residual and,
    when computed, the multibody ZMP error before and after compensation."""
    omega_n = float(arrays["omega_n"])
    realised = (arrays["com_desired"][:, :2]
                - arrays["com_acceleration_desired"][:, :2] / omega_n**2)
    # A compensated plan's CoM obeys its rolling-sphere ZMP (the desired one is the
    # whole-body ZMP it should produce).
    residual = abs(arrays.get("zmp_sphere", arrays["zmp_desired"]) - realised).max()
    lines = []
    summary = arrays.get("multibody_zmp")
    if summary is not None:
        def mm(values):
            return "[" + ", ".join(f"{1000 * v:.2f}" for v in values) + "] mm"

        before, after = summary["error_before_m"], summary["error_after_m"]
        lines.append(
            f"plan: multibody ZMP error (x, y) before compensation: max "
            f"{mm(before['max'])}, RMS {mm(before['rms'])}; after {summary['passes']} "
            f"passes: max {mm(after['max'])}, RMS {mm(after['rms'])} "
            f"({summary['seconds']:.1f} s; the plan written is "
            f"{'compensated' if summary['compensated'] else 'not compensated'})")
    lines.append(f"plan: {len(arrays['t'])} samples over {arrays['t'][-1]:.2f} s; "
                 f"max |p_d - (c_d - cddot_d / omega_n^2)| = {residual:.2e} m; "
                 f"wrote {out_dir}")
    return "\n".join(lines)
