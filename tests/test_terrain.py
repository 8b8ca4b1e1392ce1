"""Known terrain (ramps, stairs, platforms): the scenario's fields and their refusals,
the surface queries, footsteps placed on the surfaces, the plant's geometry, the
resolver and swing planner on terrain, and closed-loop walks up a step and a ramp."""

import dataclasses
import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from pydrake.common.value import AbstractValue
from pydrake.common.yaml import yaml_load_typed
from pydrake.math import RigidTransform
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
from pydrake.systems.framework import DiagramBuilder

from resolver_rig import COM_HEIGHT, resolver_rig

from drake_walk.common.errors import InputError
from drake_walk.common.paths import scenarios_dir
from drake_walk.config.perturbations import GroundConfig
from drake_walk.config.scenario import Scenario, WalkCommand, load_scenario
from drake_walk.config.terrain import (
    RampConfig,
    StairsConfig,
    StepConfig,
    terrain_profile,
)
from drake_walk.gait.footsteps import Side, footstep_plan_from_list
from drake_walk.planning.gait_plan import (
    DESCENT_KEEPING_ITS_END,
    SWING_EDGE_MARGIN,
    TREAD_MARGIN,
    make_footstep_plan,
    move_onto_tread,
    online_known_terrain,
)
from drake_walk.plant.ground import add_ground, feature_boxes
from drake_walk.runs.preflight import check_runnable
from drake_walk.gait.swing import SwingFootTrajectory, swing_clearance
from drake_walk.systems import SwingFootPlanner

SCENARIOS = scenarios_dir()
SOLE = (0.22, 0.12)  # the humanoid's sole [m]


def stairs_ground(**overrides) -> GroundConfig:
    stairs = dict(start=1.0, rise=0.1, run=0.25, count=3, direction="up", landing=1.0)
    stairs.update(overrides)
    return GroundConfig(stairs=[StairsConfig(**stairs)])


# ----- the scenario's fields --------------------------------------------------------------


def test_features_load_from_yaml_as_nested_lists():
    ground = yaml_load_typed(schema=GroundConfig, data="""
ramps:
  - {start: 3.0, length: 1.0, angle_degrees: -5, known: false}
stairs:
  - {start: 0.5, rise: 0.1, run: 0.25, count: 3}
steps:
  - {start: 5.0, length: 0.5, height: 0.04}
""")
    ground.validate()
    assert ground.ramps[0] == RampConfig(3.0, 1.0, -5.0, known=False)
    assert ground.stairs[0].direction == "up" and ground.stairs[0].known
    assert ground.steps[0] == StepConfig(5.0, 0.5, 0.04)


@pytest.mark.parametrize("ground, message", [
    (GroundConfig(ramps=[RampConfig(angle_degrees=25.0)]),
     "ground.ramps[0].angle_degrees = 25.0: must be within +-20"),
    (GroundConfig(ramps=[RampConfig(angle_degrees=0.0)]),
     "ground.ramps[0].cross_angle_degrees = 0.0: a ramp slopes along x"),
    (GroundConfig(ramps=[RampConfig(angle_degrees=3.0, cross_angle_degrees=2.0)]),
     "ground.ramps[0].cross_angle_degrees = 2.0: a ramp slopes along x"),
    (GroundConfig(friction=0.05, ramps=[RampConfig(angle_degrees=0.0,
                                                   cross_angle_degrees=-4.0)]),
     "ground.ramps[0].cross_angle_degrees = -4.0: steeper than ground.friction"),
    (GroundConfig(friction=0.1, ramps=[RampConfig(angle_degrees=8.0)]),
     "ground.ramps[0].angle_degrees = 8.0: steeper than ground.friction = 0.1"),
    (GroundConfig(ramps=[RampConfig(length=0.0)]),
     "ground.ramps[0].length = 0.0: must be > 0"),
    (stairs_ground(direction="sideways"),
     "ground.stairs[0].direction = 'sideways': must be 'up' or 'down'"),
    (stairs_ground(rise=-0.1), "ground.stairs[0].rise = -0.1: must be >= 0"),
    (stairs_ground(count=0), "ground.stairs[0].count = 0: must be an integer"),
    (GroundConfig(steps=[StepConfig(height=0.0)]),
     "ground.steps[0].height = 0.0: must be > 0"),
    (GroundConfig(stairs=[StairsConfig(start=1.0)], steps=[StepConfig(start=2.0)]),
     "ground.steps[0].start = 2.0: overlaps ground.stairs[0] (from 1 to 3 m)"),
])
def test_a_bad_feature_is_refused_naming_its_field(ground, message):
    with pytest.raises(InputError) as error:
        ground.validate()
    assert message in str(error.value)
    assert "\n" not in str(error.value)


def test_preflight_refuses_a_run_shorter_than_the_sole():
    scenario = load_scenario(SCENARIOS / "stairs.yaml")
    scenario.ground.stairs[0].run = 0.2
    with pytest.raises(InputError, match=r"ground.stairs\[0\].run = 0.2: shorter than "
                                         r"the sole \(0.22 m\)"):
        check_runnable(scenario, "walk")


def test_preflight_refuses_a_rise_the_legs_do_not_reach():
    scenario = load_scenario(SCENARIOS / "stairs.yaml")
    scenario.gait.com_height = 0.687  # the default: the knees nearly straight
    with pytest.raises(InputError, match=r"ground.stairs\[0\].rise = 0.12: beyond what "
                                         r"the legs of robot 'humanoid'"):
        check_runnable(scenario, "walk")
    scenario.gait.com_height = 0.62  # the scenario's: it reaches
    check_runnable(scenario, "walk")


def test_preflight_refuses_a_ramp_whose_plan_straightens_a_leg():
    # G1 at its own 0.67 m on a +8 degree ramp: the plan's motion needs the resolution's
    # damping from t = 5.6 s (a leg straight), and the walk falls at 8.6 s; 3 cm lower
    # it walks (docs/terrain.md), and the plan needs no damping.
    g1 = load_scenario(SCENARIOS / "ramp.yaml", robot="g1")
    g1.ground.ramps[0].start, g1.ground.ramps[0].angle_degrees = 0.43, 8.0
    with pytest.raises(InputError, match=r"^ground.ramps\[0\].angle_degrees = 8.0: the "
                                         r"plan would straighten the left_leg of robot "
                                         r"'g1' at gait.com_height = 0.67 .*: beyond "
                                         r"the leg's reach; lower gait.com_height\)$"):
        check_runnable(g1, "walk")
    g1.gait.com_height = 0.64
    check_runnable(g1, "walk")
    g1.ground.ramps[0].angle_degrees = -8.0  # down it walks at 0.67 m
    g1.gait.com_height = 0.67
    check_runnable(g1, "walk")


def test_preflight_refuses_a_slope_beyond_the_ankles_range():
    # G1's ankle roll reaches +-0.262 rad; standing on a 12 degree sideways ramp its
    # left sole would need 0.273 rad. The humanoid's +-0.5 rad take it.
    g1 = load_scenario(SCENARIOS / "sideways_ramp.yaml", robot="g1")
    g1.ground.ramps[0].cross_angle_degrees = 12.0
    with pytest.raises(InputError, match=r"^ground.ramps\[0\].cross_angle_degrees = 12.0: "
                                         r"beyond the ankle range of robot 'g1': standing "
                                         r"on it needs joint 'left_ankle_roll_joint' at "
                                         r"0.273 rad, outside its limits \[-0.262, 0.262\]"):
        check_runnable(g1, "walk")
    g1.ground.ramps[0].cross_angle_degrees = 10.0
    check_runnable(g1, "walk")
    flat = load_scenario(robot="g1")
    flat.ground.tilt_degrees = [-12.0, 0.0]  # unknown to the controller, as real
    with pytest.raises(InputError, match=r"^ground.tilt_degrees = \[-12.0, 0.0\]: beyond "
                                         r"the ankle range .* 'right_ankle_roll_joint'"):
        check_runnable(flat, "walk")
    humanoid = load_scenario(SCENARIOS / "sideways_ramp.yaml")
    humanoid.ground.ramps[0].cross_angle_degrees = 12.0
    check_runnable(humanoid, "walk")


def test_the_ankle_angles_on_a_tilt_turn_the_sole_exactly():
    from pydrake.math import RotationMatrix

    from drake_walk.runs.preflight import ankle_angles_on_tilt
    from humanoid_model import make_humanoid_plant, nominal_posture

    _, humanoid = make_humanoid_plant()
    q0 = nominal_posture(humanoid, COM_HEIGHT)
    nominal = ankle_angles_on_tilt(humanoid, q0, RotationMatrix())
    for tilt, turned in ((RotationMatrix.MakeXRotation(0.2), 1),
                         (RotationMatrix.MakeYRotation(-0.3), 0)):
        # The humanoid's ankle pitch axis is the sole's y, its roll axis the sole's x:
        # the tilt is all one joint's.
        for leg, before in zip(ankle_angles_on_tilt(humanoid, q0, tilt), nominal):
            change = [after[1] - was[1] for after, was in zip(leg, before)]
            assert abs(change[turned]) == pytest.approx(abs(tilt.ToAngleAxis().angle()),
                                                        abs=1e-9)
            assert change[1 - turned] == pytest.approx(0.0, abs=1e-9)


def test_a_steered_walk_puts_its_footsteps_on_the_known_terrain():
    scenario = Scenario()
    scenario.walk.commands = [WalkCommand(time=1.0, forward=0.2), WalkCommand(time=4.0)]
    scenario.ground = stairs_ground(rise=0.06)
    scenario.validate()
    check_runnable(scenario, "walk")  # walk.steps' plan, never walked, is not checked
    terrain = online_known_terrain(scenario)
    assert terrain.sole_length == SOLE[0] and terrain.sole_width == SOLE[1]
    assert online_known_terrain(Scenario()) is None  # flat ground: nothing to place
    # Up the stairs in steps of 0.2 m: the landing astride the first riser (x = 1.0)
    # is more than the 0.1 m a fixed plan may move it from a tread (refused there), so
    # the steered step is shortened short of it; the other foot then steps onto the
    # first tread from beside it, and the next one over the second riser the same way
    # (at most the longest step ahead of the other foot, it would land astride it).
    profile = terrain_profile(scenario.ground)
    assert move_onto_tread(profile, 1.0, 0.09, 0.0, *SOLE, 0.1) is None
    rows = [(Side(k % 2), 0.2 * (k + 1), 0.09 if k % 2 == 0 else -0.09, 0.0)
            for k in range(7)]
    placed = terrain.place(footstep_plan_from_list(scenario.gait, rows)).steps
    flat_end = 1.0 - 0.5 * SOLE[0] - TREAD_MARGIN
    crossing = SOLE[0] + 2 * TREAD_MARGIN
    assert [s.x for s in placed] == pytest.approx(
        [0.2, 0.4, 0.6, 0.8, flat_end, flat_end + crossing, flat_end + 2 * crossing])
    assert [s.z for s in placed] == pytest.approx([0.0] * 5 + [0.06, 0.12])
    for step in placed:
        assert profile.sole_surface(step.x, step.y, step.yaw, *SOLE) is not None
    # What cannot be placed is refused (a swing too low for the riser), and the
    # online walk then stands (tests/test_online_walk.py).
    scenario.walk.step_height = 0.02
    with pytest.raises(InputError, match="step_height = 0.02"):
        online_known_terrain(scenario).place(footstep_plan_from_list(scenario.gait, rows))


def test_a_steered_step_catches_up_by_at_most_a_step_and_crosses_an_edge():
    """After a step shortened short of an edge, the next lands at most the longest step
    ahead of it; where that would shorten it too, it steps over the edge from there
    (sole length and two tread margins ahead) instead of stopping for good."""
    scenario = Scenario()
    scenario.walk.commands = [WalkCommand(time=1.0, forward=0.2)]
    scenario.ground = GroundConfig(ramps=[RampConfig(start=1.0, length=2.0,
                                                     angle_degrees=5.0)])
    terrain = online_known_terrain(scenario)
    rows = [(Side.LEFT, 0.2, 0.09, 0.0), (Side.RIGHT, 0.4, -0.09, 0.0),
            (Side.LEFT, 0.6, 0.09, 0.0), (Side.RIGHT, 0.8, -0.09, 0.0),
            (Side.LEFT, 1.0, 0.09, 0.0), (Side.RIGHT, 1.2, -0.09, 0.0),
            (Side.LEFT, 1.4, 0.09, 0.0)]
    placed = terrain.place(footstep_plan_from_list(scenario.gait, rows)).steps
    flat_end = 1.0 - 0.5 * SOLE[0] - TREAD_MARGIN
    longest = max(2 * abs(scenario.gait.half_step_length), SOLE[0])  # StepLimits'
    assert [s.x for s in placed[:4]] == pytest.approx([0.2, 0.4, 0.6, 0.8])
    assert placed[4].x == pytest.approx(flat_end)  # shortened, short of the ramp
    assert placed[5].x == pytest.approx(flat_end + SOLE[0] + 2 * TREAD_MARGIN)
    assert placed[6].x == pytest.approx(placed[5].x + longest)
    profile = terrain_profile(scenario.ground)
    for step in placed:
        assert profile.sole_surface(step.x, step.y, step.yaw, *SOLE) is not None


# ----- the surface queries ----------------------------------------------------------------


def test_stairs_height_normal_and_sole_surface():
    profile = terrain_profile(stairs_ground())
    assert_allclose(profile.height(np.array([0.0, 0.99, 1.0, 1.3, 1.6, 9.0])),
                    [0.0, 0.0, 0.1, 0.2, 0.3, 0.3], atol=1e-12)
    assert_allclose(profile.normal(1.1, 0.0), [0.0, 0.0, 1.0])
    assert profile.edges() == [1.0, 1.25, 1.5]
    assert profile.sole_surface(1.125, 0.0, 0.0, *SOLE) == 1  # the first tread
    assert profile.sole_surface(1.15, 0.0, 0.0, *SOLE) is None  # across the nosing
    # Turned 90 degrees the sole's width lies along x: it fits on a tread.
    assert profile.sole_surface(1.15, 0.0, math.pi / 2, *SOLE) == 1


def test_ramp_height_and_normal_and_the_flat_top():
    profile = terrain_profile(GroundConfig(ramps=[RampConfig(1.0, 2.0, 10.0)]))
    slope = math.tan(math.radians(10.0))
    assert_allclose(profile.height([0.5, 2.0, 3.0, 5.0]),
                    [0.0, slope, 2 * slope, 2 * slope], atol=1e-12)
    n = profile.normal(2.0)
    assert_allclose(n, [-math.sin(math.radians(10)), 0.0, math.cos(math.radians(10))],
                    atol=1e-12)
    assert_allclose(profile.normal(5.0), [0.0, 0.0, 1.0])


def test_down_stairs_and_a_platform_return_to_their_levels():
    profile = terrain_profile(GroundConfig(
        stairs=[StairsConfig(start=1.0, rise=0.05, count=2, direction="down",
                             landing=0.5)],
        steps=[StepConfig(start=3.0, length=0.5, height=0.04)]))
    assert_allclose(profile.height([0.5, 1.1, 1.4, 3.2, 4.0]),
                    [0.0, -0.05, -0.1, -0.06, -0.1], atol=1e-12)


def test_unknown_features_are_left_out_of_the_known_profile():
    ground = stairs_ground(known=False)
    assert terrain_profile(ground).flat
    assert not terrain_profile(ground, known_only=False).flat


def test_zero_rise_stairs_are_flat_ground():
    assert terrain_profile(stairs_ground(rise=0.0)).flat


# ----- footsteps on the terrain -----------------------------------------------------------


def test_a_footstep_across_an_edge_moves_to_the_nearest_tread():
    profile = terrain_profile(stairs_ground())
    # 1.0 is an edge: the sole (0.22 m) moves back onto the floor, TREAD_MARGIN from it.
    # Across the first riser (x = 1): forward onto the first tread, TREAD_MARGIN from
    # the riser (0.09 m), nearer than back onto the floor (0.15 m).
    d = move_onto_tread(profile, 1.03, 0.0, 0.0, *SOLE, max_shift=0.1)
    assert_allclose(1.03 + d, 1.0 + 0.11 + TREAD_MARGIN)
    d = move_onto_tread(profile, 0.97, 0.0, 0.0, *SOLE, max_shift=0.1)
    assert_allclose(0.97 + d, 1.0 - 0.11 - TREAD_MARGIN)
    assert move_onto_tread(profile, 1.125, 0.0, 0.0, *SOLE, max_shift=0.1) == 0.0
    assert move_onto_tread(profile, 1.03, 0.0, 0.0, *SOLE, max_shift=0.05) is None


def test_the_stairs_scenario_puts_a_sole_on_every_tread():
    scenario = load_scenario(SCENARIOS / "stairs.yaml")
    plan = make_footstep_plan(scenario)
    assert_allclose([s.x for s in plan.steps[3:8]], [0.875, 1.125, 1.375, 1.625, 1.875])
    assert_allclose([s.z for s in plan.steps[3:8]], [0.0, 0.12, 0.24, 0.36, 0.48],
                    atol=1e-12)
    assert all(s.roll == 0 and s.pitch == 0 for s in plan.steps)


def test_ramp_footsteps_are_moved_off_its_creases_and_tilted_with_it():
    scenario = load_scenario(SCENARIOS / "ramp.yaml")
    ramp = scenario.ground.ramps[0]
    profile = terrain_profile(scenario.ground)
    plan = make_footstep_plan(scenario)
    for step in plan.steps:
        assert profile.sole_surface(step.x, step.y, step.yaw, *SOLE) is not None
        assert_allclose(step.z, profile.height(step.x), atol=1e-12)
    on_ramp = [s for s in plan.steps if ramp.start < s.x < ramp.start + ramp.length]
    assert on_ramp
    for step in on_ramp:  # R_WS = Rz Ry(pitch): a rising slope pitches the sole -angle
        assert_allclose(step.pitch, -math.radians(ramp.angle_degrees), atol=1e-12)


def test_ramp_swings_glide_and_stair_swings_lift_over_the_nosing():
    ramp_plan = make_footstep_plan(load_scenario(SCENARIOS / "ramp.yaml"))
    # The swings onto the slope (over its concave foot) and along it glide at the
    # walk's step height; the ones off it onto the top cross the crest near their
    # landing: one glides lifted higher, the other clears it by the 3 cm margin only
    # by lifting over it.
    onto_or_along = [s for s in ramp_plan.steps if s.pitch != 0.0]
    onto_top = [s for j, s in enumerate(ramp_plan.steps) if s.pitch == 0.0 and s.z > 0
                and [p for p in ramp_plan.steps[:j] if p.side == s.side][-1].pitch != 0.0]
    assert onto_or_along and all(s.glide and s.glide_lift == 0.0 for s in onto_or_along)
    assert [(s.glide, s.glide_lift) for s in onto_top] == [(False, 0.0), (True, 0.02)]
    stairs_plan = make_footstep_plan(load_scenario(SCENARIOS / "stairs.yaml"))
    assert not any(s.glide for s in stairs_plan.steps)


def test_a_glide_along_the_ramp_moves_as_the_flat_swing_does():
    scenario = load_scenario(SCENARIOS / "ramp.yaml")
    plan = make_footstep_plan(scenario)
    j = next(j for j, s in enumerate(plan.steps)
             if s.pitch != 0.0 and [p for p in plan.steps[:j] if p.side == s.side][-1].pitch
             == s.pitch)
    step = plan.steps[j]
    before = [p for p in plan.steps[:j] if p.side == step.side][-1]
    foot = SwingFootTrajectory(plan, step.side, scenario.walk.step_height,
                               sole_length=SOLE[0], sole_width=SOLE[1])
    duration = step.touchdown_time - step.liftoff_time
    tau = np.linspace(0.0, 1.0, 11)
    sample = foot.evaluate(step.liftoff_time + tau * duration)
    blend = tau ** 3 * (10 - 15 * tau + 6 * tau ** 2)
    # The horizontal motion takes the whole swing (the quintic blend), the sole keeps
    # the slope's tilt, and it rises above the slope by the flat swing's lift.
    assert_allclose(sample.position[:, 0], before.x + blend * (step.x - before.x),
                    atol=1e-12)
    assert_allclose(sample.pitch, step.pitch, atol=1e-15)
    lift = scenario.walk.step_height * 64 * tau ** 3 * (1 - tau) ** 3
    assert_allclose(sample.position[:, 2], before.z + blend * (step.z - before.z) + lift,
                    atol=1e-12)


@pytest.mark.parametrize("name", ["ramp", "sideways_ramp"])
def test_a_lifted_glide_takes_the_lowest_lift_that_clears(name):
    scenario = load_scenario(SCENARIOS / f"{name}.yaml")
    plan = make_footstep_plan(scenario)
    height = terrain_profile(scenario.ground).height
    lifted = [j for j, s in enumerate(plan.steps) if s.glide_lift > 0.0]
    assert lifted
    for j in lifted:
        step = plan.steps[j]

        def clearance(lift):
            trial = dataclasses.replace(plan, steps=tuple(
                dataclasses.replace(s, glide_lift=lift) if k == j else s
                for k, s in enumerate(plan.steps)))
            foot = SwingFootTrajectory(trial, step.side, scenario.walk.step_height,
                                       sole_length=SOLE[0], sole_width=SOLE[1])
            return swing_clearance(foot, height, *SOLE, steps={j})

        assert clearance(step.glide_lift).clears(SWING_EDGE_MARGIN)
        assert not clearance(step.glide_lift - 0.01).clears(SWING_EDGE_MARGIN)


def test_a_glide_lift_out_of_range_is_refused():
    plan = make_footstep_plan(load_scenario(SCENARIOS / "ramp.yaml"))
    with pytest.raises(InputError, match=r"plan.steps\[3\].glide_lift = -0.01: must be"):
        dataclasses.replace(plan, steps=tuple(
            dataclasses.replace(s, glide_lift=-0.01) if k == 3 else s
            for k, s in enumerate(plan.steps)))


def test_a_glide_is_refused_where_it_passes_a_crest_below_the_margin():
    scenario = load_scenario(SCENARIOS / "ramp.yaml")
    plan = make_footstep_plan(scenario)
    j = next(j for j, s in enumerate(plan.steps) if s.pitch == 0.0 and s.z > 0.0)
    glide = dataclasses.replace(plan, steps=tuple(
        dataclasses.replace(s, glide=(k == j)) for k, s in enumerate(plan.steps)))
    foot = SwingFootTrajectory(glide, plan.steps[j].side, scenario.walk.step_height,
                               sole_length=SOLE[0], sole_width=SOLE[1])
    clearance = swing_clearance(foot, terrain_profile(scenario.ground).height, *SOLE,
                                steps={j})
    # From the slope to the top the straight path is under the slope's last stretch
    # (convex ground): the toe passes it about a centimetre up, not the 3 cm margin.
    ramp = scenario.ground.ramps[0]
    assert ramp.start < clearance.point[0] < ramp.start + ramp.length
    assert 0.0 < clearance.edge_clearance < 0.03 and not clearance.clears(0.03)


def _windows(scenario):
    """Per step of the scenario's plan: (drop [m], planned window, the swing's own)."""
    plan = make_footstep_plan(scenario)
    own_plan = dataclasses.replace(plan, steps=tuple(
        dataclasses.replace(s, swing_window=()) for s in plan.steps))
    kwargs = dict(sole_length=SOLE[0], sole_width=SOLE[1])
    rows = []
    for side in Side:
        foot = SwingFootTrajectory(plan, side, scenario.walk.step_height, **kwargs)
        own = SwingFootTrajectory(own_plan, side, scenario.walk.step_height, **kwargs)
        z = 0.0
        for k, step in enumerate(s for s in plan.steps if s.side == side):
            rows.append((z - step.z, foot.horizontal_window(k), own.horizontal_window(k)))
            z = step.z
    return rows


def test_a_swing_down_a_stair_keeps_its_own_landing_end_but_not_down_a_crest():
    stairs = load_scenario(SCENARIOS / "stairs.yaml")
    stairs.ground.stairs[0].direction = "down"
    down_stairs = [(w, own) for drop, w, own in _windows(stairs)
                   if drop > DESCENT_KEEPING_ITS_END]
    assert down_stairs and all(w[1] == own[1] for w, own in down_stairs)
    ramp = load_scenario(SCENARIOS / "ramp.yaml")
    ramp.ground.ramps[0].angle_degrees = -8.0
    onto_slope = [(w, own) for drop, w, own in _windows(ramp)
                  if 0.0 < drop <= DESCENT_KEEPING_ITS_END and own != (0.0, 1.0)]
    assert onto_slope and all(w[1] > own[1] for w, own in onto_slope)


@pytest.mark.parametrize("direction", ["up", "down"])
def test_stair_swings_move_over_the_widest_window_that_clears_the_nosings(direction):
    scenario = load_scenario(SCENARIOS / "stairs.yaml")
    scenario.ground.stairs[0].direction = direction
    plan = make_footstep_plan(scenario)
    own_plan = dataclasses.replace(plan, steps=tuple(
        dataclasses.replace(s, swing_window=()) for s in plan.steps))
    profile = terrain_profile(scenario.ground)
    widened = 0
    for side in Side:
        kwargs = dict(sole_length=SOLE[0], sole_width=SOLE[1])
        foot = SwingFootTrajectory(plan, side, scenario.walk.step_height, **kwargs)
        own = SwingFootTrajectory(own_plan, side, scenario.walk.step_height, **kwargs)
        mine = [j for j, s in enumerate(plan.steps) if s.side == side]
        for k, j in enumerate(mine):
            (a, b), (own_a, own_b) = foot.horizontal_window(k), own.horizontal_window(k)
            assert a <= own_a and b >= own_b
            widened += (a, b) != (own_a, own_b)
        # Still every nosing cleared by the 3 cm margin.
        assert swing_clearance(foot, profile.height, *SOLE).clears(0.03)
    assert widened >= 4  # every swing between treads


def test_a_footstep_no_tread_holds_is_refused_naming_the_step():
    scenario = load_scenario(SCENARIOS / "stairs.yaml")
    # 0.04 m steps: soles land across the nosings and may move 0.02 m only.
    scenario.gait.half_step_length = 0.02
    scenario.ground.stairs[0].start = 0.3
    with pytest.raises(InputError, match=r"step \d+ of walk.steps: the \w+ sole at x = "
                                         r"[\d.]+ m lands across an edge"):
        make_footstep_plan(scenario)


def test_a_swing_that_clips_an_edge_is_refused():
    # A kerb 0.2 m high, too short to stand on, that the floor's swings step over with
    # an apex of 0.05 m.
    scenario = Scenario()
    scenario.gait.half_step_length = 0.2
    scenario.ground.steps = [StepConfig(start=0.62, length=0.12, height=0.2)]
    with pytest.raises(InputError, match=r"step \d+ of walk.steps: its swing passes "
                                         r"-?[\d.]+ m over the terrain .* less than the "
                                         r"0.03 m margin"):
        make_footstep_plan(scenario)


def test_flat_ground_plans_are_unchanged():
    flat = make_footstep_plan(Scenario())
    unknown = Scenario()
    unknown.ground = stairs_ground(known=False)
    assert make_footstep_plan(unknown) == flat


# ----- the plant's geometry ---------------------------------------------------------------


def test_each_surface_is_a_box_whose_top_is_the_surface():
    ground = GroundConfig(stairs=[StairsConfig(start=1.0, rise=0.1, run=0.25, count=2)],
                          ramps=[RampConfig(start=3.0, length=1.0, angle_degrees=10.0)])
    profile = terrain_profile(ground)
    boxes = feature_boxes(ground)
    assert len(boxes) == len(profile.surfaces)
    for (X, size), surface in zip(boxes, profile.surfaces):
        # The top face's center, in world: on the surface.
        top = X @ np.array([0.0, 0.0, size[2] / 2])
        assert_allclose(top[2], profile.height(top[0]), atol=1e-12)
        if surface.slope != 0:  # the ramp box spans it exactly
            assert_allclose(size[0], 1.0 / math.cos(math.radians(10.0)))
    assert feature_boxes(GroundConfig()) == []


def test_a_sideways_ramp_rises_to_the_left_and_its_box_top_is_the_surface():
    ground = GroundConfig(ramps=[RampConfig(start=0.62, length=2.0, angle_degrees=0.0,
                                            cross_angle_degrees=4.0)])
    ground.validate()
    profile = terrain_profile(ground)
    b = math.tan(math.radians(4.0))
    assert_allclose(profile.height(1.0, 0.09), 0.09 * b, atol=1e-15)
    assert_allclose(profile.height(np.array([0.2, 1.0, 3.0]), np.array([0.1, -0.1, 0.1])),
                    [0.0, -0.1 * b, 0.0], atol=1e-15)
    assert_allclose(profile.normal(1.0), np.array([0.0, -b, 1.0]) / math.hypot(1.0, b))
    boxes = feature_boxes(ground)
    X, size = boxes[1]
    for corner in ([0.45, 0.5], [-0.45, -0.5], [0.3, -0.2]):
        top = X @ np.array([corner[0] * size[0], corner[1] * 2.0, size[2] / 2])
        assert_allclose(top[2], profile.height(top[0], top[1]), atol=1e-12)
    # Footsteps on it roll with it, each sole at its own height.
    scenario = Scenario()
    scenario.ground = ground
    plan = make_footstep_plan(scenario)
    on_it = [s for s in plan.steps if 0.62 < s.x < 2.62]
    assert on_it
    for step in on_it:
        assert_allclose(step.z, b * step.y, atol=1e-12)
        assert_allclose(step.roll, math.radians(4.0), atol=1e-12)
        assert step.pitch == 0.0


def test_add_ground_registers_collision_and_visual_geometry_per_surface():
    plant, scene_graph = AddMultibodyPlantSceneGraph(DiagramBuilder(), 0.001)
    add_ground(plant, stairs_ground())
    plant.Finalize()
    # The floor and three treads (the last goes on), each drawn too.
    assert len(plant.GetCollisionGeometriesForBody(plant.world_body())) == 4
    inspector = scene_graph.model_inspector()
    names = [inspector.GetName(g) for g in inspector.GetAllGeometryIds()]
    assert sorted(names).count("ground_surface_0") == 2  # collision and visual


# ----- systems on terrain -----------------------------------------------------------------


def test_the_swing_foot_planner_tilts_the_soles_with_the_ramp():
    scenario = load_scenario(SCENARIOS / "ramp.yaml")
    plan = make_footstep_plan(scenario)
    planner = SwingFootPlanner(plan, scenario.walk.step_height, *SOLE)
    context = planner.CreateDefaultContext()
    context.SetTime(plan.duration)
    for side, name in ((Side.LEFT, "left"), (Side.RIGHT, "right")):
        last = [s for s in plan.steps if s.side == side][-1]
        X = planner.GetOutputPort(f"{name}_sole_pose_desired").Eval(context)
        assert_allclose(X.translation(), last.position, atol=1e-12)
        normal = X.rotation().matrix()[:, 2]
        assert_allclose(normal, terrain_profile(scenario.ground).normal(last.x),
                        atol=1e-12)
        assert_allclose(planner.GetOutputPort(f"{name}_sole_velocity_desired").Eval(
            context), np.zeros(6), atol=1e-12)


# ----- closed loop ------------------------------------------------------------------------


@pytest.mark.slow
@pytest.mark.parametrize("name, zmp_rms_limit", [
    # Measured 2.38, 1.68 / 1.07, 1.18 / 1.00, 1.14 / 1.72, 1.61 cm (docs/terrain.md);
    # the limits leave a few millimetres for the simulator's round-off across versions.
    ("step", 0.026), ("ramp", 0.014), ("sideways_ramp", 0.014), ("stairs", 0.020)])
def test_the_humanoid_walks_the_bundled_terrain(name, zmp_rms_limit, tmp_path):
    from drake_walk.runs.walk import run_walk

    scenario = load_scenario(SCENARIOS / f"{name}.yaml")
    metrics = run_walk(scenario, tmp_path / name, replay=False)
    assert not metrics["fell"]
    assert metrics["steps_completed"] == metrics["steps_planned"]
    assert max(metrics["zmp_rms_error_m"]) < zmp_rms_limit


def test_the_zmp_on_the_contacts_plane_is_the_soles_own_on_a_raised_tread():
    from drake_walk.systems.zmp_estimator import contact_height, zmp_on_ground, zmp_on_plane

    # A sole at z = 0.3 pushed forward and left: on z = 0 the ZMP shifts back and
    # right by 0.3 F_xy / F_z; on the contacts' plane it is the soles' own.
    points = np.array([[0.1, 0.0, 0.3], [0.3, 0.1, 0.3]])
    forces = np.array([[20.0, 5.0, 300.0], [20.0, 5.0, 300.0]])
    on_floor, _ = zmp_on_ground(points, forces)
    assert contact_height(points, forces) == pytest.approx(0.3)
    on_plane, _ = zmp_on_plane(points, forces, contact_height(points, forces))
    assert_allclose(on_plane, [0.2, 0.05], atol=1e-12)
    assert_allclose(on_floor - on_plane, [-0.3 * 40 / 600, -0.3 * 10 / 600], atol=1e-12)


def test_the_resolver_follows_the_planned_com_height_and_a_raised_sole():
    """One leg planted, the other sole planned 0.05 m up (a platform) and the CoM
    planned 0.02 m higher: the commanded model follows both; flat inputs keep it."""
    resolver, run, planned, _, _ = resolver_rig(com_height_input=True)
    rig_context = run.context
    raised = RigidTransform(planned[0].rotation(),
                            planned[0].translation() + [0.0, 0.0, 0.05])
    resolver.GetInputPort("left_sole_pose_desired").FixValue(
        rig_context, AbstractValue.Make(raised))
    resolver.GetInputPort("com_desired").FixValue(rig_context, [0.0, 0.0, COM_HEIGHT + 0.02])
    resolver.GetInputPort("com_velocity_desired").FixValue(rig_context, np.zeros(3))
    soles = run(2, None, ticks=400)  # right support: the left sole is the embedded one
    assert_allclose(soles[0].translation(), raised.translation(), atol=1e-4)
    assert_allclose(soles[1].translation(), planned[1].translation(), atol=1e-9)
    com = resolver.GetOutputPort("com_commanded").Eval(rig_context)
    assert_allclose(com[2], COM_HEIGHT + 0.02, atol=1e-4)
