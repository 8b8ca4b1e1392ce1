"""What the robot measures: the ZMP from foot forces, the CoM from joint encoders.

zmp_on_ground is pure math (exact); ComEstimator is checked alone with fixed inputs; both
estimators are then checked in a contact simulation of the humanoid standing still, where
statics fixes the answer: the feet carry m g, half each, and the ZMP is under the CoM.
"""

import numpy as np
import pytest
from humanoid_model import make_humanoid_plant, nominal_posture
from numpy.testing import assert_allclose
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix
from pydrake.systems.analysis import Simulator

from drake_walk.builders.dance import build_dance_diagram
from drake_walk.gait.parameters import GRAVITY
from drake_walk.config.scenario import Scenario
from drake_walk.kinematics.sole_tilt import rotation_from_vector
from drake_walk.systems.com_estimator import ComEstimator
from drake_walk.builders.stepping import find_system
from drake_walk.systems.zmp_estimator import (
    MIN_NORMAL_FORCE,
    add_contact,
    contact_height,
    zmp_on_ground,
    zmp_on_plane,
    zmp_of_sums,
)

MASS = 67.68  # [kg], the paper's robot and ours


# ----- zmp_on_ground (pure) ---------------------------------------------------------

def test_equal_forces_at_two_points_give_the_midpoint():
    points = np.array([[0.1, 0.0, 0.0], [0.3, 0.2, 0.0]])
    forces = np.array([[0.0, 0.0, 100.0], [0.0, 0.0, 100.0]])
    zmp, fz = zmp_on_ground(points, forces)
    assert_allclose(zmp, [0.2, 0.1], rtol=0, atol=1e-15)
    assert fz == 200.0


def test_unequal_forces_weight_the_points():
    points = np.array([[0.0, 0.0, 0.0], [1.0, -1.0, 0.0]])
    forces = np.array([[0.0, 0.0, 300.0], [0.0, 0.0, 100.0]])
    zmp, fz = zmp_on_ground(points, forces)
    assert_allclose(zmp, [0.25, -0.25], rtol=0, atol=1e-15)
    assert fz == 400.0


def test_tangential_force_on_the_ground_does_not_move_the_zmp():
    points = np.array([[0.1, 0.05, 0.0], [-0.1, -0.05, 0.0]])
    normal = np.array([[0.0, 0.0, 100.0], [0.0, 0.0, 100.0]])
    sheared = normal + np.array([[30.0, -20.0, 0.0], [-5.0, 40.0, 0.0]])
    assert_allclose(zmp_on_ground(points, sheared)[0], zmp_on_ground(points, normal)[0],
                    rtol=0, atol=1e-15)


def test_tangential_force_above_the_ground_moves_the_zmp():
    # A force (f_x, 0, f_z) at height h: its moment about y is h f_x - x f_z, so the
    # point on z = 0 with the same moment is x - h f_x / f_z.
    zmp, _ = zmp_on_ground(np.array([[0.2, 0.0, 0.1]]), np.array([[50.0, 0.0, 500.0]]))
    assert_allclose(zmp, [0.2 - 0.1 * 50.0 / 500.0, 0.0], atol=1e-15)


def test_on_the_contact_surface_a_tangential_force_there_does_not_move_the_zmp():
    # The sole on a slope, 5 mm up: its points' height is the plane's, and the ZMP on
    # that plane is the center of pressure whatever the tangential force; on z = 0 it
    # moves by h f_x / f_z.
    points = np.array([[0.2, 0.05, 0.005], [0.3, -0.05, 0.005]])
    normal = np.array([[0.0, 0.0, 300.0], [0.0, 0.0, 100.0]])
    sheared = normal + np.array([[40.0, -20.0, 0.0], [10.0, 30.0, 0.0]])
    height = contact_height(points, sheared)
    assert height == pytest.approx(0.005, abs=1e-15)
    cop = np.array([0.225, 0.025])
    assert_allclose(zmp_on_plane(points, sheared, height)[0], cop, atol=1e-15)
    assert_allclose(zmp_on_ground(points, sheared)[0],
                    cop - 0.005 * np.array([50.0, 10.0]) / 400.0, atol=1e-15)
    # A tilted surface: the points at their own heights, the force weighting them.
    tilted = np.array([[0.0, 0.1, 0.004], [0.0, -0.1, -0.004]])
    assert contact_height(tilted, normal) == pytest.approx(0.002, abs=1e-15)
    assert_allclose(zmp_on_plane(points, normal, 0.0)[0], zmp_on_ground(points, normal)[0],
                    atol=0)
    zmp, fz = zmp_on_plane(points, 0.01 * normal, height)  # below the minimum: NaN
    assert np.all(np.isnan(zmp)) and fz == pytest.approx(4.0)


def test_below_the_minimum_force_the_zmp_is_nan():
    points = np.array([[0.1, 0.0, 0.0]])
    zmp, fz = zmp_on_ground(points, np.array([[0.0, 0.0, 0.5 * MIN_NORMAL_FORCE]]))
    assert np.all(np.isnan(zmp))
    assert fz == 0.5 * MIN_NORMAL_FORCE
    zmp, fz = zmp_on_ground(points, np.array([[0.0, 0.0, -50.0]]))  # pulling: unloaded
    assert np.all(np.isnan(zmp)) and fz == 0.0
    zmp, fz = zmp_on_ground(np.zeros((0, 3)), np.zeros((0, 3)))
    assert np.all(np.isnan(zmp)) and fz == 0.0


def test_the_summed_form_gives_what_the_arrays_give():
    # What ZmpEstimator computes per tick from running sums equals the array forms to
    # round-off, on the plane of contact and on z = 0, loaded, unloaded and empty.
    rng = np.random.default_rng(3)
    for count in (0, 1, 4, 9):
        points = rng.uniform([-0.2, -0.2, -0.01], [0.2, 0.2, 0.01], (count, 3))
        for scale in (1.0, 0.001):
            forces = scale * rng.uniform([-30.0, -30.0, 10.0], [30.0, 30.0, 200.0],
                                         (count, 3))
            sums = [0.0] * 9
            for point, force in zip(points, forces):
                add_contact(sums, point.tolist(), force.tolist())
            for on_surface in (True, False):
                height = contact_height(points, forces) if on_surface else 0.0
                expected, expected_fz = zmp_on_plane(points, forces, height)
                zmp, fz = zmp_of_sums(sums, on_surface)
                assert_allclose(zmp, expected, rtol=0, atol=1e-13)
                assert fz == pytest.approx(expected_fz, rel=1e-13, abs=1e-13)


# ----- ComEstimator (one system) ----------------------------------------------------

@pytest.fixture(scope="module")
def model():
    _, humanoid = make_humanoid_plant()
    return humanoid, nominal_posture(humanoid)


def test_com_estimator_is_anchored_at_the_base_sole(model):
    humanoid, q0 = model
    plant = humanoid.plant
    estimator = ComEstimator(humanoid, plant.num_positions(), plant.num_velocities())
    assert estimator.GetOutputPort("com_measured").size() == 3
    context = estimator.CreateDefaultContext()
    plant_context = plant.CreateDefaultContext()
    plant.SetPositions(plant_context, q0)
    soles = [humanoid.end_frame(leg).CalcPoseInWorld(plant_context)
             for leg in ("left_leg", "right_leg")]
    # The floating base in the state is ignored (encoders do not measure it): move it.
    q_wrong_base = q0.copy()
    q_wrong_base[humanoid.floating_q_indices()] = [np.cos(0.3), 0, 0, np.sin(0.3),
                                                   1.0, -2.0, 0.3]
    state = np.concatenate([q_wrong_base, np.zeros(plant.num_velocities())])
    estimator.GetInputPort("plant_state").FixValue(context, state)
    for base in (0, 1):
        estimator.GetInputPort("base_limb").FixValue(context, [float(base)])
        estimator.GetInputPort("base_sole_pose").FixValue(
            context, AbstractValue.Make(soles[base]))
        assert_allclose(estimator.GetOutputPort("com_measured").Eval(context),
                        [0.0, 0.0, 0.687], atol=1e-6)  # nominal_posture's tolerance
    # Anchored at a moved and turned sole, the CoM moves and turns with it.
    X_new = RigidTransform(RollPitchYaw(0, 0, 0.5), [0.4, 0.1, 0.0])
    estimator.GetInputPort("base_limb").FixValue(context, [1.0])
    estimator.GetInputPort("base_sole_pose").FixValue(
        context, AbstractValue.Make(X_new @ soles[1]))
    assert_allclose(estimator.GetOutputPort("com_measured").Eval(context),
                    X_new @ np.array([0.0, 0.0, 0.687]), atol=1e-6)


def _on_a_slope(humanoid, q0, slope):
    """The humanoid's nominal posture turned by `slope` (rotation vector [rad]) about its
    right sole, as it stands on a plane slope with stiff joints: (state, the right
    sole's planned flat pose, the true CoM)."""
    plant = humanoid.plant
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q0)
    anchor = humanoid.sole_frames()[1].CalcPoseInWorld(context)
    R = RotationMatrix(rotation_from_vector(slope))
    p = anchor.translation()
    body = humanoid.body_center()
    plant.SetFreeBodyPose(context, body, RigidTransform(R, p - R.matrix() @ p)
                          @ plant.EvalBodyPoseInWorld(context, body))
    state = np.concatenate([plant.GetPositions(context), np.zeros(plant.num_velocities())])
    return state, anchor, plant.CalcCenterOfMassPositionInWorld(context)


@pytest.mark.parametrize("estimator_class", [ComEstimator])
def test_com_estimator_sees_a_side_slope_through_the_imu(estimator_class, model):
    """3 degrees about x under the base sole: anchored flat, the estimate misses the CoM
    by about c_z sin(3 deg) = 3.6 cm; with the IMU's tilt it is the true CoM, and the
    filtered tilt starts at the first measurement, then moves a = 1 - exp(-h / T) of the
    way to each new one."""
    humanoid, q0 = model
    plant = humanoid.plant
    slope = np.radians([3.0, 0.0, 0.0])
    state, anchor, true_com = _on_a_slope(humanoid, q0, slope)
    period, time_constant = 0.005, 5.0

    def fixed(system, state):
        context = system.CreateDefaultContext()
        system.GetInputPort("plant_state").FixValue(context, state)
        system.GetInputPort("base_limb").FixValue(context, [1.0])
        system.GetInputPort("base_sole_pose").FixValue(context, AbstractValue.Make(anchor))
        return context

    flat = estimator_class(humanoid, plant.num_positions(), plant.num_velocities())
    miss = flat.GetOutputPort("com_measured").Eval(fixed(flat, state)) - true_com
    assert abs(miss[1]) == pytest.approx(0.687 * np.sin(slope[0]), rel=0.05)

    estimator = estimator_class(humanoid, plant.num_positions(), plant.num_velocities(),
                                sole_tilt=True, tilt_time_constant=time_constant,
                                period=period)
    context = fixed(estimator, state)
    com = estimator.GetOutputPort("com_measured")
    assert_allclose(com.Eval(context), true_com, atol=1e-9)  # not yet filtered
    context.SetDiscreteState(estimator.EvalUniquePeriodicDiscreteUpdate(context).value())
    assert_allclose(context.get_discrete_state().get_vector().value(),
                    [*slope, 1.0], atol=1e-12)  # started at the measured tilt
    assert_allclose(com.Eval(context), true_com, atol=1e-9)
    assert_allclose(estimator.GetOutputPort("base_sole_tilt").Eval(context), slope,
                    atol=1e-12)
    # The robot level again: the unfiltered tilt output follows at once, the estimate's
    # tilt by a = 1 - exp(-h / T) a tick.
    level = np.concatenate([q0, np.zeros(plant.num_velocities())])
    estimator.GetInputPort("plant_state").FixValue(context, level)
    assert_allclose(estimator.GetOutputPort("base_sole_tilt").Eval(context), np.zeros(3),
                    atol=1e-12)
    context.SetDiscreteState(estimator.EvalUniquePeriodicDiscreteUpdate(context).value())
    a = 1.0 - np.exp(-period / time_constant)
    assert_allclose(context.get_discrete_state().get_vector().value()[:3],
                    (1.0 - a) * slope, atol=1e-12)


@pytest.mark.parametrize("estimator_class", [ComEstimator])
def test_com_estimator_leaves_a_tilt_below_min_tilt_to_the_encoders(estimator_class,
                                                                   model):
    """min_tilt d: a tilt below d (a compliant contact's) is left out, one from 2 d is
    taken in full, between they are blended linearly (1.5 d: half)."""
    humanoid, q0 = model
    plant = humanoid.plant
    d = np.radians(0.25)
    estimates = {}
    for degrees in (0.1, 0.375, 1.0):
        slope = np.radians([degrees, 0.0, 0.0])
        state, anchor, true_com = _on_a_slope(humanoid, q0, slope)
        for min_tilt in (0.0, d):
            estimator = estimator_class(humanoid, plant.num_positions(),
                                        plant.num_velocities(), sole_tilt=True,
                                        min_tilt=min_tilt)
            context = estimator.CreateDefaultContext()
            estimator.GetInputPort("plant_state").FixValue(context, state)
            estimator.GetInputPort("base_limb").FixValue(context, [1.0])
            estimator.GetInputPort("base_sole_pose").FixValue(
                context, AbstractValue.Make(anchor))
            estimates[degrees, min_tilt] = estimator.GetOutputPort(
                "com_measured").Eval(context)
        flat = ComEstimator(humanoid, plant.num_positions(), plant.num_velocities())
        context = flat.CreateDefaultContext()
        flat.GetInputPort("plant_state").FixValue(context, state)
        flat.GetInputPort("base_limb").FixValue(context, [1.0])
        flat.GetInputPort("base_sole_pose").FixValue(context, AbstractValue.Make(anchor))
        estimates[degrees, "flat"] = flat.GetOutputPort("com_measured").Eval(context)
        assert_allclose(estimates[degrees, 0.0], true_com, atol=1e-9)
    assert_allclose(estimates[0.1, d], estimates[0.1, "flat"], atol=1e-12)
    assert_allclose(estimates[1.0, d], estimates[1.0, 0.0], atol=1e-12)
    # Half the tilt: the midpoint of the two estimates to first order in the angle (the
    # second, c_z theta^2 / 8 with theta = 6.5 mrad, is 4e-6 m, in height).
    assert_allclose(estimates[0.375, d],
                    0.5 * (estimates[0.375, 0.0] + estimates[0.375, "flat"]), atol=1e-5)


# ----- both estimators while standing (closed loop) ---------------------------------

def _stand(compensate, times):
    """The humanoid standing on its servos (no dance): root context snapshots by time."""
    scenario = Scenario()
    scenario.dance.waves = []
    built = build_dance_diagram(scenario, compensate=compensate)
    simulator = Simulator(built.diagram)
    root = simulator.get_mutable_context()
    built.plant.SetPositions(built.plant.GetMyMutableContextFromRoot(root),
                             built.initial_q)
    simulator.Initialize()
    readings = {}
    zmp_estimator = find_system(built.diagram, "zmp_estimator")
    for t in times:
        simulator.AdvanceTo(t)
        plant_context = built.plant.GetMyContextFromRoot(root)
        zmp_context = zmp_estimator.GetMyContextFromRoot(root)
        reading = dict(
            com=built.plant.CalcCenterOfMassPositionInWorld(plant_context),
            mass=built.plant.CalcTotalMass(plant_context),
            speed=np.abs(built.plant.GetVelocities(plant_context)).max(),
            **{name: zmp_estimator.GetOutputPort(name).Eval(zmp_context).copy()
               for name in ("zmp_measured", "zmp_valid", "left_cop", "right_cop",
                            "foot_normal_forces")})
        if compensate:
            com_estimator = find_system(built.diagram, "com_estimator")
            reading["com_estimate"] = com_estimator.GetOutputPort("com_measured").Eval(
                com_estimator.GetMyContextFromRoot(root)).copy()
        readings[t] = reading
    return readings


@pytest.fixture(scope="module")
def standing():
    return _stand(compensate=False, times=(0.5, 2.0))


def test_standing_feet_carry_the_weight(standing):
    weight = MASS * GRAVITY
    for t, reading in standing.items():
        assert reading["mass"] == pytest.approx(MASS)
        left, right = reading["foot_normal_forces"]
        # Statics: the feet carry m g (2 %: the small settling sway at 0.5 s), and by
        # the robot's left-right symmetry, half each.
        assert left + right == pytest.approx(weight, rel=0.02), f"t = {t}"
        assert left == pytest.approx(weight / 2, rel=0.02)
        assert right == pytest.approx(weight / 2, rel=0.02)
        assert reading["zmp_valid"][0] == 1.0
    # Settled, the weight is carried to the round-off of the contact solver.
    assert sum(standing[2.0]["foot_normal_forces"]) == pytest.approx(weight, rel=1e-3)


def test_standing_zmp_is_under_the_com(standing):
    early, settled = standing[0.5], standing[2.0]
    # At 0.5 s the robot still sways a little on its servos from the nominal posture
    # (the ZMP leads the CoM by c_z cddot / g, a few mm).
    assert_allclose(early["zmp_measured"], early["com"][:2], atol=1e-2)
    # Settled (speeds < 1e-3), the ZMP is the CoM's projection (statics); what is left
    # of the sway, c_z cddot / g, is some 10 um (0.1 mm allowed).
    assert settled["speed"] < 1e-3
    assert_allclose(settled["zmp_measured"], settled["com"][:2], atol=1e-4)
    # Each foot's center of pressure is under that foot (soles at y = +-0.09 m).
    for reading in standing.values():
        assert reading["left_cop"][1] == pytest.approx(0.09, abs=0.01)
        assert reading["right_cop"][1] == pytest.approx(-0.09, abs=0.01)
        assert_allclose(np.mean([reading["left_cop"], reading["right_cop"]], axis=0),
                        reading["zmp_measured"], atol=1e-3)  # equal loads


def test_com_estimator_matches_the_true_com_when_standing():
    readings = _stand(compensate=True, times=(0.5, 1.5))
    for t, reading in readings.items():
        # Encoders plus the planted-sole assumption: off by the soles' contact
        # penetration (a fraction of a mm) and servo deflection, not more than 2 mm.
        assert_allclose(reading["com_estimate"], reading["com"], atol=2e-3,
                        err_msg=f"t = {t}")
        assert np.linalg.norm(reading["com_estimate"][:2] - reading["com"][:2]) < 1e-3
