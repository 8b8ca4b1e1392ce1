"""One system: the KinematicResolver (paper Sec. IV, Eq. 14-27) with fixed inputs.

Each test fixes the inputs, steps the resolver's periodic discrete update by hand
(EvalUniquePeriodicDiscreteUpdate, then SetDiscreteState) and reads its outputs; the
commanded model is checked with Drake's own kinematics on a separate plant.
"""

import numpy as np
import pytest
from humanoid_model import ARM_NAMES, make_humanoid_plant, nominal_posture
from numpy.testing import assert_allclose
from pydrake.common.eigen_geometry import AngleAxis
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix
from pydrake.systems.framework import PortDataType

from drake_walk.kinematics.rotations import rotation_error, rotation_error_fast
from drake_walk.systems.kinematic_resolver import KinematicResolver

DT = 0.005  # [s], the scenario's control period
COM_HEIGHT = 0.687

INPUTS = {
    "com_velocity_command": 2, "body_orientation_desired": 3,
    "left_sole_pose_desired": None, "left_sole_velocity_desired": 6,
    "right_sole_pose_desired": None, "right_sole_velocity_desired": 6,
    "arm_positions_desired": 12, "arm_velocities_desired": 12, "support_phase": 1,
}


@pytest.fixture(scope="module")
def model():
    plant, humanoid = make_humanoid_plant()
    return plant, humanoid, nominal_posture(humanoid, COM_HEIGHT)


class Rig:
    """A resolver with its inputs fixed, stepped one control tick at a time."""

    def __init__(self, model, initial_q=None, dt=DT):
        self.plant, self.humanoid, q0 = model
        self.q0 = q0 if initial_q is None else initial_q
        self.dt = dt
        self.resolver = KinematicResolver(self.humanoid, self.q0, dt, COM_HEIGHT,
                                          initial_base=1)
        self.context = self.resolver.CreateDefaultContext()
        self.plant_context = self.plant.CreateDefaultContext()
        self.plant.SetPositions(self.plant_context, self.q0)
        self.soles = {side: self.sole_pose(side, self.q0) for side in ("left", "right")}
        self.body_rotation = self.body_pose(self.q0).rotation()
        self.arms = np.concatenate(
            [self.q0[self.humanoid.limbs[name].q_indices] for name in ARM_NAMES])
        self.fix(command=(0.0, 0.0), support=0)
        for side in ("left", "right"):
            self.input(f"{side}_sole_pose_desired").FixValue(
                self.context, AbstractValue.Make(self.soles[side]))
            self.input(f"{side}_sole_velocity_desired").FixValue(self.context,
                                                                  np.zeros(6))
        self.input("body_orientation_desired").FixValue(self.context, np.zeros(3))
        self.input("arm_positions_desired").FixValue(self.context, self.arms)
        self.input("arm_velocities_desired").FixValue(self.context, np.zeros(12))

    def input(self, name):
        return self.resolver.GetInputPort(name)

    def output(self, name):
        return self.resolver.GetOutputPort(name).Eval(self.context)

    def fix(self, command=None, support=None):
        if command is not None:
            self.input("com_velocity_command").FixValue(self.context,
                                                        np.asarray(command, float))
        if support is not None:
            self.input("support_phase").FixValue(self.context, [float(support)])

    def tick(self, n=1):
        for _ in range(n):
            values = self.resolver.EvalUniquePeriodicDiscreteUpdate(self.context)
            self.context.SetDiscreteState(values)
            self.context.SetTime(self.context.get_time() + self.dt)
        return self.q()

    def q(self):
        return np.array(self.output("q_desired"))

    def sole_pose(self, side, q):
        self.plant.SetPositions(self.plant_context, q)
        return self.humanoid.end_frame(f"{side}_leg").CalcPoseInWorld(self.plant_context)

    def body_pose(self, q):
        self.plant.SetPositions(self.plant_context, q)
        return self.humanoid.body_center_frame().CalcPoseInWorld(self.plant_context)

    def com(self, q):
        self.plant.SetPositions(self.plant_context, q)
        return self.plant.CalcCenterOfMassPositionInWorld(self.plant_context)


def _angle(R_a: RotationMatrix, R_b: RotationMatrix) -> float:
    return R_a.InvertAndCompose(R_b).ToAngleAxis().angle()


def test_ports(model):
    plant, humanoid, q0 = model
    resolver = KinematicResolver(humanoid, q0, DT, COM_HEIGHT)
    names = [resolver.get_input_port(i).get_name()
             for i in range(resolver.num_input_ports())]
    assert sorted(names) == sorted(INPUTS)
    for name, size in INPUTS.items():
        port = resolver.GetInputPort(name)
        if size is None:
            assert port.get_data_type() == PortDataType.kAbstractValued
            assert isinstance(port.Allocate().get_value(), RigidTransform)
        else:
            assert port.size() == size, name
    outputs = {resolver.get_output_port(i).get_name(): resolver.get_output_port(i)
               for i in range(resolver.num_output_ports())}
    assert sorted(outputs) == sorted(["q_desired", "servo_state_desired",
                                      "servo_velocity_desired", "com_commanded",
                                      "base_sole_pose", "base_limb", "damping"])
    assert outputs["q_desired"].size() == plant.num_positions()
    # Positions and velocities of the 24 actuated joints (4 limbs of 6).
    assert outputs["servo_state_desired"].size() == 2 * 24
    assert outputs["com_commanded"].size() == 3
    assert outputs["base_limb"].size() == 1
    assert outputs["damping"].size() == 1
    context = resolver.CreateDefaultContext()
    assert isinstance(outputs["base_sole_pose"].Eval(context), RigidTransform)
    assert outputs["base_limb"].Eval(context)[0] == 1.0  # initial_base: the right leg
    assert_allclose(outputs["q_desired"].Eval(context), q0, rtol=0, atol=0)


def test_outputs_before_the_first_tick(model):
    rig = Rig(model)
    assert_allclose(rig.output("com_commanded"), [0.0, 0.0, COM_HEIGHT], atol=1e-6)
    assert rig.output("base_sole_pose").IsExactlyEqualTo(rig.soles["right"])
    servo = rig.output("servo_state_desired")
    joints = np.concatenate([limb.q_indices for limb in rig.humanoid.limbs.values()])
    assert_allclose(np.sort(servo[:24]), np.sort(rig.q0[joints]), rtol=0, atol=0)
    assert_allclose(servo[24:], 0.0, atol=0)


def test_one_tick_at_rest_leaves_q_unchanged(model):
    rig = Rig(model)
    q = rig.tick()
    # Everything is already where it is asked to be: only round-off moves.
    assert_allclose(q, rig.q0, rtol=0, atol=1e-9)
    # The commanded velocities are what moved q, so the same bound per tick: 1e-9 / dt.
    assert_allclose(rig.output("servo_state_desired")[24:], 0.0, atol=1e-9 / DT)
    assert rig.output("damping")[0] == 0.0  # the nominal posture is not singular


@pytest.mark.parametrize("command", [(0.05, 0.0), (0.0, -0.03)])
def test_com_velocity_command_moves_the_commanded_com(model, command):
    rig = Rig(model)
    rig.tick()
    start = np.array(rig.output("com_commanded"))
    rig.fix(command=command)
    n = 100
    q = rig.tick(n)
    moved = np.array(rig.output("com_commanded")) - start
    expected = np.array([*command, 0.0]) * n * DT
    assert_allclose(rig.com(q), rig.output("com_commanded"), atol=1e-12)
    # Forward Euler on q: each tick moves the CoM by dt times the commanded velocity at
    # the tick's start, so the displacement is exact to first order; the curvature of
    # the CoM map adds O(dt) relative error (measured ~3e-5). 1e-3 relative bounds it.
    assert_allclose(moved[:2], expected[:2], rtol=0, atol=1e-3 * np.abs(expected).max())
    assert abs(moved[2]) < 1e-5  # the height row holds c_z (gain 20/s on its error)
    # Both soles stay where they are asked to be, and the body keeps its orientation.
    for side in ("left", "right"):
        X = rig.sole_pose(side, q)
        assert_allclose(X.translation(), rig.soles[side].translation(), atol=1e-6)
        assert _angle(X.rotation(), rig.soles[side].rotation()) < 1e-6
    assert _angle(rig.body_pose(q).rotation(), rig.body_rotation) < 1e-6
    # The arms hold their joint references.
    arms = np.concatenate([q[rig.humanoid.limbs[name].q_indices] for name in ARM_NAMES])
    assert_allclose(arms, rig.arms, atol=1e-9)
    assert rig.output("damping")[0] == 0.0


def test_integration_error_is_first_order_in_the_period(model):
    # Halving the control period halves the integration error: the closed-form check
    # that the deviation above is Euler's, not a wrong velocity.
    errors = []
    for dt, n in ((DT, 100), (DT / 2, 200)):
        rig = Rig(model, dt=dt)
        start = np.array(rig.output("com_commanded"))
        rig.fix(command=(0.05, 0.0))
        rig.tick(n)
        errors.append(rig.output("com_commanded")[0] - start[0] - 0.05 * n * dt)
    assert abs(errors[0]) > 1e-8  # there is an error to compare
    assert errors[0] / errors[1] == pytest.approx(2.0, rel=0.2)


def test_changing_the_base_limb_does_not_jump(model):
    rig = Rig(model)
    rig.fix(command=(0.05, 0.0), support=0)  # double support keeps the initial base
    rig.tick(20)
    assert rig.output("base_limb")[0] == 1.0
    q_before = rig.q()
    q_previous_tick = rig.tick()
    normal_step = np.abs(q_previous_tick - q_before).max()
    rig.fix(support=1)  # left foot support: the left leg becomes the base limb
    q_switch = rig.tick()
    assert rig.output("base_limb")[0] == 0.0
    # The new base sole is anchored where the model has it: the configuration moves by
    # one tick's worth of motion, not a jump.
    switch_step = np.abs(q_switch - q_previous_tick).max()
    assert switch_step < 2 * normal_step
    assert rig.output("base_sole_pose").IsNearlyEqualTo(
        rig.sole_pose("left", q_previous_tick), 1e-9)
    # And the motion goes on: both soles stay put while the CoM keeps moving.
    com_before = rig.com(q_switch)
    q = rig.tick(20)
    assert rig.com(q)[0] - com_before[0] == pytest.approx(0.05 * 20 * DT, rel=1e-3)
    for side in ("left", "right"):
        assert_allclose(rig.sole_pose(side, q).translation(),
                        rig.soles[side].translation(), atol=1e-6)
    rig.fix(support=2)
    rig.tick()
    assert rig.output("base_limb")[0] == 1.0
    rig.fix(support=0)
    rig.tick()
    assert rig.output("base_limb")[0] == 1.0  # double support keeps the last base


def test_never_nan_near_a_stretched_knee(model):
    plant, humanoid, q0 = model
    q_stretched = q0.copy()
    for leg in ("left_leg", "right_leg"):
        hip_pitch, knee, ankle_pitch = humanoid.limbs[leg].q_indices[2:5]
        q_stretched[[hip_pitch, knee, ankle_pitch]] = (0.0, 1e-4, 0.0)
    rig = Rig(model, initial_q=q_stretched)
    rig.fix(command=(0.05, 0.02))  # and the height row asks for c_z, out of reach
    damping = []
    for _ in range(40):
        q = rig.tick()
        assert np.all(np.isfinite(q))
        assert np.all(np.isfinite(rig.output("servo_state_desired")))
        damping.append(rig.output("damping")[0])
    # Damped least squares is in use (a straight leg is singular) and reported.
    assert min(damping) > 0.0
    assert np.all(np.isfinite(rig.output("com_commanded")))


@pytest.mark.parametrize("angle", [0.0, 1e-12, 1e-6, 0.01, 0.3, 1.0, 1.5, 1.6, 2.5,
                                   np.pi - 1e-6])
def test_fast_rotation_error_is_drakes(angle):
    """The explicit rotation-vector formula the resolver feeds back equals Drake's
    angle-axis (the formula hands angles past pi / 2 to Drake)."""
    rng = np.random.default_rng(int(angle * 1e3) % 1000)
    for _ in range(5):
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        R = RotationMatrix(RollPitchYaw(rng.uniform(-np.pi, np.pi, 3))).matrix()
        R_desired = RotationMatrix(AngleAxis(angle, axis)).matrix() @ R
        assert_allclose(rotation_error_fast(R_desired, R), rotation_error(R_desired, R),
                        rtol=0, atol=1e-12)
        assert_allclose(rotation_error_fast(R_desired, R), angle * axis, rtol=0,
                        atol=1e-9)
