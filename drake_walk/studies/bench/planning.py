"""Part 1 of `drake-walk bench`: the closed-form CoM planner against Drake's ZmpPlanner.

The same work for both: straight walks of the paper's gait (10 and 100 steps), the same
desired ZMP, CoM height and initial state (at rest over the initial feet midpoint).

- Ours: `com_plan.plan_zmp_and_com(footsteps, gait)`, from the footstep plan to the
  piecewise closed-form ZMP and CoM. (It also solves the ZMP in the double supports,
  where the ZMP equals the CoM.)
- Drake: `pydrake.planning.ZmpPlanner().Plan(zmp_d, x0, c_z)` with its defaults
  Qy = I and R = 0.1 I (and, as a second, tracking-tuned setting, R = 1e-6 I), fed our
  planned ZMP as `zmp_d`: one first-degree polynomial per segment with the segment
  boundaries as breaks (`drake_zmp_trajectory`), so that the ZMP's jumps at the
  double/single-support boundaries stay jumps, exactly (checked: zero difference on the
  error grid). Building that trajectory is not counted in Drake's planning time.

Figures: time to plan; time to evaluate one sample of the CoM (scalar time; and, as an
extra, per sample of a 1000-sample vectorised call); the ZMP realisation error
max |c - cddot / omega_n^2 - p_d| over a 1 ms grid (offset by half a step, so no sample
sits on a jump), with each planner's own cddot and, as a cross-check that does not
trust it, with cddot from central differences of c (h = 1 ms, samples within one
segment); and the largest distance between the two CoM paths.
"""

import numpy as np
from pydrake.planning import ZmpPlanner
from pydrake.polynomial import Polynomial
from pydrake.trajectories import PiecewisePolynomial

from drake_walk.studies.bench import compensated_planning
from drake_walk.studies.bench.common import (
    Stopwatch,
    fmt_number,
    fmt_spread,
    met_text,
    paired_ratio,
    profile_markdown,
    profile_top,
    speedup_text,
    summary,
    target,
)
from drake_walk.gait.com_plan import ZmpComPlan, plan_zmp_and_com
from drake_walk.gait.footsteps import straight_walk
from drake_walk.gait.parameters import GRAVITY, GaitParameters

PLAN_STEPS = (10, 100)
DRAKE_DEFAULT_R = 0.1  # ZmpPlanner.Plan's default R = 0.1 I (and Qy = I)
DRAKE_TIGHT_R = 1e-6  # a tracking-tuned R: the realisation error scales with R
ERROR_GRID_STEP = 1e-3  # [s]
FD_STEP = 1e-3  # [s], central differences for the cross-check
VECTOR_SAMPLES = 1000

SPEEDUP_TARGET = 100.0
REALISATION_ERROR_TARGET = 1e-9  # [m]


def drake_zmp_trajectory(plan: ZmpComPlan) -> PiecewisePolynomial:
    """Our planned ZMP as a Drake PiecewisePolynomial (2 x 1), exactly.

    One first-degree polynomial per segment, in the segment's local time (Drake's
    convention), breaks at the segment boundaries: a jump between segments stays a
    jump (no first-order hold across it).
    """
    segments = plan.segments
    polynomials = []
    for s in segments:
        slope = (s.zmp_end - s.zmp_start) / (s.t_end - s.t_start)
        polynomials.append(np.array([[Polynomial([s.zmp_start[k], slope[k]])]
                                     for k in range(2)]))
    breaks = [segments[0].t_start] + [s.t_end for s in segments]
    return PiecewisePolynomial(polynomials, breaks)


def plan_with_drake(zmp_d: PiecewisePolynomial, x0: np.ndarray, com_height: float,
                    r: float = DRAKE_DEFAULT_R) -> ZmpPlanner:
    """Drake's ZmpPlanner planned on zmp_d from x0 = (c, cdot) with Qy = I, R = r I."""
    planner = ZmpPlanner()
    planner.Plan(zmp_d, x0, com_height, GRAVITY, np.eye(2), r * np.eye(2))
    return planner


def _error_grid(plan: ZmpComPlan) -> np.ndarray:
    n = int(np.floor(plan.duration / ERROR_GRID_STEP))
    return (np.arange(n) + 0.5) * ERROR_GRID_STEP


def _within_one_segment(plan: ZmpComPlan, t: np.ndarray, h: float) -> np.ndarray:
    """Samples whose [t - h, t + h] holds no segment boundary (for central differences)."""
    boundaries = plan.boundary_times
    i = np.searchsorted(boundaries, t)
    before = np.where(i > 0, boundaries[np.maximum(i - 1, 0)], -np.inf)
    after = np.where(i < len(boundaries), boundaries[np.minimum(i, len(boundaries) - 1)],
                     np.inf)
    return (t - h > before) & (t + h < after) & (t - h > 0) & (t + h < plan.duration)


def realisation_figures(plan: ZmpComPlan, drake_planners: dict) -> dict:
    """ZMP realisation errors [m] of ours and of each Drake planner, and CoM distances."""
    t = _error_grid(plan)
    w2 = plan.omega ** 2
    zmp_d = plan.zmp(t)
    inner = _within_one_segment(plan, t, FD_STEP)
    ti = t[inner]

    def fd_acceleration(position):
        return (position(ti + FD_STEP) - 2 * position(ti) + position(ti - FD_STEP)) \
            / FD_STEP ** 2

    def ours_xy(times):
        return plan.com(times)[:, :2]

    c = ours_xy(t)
    figures = dict(
        grid_samples=int(len(t)), fd_samples=int(inner.sum()),
        ours=dict(
            realisation_error_m=float(np.linalg.norm(
                c - plan.com_acceleration(t)[:, :2] / w2 - zmp_d, axis=1).max()),
            realisation_error_fd_m=float(np.linalg.norm(
                ours_xy(ti) - fd_acceleration(ours_xy) / w2 - zmp_d[inner],
                axis=1).max())))
    for name, planner in drake_planners.items():
        com_traj, comdd_traj = planner.get_nominal_com(), planner.get_nominal_comdd()

        def drake_xy(times, traj=com_traj):
            return traj.vector_values(times).T

        c_drake = drake_xy(t)
        figures[name] = dict(
            realisation_error_m=float(np.linalg.norm(
                c_drake - comdd_traj.vector_values(t).T / w2 - zmp_d, axis=1).max()),
            realisation_error_fd_m=float(np.linalg.norm(
                drake_xy(ti) - fd_acceleration(drake_xy) / w2 - zmp_d[inner],
                axis=1).max()),
            com_path_max_distance_m=float(np.linalg.norm(c_drake - c, axis=1).max()),
            desired_zmp_mismatch_m=float(np.abs(
                planner.get_desired_zmp().vector_values(t).T - zmp_d).max()))
    return figures


def _time_plans(footsteps, gait, plan: ZmpComPlan, x0, repeats: int) -> dict:
    """Interleaved: ours (footsteps -> plan), Drake's Plan() on a prebuilt zmp_d, and,
    apart, building zmp_d (Drake's input) from our plan."""
    zmp_d = drake_zmp_trajectory(plan)
    ours, drake, build = [], [], []
    with Stopwatch() as sw:
        for k in range(repeats + 1):
            # Alternate which goes first; the first round warms up and is dropped.
            order = (0, 1, 2) if k % 2 == 0 else (2, 1, 0)
            times = [0.0, 0.0, 0.0]
            for which in order:
                if which == 0:
                    _, times[0] = sw.time(plan_zmp_and_com, footsteps, gait)
                elif which == 1:
                    _, times[1] = sw.time(plan_with_drake, zmp_d, x0, gait.com_height)
                else:
                    _, times[2] = sw.time(drake_zmp_trajectory, plan)
            if k > 0:
                ours.append(times[0])
                drake.append(times[1])
                build.append(times[2])
    with_input = np.add(drake, build)
    return dict(ours_ms=summary(ours, 1e3), drake_ms=summary(drake, 1e3),
                speedup=paired_ratio(drake, ours),
                drake_input_build_ms=summary(build, 1e3),
                speedup_including_drake_input=paired_ratio(with_input, ours))


def _time_samples(plan: ZmpComPlan, drake: ZmpPlanner, count: int, seed: int) -> dict:
    rng = np.random.default_rng(seed)
    ts = rng.uniform(0.0, plan.duration, count)
    ours, theirs = [], []
    drake_com = drake.get_nominal_com
    with Stopwatch() as sw:
        for k, t in enumerate(ts):
            t = float(t)
            if k % 2 == 0:
                ours.append(sw.time(plan.com, t)[1])
                theirs.append(sw.time(drake_com, t)[1])
            else:
                theirs.append(sw.time(drake_com, t)[1])
                ours.append(sw.time(plan.com, t)[1])
        vector_t = np.sort(rng.uniform(0.0, plan.duration, VECTOR_SAMPLES))
        com_traj = drake.get_nominal_com()
        vector_ours, vector_drake = [], []
        for _ in range(max(5, count // 100)):
            vector_ours.append(sw.time(plan.com, vector_t)[1] / VECTOR_SAMPLES)
            vector_drake.append(sw.time(com_traj.vector_values, vector_t)[1]
                                / VECTOR_SAMPLES)
    return dict(
        ours_us=summary(ours, 1e6), drake_us=summary(theirs, 1e6),
        speedup=paired_ratio(theirs, ours),
        vectorised_ours_us_per_sample=summary(vector_ours, 1e6),
        vectorised_drake_us_per_sample=summary(vector_drake, 1e6),
        vectorised_speedup=paired_ratio(vector_drake, vector_ours))


def run_planning(settings, scenario=None) -> dict:
    """Part 1: headline keys, targets, details, and its Markdown. With a `scenario`,
    also the multibody-compensated planning cost on its walk (`compensated_planning`)."""
    gait = GaitParameters()
    per_plan = {}
    for steps in PLAN_STEPS:
        footsteps = straight_walk(gait, steps)
        plan = plan_zmp_and_com(footsteps, gait)
        zmp_d = drake_zmp_trajectory(plan)
        x0 = np.concatenate([footsteps.initial_midpoint(), np.zeros(2)])  # at rest
        timing = _time_plans(footsteps, gait, plan, x0, settings.planning_repeats)
        drake_default = plan_with_drake(zmp_d, x0, gait.com_height, DRAKE_DEFAULT_R)
        drake_tight = plan_with_drake(zmp_d, x0, gait.com_height, DRAKE_TIGHT_R)
        samples = _time_samples(plan, drake_default, settings.planning_eval_samples,
                                seed=steps)
        errors = realisation_figures(plan, {"drake": drake_default,
                                            "drake_tight_r": drake_tight})
        per_plan[steps] = dict(
            steps=steps, segments=len(plan.segments), duration_s=plan.duration,
            plan=timing, sample=samples,
            errors=errors)

    speedup = min(p["plan"]["speedup"]["median"] for p in per_plan.values())
    ours_error = max(p["errors"]["ours"]["realisation_error_m"] for p in per_plan.values())
    drake_error = max(p["errors"]["drake"]["realisation_error_m"]
                      for p in per_plan.values())
    headline = dict(
        planner_speedup_vs_drake_zmp_planner=speedup,
        planner_realisation_error_m=ours_error,
        drake_zmp_planner_realisation_error_m=drake_error,
        drake_zmp_planner_tight_r_realisation_error_m=max(
            p["errors"]["drake_tight_r"]["realisation_error_m"] for p in per_plan.values()),
        planner_realisation_error_fd_check_m=max(
            p["errors"]["ours"]["realisation_error_fd_m"] for p in per_plan.values()),
        planner_sample_speedup_vs_drake_zmp_planner=min(
            p["sample"]["speedup"]["median"] for p in per_plan.values()),
        planner_com_path_max_distance_to_drake_m=max(
            p["errors"]["drake"]["com_path_max_distance_m"] for p in per_plan.values()),
    )
    targets = [
        target("planning speedup vs ZmpPlanner (worst of 10/100 steps)", speedup,
               SPEEDUP_TARGET, "min", "x"),
        target("our ZMP realisation error", ours_error, REALISATION_ERROR_TARGET,
               "below", " m"),
    ]
    profile = None
    if targets[0]["met"] is not True:
        footsteps = straight_walk(gait, PLAN_STEPS[-1])
        repeats = max(5, settings.planning_repeats // 2)

        def many_plans():
            for _ in range(repeats):
                plan_zmp_and_com(footsteps, gait)

        profile = profile_top(many_plans, count=10, per=repeats, per_label="plan")
    compensated = None
    if scenario is not None:
        compensated = compensated_planning.time_compensated_planning(
            scenario, settings.planning_compensation_repeats)
        targets.append(compensated_planning.compensation_target(compensated))
        headline.update(
            compensated_planning_ms=compensated["compensated_ms"]["median"],
            compensated_to_plain_planning_ratio=compensated["ratio"]["median"])
    details = dict(
        method=dict(
            ours="drake_walk.com_plan.plan_zmp_and_com(footsteps, gait) (sweep)",
            drake="pydrake.planning.ZmpPlanner().Plan(zmp_d, x0, c_z, g, Qy=I, R=r I)",
            drake_r_default=DRAKE_DEFAULT_R, drake_r_tight=DRAKE_TIGHT_R,
            zmp_d="our planned ZMP, one linear polynomial per segment, breaks at the "
                  "segment boundaries (jumps kept exact); build time not counted",
            x0="at rest over the initial feet midpoint",
            error="max over t of |c - cddot/omega_n^2 - p_d| (xy norm), 1 ms grid "
                  "offset by 0.5 ms; _fd: cddot by central differences (h = 1 ms)",
            sample="one CoM sample at a scalar time; vectorised: per sample of a "
                   f"{VECTOR_SAMPLES}-sample call (ZmpComPlan.com vs "
                   "ExponentialPlusPiecewisePolynomial.vector_values)"),
        plans={str(k): v for k, v in per_plan.items()},
        profile=profile, compensated=compensated)
    rows, lines = _summary_rows(per_plan, targets), _markdown(per_plan, profile)
    if compensated is not None:
        rows.append(compensated_planning.summary_row(compensated, targets[-1]["met"]))
        lines += ["", *compensated_planning.markdown(compensated)]
    return dict(headline=headline, targets=targets, details=details,
                summary_rows=rows, markdown=lines)


def _summary_rows(per_plan: dict, targets) -> list[str]:
    rows = []
    for steps, p in per_plan.items():
        timing = p["plan"]
        met = met_text(targets[0]["met"]) if steps == min(
            per_plan, key=lambda s: per_plan[s]["plan"]["speedup"]["median"]) else ""
        rows.append(
            f"| plan {steps} steps [ms] | {fmt_spread(timing['ours_ms'])} | "
            f"ZmpPlanner {fmt_spread(timing['drake_ms'])} | "
            f"{speedup_text(timing['speedup']['median'])} | >= 100x faster | {met} |")
    for steps, p in per_plan.items():
        s = p["sample"]
        rows.append(
            f"| one CoM sample, {steps} steps [us] | {fmt_spread(s['ours_us'])} | "
            f"ZmpPlanner {fmt_spread(s['drake_us'])} | "
            f"{speedup_text(s['speedup']['median'])} | - | |")
    for steps, p in per_plan.items():
        e = p["errors"]
        met = met_text(e["ours"]["realisation_error_m"] < REALISATION_ERROR_TARGET)
        rows.append(
            f"| ZMP realisation error, {steps} steps [m] | "
            f"{fmt_number(e['ours']['realisation_error_m'])} | "
            f"ZmpPlanner {fmt_number(e['drake']['realisation_error_m'])} "
            f"(R = {DRAKE_DEFAULT_R:g}) | - | "
            f"< 1e-9 m | {met} |")
    return rows


def _markdown(per_plan: dict, profile) -> list[str]:
    lines = [
        "## 1. Planning: closed-form CoM planner vs pydrake.planning.ZmpPlanner",
        "",
        "Both plan the same straight walks (paper's gait) from rest. Drake gets our "
        "planned ZMP exactly (one linear piece per segment, jumps kept; building it is "
        f"not counted) with Qy = I and its default R = {DRAKE_DEFAULT_R:g} I, and a "
        f"tracking-tuned R = {DRAKE_TIGHT_R:g} I for the errors. Realisation error: "
        "max |c - cddot/omega_n^2 - p_d| on a 1 ms grid; the fd column takes cddot from "
        "central differences of c (h = 1 ms) instead of the planner's own, so it does "
        "not rely on the planner being self-consistent (its floor, ~1e-7 m, is the "
        "difference formula's truncation and round-off).",
        "",
        "| steps | segments | ours [ms] | ZmpPlanner.Plan [ms] | speedup | building "
        "zmp_d [ms] | speedup vs build + Plan | one sample: ours / Drake [us] | per "
        "sample, 1000-vector: ours / Drake [us] |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for steps, p in per_plan.items():
        t, s = p["plan"], p["sample"]
        lines.append(
            f"| {steps} | {p['segments']} | {fmt_spread(t['ours_ms'])} | "
            f"{fmt_spread(t['drake_ms'])} | {fmt_spread(t['speedup'])} | "
            f"{fmt_spread(t['drake_input_build_ms'])} | "
            f"{fmt_spread(t['speedup_including_drake_input'])} | "
            f"{fmt_number(s['ours_us']['median'])} / "
            f"{fmt_number(s['drake_us']['median'])} | "
            f"{fmt_number(s['vectorised_ours_us_per_sample']['median'])} / "
            f"{fmt_number(s['vectorised_drake_us_per_sample']['median'])} |")
    lines += ["", "| steps | error: ours | ours (fd) | ZmpPlanner R=0.1 | (fd) | "
                  "R=1e-6 | CoM distance ours-Drake R=0.1 / R=1e-6 [m] |",
              "| --- | --- | --- | --- | --- | --- | --- |"]
    for steps, p in per_plan.items():
        e = p["errors"]
        lines.append(
            f"| {steps} | {fmt_number(e['ours']['realisation_error_m'])} | "
            f"{fmt_number(e['ours']['realisation_error_fd_m'])} | "
            f"{fmt_number(e['drake']['realisation_error_m'])} | "
            f"{fmt_number(e['drake']['realisation_error_fd_m'])} | "
            f"{fmt_number(e['drake_tight_r']['realisation_error_m'])} | "
            f"{fmt_number(e['drake']['com_path_max_distance_m'])} / "
            f"{fmt_number(e['drake_tight_r']['com_path_max_distance_m'])} |")
    if profile is not None:
        lines += [
            "",
            "Why the planning target is missed: Drake's ZmpPlanner is itself a closed-form "
            "solution (Tedrake et al. 2015) in C++, so both are O(segments); ours builds "
            "the segment arrays with numpy and runs its O(n) sweep as three scalar "
            "recurrences in Python (one iteration per step) plus some fifty numpy calls "
            "on small arrays, each costing interpreter and dispatch overhead (~0.5-1 us) "
            "rather than arithmetic, which is where the time goes:",
            "", *profile_markdown(profile, f"Profile of plan_zmp_and_com, "
                                           f"{PLAN_STEPS[-1]} steps")]
    return lines
