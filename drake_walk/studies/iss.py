"""Input-to-state stability of the walking controller (paper Sec. V): `drake-walk iss`.

`run_iss` simulates one axis of the closed loop of paper Fig. 4 -- the paper's periodic
walking references (Eq. 4-13), the walking controller (Eq. 31) and the simplified biped
(Eq. 30, with the ZMP sensor of `drake_walk.simplified_biped`) -- under a bounded
disturbance eps(t) = a sin(w t) (|eps| <= a, |epsdot| <= a w), and judges stability from
the simulated errors. `run_iss_map` draws the gain regions of Eq. (32), of the Lyapunov
proof (Eq. 38), of Remark 1 and of the exact error dynamics in the (k_p, k_c) plane, with
simulated outcomes on a grid of gains.
"""

import math
import time
from dataclasses import dataclass

import numpy as np
from pydrake.systems.analysis import SimulatorConfig
from pydrake.systems.framework import DiagramBuilder

from drake_walk.analysis import strict_json
from drake_walk.analysis.plots import save_figure
from drake_walk.builders.iss import (
    DISTURBANCE_CYCLES_PER_STEP,
    DIVERGENCE_LIMIT_M,
    PAPER_GAINS,
    ZMP_SENSOR_BANDWIDTH,
    IssRun,
    check_finite,
    disturbance_frequency,
    simulate_iss,
    validate_iss_inputs,
)
from drake_walk.control.gains import (
    error_dynamics_eigenvalues,
    exactly_stable,
    lyapunov_conditions_hold,
    lyapunov_function,
    remark1_conditions_hold,
    theorem_conditions_hold,
)
from drake_walk.common.progress import progress_bar
from drake_walk.common.errors import InputError
from drake_walk.gait.parameters import GRAVITY, GaitParameters, natural_frequency
from drake_walk.runs.output_folder import atomic_output_dir
from drake_walk.systems.simplified_biped import SimplifiedBipedPlant
from drake_walk.systems.walking_controller import WalkingController

MAP_SIMULATOR_CONFIG = SimulatorConfig(integration_scheme="radau3", accuracy=1e-5,
                                       max_step_size=0.01)




















# ---------------------------------------------------------------------------------------
# Analysis of runs.
# ---------------------------------------------------------------------------------------


def closed_loop_eigenvalues(k_p, k_c, omega_n, servo_bandwidth=None,
                            zmp_sensor_bandwidth=ZMP_SENSOR_BANDWIDTH):
    """Eigenvalues [1/s] of the simulated closed loop (controller + plant with its ZMP
    sensor and servo), by a central-difference linearisation of the Drake systems'
    time derivatives about zero (the loop is linear, so this is exact to round-off).

    As the sensor (and servo) bandwidths grow, two of them tend to
    `error_dynamics_eigenvalues`; the others are the fast sensor/servo poles.
    """
    builder = DiagramBuilder()
    controller = builder.AddNamedSystem(
        "walking_controller", WalkingController([k_p, k_p], [k_c, k_c], omega_n,
                                                validate=False))
    plant = builder.AddNamedSystem(
        "simplified_biped", SimplifiedBipedPlant(
            omega_n, servo_bandwidth=servo_bandwidth,
            zmp_sensor_bandwidth=zmp_sensor_bandwidth))
    builder.Connect(plant.GetOutputPort("com"), controller.GetInputPort("com_measured"))
    builder.Connect(plant.GetOutputPort("zmp"), controller.GetInputPort("zmp_measured"))
    builder.Connect(controller.GetOutputPort("com_velocity_command"),
                    plant.GetInputPort("com_velocity_command"))
    for name in ("com_desired", "com_velocity_desired", "zmp_desired"):
        builder.ExportInput(controller.GetInputPort(name), name)
    builder.ExportInput(plant.GetInputPort("disturbance"), "disturbance")
    diagram = builder.Build()
    diagram.set_name("closed_loop")
    context = diagram.CreateDefaultContext()
    for name, size in (("com_desired", 3), ("com_velocity_desired", 3),
                       ("zmp_desired", 2), ("disturbance", 2)):
        diagram.GetInputPort(name).FixValue(context, np.zeros(size))
    n = context.num_continuous_states()
    derivatives = diagram.AllocateTimeDerivatives()
    A = np.zeros((n, n))
    h = 1e-6
    for j in range(n):
        column = []
        for sign in (1.0, -1.0):
            x = np.zeros(n)
            x[j] = sign * h
            context.SetContinuousState(x)
            diagram.CalcTimeDerivatives(context, derivatives)
            column.append(derivatives.CopyToVector())
        A[:, j] = (column[0] - column[1]) / (2 * h)
    # The x and y axes are decoupled copies: keep the x axis's states.
    x_states = [k for k in range(n) if k % 2 == 0]
    ev = np.linalg.eigvals(A[np.ix_(x_states, x_states)])
    return ev[np.argsort(-ev.real)]


@dataclass
class IssVerdict:
    stable: bool
    max_com_error_m: float
    max_zmp_error_m: float
    ultimate_bound_m: float  # max(|e_c|, |e_p|) over the final window
    periodicity_defects_m: list  # max |e(t) - e(t - window)| per window after the first


def judge_run(run: IssRun, window: float, noise_floor_m: float = 1e-6) -> IssVerdict:
    """Did the errors stay bounded and settle? (`stable`, from the simulation alone).

    The inputs (the paper's references and eps = a sin(2 pi n t / T)) repeat every
    2 T, so a stable closed loop settles into a periodic error and an unstable one does
    not. Per window of `window` seconds (a multiple of the inputs' period) after the
    first, the periodicity defect d_k = max |e(t) - e(t - window)| (e = (e_c, e_p))
    measures what has not settled: it decays for a stable loop and grows for an unstable
    one. Stable iff the run did not diverge, it has at least two defects, and the last
    is no larger than the one before it or below the integration noise (`noise_floor_m`
    plus 1e-4 of the largest error).
    """
    e = np.vstack([run.e_c, run.e_p])
    t = run.t
    end = float(t[-1]) if t.size else 0.0
    n_windows = int(math.floor(end / window + 1e-9))
    defects = []
    for k in range(1, n_windows):
        m = (t > k * window + 1e-9) & (t <= (k + 1) * window + 1e-9)
        if not m.any():
            continue
        shifted = np.vstack([np.interp(t[m] - window, t, row) for row in e])
        defects.append(float(np.max(np.abs(e[:, m] - shifted))))
    err = np.max(np.abs(e), axis=0) if t.size else np.zeros(1)
    final = t > end - window
    ultimate = float(err[final].max()) if final.any() else DIVERGENCE_LIMIT_M
    floor = noise_floor_m + 1e-4 * float(err.max())
    settled = len(defects) >= 2 and (defects[-1] <= defects[-2] or defects[-1] <= floor)
    stable = not run.diverged and settled and ultimate < DIVERGENCE_LIMIT_M
    return IssVerdict(
        stable=bool(stable),
        max_com_error_m=float(np.abs(run.e_c).max()) if t.size else 0.0,
        max_zmp_error_m=float(np.abs(run.e_p).max()) if t.size else 0.0,
        ultimate_bound_m=ultimate, periodicity_defects_m=defects)


def _pairs(values):
    return [[float(np.real(v)), float(np.imag(v))] for v in values]


def _plot_errors(path, run, baseline, title):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(2, 1, sharex=True, figsize=(8, 5.5))
    for ax, key, label in ((axes[0], "e_c", "CoM error e_c = c^d - c [m]"),
                           (axes[1], "e_p", "ZMP error e_p = p^d - p_m [m]")):
        ax.plot(run.t, getattr(run, key), lw=1.0, label="with disturbance")
        if baseline is not None:
            ax.plot(baseline.t, getattr(baseline, key), lw=0.8, ls="--",
                    label="no disturbance (reference only)")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[0].legend(loc="upper right", fontsize=8)
    axes[1].set_xlabel("time [s]")
    axes[0].set_title(title, fontsize=9)
    save_figure(fig, path)


def _plot_lyapunov(path, t, V, positive_definite, title):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(8, 3.5))
    if positive_definite and np.all(V > 0):
        ax.semilogy(t, V, lw=1.0)
    else:
        ax.plot(t, V, lw=1.0)
        title += " (V is not positive definite: k_c <= omega_n)"
    ax.set_xlabel("time [s]")
    ax.set_ylabel("V of Eq. (37) [m^2/s^2]")
    ax.set_title(title, fontsize=9)
    ax.grid(True, alpha=0.3)
    save_figure(fig, path)


def run_iss(k_p, k_c, axis="x", disturbance=0.01, out_dir="iss", duration=10.0,
            gait=None, servo_bandwidth=None, zmp_sensor_bandwidth=ZMP_SENSOR_BANDWIDTH,
            disturbance_cycles_per_step=DISTURBANCE_CYCLES_PER_STEP) -> dict:
    """The `drake-walk iss` back end: simulate one axis, judge ISS, write out_dir.

    Runs the closed loop twice over `duration` [s]: with eps = disturbance sin(w t)
    [m/s] on `axis`, and without (the tracking error the sensor/servo lag alone leaves
    on the paper's references, whose ZMP jumps at every phase change). The loop is
    linear, so their difference is the error the disturbance alone causes; its largest
    value over the final two step periods is `disturbance_ultimate_bound_m`, which
    scales linearly with the disturbance. `stable` comes from the disturbed run
    (`judge_run`). Unstable gains are run too (no gain check), stopping once an error
    exceeds DIVERGENCE_LIMIT_M.

    Writes (atomically) out_dir/metrics.json, errors.png (e_c, e_p vs time) and
    lyapunov.png (V of Eq. 37 vs time); returns the metrics.
    """
    k_p, k_c, disturbance, duration, cycles = validate_iss_inputs(
        k_p, k_c, axis, disturbance, duration, disturbance_cycles_per_step)
    gait = GaitParameters() if gait is None else gait
    gait.validate()
    omega_n = natural_frequency(gait.com_height)
    window = 2 * gait.step_period
    if duration < 3 * window:
        raise InputError(
            f"duration = {duration!r}: must be >= {3 * window:g} s (three judging "
            f"windows of two step periods)")
    w_d = disturbance_frequency(gait, cycles)
    started = time.perf_counter()
    common = dict(axis=axis, duration=duration, gait=gait,
                  servo_bandwidth=servo_bandwidth,
                  zmp_sensor_bandwidth=zmp_sensor_bandwidth,
                  disturbance_cycles_per_step=cycles)
    run = simulate_iss(k_p, k_c, disturbance=disturbance, **common)
    baseline = simulate_iss(k_p, k_c, disturbance=0.0, **common)
    verdict = judge_run(run, window)
    n = min(run.t.size, baseline.t.size)
    d_c = run.e_c[:n] - baseline.e_c[:n]
    d_p = run.e_p[:n] - baseline.e_p[:n]
    final = run.t[:n] > run.t[n - 1] - window
    disturbance_bound = float(np.maximum(np.abs(d_c), np.abs(d_p))[final].max())
    V = lyapunov_function(run.e_c, run.e_p, k_p, k_c, omega_n)
    metrics = {
        "axis": axis,
        "k_p": k_p,
        "k_c": k_c,
        "omega_n": omega_n,
        "stable": verdict.stable,
        "diverged": run.diverged,
        "simulated_until_s": run.end_time,
        "duration_s": duration,
        "theorem_conditions_hold": theorem_conditions_hold(k_p, k_c, omega_n),
        "remark1_conditions_hold": remark1_conditions_hold(k_p, k_c, omega_n),
        "lyapunov_conditions_hold": lyapunov_conditions_hold(k_p, k_c, omega_n),
        "exactly_stable": exactly_stable(k_p, k_c, omega_n),
        "eigenvalues": _pairs(error_dynamics_eigenvalues(k_p, k_c, omega_n)),
        "closed_loop_eigenvalues": _pairs(closed_loop_eigenvalues(
            k_p, k_c, omega_n, servo_bandwidth, zmp_sensor_bandwidth)),
        "max_zmp_error_m": verdict.max_zmp_error_m,
        "max_com_error_m": verdict.max_com_error_m,
        "ultimate_bound_m": verdict.ultimate_bound_m,
        "periodicity_defects_m": verdict.periodicity_defects_m,
        "reference_only_ultimate_bound_m": judge_run(baseline, window).ultimate_bound_m,
        "disturbance_ultimate_bound_m": disturbance_bound,
        "disturbance_amplitude_m_per_s": disturbance,
        "disturbance_rate_bound_m_per_s2": disturbance * w_d,
        "disturbance_frequency_rad_per_s": w_d,
        "ultimate_bound_per_disturbance_s": (
            verdict.ultimate_bound_m / disturbance if disturbance > 0 else None),
        "disturbance_bound_per_disturbance_s": (
            disturbance_bound / disturbance if disturbance > 0 else None),
        "judging_window_s": window,
        "servo_bandwidth_rad_per_s": servo_bandwidth,
        "zmp_sensor_bandwidth_rad_per_s": zmp_sensor_bandwidth,
        "max_lyapunov": float(np.max(V)),
        "final_window_max_lyapunov": float(np.max(V[run.t > run.t[-1] - window])),
    }
    title = (f"axis {axis}: k_p = {k_p:g}, k_c = {k_c:g}, omega_n = {omega_n:.3f} rad/s, "
             f"|eps| <= {disturbance:g} m/s; stable = {verdict.stable}")
    with atomic_output_dir(out_dir) as staging:
        _plot_errors(staging / "errors.png", run, baseline, title)
        _plot_lyapunov(staging / "lyapunov.png", run.t, V, k_c > omega_n, title)
        metrics["runtime_s"] = time.perf_counter() - started
        (staging / "metrics.json").write_text(strict_json.dumps(metrics))
    return metrics


# ---------------------------------------------------------------------------------------
# The gain map.
# ---------------------------------------------------------------------------------------

REGION_DEFINITIONS = {
    "exact": "0 < k_p < k_c (trace -omega_n^2/k_p < 0, det omega_n^2 (k_c - k_p)/k_p > 0)",
    "theorem_eq32": "k_c > omega_n and 0 < k_p < sup (omega_n^2 - beta^2)/omega_n - "
                    "gamma^2 = omega_n (identical to Remark 1)",
    "remark1": "k_c > omega_n and 0 < k_p < omega_n",
    "lyapunov_eq38": "k_c > omega_n and 0 < k_p < omega_n^2 / k_c (V of Eq. 37 positive "
                     "definite and the e_p^2 coefficient of Eq. 38 positive)",
    "complex_eigenvalues": "k_c > k_p + omega_n^2 / (4 k_p) (for k_p > 0)",
}


def _map_point(args):
    k_p, k_c, gait, duration, disturbance = args
    if k_p == 0:
        return None
    run = simulate_iss(k_p, k_c, "x", disturbance, duration, gait,
                       simulator_config=MAP_SIMULATOR_CONFIG)
    return judge_run(run, window=2 * gait.step_period), run.end_time


def run_iss_map(out_dir="iss_map", omega_n=None, k_p_range=(-1.5, 7.5),
                k_c_range=(0.25, 9.25), grid=(10, 10), duration=8.0, disturbance=0.01,
                workers=2) -> dict:
    """Gain-region map in the (k_p, k_c) plane: writes out_dir/map.png and map.json.

    Regions (closed forms, REGION_DEFINITIONS): the exact stability region of the error
    dynamics, Eq. (32) / Remark 1, and what the Lyapunov proof (Eq. 38) covers; markers:
    the simulated outcome (`judge_run`, windows of 2 T) of the closed loop with eps =
    disturbance sin(2 pi t / T) on x over `duration` [s] at a grid[0] x grid[1] grid of
    (k_p, k_c) (points with k_p = 0 are skipped: no ISS model); stars: the paper's
    gains. The default ranges keep grid points off the boundary k_c = k_p, where the
    loop is only marginally stable. `workers` > 1 runs grid points in parallel processes.
    """
    if omega_n is None:
        omega_n = natural_frequency(GaitParameters().com_height)
    omega_n = check_finite("omega_n", omega_n)
    if omega_n <= 0:
        raise InputError(f"omega_n = {omega_n!r}: must be > 0 rad/s")
    for name, r in (("k_p_range", k_p_range), ("k_c_range", k_c_range)):
        if len(r) != 2 or not all(math.isfinite(v) for v in r) or not r[0] < r[1]:
            raise InputError(f"{name} = {r!r}: must be (low, high), finite, low < high")
    if (len(grid) != 2 or any(isinstance(g, bool) or int(g) != g or g < 1 for g in grid)):
        raise InputError(f"grid = {grid!r}: must be two integers >= 1")
    duration = check_finite("duration", duration)
    disturbance = check_finite("disturbance", disturbance)
    if disturbance < 0:
        raise InputError(f"disturbance = {disturbance!r}: must be >= 0 m/s")
    started = time.perf_counter()
    gait = GaitParameters(com_height=GRAVITY / omega_n ** 2)
    if duration < 6 * gait.step_period:
        raise InputError(
            f"duration = {duration!r}: must be >= {6 * gait.step_period:g} s (three "
            f"judging windows of two step periods)")
    k_ps = np.linspace(*k_p_range, int(grid[0]))
    k_cs = np.linspace(*k_c_range, int(grid[1]))
    jobs = [(float(kp), float(kc), gait, duration, disturbance) for kc in k_cs for kp in k_ps]
    bar = progress_bar(len(jobs), "iss map", unit="gains")
    if workers and workers > 1:
        import multiprocessing
        with multiprocessing.get_context("fork").Pool(int(workers)) as pool:
            results = []
            for result in pool.imap(_map_point, jobs):  # in order, as pool.map
                results.append(result)
                if bar is not None:
                    bar.update(1)
    else:
        results = []
        for job in jobs:
            results.append(_map_point(job))
            if bar is not None:
                bar.update(1)
    if bar is not None:
        bar.close()
    points = []
    for (kp, kc, *_), result in zip(jobs, results):
        point = {
            "k_p": kp, "k_c": kc,
            "exactly_stable": exactly_stable(kp, kc, omega_n),
            "theorem_conditions_hold": theorem_conditions_hold(kp, kc, omega_n),
            "remark1_conditions_hold": remark1_conditions_hold(kp, kc, omega_n),
            "lyapunov_conditions_hold": lyapunov_conditions_hold(kp, kc, omega_n),
        }
        if result is None:
            point.update(simulated=False, simulated_stable=None)
        else:
            verdict, end_time = result
            point.update(simulated=True, simulated_stable=verdict.stable,
                         ultimate_bound_m=verdict.ultimate_bound_m,
                         simulated_until_s=end_time)
        points.append(point)
    simulated = [p for p in points if p["simulated"]]
    disagreements = [p for p in simulated if p["simulated_stable"] != p["exactly_stable"]]
    summary = {
        "omega_n": omega_n,
        "k_p_values": k_ps.tolist(),
        "k_c_values": k_cs.tolist(),
        "duration_s": duration,
        "disturbance_amplitude_m_per_s": disturbance,
        "zmp_sensor_bandwidth_rad_per_s": ZMP_SENSOR_BANDWIDTH,
        "regions": REGION_DEFINITIONS,
        "paper_gains": {a: {"k_p": g[0], "k_c": g[1]} for a, g in PAPER_GAINS.items()},
        "points": points,
        "counts": {
            "simulated": len(simulated),
            "simulated_stable": sum(bool(p["simulated_stable"]) for p in simulated),
            "exactly_stable": sum(p["exactly_stable"] for p in simulated),
            "remark1": sum(p["remark1_conditions_hold"] for p in simulated),
            "lyapunov_eq38": sum(p["lyapunov_conditions_hold"] for p in simulated),
            "simulation_disagrees_with_exact": len(disagreements),
            "stable_outside_remark1": sum(
                bool(p["simulated_stable"]) and not p["remark1_conditions_hold"]
                for p in simulated),
        },
    }
    with atomic_output_dir(out_dir) as staging:
        _plot_map(staging / "map.png", summary, k_p_range, k_c_range)
        summary["runtime_s"] = time.perf_counter() - started
        (staging / "map.json").write_text(strict_json.dumps(summary))
    return summary


def _plot_map(path, summary, k_p_range, k_c_range):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    w = summary["omega_n"]
    kp = np.linspace(k_p_range[0], k_p_range[1], 400)
    kc = np.linspace(k_c_range[0], k_c_range[1], 400)
    KP, KC = np.meshgrid(kp, kc)
    exact = (KP > 0) & (KP < KC)
    remark = (KC > w) & (KP > 0) & (KP < w)
    lyap = (KC > w) & (KP > 0) & (KP * KC < w * w)
    fig, ax = plt.subplots(figsize=(10.5, 6.5))
    ax.contourf(KP, KC, exact, levels=[0.5, 1.5], colors=["#cfe8cf"], alpha=0.8)
    ax.contourf(KP, KC, remark, levels=[0.5, 1.5], colors=["#9ec9f0"], alpha=0.6)
    ax.contourf(KP, KC, lyap, levels=[0.5, 1.5], colors=["#f3c27a"], alpha=0.7)
    pos = kp[kp > 0]
    ax.plot(pos, pos, "g-", lw=1.5, label="exact boundary k_c = k_p (and k_p = 0)")
    ax.axvline(0, color="g", lw=1.5)
    ax.plot([0, w, w], [w, w, k_c_range[1]], "b-", lw=1.5,
            label=f"Eq. (32) = Remark 1: k_c > {w:.2f}, 0 < k_p < {w:.2f}")
    hyp = pos[(pos < w)]
    ax.plot(hyp, w * w / hyp, "-", color="#c77700", lw=1.5,
            label="Eq. (38) proof: k_p < omega_n^2 / k_c")
    ax.plot(pos, pos + w * w / (4 * pos), "k:", lw=1,
            label="real/complex eigenvalue boundary")
    pts = [p for p in summary["points"] if p["simulated"]]
    st = [p for p in pts if p["simulated_stable"]]
    un = [p for p in pts if not p["simulated_stable"]]
    ax.scatter([p["k_p"] for p in st], [p["k_c"] for p in st], marker="o",
               facecolors="none", edgecolors="darkgreen", label="simulated: stable")
    ax.scatter([p["k_p"] for p in un], [p["k_c"] for p in un], marker="x", color="red",
               label="simulated: unstable")
    for axis, g in summary["paper_gains"].items():
        ax.plot(g["k_p"], g["k_c"], "*", ms=14, color="purple", mec="k")
        ax.annotate(f"paper {axis}", (g["k_p"], g["k_c"]), xytext=(6, 4),
                    textcoords="offset points", fontsize=8)
    ax.set_xlim(*k_p_range)
    ax.set_ylim(*k_c_range)
    ax.set_xlabel("k_p (ZMP gain) [1/s]")
    ax.set_ylabel("k_c (CoM gain) [1/s]")
    ax.set_title("Gain regions: green exact (0 < k_p < k_c), blue Eq. (32)/Remark 1, "
                 "orange Eq. (38) proof", fontsize=8)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7)
    save_figure(fig, path)
