"""Perturbations: pushes, model error, sensor noise and delay, ground; and a short walk
through all of them at once."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from pydrake.systems.framework import DiagramBuilder

from drake_walk.planning.gait_plan import make_footstep_plan
from drake_walk.common.errors import InputError
from drake_walk.config.perturbations import GroundConfig, ModelErrorConfig
from drake_walk.plant import add_simulated_robot
from drake_walk.plant.disturbances import (
    JointEncoderNoise,
    perturbed_inertias,
    push_force_vector,
    push_start_time,
)
from drake_walk.plant.ground import unevenness_tiles
from drake_walk.config.scenario import PushConfig, Scenario


def test_a_push_along_a_direction_and_the_default_along_y():
    assert_allclose(push_force_vector(PushConfig(force=200.0)), [0.0, 200.0, 0.0],
                    atol=1e-12)
    assert_allclose(push_force_vector(PushConfig(force=100.0, direction_degrees=225.0)),
                    [-100 / math.sqrt(2), -100 / math.sqrt(2), 0.0], atol=1e-12)


def test_a_push_at_a_gait_phase_starts_that_far_into_its_step():
    scenario = Scenario()
    footsteps = make_footstep_plan(scenario)
    push = PushConfig(force=1.0, start_phase=0.25, phase_step=4)
    T = scenario.gait.step_period
    assert push_start_time(push, footsteps) == pytest.approx(
        footsteps.steps[4].liftoff_time + 0.25 * T)
    assert push_start_time(PushConfig(start_time=3.0), footsteps) == 3.0


@pytest.mark.parametrize("change, field", [
    ({"start_phase": 1.0}, "walk.push.start_phase"),
    ({"start_phase": 0.5, "phase_step": 10}, "walk.push.phase_step"),
    ({"direction_degrees": math.inf}, "walk.push.direction_degrees"),
])
def test_bad_push_fields_are_named(change, field):
    scenario = Scenario()
    for name, value in change.items():
        setattr(scenario.walk.push, name, value)
    with pytest.raises(InputError, match=field.replace(".", r"\.")):
        scenario.validate()


@pytest.mark.parametrize("group, name, value", [
    ("model_error", "mass_scale", -0.1), ("model_error", "com_shift", [0.0, 0.0]),
    ("sensors", "joint_position_noise", -1.0), ("sensors", "delay", math.nan),
    ("ground", "friction", 0.0), ("ground", "tilt_degrees", [60.0, 0.0]),
    ("ground", "unevenness", 0.5),
])
def test_bad_perturbation_fields_are_named(group, name, value):
    scenario = Scenario()
    setattr(getattr(scenario, group), name, value)
    with pytest.raises(InputError, match=f"{group}.{name}"):
        scenario.validate()


def _simulated(scenario, footsteps=None):
    builder = DiagramBuilder()
    sim = add_simulated_robot(builder, scenario.robot_description(),
                              scenario.servo_gains(), scenario.plant, scenario.ground,
                              footsteps)
    return sim


def test_model_error_scales_each_link_within_its_bound_and_shifts_the_com():
    scenario = Scenario()
    sim = _simulated(scenario)
    plant, robot = sim.plant, sim.robot
    inertias = perturbed_inertias(plant, robot, ModelErrorConfig(mass_scale=0.1, seed=7))
    ratios = np.array([inertias[i].get_mass() / plant.get_body(i).default_mass()
                       for i in inertias])
    assert np.all((ratios >= 0.9) & (ratios <= 1.1)) and ratios.std() > 0.01
    same = perturbed_inertias(plant, robot, ModelErrorConfig(mass_scale=0.1, seed=7))
    assert all(same[i].get_mass() == inertias[i].get_mass() for i in inertias)
    # A CoM shift alone: the whole robot's CoM moves by it (body center frame).
    shift = np.array([0.01, -0.005, 0.002])
    shifted = perturbed_inertias(plant, robot, ModelErrorConfig(com_shift=list(shift)))
    context = plant.CreateDefaultContext()
    nominal = plant.CalcCenterOfMassPositionInWorld(context)
    for index, inertia in shifted.items():
        plant.get_body(index).SetSpatialInertiaInBodyFrame(context, inertia)
    R_WB = robot.body_center().EvalPoseInWorld(context).rotation().matrix()
    assert_allclose(plant.CalcCenterOfMassPositionInWorld(context) - nominal,
                    R_WB @ shift, atol=1e-12)


def test_joint_encoder_noise_is_seeded_and_leaves_the_floating_base_exact():
    noise = JointEncoderNoise(5, [2, 3], sigma=1e-3, period=0.005, seed=3)
    context = noise.CreateDefaultContext()
    noise.get_input_port().FixValue(context, np.zeros(5))
    samples = []
    for k in range(400):
        context.SetTime(k * 0.005)
        samples.append(noise.get_output_port().Eval(context).copy())
    samples = np.array(samples)
    assert np.all(samples[:, [0, 1, 4]] == 0.0)
    assert samples[:, 2:4].std() == pytest.approx(1e-3, rel=0.15)
    context.SetTime(0.0)
    assert_allclose(noise.get_output_port().Eval(context), samples[0])


def test_unevenness_tiles_lie_under_the_footsteps_within_the_height():
    scenario = Scenario()
    footsteps = make_footstep_plan(scenario)
    ground = GroundConfig(unevenness=0.005, seed=2)
    tiles = unevenness_tiles(ground, footsteps, [(0.2, 0.1), (0.2, 0.1)])
    assert len(tiles) == len(footsteps.steps)
    heights = np.array([t[3] for t in tiles])
    assert np.all((heights >= 0) & (heights <= 0.005)) and heights.std() > 0
    assert [t[0][:2] for t in tiles] == [(s.x, s.y) for s in footsteps.steps]
    assert unevenness_tiles(GroundConfig(), footsteps, [(0.2, 0.1)] * 2) == []
    scenario.ground = ground
    sim = _simulated(scenario, footsteps)
    inspector = sim.scene_graph.model_inspector()
    names = [inspector.GetName(g) for g in inspector.GetAllGeometryIds()]
    assert sum("ground_tile_" in n for n in names) >= len(tiles)


def test_a_short_walk_through_every_perturbation_at_once_lands_its_steps():
    from drake_walk.studies.sweep.trial import walk_row

    scenario = Scenario()
    scenario.walk.steps = 2
    scenario.walk.initial_standing_time = scenario.walk.final_standing_time = 0.3
    scenario.walk.push = PushConfig(force=60.0, direction_degrees=45.0,
                                    start_phase=0.5, phase_step=1)
    scenario.model_error = ModelErrorConfig(mass_scale=0.05, seed=1)
    scenario.sensors.joint_position_noise = 1e-4
    scenario.sensors.contact_force_noise = 1.0
    scenario.sensors.delay = 0.005
    scenario.ground = GroundConfig(friction=0.6, tilt_degrees=[0.5, -0.5],
                                   unevenness=0.002)
    scenario.validate()
    metrics = walk_row(scenario, feedforward_only=False)
    assert not metrics["fell"] and metrics["steps_completed"] == 2, metrics


def test_preflight_times_a_push_by_its_phase_when_it_has_one():
    from drake_walk.runs.preflight import check_runnable

    scenario = Scenario()
    scenario.walk.steps = 2
    # start_time keeps its default (5 s, after this walk's end): the phase decides.
    scenario.walk.push = PushConfig(force=60.0, start_phase=0.5, phase_step=1)
    check_runnable(scenario, "walk")
    scenario.walk.push = PushConfig(force=60.0, start_time=5.0)
    with pytest.raises(InputError, match=r"^walk.push.start_time = 5.0: the walk ends at "
                                         r"4.8 s, so the push .* would never happen"):
        check_runnable(scenario, "walk")


def test_gains_outside_the_exact_region_run_only_when_allowed():
    from drake_walk.builders.walk import build_walk_diagram

    scenario = Scenario()
    scenario.walk.steps = 1
    scenario.controller.k_p = [3.0, 5.0]  # k_p > k_c = 3.8 on y: unstable in theory
    with pytest.raises(InputError, match="unstable"):
        build_walk_diagram(scenario)
    scenario.controller.allow_unstable_gains = True
    assert build_walk_diagram(scenario).duration > 0


def test_the_ground_height_is_that_of_the_tilted_plane():
    from pydrake.math import RollPitchYaw, RotationMatrix

    from drake_walk.config.perturbations import ground_height
    for tilt in ([2.0, 0.0], [0.0, -2.0], [1.5, 3.0]):
        R = RotationMatrix(RollPitchYaw(*np.radians(tilt), 0.0)).matrix()
        for u, v in [(1.0, 0.3), (-0.5, 2.0)]:
            point = R @ np.array([u, v, 0.0])  # on the tilted plane
            assert ground_height(tilt, point[0], point[1]) == pytest.approx(
                point[2], abs=1e-12)
    assert ground_height([0.0, 0.0], 3.0, -1.0) == 0.0


def test_the_ground_has_the_scenarios_friction_and_tilt():
    scenario = Scenario()
    scenario.ground = GroundConfig(friction=0.3, tilt_degrees=[2.0, 0.0])
    sim = _simulated(scenario)
    inspector = sim.scene_graph.model_inspector()
    (ground,) = [g for g in inspector.GetAllGeometryIds()
                 if inspector.GetName(g).endswith("ground")]
    friction = inspector.GetProximityProperties(ground).GetProperty(
        "material", "coulomb_friction")
    assert friction.static_friction() == friction.dynamic_friction() == 0.3
    # The box's top face (its center + half its depth along its z) is the tilted plane.
    X_WG = inspector.GetPoseInFrame(ground)
    top = X_WG.multiply([0.0, 0.5, 0.5])  # 0.5 m to the left on the top face
    assert top[2] == pytest.approx(0.5 * math.sin(math.radians(2.0)), abs=1e-12)
