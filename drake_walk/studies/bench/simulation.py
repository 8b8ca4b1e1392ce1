"""Part 3 of `drake-walk bench`: the walking diagram's real-time factor vs the plant's.

All diagrams simulate the same plant: the scenario's MultibodyPlantConfig (time step,
discrete contact approximation, contact model), the same ground and the same joint
servos (`drake_walk.plant.add_simulated_robot`), from the nominal posture at rest,
under the scenario's SimulatorConfig.

- plant alone: the servos' desired state fixed at the nominal posture (a
  ConstantVectorSource), so the robot stands;
- walking: `build_walk_diagram(scenario, stepped=True)` (planners, controller,
  resolver, estimators around the same plant), the controller and the robot stepped
  apart as every command runs them (drake_walk.builders.stepping), simulated over its
  first seconds;
- walking, one diagram: the same blocks built as the one Diagram
  (`build_walk_diagram(scenario)`), the controller's Python asked for witness functions
  after every plant step: the "before" of the stepping in the same run;
- plant alone, replaying the walk (`plant_replay`): the plant alone fed, by C++
  TrajectorySources, the servo command and feed-forward torques that one run of the
  walking diagram gave it at every plant step. It repeats the walk (checked: the
  floating base within REPLAY_TOLERANCE of the walk's), so it measures the plant's own
  cost of the walk, a harder contact problem than standing; the walking diagram's
  ratio to it is what the controllers cost on top, and its ratio to the plant standing
  bounds the issue's ratio from above.
  If the walking diagram cannot be built, the dance diagram
  (`dancing.build_dance_diagram(scenario, compensate=True)`) stands in, and
  walking_real_time_factor is null with a note saying why.

Each round simulates every diagram over the same span on a fresh Simulator of the
already-built diagram, all advanced in turns of CHUNK simulated seconds (`chunked_runs`:
plant, replay, walking, reference, then back in reverse order, ...), so that a change in
the machine's load hits all alike and their ratios hold on a shared machine. Only
AdvanceTo is timed, by the wall clock and by the process's CPU time (less sensitive to
other work on the machine); the real-time factor is simulated time over that time. The
whole default walk (all its steps) is also timed (twice at most) the same way, with its
replay and the plant standing. The per-system profile (`tick_profile`) says what each
Python block costs per control tick, and how much of it is Drake calls, numpy calls and
Python.
"""

import os
import time

import numpy as np

from drake_walk.builders.dance import build_dance_diagram
from drake_walk.builders.walk import build_walk_diagram
from drake_walk.studies.bench.common import (
    fmt_number,
    fmt_spread,
    met_text,
    paired_ratio,
    summary,
    target,
)
from drake_walk.studies.bench.plant_replay import (
    build_plant_replay,
    record_plant_inputs,
    replay_deviation,
)
from drake_walk.studies.bench.tick_profile import run_tick_profile
from drake_walk.builders.stepping import make_loop_simulator
from drake_walk.plant import build_standing_plant
from drake_walk.config.scenario import Scenario

RATIO_TARGET = 0.6
REAL_TIME_TARGET = 4.0  # the whole default walk, on one core
# The whole default walk's rate over the plant alone replaying it (CPU time): what the
# controller may cost on top of the plant's own work.
REPLAY_RATIO_TARGET = 0.75
FALL_DEVIATION = 0.15  # [m] of body center height: a fallen robot makes other contact work
# [m] The replay reproduces the walk when the floating base stays this close to the
# walk's at every plant step: the same plant fed the same inputs repeats the walk's
# arithmetic, so anything above round-off means the replay is not the walk.
REPLAY_TOLERANCE = 1e-9
# [s] simulated per turn when diagrams are timed together (chunked_runs).
CHUNK = 0.1


def build_plant_only(scenario: Scenario):
    """(diagram, plant, initial_q): the simulated robot with its servos holding the
    nominal posture (`drake_walk.plant.build_standing_plant`)."""
    standing = build_standing_plant(
        scenario.robot_description(), scenario.servo_gains(), scenario.plant,
        scenario.gait.com_height, scenario.gait.half_step_width, scenario.ground)
    return standing.diagram, standing.sim.plant, standing.initial_q


def _reason(error: Exception) -> str:
    text = str(error).splitlines()[0] if str(error) else ""
    return f"{type(error).__name__}: {text}"


def build_controlled(scenario: Scenario, stepped: bool = True) -> dict:
    """The walking diagram (`stepped`: its parts apart, a SteppedLoop), or the dance
    diagram as a stand-in (with the reason)."""
    try:
        walk = build_walk_diagram(scenario, stepped=stepped)
        return dict(kind="walking", diagram=walk.diagram, plant=walk.plant,
                    initial_q=walk.initial_q, duration=walk.duration, note="")
    except Exception as e:  # the walking diagram is work in progress: say so, go on
        return build_stand_in(scenario, _reason(e))


def build_stand_in(scenario: Scenario, reason: str, stepped: bool = True) -> dict:
    """The dance diagram, standing in for a walking diagram that does not run."""
    dance = build_dance_diagram(scenario, compensate=True, stepped=stepped)
    one = build_dance_diagram(scenario, compensate=True) if stepped else dance
    return dict(kind="dance", diagram=dance.diagram, plant=dance.plant,
                one_diagram=dict(diagram=one.diagram, plant=one.plant,
                                 initial_q=one.initial_q),
                initial_q=dance.initial_q,
                duration=scenario.dance.start_time + scenario.dance.duration,
                note=f"walking diagram unavailable ({reason}); the dance diagram stands "
                     f"in, walking_real_time_factor is null")


def _simulator(diagram, plant, q0, scenario: Scenario):
    simulator = make_loop_simulator(diagram, plant, q0, scenario.simulator,
                                    scenario.ground)
    simulator.Initialize()
    return simulator


def _body_center_height(plant, simulator) -> float:
    """The height [m] of the plant's floating base (the robot's body center)."""
    context = plant.GetMyContextFromRoot(simulator.get_context())
    (body_center,) = plant.GetFloatingBaseBodies()
    return float(plant.get_body(body_center).EvalPoseInWorld(context).translation()[2])


def timed_run(diagram, plant, q0, duration: float, scenario: Scenario) -> dict:
    """Simulates `duration` seconds; wall time of AdvanceTo only."""
    simulator = _simulator(diagram, plant, q0, scenario)
    start_height = _body_center_height(plant, simulator)
    start_cpu = time.process_time()
    start = time.perf_counter()
    simulator.AdvanceTo(duration)
    wall = time.perf_counter() - start
    cpu = time.process_time() - start_cpu
    end_height = _body_center_height(plant, simulator)
    return dict(sim_s=float(simulator.get_context().get_time()), wall_s=wall, cpu_s=cpu,
                body_center_height_change_m=end_height - start_height)


def _plant_replay(controlled: dict, settings, scenario: Scenario, duration: float,
                  one_diagram: dict | None = None) -> dict:
    """The plant alone replaying one run of the controlled diagram (plant_replay): over
    the whole walk if it is timed, else over `duration`; and how well it reproduces
    the run (replay_deviation). The plant's inputs at every plant step are recorded
    from `one_diagram`, the same loop as one Diagram (the stepped run is the same run,
    tests/test_stepping.py), else from `controlled`."""
    whole = controlled["kind"] == "walking" and settings.sim_whole_walk
    recorded_s = controlled["duration"] if whole else duration
    diagram, plant, q0 = _diagram_of(one_diagram or controlled.get("one_diagram")
                                     or controlled)
    recording = record_plant_inputs(diagram, plant, q0, recorded_s, scenario)
    replay_diagram, replay_plant = build_plant_replay(scenario, recording)
    check = replay_deviation(scenario, recording, q0, (replay_diagram, replay_plant))
    check["reproduces"] = (check["max_base_position_deviation_m"]
                           <= REPLAY_TOLERANCE)
    return dict(diagram=(replay_diagram, replay_plant, q0), check=check,
                recorded_s=recorded_s,
                has_feedforward=recording.actuation is not None)


def _alternating_runs(diagrams: dict, settings, scenario: Scenario, duration: float):
    """settings.sim_repeats rounds of chunked_runs: per diagram, one run a round."""
    runs = {name: [] for name in diagrams}
    for _ in range(max(1, settings.sim_repeats)):
        for name, run in chunked_runs(diagrams, duration, scenario).items():
            runs[name].append(run)
    return runs


def chunked_runs(diagrams: dict, duration: float, scenario: Scenario,
                 chunk: float = CHUNK) -> dict:
    """Each diagram simulated over the same `duration`, all advanced in turn by `chunk`
    simulated seconds (the order reversed each chunk), so that a change in the
    machine's load hits all alike; per diagram, the summed AdvanceTo times, as
    timed_run gives them."""
    simulators = {name: _simulator(*diagram, scenario)
                  for name, diagram in diagrams.items()}
    starts = {name: _body_center_height(diagrams[name][1], simulator)
              for name, simulator in simulators.items()}
    wall = dict.fromkeys(simulators, 0.0)
    cpu = dict.fromkeys(simulators, 0.0)
    order, t = list(simulators), 0.0
    while t < duration:
        t = min(duration, t + chunk)
        for name in order:
            start_cpu, start = time.process_time(), time.perf_counter()
            simulators[name].AdvanceTo(t)
            wall[name] += time.perf_counter() - start
            cpu[name] += time.process_time() - start_cpu
        order.reverse()
    return {name: dict(
        sim_s=float(simulator.get_context().get_time()), wall_s=wall[name],
        cpu_s=cpu[name], body_center_height_change_m=_body_center_height(
            diagrams[name][1], simulator) - starts[name])
        for name, simulator in simulators.items()}


def _whole_ratio(numerator: list, denominator: list) -> float:
    """The median over rounds of the rate ratio (CPU time) of two chunked runs."""
    return float(np.median([b["cpu_s"] / a["cpu_s"]
                            for a, b in zip(numerator, denominator)]))


def _diagram_of(controlled: dict):
    return controlled["diagram"], controlled["plant"], controlled["initial_q"]


def _rates(runs: list, clock: str) -> list:
    return [r["sim_s"] / r[clock] for r in runs]


def run_simulation(settings, scenario: Scenario | None = None) -> dict:
    """Part 3: headline keys, targets, details, and its Markdown; on the scenario's
    robot (default: the default scenario)."""
    scenario = Scenario() if scenario is None else scenario
    load_before = list(os.getloadavg())
    plant_only = build_plant_only(scenario)
    controlled = build_controlled(scenario)
    reference = (build_controlled(scenario, stepped=False)
                 if controlled["kind"] == "walking" else None)
    diagrams = {"plant_only": plant_only, "controlled": _diagram_of(controlled)}
    if reference is not None and reference["kind"] == "walking":
        diagrams["reference"] = _diagram_of(reference)
    duration = min(settings.sim_duration, controlled["duration"])
    try:
        replay = _plant_replay(controlled, settings, scenario, duration,
                               reference if "reference" in diagrams else None)
        diagrams["plant_replay"] = replay["diagram"]
        runs = _alternating_runs(diagrams, settings, scenario, duration)
    except Exception as e:  # a walking diagram that builds but does not run
        if controlled["kind"] != "walking":
            raise
        controlled = build_stand_in(scenario, _reason(e))
        diagrams = {"plant_only": plant_only, "controlled": _diagram_of(controlled)}
        duration = min(settings.sim_duration, controlled["duration"])
        replay = _plant_replay(controlled, settings, scenario, duration)
        diagrams["plant_replay"] = replay["diagram"]
        runs = _alternating_runs(diagrams, settings, scenario, duration)
    is_walking = controlled["kind"] == "walking"
    rtf = {clock: {name: _rates(rs, clock) for name, rs in runs.items()}
           for clock in ("wall_s", "cpu_s")}
    rtf_summary = {clock: {name: summary(values) for name, values in rates.items()}
                   for clock, rates in rtf.items()}
    ratio = {clock: {name: paired_ratio(rates[name], rates["plant_only"])
                     for name in rates if name != "plant_only"}
             for clock, rates in rtf.items()}
    fell = {name: any(abs(r["body_center_height_change_m"]) > FALL_DEVIATION for r in rs)
            for name, rs in runs.items()}
    # The walking diagram against the plant alone replaying it: paired rounds.
    replay_ratio = {clock: paired_ratio(rates["controlled"], rates["plant_replay"])
                    for clock, rates in rtf.items()}
    whole = whole_replay = whole_plant_only = None
    if is_walking and settings.sim_whole_walk:
        whole, whole_replay, whole_plant_only = [], [], []
        for _ in range(max(1, min(2, settings.sim_repeats))):
            rounds = chunked_runs(
                {name: diagrams[name] for name in ("controlled", "plant_replay",
                                                   "plant_only")},
                controlled["duration"], scenario)
            whole.append(rounds["controlled"])
            whole_replay.append(rounds["plant_replay"])
            whole_plant_only.append(rounds["plant_only"])
    walking_rtf = rtf_summary["wall_s"]["controlled"]["median"] if is_walking else None
    has_reference = "reference" in ratio["wall_s"]

    def median(clock, name, table):
        return table[clock][name]["median"] if name in table[clock] else None

    headline = dict(
        walking_real_time_factor=walking_rtf,
        plant_only_real_time_factor=rtf_summary["wall_s"]["plant_only"]["median"],
        walking_to_plant_only_rtf_ratio=(
            ratio["wall_s"]["controlled"]["median"] if is_walking else None),
        walking_to_plant_only_cpu_ratio=(
            ratio["cpu_s"]["controlled"]["median"] if is_walking else None),
        reference_walking_real_time_factor=median("wall_s", "reference", rtf_summary),
        reference_walking_to_plant_only_rtf_ratio=median("wall_s", "reference", ratio),
        reference_walking_to_plant_only_cpu_ratio=median("cpu_s", "reference", ratio),
        default_walk_real_time_factor=(
            float(np.median([r["sim_s"] / r["wall_s"] for r in whole])) if whole else None),
        default_walk_cpu_real_time_factor=(
            float(np.median([r["sim_s"] / r["cpu_s"] for r in whole])) if whole else None),
        plant_replay_real_time_factor=rtf_summary["wall_s"]["plant_replay"]["median"],
        plant_replay_to_plant_only_rtf_ratio=ratio["wall_s"]["plant_replay"]["median"],
        plant_replay_to_plant_only_cpu_ratio=ratio["cpu_s"]["plant_replay"]["median"],
        walking_to_plant_replay_rtf_ratio=(
            replay_ratio["wall_s"]["median"] if is_walking else None),
        walking_to_plant_replay_cpu_ratio=(
            replay_ratio["cpu_s"]["median"] if is_walking else None),
        default_walk_plant_replay_real_time_factor=(
            float(np.median([r["sim_s"] / r["wall_s"] for r in whole_replay]))
            if whole_replay else None),
        default_walk_plant_replay_cpu_real_time_factor=(
            float(np.median([r["sim_s"] / r["cpu_s"] for r in whole_replay]))
            if whole_replay else None),
        plant_replay_max_base_deviation_m=replay["check"]["max_base_position_deviation_m"],
        default_walk_plant_replay_to_plant_only_cpu_ratio=(
            _whole_ratio(whole_replay, whole_plant_only) if whole else None),
        default_walk_to_plant_replay_cpu_ratio=(
            _whole_ratio(whole, whole_replay) if whole else None),
        default_walk_to_plant_only_cpu_ratio=(
            _whole_ratio(whole, whole_plant_only) if whole else None),
        simulation_stand_in=None if is_walking else controlled["kind"],
    )
    note = controlled["note"]
    targets = [
        target("walking diagram real-time factor / plant alone",
               headline["walking_to_plant_only_rtf_ratio"], RATIO_TARGET, "min", "x",
               note),
        target("default 10-step walk real-time factor",
               headline["default_walk_real_time_factor"], REAL_TIME_TARGET, "min", "x",
               note or ("" if whole else "not timed (--quick)")),
        target("default walk / plant alone replaying it (CPU time)",
               headline["default_walk_to_plant_replay_cpu_ratio"], REPLAY_RATIO_TARGET,
               "min", "x", note or ("" if whole else "not timed (--quick)")),
    ]
    profile_duration = min(settings.sim_profile_duration, duration)
    profiles = {"controlled": run_tick_profile(*diagrams["controlled"], profile_duration,
                                               scenario)}
    if has_reference:
        profiles["reference"] = run_tick_profile(*diagrams["reference"], profile_duration,
                                                 scenario)
    load_after = list(os.getloadavg())
    details = dict(
        controlled_diagram=controlled["kind"], note=note,
        method=dict(
            plant=f"time_step {scenario.plant.time_step} s, "
                  f"{scenario.plant.discrete_contact_approximation}, "
                  f"{scenario.plant.contact_model} contact; same servos and ground",
            plant_only="servos' desired state fixed at the nominal posture",
            controlled=f"{controlled['kind']} diagram as built by drake_walk "
                       f"({controlled['diagram'].get_name()}, controller and robot stepped apart)",
            reference="the same walking loop built as one Diagram",
            plant_replay=f"the plant alone, its servo command"
                         f"{' and feed-forward torques' if replay['has_feedforward'] else ''}"
                         f" replayed from one run of the {controlled['kind']} diagram "
                         f"({replay['recorded_s']:g} s) by TrajectorySources "
                         "(zero-order hold, one value per plant step)",
            runs=f"{len(runs['plant_only'])} rounds of {duration:g} s each, fresh "
                 f"Simulators, all advanced in turns of {CHUNK:g} s (chunked_runs), "
                 "AdvanceTo timed (wall clock and CPU time)",
            control_period_s=scenario.control_period),
        load_average_before=load_before, load_average_after=load_after,
        simulated_s_per_run=duration,
        real_time_factor=rtf_summary["wall_s"], cpu_real_time_factor=rtf_summary["cpu_s"],
        ratio_to_plant_only=ratio["wall_s"], cpu_ratio_to_plant_only=ratio["cpu_s"],
        ratio_to_plant_replay=replay_ratio["wall_s"],
        cpu_ratio_to_plant_replay=replay_ratio["cpu_s"],
        plant_replay_check=replay["check"],
        whole_walk=whole, whole_walk_plant_replay=whole_replay,
        whole_walk_plant_only=whole_plant_only, runs=runs, fell=fell,
        profiles=profiles)
    return dict(headline=headline, targets=targets, details=details,
                summary_rows=_summary_rows(controlled["kind"], rtf_summary, ratio,
                                           headline, targets, replay_ratio),
                markdown=_markdown(controlled, duration, rtf_summary, ratio, fell,
                                   headline, profiles, scenario, load_before, load_after,
                                   replay, replay_ratio))


def _summary_rows(kind, rtf, ratio, headline, targets, replay_ratio) -> list[str]:
    label = "walking" if kind == "walking" else f"{kind} (stand-in for walking)"
    wall = rtf["wall_s"]
    reference = ratio["wall_s"].get("reference")
    return [
        f"| real-time factor: {label} vs plant alone | {fmt_spread(wall['controlled'])} | "
        f"plant alone {fmt_spread(wall['plant_only'])}"
        + (f"; reference blocks {fmt_number(reference['median'])}x the rate"
           if reference else "") + " | "
        f"{fmt_number(ratio['wall_s']['controlled']['median'])}x the rate (CPU time: "
        f"{fmt_number(ratio['cpu_s']['controlled']['median'])}x) | >= 0.6x | "
        f"{met_text(targets[0]['met'])} |",
        f"| real-time factor: default 10-step walk, whole | "
        f"{fmt_number(headline['default_walk_real_time_factor'])} (CPU time: "
        f"{fmt_number(headline['default_walk_cpu_real_time_factor'])}) | - | - | "
        f">= {REAL_TIME_TARGET:g}x real time | {met_text(targets[1]['met'])} |",
        f"| real-time factor: {label} vs the plant alone replaying it (the bound) | "
        f"{fmt_spread(wall['controlled'])} | plant replaying the walk "
        f"{fmt_spread(wall['plant_replay'])} ("
        f"{fmt_number(ratio['wall_s']['plant_replay']['median'])}x the plant standing); "
        f"whole walk replayed "
        f"{fmt_number(headline['default_walk_plant_replay_real_time_factor'])}x real time"
        f" | {fmt_number(replay_ratio['wall_s']['median'])}x the rate (CPU time: "
        f"{fmt_number(replay_ratio['cpu_s']['median'])}x) | - | - |",
    ]


def _noun(kind: str) -> str:
    """"walk" for the walking diagram's run, else the kind ("dance")."""
    return "walk" if kind == "walking" else kind


def _replay_markdown(kind, duration, period, replay, ratio, replay_ratio,
                     headline) -> list[str]:
    """What the plant alone replaying the walk shows: the walking diagram's cost on top
    of the plant doing the same work, and the bound it puts on the issue's targets."""
    check = replay["check"]
    run = _noun(kind)
    inputs = "servo command" + (" and feed-forward torques" if replay["has_feedforward"]
                                else "")
    whole = headline["default_walk_plant_replay_cpu_real_time_factor"]
    lines = [
        f"**The plant alone, replaying the {run}.** One run "
        f"of the {kind} diagram ({replay['recorded_s']:g} simulated s) recorded the "
        f"plant's {inputs} at every plant step; the same plant, ground and servos then "
        "ran alone, those inputs fed by TrajectorySources (zero-order hold, one value "
        "per plant step, no Python). "
        + (f"It reproduces the {run}: the floating base stays within "
           f"{fmt_number(check['max_base_position_deviation_m'])} m of the "
           f"{run}'s at every one of {check['plant_steps']} plant steps (tolerance "
           f"{REPLAY_TOLERANCE:g} m), the servo command within "
           f"{fmt_number(check['max_servo_command_difference'])}; body center height "
           f"change {fmt_number(check['replay_height_change_m'])} m (the {run}: "
           f"{fmt_number(check['walk_height_change_m'])} m)."
           if check["reproduces"] else
           f"It does NOT reproduce the {run}: the floating base ends up to "
           f"{fmt_number(check['max_base_position_deviation_m'])} m away (tolerance "
           f"{REPLAY_TOLERANCE:g} m), so its figures below are not the walk's plant."),
        "",
        f"In the timed rounds (the first {duration:g} simulated s) the plant doing the {run}'s "
        f"work runs at {fmt_spread(ratio['wall_s']['plant_replay'])}x the rate of the "
        "plant standing (CPU time "
        f"{fmt_spread(ratio['cpu_s']['plant_replay'])}x), and the {kind} diagram at "
        f"{fmt_spread(replay_ratio['wall_s'])}x the rate of the replay (CPU time "
        f"{fmt_spread(replay_ratio['cpu_s'])}x): that is what the controllers, "
        "estimators, loggers and Drake's framework around them cost on top of the plant "
        "doing the same work.",
    ]
    if whole is not None:
        bound = headline["default_walk_plant_replay_to_plant_only_cpu_ratio"]
        # CPU us per control tick over the whole walk, from the chunked rounds.
        replay_us = 1e6 * period / whole
        walk_us = 1e6 * period / headline["default_walk_cpu_real_time_factor"]
        standing_us = replay_us * bound
        ratio_allows = standing_us / RATIO_TARGET
        real_time_allows = 1e6 * period / REAL_TIME_TARGET
        lines += [
            "",
            "Over the whole walk (walk, replay and plant standing advanced in turns of "
            f"{CHUNK:g} simulated s, so the machine's load hits all alike; "
            f"CPU time): the plant alone replaying it runs at {fmt_number(whole)}x"
            f" real time, {fmt_number(bound)}x the rate of the plant standing; the walk "
            f"at {fmt_number(headline['default_walk_to_plant_replay_cpu_ratio'])}x the "
            "replay's rate and "
            f"{fmt_number(headline['default_walk_to_plant_only_cpu_ratio'])}x the "
            "standing plant's. Per control tick: the plant standing "
            f"{fmt_number(standing_us)} us, the plant doing the walk "
            f"{fmt_number(replay_us)} us, the walk {fmt_number(walk_us)} us, i.e. "
            f"{fmt_number(walk_us - replay_us)} us for the controllers, estimators, "
            "loggers and the framework. With controllers that cost nothing the issue's "
            f"ratio (to the plant standing) would be {fmt_number(bound)}x, so the "
            f"{RATIO_TARGET:g}x target "
            + ("is above even that bound." if bound < RATIO_TARGET else
               f"allows {fmt_number(ratio_allows)} us a tick: "
               f"{fmt_number(ratio_allows - replay_us)} us on top of the walking "
               "plant's.")
            + f" The {REAL_TIME_TARGET:g}x real-time target allows "
            f"{fmt_number(real_time_allows)} us a tick: "
            + ("less than the plant alone takes to do the walk, on this machine now."
               if whole < REAL_TIME_TARGET else
               f"{fmt_number(real_time_allows - replay_us)} us on top of the walking "
               "plant's.")]
    return lines


_PROFILE_NOTE = (
    "Per Python system, per control tick: calls (a span: Drake calling the system's "
    "Python back, an output, an update or a cache entry), microseconds (the median span "
    "times the number of spans, robust to the run being descheduled) and their split "
    "into Drake calls (pybind11 methods), numpy calls (numpy's functions and array "
    "methods; arithmetic through operators counts as Python) and Python. Measured "
    "under a sys.setprofile tracer with its own time and its per-event cost taken "
    "out; what it cannot take out (about {bias:.2g} us per Python or C call, "
    "removed as a calibrated average) makes these upper bounds of the unprofiled "
    "cost. Systems that are Drake primitives do not appear: they run no Python.")


def _profile_table(profile: dict) -> list[str]:
    lines = ["| system | calls per tick | us per tick | Drake | numpy | Python | "
             "per callback: calls x median us |",
             "| --- | --- | --- | --- | --- | --- | --- |"]
    for row in profile["systems"]:
        callbacks = ", ".join(
            f"{name} {c['calls_per_tick']:.3g} x {fmt_number(c['median_us_per_call'])}"
            for name, c in row["callbacks"].items())
        lines.append(
            f"| {row['system']} | {row['calls_per_tick']:.3g} | "
            f"{fmt_number(row['us_per_tick'])} | {fmt_number(row['drake_us_per_tick'])} | "
            f"{fmt_number(row['numpy_us_per_tick'])} | "
            f"{fmt_number(row['python_us_per_tick'])} | {callbacks} |")
    lines.append(f"| all Python systems | | {fmt_number(profile['systems_us_per_tick'])} "
                 "| | | | |")
    return lines


def _markdown(controlled, duration, rtf, ratio, fell, headline, profiles, scenario,
              load_before, load_after, replay, replay_ratio) -> list[str]:
    kind = controlled["kind"]
    wall, cpu = rtf["wall_s"], rtf["cpu_s"]
    lines = [
        "## 3. Simulation: the walking diagram against the plant alone",
        "",
        f"Same plant ({scenario.plant.time_step} s step, "
        f"{scenario.plant.discrete_contact_approximation}, "
        f"{scenario.plant.contact_model} contact), ground and servos; the plant alone "
        f"holds the nominal posture. Rounds of {duration:g} simulated s, every diagram "
        f"advanced in turns of {CHUNK:g} s so that the machine's load hits all alike, "
        "AdvanceTo timed by the wall clock and by CPU time. Load average (1, 5, 15 min) "
        f"before this part: {', '.join(f'{x:.2f}' for x in load_before)}; after: "
        f"{', '.join(f'{x:.2f}' for x in load_after)}.",
    ]
    if controlled["note"]:
        lines += ["", f"Note: {controlled['note']}."]
    names = [("plant_only", "plant alone"),
             ("plant_replay", f"plant alone, replaying the {_noun(kind)}"),
             ("controlled", f"{kind} (stepped)"),
             ("reference", f"{kind} (one Diagram)")]
    lines += [
        "",
        "| diagram | real-time factor (wall) | ratio to plant alone (wall) | "
        "real-time factor (CPU) | ratio to plant alone (CPU) | fell? |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for name, label in names:
        if name not in wall:
            continue
        lines.append(
            f"| {label} | {fmt_spread(wall[name])} | "
            f"{fmt_spread(ratio['wall_s'].get(name)) if name != 'plant_only' else '1'} | "
            f"{fmt_spread(cpu[name])} | "
            f"{fmt_spread(ratio['cpu_s'].get(name)) if name != 'plant_only' else '1'} | "
            f"{'yes' if fell[name] else 'no'} |")
    if headline["default_walk_real_time_factor"] is not None:
        lines += ["", f"The whole default walk ({controlled['duration']:g} simulated s, "
                      "stepped): real-time factor "
                      f"{fmt_number(headline['default_walk_real_time_factor'])} by the "
                      "wall clock, "
                      f"{fmt_number(headline['default_walk_cpu_real_time_factor'])} by "
                      "CPU time; the plant alone replaying it: "
                      f"{fmt_number(headline['default_walk_plant_replay_real_time_factor'])}"
                      " by the wall clock, "
                      f"{fmt_number(headline['default_walk_plant_replay_cpu_real_time_factor'])}"
                      " by CPU time."]
    lines += ["", *_replay_markdown(kind, duration, scenario.control_period, replay,
                                    ratio, replay_ratio, headline)]
    period_us = 1e6 * scenario.control_period
    plant_us = period_us / wall["plant_only"]["median"]
    lines += [
        "",
        f"Per control tick ({period_us / 1e3:g} ms simulated) the plant alone takes "
        f"{fmt_number(plant_us)} us of wall time; "
        + "; ".join(f"the {label} {fmt_number(period_us / wall[name]['median'])} us"
                    for name, label in names[1:] if name in wall)
        + f". The ratio target allows {fmt_number(plant_us / RATIO_TARGET)} us, i.e. "
          f"{fmt_number(plant_us * (1 / RATIO_TARGET - 1))} us on top of the plant.",
    ]
    for name, label in names[2:]:
        if name not in profiles:
            continue
        profile = profiles[name]
        lines += ["", f"### Per-system profile: {label}", "",
                  f"{profile['simulated_s']:g} simulated s "
                  f"({profile['control_ticks']:.0f} control ticks). "
                  + _PROFILE_NOTE.format(bias=profile["event_bias_us"]), "",
                  *_profile_table(profile), "",
                  f"Under the tracer the run took {fmt_number(profile['profiled_cpu_us_per_tick'])}"
                  f" us of CPU time per tick; what the Python systems do not take of it "
                  "is Drake's C++ between them (the plant's step, the framework) and the "
                  "tracer's overhead."]
    return lines
