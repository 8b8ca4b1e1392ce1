"""The humanoid model and drake_walk.robots on it: mass, kinematics, nominal posture,
contact."""

import importlib.util

import numpy as np
import pytest
from humanoid_model import (
    HUMANOID,
    LIMB_NAMES,
    make_humanoid_plant,
    nominal_arm_posture,
    nominal_posture,
)
from numpy.testing import assert_allclose
from pydrake.geometry import HalfSpace, Sphere
from pydrake.math import RigidTransform
from pydrake.multibody.plant import (
    AddMultibodyPlant,
    AddMultibodyPlantSceneGraph,
    CoulombFriction,
    MultibodyPlantConfig,
)
from pydrake.multibody.tree import (
    JacobianWrtVariable,
    PdControllerGains,
    SpatialInertia,
)
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from drake_walk.common.paths import models_dir
from drake_walk.robots import add_robot, make_robot

PAPER_MASS = 67.68       # [kg]
PAPER_COM_HEIGHT = 0.687  # [m]
HALF_STEP_WIDTH = 0.09   # [m]
LEG_GAINS = PdControllerGains(p=5000.0, d=100.0)   # [N m/rad], [N m s/rad]
ARM_GAINS = PdControllerGains(p=300.0, d=10.0)


@pytest.fixture(scope="module")
def kinematic():
    plant, humanoid = make_humanoid_plant()
    return plant, humanoid, nominal_posture(humanoid)


@pytest.fixture(scope="module")
def with_geometry():
    """The humanoid in a diagram with SceneGraph, its nominal posture set."""
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, 0.0)
    humanoid_instance = add_robot(plant, HUMANOID)[0]
    plant.Finalize()
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    humanoid = make_robot(plant, humanoid_instance, HUMANOID)
    plant.SetPositions(plant.GetMyMutableContextFromRoot(context), nominal_posture(humanoid))
    return diagram, plant, scene_graph, humanoid, context


def _context_at(plant, q):
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q)
    return context


def test_urdf_is_generated_from_its_tables():
    # The checked-in URDF must be what make_humanoid_urdf.py writes, or its numbers drift.
    path = models_dir() / "humanoid" / "make_humanoid_urdf.py"
    spec = importlib.util.spec_from_file_location("make_humanoid_urdf", path)
    generator = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(generator)
    assert (models_dir() / "humanoid" / "humanoid.urdf").read_text() == generator.build()


def test_total_mass_is_the_papers(kinematic):
    plant, humanoid, _ = kinematic
    context = plant.CreateDefaultContext()
    assert_allclose(plant.CalcTotalMass(context, [humanoid.model_instance]), PAPER_MASS,
                    rtol=0, atol=1e-9)
    assert humanoid.model_file == "models/humanoid/humanoid.urdf"


def test_limbs_have_six_joints_from_the_body_center_out(kinematic):
    plant, humanoid, _ = kinematic
    assert tuple(humanoid.limbs) == LIMB_NAMES
    assert humanoid.limbs["left_leg"].joint_names == (
        "left_hip_yaw", "left_hip_roll", "left_hip_pitch", "left_knee", "left_ankle_pitch",
        "left_ankle_roll")
    assert humanoid.limbs["right_arm"].joint_names == (
        "right_shoulder_pitch", "right_shoulder_roll", "right_shoulder_yaw", "right_elbow",
        "right_wrist_yaw", "right_wrist_pitch")
    all_q = np.concatenate([limb.q_indices for limb in humanoid.limbs.values()])
    all_v = np.concatenate([limb.v_indices for limb in humanoid.limbs.values()])
    assert len(set(all_q)) == len(set(all_v)) == 24
    assert set(all_q).isdisjoint(humanoid.floating_q_indices())
    assert set(all_v).isdisjoint(humanoid.floating_v_indices())
    assert plant.num_positions() == 31 and plant.num_velocities() == 30
    for limb in humanoid.limbs.values():
        assert len(limb.joint_names) == 6
        for name, i_q, i_v in zip(limb.joint_names, limb.q_indices, limb.v_indices):
            joint = plant.GetJointByName(name)
            assert (joint.num_positions(), joint.position_start(), joint.velocity_start()) \
                == (1, i_q, i_v)
    # The end frame of a leg is its sole, on the foot; the body center is the pelvis.
    assert humanoid.end_frame("left_leg").body().name() == "left_foot"
    assert humanoid.body_center_frame().body().name() == "pelvis"
    assert humanoid.body_center_frame().body().is_floating_base_body()


def test_every_joint_has_an_actuator_with_an_effort_limit(kinematic):
    plant, humanoid, _ = kinematic
    actuators = [plant.get_joint_actuator(i)
                 for i in plant.GetJointActuatorIndices(humanoid.model_instance)]
    assert len(actuators) == 24
    actuated = {a.joint().name() for a in actuators}
    assert actuated == {n for limb in humanoid.limbs.values() for n in limb.joint_names}
    for actuator in actuators:
        limit = actuator.effort_limit()
        is_leg = any(k in actuator.joint().name() for k in ("hip", "knee", "ankle"))
        assert np.isfinite(limit) and (150 <= limit <= 300 if is_leg else 40 <= limit <= 80)


def test_nominal_com_is_at_the_papers_height_over_the_sole_midpoint(kinematic):
    plant, humanoid, q = kinematic
    context = _context_at(plant, q)
    com = plant.CalcCenterOfMassPositionInWorld(context, [humanoid.model_instance])
    # IK solves to ~1e-8 m; 1e-6 m is the tolerance nominal_posture itself checks.
    assert_allclose(com, [0.0, 0.0, PAPER_COM_HEIGHT], atol=1e-6)


def test_nominal_soles_are_flat_on_the_ground_and_pelvis_upright(kinematic):
    plant, humanoid, q = kinematic
    context = _context_at(plant, q)
    for limb, y in (("left_leg", HALF_STEP_WIDTH), ("right_leg", -HALF_STEP_WIDTH)):
        X_WS = humanoid.end_frame(limb).CalcPoseInWorld(context)
        assert_allclose(X_WS.translation(), [0.0, y, 0.0], atol=1e-6)
        assert_allclose(X_WS.rotation().matrix(), np.eye(3), atol=1e-6)
    X_WP = humanoid.body_center_frame().CalcPoseInWorld(context)
    assert_allclose(X_WP.rotation().matrix(), np.eye(3), atol=1e-6)
    # The ankle axes are 0.034 m behind the sole center (paper: c_x = 0.034 m over them).
    p_WA = plant.GetBodyByName("left_ankle_link").EvalPoseInWorld(context).translation()
    assert_allclose(p_WA[0], -0.034, atol=1e-6)


def test_nominal_posture_bends_the_knees_within_joint_limits(kinematic):
    plant, humanoid, q = kinematic
    for side in ("left", "right"):
        knee = q[humanoid.limbs[f"{side}_leg"].q_indices[3]]
        assert 0.3 < knee < 1.2
        assert_allclose(q[humanoid.limbs[f"{side}_arm"].q_indices],
                        nominal_arm_posture(f"{side}_arm"), atol=1e-9)
    margin = 0.05  # [rad]: strictly inside, so servos have room around the posture
    lower, upper = plant.GetPositionLowerLimits(), plant.GetPositionUpperLimits()
    joints = np.concatenate([limb.q_indices for limb in humanoid.limbs.values()])
    elbows = [humanoid.limbs[a].q_indices[3] for a in ("left_arm", "right_arm")]
    assert np.all(lower[joints] + margin <= q[joints]), "nominal posture below a lower limit"
    assert np.all(q[joints] <= upper[joints] - margin), "nominal posture above an upper limit"
    # Knees bend positively, elbows negatively (both about +y).
    assert lower[humanoid.limbs["left_leg"].q_indices[3]] == 0.0
    assert np.all(upper[elbows] == 0.0)


def test_left_and_right_are_mirror_images(kinematic):
    plant, humanoid, q = kinematic
    mirror = np.array([-1, -1, 1, 1, 1, -1])  # yaw, roll flip; pitches keep
    arm_mirror = np.array([1, -1, -1, 1, -1, 1])
    for kind, sign in (("leg", mirror), ("arm", arm_mirror)):
        left = q[humanoid.limbs[f"left_{kind}"].q_indices]
        right = q[humanoid.limbs[f"right_{kind}"].q_indices]
        assert_allclose(right, sign * left, atol=1e-6)


def test_stretched_legs_put_the_com_above_the_nominal_height(kinematic):
    plant, humanoid, _ = kinematic
    context = plant.CreateDefaultContext()   # all joints zero: legs straight down
    z_sole = humanoid.end_frame("left_leg").CalcPoseInWorld(context).translation()[2]
    plant.SetFreeBodyPose(context, humanoid.body_center_frame().body(),
                          RigidTransform([0.0, 0.0, -z_sole]))
    com = plant.CalcCenterOfMassPositionInWorld(context, [humanoid.model_instance])
    assert 0.74 < com[2] < 0.80
    assert com[2] > PAPER_COM_HEIGHT + 0.05   # 0.687 m needs a clear knee bend
    # Feet at y = +-0.09 with the legs vertical.
    p_WS = humanoid.end_frame("right_leg").CalcPoseInWorld(context).translation()
    assert_allclose(p_WS[:2], [0.034, -HALF_STEP_WIDTH], atol=1e-12)


def test_limb_jacobians_are_full_rank_in_the_nominal_posture(kinematic):
    plant, humanoid, q = kinematic
    context = _context_at(plant, q)
    pelvis = humanoid.body_center_frame()
    for name, limb in humanoid.limbs.items():
        J = plant.CalcJacobianSpatialVelocity(context, JacobianWrtVariable.kV,
                                              humanoid.end_frame(name), np.zeros(3),
                                              pelvis, pelvis)[:, limb.v_indices]
        assert np.linalg.svd(J, compute_uv=False).min() > 0.02, name


def test_nominal_posture_is_memoized_and_returns_copies(kinematic, monkeypatch):
    import drake_walk.robots.posture as robot
    _, humanoid, q = kinematic

    def no_second_solve(*args):
        raise AssertionError("nominal_posture solved its IK again instead of memoizing")

    monkeypatch.setattr(robot, "_solve_nominal_posture", no_second_solve)
    again = nominal_posture(humanoid)
    assert_allclose(again, q, atol=0)
    again[:] = 0.0
    assert_allclose(nominal_posture(humanoid), q, atol=0)


def test_unreachable_com_height_raises():
    _, humanoid = make_humanoid_plant()
    with pytest.raises(RuntimeError, match="no posture"):
        nominal_posture(humanoid, com_height=0.95)


def test_nominal_posture_on_a_plant_with_other_bodies(kinematic):
    _, _, q_alone = kinematic
    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlantSceneGraph(builder, 0.0)
    # A heavy ground slab welded to the world, and a free box added before the humanoid
    # (it shifts the humanoid's q indices and would pull an all-bodies CoM away).
    ground = plant.AddModelInstance("ground")
    slab = plant.AddRigidBody("slab", ground,
                              SpatialInertia.SolidBoxWithMass(500.0, 4.0, 4.0, 0.1))
    plant.WeldFrames(plant.world_frame(), slab.body_frame(), RigidTransform([1, 2, -0.05]))
    clutter = plant.AddModelInstance("clutter")
    plant.AddRigidBody("box", clutter, SpatialInertia.SolidBoxWithMass(30.0, 0.3, 0.3, 0.3))
    instance = add_robot(plant, HUMANOID)[0]
    plant.Finalize()
    humanoid = make_robot(plant, instance, HUMANOID)
    q = nominal_posture(humanoid)
    assert plant.num_positions() == 31 + 7
    context = _context_at(plant, q)
    assert_allclose(plant.CalcCenterOfMassPositionInWorld(context, [instance]),
                    [0.0, 0.0, PAPER_COM_HEIGHT], atol=1e-6)
    # The same posture as on the humanoid-only plant, joint by joint.
    _, alone, _ = kinematic
    for name, limb in humanoid.limbs.items():
        assert_allclose(q[limb.q_indices], q_alone[alone.limbs[name].q_indices], atol=1e-6)
    assert_allclose(q[humanoid.floating_q_indices()], q_alone[alone.floating_q_indices()],
                    atol=1e-6)


def test_each_sole_has_four_contact_spheres_on_the_sole_plane(with_geometry):
    diagram, plant, scene_graph, humanoid, context = with_geometry
    inspector = scene_graph.model_inspector()
    for limb in ("left_leg", "right_leg"):
        sole = humanoid.end_frame(limb)
        ids = plant.GetCollisionGeometriesForBody(sole.body())
        spheres = [i for i in ids if isinstance(inspector.GetShape(i), Sphere)]
        assert len(ids) == len(spheres) == 4
        X_SF = sole.GetFixedPoseInBodyFrame().inverse()
        corners = []
        for i in spheres:
            p_SG = (X_SF @ inspector.GetPoseInFrame(i)).translation()
            radius = inspector.GetShape(i).radius()
            assert_allclose(p_SG[2] - radius, 0.0, atol=1e-12)   # lowest point on the sole
            assert 0.0 < radius <= 0.01
            corners.append(p_SG[:2])
            friction = inspector.GetProximityProperties(i).GetProperty("material",
                                                                       "coulomb_friction")
            assert friction.static_friction() == friction.dynamic_friction() == 1.0
        corners = np.array(corners)
        # A 0.22 m x 0.12 m support rectangle centered on the sole frame.
        assert_allclose(np.ptp(corners, axis=0), [0.22, 0.12], atol=1e-12)
        assert_allclose(corners.mean(axis=0), [0.0, 0.0], atol=1e-12)


def test_collision_shapes_detect_falls_and_self_collisions_are_filtered(with_geometry):
    diagram, plant, scene_graph, humanoid, context = with_geometry
    inspector = scene_graph.model_inspector()
    for name in ("pelvis", "torso", "head", "left_thigh", "right_shank", "left_upper_arm",
                 "right_forearm", "left_hand_link"):
        assert plant.GetCollisionGeometriesForBody(plant.GetBodyByName(name)), name
    ids = [i for b in plant.GetBodyIndices(humanoid.model_instance)
           for i in plant.GetCollisionGeometriesForBody(plant.get_body(b))]
    assert all(inspector.CollisionFiltered(a, b) for a in ids for b in ids if a < b)
    # Standing in the nominal posture no humanoid geometry touches another.
    query = scene_graph.get_query_output_port().Eval(scene_graph.GetMyContextFromRoot(context))
    assert query.ComputePointPairPenetration() == []


def test_robot_stands_under_joint_pd_control():
    builder = DiagramBuilder()
    config = MultibodyPlantConfig(time_step=1e-3, discrete_contact_approximation="sap",
                                  contact_model="point")
    plant, _ = AddMultibodyPlant(config, builder)
    plant.RegisterCollisionGeometry(plant.world_body(), RigidTransform(), HalfSpace(),
                                    "ground", CoulombFriction(1.0, 1.0))
    instance = add_robot(plant, HUMANOID)[0]
    plant.Finalize()
    humanoid = make_robot(plant, instance, HUMANOID)
    legs = {n for limb in ("left_leg", "right_leg") for n in humanoid.limbs[limb].joint_names}
    actuators = [plant.get_joint_actuator(i) for i in plant.GetJointActuatorIndices(instance)]
    for actuator in actuators:
        actuator.set_controller_gains(LEG_GAINS if actuator.joint().name() in legs
                                      else ARM_GAINS)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    plant_context = plant.GetMyMutableContextFromRoot(simulator.get_mutable_context())
    q = nominal_posture(humanoid)
    plant.SetPositions(plant_context, q)
    q_desired = np.array([q[a.joint().position_start()] for a in actuators])
    plant.get_desired_state_input_port(instance).FixValue(
        plant_context, np.concatenate([q_desired, np.zeros(len(actuators))]))
    plant.get_actuation_input_port(instance).FixValue(plant_context, np.zeros(len(actuators)))

    pelvis = humanoid.body_center_frame().body()
    z0 = pelvis.EvalPoseInWorld(plant_context).translation()[2]
    heights = []
    for k in range(1, 21):
        simulator.AdvanceTo(0.1 * k)
        heights.append(pelvis.EvalPoseInWorld(plant_context).translation()[2])
    # Contact penetration and gravity sag under PD: ~1.5 mm with these gains.
    assert np.max(np.abs(np.array(heights) - z0)) < 0.005
    assert np.max(np.abs(np.diff(heights[-5:]))) < 1e-4     # settled, not sinking
    final = plant.GetPositions(plant_context)
    tracking = np.abs(np.array([final[a.joint().position_start()] for a in actuators])
                      - q_desired)
    assert tracking.max() < 0.02
    for limb, y in (("left_leg", HALF_STEP_WIDTH), ("right_leg", -HALF_STEP_WIDTH)):
        p_WS = humanoid.end_frame(limb).CalcPoseInWorld(plant_context).translation()
        assert_allclose(p_WS[:2], [0.0, y], atol=0.003)   # the feet did not slide
