"""A scenario's gait plan: its footsteps on the known terrain and their exact ZMP and
CoM plan (compensated for the robot's multibody ZMP error when the scenario's planner
says so)."""

import dataclasses
import math

from drake_walk.common.errors import InputError
from drake_walk.config.scenario import Scenario
from drake_walk.config.terrain import TerrainProfile, terrain_profile
from drake_walk.gait.com_plan import ZmpComPlan, plan_zmp_and_com
from drake_walk.gait.online_footsteps import StepLimits
from drake_walk.gait.online_walk import KnownTerrain
from drake_walk.gait.footsteps import (
    FootstepPlan,
    Side,
    footstep_plan_from_list,
    place_on_terrain,
    sideways_walk,
    straight_walk,
    turning_walk,
)
from drake_walk.gait.swing import EDGE_CLEARANCE, SwingFootTrajectory, swing_clearance

# A sole moved off an edge keeps this much tread [m] between its rim and each edge.
TREAD_MARGIN = 0.01
# [m] The slack of a steered step's shift bounds.
ROUND_OFF = 1e-9
# A swing must clear every edge it passes over by this much [m].
SWING_EDGE_MARGIN = EDGE_CLEARANCE
GLIDE_LIFTS = (0.0, 0.01, 0.02, 0.03)
"""The lifts [m] above walk.step_height a glide is tried with, lowest first: over a
crest a glide a little higher still moves the whole swing long, where the
lift-move-set-down swing would squeeze its horizontal motion into half of it."""
DESCENT_KEEPING_ITS_END = 0.04
"""A swing that lands more than this [m] lower than it left keeps its own window's
landing end (`_descends`); a smaller drop (a ramp's crest, a kerb) widens it too."""
STOP_PERIODS = 4
"""A scripted steered walk goes on for this many step periods after its last command
(a stop takes at most two steps after the next liftoff), then its final stand."""


def known_terrain(scenario: Scenario) -> TerrainProfile | None:
    """The profile of the scenario's known terrain features, or None on flat ground."""
    profile = terrain_profile(scenario.ground, known_only=True)
    return None if profile.flat else profile


def sole_sizes(scenario: Scenario) -> dict:
    """{Side: (length, width) [m]} of the scenario's robot's soles. Loading the
    description reads its YAML files (most of a second): the terrain checks, which
    ask at every trial swing, take it once from here."""
    legs = scenario.robot_description().legs
    return {side: (legs[int(side)].sole.length, legs[int(side)].sole.width)
            for side in Side}


def move_onto_tread(profile: TerrainProfile, x: float, y: float, yaw: float,
                    length: float, width: float, max_shift: float,
                    max_back: float | None = None) -> float | None:
    """The shift d [m] along the heading (cos yaw, sin yaw) that puts a sole across an
    edge wholly on the nearest surface, TREAD_MARGIN from its edges (centered on a
    surface too short for that margin); 0 if it already lies on one surface; None if
    no surface within max_shift [m] ahead or max_back [m] back (max_shift if None)
    holds it, or the heading runs along the edges."""
    max_back = max_shift if max_back is None else max_back
    if profile.sole_surface(x, y, yaw, length, width) is not None:
        return 0.0
    c = math.cos(yaw)
    if abs(c) < 1e-6:
        return None
    half = 0.5 * (abs(c) * length + abs(math.sin(yaw)) * width)
    best = None
    for surface in profile.surfaces:
        low, high = surface.x0 + half + TREAD_MARGIN, surface.x1 - half - TREAD_MARGIN
        if low > high:
            low = high = 0.5 * (surface.x0 + surface.x1)
            if surface.x1 - surface.x0 < 2 * half:
                continue
        target = min(max(x, low), high)
        d = (target - x) / c
        if -max_back <= d <= max_shift and (best is None or abs(d) < abs(best)):
            best = d
    return best


def place_on_known_terrain(scenario: Scenario, plan: FootstepPlan,
                           profile: TerrainProfile, soles: dict | None = None,
                           step_name=None, shorten: bool = False,
                           max_advance: tuple = (math.inf, math.inf, math.inf)
                           ) -> FootstepPlan:
    """The plan's footsteps on the known terrain.

    Rule: a footstep whose sole rectangle lies across an edge of the terrain (a stair's
    nosing, a ramp's crease, a platform's rim) is moved along its own heading to the
    nearest position where a single surface holds the whole sole, TREAD_MARGIN from
    that surface's edges; the shift may be at most |gait.half_step_length| (a quarter
    of a stride: the feet keep their order and most of their spacing), otherwise the
    step is refused (InputError naming it). The initial feet must stand on one surface as
    they are. Then every sole takes the height and tilt of its surface
    (`place_on_terrain`), and every swing must clear the edges it passes over by
    SWING_EDGE_MARGIN (`swing_clearance`), or the step is refused. soles: as
    `sole_sizes` (read from the scenario if not given); step_name(j) names step j in
    the errors (the scenario's walk.steps or walk.footsteps by default). With
    `shorten` (an online walk, whose later steps catch up with its command) a step may
    also be shortened, down to no progress along its heading from where that foot
    stood: a landing short of an edge is better than none. max_advance (forward,
    backward, forward onto another surface) [m] bounds then how far a landing lies
    ahead of (behind) the other foot along its heading: the step after a shortened one
    catches up by no more than the longest step (`_steered_shift`).
    """
    max_shift = abs(scenario.gait.half_step_length)
    soles = soles or sole_sizes(scenario)
    step_name = step_name or (lambda j: _step_name(scenario, j))
    for name, pose in (("initial_left", plan.initial_left),
                       ("initial_right", plan.initial_right)):
        side = Side.LEFT if name == "initial_left" else Side.RIGHT
        if profile.sole_surface(*pose, *soles[side]) is None:
            raise InputError(f"{_start_name(scenario)}: the {name[8:]} foot at x = "
                             f"{pose[0]:.3f} m starts across an edge of the terrain; "
                             f"start the features ahead of the feet")
    steps = []
    stood = {Side.LEFT: plan.initial_left, Side.RIGHT: plan.initial_right}
    for j, step in enumerate(plan.steps):
        length, width = soles[step.side]
        if shorten:
            d = _steered_shift(profile, step, stood[step.side], stood[step.side.other()],
                               length, width, max_shift, max_advance)
        else:
            d = move_onto_tread(profile, step.x, step.y, step.yaw, length, width,
                                max_shift)
        if d is None:
            raise InputError(
                f"{step_name(j)}: the {step.side.name.lower()} sole at x = "
                f"{step.x:.3f} m lands across an edge of the terrain and no surface "
                f"within {max_shift:.3g} m along its heading holds it; fit "
                f"gait.half_step_length to the terrain (a stair's run) or move the "
                f"feature")
        if d != 0.0:
            step = dataclasses.replace(step, x=step.x + d * math.cos(step.yaw),
                                       y=step.y + d * math.sin(step.yaw))
        stood[step.side] = (step.x, step.y, step.yaw)
        steps.append(step)
    moved = dataclasses.replace(plan, steps=tuple(steps))
    placed = widen_swing_windows(scenario, glide_where_clear(
        scenario, place_on_terrain(moved, profile.height, profile.normal), profile,
        soles), profile, soles)
    check_swing_clearance(scenario, placed, profile, soles, step_name)
    return placed


def _steered_shift(profile: TerrainProfile, step, same, other, length: float,
                   width: float, max_shift: float, max_advance: tuple) -> float | None:
    """A steered step's shift along its heading (place_on_known_terrain's `shorten`):
    first pulled back (forward, walking backwards) to at most max_advance[0] ahead of
    (max_advance[1] behind) the other foot `other`, then onto a tread within max_shift,
    or shortened down to no progress from `same`, where that foot stood. Where that
    shortens it, or places it nowhere, the same with max_advance[2] ahead, if that
    places it without shortening: the step over an edge from a foot stopped short of
    it (a foot that only ever shortens would never cross)."""
    c, s = math.cos(step.yaw), math.sin(step.yaw)
    progress = c * (step.x - same[0]) + s * (step.y - same[1])
    advance = c * (step.x - other[0]) + s * (step.y - other[1])
    backward_limit = max_advance[1]

    def shift(forward_limit):
        """(the shift, how much of it shortens the step beyond the pull) or None."""
        pull = min(forward_limit - advance, 0.0) + max(-backward_limit - advance, 0.0)
        moved, ahead_of_other = progress + pull, advance + pull
        # (ROUND_OFF: a bound met exactly, as a foot shortened to where it stood, must
        # not fail by an ulp.)
        ahead = min(max(max_shift, -moved), forward_limit - ahead_of_other) + ROUND_OFF
        back = min(max(max_shift, moved), backward_limit + ahead_of_other) + ROUND_OFF
        d = move_onto_tread(profile, step.x + pull * c, step.y + pull * s, step.yaw,
                            length, width, ahead, back)
        return None if d is None else (d + pull, max(-d if moved >= 0 else d, 0.0))

    within = shift(max_advance[0])
    if within is None or within[1] > ROUND_OFF:
        # Shortened, or not placed at all: rather the step over the edge, if that
        # lands whole without shortening.
        crossing = shift(max_advance[2])
        if crossing is not None and (within is None or crossing[1] <= ROUND_OFF):
            return crossing[0]
    return None if within is None else within[0]


def step_limits(scenario: Scenario, soles: dict | None = None) -> StepLimits:
    """The scenario robot's step limits (its soles, `sole_sizes` if not given; the
    scenario's gait)."""
    return StepLimits.for_robot(list((soles or sole_sizes(scenario)).values()),
                                scenario.gait)


def online_known_terrain(scenario: Scenario, soles: dict | None = None
                         ) -> KnownTerrain | None:
    """How a steered walk (the online planner, steer) puts its footsteps on the
    scenario's known terrain: `place_on_known_terrain` at every plan it makes, steps
    shortened where that lands them short of an edge, named by their place ahead;
    None on flat ground. soles: as `sole_sizes` (read if not given)."""
    profile = known_terrain(scenario)
    if profile is None:
        return None
    soles = soles or sole_sizes(scenario)
    limits = step_limits(scenario, soles)
    # Across an edge a landing needs a sole length and two tread margins ahead of a
    # foot stopped short of it; a robot whose longest step is less would never cross.
    crossing = max(size[0] for size in soles.values()) + 2 * TREAD_MARGIN
    steps = (limits.max_forward_step, limits.max_backward_step,
             max(limits.max_forward_step, crossing))

    def place(plan: FootstepPlan) -> FootstepPlan:
        return place_on_known_terrain(scenario, plan, profile, soles,
                                      lambda j: f"the steered walk's footstep {j} ahead",
                                      shorten=True, max_advance=steps)

    return KnownTerrain(place, max(size[0] for size in soles.values()),
                        max(size[1] for size in soles.values()))


def glide_where_clear(scenario: Scenario, plan: FootstepPlan,
                      profile: TerrainProfile, soles: dict | None = None
                      ) -> FootstepPlan:
    """The plan with each swing between differently tilted footprints (a ramp's foot or
    crest) marked to glide (drake_walk.gait.swing) where the glide, lifted by the
    lowest of GLIDE_LIFTS that does, clears the terrain by SWING_EDGE_MARGIN wherever
    the terrain rises into its path, and touches nothing else. Swings between level
    footprints or along one plane already glide; swings over a riser keep the
    lift-move-set-down swing."""
    soles = soles or sole_sizes(scenario)
    steps = list(plan.steps)
    for j, step in enumerate(steps):
        if step.roll == step.pitch == 0.0 and _previous_level(steps, plan, j):
            continue  # level to level: the flat swing, or the shaped one over a riser
        length, width = soles[step.side]
        for lift in GLIDE_LIFTS:
            candidate = dataclasses.replace(plan, steps=tuple(
                dataclasses.replace(s, glide=True, glide_lift=lift) if k == j else s
                for k, s in enumerate(steps)))
            trajectory = SwingFootTrajectory(candidate, step.side,
                                             scenario.walk.step_height,
                                             sole_length=length, sole_width=width)
            if swing_clearance(trajectory, profile.height, length, width,
                               steps={j}).clears(SWING_EDGE_MARGIN):
                steps[j] = candidate.steps[j]
                break
    return dataclasses.replace(plan, steps=tuple(steps))


def widen_swing_windows(scenario: Scenario, plan: FootstepPlan,
                        profile: TerrainProfile, soles: dict | None = None,
                        iterations: int = 10) -> FootstepPlan:
    """The plan with each lift-move-set-down swing's horizontal motion spread over the
    widest window (tau_a, tau_b) that still clears the terrain by SWING_EDGE_MARGIN.

    The swing's own window assumes the terrain between its footprints is as high as
    the higher one everywhere, which a stair's tread or a crest is not: the sole may
    start moving as soon as it clears what lies ahead of it. A wider window lowers the
    swing leg's horizontal acceleration (inversely with the window's square) and its
    push on the ZMP. Each end widens from its own by a fraction of the rest of the
    swing, found by bisection against the terrain (the start first)."""
    soles = soles or sole_sizes(scenario)
    steps = list(plan.steps)
    for j, step in enumerate(steps):
        length, width = soles[step.side]

        def trial(window):
            candidate = dataclasses.replace(plan, steps=tuple(
                dataclasses.replace(s, swing_window=window) if k == j else s
                for k, s in enumerate(steps)))
            foot = SwingFootTrajectory(candidate, step.side, scenario.walk.step_height,
                                       sole_length=length, sole_width=width)
            return candidate, foot

        _, own = trial(())
        swing = sum(1 for s in steps[:j + 1] if s.side == step.side) - 1
        tau_a, tau_b = own.horizontal_window(swing)
        if (tau_a, tau_b) == (0.0, 1.0):
            continue  # flat, level or a glide: nothing to widen

        def clears(window):
            _, foot = trial(window)
            return swing_clearance(foot, profile.height, length, width,
                                   steps={j}).clears(SWING_EDGE_MARGIN)

        # Each end on its own: a swing down a stair may move from its liftoff (the
        # tread ahead is level) but keeps its own end (`_descends`).
        start = _widest(lambda w: clears((tau_a * (1.0 - w), tau_b)), iterations)
        start = tau_a * (1.0 - start)
        end = 0.0 if _descends(steps, plan, j) else _widest(
            lambda w: clears((start, tau_b + (1.0 - tau_b) * w)), iterations)
        end = tau_b + (1.0 - tau_b) * end
        if (start, end) != (tau_a, tau_b):
            steps[j] = trial((start, end))[0].steps[j]
    return dataclasses.replace(plan, steps=tuple(steps))


def _descends(steps, plan: FootstepPlan, j: int) -> bool:
    """Whether the swing to steps[j] lands more than DESCENT_KEEPING_ITS_END lower
    than it left. Such a swing keeps its own end of the window: moving on while it
    drops, it passes the nosing it steps off closer than its margin once the servos lag
    (humanoid, 0.08 m stairs down: 13 log samples of horizontal contact force on the
    swing sole's corner with the end widened, 3 without). Down a ramp's crest (1.7 and
    3.8 cm at -8 degrees) or a sideways ramp's 6 mm kerb the widened end is what keeps
    the swing leg's acceleration down: the humanoid's -8 degree ramp gives a ZMP RMS x
    of 2.03 cm with it, 2.17 without."""
    side = steps[j].side
    earlier = [s for s in steps[:j] if s.side == side]
    z0 = earlier[-1].z if earlier else (plan.initial_left_surface if side == Side.LEFT
                                        else plan.initial_right_surface)[0]
    return steps[j].z < z0 - DESCENT_KEEPING_ITS_END


def _widest(clears, iterations: int) -> float:
    """The largest w in [0, 1] with clears(w), by bisection (0 if only w = 0 clears:
    the swing's own window, which clears by construction)."""
    if clears(1.0):
        return 1.0
    low, high = 0.0, 1.0
    for _ in range(iterations):
        mid = 0.5 * (low + high)
        low, high = (mid, high) if clears(mid) else (low, mid)
    return low


def _previous_level(steps, plan: FootstepPlan, j: int) -> bool:
    """Whether the footprint the swing to steps[j] leaves is level."""
    side = steps[j].side
    earlier = [s for s in steps[:j] if s.side == side]
    if earlier:
        return earlier[-1].roll == earlier[-1].pitch == 0.0
    surface = plan.initial_left_surface if side == Side.LEFT else plan.initial_right_surface
    return surface[1] == surface[2] == 0.0


def check_swing_clearance(scenario: Scenario, plan: FootstepPlan,
                          profile: TerrainProfile, soles: dict | None = None,
                          step_name=None) -> None:
    """InputError naming the first step whose swing passes less than SWING_EDGE_MARGIN
    over an edge of the terrain or goes into it."""
    soles = soles or sole_sizes(scenario)
    step_name = step_name or (lambda j: _step_name(scenario, j))
    for side in (Side.LEFT, Side.RIGHT):
        length, width = soles[side]
        trajectory = SwingFootTrajectory(plan, side, scenario.walk.step_height,
                                         sole_length=length, sole_width=width)
        clearance = swing_clearance(trajectory, profile.height, length, width)
        if not clearance.clears(SWING_EDGE_MARGIN):
            raise InputError(
                f"{step_name(clearance.step)}: its swing passes "
                f"{min(clearance.edge_clearance, clearance.penetration):.3f} m over the "
                f"terrain (at t = {clearance.time:.2f} s), less than the "
                f"{SWING_EDGE_MARGIN:g} m margin; raise walk.step_height")


def _step_name(scenario: Scenario, j: int) -> str:
    return f"walk.footsteps[{j}]" if scenario.walk.footsteps else f"step {j} of walk.steps"


def _start_name(scenario: Scenario) -> str:
    return "walk.footsteps" if scenario.walk.footsteps else "walk.steps"


def make_footstep_plan(scenario: Scenario, steps: int | None = None) -> FootstepPlan:
    """The scenario's footstep plan on its known terrain (`place_on_known_terrain`);
    `steps` overrides the scenario's step count."""
    plan = _flat_footstep_plan(scenario, steps)
    profile = known_terrain(scenario)
    return plan if profile is None else place_on_known_terrain(scenario, plan, profile)


def _flat_footstep_plan(scenario: Scenario, steps: int | None) -> FootstepPlan:
    walk, gait = scenario.walk, scenario.gait
    first_swing = Side.LEFT if walk.first_swing == "left" else Side.RIGHT
    timing = dict(initial_standing_time=walk.initial_standing_time,
                  final_standing_time=walk.final_standing_time)
    if walk.footsteps:
        rows = [(Side.LEFT if row.side == "left" else Side.RIGHT, row.x, row.y, row.yaw)
                for row in walk.footsteps]
        return footstep_plan_from_list(gait, rows, **timing)
    count = walk.steps if steps is None else steps
    if walk.yaw_per_step != 0.0:
        return turning_walk(gait, count, walk.yaw_per_step, first_swing=first_swing,
                            **timing)
    if walk.sideways_step != 0.0:
        return sideways_walk(gait, count, walk.sideways_step, first_swing=first_swing,
                             **timing)
    return straight_walk(gait, count, first_swing=first_swing, **timing)


def make_gait_plan(scenario: Scenario, steps: int | None = None
                   ) -> tuple[FootstepPlan, ZmpComPlan]:
    """The footstep plan and its exact ZMP/CoM plan; with planner.multibody_compensation
    the CoM plan is compensated for the multibody ZMP error (a CompensatedPlan, see
    `drake_walk.planning.multibody_plan.compensated_plan`; it costs seconds, not ms)."""
    footsteps = make_footstep_plan(scenario, steps)
    plan = plan_zmp_and_com(footsteps, scenario.gait)
    if scenario.planner.multibody_compensation:
        from drake_walk.planning.multibody_plan import compensated_plan

        plan = compensated_plan(scenario, footsteps, plan).plan
    return footsteps, plan


def first_terrain_refusal(scenario: Scenario) -> tuple[float, str] | None:
    """(t [s], why) of the first landing that the known terrain refuses in the walk
    the online planner makes of the scenario's walk.commands, or None. The planner is
    run without a simulator: its footsteps depend on the commands and its own plan
    only, not on the robot's motion, so this is what the steered walk would meet."""
    from drake_walk.gait.online_walk import advance_walk, initial_walk_state
    from drake_walk.systems.scripted_walk_command import ScriptedWalkCommand

    gait, walk = scenario.gait, scenario.walk
    if not walk.commands or known_terrain(scenario) is None:
        return None
    soles = sole_sizes(scenario)
    limits = step_limits(scenario, soles)
    A = gait.half_step_width
    state = initial_walk_state((0.0, A, 0.0), (0.0, -A, 0.0), gait, walk.step_height,
                               walk.final_standing_time,
                               online_known_terrain(scenario, soles))
    # The command the walking diagram's planner reads at each tick, clipped as it does.
    script = ScriptedWalkCommand([(c.time, c.forward, c.lateral, c.yaw_rate)
                                  for c in walk.commands])
    end = walk.commands[-1].time + STOP_PERIODS * gait.step_period
    dt = scenario.control_period
    report = None
    for k in range(int(math.ceil(end / dt)) + 1):
        t = k * dt
        command = limits.clip(script.command_at(t), gait.step_period)
        state = advance_walk(state, t, dt, command, gait, limits)
        if state.last_report is not report:
            report = state.last_report
            # Refused by an InputError (the terrain's placement or the height replan),
            # not by the ZMP's room in the sole, which flat ground has too.
            if not report.accepted and math.isnan(report.continuity_jump):
                return report.time, report.reason
    return None

