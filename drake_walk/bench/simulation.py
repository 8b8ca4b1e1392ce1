"""Part 3 of `drake-walk bench`: the walking diagram's real-time factor vs the plant's.

Both diagrams simulate the same plant: the scenario's MultibodyPlantConfig (time step,
discrete contact approximation, contact model), the same ground and the same joint
servos (`drake_walk.plant.add_simulated_robot`), from the nominal posture at rest,
under the scenario's SimulatorConfig.

- plant alone: the servos' desired state fixed at the nominal posture (a
  ConstantVectorSource), so the robot stands;
- walking: `walking.build_walk_diagram(scenario)` (planners, controller, resolver,
  estimators and loggers around the same plant), simulated over its first seconds.
  If that diagram cannot be built, the dance diagram
  (`dancing.build_dance_diagram(scenario, compensate=True)`) stands in, and
  walking_real_time_factor is null with a note saying why.

The runs alternate (plant, walking, plant, walking, ...); each is a fresh Simulator on
the already-built diagram, and only AdvanceTo is timed. The real-time factor is
simulated time over wall time. The profile (cProfile over one run of the controlled
diagram) separates Drake's own C++ work (AdvanceTo's own time: the plant's discrete
update, contact solver, diagram bookkeeping) from the Python systems' calcs and
updates, with calls per control tick, which shows what runs more often than needed.
"""

import cProfile
import pstats
import time
from pathlib import Path

import numpy as np
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from drake_walk.apps.dance import build_dance_diagram
from drake_walk.apps.walk import build_walk_diagram
from drake_walk.bench.common import (
    fmt_number,
    fmt_spread,
    met_text,
    paired_ratio,
    summary,
    target,
)
from drake_walk.plant import add_simulated_robot
from drake_walk.robots import make_robot_plant, nominal_posture
from drake_walk.scenario import Scenario

RATIO_TARGET = 0.6
REAL_TIME_TARGET = 2.0
FALL_DEVIATION = 0.15  # [m] of body center height: a fallen robot makes other contact work
PROFILE_ROWS = 14


def build_plant_only(scenario: Scenario):
    """(diagram, plant, initial_q): the simulated robot with its servos holding the
    nominal posture."""
    description = scenario.robot_description()
    builder = DiagramBuilder()
    sim = add_simulated_robot(builder, scenario, description)
    sim.plant.set_name("plant")
    _, model = make_robot_plant(description)
    q0 = nominal_posture(model, scenario.gait.com_height, scenario.gait.half_step_width)
    actuated = sim.actuated_v_indices()
    # Revolute joints: a joint's position index is its velocity index + 1 (quaternion).
    desired = np.concatenate([q0[actuated + 1], np.zeros(len(actuated))])
    source = builder.AddNamedSystem("nominal_posture", ConstantVectorSource(desired))
    builder.Connect(source.get_output_port(), sim.desired_state_input())
    diagram = builder.Build()
    diagram.set_name("plant_only")
    return diagram, sim.plant, q0


def _reason(error: Exception) -> str:
    text = str(error).splitlines()[0] if str(error) else ""
    return f"{type(error).__name__}: {text}"


def build_controlled(scenario: Scenario) -> dict:
    """The walking diagram, or the dance diagram as a stand-in (with the reason)."""
    try:
        walk = build_walk_diagram(scenario)
        return dict(kind="walking", diagram=walk.diagram, plant=walk.plant,
                    initial_q=walk.initial_q, duration=walk.duration, note="")
    except Exception as e:  # the walking diagram is work in progress: say so, go on
        return build_stand_in(scenario, _reason(e))


def build_stand_in(scenario: Scenario, reason: str) -> dict:
    """The dance diagram, standing in for a walking diagram that does not run."""
    dance = build_dance_diagram(scenario, compensate=True)
    return dict(kind="dance", diagram=dance.diagram, plant=dance.plant,
                initial_q=dance.initial_q,
                duration=scenario.dance.start_time + scenario.dance.duration,
                note=f"walking diagram unavailable ({reason}); the dance diagram stands "
                     f"in, walking_real_time_factor is null")


def _simulator(diagram, plant, q0, scenario: Scenario) -> Simulator:
    simulator = Simulator(diagram)
    ApplySimulatorConfig(scenario.simulator, simulator)
    plant.SetPositions(plant.GetMyMutableContextFromRoot(simulator.get_mutable_context()),
                       q0)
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


def profile_run(diagram, plant, q0, duration: float, scenario: Scenario) -> dict:
    """cProfile over one run: Drake's C++ share, Python by module, and the top functions
    by own time (with calls per control tick)."""
    simulator = _simulator(diagram, plant, q0, scenario)
    profiler = cProfile.Profile()
    profiler.enable()
    simulator.AdvanceTo(duration)
    profiler.disable()
    stats = pstats.Stats(profiler)
    total = max(stats.total_tt, 1e-12)
    ticks = duration / scenario.control_period
    rows, modules, drake_cpp = [], {}, 0.0
    for (file, line, name), (_, calls, own, cumulative, _) in stats.stats.items():
        if file == "~" and "AdvanceTo" in name:
            drake_cpp += own
            continue
        module = _module_of(file, name)
        modules[module] = modules.get(module, 0.0) + own
        rows.append((own, calls, cumulative, module, f"{Path(file).name}:{line} {name}"
                     if file != "~" else name))
    rows.sort(reverse=True)
    return dict(
        simulated_s=duration, wall_s=total, control_ticks=ticks,
        drake_cpp_share=drake_cpp / total, drake_cpp_ms_per_tick=1e3 * drake_cpp / ticks,
        python_share=1.0 - drake_cpp / total,
        python_ms_per_tick=1e3 * (total - drake_cpp) / ticks,
        modules=sorted(({"module": m, "share": t / total, "ms_per_tick": 1e3 * t / ticks}
                        for m, t in modules.items()), key=lambda r: -r["share"])[:10],
        top=[dict(function=label, module=module, calls_per_tick=calls / ticks,
                  own_ms_per_tick=1e3 * own / ticks,
                  cumulative_ms_per_tick=1e3 * cumulative / ticks, share=own / total)
             for own, calls, cumulative, module, label in rows[:PROFILE_ROWS]])


def _module_of(file: str, name: str) -> str:
    if file == "~":
        text = name.strip("<>")
        for prefix in ("built-in method ", "method "):
            if text.startswith(prefix):
                text = text[len(prefix):]
        return text.split(".")[0] if "." in text else "builtins"
    parts = Path(file).parts
    if "drake_walk" in parts:
        return "drake_walk/" + parts[-1]
    if "site-packages" in parts:
        return parts[parts.index("site-packages") + 1]
    return Path(file).name


def _alternating_runs(plant_only, controlled: dict, settings, scenario: Scenario):
    duration = min(settings.sim_duration, controlled["duration"])
    runs = {"plant_only": [], "controlled": []}
    for _ in range(max(1, settings.sim_repeats)):
        runs["plant_only"].append(timed_run(*plant_only, duration, scenario))
        runs["controlled"].append(timed_run(
            controlled["diagram"], controlled["plant"], controlled["initial_q"], duration,
            scenario))
    return duration, runs


def run_simulation(settings) -> dict:
    """Part 3: headline keys, targets, details, and its Markdown."""
    scenario = Scenario()
    plant_only = build_plant_only(scenario)
    controlled = build_controlled(scenario)
    try:
        duration, runs = _alternating_runs(plant_only, controlled, settings, scenario)
    except Exception as e:  # a walking diagram that builds but does not run
        if controlled["kind"] != "walking":
            raise
        controlled = build_stand_in(scenario, _reason(e))
        duration, runs = _alternating_runs(plant_only, controlled, settings, scenario)
    rtf = {name: [r["sim_s"] / r["wall_s"] for r in rs] for name, rs in runs.items()}
    rtf_summary = {name: summary(values) for name, values in rtf.items()}
    ratio = paired_ratio(rtf["controlled"], rtf["plant_only"])
    fell = {name: any(abs(r["body_center_height_change_m"]) > FALL_DEVIATION for r in rs)
            for name, rs in runs.items()}
    is_walking = controlled["kind"] == "walking"
    walking_rtf = rtf_summary["controlled"]["median"] if is_walking else None
    headline = dict(
        walking_real_time_factor=walking_rtf,
        plant_only_real_time_factor=rtf_summary["plant_only"]["median"],
        walking_to_plant_only_rtf_ratio=ratio["median"] if is_walking else None,
        simulation_stand_in=None if is_walking else controlled["kind"],
    )
    note = controlled["note"]
    targets = [
        target("walking diagram real-time factor / plant alone",
               headline["walking_to_plant_only_rtf_ratio"], RATIO_TARGET, "min", "x",
               note),
        target("walking diagram real-time factor", walking_rtf, REAL_TIME_TARGET, "min",
               "x", note),
    ]
    profiles = None
    missed = any(t["met"] is not True for t in targets)
    if missed:
        profile_duration = min(settings.sim_profile_duration, duration)
        profiles = dict(
            controlled=profile_run(controlled["diagram"], controlled["plant"],
                                   controlled["initial_q"], profile_duration, scenario),
            plant_only=profile_run(*plant_only, profile_duration, scenario))
    details = dict(
        controlled_diagram=controlled["kind"], note=note,
        method=dict(
            plant=f"time_step {scenario.plant.time_step} s, "
                  f"{scenario.plant.discrete_contact_approximation}, "
                  f"{scenario.plant.contact_model} contact; same servos and ground",
            plant_only="servos' desired state fixed at the nominal posture",
            controlled=f"{controlled['kind']} diagram as built by drake_walk "
                       f"({controlled['diagram'].get_name()})",
            runs=f"{len(runs['plant_only'])} alternating pairs of {duration:g} s each, "
                 "fresh Simulator per run, AdvanceTo timed",
            control_period_s=scenario.control_period),
        simulated_s_per_run=duration,
        real_time_factor=rtf_summary, ratio_controlled_to_plant_only=ratio,
        runs=runs, fell=fell, profiles=profiles)
    return dict(headline=headline, targets=targets, details=details,
                summary_rows=_summary_rows(controlled["kind"], rtf_summary, ratio,
                                           targets),
                markdown=_markdown(controlled, duration, rtf_summary, ratio, fell,
                                   profiles, scenario))


def _summary_rows(kind, rtf, ratio, targets) -> list[str]:
    label = "walking" if kind == "walking" else f"{kind} (stand-in for walking)"
    return [
        f"| real-time factor: {label} vs plant alone | {fmt_spread(rtf['controlled'])} | "
        f"plant alone {fmt_spread(rtf['plant_only'])} | "
        f"{fmt_number(ratio['median'])}x the rate | >= 0.6x | "
        f"{met_text(targets[0]['met'])} |",
        f"| real-time factor: {label} | {fmt_spread(rtf['controlled'])} | - | - | "
        f">= 2x real time | {met_text(targets[1]['met'])} |",
    ]


def _markdown(controlled, duration, rtf, ratio, fell, profiles, scenario) -> list[str]:
    lines = [
        "## 3. Simulation: the walking diagram against the plant alone",
        "",
        f"Same plant ({scenario.plant.time_step} s step, "
        f"{scenario.plant.discrete_contact_approximation}, "
        f"{scenario.plant.contact_model} contact), ground and servos; the plant alone "
        f"holds the nominal posture. Alternating runs of {duration:g} simulated s, "
        "AdvanceTo timed.",
    ]
    if controlled["note"]:
        lines += ["", f"Note: {controlled['note']}."]
    lines += [
        "",
        "| diagram | real-time factor | fell? |",
        "| --- | --- | --- |",
        f"| plant alone | {fmt_spread(rtf['plant_only'])} | "
        f"{'yes' if fell['plant_only'] else 'no'} |",
        f"| {controlled['kind']} | {fmt_spread(rtf['controlled'])} | "
        f"{'yes' if fell['controlled'] else 'no'} |",
        f"| ratio {controlled['kind']} / plant alone | {fmt_spread(ratio)} | |",
    ]
    if profiles is not None:
        c, p = profiles["controlled"], profiles["plant_only"]
        period_ms = 1e3 * scenario.control_period
        plant_ms = period_ms / rtf["plant_only"]["median"]
        controlled_ms = period_ms / rtf["controlled"]["median"]
        budget_ms = min(period_ms / REAL_TIME_TARGET, plant_ms / RATIO_TARGET)
        lines += [
            "",
            f"Per control tick ({period_ms:g} ms simulated) the plant alone takes "
            f"{fmt_number(plant_ms)} ms of wall time and the {controlled['kind']} "
            f"diagram {fmt_number(controlled_ms)} ms; meeting both targets allows at "
            f"most {fmt_number(budget_ms)} ms, i.e. "
            f"{fmt_number(budget_ms - plant_ms)} ms on top of the plant.",
            "",
            f"Why the simulation targets are missed: profile of {c['simulated_s']:g} "
            f"simulated s ({c['control_ticks']:.0f} control ticks of "
            f"{scenario.control_period * 1e3:g} ms). The {controlled['kind']} diagram "
            f"spends {fmt_number(c['drake_cpp_ms_per_tick'])} ms per tick in Drake's "
            f"C++ (plant alone: {fmt_number(p['drake_cpp_ms_per_tick'])} ms) and "
            f"{fmt_number(c['python_ms_per_tick'])} ms in Python "
            f"({100 * c['python_share']:.0f}% of its wall time; profiler overhead "
            "included). Python time by module:",
            "",
            "| module | ms per tick | share |",
            "| --- | --- | --- |",
        ]
        for row in c["modules"]:
            lines.append(f"| {row['module']} | {fmt_number(row['ms_per_tick'])} | "
                         f"{100 * row['share']:.0f}% |")
        lines += ["", "Top functions by own time (calls per control tick show what runs "
                      "more often than once per tick):", "",
                  "| function | calls per tick | own ms per tick | cumulative ms per tick "
                  "| share |", "| --- | --- | --- | --- | --- |"]
        for row in c["top"]:
            lines.append(f"| `{row['function']}` | {row['calls_per_tick']:.3g} | "
                         f"{fmt_number(row['own_ms_per_tick'])} | "
                         f"{fmt_number(row['cumulative_ms_per_tick'])} | "
                         f"{100 * row['share']:.0f}% |")
    return lines
