"""Part 2 of `drake-walk bench`: one control tick of three kinematic resolutions.

The same tick for all three, from the same states and commands: a configuration q of
the robot, a base (support) leg whose sole stays planted, and the commands of the
walking controller's resolver: the CoM velocity, the body center's angular velocity, the
swing sole's world velocity [v; omega] and the arms' joint velocities (their motion
is given in joint space, as the walking and dancing diagrams do). Each method does the
whole tick: it writes q into its own plant context (so no method reuses another's
cached kinematics), computes the kinematics it needs with Drake, and solves for the
generalized velocity v (nv = 30).

- ours (`EmbeddedMotionTick`): what the KinematicResolver runs each tick,
  `com_jacobian.PlantedLegResolver` (the fast path of `body_kinematics` + `resolve`,
  tested against them to 1e-12): the whole-body CoM Jacobian once, the end-point
  Jacobians of the legs only (the arms move in joint space), the poses and the CoM; then
  the CoM Jacobian with embedded motion (3 x 6 for the base leg, stacked over the body's
  angular velocity: two 6 x 6 damped solves in all), written into v.
- stacked (`StackedLeastSquaresTick`): all five tasks stacked over all nv velocities,
  with Drake's whole-body CoM Jacobian and both soles' spatial Jacobians (the body's
  angular velocity and the arm joint rates are selector rows of v), solved by least
  squares, `np.linalg.lstsq` (30 x 30 here).
- diffik (`DifferentialIkTick`): the same stacked J and V handed to
  `pydrake.multibody.inverse_kinematics.DoDifferentialInverseKinematics` (the QP),
  with velocity limits of +-1e3 so nothing is clipped.

Task errors are refereed afterwards, outside the timing, with Drake Jacobians computed
afresh (the body's angular velocity from the body center frame's own Jacobian, not from the
selector rows).
"""

from dataclasses import dataclass

import numpy as np
from pydrake.math import RollPitchYaw
from pydrake.multibody.inverse_kinematics import (
    DifferentialInverseKinematicsParameters,
    DifferentialInverseKinematicsStatus,
    DoDifferentialInverseKinematics,
)
from pydrake.multibody.tree import JacobianWrtVariable

from drake_walk.studies.bench.common import (
    Stopwatch,
    fmt_number,
    fmt_spread,
    met_text,
    paired_ratio,
    profile_markdown,
    profile_top,
    summary,
    target,
)
from drake_walk.kinematics.com_jacobian import body_kinematics
from drake_walk.kinematics.planted_leg import PlantedLegResolver
from drake_walk.robots import make_robot_plant, nominal_posture
from drake_walk.config.scenario import Scenario

TASKS = ("com", "body_orientation", "base_sole", "swing_sole", "arm_joints")
JOINT_PERTURBATION = 0.2  # [rad], uniform, about the nominal posture
DIFFIK_VELOCITY_LIMIT = 1e3  # [rad/s, m/s], generous: the QP is never clipped
WARMUP_TICKS = 20
SEED = 5

STACKED_RATIO_TARGET = 0.5
DIFFIK_RATIO_TARGET = 0.1
TASK_ERROR_TARGET = 1e-9  # [m/s, rad/s]

# Drake's spatial Jacobian rows are [omega; v]; the tasks' are the paper's [v; omega].
_PAPER_ROWS = np.array([3, 4, 5, 0, 1, 2])
_KV = JacobianWrtVariable.kV


@dataclass(frozen=True)
class TickInput:
    """A state and the commands of one control tick (world frame, SI units)."""

    q: np.ndarray  # (nq,) configuration
    base: str  # the planted leg's name
    swing: str  # the other leg's name
    com_velocity: np.ndarray  # (3,) [m/s]
    body_angular_velocity: np.ndarray  # (3,) [rad/s]
    swing_velocity: np.ndarray  # (6,) [v; omega] of the swing sole [m/s, rad/s]
    arm_qdot: np.ndarray  # the arms' joint rates, arm after arm [rad/s]


def make_ticks(robot, q_nominal: np.ndarray, count: int, seed: int = SEED
               ) -> list[TickInput]:
    """`count` ticks: the nominal posture with every limb joint perturbed uniformly by up
    to JOINT_PERTURBATION, the body center turned and moved; random commands of
    walking size; the base leg alternates."""
    rng = np.random.default_rng(seed)
    floating = robot.floating_q_indices()
    legs = [leg.name for leg in robot.legs]
    ticks = []
    for k in range(count):
        q = q_nominal.copy()
        for limb in robot.limbs.values():
            q[limb.q_indices] += rng.uniform(-JOINT_PERTURBATION, JOINT_PERTURBATION,
                                             len(limb.q_indices))
        rpy = RollPitchYaw(*rng.uniform(-0.3, 0.3, 2), rng.uniform(-np.pi, np.pi))
        q[floating[:4]] = rpy.ToQuaternion().wxyz()
        q[floating[4:]] += rng.uniform(-0.5, 0.5, 3)
        ticks.append(TickInput(
            q=q, base=legs[k % 2], swing=legs[1 - k % 2],
            com_velocity=rng.normal(0.0, 0.2, 3),
            body_angular_velocity=rng.normal(0.0, 0.3, 3),
            swing_velocity=rng.normal(0.0, 0.3, 6),
            arm_qdot=rng.normal(0.0, 0.5, len(robot.arm_v_indices()))))
    return ticks


class EmbeddedMotionTick:
    """Ours, as the KinematicResolver runs it each tick: `PlantedLegResolver.update`
    (the CoM Jacobian once, the legs' end-frame Jacobians, the poses and the CoM) and
    `PlantedLegResolver.resolve` (the CoM Jacobian with embedded motion: two 6 x 6
    damped solves), which writes v."""

    name = "ours"

    def __init__(self, robot):
        self._robot = robot
        self._plant = robot.plant
        self._context = self._plant.CreateDefaultContext()
        self._resolver = PlantedLegResolver(robot)
        self.damped = False  # whether the last tick used damped least squares

    def kinematics(self, tick: TickInput) -> PlantedLegResolver:
        self._plant.SetPositions(self._context, tick.q)
        self._resolver.update(self._context)
        return self._resolver

    def solve(self, kin: PlantedLegResolver, tick: TickInput) -> np.ndarray:
        v = kin.resolve(tick.base, tick.com_velocity, tick.body_angular_velocity,
                        tick.swing_velocity, tick.arm_qdot)
        self.damped = any(d > 0.0 for d in kin.damping.values())
        return v

    def __call__(self, tick: TickInput) -> np.ndarray:
        return self.solve(self.kinematics(tick), tick)

    def kinematics_all_limbs(self, tick: TickInput):
        """The general path's snapshot, body_kinematics with all four limbs' end-point
        Jacobians (as the KinematicResolver called it before the fast path), for the
        per-stage breakdown."""
        self._plant.SetPositions(self._context, tick.q)
        return body_kinematics(self._robot, self._context)


class StackedLeastSquaresTick:
    """Whole-body least squares: the five tasks stacked over all nv velocities.

    Rows: CoM (3, Drake's whole-body CoM Jacobian), body angular velocity (3, selector
    of the floating joint's angular velocity, which Drake expresses in world), base sole
    [v; omega] (6, commanded 0), swing sole [v; omega] (6), arm joints (selector), and
    the joints of no limb (waist, neck: selector, commanded 0, as the resolver holds
    them), so that the stack is square on every robot.
    """

    name = "stacked"

    def __init__(self, robot):
        self._robot = robot
        self._plant = robot.plant
        self._context = self._plant.CreateDefaultContext()
        self._world = self._plant.world_frame()
        self._frames = {leg.name: robot.end_frame(leg.name) for leg in robot.legs}
        nv = self._plant.num_velocities()
        arm_v = robot.arm_v_indices()
        held_v = robot.held_v_indices()
        self._arm_rows = slice(18, 18 + len(arm_v))
        self.rows = 18 + len(arm_v) + len(held_v)
        self._J = np.zeros((self.rows, nv))
        self._J[3:6, robot.floating_v_indices()[:3]] = np.eye(3)
        self._J[self._arm_rows, arm_v] = np.eye(len(arm_v))
        self._J[self._arm_rows.stop:, held_v] = np.eye(len(held_v))
        self._V = np.zeros(self.rows)
        self._origin = np.zeros(3)

    def assemble(self, tick: TickInput):
        """(J, V) of the stacked task at tick.q (J and V are reused arrays)."""
        plant, context, world, J, V = (self._plant, self._context, self._world,
                                       self._J, self._V)
        plant.SetPositions(context, tick.q)
        J[0:3] = plant.CalcJacobianCenterOfMassTranslationalVelocity(
            context, _KV, world, world)
        J[6:12] = plant.CalcJacobianSpatialVelocity(
            context, _KV, self._frames[tick.base], self._origin, world, world)[_PAPER_ROWS]
        J[12:18] = plant.CalcJacobianSpatialVelocity(
            context, _KV, self._frames[tick.swing], self._origin, world,
            world)[_PAPER_ROWS]
        V[0:3] = tick.com_velocity
        V[3:6] = tick.body_angular_velocity
        V[6:12] = 0.0
        V[12:18] = tick.swing_velocity
        V[self._arm_rows] = tick.arm_qdot
        V[self._arm_rows.stop:] = 0.0
        return J, V

    @staticmethod
    def solve(J: np.ndarray, V: np.ndarray) -> np.ndarray:
        return np.linalg.lstsq(J, V, rcond=None)[0]

    def __call__(self, tick: TickInput) -> np.ndarray:
        return self.solve(*self.assemble(tick))


class DifferentialIkTick:
    """Drake's DoDifferentialInverseKinematics (QP) on the stacked J and V."""

    name = "diffik"

    def __init__(self, robot, time_step: float):
        self._stack = StackedLeastSquaresTick(robot)
        plant = robot.plant
        nv = plant.num_velocities()
        self._parameters = DifferentialInverseKinematicsParameters(
            plant.num_positions(), nv)
        self._parameters.set_time_step(time_step)
        limit = DIFFIK_VELOCITY_LIMIT * np.ones(nv)
        self._parameters.set_joint_velocity_limits((-limit, limit))
        self._v_current = np.zeros(nv)
        self._nan = np.full(nv, np.nan)
        self.failed = False  # whether the last tick found no solution

    def assemble(self, tick: TickInput):
        return self._stack.assemble(tick)

    def solve(self, J: np.ndarray, V: np.ndarray, q: np.ndarray) -> np.ndarray:
        # J is square and full rank here, so DiffIK needs neither N(q) nor N+(q).
        result = DoDifferentialInverseKinematics(q, self._v_current, V, J,
                                                 self._parameters)
        self.failed = (result.status != DifferentialInverseKinematicsStatus.kSolutionFound
                       or result.joint_velocities is None)
        return self._nan.copy() if self.failed else np.asarray(result.joint_velocities)

    def __call__(self, tick: TickInput) -> np.ndarray:
        J, V = self.assemble(tick)
        return self.solve(J, V, tick.q)


class TaskReferee:
    """Task errors of a velocity v at a tick, from Drake Jacobians computed afresh."""

    def __init__(self, robot):
        self._robot = robot
        self._plant = robot.plant
        self._context = self._plant.CreateDefaultContext()
        self._arm_v = robot.arm_v_indices()

    def _spatial(self, frame) -> np.ndarray:
        world = self._plant.world_frame()
        return self._plant.CalcJacobianSpatialVelocity(
            self._context, _KV, frame, np.zeros(3), world, world)

    def errors(self, tick: TickInput, v: np.ndarray) -> dict:
        """Norm of each task's error (TASKS) [m/s or rad/s]."""
        plant, robot = self._plant, self._robot
        plant.SetPositions(self._context, tick.q)
        world = plant.world_frame()
        com = plant.CalcJacobianCenterOfMassTranslationalVelocity(
            self._context, _KV, world, world) @ v
        body = (self._spatial(robot.body_center_frame()) @ v)[:3]
        base = (self._spatial(robot.end_frame(tick.base)) @ v)[_PAPER_ROWS]
        swing = (self._spatial(robot.end_frame(tick.swing)) @ v)[_PAPER_ROWS]
        return dict(
            com=float(np.linalg.norm(com - tick.com_velocity)),
            body_orientation=float(np.linalg.norm(body - tick.body_angular_velocity)),
            base_sole=float(np.linalg.norm(base)),
            swing_sole=float(np.linalg.norm(swing - tick.swing_velocity)),
            arm_joints=float(np.linalg.norm(v[self._arm_v] - tick.arm_qdot)))


def _time_interleaved(methods: dict, ticks: list, warmup: list) -> tuple[dict, dict]:
    """Times each method on every tick, the order rotating per tick, after running all
    on the `warmup` ticks untimed; returns (seconds, velocities) per method."""
    names = list(methods)
    seconds = {name: [] for name in names}
    velocities = {name: [] for name in names}
    for tick in warmup:
        for name in names:
            methods[name](tick)
    with Stopwatch() as sw:
        for k, tick in enumerate(ticks):
            shift = k % len(names)
            for name in names[shift:] + names[:shift]:
                v, dt = sw.time(methods[name], tick)
                seconds[name].append(dt)
                velocities[name].append(v)
    return seconds, velocities


def _stage_breakdown(ours, stacked, diffik, ticks: list) -> dict:
    """Per-stage times [us] (interleaved) of the three ticks, and Drake's floor."""
    stages = {name: [] for name in (
        "ours_kinematics", "ours_kinematics_all_limbs", "ours_resolve",
        "stacked_kinematics", "stacked_lstsq", "stacked_lu_solve", "diffik_qp")}
    def ours_stages(sw, tick, all_limbs_first):
        # The first stage after another group runs cache-cold: alternate which it is.
        if all_limbs_first:
            stages["ours_kinematics_all_limbs"].append(
                sw.time(ours.kinematics_all_limbs, tick)[1])
        kin, dt = sw.time(ours.kinematics, tick)
        stages["ours_kinematics"].append(dt)
        if not all_limbs_first:
            stages["ours_kinematics_all_limbs"].append(
                sw.time(ours.kinematics_all_limbs, tick)[1])
        stages["ours_resolve"].append(sw.time(ours.solve, kin, tick)[1])

    def stacked_stages(sw, tick, _):
        (J, V), dt = sw.time(stacked.assemble, tick)
        stages["stacked_kinematics"].append(dt)
        stages["stacked_lstsq"].append(sw.time(stacked.solve, J, V)[1])
        stages["stacked_lu_solve"].append(sw.time(np.linalg.solve, J, V)[1])

    def diffik_stages(sw, tick, _):
        J, V = diffik.assemble(tick)
        stages["diffik_qp"].append(sw.time(diffik.solve, J, V, tick.q)[1])

    groups = [ours_stages, stacked_stages, diffik_stages]
    with Stopwatch() as sw:
        for k, tick in enumerate(ticks):
            shift = k % len(groups)
            for group in groups[shift:] + groups[:shift]:
                group(sw, tick, k % 2 == 0)
    result = {name: summary(values, 1e6) for name, values in stages.items()}
    result["algebra_ratio_ours_resolve_to_stacked_lstsq"] = paired_ratio(
        stages["ours_resolve"], stages["stacked_lstsq"])
    return result


def run_resolution(settings, scenario: Scenario | None = None) -> dict:
    """Part 2: headline keys, targets, details, and its Markdown; on the scenario's
    robot (default: the default scenario)."""
    scenario = Scenario() if scenario is None else scenario
    _, robot = make_robot_plant(scenario.robot_description())
    q_nominal = nominal_posture(robot, scenario.gait.com_height,
                                scenario.gait.half_step_width)
    count = max(settings.resolution_ticks, 1)
    ticks = make_ticks(robot, q_nominal, count + WARMUP_TICKS)
    ours = EmbeddedMotionTick(robot)
    stacked = StackedLeastSquaresTick(robot)
    diffik = DifferentialIkTick(robot, scenario.control_period)
    methods = {"ours": ours, "stacked": stacked, "diffik": diffik}
    timed = ticks[WARMUP_TICKS:]
    seconds, velocities = _time_interleaved(methods, timed, ticks[:WARMUP_TICKS])

    referee = TaskReferee(robot)
    errors, damped, failed = {}, 0, 0
    for name in methods:
        per_task = {task: 0.0 for task in TASKS}
        for tick, v in zip(timed, velocities[name]):
            if not np.all(np.isfinite(v)):
                per_task = {task: float("inf") for task in TASKS}
                if name == "diffik":
                    failed += 1
                continue
            for task, error in referee.errors(tick, v).items():
                per_task[task] = max(per_task[task], error)
        errors[name] = dict(per_task, max=max(per_task.values()))
    for tick in timed:
        ours(tick)
        damped += ours.damped

    times = {name: summary(s, 1e6) for name, s in seconds.items()}
    ratio_stacked = paired_ratio(seconds["ours"], seconds["stacked"])
    ratio_diffik = paired_ratio(seconds["ours"], seconds["diffik"])
    profile_ticks = timed[:max(1, min(settings.resolution_profile_ticks, len(timed)))]
    stages = _stage_breakdown(ours, stacked, diffik, profile_ticks)
    headline = dict(
        resolver_us_per_tick=times["ours"]["median"],
        stacked_us_per_tick=times["stacked"]["median"],
        diffik_us_per_tick=times["diffik"]["median"],
        resolver_to_stacked_time_ratio=ratio_stacked["median"],
        resolver_to_diffik_time_ratio=ratio_diffik["median"],
        resolver_task_error_max=errors["ours"]["max"],
        stacked_task_error_max=errors["stacked"]["max"],
        diffik_task_error_max=errors["diffik"]["max"],
    )
    targets = [
        target("resolution tick: ours / stacked least squares", ratio_stacked["median"],
               STACKED_RATIO_TARGET, "max", "x"),
        target("resolution tick: ours / DoDifferentialInverseKinematics",
               ratio_diffik["median"], DIFFIK_RATIO_TARGET, "max", "x"),
        target("our resolver's largest task error", errors["ours"]["max"],
               TASK_ERROR_TARGET, "max", " (m/s, rad/s)"),
    ]
    profile = None
    if targets[0]["met"] is not True or targets[1]["met"] is not True:
        def ours_ticks():
            for tick in profile_ticks:
                ours(tick)

        profile = profile_top(ours_ticks, count=14, per=len(profile_ticks),
                              per_label="tick")
    details = dict(
        method=dict(
            tick="SetPositions(q) into the method's own context, the Drake kinematics it "
                 "needs, the solve, v (nv) out; order rotated per tick",
            ours="PlantedLegResolver.update(context) + .resolve(...) (the fast path of "
                 "body_kinematics(robot, context, jacobian_limbs=legs) + resolve(...), "
                 "as KinematicResolver runs it)",
            stacked="np.linalg.lstsq of the 30 x 30 stack (CoM, body angular velocity, "
                    "both soles, arm joints) with the whole-body CoM Jacobian",
            diffik="DoDifferentialInverseKinematics(q, 0, V, J, params), time step "
                   f"{scenario.control_period} s, velocity limits +-"
                   f"{DIFFIK_VELOCITY_LIMIT:g}",
            states=f"nominal posture, limb joints +-{JOINT_PERTURBATION} rad uniform, "
                   "body center turned and moved; base leg alternating; seed "
                   f"{SEED}",
            errors="norm per task, max over ticks, refereed with Drake Jacobians"),
        ticks=count, us_per_tick=times, ratio_to_stacked=ratio_stacked,
        ratio_to_diffik=ratio_diffik, task_errors=errors, resolver_damped_ticks=damped,
        diffik_failed_ticks=failed, stages_us=stages, stage_ticks=len(profile_ticks),
        profile=profile)
    return dict(headline=headline, targets=targets, details=details,
                summary_rows=_summary_rows(times, ratio_stacked, ratio_diffik, errors,
                                           targets),
                markdown=_markdown(count, times, ratio_stacked, ratio_diffik, errors,
                                   stages, profile, damped, failed))


def _summary_rows(times, ratio_stacked, ratio_diffik, errors, targets) -> list[str]:
    return [
        f"| resolution tick [us] | {fmt_spread(times['ours'])} | stacked lstsq "
        f"{fmt_spread(times['stacked'])} | ours takes "
        f"{fmt_number(ratio_stacked['median'])}x the time | <= 0.5x | "
        f"{met_text(targets[0]['met'])} |",
        f"| resolution tick [us] | {fmt_spread(times['ours'])} | DiffIK QP "
        f"{fmt_spread(times['diffik'])} | ours takes "
        f"{fmt_number(ratio_diffik['median'])}x the time | <= 0.1x | "
        f"{met_text(targets[1]['met'])} |",
        f"| largest task error [m/s, rad/s] | {fmt_number(errors['ours']['max'])} | "
        f"stacked {fmt_number(errors['stacked']['max'])}, DiffIK "
        f"{fmt_number(errors['diffik']['max'])} | - | <= 1e-9 | "
        f"{met_text(targets[2]['met'])} |",
    ]


def _markdown(count, times, ratio_stacked, ratio_diffik, errors, stages, profile,
              damped, failed) -> list[str]:
    labels = {"ours": "ours (embedded motion)", "stacked": "stacked least squares",
              "diffik": "DoDifferentialInverseKinematics"}
    lines = [
        "## 2. Resolution: one control tick, three methods",
        "",
        f"{count} ticks from the same states and commands (CoM velocity, body angular "
        "velocity, planted base sole, swing sole velocity, arm joint rates); every "
        "method writes q into its own context, computes its Drake kinematics and "
        "solves; the order rotates per tick. Errors: norm per task, max over the "
        "ticks, refereed with Drake Jacobians computed afresh.",
        "",
        "| method | us per tick | min | ratio ours / it | " + " | ".join(TASKS) + " |",
        "| --- | --- | --- | --- | " + " | ".join("---" for _ in TASKS) + " |",
    ]
    ratios = {"ours": None, "stacked": ratio_stacked, "diffik": ratio_diffik}
    for name, label in labels.items():
        lines.append(
            f"| {label} | {fmt_spread(times[name])} | {fmt_number(times[name]['min'])} | "
            f"{fmt_spread(ratios[name]) if ratios[name] else '-'} | "
            + " | ".join(fmt_number(errors[name][task], 2) for task in TASKS) + " |")
    lines += ["", f"Ticks where ours damped a near-singular solve: {damped}; ticks where "
                  f"DiffIK found no solution: {failed}.", "",
              "Per-stage breakdown (same ticks, interleaved) [us]:", "",
              "| stage | median [quartiles] |", "| --- | --- |"]
    described = {
        "ours_kinematics": "ours: SetPositions + PlantedLegResolver.update (CoM "
                           "Jacobian, 2 leg Jacobians, CoM, 3 poses)",
        "ours_kinematics_all_limbs": "(general path: SetPositions + body_kinematics with "
                                     "all 4 limb Jacobians)",
        "ours_resolve": "ours: PlantedLegResolver.resolve, v out",
        "stacked_kinematics": "stacked and DiffIK: SetPositions + CoM and 2 sole "
                              "Jacobians + assembly (Drake's floor for this tick)",
        "stacked_lstsq": "stacked: np.linalg.lstsq 30 x 30",
        "stacked_lu_solve": "(np.linalg.solve 30 x 30: LU, no least squares)",
        "diffik_qp": "DiffIK: DoDifferentialInverseKinematics",
    }
    for name, text in described.items():
        lines.append(f"| {text} | {fmt_spread(stages[name])} |")
    algebra = stages["algebra_ratio_ours_resolve_to_stacked_lstsq"]
    lines += ["", f"The solves alone (ours' resolve + v against the stacked lstsq, from "
                  f"the same kinematics): ours takes {fmt_spread(algebra)} of the time."]
    if profile is not None:
        floor = stages["stacked_kinematics"]["median"]
        lines += [
            "",
            "Why the resolution targets are missed: 0.5x of the stacked tick is "
            f"{fmt_number(STACKED_RATIO_TARGET * times['stacked']['median'])} us and 0.1x "
            f"of DiffIK's is {fmt_number(DIFFIK_RATIO_TARGET * times['diffik']['median'])}"
            f" us, against a Drake floor of {fmt_number(floor)} us that every method pays "
            "(SetPositions, the whole-body CoM Jacobian, two sole Jacobians: the stacked "
            "kinematics stage). Ours needs "
            f"{fmt_number(stages['ours_kinematics']['median'])} us for its kinematics "
            "snapshot (the same Drake calls plus the CoM and the body's and soles' poses "
            "of Eq. 16-27) and "
            f"{fmt_number(stages['ours_resolve']['median'])} us to resolve, where lstsq "
            f"takes {fmt_number(stages['stacked_lstsq']['median'])} us. Our linear "
            "algebra is two 6 x 6 solves (LU inverses, certified undamped by "
            "1 / ||A^-1||_F) against a 30 x 30 least-squares SVD; at these sizes each "
            "numpy call costs about a microsecond of Python overhead whatever its flops "
            "(more when the interleaved methods have left the caches cold), and the "
            "resolution makes about thirty where lstsq is one. The profile of ours:",
            "", *profile_markdown(profile, "Profile of ours")]
    return lines
