"""The `drake-walk` command line.

Each subcommand parses its arguments here and hands plain values to a library function.
Exit statuses: 0 done; 1 the run failed (the robot fell, or a figure is not finite);
2 bad input (an InputError, a usage error, an output folder that cannot be written),
one line and nothing written; 130 interrupted by Ctrl-C (143 by SIGTERM), one line,
no staging folder left behind.
"""

import argparse
import math
import signal
import sys

from drake_walk.common.errors import InputError, SimulationFailed

EXIT_FAILED = 1
EXIT_USAGE = 2


class _Parser(argparse.ArgumentParser):
    """argparse, with usage errors as a single line and exit status 2."""

    def error(self, message):
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def _number(text: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None


def _positive_float(text: str) -> float:
    value = _number(text)
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"{text!r}: must be a finite number > 0")
    return value


def _non_negative_float(text: str) -> float:
    value = _number(text)
    if not (math.isfinite(value) and value >= 0):
        raise argparse.ArgumentTypeError(f"{text!r}: must be a finite number >= 0")
    return value


def _finite_float(text: str) -> float:
    value = _number(text)
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"{text!r}: must be a finite number")
    return value


# The ISS command's gains and disturbance: far beyond these the rolling-sphere model's
# integration only measures its own stiffness (omega_n is about 3.8 rad/s).
MAX_ISS_GAIN = 1000.0  # [1/s]
MAX_DISTURBANCE = 10.0  # [m/s]


def _iss_gain(text: str) -> float:
    value = _finite_float(text)
    if abs(value) > MAX_ISS_GAIN:
        raise argparse.ArgumentTypeError(
            f"{text!r}: must be within +-{MAX_ISS_GAIN:g} 1/s")
    return value


def _disturbance(text: str) -> float:
    value = _non_negative_float(text)
    if value > MAX_DISTURBANCE:
        raise argparse.ArgumentTypeError(f"{text!r}: must be at most {MAX_DISTURBANCE:g} "
                                         f"m/s")
    return value


def _step_count(text: str) -> int:
    from drake_walk.config.limits import MAX_STEPS

    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if not 0 <= value <= MAX_STEPS:
        raise argparse.ArgumentTypeError(
            f"{text!r}: must be a whole number in [0, {MAX_STEPS}]")
    return value


def _load(args):
    """The scenario of --scenario, with --steps applied, checked for what a run of
    this command needs (drake_walk.apps.preflight) before any work."""
    from drake_walk.apps.preflight import check_runnable
    from drake_walk.config.scenario import load_scenario

    scenario = load_scenario(args.scenario, getattr(args, "robot", None))
    check_runnable(scenario, args.command, steps=getattr(args, "steps", None),
                   periodic=getattr(args, "periodic", False),
                   duration=getattr(args, "duration", None))
    return scenario


def _run_plan(args) -> None:
    from drake_walk.apps.plan import write_plan

    scenario = _load(args)
    arrays = write_plan(scenario, out_dir=args.out, steps=args.steps,
                        periodic=args.periodic, dt=args.dt, multibody=args.multibody_zmp)
    omega_n = float(arrays["omega_n"])
    realised = (arrays["com_desired"][:, :2]
                - arrays["com_acceleration_desired"][:, :2] / omega_n**2)
    # A compensated plan's CoM obeys its rolling-sphere ZMP (the desired one is the
    # whole-body ZMP it should produce).
    residual = abs(arrays.get("zmp_sphere", arrays["zmp_desired"]) - realised).max()
    summary = arrays.get("multibody_zmp")
    if summary is not None:
        def mm(values):
            return "[" + ", ".join(f"{1000 * v:.2f}" for v in values) + "] mm"

        before, after = summary["error_before_m"], summary["error_after_m"]
        print(f"plan: multibody ZMP error (x, y) before compensation: max "
              f"{mm(before['max'])}, RMS {mm(before['rms'])}; after {summary['passes']} "
              f"passes: max {mm(after['max'])}, RMS {mm(after['rms'])} "
              f"({summary['seconds']:.1f} s; the plan written is "
              f"{'compensated' if summary['compensated'] else 'not compensated'})")
    print(f"plan: {len(arrays['t'])} samples over {arrays['t'][-1]:.2f} s; "
          f"max |p_d - (c_d - cddot_d / omega_n^2)| = {residual:.2e} m; wrote {args.out}")


def _run_diagrams(args) -> None:
    from drake_walk.apps.diagrams import write_all_diagrams

    write_all_diagrams(_load(args), args.out)


def _run_dance(args) -> None:
    from drake_walk.apps.dance import run_dance

    metrics = run_dance(_load(args), args.out, duration=args.duration,
                        compensate=not args.no_compensation, replay=not args.no_replay)
    print(f"dance: {'FELL; ' if metrics.get('fell') else ''}"
          f"CoM moved {1000 * metrics['com_max_horizontal_deviation_m']:.2f} mm, "
          f"ZMP {1000 * metrics['zmp_max_deviation_m']:.1f} mm; "
          f"{metrics['real_time_factor']:.2f}x real time; wrote {args.out}")
    return metrics


def _run_walk(args) -> None:
    from drake_walk.apps.walk import run_walk

    metrics = run_walk(_load(args), args.out, steps=args.steps,
                       feedforward_only=args.feedforward_only,
                       replay=not args.no_replay)
    zmp = ", ".join(f"{100 * e:.2f}" for e in metrics["zmp_rms_error_m"])
    com = ", ".join(f"{100 * e:.2f}" for e in metrics["com_rms_error_m"])
    print(f"walk: {metrics['steps_completed']}/{metrics['steps_planned']} steps, "
          f"{'FELL' if metrics['fell'] else 'no fall'}; ZMP RMS error (x, y) [{zmp}] cm, "
          f"CoM [{com}] cm; {metrics['real_time_factor']:.2f}x real time; "
          f"wrote {args.out}")
    return metrics


def _run_steer(args) -> None:
    from drake_walk.apps.steer import run_steer
    from drake_walk.config.scenario import load_scenario

    metrics = run_steer(load_scenario(args.scenario), out_dir=args.out,
                        duration=args.duration)
    if metrics is not None:
        print(f"steer: {metrics['steps_completed']} steps, "
              f"{'FELL' if metrics['fell'] else 'no fall'}; "
              f"{metrics['sim_time_s']:.1f} s; wrote {args.out}")


def _run_iss(args) -> None:
    from drake_walk.apps.iss import run_iss, run_iss_map

    if args.map:
        run_iss_map(out_dir=args.out)
        print(f"iss: wrote the gain-region map to {args.out}")
        return
    if args.kp is None or args.kc is None:
        raise InputError("--kp and --kc are required (or --map for the gain map)")
    metrics = run_iss(args.kp, args.kc, axis=args.axis, disturbance=args.disturbance,
                      out_dir=args.out)
    print(f"iss: k_p = {args.kp}, k_c = {args.kc} ({args.axis}): "
          f"{'stable' if metrics['stable'] else 'NOT stable'}; wrote {args.out}")


def _run_bench(args) -> None:
    from drake_walk.bench.run import run_bench
    from drake_walk.robots import DEFAULT_ROBOT

    run_bench(quick=args.quick, out_dir=args.out,
              robot=args.robot if args.robot is not None else DEFAULT_ROBOT)
    from pathlib import Path
    report = (Path(args.out) / "bench.md").read_text()
    summary = report.split("## Summary", 1)[-1].split("\n## ", 1)[0].strip()
    print(f"{summary}\n\nbench: wrote {args.out}/bench.json and bench.md")


def _run_report(args) -> None:
    from drake_walk.analysis.report import report_folder

    metrics = report_folder(args.dir)
    print(f"report: recomputed metrics.json and plots of a {metrics['kind']} run in "
          f"{args.dir}")
    return metrics


def _run_robots(args) -> None:
    from drake_walk.apps.robots import robots_table

    print(robots_table())


def _add_robot_option(parser) -> None:
    parser.add_argument(
        "--robot", help="a bundled robot's name ('drake-walk robots' lists them) or a "
                        "robot description file (.yaml); default: the scenario's")


def _run_sweep(args) -> None:
    from drake_walk.sweep import run_sweep
    from drake_walk.sweep.engine import SweepInterrupted

    try:
        stats = run_sweep(args.campaign, args.out, workers=args.workers,
                          scheduler=args.scheduler)
    except SweepInterrupted as e:
        print(f"drake-walk sweep: {e}", file=sys.stderr)
        raise SystemExit(1) from None
    print(f"sweep: {stats.trials_total} trials ({stats.trials_run} run, "
          f"{stats.trials_reused} reused), {stats.trials_failed} failed, "
          f"{stats.trials_errored} errors, {stats.wall_time_s:.0f} s; wrote {args.out}")


def _worker_count(text: str) -> int:
    value = _step_count(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"{text!r}: must be a whole number >= 1")
    return value


def _make_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="drake-walk",
        description="Humanoid walking and dancing in Drake by the kinematic resolution "
                    "of the CoM Jacobian with embedded motion (Choi, Kim and You).")
    commands = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    plan = commands.add_parser(
        "plan", help="plan a gait: desired ZMP and CoM, plots like the paper's Fig. 3")
    plan.add_argument("--scenario", help="scenario YAML file (default: the paper's)")
    _add_robot_option(plan)
    plan.add_argument("--steps", type=_step_count,
                      help="number of steps (or of periods with --periodic); "
                           "default: the scenario's")
    plan.add_argument("--periodic", action="store_true",
                      help="the paper's periodic solution, Eq. (4)-(13), from t = 0")
    plan.add_argument("--dt", type=_positive_float, default=0.005,
                      help="sample period [s] (default 0.005)")
    plan.add_argument("--multibody-zmp", action="store_true",
                      help="also report the plan's multibody ZMP error before and after "
                           "compensation (always when planner.multibody_compensation)")
    plan.add_argument("--out", required=True, help="output folder")
    plan.set_defaults(run=_run_plan)

    dance = commands.add_parser(
        "dance", help="simulate the dual-arm dance with the legs keeping the CoM still "
                      "(paper Figs. 5, 6)")
    dance.add_argument("--scenario", help="scenario YAML file (default: the paper's)")
    _add_robot_option(dance)
    dance.add_argument("--duration", type=_positive_float,
                       help="length of the dance [s] (default: the scenario's, 12 s)")
    dance.add_argument("--no-compensation", action="store_true",
                       help="hold the legs at the nominal posture (the baseline)")
    dance.add_argument("--no-replay", action="store_true",
                       help="skip the Meshcat recording (replay.html)")
    dance.add_argument("--out", required=True, help="output folder")
    dance.set_defaults(run=_run_dance)

    walk = commands.add_parser(
        "walk", help="simulate closed-loop walking (paper Fig. 4, Fig. 7)")
    walk.add_argument("--scenario", help="scenario YAML file (default: the paper's)")
    _add_robot_option(walk)
    walk.add_argument("--steps", type=_step_count,
                      help="number of steps (default: the scenario's, 10)")
    walk.add_argument("--feedforward-only", action="store_true",
                      help="feedback gains at zero, u = cdot^d (the baseline)")
    walk.add_argument("--no-replay", action="store_true",
                      help="skip the Meshcat recording (replay.html)")
    walk.add_argument("--out", required=True, help="output folder")
    walk.set_defaults(run=_run_walk)

    steer = commands.add_parser(
        "steer", help="walk live from a Meshcat browser (sliders, arrows, Space stops), "
                      "at real-time rate")
    steer.add_argument("--scenario", help="scenario YAML file (default: the paper's)")
    steer.add_argument("--duration", type=_positive_float,
                       help="end the run after this long [s] (default: at Ctrl-C)")
    steer.add_argument("--out", help="output folder for the log, metrics and replay "
                                     "(default: none written)")
    steer.set_defaults(run=_run_steer)

    iss = commands.add_parser(
        "iss", help="the walking controller around the rolling-sphere model (Sec. V)")
    iss.add_argument("--kp", type=_iss_gain, help="ZMP gain k_p [1/s]")
    iss.add_argument("--kc", type=_iss_gain, help="CoM gain k_c [1/s]")
    iss.add_argument("--axis", choices=("x", "y"), default="x",
                     help="which axis's reference to track (default x)")
    iss.add_argument("--disturbance", type=_disturbance, default=0.01,
                     help="amplitude of the velocity disturbance eps [m/s] (default 0.01)")
    iss.add_argument("--map", action="store_true",
                     help="map the (k_p, k_c) plane: theorem, Remark 1, exact, simulated")
    iss.add_argument("--out", required=True, help="output folder")
    iss.set_defaults(run=_run_iss)

    bench = commands.add_parser(
        "bench", help="benchmarks against Drake's ZmpPlanner and whole-body resolutions")
    bench.add_argument("--quick", action="store_true", help="a short smoke run (< 1 min)")
    _add_robot_option(bench)
    bench.add_argument("--out", required=True, help="output folder")
    bench.set_defaults(run=_run_bench)

    report = commands.add_parser(
        "report", help="recompute metrics.json and the plots of a saved run from log.npz")
    report.add_argument("dir", help="a folder written by 'drake-walk dance' or 'walk'")
    report.set_defaults(run=_run_report)

    diagrams = commands.add_parser(
        "diagrams", help="write .dot and .svg graphs of every diagram the project builds")
    diagrams.add_argument("--scenario", help="scenario YAML file (default: the paper's)")
    _add_robot_option(diagrams)
    diagrams.add_argument("--out", required=True, help="output folder")
    diagrams.set_defaults(run=_run_diagrams)

    robots = commands.add_parser(
        "robots", help="list the bundled robots: mass, joints per limb, leg length, sole, "
                       "nominal CoM height, model")
    robots.set_defaults(run=_run_robots)

    sweep = commands.add_parser(
        "sweep", help="run a campaign of walks over scenario fields on Dask (a local "
                      "cluster or --scheduler); resumable")
    sweep.add_argument("campaign", help="campaign YAML file (see drake_walk/config/campaigns/)")
    sweep.add_argument("--out", required=True,
                       help="sweep folder: finished trials are kept there and a rerun "
                            "runs only the missing ones")
    sweep.add_argument("--workers", type=_worker_count,
                       help="local worker processes (default: one per core)")
    sweep.add_argument("--scheduler",
                       help="tcp://HOST:PORT of a running Dask scheduler to use "
                            "instead of a local cluster")
    sweep.set_defaults(run=_run_sweep)
    return parser


class _Terminated(KeyboardInterrupt):
    """SIGTERM, raised where the program stands so that it unwinds like Ctrl-C."""


_SIGNAL_NAMES = {signal.SIGINT: "interrupted (Ctrl-C)",
                 signal.SIGTERM: "terminated (SIGTERM)"}
# The signal received while a command ran, if any: whatever exception then unwinds the
# command (a KeyboardInterrupt, or the ImportError a C extension makes of it while it
# initializes) is the interruption.
_received = []


def _on_signal(signum, frame):
    _received.append(signum)
    raise _Terminated() if signum == signal.SIGTERM else KeyboardInterrupt()


def _one_line(text: str) -> str:
    return " ".join(str(text).split())


def main(argv: list[str] | None = None) -> int:
    command = ""
    previous = {}
    _received.clear()
    for signum in (signal.SIGINT, signal.SIGTERM):
        try:
            previous[signum] = signal.signal(signum, _on_signal)
        except ValueError:  # not the main thread: leave signals alone
            pass
    try:
        args = _make_parser().parse_args(argv)
        command = args.command
        from drake_walk.output import signals_held
        with signals_held():  # a signal now would only reach pydrake's own init, which
            import pydrake.common  # noqa: F401  logs it as a CRITICAL error: it waits
        try:
            if getattr(args, "out", None) == "":
                raise InputError("--out '': the name is empty; name a folder "
                                 "(e.g. --out results)")
            if getattr(args, "out", None) is not None:
                from drake_walk.output import check_output_dir
                check_output_dir(args.out)
            metrics = args.run(args)
        except InputError as e:
            print(f"drake-walk {command}: error: {_one_line(e)}", file=sys.stderr)
            return EXIT_USAGE
        except SimulationFailed as e:
            print(f"drake-walk {command}: the run failed: {_one_line(e)}",
                  file=sys.stderr)
            return EXIT_FAILED
        except OSError as e:
            where = f"'{e.filename}': " if e.filename is not None else ""
            print(f"drake-walk {command}: error: {where}"
                  f"{_one_line(e.strerror or e or type(e).__name__)}", file=sys.stderr)
            return EXIT_USAGE
        if isinstance(metrics, dict):
            from drake_walk.analysis.verdict import run_failures
            failures = run_failures(metrics)
            if failures:
                print(f"drake-walk {command}: the run failed: {'; '.join(failures)}",
                      file=sys.stderr)
                return EXIT_FAILED
        return 0
    except (KeyboardInterrupt, Exception):
        if isinstance(sys.exc_info()[1], KeyboardInterrupt) and not _received:
            _received.append(signal.SIGINT)  # raised by Python's own handler
        if not _received:
            raise
        signum = _received[0]
        print(f"drake-walk{' ' + command if command else ''}: {_SIGNAL_NAMES[signum]}; "
              f"nothing was left half written", file=sys.stderr)
        return 128 + signum
    finally:
        # Run as the program (argv from sys.argv), the work is done once main returns:
        # a late signal could only kill Python while it exits (status -2, a traceback),
        # so it is ignored. Called in-process, the caller's handlers come back.
        for signum, handler in previous.items():
            signal.signal(signum, signal.SIG_IGN if argv is None else handler)


if __name__ == "__main__":
    sys.exit(main())
