"""The plant alone, replaying a walk: what the plant's own step costs when it does the
walk's work, without the controllers around it.

The plant alone standing (`build_plant_only`) solves an easy contact problem: both
soles planted, nothing moving. In a walk the contacts change (a sole lifts, lands,
rolls), and the plant's step costs more. To measure what the controllers cost on top
of the plant doing the same work, one run of the walking diagram records, at every
plant step, the plant's two inputs: the servos' desired state (the servo command hold
moves it every plant step) and the actuation input (the servo feed-forward torques, if
the scenario has them). The same plant (the scenario's MultibodyPlantConfig, ground
and servos, `add_simulated_robot`) then runs alone with those signals fed by Drake C++
primitives: a TrajectorySource of a zero-order-hold PiecewisePolynomial per input,
whose breaks sit half a plant step before each step, so the plant sees at each step
exactly the value it saw in the walk (no Python runs while it is simulated).

`replay_deviation` says how well the replay reproduces the walk: the largest distance
between the floating base's positions in the two runs, at every plant step.
"""

from dataclasses import dataclass

import numpy as np
from pydrake.multibody.tree import ModelInstanceIndex
from pydrake.systems.framework import DiagramBuilder, EventStatus
from pydrake.systems.primitives import TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from drake_walk.plant import add_simulated_robot, make_simulator
from drake_walk.config.scenario import Scenario


@dataclass
class PlantInputRecording:
    """What the plant saw at each of its steps in one run, and where it went."""

    step: float  # the plant's time step [s]
    times: np.ndarray  # (N,) the plant steps' times [s], k * step
    desired_state: np.ndarray  # (N, 2 n) the servos' desired (q; v) at each step
    actuation: np.ndarray | None  # (N, n) the actuation input, None if unconnected
    base_positions: np.ndarray  # (N, 3) the floating base's position [m] at each time


def actuated_model_instance(plant) -> ModelInstanceIndex:
    """The robot's model instance: the one with actuators."""
    for i in range(plant.num_model_instances()):
        instance = ModelInstanceIndex(i)
        if plant.num_actuated_dofs(instance) > 0:
            return instance
    raise ValueError("the plant has no actuated model instance")


def _floating_base(plant):
    (index,) = plant.GetFloatingBaseBodies()
    return plant.get_body(index)


class _StepSampler:
    """A simulator monitor that keeps, at each plant step's time, the plant's inputs
    (as the step about to run at that time will read them) and its base position."""

    def __init__(self, plant, step: float):
        self.plant, self.step = plant, step
        instance = actuated_model_instance(plant)
        self.desired_port = plant.get_desired_state_input_port(instance)
        self.actuation_port = plant.get_actuation_input_port(instance)
        self.base = _floating_base(plant)
        self.rows = {}  # plant step number -> (desired, actuation, base position)
        self.has_actuation = None

    def __call__(self, root_context):
        t = root_context.get_time()
        k = round(t / self.step)
        if abs(t - k * self.step) > 1e-9 * max(1.0, t):
            return EventStatus.Succeeded()  # an event between plant steps
        context = self.plant.GetMyContextFromRoot(root_context)
        if self.has_actuation is None:
            self.has_actuation = self.actuation_port.HasValue(context)
        actuation = (self.actuation_port.Eval(context).copy() if self.has_actuation
                     else None)
        self.rows[k] = (self.desired_port.Eval(context).copy(), actuation,
                        self.base.EvalPoseInWorld(context).translation().copy())
        return EventStatus.Succeeded()


def _sampled_run(diagram, plant, initial_q, duration: float, scenario: Scenario,
                 setup=None) -> PlantInputRecording:
    step = plant.time_step()
    simulator = make_simulator(diagram, plant, initial_q, scenario.simulator,
                               scenario.ground)
    if setup is not None:
        setup(simulator.get_mutable_context())
    sampler = _StepSampler(plant, step)
    simulator.set_monitor(sampler)
    simulator.Initialize()
    sampler(simulator.get_context())  # t = 0, whether or not Initialize called it
    simulator.AdvanceTo(duration)
    steps = sorted(sampler.rows)
    rows = [sampler.rows[k] for k in steps]
    return PlantInputRecording(
        step=step, times=step * np.array(steps, dtype=float),
        desired_state=np.array([row[0] for row in rows]),
        actuation=(np.array([row[1] for row in rows]) if sampler.has_actuation
                   else None),
        base_positions=np.array([row[2] for row in rows]))


def record_plant_inputs(diagram, plant, initial_q, duration: float,
                        scenario: Scenario, setup=None) -> PlantInputRecording:
    """Simulates `diagram` (a walking diagram around `plant`) for `duration` [s] from
    `initial_q` at rest, keeping the plant's inputs at every plant step."""
    return _sampled_run(diagram, plant, initial_q, duration, scenario, setup)


def _held(times: np.ndarray, values: np.ndarray, step: float) -> PiecewisePolynomial:
    """values[k] on [t_k - step/2, t_k + step/2): the value at each plant step t_k,
    whatever the round-off in the simulator's time."""
    breaks = np.append(times - 0.5 * step, times[-1] + 0.5 * step)
    return PiecewisePolynomial.ZeroOrderHold(
        breaks, np.vstack([values, values[-1:]]).T)


def build_plant_replay(scenario: Scenario, recording: PlantInputRecording):
    """(diagram, plant): the plant alone (add_simulated_robot: the scenario's plant,
    ground and servos), its inputs the recording's, through TrajectorySources."""
    description = scenario.robot_description()
    builder = DiagramBuilder()
    sim = add_simulated_robot(builder, description, scenario.servo_gains(),
                              scenario.plant, scenario.ground)
    sim.plant.set_name("plant")
    desired = builder.AddNamedSystem("replayed_servo_command", TrajectorySource(
        _held(recording.times, recording.desired_state, recording.step)))
    builder.Connect(desired.get_output_port(), sim.desired_state_input())
    if recording.actuation is not None:
        actuation = builder.AddNamedSystem("replayed_feedforward", TrajectorySource(
            _held(recording.times, recording.actuation, recording.step)))
        builder.Connect(actuation.get_output_port(),
                        sim.plant.get_actuation_input_port(sim.robot.model_instance))
    diagram = builder.Build()
    diagram.set_name("plant_replay")
    return diagram, sim.plant


def replay_deviation(scenario: Scenario, recording: PlantInputRecording, initial_q,
                     replay=None) -> dict:
    """Simulates the replay over the recording and compares it with the walk: the
    largest distance [m] between the floating base positions at the same plant steps,
    and each run's body center height change (a fall shows there)."""
    diagram, plant = replay if replay is not None else build_plant_replay(scenario,
                                                                         recording)
    duration = float(recording.times[-1])
    replayed = _sampled_run(diagram, plant, initial_q, duration, scenario)
    n = min(len(replayed.times), len(recording.times))
    if not np.allclose(replayed.times[:n], recording.times[:n], rtol=0, atol=1e-12):
        raise RuntimeError("the replay's plant steps are not the walk's")
    distance = np.linalg.norm(replayed.base_positions[:n]
                              - recording.base_positions[:n], axis=1)
    command = np.abs(replayed.desired_state[:n] - recording.desired_state[:n])
    return dict(
        simulated_s=duration, plant_steps=n,
        max_base_position_deviation_m=float(distance.max()),
        max_servo_command_difference=float(command.max()),
        walk_height_change_m=float(recording.base_positions[n - 1, 2]
                                   - recording.base_positions[0, 2]),
        replay_height_change_m=float(replayed.base_positions[n - 1, 2]
                                     - replayed.base_positions[0, 2]))
