"""Soles that ask for corner spheres: four contact points at the rectangle's corners,
the foot's own collision geometry out of contact, the other links still on the ground.
"""

import numpy as np
import pytest
from numpy.testing import assert_allclose
from pydrake.systems.framework import DiagramBuilder

from drake_walk.plant import add_simulated_robot
from drake_walk.robots import make_robot_plant, nominal_posture
from drake_walk.robots.robot import SOLE_SPHERE_PREFIX, sole_corner_positions
from drake_walk.config.scenario import default_scenario


def _build(robot_name):
    scenario = default_scenario(robot_name)
    builder = DiagramBuilder()
    sim = add_simulated_robot(builder, scenario.robot_description(),
                              scenario.servo_gains(), scenario.plant, scenario.ground)
    diagram = builder.Build()
    return scenario, sim, diagram


@pytest.fixture(scope="module")
def g1():
    return _build("g1")


def _ground(sim):
    inspector = sim.scene_graph.model_inspector()
    (ground,) = sim.plant.GetCollisionGeometriesForBody(sim.plant.world_body())
    return inspector, ground


def test_each_sole_has_four_corner_spheres_on_its_rectangle(g1):
    _, sim, diagram = g1
    plant, robot = sim.plant, sim.robot
    inspector, _ = _ground(sim)
    context = plant.CreateDefaultContext()
    for leg, sole in zip(robot.description.legs, robot.sole_frames()):
        spheres = [g for g in plant.GetCollisionGeometriesForBody(sole.body())
                   if SOLE_SPHERE_PREFIX in inspector.GetName(g)]
        assert len(spheres) == 4
        X_WS = sole.CalcPoseInWorld(context)
        X_WB = sole.body().EvalPoseInWorld(context)
        centers = np.array([(X_WS.inverse() @ X_WB @ inspector.GetPoseInFrame(g))
                            .translation() for g in spheres])
        assert_allclose(sorted(map(tuple, centers)),
                        sorted(map(tuple, sole_corner_positions(leg.sole))), atol=1e-12)
        assert all(inspector.GetShape(g).radius() == leg.sole.contact_sphere_radius
                   for g in spheres)


def test_only_the_corner_spheres_of_a_foot_touch_and_other_links_still_do(g1):
    _, sim, _ = g1
    plant, robot = sim.plant, sim.robot
    inspector, ground = _ground(sim)
    feet = {sole.body().index() for sole in robot.sole_frames()}
    checked_links = 0
    for index in plant.GetBodyIndices(robot.model_instance):
        body = plant.get_body(index)
        for g in plant.GetCollisionGeometriesForBody(body):
            corner = SOLE_SPHERE_PREFIX in inspector.GetName(g)
            filtered = inspector.CollisionFiltered(g, ground)
            if index in feet:
                assert filtered != corner, inspector.GetName(g)  # spheres only
            else:
                assert not filtered, inspector.GetName(g)  # a fall is still seen
                checked_links += 1
    assert checked_links > 10
    # self_collision: false, so no two links of the robot collide.
    robot_geometries = [g for index in plant.GetBodyIndices(robot.model_instance)
                        for g in plant.GetCollisionGeometriesForBody(plant.get_body(index))]
    assert all(inspector.CollisionFiltered(a, b) for a in robot_geometries[:20]
               for b in robot_geometries if a != b)


def test_standing_on_the_ground_is_eight_corner_contacts(g1):
    scenario, sim, diagram = g1
    plant, robot = sim.plant, sim.robot
    _, model = make_robot_plant(robot.description)
    q = nominal_posture(model, scenario.gait.com_height, scenario.gait.half_step_width)
    q[robot.body_center_height_index()] -= 0.001  # 1 mm into the ground
    context = diagram.CreateDefaultContext()
    plant_context = plant.GetMyMutableContextFromRoot(context)
    plant.SetPositions(plant_context, q)
    # (The plant's contact results are sampled at its steps; ask geometry directly.)
    query = plant.get_geometry_query_input_port().Eval(plant_context)
    inspector = query.inspector()
    feet = {sole.body().index() for sole in robot.sole_frames()}
    touching = []
    for pair in query.ComputePointPairPenetration():
        bodies = {plant.GetBodyFromFrameId(inspector.GetFrameId(g)).index()
                  for g in (pair.id_A, pair.id_B)}
        names = {inspector.GetName(pair.id_A), inspector.GetName(pair.id_B)}
        assert bodies & feet
        assert any(SOLE_SPHERE_PREFIX in name for name in names), names
        touching.append(pair.depth)
    assert len(touching) == 8
    assert_allclose(touching, 0.001, atol=1e-5)  # each sphere 1 mm into the ground


def test_the_humanoid_keeps_its_own_sole_spheres():
    _, sim, _ = _build("humanoid")
    inspector = sim.scene_graph.model_inspector()
    for sole in sim.robot.sole_frames():
        names = [inspector.GetName(g)
                 for g in sim.plant.GetCollisionGeometriesForBody(sole.body())]
        assert not any(SOLE_SPHERE_PREFIX in name for name in names)
        assert sum("sole" in name for name in names) == 4
