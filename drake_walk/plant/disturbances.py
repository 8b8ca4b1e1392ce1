"""Disturbing the simulated world: pushes, model error, sensor noise and delay.

The scenario says what (`walk.push`, `model_error`, `sensors`; see
drake_walk.config.perturbations; the ground is drake_walk.plant.ground); these functions put it into the walking diagram. Only the
simulated plant and what the estimators read are perturbed: the controller, planners
and resolver keep the nominal robot model and the exact plan. With the defaults every
function here leaves the diagram as it was without it.
"""

import math

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.multibody.plant import ContactResults
from pydrake.multibody.tree import SpatialInertia
from pydrake.systems.framework import LeafSystem
from pydrake.systems.primitives import DiscreteTimeDelay

from drake_walk.config.perturbations import ModelErrorConfig, SensorConfig
from drake_walk.systems import BodyPush



# ----- pushes ----------------------------------------------------------------------------

def push_force_vector(push) -> np.ndarray:
    """The push's force in world [N]: `force` along `direction_degrees` (horizontal)."""
    angle = math.radians(push.direction_degrees)
    return push.force * np.array([math.cos(angle), math.sin(angle), 0.0])


def push_start_time(push, footsteps) -> float:
    """When the push starts [s]: start_time, or start_phase of step phase_step (0 at
    that step's liftoff, one step period per unit)."""
    if push.start_phase is None:
        return push.start_time
    liftoff = footsteps.steps[push.phase_step].liftoff_time
    return liftoff + push.start_phase * footsteps.step_period


def add_push(builder, push, sim, footsteps):
    """A BodyPush on the pushed body (None for a zero force)."""
    if push.force == 0.0:
        return None
    robot = sim.robot
    body = (sim.plant.GetBodyByName(push.body, robot.model_instance) if push.body
            else robot.body_center())
    pusher = builder.AddNamedSystem("body_push", BodyPush(
        body.index(), push_force_vector(push), push_start_time(push, footsteps),
        push.duration))
    builder.Connect(pusher.get_output_port(),
                    sim.plant.get_applied_spatial_force_input_port())
    return pusher


def check_pushed_body(push, plant, model_instance) -> None:
    from drake_walk.common.errors import InputError

    if push.body and not plant.HasBodyNamed(push.body, model_instance):
        names = sorted(plant.get_body(i).name()
                       for i in plant.GetBodyIndices(model_instance))
        raise InputError(f"walk.push.body = {push.body!r}: no such body in the robot; "
                         f"its bodies are {', '.join(names)}")


# ----- model error -----------------------------------------------------------------------

def perturbed_inertias(plant, robot, model_error: ModelErrorConfig) -> dict:
    """body index -> its perturbed SpatialInertia (about its origin, in its frame)."""
    rng = np.random.default_rng(model_error.seed)
    bodies = [plant.get_body(i) for i in plant.GetBodyIndices(robot.model_instance)]
    inertias = {}
    for body in bodies:
        mass = body.default_mass()
        # One draw per body, in index order, massless ones too: a seed means the same
        # scales whatever the masses.
        scale = 1.0 + rng.uniform(-model_error.mass_scale, model_error.mass_scale)
        if not mass > 0:
            continue
        inertias[body.index()] = (mass * scale, np.array(body.default_com()),
                                  body.default_unit_inertia())
    center = robot.body_center()
    total = sum(m for m, _, _ in inertias.values())
    if center.index() in inertias:
        mass, com, unit = inertias[center.index()]
        shift = np.asarray(model_error.com_shift) * total / mass
        # The unit inertia is about the body origin: shifting the CoM keeps the
        # rotational inertia about the CoM, so re-express it about the origin.
        G_cm = unit.ShiftToCenterOfMass(com)
        new_com = com + shift
        inertias[center.index()] = (mass, new_com, G_cm.ShiftFromCenterOfMass(-new_com))
    return {index: SpatialInertia(mass, com, unit)
            for index, (mass, com, unit) in inertias.items()}


def model_error_setup(plant, robot, model_error: ModelErrorConfig):
    """A setup(root_context) that writes the perturbed inertias into the simulated
    plant's parameters (None without model error)."""
    if not model_error.active():
        return None
    inertias = perturbed_inertias(plant, robot, model_error)

    def setup(root_context):
        context = plant.GetMyMutableContextFromRoot(root_context)
        for index, inertia in inertias.items():
            plant.get_body(index).SetSpatialInertiaInBodyFrame(context, inertia)

    return setup


# ----- sensors ---------------------------------------------------------------------------

def _noise(seed: int, stream: int, sample: int, size: int) -> np.ndarray:
    """Standard normal noise that depends only on (seed, stream, sample index): the
    same whenever it is evaluated, so it needs no state."""
    return np.random.default_rng([seed, stream, sample]).standard_normal(size)


class JointEncoderNoise(LeafSystem):
    """The plant's state as the joint encoders report it: each joint position plus
    Gaussian noise, drawn anew every `period` (the floating base and the velocities
    pass through exact).

    .. pydrake_system::

        name: JointEncoderNoise
        input_ports:
        - plant_state      # [q; v] of the simulated plant
        output_ports:
        - measured_state   # [q + noise; v]
    """

    def __init__(self, num_states: int, noisy_q_indices, sigma: float, period: float,
                 seed: int):
        super().__init__()
        self._indices = np.asarray(noisy_q_indices, dtype=int)
        self._sigma, self._period, self._seed = sigma, period, seed
        self._state_port = self.DeclareVectorInputPort("plant_state", num_states)
        self.DeclareVectorOutputPort("measured_state", num_states, self._calc)

    def _calc(self, context, output):
        x = np.array(self._state_port.Eval(context))
        sample = int(math.floor(context.get_time() / self._period + 1e-9))
        x[self._indices] += self._sigma * _noise(self._seed, 0, sample, len(self._indices))
        output.SetFromVector(x)


def noisy_zmp_estimator(plant, sole_body_names, sigma: float, period: float,
                        seed: int, on_contact_surface: bool = False):
    """A ZmpEstimator whose force sensors are noisy: every point contact's force plus
    Gaussian noise per component (N), drawn anew every `period`.

    Drake's ContactResults cannot be built in Python, so the noise goes in where the
    estimator reads each contact force (a subclass; the ZMP math is the estimator's,
    `on_contact_surface` included)."""
    from drake_walk.systems.zmp_estimator import ZmpEstimator

    class NoisyZmpEstimator(ZmpEstimator):
        def _force_offsets(self, context, count):
            sample = int(math.floor(context.get_time() / period + 1e-9))
            return sigma * _noise(seed, 1, sample, 3 * count).reshape(-1, 3)

    return NoisyZmpEstimator(plant, sole_body_names,
                             on_contact_surface=on_contact_surface)


def add_sensors(builder, sensors: SensorConfig, plant, robot, control_period: float):
    """(state port, contact results port, setup) for the estimators: the plant's own
    ports, or through encoder noise and a delay (whole control periods); `setup(root
    context)` fills the delay line with the initial state (None without a delay).
    Contact-force noise is added inside the ZMP estimator (see noisy_zmp_estimator)."""
    state = plant.get_state_output_port()
    contacts = plant.get_contact_results_output_port()
    if not sensors.active():
        return state, contacts, None
    if sensors.joint_position_noise > 0:
        floating = set(robot.floating_q_indices().tolist())
        joints = [i for i in range(plant.num_positions()) if i not in floating]
        noise = builder.AddNamedSystem("joint_encoder_noise", JointEncoderNoise(
            plant.num_multibody_states(), joints, sensors.joint_position_noise,
            control_period, sensors.seed))
        builder.Connect(state, noise.get_input_port())
        state = noise.get_output_port()
    steps = int(round(sensors.delay / control_period))
    if steps > 0:
        state_delay = builder.AddNamedSystem("joint_encoder_delay", DiscreteTimeDelay(
            control_period, steps, plant.num_multibody_states()))
        builder.Connect(state, state_delay.get_input_port())
        state = state_delay.get_output_port()
        contact_delay = builder.AddNamedSystem("contact_force_delay", DiscreteTimeDelay(
            control_period, steps, AbstractValue.Make(ContactResults())))
        builder.Connect(contacts, contact_delay.get_input_port())
        contacts = contact_delay.get_output_port()

        def setup(root_context):
            # The line starts full of the initial state (zeros are no configuration:
            # a zero quaternion); the contacts start empty (unloaded feet for a while).
            x0 = plant.get_state_output_port().Eval(
                plant.GetMyContextFromRoot(root_context))
            delay_context = state_delay.GetMyMutableContextFromRoot(root_context)
            size = delay_context.get_discrete_state_vector().size()  # (steps + 1) x0
            delay_context.SetDiscreteState(np.tile(x0, size // len(x0)))

        return state, contacts, setup
    return state, contacts, None


def combine_setups(*setups):
    """One setup(root_context) running each given one in turn (None if none)."""
    given = [s for s in setups if s is not None]
    if not given:
        return None

    def setup(root_context):
        for each in given:
            each(root_context)

    return setup
