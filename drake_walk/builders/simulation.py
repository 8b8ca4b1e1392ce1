"""Running a simulation diagram and keeping what it recorded: loggers, timing, replay."""

import subprocess
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from pydrake.common.yaml import yaml_dump_typed
from pydrake.systems.analysis import SimulatorStatus
from pydrake.systems.primitives import LogVectorOutput

from drake_walk.common.errors import SimulationFailed
from drake_walk.common.progress import progress_bar
from drake_walk.builders.stepping import SteppedSimulator, make_loop_simulator
from drake_walk.config.scenario import Scenario


def add_loggers(builder, period: float, ports: dict) -> dict:
    """A VectorLogSink for each named output port, named '<signal>_logger'."""
    loggers = {}
    for name, port in ports.items():
        logger = LogVectorOutput(port, builder, period)
        logger.set_name(f"{name}_logger")
        loggers[name] = logger
    return loggers


def actuation_log(sim, run) -> dict:
    """log.npz's arrays of the servo torques: each actuator's torque (from the
    'actuation' logger), joint name and effort limit."""
    return dict(actuation=run.signals["actuation"],
                actuator_names=np.array(sim.actuator_names()),
                effort_limits=sim.effort_limits())


@dataclass
class SimulationRun:
    """What a run recorded: each logger's samples, and how long it took."""

    times: np.ndarray
    signals: dict  # name -> (N, size) array
    sim_time_s: float
    wall_time_s: float

    @property
    def real_time_factor(self) -> float:
        return self.sim_time_s / self.wall_time_s if self.wall_time_s > 0 else float("inf")


def simulate(diagram, plant, initial_q: np.ndarray, duration: float, scenario: Scenario,
             loggers: dict, meshcat=None, monitor=None, setup=None) -> SimulationRun:
    """Simulates `diagram` (the one Diagram, or a SteppedLoop stepped apart:
    drake_walk.builders.stepping) from the plant at `initial_q` (at rest) for
    `duration` [s]; `loggers` are the one Diagram's (a SteppedLoop logs itself).

    With `meshcat`, the run is recorded for a replay. `monitor(root_context)` may return
    an EventStatus to stop early (e.g. on a fall). `setup(root_context)`, if given,
    runs before the simulation starts (e.g. to perturb the plant's parameters). The
    wall time counts AdvanceTo only.
    """
    simulator = make_loop_simulator(diagram, plant, initial_q, scenario.simulator,
                                    scenario.ground)
    root = simulator.get_mutable_context()
    if setup is not None:
        setup(root)
    if monitor is not None:
        simulator.set_monitor(monitor)
    if meshcat is not None:
        meshcat.StartRecording()
    simulator.Initialize()
    bar = progress_bar(duration, diagram.get_name() or "simulation", unit="s")
    start = time.perf_counter()
    try:
        if bar is None:
            simulator.AdvanceTo(duration)
        else:
            _advance_with_bar(simulator, duration, bar)
    except RuntimeError as e:  # a solver that met NaN, a contact it cannot resolve...
        raise SimulationFailed(root.get_time(), e) from e
    finally:
        if bar is not None:
            bar.close()
    wall = time.perf_counter() - start
    if meshcat is not None:
        meshcat.StopRecording()
        meshcat.PublishRecording()
    return collect_run(loggers, root, wall, simulator)


# On a terminal the simulator advances in slices of this much simulated time between
# updates of the progress bar.
PROGRESS_SLICE = 0.1  # [s]


def _advance_with_bar(simulator, duration: float, bar) -> None:
    """AdvanceTo(duration) in slices, updating `bar`; stops where a monitor ends the
    run, as one AdvanceTo would."""
    root = simulator.get_context()
    target = root.get_time()
    while target < duration:
        target = min(duration, target + PROGRESS_SLICE)
        status = simulator.AdvanceTo(target)
        bar.update(root.get_time() - bar.n)
        if status.reason() == SimulatorStatus.ReturnReason.kReachedTerminationCondition:
            return


def collect_run(loggers: dict, root, wall: float, simulator=None) -> SimulationRun:
    """What the loggers recorded in the root context `root` (or what a
    SteppedSimulator recorded), cut to the shortest log (a logger may have sampled
    once more at the end), and the run's times."""
    if isinstance(simulator, SteppedSimulator):
        times, signals = simulator.signals()
        return SimulationRun(times=times, signals=signals,
                             sim_time_s=float(root.get_time()), wall_time_s=wall)
    signals = {}
    times = None
    for name, logger in loggers.items():
        log = logger.FindLog(root)
        signals[name] = log.data().T.copy()
        if times is None or len(log.sample_times()) < len(times):
            times = log.sample_times().copy()
    n = len(times)
    signals = {name: data[:n] for name, data in signals.items()}
    return SimulationRun(times=times, signals=signals, sim_time_s=float(root.get_time()),
                         wall_time_s=wall)


def add_replay_visualization(builder, meshcat) -> None:
    """Drake's default visualization into `meshcat` (no-op for None), for a replay."""
    if meshcat is None:
        return
    from pydrake.visualization import ApplyVisualizationConfig, VisualizationConfig
    ApplyVisualizationConfig(VisualizationConfig(publish_contacts=False), builder,
                             meshcat=meshcat)


def scenario_text(scenario: Scenario) -> str:
    """The scenario as YAML (what `load_scenario` reads back)."""
    return yaml_dump_typed(scenario)


def write_replay(meshcat, path) -> None:
    """The recorded Meshcat animation as a static page that replays in a browser."""
    path.write_text(meshcat.StaticHtml())


def write_diagram_graph(diagram, folder: Path, name: str, max_depth: int = 1) -> None:
    """Writes folder/name.dot (Graphviz source) and folder/name.svg (rendered by dot)."""
    dot_source = diagram.GetGraphvizString(max_depth=max_depth)
    (folder / f"{name}.dot").write_text(dot_source)
    subprocess.run(["dot", "-Tsvg", "-o", str(folder / f"{name}.svg")],
                   input=dot_source.encode(), check=True)


