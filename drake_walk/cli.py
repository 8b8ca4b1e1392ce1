"""The `drake-walk` command line.

Each subcommand parses its arguments here and hands plain values to a library function.
Exit statuses: 0 done; 1 the run failed (the robot fell, or a figure is not finite);
2 bad input (an InputError, a usage error, an output folder that cannot be written),
one line and nothing written; 130 interrupted by Ctrl-C (143 by SIGTERM), one line,
no staging folder left behind.
"""

import argparse
import math
import os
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
    """The scenario of --scenario and --robot, checked for what a run of this command
    needs before any work (drake_walk.runs.preflight)."""
    from drake_walk.runs.preflight import load_runnable_scenario

    return load_runnable_scenario(
        args.command, args.scenario, args.robot, steps=getattr(args, "steps", None),
        periodic=getattr(args, "periodic", False),
        duration=getattr(args, "duration", None))


def _run_plan(args) -> None:
    from drake_walk.runs.plan import plan_summary, write_plan

    arrays = write_plan(_load(args), out_dir=args.out, steps=args.steps,
                        periodic=args.periodic, dt=args.dt, multibody=args.multibody_zmp)
    print(plan_summary(arrays, args.out))


def _run_diagrams(args) -> None:
    from drake_walk.runs.diagrams import write_all_diagrams

    write_all_diagrams(_load(args), args.out)


def _run_dance(args) -> dict:
    from drake_walk.runs.dance import dance_summary, run_dance

    metrics = run_dance(_load(args), args.out, duration=args.duration,
                        compensate=not args.no_compensation, replay=not args.no_replay)
    print(dance_summary(metrics, args.out))
    return metrics


def _run_walk(args) -> dict:
    from drake_walk.runs.walk import run_walk, walk_summary

    metrics = run_walk(_load(args), args.out, steps=args.steps,
                       feedforward_only=args.feedforward_only, replay=not args.no_replay)
    print(walk_summary(metrics, args.out))
    return metrics


def _run_steer(args) -> None:
    from drake_walk.config.scenario import load_scenario
    from drake_walk.runs.steer import run_steer, steer_summary

    metrics = run_steer(load_scenario(args.scenario, args.robot), out_dir=args.out,
                        duration=args.duration)
    if metrics is not None:
        print(steer_summary(metrics, args.out))


def _run_iss(args) -> None:
    from drake_walk.studies.iss import run_iss, run_iss_map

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
    from drake_walk.robots import DEFAULT_ROBOT
    from drake_walk.studies.bench.run import bench_summary, run_bench

    run_bench(quick=args.quick, out_dir=args.out,
              robot=args.robot if args.robot is not None else DEFAULT_ROBOT)
    print(bench_summary(args.out))


def _run_report(args) -> dict:
    from drake_walk.runs.report import report_folder

    metrics = report_folder(args.dir)
    print(f"report: recomputed metrics.json and plots of a {metrics['kind']} run in "
          f"{args.dir}")
    return metrics


def _run_robots(args) -> None:
    from drake_walk.runs.robots import robots_table

    if getattr(args, "robots_command", None) in (None, "list"):
        print(robots_table())
    elif args.robots_command == "check":
        from drake_walk.runs.robots import check_report

        report = check_report(args.robot)
        print(report.table())
        if report.problems:
            for problem in report.problems:
                print(f"drake-walk robots check: {problem.line()}", file=sys.stderr)
            raise SystemExit(EXIT_USAGE)
        print(f"robot '{report.name}': no problem found")
    elif args.robots_command == "new":
        from drake_walk.runs.robots import draft_description

        print(draft_description(args.model, args.out_file, packages=args.package))
    elif args.robots_command == "tune":
        from drake_walk.studies.tune import tune

        tune(args.robot, steps=args.steps, budget=args.budget)


def _run_sweep(args) -> None:
    from drake_walk.studies.sweep import run_sweep
    from drake_walk.studies.sweep.engine import SweepInterrupted
    from drake_walk.studies.sweep.run import sweep_summary

    try:
        stats = run_sweep(args.campaign, args.out, workers=args.workers,
                          scheduler=args.scheduler)
    except SweepInterrupted as e:
        print(f"drake-walk sweep: {e}", file=sys.stderr)
        raise SystemExit(1) from None
    print(sweep_summary(stats, args.out))


def _add_run_options(parser, out: str = "required", scenario: bool = True,
                     replay: bool = False) -> None:
    """The options every run shares: what to run (--scenario, --robot), where its
    output goes (--out) and, for a simulation, whether to record its replay."""
    if scenario:
        parser.add_argument("--scenario", help="scenario YAML file (default: the "
                                               "paper's values with the robot's gait)")
    parser.add_argument(
        "--robot", help="a bundled robot's name ('drake-walk robots' lists them) or a "
                        "robot description file (.yaml); default: the scenario's")
    if out == "required":
        parser.add_argument("--out", required=True, help="output folder")
    elif out == "optional":
        parser.add_argument("--out", help="output folder (default: none written)")
    if replay:
        parser.add_argument("--no-replay", action="store_true",
                            help="skip the Meshcat recording (replay.html)")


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
    # Every command: --verbose.
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--verbose", action="store_true",
                        help="show every warning Drake gives while loading a model "
                             "(by default one line per model)")
    commands = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    def command(name, run, help):
        sub = commands.add_parser(name, help=help, parents=[common])
        sub.set_defaults(run=run)
        return sub

    plan = command("plan", _run_plan,
                   "plan a gait: desired ZMP and CoM, plots like the paper's Fig. 3")
    _add_run_options(plan)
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

    dance = command("dance", _run_dance, "simulate the dual-arm dance with the legs "
                                         "keeping the CoM still (paper Figs. 5, 6)")
    _add_run_options(dance, replay=True)
    dance.add_argument("--duration", type=_positive_float,
                       help="length of the dance [s] (default: the scenario's, 12 s)")
    dance.add_argument("--no-compensation", action="store_true",
                       help="hold the legs at the nominal posture (the baseline)")

    walk = command("walk", _run_walk, "simulate closed-loop walking (paper Fig. 4, Fig. 7)")
    _add_run_options(walk, replay=True)
    walk.add_argument("--steps", type=_step_count,
                      help="number of steps (default: the scenario's, 10)")
    walk.add_argument("--feedforward-only", action="store_true",
                      help="feedback gains at zero, u = cdot^d (the baseline)")

    steer = command("steer", _run_steer, "walk live from a Meshcat browser (sliders, "
                                         "arrows, Space stops), at real-time rate")
    _add_run_options(steer, out="optional")
    steer.add_argument("--duration", type=_positive_float,
                       help="end the run after this long [s] (default: at Ctrl-C)")

    iss = command("iss", _run_iss,
                  "the walking controller around the rolling-sphere model (Sec. V)")
    iss.add_argument("--kp", type=_iss_gain, help="ZMP gain k_p [1/s]")
    iss.add_argument("--kc", type=_iss_gain, help="CoM gain k_c [1/s]")
    iss.add_argument("--axis", choices=("x", "y"), default="x",
                     help="which axis's reference to track (default x)")
    iss.add_argument("--disturbance", type=_disturbance, default=0.01,
                     help="amplitude of the velocity disturbance eps [m/s] (default 0.01)")
    iss.add_argument("--map", action="store_true",
                     help="map the (k_p, k_c) plane: theorem, Remark 1, exact, simulated")
    iss.add_argument("--out", required=True, help="output folder")

    bench = command("bench", _run_bench,
                    "benchmarks against Drake's ZmpPlanner and whole-body resolutions")
    bench.add_argument("--quick", action="store_true", help="a short smoke run (< 1 min)")
    _add_run_options(bench, scenario=False)

    report = command("report", _run_report, "recompute metrics.json and the plots of a "
                                            "saved run from log.npz")
    report.add_argument("dir", help="a folder written by 'drake-walk dance' or 'walk'")

    diagrams = command("diagrams", _run_diagrams, "write .dot and .svg graphs of every "
                                                  "diagram the project builds")
    _add_run_options(diagrams)

    robots = command("robots", _run_robots, "list the bundled robots (mass, joints per "
                                            "limb, leg length, sole, nominal CoM height, "
                                            "model); check a description, draft one")
    robot_commands = robots.add_subparsers(dest="robots_command", parser_class=_Parser)
    robot_commands.add_parser("list", parents=[common],
                              help="the bundled robots (what 'drake-walk robots' prints)")
    check = robot_commands.add_parser(
        "check", parents=[common], help="a robot description against its model: frames, "
                                        "ground, torques, joint limits, conditioning")
    check.add_argument("robot", help="a bundled robot's name or a description file (.yaml)")
    new = robot_commands.add_parser(
        "new", parents=[common], help="draft a robot description from a URDF or SDF model")
    new.add_argument("model", help="the model: a .urdf or .sdf file, or a package:// URL")
    new.add_argument("--package", action="append", default=[], metavar="NAME=FOLDER",
                     help="a package the model's package:// URLs name (repeatable; "
                          "default: found among the installed Python distributions)")
    new.add_argument("--out", dest="out_file", required=True,
                     help="the description file to write (.yaml)")
    tune = robot_commands.add_parser(
        "tune", parents=[common], help="search step period, step length, CoM height and "
                                       "leg gains by short walks; write the best back")
    tune.add_argument("robot", help="a description file drafted by 'robots new' (.yaml)")
    tune.add_argument("--steps", type=_worker_count, default=4,
                      help="steps of each trial walk (default 4)")
    tune.add_argument("--budget", type=_worker_count, default=24,
                      help="the most trial walks (default 24)")

    sweep = command("sweep", _run_sweep, "run a campaign of walks over scenario fields on "
                                         "Dask (a local cluster or --scheduler); resumable")
    sweep.add_argument("campaign",
                       help="campaign YAML file (see drake_walk/config/campaigns/)")
    sweep.add_argument("--out", required=True,
                       help="sweep folder: finished trials are kept there and a rerun "
                            "runs only the missing ones")
    sweep.add_argument("--workers", type=_worker_count,
                       help="local worker processes (default: one per core)")
    sweep.add_argument("--scheduler",
                       help="tcp://HOST:PORT of a running Dask scheduler to use "
                            "instead of a local cluster")
    return parser


def _print_model_warnings() -> None:
    """The models' held-back parser warnings, one line each, once a run has succeeded
    (a refused input or a failed run gets its one line alone)."""
    from drake_walk.robots.model_loading import parser_warning_summary

    for line in parser_warning_summary():
        print(f"drake-walk: {line}", file=sys.stderr)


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
        from drake_walk.runs.output_folder import signals_held
        with signals_held():  # a signal now would only reach pydrake's own init, which
            import pydrake.common  # noqa: F401  logs it as a CRITICAL error: it waits
        from drake_walk.robots.model_loading import VERBOSE_ENV, forget_parser_warnings
        forget_parser_warnings()  # what earlier calls in this process loaded is theirs
        if args.verbose:
            os.environ[VERBOSE_ENV] = "1"  # campaign workers inherit it
        try:
            if getattr(args, "out", None) == "":
                raise InputError("--out '': the name is empty; name a folder "
                                 "(e.g. --out results)")
            if getattr(args, "out", None) is not None:
                from drake_walk.runs.output_folder import check_output_dir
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
        _print_model_warnings()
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
