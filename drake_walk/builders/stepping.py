"""The robot and its controller, built as two diagrams and stepped apart.

Fig. 4's loop is built by `LoopBuilder` in two parts: the *controller* (planners,
walking controller, kinematic resolver, estimators: the Python LeafSystems) and the
*robot* (the MultibodyPlant, its scene graph, the servos and their command hold:
Drake's C++ systems). The parts are joined either way:

- `LoopBuilder.build_diagram`: one Diagram with a `controller` and a `robot`
  subdiagram wired together and the loggers beside them: the reference, what the
  exported graphs show and what a user composes with their own systems;
- `LoopBuilder.build_loop`: a `SteppedLoop`, the two diagrams apart, which
  `SteppedSimulator` runs: the robot with its own Simulator from control tick to
  control tick, the controller advanced once a tick with its inputs fixed from the
  robot's outputs and its outputs fixed on the robot's inputs.

Why: Drake asks every system of a simulated diagram for its witness functions after
every plant step, a pybind11 trampoline call for each Python system; with the Python
systems in a diagram of their own that cost is paid once per control tick instead of
once per plant step ([Stepping](../../docs/design/stepping.md)).

The stepped run reproduces the one diagram's: at a tick t Drake handles every update
at t from the values before any of them, so the plant's step at t still uses the
controller's outputs from before its update at t. `SteppedSimulator` does the same:
it advances the robot past its step at t before it fixes the controller's new
outputs. That holds as long as what the controller feeds the robot is its state
(held between ticks, `build_loop` checks there is no direct feedthrough), which is
the case for the resolver's servo velocities and the servo feed-forward torques.
"""

import time
from contextlib import contextmanager
from dataclasses import dataclass, field

import numpy as np
from pydrake.systems.analysis import Simulator, SimulatorStatus
from pydrake.systems.framework import DiagramBuilder, EventStatus, PortDataType
from pydrake.systems.primitives import LogVectorOutput, ZeroOrderHold

CONTROLLER, ROBOT = "controller", "robot"


class LoopBuilder:
    """A DiagramBuilder look-alike that puts each system into the controller or the
    robot part (`on(side)` chooses, the controller by default) and routes every
    connection: within a part it is the part's own, across the parts it goes through
    ports exported on both sides (named after the output port)."""

    def __init__(self):
        self.builders = {CONTROLLER: DiagramBuilder(), ROBOT: DiagramBuilder()}
        self.side = CONTROLLER
        self._sides = {}  # id(system) -> side
        self._exported_outputs = {}  # (side, id(system), output index) -> name
        self._exported_inputs = {}  # (destination side, output name) -> input name
        self.links = []  # (source side, output name, destination side, input name)
        self.logs = {}  # signal name -> (side, output name, lag [s])

    @property
    def robot(self) -> DiagramBuilder:
        return self.builders[ROBOT]

    @property
    def controller(self) -> DiagramBuilder:
        return self.builders[CONTROLLER]

    @contextmanager
    def on(self, side: str):
        """Systems added meanwhile go into the `side` part."""
        previous, self.side = self.side, side
        try:
            yield self.builders[side]
        finally:
            self.side = previous

    def AddNamedSystem(self, name: str, system):
        self._sides[id(system)] = self.side
        return self.builders[self.side].AddNamedSystem(name, system)

    def AddSystem(self, system):
        self._sides[id(system)] = self.side
        return self.builders[self.side].AddSystem(system)

    def side_of(self, system) -> str:
        side = self._sides.get(id(system))
        if side is None:  # added by a helper straight into a part's DiagramBuilder
            for name, builder in self.builders.items():
                if any(s is system for s in builder.GetSystems()):
                    side = self._sides[id(system)] = name
                    break
            else:
                raise ValueError(f"{system.get_name()!r} is in neither part")
        return side

    def _export_output(self, side: str, port) -> str:
        system = port.get_system()
        key = (side, id(system), int(port.get_index()))
        name = self._exported_outputs.get(key)
        if name is None:
            taken = set(self._exported_outputs.values())
            name = port.get_name()
            if name in taken:
                name = f"{system.get_name()}_{port.get_name()}"
            self.builders[side].ExportOutput(port, name)
            self._exported_outputs[key] = name
        return name

    def Connect(self, output, input):
        source = self.side_of(output.get_system())
        destination = self.side_of(input.get_system())
        if source == destination:
            self.builders[source].Connect(output, input)
            return
        name = self._export_output(source, output)
        key = (destination, name)
        if key in self._exported_inputs:
            self.builders[destination].ConnectInput(self._exported_inputs[key], input)
            return
        self.builders[destination].ExportInput(input, name)
        self._exported_inputs[key] = name
        self.links.append((source, name, destination, name))

    def log(self, name: str, port, lag: float = 0.0) -> None:
        """Logs `port` as signal `name`; with `lag` [s], the value it had `lag` before
        (a zero-order hold of that period: zeros before its first sample)."""
        self.logs[name] = (self.side_of(port.get_system()), self._export_output(
            self.side_of(port.get_system()), port), lag)

    def log_all(self, ports: dict) -> None:
        for name, port in ports.items():
            self.log(name, port)

    def _parts(self):
        parts = {}
        for side in (CONTROLLER, ROBOT):
            part = self.builders[side].Build()
            part.set_name(side)
            parts[side] = part
        return parts

    def build_diagram(self, name: str, log_period: float):
        """(the one Diagram: controller and robot subdiagrams and the loggers,
        loggers: signal name -> its VectorLogSink)."""
        top = DiagramBuilder()
        parts = {side: top.AddSystem(part) for side, part in self._parts().items()}
        for source, output, destination, input in self.links:
            top.Connect(parts[source].GetOutputPort(output),
                        parts[destination].GetInputPort(input))
        loggers = {}
        for signal, (side, output, lag) in self.logs.items():
            port = parts[side].GetOutputPort(output)
            if lag > 0:
                hold = top.AddNamedSystem(signal, ZeroOrderHold(lag, port.size()))
                top.Connect(port, hold.get_input_port())
                port = hold.get_output_port()
            logger = LogVectorOutput(port, top, log_period)
            logger.set_name(f"{signal}_logger")
            loggers[signal] = logger
        diagram = top.Build()
        diagram.set_name(name)
        return diagram, loggers

    def build(self, name: str, stepped: bool, log_period: float, control_period: float,
              time_step: float):
        """(diagram, loggers): the SteppedLoop (`stepped`; it logs itself, so no
        loggers) or the one Diagram with its loggers (`build_diagram`)."""
        if stepped:
            return self.build_loop(name, log_period, control_period, time_step), {}
        return self.build_diagram(name, log_period)

    def build_loop(self, name: str, log_period: float, control_period: float,
                   time_step: float) -> "SteppedLoop":
        parts = self._parts()
        controller, robot = parts[CONTROLLER], parts[ROBOT]
        for source, output, _, _ in self.links:
            if source != CONTROLLER:
                continue
            out = controller.GetOutputPort(output).get_index()
            for i in range(controller.num_input_ports()):
                if controller.HasDirectFeedthrough(i, out):
                    raise ValueError(
                        f"the controller's output {output!r} feeds the robot and depends "
                        f"directly on its input {controller.get_input_port(i).get_name()!r}:"
                        " it would change between control ticks")
        return SteppedLoop(name=name, controller=controller, robot=robot,
                           links=list(self.links), logs=dict(self.logs),
                           log_period=log_period, control_period=control_period,
                           time_step=time_step)


@dataclass
class SteppedLoop:
    """The controller and robot diagrams of one loop, apart, and how they join."""

    name: str
    controller: object
    robot: object
    links: list  # (source side, output name, destination side, input name)
    logs: dict  # signal name -> (side, output name, lag [s])
    log_period: float  # [s]
    control_period: float  # [s]
    time_step: float  # the plant's [s]
    parts: dict = field(init=False)

    def __post_init__(self):
        self.parts = {CONTROLLER: self.controller, ROBOT: self.robot}

    def get_name(self) -> str:
        return self.name

    def GetGraphvizString(self, max_depth: int = 1) -> str:
        """One Graphviz graph of both parts side by side (each Diagram's own graph;
        the one Diagram's, `LoopBuilder.build_diagram`, also draws their links)."""
        bodies = []
        for part in (self.controller, self.robot):
            lines = part.GetGraphvizString(max_depth=max_depth).strip().splitlines()
            bodies += lines[2:-1]  # within 'digraph _N {', 'rankdir=LR' ... '}'
        return "\n".join([f"digraph {self.name} {{", "rankdir=LR", *bodies, "}"]) + "\n"


class _Status:
    """What SteppedSimulator.AdvanceTo returns: Simulator's status, as far as read."""

    ReturnReason = SimulatorStatus.ReturnReason

    def __init__(self, reason, message: str = ""):
        self._reason, self._message = reason, message

    def reason(self):
        return self._reason

    def message(self) -> str:
        return self._message


class SteppedSimulator:
    """Runs a SteppedLoop as Simulator runs the one diagram (Initialize, AdvanceTo,
    a monitor, a target real-time rate), and records the loop's logged signals.

    The robot's root context is `get_context()` (what a setup hook perturbs); a
    monitor gets this simulator's `LoopContext`, whose `context_of(system)` finds a
    system's context in either part."""

    def __init__(self, loop: SteppedLoop, robot_simulator: Simulator):
        self.loop = loop
        self._robot_sim = robot_simulator
        self._robot_context = robot_simulator.get_mutable_context()
        self._controller_sim = Simulator(loop.controller)
        self._controller_context = self._controller_sim.get_mutable_context()
        self._period, self._log_period = loop.control_period, loop.log_period
        self._half_step = 0.5 * loop.time_step
        parts, contexts = loop.parts, {CONTROLLER: self._controller_context,
                                       ROBOT: self._robot_context}
        self._contexts = contexts
        self._to_controller, self._to_robot = [], []
        for source, output, destination, input in loop.links:
            # (output, its context, input, its context, held: [] until the first
            # fix, then [its FixedInputPortValue, its vector or None if abstract])
            pair = (parts[source].GetOutputPort(output), contexts[source],
                    parts[destination].GetInputPort(input), contexts[destination], [])
            (self._to_robot if destination == ROBOT else self._to_controller).append(pair)
        self._logged = [(name, parts[side].GetOutputPort(output), side, lag)
                        for name, (side, output, lag) in loop.logs.items()]
        self._samples = {name: [] for name in loop.logs}
        self._log_times = []
        self._monitor = None
        self._rate = 0.0
        self._tick = 0  # index of the next control tick not yet reached
        self._log = 0  # index of the next log sample not yet taken
        self._pending_tick = False  # reached a tick whose updates are still to run
        self._arrived = False
        self._stale_inputs = True
        self._stopped = None  # the monitor's termination, once it ends the run
        self._wall_start = None
        self.context = LoopContext(self)

    # --- Simulator's interface -----------------------------------------------------------
    def get_context(self):
        return self._robot_context

    def get_mutable_context(self):
        return self._robot_context

    def set_monitor(self, monitor) -> None:
        self._monitor = monitor

    def set_target_realtime_rate(self, rate: float) -> None:
        self._rate = float(rate)

    def Initialize(self) -> None:
        # The controller's outputs that the robot reads are its initial state.
        self._fix(self._to_robot)
        self._robot_sim.Initialize()
        self._fix(self._to_controller)
        self._controller_sim.Initialize()
        self._wall_start = (time.perf_counter(), self._robot_context.get_time())
        self._arrive()
        self._stopped = self._check_monitor()

    def AdvanceTo(self, boundary: float):
        if not self._arrived:
            self.Initialize()
        while self._stopped is None:
            if self._robot_context.get_time() >= boundary:
                return _Status(SimulatorStatus.ReturnReason.kReachedBoundaryTime)
            self._step(min(self._tick * self._period, self._log * self._log_period,
                           boundary))
            self._stopped = self._check_monitor()
        return self._stopped

    # --- the stepping ----------------------------------------------------------------
    def _fix(self, pairs) -> None:
        for output, output_context, input, input_context, held in pairs:
            if not held:
                if output.get_data_type() == PortDataType.kVectorValued:
                    fixed = input.FixValue(input_context, output.Eval(output_context))
                    held += [fixed, fixed.GetMutableData().get_mutable_value()]
                else:
                    fixed = input.FixValue(input_context,
                                           output.EvalAbstract(output_context))
                    held += [fixed, None]
                continue
            # The value fixed at the first tick, rewritten in place: half the cost of a
            # new FixValue (which converts, allocates and subscribes a new value each
            # time); GetMutableData tells the port's dependents that it changed. Only
            # this runner fixes these inputs, so the held value stays the context's.
            fixed, vector = held
            if vector is None:
                fixed.GetMutableData().SetFrom(output.EvalAbstract(output_context))
            else:
                fixed.GetMutableData()
                vector.SetFromVector(output.Eval(output_context))

    def _step(self, target: float) -> None:
        """From a reached time t to `target`, the next tick, log sample or boundary."""
        if self._pending_tick:
            # The plant's step at t with the controller's outputs from before its update
            # at t; then the controller's update at t from the robot's outputs after
            # that step (the plant steps in an unrestricted update, which Drake handles
            # before the discrete ones); then its new outputs on the robot.
            t = self._robot_context.get_time()
            self._robot_sim.AdvanceTo(min(t + self._half_step, target))
            self._fix(self._to_controller)
            self._controller_sim.AdvanceTo(self._tick * self._period)
            self._fix(self._to_robot)
            self._pending_tick = False
        self._robot_sim.AdvanceTo(target)
        self._arrive()

    def _arrive(self) -> None:
        """At the robot's new time: the log, the pacing."""
        t = self._robot_context.get_time()
        if t >= self._tick * self._period - 1e-12:
            self._tick += 1
            self._pending_tick = True
        self._stale_inputs = True  # the controller's, until a log or monitor reads them
        if t >= self._log * self._log_period - 1e-12:
            self._log += 1
            self._record(t)
        self._arrived = True
        if self._rate > 0:
            wall, sim = self._wall_start
            ahead = (t - sim) / self._rate - (time.perf_counter() - wall)
            if ahead > 0:
                time.sleep(ahead)

    def _controller_at(self, t: float):
        """The controller's context at time t (it runs ahead between ticks)."""
        context = self._controller_context
        if context.get_time() != t:
            context.SetTime(t)
        return context

    def refresh_controller_inputs(self) -> None:
        """The controller's inputs from the robot's outputs at the time reached (what
        a log or a monitor reads there)."""
        if self._stale_inputs:
            self._fix(self._to_controller)
            self._stale_inputs = False

    def _record(self, t: float) -> None:
        self.refresh_controller_inputs()
        controller_time = self._controller_context.get_time()
        for name, port, side, lag in self._logged:
            if side == ROBOT:
                value = port.Eval(self._robot_context)
            elif lag > 0 and t - lag < -1e-12:
                value = np.zeros(port.size())  # a hold's state before its first sample
            else:
                value = port.Eval(self._controller_at(t - lag))
            # A vector port's Eval returns a new float array (a copy of its value):
            # kept as it is.
            self._samples[name].append(value)
        self._controller_at(controller_time)
        self._log_times.append(t)

    def _check_monitor(self):
        if self._monitor is None:
            return None
        status = self._monitor(self.context)
        if status.severity() == EventStatus.Severity.kReachedTermination:
            return _Status(SimulatorStatus.ReturnReason.kReachedTerminationCondition,
                           status.message())
        if status.severity() == EventStatus.Severity.kFailed:
            raise RuntimeError(status.message())
        return None

    def signals(self) -> tuple[np.ndarray, dict]:
        """(sample times, signal name -> (N, size) samples)."""
        signals = {name: (np.array(values) if values else
                          np.zeros((0, port.size())))
                   for (name, port, _, _), values in
                   zip(self._logged, self._samples.values())}
        return np.array(self._log_times), signals


class LoopContext:
    """The root of a stepped loop's contexts, as a monitor reads it."""

    def __init__(self, simulator: SteppedSimulator):
        self._simulator = simulator

    def get_time(self) -> float:
        return self._simulator.get_context().get_time()

    def context_of(self, system):
        """`system`'s context in whichever part holds it."""
        self._simulator.refresh_controller_inputs()
        for context in self._simulator._contexts.values():
            try:
                return system.GetMyContextFromRoot(context)
            except RuntimeError:
                continue
        raise ValueError(f"{system.get_name()!r} is in neither part of the loop")


def context_of(system, root):
    """`system`'s context from a root: a Diagram's root context or a LoopContext."""
    if isinstance(root, LoopContext):
        return root.context_of(system)
    return system.GetMyContextFromRoot(root)


def make_loop_simulator(diagram, plant, initial_q: np.ndarray, simulator_config,
                        ground=None):
    """A simulator of the one diagram (Drake's Simulator) or of a SteppedLoop (a
    SteppedSimulator), the plant at `initial_q` at rest (drake_walk.plant.make_simulator);
    not yet initialized."""
    from drake_walk.plant import make_simulator

    if isinstance(diagram, SteppedLoop):
        return SteppedSimulator(diagram, make_simulator(
            diagram.robot, plant, initial_q, simulator_config, ground))
    return make_simulator(diagram, plant, initial_q, simulator_config, ground)


def find_system(diagram, name: str):
    """The system named `name` in the one Diagram (inside its controller or robot
    subdiagram) or in a SteppedLoop's parts."""
    parts = (list(diagram.parts.values()) if isinstance(diagram, SteppedLoop)
             else [diagram])
    while parts:
        part = parts.pop(0)
        if part.HasSubsystemNamed(name):
            return part.GetSubsystemByName(name)
        parts += [s for s in part.GetSystems() if hasattr(s, "HasSubsystemNamed")]
    raise ValueError(f"no system named {name!r} in {diagram.get_name()!r}")


def system_names(diagram) -> set[str]:
    """The names of every system in the one Diagram or a SteppedLoop, at any depth."""
    parts = (list(diagram.parts.values()) if isinstance(diagram, SteppedLoop)
             else [diagram])
    names = set()
    while parts:
        part = parts.pop(0)
        for system in part.GetSystems():
            names.add(system.get_name())
            if hasattr(system, "HasSubsystemNamed"):
                parts.append(system)
    return names
