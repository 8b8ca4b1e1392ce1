"""What a run needs, checked when the scenario loads, before any work or any file.

`load_scenario` checks each field on its own; `check_runnable` checks what a command
will do with the whole scenario and the scenario's robot, the same way for `plan`,
`walk`, `dance` and `diagrams`:

* counts and lengths bounded before anything is allocated: the run's simulated time,
  the plant steps and log samples it takes;
* the nominal standing posture exists (the CoM height is within the legs' reach, with
  the joints inside their limits): every command starts from it;
* the footprints: the two soles (rectangles of the robot description) never overlap,
  standing or landing, nor along the straight line from lift-off to landing; the swing
  foot's planned speed (the quintic blend's peak, relative to the planned CoM) needs no
  leg joint faster than its velocity limit, by the legs' Jacobian at the nominal
  posture (a linearisation: a first-order check, not a proof that the walk succeeds);
* the dance: every arm joint stays inside its position and velocity limits (the arm
  motion sampled every 2 ms);
* for a walk or a dance, the robot itself (drake_walk.robots.checks, what
  `drake-walk robots check` reports): its frames x forward, y left, z up; no collision
  body below the sole plane; the stances' joint torques within the effort limits with
  margin; the legs off their joint limits; the resolver's problem well conditioned.

What cannot be judged before simulating (a walk that tips over for dynamic reasons) is
judged after it: drake_walk.analysis.verdict.
"""

import copy
import math

import numpy as np
from pydrake.math import RollPitchYaw, RotationMatrix
from pydrake.multibody.tree import JacobianWrtVariable

from drake_walk.planning.gait_plan import (
    first_terrain_refusal,
    known_terrain,
    make_gait_plan,
)
from drake_walk.plant.disturbances import push_start_time
from drake_walk.runs.arm_checks import check_arm_joint_motion, check_arm_motion
from drake_walk.dance.arm_waves import arm_motion
from drake_walk.common.errors import InputError
from drake_walk.config.terrain import RampConfig, StairsConfig, feature_extents
from drake_walk.gait.footsteps import Side
from drake_walk.robots import make_robot_plant, nominal_posture
from drake_walk.robots.checks import check_or_refuse
from drake_walk.config.scenario import Scenario, load_scenario

# The longest run, in simulated time: a bound on the time a command can take (a walk
# of the most steps, 1000 at T = 1 s, fits).
MAX_RUN_DURATION = 1200.0  # [s]
MAX_PLANT_STEPS = 10_000_000  # run duration / plant.time_step
MAX_LOG_SAMPLES = 1_000_000  # run duration / log_period
# The soles must stay at least this far apart (their rectangles grown by half of it).
MIN_FEET_CLEARANCE = 0.01  # [m]
# The peak of the quintic blend's rate ds/dtau (at tau = 1/2), and samples of a swing.
_SWING_SAMPLES = np.linspace(0.0, 1.0, 41)


def check_runnable(scenario: Scenario, command: str, steps: int | None = None,
                   periodic: bool = False, duration: float | None = None) -> None:
    """InputError (one line naming the field as the user wrote it) for anything the
    `command` ('plan', 'walk', 'dance', 'diagrams') cannot do with `scenario`; `steps`,
    `periodic` and `duration` are the command's --steps, --periodic, --duration."""
    walk = scenario.walk
    steps_name = "--steps" if steps is not None else "walk.steps"
    count = walk.steps if steps is None else steps
    if steps is not None and walk.footsteps:
        raise InputError(
            f"--steps {steps}: the scenario lists walk.footsteps ({len(walk.footsteps)}),"
            f" which say how many steps there are; leave --steps out")
    if periodic:
        if count < 1:
            raise InputError(f"{steps_name} = {count}: --periodic needs at least 1 "
                             f"period")
        for name, unused in (("walk.footsteps", bool(walk.footsteps)),
                             ("walk.yaw_per_step", walk.yaw_per_step != 0),
                             ("walk.sideways_step", walk.sideways_step != 0)):
            if unused:
                raise InputError(f"--periodic plans the paper's straight periodic walk: "
                                 f"{name} would not be used; leave it out or drop "
                                 f"--periodic")
    description = scenario.robot_description()
    _, robot = make_robot_plant(description)
    gait = scenario.gait
    try:
        q0 = nominal_posture(robot, gait.com_height, gait.half_step_width)
    except RuntimeError:
        raise InputError(
            f"gait.com_height = {gait.com_height!r} with gait.half_step_width = "
            f"{gait.half_step_width!r}: robot '{description.name}' cannot stand so (no "
            f"posture with its joints inside their limits puts its CoM there with the "
            f"soles flat; its nominal CoM height is {description.nominal_com_height} m)"
        ) from None
    if command == "dance":
        run_time = _check_dance(scenario, robot, q0, duration)
    elif periodic:
        run_time = count * gait.step_period
        _check_duration(run_time, f"{steps_name} = {count} periods of "
                                  f"gait.step_period = {gait.step_period!r} s")
    else:
        run_time = _check_walk(scenario, robot, q0, count, steps_name)
    if command in ("walk", "dance"):
        _check_samples(scenario, run_time)
        _check_contact_model(scenario, description)
        check_or_refuse(description, gait)


def _check_contact_model(scenario: Scenario, description) -> None:
    """Strict hydroelastic contact needs every collision geometry (the robot's and the
    ground's) to have hydroelastic properties; Drake finds out only at the first
    contact, mid-simulation."""
    if scenario.plant.contact_model != "hydroelastic":
        return
    from pydrake.geometry import Role
    from pydrake.systems.framework import DiagramBuilder

    from drake_walk.plant import add_simulated_robot

    sim = add_simulated_robot(DiagramBuilder(), description, scenario.servo_gains(),
                              scenario.plant, scenario.ground)
    inspector = sim.scene_graph.model_inspector()
    for geometry in inspector.GetAllGeometryIds(Role.kProximity):
        properties = inspector.GetProximityProperties(geometry)
        if properties is None or not properties.HasGroup("hydroelastic"):
            raise InputError(
                f"plant.contact_model = 'hydroelastic': geometry "
                f"'{inspector.GetName(geometry)}' has no hydroelastic properties, so "
                f"the first contact would stop the run; use 'point' or "
                f"'hydroelastic_with_fallback'")


def _check_duration(run_time: float, what: str) -> None:
    if not (math.isfinite(run_time) and run_time <= MAX_RUN_DURATION):
        raise InputError(f"{what}: a run of {run_time:.4g} s; at most "
                         f"{MAX_RUN_DURATION:g} s")


def _check_samples(scenario: Scenario, run_time: float) -> None:
    for name, period, limit in (("plant.time_step", scenario.plant.time_step,
                                 MAX_PLANT_STEPS),
                                ("log_period", scenario.log_period, MAX_LOG_SAMPLES)):
        if run_time / period > limit:
            raise InputError(
                f"{name} = {period!r}: a run of {run_time:.4g} s would take "
                f"{run_time / period:.3g} of them; at most {limit:.3g} (choose "
                f"{name} >= {run_time / limit:.3g} s)")


def _walk_duration(scenario: Scenario, count: int) -> float:
    """The walk's length [s] by the timeline of drake_walk.gait.footsteps, before the
    plan is built (so that an absurd length allocates nothing)."""
    walk, T = scenario.walk, scenario.gait.step_period
    n = len(walk.footsteps) if walk.footsteps else count
    return walk.initial_standing_time + T + n * T + walk.final_standing_time


def _check_walk(scenario: Scenario, robot, q0: np.ndarray, count: int,
                steps_name: str) -> float:
    walk = scenario.walk
    estimate = _walk_duration(scenario, count)
    _check_duration(estimate, f"{steps_name} = {count} steps of gait.step_period = "
                              f"{scenario.gait.step_period!r} s with "
                              f"walk.initial_standing_time = "
                              f"{walk.initial_standing_time!r} s and "
                              f"walk.final_standing_time = {walk.final_standing_time!r} s")
    _check_terrain(scenario, robot, q0)
    _check_ankle_range(scenario, robot, q0)
    steered_on_terrain = bool(walk.commands) and known_terrain(scenario) is not None
    if steered_on_terrain:
        # A steered walk makes its footsteps online, each plan put on the terrain as
        # it is made (a landing the terrain refuses is not walked): the plan-based
        # checks below see walk.steps' plan on flat ground, as for a steered walk on
        # flat ground; the terrain's own checks are above. A landing the terrain
        # would refuse stops a scripted walk where it stands: refused here instead.
        refusal = first_terrain_refusal(scenario)
        if refusal is not None:
            raise InputError(f"walk.commands: at t = {refusal[0]:.2f} s the known terrain "
                             f"refuses the steered walk's next landing: {refusal[1]}")
        flat = copy.deepcopy(scenario)
        flat.ground.ramps, flat.ground.stairs, flat.ground.steps = [], [], []
        footsteps, plan = make_gait_plan(flat, None if walk.footsteps else count)
    else:
        footsteps, plan = make_gait_plan(scenario, None if walk.footsteps else count)
        _check_planned_reach(scenario, robot, q0, footsteps, plan)
    _check_feet_apart(scenario, robot, footsteps)
    _check_swing_speed(scenario, robot, q0, footsteps, plan)
    check_arm_motion(scenario, robot, q0, footsteps, plan)
    push = scenario.walk.push
    push_start = push_start_time(push, footsteps) if push.force != 0 else None
    if push_start is not None and push_start >= plan.duration:
        field = (f"walk.push.start_time = {push.start_time!r}" if push.start_phase is None
                 else f"walk.push.start_phase = {push.start_phase!r} of step "
                      f"walk.push.phase_step = {push.phase_step!r} (t = "
                      f"{push_start:.4g} s)")
        raise InputError(
            f"{field}: the walk ends at {plan.duration:.4g} s, so the push "
            f"(walk.push.force = {push.force!r} N) would never happen; push earlier")
    return plan.duration


def leg_reach(robot, q0: np.ndarray) -> tuple[float, float]:
    """(H, L) [m]: the body center's height above the sole at the nominal posture q0,
    and its distance from the sole with the leg's joints at zero (straight, in the
    bundled descriptions' convention), for the first leg."""
    plant = robot.plant
    context = plant.CreateDefaultContext()
    sole, body = robot.sole_frames()[0], robot.body_center_frame()
    plant.SetPositions(context, q0)
    nominal = plant.CalcRelativeTransform(context, sole, body).translation()
    q = q0.copy()
    q[robot.legs[0].q_indices] = 0.0
    plant.SetPositions(context, q)
    straight = plant.CalcRelativeTransform(context, sole, body).translation()
    return float(nominal[2]), float(np.linalg.norm(straight))


def _check_terrain(scenario: Scenario, robot, q0: np.ndarray) -> None:
    """The known terrain's features against the robot: a stair's tread holds a whole
    sole, and in the double support between two treads (a riser of `rise`, the feet
    `run` apart) the lower leg reaches the body center held at its nominal height H
    above the upper sole: sqrt((H + rise)^2 + (run / 2)^2) <= L, the straight leg's
    length (`leg_reach`); a platform likewise with the feet a stride half
    (2 |gait.half_step_length|) apart."""
    ground = scenario.ground
    if not (ground.stairs or ground.steps):
        return
    sole = max(size.length for size in robot.sole_sizes)
    H, L = leg_reach(robot, q0)
    name = f"robot '{robot.description.name}' at gait.com_height = " \
           f"{scenario.gait.com_height!r}"
    for i, stairs in enumerate(ground.stairs):
        if stairs.run < sole:
            raise InputError(f"ground.stairs[{i}].run = {stairs.run!r}: shorter than the "
                             f"sole ({sole:g} m) of robot '{robot.description.name}'")
    features = [(f"ground.stairs[{i}].rise", f.rise, f.run)
                for i, f in enumerate(ground.stairs) if f.known]
    features += [(f"ground.steps[{i}].height", f.height,
                  2 * abs(scenario.gait.half_step_length))
                 for i, f in enumerate(ground.steps) if f.known]
    for field_name, rise, spacing in features:
        need = math.hypot(H + rise, 0.5 * spacing)
        if need > L:
            highest = math.sqrt(max(L ** 2 - (0.5 * spacing) ** 2, 0.0)) - H
            raise InputError(
                f"{field_name} = {rise!r}: beyond what the legs of {name} reach (the "
                f"lower leg would need {need:.3f} m of its {L:.3f} m; at most "
                f"{max(highest, 0.0):.3f} m; lower gait.com_height)")


def _check_planned_reach(scenario: Scenario, robot, q0: np.ndarray, footsteps,
                         plan) -> None:
    """On known terrain, the plan's kinematic motion (the resolver fed the plan open
    loop, `resolve_plan`) must not need the resolution's damping: a damped tick means
    a Jacobian near singular, a leg straightened beyond what the plan asks of it, which
    the walk cannot follow (G1 on a +8 degree ramp at its own 0.67 m: its trailing knee
    at its limit, and a fall). Flat plans never come near it (their CoM height is the
    nominal posture's), so they skip the check and its cost."""
    if plan.flat:
        return
    from drake_walk.planning.multibody_plan import COM_GAIN
    from drake_walk.planning.resolved_plan import resolve_plan

    damped = []
    times, q, _ = resolve_plan(robot, q0, footsteps, plan, scenario.control_period,
                               step_height=scenario.walk.step_height,
                               gains=scenario.resolver, com_gain=COM_GAIN, damped=damped)
    if not damped:
        return
    t, limb, _ = damped[0]
    field, value = _feature_near(scenario.ground, float(plan.com(t)[0, 0]))
    # Straight or folded: the body center's distance from that leg's sole against the
    # straight leg's (the two singular postures a leg has).
    plant = robot.plant
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q[int(np.searchsorted(times, t))])
    distance = np.linalg.norm(plant.CalcRelativeTransform(
        context, robot.end_frame(limb), robot.body_center_frame()).translation())
    _, straight = leg_reach(robot, q0)
    how, fix = (("straighten", "beyond the leg's reach; lower gait.com_height")
                if distance > 0.9 * straight else
                ("fold", "the leg folded; raise gait.com_height"))
    raise InputError(
        f"{field} = {value!r}: the plan would {how} the {limb} of robot "
        f"'{robot.description.name}' at gait.com_height = {scenario.gait.com_height!r} "
        f"(at t = {t:.2f} s its resolution turns singular: {fix})")


def _feature_near(ground, x: float) -> tuple[str, float]:
    """(field, value) of the known terrain feature whose extent (`feature_extents`) is
    nearest x [m] along the walk: a ramp's angle, a stair's rise, a platform's
    height."""
    features = {f"ground.{kind}[{i}]": feature for kind in ("ramps", "stairs", "steps")
                for i, feature in enumerate(getattr(ground, kind))}
    _, _, name = min(
        (extent for extent in feature_extents(ground) if features[extent[2]].known),
        key=lambda extent: max(extent[0] - x, x - extent[1], 0.0))
    feature = features[name]
    if isinstance(feature, RampConfig):
        field = "angle_degrees" if feature.angle_degrees != 0 else "cross_angle_degrees"
    else:
        field = "rise" if isinstance(feature, StairsConfig) else "height"
    return f"{name}.{field}", getattr(feature, field)


def _step_label(scenario: Scenario, j: int) -> str:
    if scenario.walk.footsteps:
        return f"walk.footsteps[{j}]"
    return f"step {j + 1}"


def _corners(pose, size, grow: float) -> np.ndarray:
    x, y, yaw = pose
    half_l, half_w = size.length / 2 + grow, size.width / 2 + grow
    local = np.array([[half_l, half_w], [-half_l, half_w], [-half_l, -half_w],
                      [half_l, -half_w]])
    c, s = math.cos(yaw), math.sin(yaw)
    return local @ np.array([[c, s], [-s, c]]) + (x, y)


def rectangles_overlap(a: np.ndarray, b: np.ndarray) -> bool:
    """Whether two convex quadrilaterals (4 x 2 corners, in order) overlap (the
    separating axis theorem: disjoint iff some edge normal separates them)."""
    for poly in (a, b):
        edges = np.roll(poly, -1, axis=0) - poly
        for edge in edges:
            normal = np.array([-edge[1], edge[0]])
            pa, pb = a @ normal, b @ normal
            if pa.max() <= pb.min() or pb.max() <= pa.min():
                return False
    return True


def _check_feet_apart(scenario: Scenario, robot, footsteps) -> None:
    sizes = robot.sole_sizes
    grow = MIN_FEET_CLEARANCE / 2
    where = {Side.LEFT: footsteps.initial_left, Side.RIGHT: footsteps.initial_right}
    if rectangles_overlap(_corners(where[Side.LEFT], sizes[0], grow),
                          _corners(where[Side.RIGHT], sizes[1], grow)):
        raise InputError(
            f"gait.half_step_width = {scenario.gait.half_step_width!r}: the feet start "
            f"{2 * scenario.gait.half_step_width:.4g} m apart (center to center) and "
            f"would overlap: the soles are {sizes[0].width:g} m wide and need "
            f"{MIN_FEET_CLEARANCE:g} m between them (half_step_width >= "
            f"{(sizes[0].width + sizes[1].width) / 4 + MIN_FEET_CLEARANCE / 2:.4g} m)")
    for j, step in enumerate(footsteps.steps):
        side = Side(int(step.side))
        stance = where[side.other()]
        start = np.array(where[side])
        end = np.array(step.pose)
        for tau in np.linspace(0.0, 1.0, 11):
            pose = start + tau * (end - start)
            if rectangles_overlap(_corners(pose, sizes[int(side)], grow),
                                  _corners(stance, sizes[int(side.other())], grow)):
                what = "lands on" if tau == 1.0 else "passes through"
                raise InputError(
                    f"{_step_label(scenario, j)}: the {side.name.lower()} foot {what} "
                    f"the {side.other().name.lower()} foot (the soles would come closer "
                    f"than {MIN_FEET_CLEARANCE:g} m){_width_hint(scenario)}")
        where[side] = step.pose


def _width_hint(scenario: Scenario) -> str:
    walk = scenario.walk
    if walk.footsteps:
        return ""
    if walk.sideways_step != 0:
        return (f"; walk.sideways_step = {walk.sideways_step!r} with "
                f"gait.half_step_width = {scenario.gait.half_step_width!r}")
    return f"; gait.half_step_width = {scenario.gait.half_step_width!r}"


def ankle_angles_on_tilt(robot, q0: np.ndarray, tilt: RotationMatrix,
                         iterations: int = 20) -> list:
    """Per leg, [(joint, q [rad], lower, upper)] of its two joints nearest the sole
    (the ankle) that turn the sole, the body held as at q0, by `tilt` (world): the
    sole standing flat on ground tilted so. Newton steps on the sole's rotation error
    with the two joints' angular Jacobian, to 1e-10 rad."""
    plant = robot.plant
    context = plant.CreateDefaultContext()
    out = []
    for leg, sole in zip(robot.legs, robot.sole_frames()):
        q = q0.copy()
        plant.SetPositions(context, q)
        target = tilt @ sole.CalcRotationMatrixInWorld(context)
        ankle = leg.q_indices[-2:]
        for _ in range(iterations):
            plant.SetPositions(context, q)
            error = (target @ sole.CalcRotationMatrixInWorld(context).inverse()
                     ).ToAngleAxis()
            if error.angle() < 1e-10:
                break
            J = plant.CalcJacobianSpatialVelocity(
                context, JacobianWrtVariable.kV, sole, np.zeros(3),
                plant.world_frame(), plant.world_frame())[:3, leg.v_indices[-2:]]
            step, *_ = np.linalg.lstsq(J, error.angle() * error.axis(), rcond=None)
            q[ankle] += step
        rows = []
        for name, index in zip(leg.joint_names[-2:], ankle):
            joint = plant.GetJointByName(name, robot.model_instance)
            rows.append((name, float(q[index]), float(joint.position_lower_limits()[0]),
                         float(joint.position_upper_limits()[0])))
        out.append(rows)
    return out


def _check_ankle_range(scenario: Scenario, robot, q0: np.ndarray) -> None:
    """Each sloped surface of the ground (a ramp, the tilted floor) against the ankles:
    standing upright on it, each sole flat on it, must leave every ankle joint inside
    its limits. A necessary condition: walking on it needs more."""
    ground = scenario.ground
    slopes = []
    for i, ramp in enumerate(ground.ramps):
        if ramp.angle_degrees:
            slopes.append((f"ground.ramps[{i}].angle_degrees", ramp.angle_degrees,
                           RotationMatrix.MakeYRotation(-math.radians(ramp.angle_degrees))))
        if ramp.cross_angle_degrees:
            slopes.append((f"ground.ramps[{i}].cross_angle_degrees",
                           ramp.cross_angle_degrees,
                           RotationMatrix.MakeXRotation(
                               math.radians(ramp.cross_angle_degrees))))
    if any(ground.tilt_degrees):
        about_x, about_y = (math.radians(a) for a in ground.tilt_degrees)
        slopes.append(("ground.tilt_degrees", list(ground.tilt_degrees),
                       RotationMatrix(RollPitchYaw(about_x, about_y, 0.0))))
    for field_name, value, tilt in slopes:
        for rows in ankle_angles_on_tilt(robot, q0, tilt):
            for name, q, lower, upper in rows:
                if not lower <= q <= upper:
                    raise InputError(
                        f"{field_name} = {value!r}: beyond the ankle range of robot "
                        f"'{robot.description.name}': standing on it needs joint "
                        f"'{name}' at {q:.3f} rad, outside its limits [{lower:.3f}, "
                        f"{upper:.3f}] rad; a gentler slope")


def _leg_jacobians(robot, q0: np.ndarray):
    """Per leg, its sole's spatial velocity (in the body center frame) per unit of its
    joint velocities, at q0; and the joints' velocity limits."""
    plant = robot.plant
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q0)
    body = robot.body_center_frame()
    limits = plant.GetVelocityUpperLimits()
    out = []
    for leg, sole in zip(robot.legs, robot.sole_frames()):
        J = plant.CalcJacobianSpatialVelocity(
            context, JacobianWrtVariable.kV, sole, np.zeros(3), body, body)
        out.append((J[:, leg.v_indices], limits[leg.v_indices], leg.joint_names))
    return out


def _check_swing_speed(scenario: Scenario, robot, q0: np.ndarray, footsteps,
                       plan) -> None:
    if not footsteps.steps:
        return
    from drake_walk.gait.swing import height_profile, quintic_blend

    legs = _leg_jacobians(robot, q0)
    s_rate = quintic_blend(_SWING_SAMPLES)[1]
    h_rate = height_profile(_SWING_SAMPLES)[1]
    where = {Side.LEFT: footsteps.initial_left, Side.RIGHT: footsteps.initial_right}
    worst = (0.0, None)
    for j, step in enumerate(footsteps.steps):
        side = Side(int(step.side))
        delta = np.array(step.pose) - np.array(where[side])
        where[side] = step.pose
        swing = step.touchdown_time - step.liftoff_time
        t = step.liftoff_time + _SWING_SAMPLES * swing
        com_velocity = plan.com_velocity(t)[:, :2]
        yaw = delta[2]
        # The sole's velocity relative to the body center (world axes, the body upright
        # and facing the stance foot's heading, as the nominal posture's linearisation).
        linear = np.column_stack([s_rate[:, None] * delta[:2] / swing - com_velocity,
                                  scenario.walk.step_height * h_rate / swing])
        angular = np.column_stack([np.zeros((len(t), 2)), s_rate * yaw / swing])
        heading = where[side.other()][2]
        c, s = math.cos(heading), math.sin(heading)
        to_body = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])
        V = np.hstack([angular @ to_body.T, linear @ to_body.T])  # (samples, 6)
        J, limits, names = legs[int(side)]
        qdot = np.linalg.lstsq(J, V.T, rcond=None)[0]  # (joints, samples)
        ratio = np.abs(qdot).max(axis=1) / limits
        k = int(np.argmax(ratio))
        if ratio[k] > worst[0]:
            worst = (float(ratio[k]), (j, names[k], float(np.abs(qdot[k]).max()),
                                       float(limits[k]), swing))
    if worst[0] > 1.0:
        j, joint, speed, limit, swing = worst[1]
        gait = scenario.gait
        raise InputError(
            f"gait.step_period = {gait.step_period!r} with "
            f"gait.double_support_change_time = {gait.double_support_change_time!r}: "
            f"{_step_label(scenario, j)} swings in {swing:.3g} s, which needs joint "
            f"'{joint}' at {speed:.3g} rad/s, beyond its limit of {limit:g} rad/s "
            f"(a longer step period, a shorter step, or a lower walk.step_height)")


def _check_dance(scenario: Scenario, robot, q0: np.ndarray,
                 duration: float | None) -> float:
    dance = scenario.dance
    length = dance.duration if duration is None else duration
    ramp = dance.ramp_time if duration is None else min(dance.ramp_time, length / 2)
    run_time = dance.start_time + length
    _check_duration(run_time, f"dance.start_time = {dance.start_time!r} s + "
                              f"{'--duration' if duration is not None else 'dance.duration'}"
                              f" = {length!r} s")
    waves = dance.waves_for(robot.description.dance)
    layout = robot.arm_layout()
    layout.check_waves(waves)
    config = copy.copy(dance)
    config.duration, config.ramp_time = length, ramp
    # The arm motion itself, sampled finely (every 2 ms, at most 200000 samples).
    count = int(min(200_000, max(2_000, length / 0.002)))
    t = np.linspace(dance.start_time, run_time, count)
    arm_q = robot.arm_q_indices()
    positions, velocities = arm_motion(config, waves, layout, q0[arm_q], t)
    check_arm_joint_motion(
        robot, positions, velocities, lambda column: "dance.waves",
        position_hint=" (a smaller offset or amplitude)",
        speed_hint=(f" (a smaller amplitude, a longer period, or a longer dance: its "
                    f"ramps last {ramp:.3g} s)"))
    return run_time


def load_runnable_scenario(command: str, scenario_file=None, robot: str | None = None,
                           steps: int | None = None, periodic: bool = False,
                           duration: float | None = None) -> Scenario:
    """The scenario of `scenario_file` (the defaults if None) for `robot` (a bundled
    name or a description file; the file's if None), checked for everything `command`
    will need (`check_runnable`) before any work starts."""
    scenario = load_scenario(scenario_file, robot)
    check_runnable(scenario, command, steps=steps, periodic=periodic, duration=duration)
    return scenario
