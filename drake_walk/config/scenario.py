"""Scenarios: everything a user would change, as dataclasses loaded from YAML.

The defaults are the paper's Sec. VI values (the controller gains always; the gait and
the servo gains are the robot's, and the default robot's gait is the paper's). A scenario
file only names what differs from them; `load_scenario` reads it with
`pydrake.common.yaml.yaml_load_typed` over `default_scenario(robot)` after checking
every key against the schema, so an unknown or misspelled field is named in the error.
"""

import copy
import dataclasses
import math
import typing
from dataclasses import dataclass, field
from pathlib import Path
from typing import Optional

from pydrake.multibody.plant import MultibodyPlantConfig
from pydrake.systems.analysis import SimulatorConfig

from drake_walk.config.drake_checks import check_plant_config, check_simulator_config
from drake_walk.control.gains import check_gains
from drake_walk.config.arm_motion import ArmMotionConfig, check_arm_motion_for_robot
from drake_walk.config.dance import DanceConfig
from drake_walk.common.errors import InputError
from drake_walk.gait.footsteps import MAX_FOOT_YAW_CHANGE
from drake_walk.gait.parameters import GaitParameters, natural_frequency
from drake_walk.kinematics.resolver_gains import ResolverGains
from drake_walk.config.limits import MAX_STEPS
from drake_walk.config.perturbations import GroundConfig, ModelErrorConfig, SensorConfig
from drake_walk.kinematics.sole_tilt import SOLE_TILT_REFERENCES
from drake_walk.robots import (
    DEFAULT_ROBOT,
    RobotDescription,
    ServoGains,
    load_robot_description,
)
from drake_walk.common.yaml_files import load_yaml_file, read_yaml_mapping, show

# A sideways step longer than this is a leap (the footstep generator's own bound).
MAX_SIDEWAYS_STEP = 0.5  # [m]
MAX_STEP_HEIGHT = 0.5  # [m], the swing-foot planner's bound
# The loggers sample at most this far apart: the metrics (falls, steps landed, ZMP in
# the support) need several samples per step.
MAX_LOG_PERIOD = 0.05  # [s]
# A loop updated every dt with a feedback gain k [1/s] shrinks its error by (1 - k dt)
# per update (explicit Euler): it diverges for k dt >= 2.
MAX_GAIN_TIMES_PERIOD = 2.0


@dataclass
class ControllerConfig:
    """Gains of the walking controller, Eq. (31), per axis (x, y)."""

    k_p: list[float] = field(default_factory=lambda: [3.0, 1.8])  # ZMP gains [1/s]
    k_c: list[float] = field(default_factory=lambda: [6.6, 3.8])  # CoM gains [1/s]
    # Low-pass time constant of the measured ZMP fed back (see estimators.ZmpFilter).
    zmp_filter_time_constant: float = 0.25  # [s]
    # Run gains outside the simplified model's exact stability region 0 < k_p < k_c
    # (refused by default): for gain maps that test that region on the robot.
    allow_unstable_gains: bool = False
    # Foot force difference control (drake_walk.control.foot_force_difference): the
    # soles' height difference fed back from the measured foot forces to the planned
    # load share, [m/(N s)] (0: off) and its leak time constant [s].
    foot_force_difference_gain: float = 0.0
    foot_force_difference_time_constant: float = 0.1

    def validate(self, com_height: float | None = None) -> None:
        """With `com_height` [m], the gains must also make the error dynamics stable
        (0 < k_p < k_c per axis, drake_walk.control.gains.check_gains), as `walk`
        requires: every command refuses them alike."""
        for name in ("k_p", "k_c"):
            value = getattr(self, name)
            if len(value) != 2 or not all(math.isfinite(k) for k in value):
                raise InputError(
                    f"controller.{name} = {show(value)}: must be two finite numbers "
                    f"[x, y] in 1/s")
        tau = self.zmp_filter_time_constant
        if not (math.isfinite(tau) and tau >= 0):
            raise InputError(f"controller.zmp_filter_time_constant = {tau!r}: must be "
                             f">= 0 s")
        gain = self.foot_force_difference_gain
        if not (math.isfinite(gain) and gain >= 0):
            raise InputError(f"controller.foot_force_difference_gain = {gain!r}: must be "
                             f">= 0 m/(N s) (0: off)")
        tau = self.foot_force_difference_time_constant
        if not (math.isfinite(tau) and tau > 0):
            raise InputError(f"controller.foot_force_difference_time_constant = {tau!r}: "
                             f"must be > 0 s")
        if com_height is None or self.allow_unstable_gains:
            return
        omega_n = natural_frequency(com_height)
        for i, axis in enumerate(("x", "y")):
            try:
                check_gains(self.k_p[i], self.k_c[i], omega_n, axis)
            except InputError as e:
                raise InputError(
                    f"controller.k_p[{i}] = {self.k_p[i]!r}, controller.k_c[{i}] = "
                    f"{self.k_c[i]!r}: {e}") from None


@dataclass
class PlannerConfig:
    """The gait planner: the closed-form ZMP/CoM plan of the footsteps (paper Sec. III).

    With multibody_compensation the CoM is planned for the desired ZMP minus the
    multibody ZMP error of the plan (the swing leg's and arms' momentum, which the
    rolling sphere leaves out), iterated up to compensation_passes times; see
    drake_walk.gait.zmp_compensation and drake_walk.planning.multibody_plan. It puts the
    plan's whole-body ZMP within 1 mm of the desired one on every bundled robot; the
    closed-loop walk gains from it only together with the ground compensations
    (robot.sole_sink_compensation, robot.sole_tilt_compensation,
    controller.foot_force_difference_gain; all four: scenarios/compensated.yaml and
    docs/design/compensations.md). Off by default: it costs ~1 s of planning a run. Fixed
    footstep plans only (a steered walk is planned online).
    """

    multibody_compensation: bool = False
    compensation_passes: int = 4

    def validate(self) -> None:
        if not 0 <= self.compensation_passes <= 20:
            raise InputError(f"planner.compensation_passes = {self.compensation_passes!r}"
                             f": must be a whole number in [0, 20]")


@dataclass
class FootstepRow:
    """One explicit footstep: the swing foot's landing pose in world."""

    side: str = "left"  # "left" or "right"
    x: float = 0.0  # [m]
    y: float = 0.0  # [m]
    yaw: float = 0.0  # [rad]


@dataclass
class PushConfig:
    """A horizontal push on a body during the walk (force 0: no push)."""

    force: float = 0.0  # [N], along `direction_degrees` (negative: the opposite way)
    # The push's direction in the ground plane, from world +x (forward) towards +y
    # (left) [degrees]; the default 90 pushes along +y.
    direction_degrees: float = 90.0
    start_time: float = 5.0  # [s]
    # When set, the push starts at this phase [0, 1) of step `phase_step` (0 at its
    # swing foot's liftoff, one step period T per phase unit) instead of start_time.
    start_phase: Optional[float] = None
    phase_step: int = 4  # which step (0 = the first) start_phase counts from
    duration: float = 0.1  # [s]
    body: str = ""  # the pushed body's name; empty: the robot's body center

    def validate(self) -> None:
        for name in ("force", "direction_degrees", "start_time", "duration"):
            if not math.isfinite(getattr(self, name)):
                raise InputError(f"walk.push.{name} = {getattr(self, name)!r}: must be "
                                 f"a finite number")
        if self.duration <= 0 or self.start_time < 0:
            raise InputError(
                f"walk.push: start_time = {self.start_time!r} must be >= 0 s and "
                f"duration = {self.duration!r} > 0 s")
        if self.start_phase is not None and not 0 <= self.start_phase < 1:
            raise InputError(f"walk.push.start_phase = {self.start_phase!r}: must be "
                             f"in [0, 1) (a fraction of the step period)")


@dataclass
class WalkCommand:
    """A walk command from `time` on, held until the next one (path frame)."""

    time: float = 0.0  # [s]
    forward: float = 0.0  # [m/s]
    lateral: float = 0.0  # [m/s], > 0 to the left
    yaw_rate: float = 0.0  # [rad/s], > 0 turns left


@dataclass
class WalkConfig:
    """The footstep plan: generated (straight, turning, sideways) or listed."""

    steps: int = 10
    first_swing: str = "left"  # which foot takes the first step
    step_height: float = 0.05  # swing-foot apex above the ground [m]
    yaw_per_step: float = 0.0  # turning [rad per step]; 0 walks straight
    sideways_step: float = 0.0  # lateral displacement per step [m] (no forward motion)
    # Standing at rest before the first weight shift (the robot settles onto its
    # servos from the nominal posture) and after the last.
    initial_standing_time: float = 1.0  # [s]
    final_standing_time: float = 1.0  # [s]
    # When not empty, these footsteps replace the generated ones.
    footsteps: list[FootstepRow] = field(default_factory=list)
    push: PushConfig = field(default_factory=PushConfig)
    # When not empty, the robot is steered by these commands (times increasing) and
    # its footsteps are made online; the run ends 3 step periods + final_standing_time
    # after the last command.
    commands: list[WalkCommand] = field(default_factory=list)
    # Arm motion while walking (drake_walk.config.arm_motion); unset: the arms still.
    arm_motion: Optional[ArmMotionConfig] = None

    def validate(self) -> None:
        if not 0 <= self.steps <= MAX_STEPS:
            raise InputError(f"walk.steps = {show(self.steps)}: must be a whole number "
                             f"in [0, {MAX_STEPS}]")
        if self.first_swing not in ("left", "right"):
            raise InputError(
                f"walk.first_swing = {show(self.first_swing)}: must be 'left' or "
                f"'right'")
        if not (math.isfinite(self.step_height)
                and 0 < self.step_height <= MAX_STEP_HEIGHT):
            raise InputError(
                f"walk.step_height = {self.step_height!r}: must be in (0, "
                f"{MAX_STEP_HEIGHT}] m")
        max_yaw = MAX_FOOT_YAW_CHANGE / 2
        if not (math.isfinite(self.yaw_per_step) and abs(self.yaw_per_step) <= max_yaw):
            raise InputError(
                f"walk.yaw_per_step = {self.yaw_per_step!r}: must be a finite angle in "
                f"[-{max_yaw:.4g}, {max_yaw:.4g}] rad (each foot then turns by at most "
                f"{MAX_FOOT_YAW_CHANGE:.4g} rad per step)")
        if not (math.isfinite(self.sideways_step)
                and abs(self.sideways_step) <= MAX_SIDEWAYS_STEP):
            raise InputError(
                f"walk.sideways_step = {self.sideways_step!r}: must be a finite length "
                f"in [-{MAX_SIDEWAYS_STEP}, {MAX_SIDEWAYS_STEP}] m")
        if self.yaw_per_step != 0 and self.sideways_step != 0:
            raise InputError(
                f"walk.yaw_per_step = {self.yaw_per_step!r} and walk.sideways_step = "
                f"{self.sideways_step!r}: a walk either turns or steps sideways; set "
                f"one of them to 0")
        if self.footsteps and (self.yaw_per_step != 0 or self.sideways_step != 0):
            raise InputError(
                "walk.footsteps is set, so walk.yaw_per_step and walk.sideways_step "
                "would not be used: leave them out (the listed footsteps say where "
                "the feet go)")
        if len(self.footsteps) > MAX_STEPS:
            raise InputError(f"walk.footsteps: {len(self.footsteps)} footsteps; at most "
                             f"{MAX_STEPS}")
        self.push.validate()
        if self.arm_motion is not None:
            self.arm_motion.validate()
        if self.push.start_phase is not None and not (
                0 <= self.push.phase_step < max(self.steps, len(self.footsteps))):
            raise InputError(
                f"walk.push.phase_step = {self.push.phase_step!r}: must name one of the "
                f"walk's steps, 0 to {max(self.steps, len(self.footsteps)) - 1}")
        for name in ("initial_standing_time", "final_standing_time"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0):
                raise InputError(f"walk.{name} = {value!r}: must be >= 0 s")
        for i, row in enumerate(self.footsteps):
            if row.side not in ("left", "right"):
                raise InputError(
                    f"walk.footsteps[{i}].side = {show(row.side)}: must be 'left' or "
                    f"'right'")
            for name in ("x", "y", "yaw"):
                if not math.isfinite(getattr(row, name)):
                    raise InputError(
                        f"walk.footsteps[{i}].{name} = {getattr(row, name)!r}: must "
                        f"be a finite number")
            if i > 0 and row.side == self.footsteps[i - 1].side:
                raise InputError(
                    f"walk.footsteps[{i}].side = {row.side!r}: sides must alternate "
                    f"(walk.footsteps[{i - 1}].side is also {row.side!r})")
        last_yaw = {"left": 0.0, "right": 0.0}  # the feet start facing +x
        for i, row in enumerate(self.footsteps):
            if abs(row.yaw - last_yaw[row.side]) > MAX_FOOT_YAW_CHANGE:
                raise InputError(
                    f"walk.footsteps[{i}].yaw = {row.yaw!r}: the {row.side} foot would "
                    f"turn by {row.yaw - last_yaw[row.side]:.4g} rad in one step; at "
                    f"most {MAX_FOOT_YAW_CHANGE:.4g} rad from its previous yaw "
                    f"{last_yaw[row.side]:.4g}")
            last_yaw[row.side] = row.yaw
        for i, command in enumerate(self.commands):
            for name in ("time", "forward", "lateral", "yaw_rate"):
                if not math.isfinite(getattr(command, name)):
                    raise InputError(
                        f"walk.commands[{i}].{name} = {getattr(command, name)!r}: must "
                        f"be a finite number")
            if command.time < 0:
                raise InputError(f"walk.commands[{i}].time = {command.time!r}: must be "
                                 f">= 0 s")
            if i and command.time <= self.commands[i - 1].time:
                raise InputError(
                    f"walk.commands[{i}].time = {command.time!r}: must be after "
                    f"walk.commands[{i - 1}].time = {self.commands[i - 1].time!r} s "
                    f"(times in increasing order)")


@dataclass
class RobotConfig:
    """The robot and its joint servos."""

    # A bundled robot's name (`drake-walk robots` lists them) or a robot description
    # file (.yaml, see drake_walk.robots.RobotDescription).
    description: str = DEFAULT_ROBOT
    # The joint servos' gains; unset (null): the robot description's.
    servos: typing.Optional[ServoGains] = None
    # Add the static torque for gravity and the planned ground reaction to the servos
    # (see drake_walk.feedforward); without it the load shared in double support is set
    # by the servos' sag.
    servo_feedforward: bool = True
    # Command each sole below its planned height by the depth the compliant ground lets
    # it sink under its planned share of the weight (measured on the plant before the
    # run, drake_walk.plant.measure_sole_sink): the swing foot lands when planned and
    # double support shares the load as planned.
    sole_sink_compensation: bool = False
    # Read the robot's IMU (the body orientation against gravity) for the stance sole's
    # tilt on the compliant ground: the CoM estimate and the swing foot's target allow
    # for it (drake_walk.kinematics.sole_tilt), so the swing foot lands when planned.
    sole_tilt_compensation: bool = False
    # What the stance sole's measured tilt is taken against when the swing target
    # allows for it (with sole_tilt_compensation): "anchor", the planned flat sole (the
    # whole tilt is the compliant contact's roll; the swing foot lands flat in world);
    # "liftoff", the sole's tilt at the start of its single support, taken as the
    # ground's own tilt (an unknown slope: the swing foot lands on the slope, and only
    # the roll the loaded sole takes on during the step is allowed for).
    sole_tilt_reference: str = "anchor"
    # Anchor the CoM estimate at the stance sole tilted as the IMU measures it (gravity
    # in the body frame through the joint encoders; drake_walk.systems.ComEstimator),
    # not flat at its planned pose: a robot standing on a slope leans with it, and an
    # estimate anchored flat misses the CoM by the slope times the CoM height (2.4 cm
    # at 2 degrees), which the controller turns into a downhill CoM offset until the
    # ZMP reaches the sole's edge. sole_tilt_compensation implies it.
    com_estimate_sole_tilt: bool = True
    # The time constant [s] of the low-pass filter on that tilt (ComEstimator): a
    # slope is constant, while a narrow sole's roll on the compliant ground changes
    # sign every step and, fed back unfiltered, grows (G1 falls on flat ground). With
    # sole_tilt_compensation and sole_tilt_reference "anchor" the estimate keeps the
    # unfiltered tilt, as that compensation was measured with (README).
    com_estimate_tilt_time_constant: float = 5.0
    # Below this filtered tilt [degrees] the estimate leaves the tilt out, and from
    # twice it takes it in full (ComEstimator's min_tilt): on flat ground a loaded
    # sole's filtered tilt stays within 0.01-0.12 degrees on the bundled robots (the
    # compliant contact's), and flat walks stay as they were without the IMU. Not
    # used where the tilt is unfiltered (above).
    com_estimate_min_tilt_degrees: float = 0.25
    # Take the measured ZMP on the horizontal plane through the soles' contact (the
    # normal-force-weighted height of the contact points) rather than on z = 0
    # (drake_walk.systems.ZmpEstimator): on a slope the soles are above or below z = 0,
    # and the ZMP on z = 0 is off by that height times F_xy / F_z.
    zmp_on_contact_surface: bool = True
    # Anchor each new stance sole where it landed, measured from the previous stance
    # sole through the joint encoders (x, y, yaw; drake_walk.systems.KinematicResolver),
    # not where it was commanded: on uneven ground each landing misses its footprint a
    # little and, anchored at the commanded pose, the misses add up step after step
    # unseen by the CoM estimate.
    anchor_landed_sole: bool = False

    def validate(self) -> None:
        if self.sole_tilt_reference not in SOLE_TILT_REFERENCES:
            raise InputError(
                f"robot.sole_tilt_reference = {self.sole_tilt_reference!r}: must be one "
                f"of {', '.join(SOLE_TILT_REFERENCES)}")
        value = self.com_estimate_tilt_time_constant
        if not (math.isfinite(value) and 0.0 <= value <= 100.0):
            raise InputError(f"robot.com_estimate_tilt_time_constant = {value!r}: must "
                             f"be in [0, 100] s (0: unfiltered)")
        value = self.com_estimate_min_tilt_degrees
        if not (math.isfinite(value) and 0.0 <= value <= 10.0):
            raise InputError(f"robot.com_estimate_min_tilt_degrees = {value!r}: must "
                             f"be in [0, 10] degrees")

    @property
    def estimates_sole_tilt(self) -> bool:
        """Whether the CoM estimate reads the stance sole's tilt from the IMU."""
        return self.com_estimate_sole_tilt or self.sole_tilt_compensation

    @property
    def _estimate_tilt_unfiltered(self) -> bool:
        """The tilt compensation as it was measured on flat ground: the estimate with
        the unfiltered tilt."""
        return self.sole_tilt_compensation and self.sole_tilt_reference == "anchor"

    @property
    def com_estimate_min_tilt(self) -> float:
        """The ComEstimator's min_tilt [rad]: 0 (none) with sole_tilt_compensation on
        the "anchor" reference."""
        return (0.0 if self._estimate_tilt_unfiltered
                else math.radians(self.com_estimate_min_tilt_degrees))

    @property
    def com_estimate_tilt_filter_time_constant(self) -> float:
        """The ComEstimator's tilt_time_constant [s]: 0 (unfiltered) with
        sole_tilt_compensation on the "anchor" reference."""
        return (0.0 if self._estimate_tilt_unfiltered
                else self.com_estimate_tilt_time_constant)


def _default_plant_config() -> MultibodyPlantConfig:
    return MultibodyPlantConfig(
        time_step=1e-3,
        discrete_contact_approximation="sap",
        contact_model="point",
    )


def _default_simulator_config() -> SimulatorConfig:
    return SimulatorConfig(publish_every_time_step=False)


@dataclass
class Scenario:
    """A whole run: gait, footsteps, gains, robot, control period, plant, simulator."""

    gait: GaitParameters = field(default_factory=GaitParameters)
    controller: ControllerConfig = field(default_factory=ControllerConfig)
    walk: WalkConfig = field(default_factory=WalkConfig)
    planner: PlannerConfig = field(default_factory=PlannerConfig)
    robot: RobotConfig = field(default_factory=RobotConfig)
    resolver: ResolverGains = field(default_factory=ResolverGains)
    dance: DanceConfig = field(default_factory=DanceConfig)
    control_period: float = 0.005  # resolver and controller update period [s]
    log_period: float = 0.01  # logger sampling period [s]
    plant: MultibodyPlantConfig = field(default_factory=_default_plant_config)
    simulator: SimulatorConfig = field(default_factory=_default_simulator_config)
    # Perturbations of the simulated world (drake_walk.config.perturbations); none by default.
    model_error: ModelErrorConfig = field(default_factory=ModelErrorConfig)
    sensors: SensorConfig = field(default_factory=SensorConfig)
    ground: GroundConfig = field(default_factory=GroundConfig)

    def robot_description(self) -> RobotDescription:
        """The description of the scenario's robot (robot.description), loaded."""
        try:
            return load_robot_description(self.robot.description)
        except InputError as e:
            raise InputError(f"robot.description = {self.robot.description!r}: {e}"
                             ) from None

    def validate(self) -> None:
        """Raises InputError naming the first field out of its valid range."""
        self.gait.validate()
        self.controller.validate(self.gait.com_height)
        self.walk.validate()
        self.planner.validate()
        robot = self.robot_description()
        self.robot.validate()
        if self.robot.servos is not None:
            self.robot.servos.validate("robot.servos", legs_must_hold=False)
        self.resolver.validate()
        self.dance.validate()
        self.model_error.validate()
        self.sensors.validate()
        self.ground.validate()
        for i, wave in enumerate(self.dance.waves or []):
            if wave.joint not in robot.arm_joint_labels:
                raise InputError(
                    f"dance.waves[{i}].joint = {wave.joint!r}: must be one of the arm "
                    f"joint labels of robot '{robot.name}': "
                    f"{', '.join(robot.arm_joint_labels) or '(none)'}")
        if self.walk.arm_motion is not None:
            check_arm_motion_for_robot(self.walk.arm_motion, robot,
                                       steered=bool(self.walk.commands))
        for name in ("control_period", "log_period"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise InputError(f"{name} = {value!r}: must be > 0 s")
        if not self.plant.time_step > 0:
            raise InputError(
                f"plant.time_step = {self.plant.time_step!r}: must be > 0 s (the joint "
                f"servos need a discrete plant)")
        if self.control_period < self.plant.time_step:
            raise InputError(
                f"control_period = {self.control_period!r}: must be >= plant.time_step "
                f"= {self.plant.time_step!r} s")
        if self.log_period > MAX_LOG_PERIOD:
            raise InputError(
                f"log_period = {self.log_period!r}: must be in (0, {MAX_LOG_PERIOD}] s "
                f"(the metrics need several samples per step)")
        self.check_plan_compensation(steered=bool(self.walk.commands))
        check_plant_config(self.plant)
        check_simulator_config(self.simulator)
        loops = [(f"resolver.{f.name}", getattr(self.resolver, f.name))
                 for f in dataclasses.fields(self.resolver)]
        loops += [(f"controller.k_c[{i}]", k) for i, k in enumerate(self.controller.k_c)]
        loops += [("dance.com_gain", self.dance.com_gain)]
        for name, gain in loops:
            if gain * self.control_period >= MAX_GAIN_TIMES_PERIOD:
                raise InputError(
                    f"{name} = {gain!r} with control_period = {self.control_period!r}: "
                    f"the loop updated every control period diverges (gain x period = "
                    f"{gain * self.control_period:.3g} >= {MAX_GAIN_TIMES_PERIOD:g}); "
                    f"lower the gain below {MAX_GAIN_TIMES_PERIOD / self.control_period:.4g}"
                    f" 1/s or the period below {MAX_GAIN_TIMES_PERIOD / gain:.4g} s")

    def check_plan_compensation(self, steered: bool) -> None:
        """InputError if planner.multibody_compensation is asked of a steered walk
        (walk.commands or a live command source): it is planned online, step by step,
        and the compensation needs the whole plan."""
        if self.planner.multibody_compensation and steered:
            raise InputError(
                "planner.multibody_compensation = True with a steered walk (walk.commands "
                "or steer): it is planned online, step by step, and the compensation needs "
                "the whole plan; set it false (robot.sole_sink_compensation works there)")

    def servo_gains(self) -> ServoGains:
        """The joint servo gains: robot.servos, or the robot description's."""
        if self.robot.servos is not None:
            return self.robot.servos
        return self.robot_description().servos


def default_scenario(robot: str = DEFAULT_ROBOT) -> Scenario:
    """The defaults for a robot (a bundled name or a description file): its gait, its
    servo gains (robot.servos unset), the paper's controller gains and everything else
    at its default."""
    scenario = Scenario(robot=RobotConfig(description=robot))
    scenario.gait = copy.deepcopy(scenario.robot_description().gait)
    return scenario


def load_scenario(filename: str | Path | None = None, robot: str | None = None
                  ) -> Scenario:
    """The scenario in `filename` (YAML) over `default_scenario` of its robot; the
    defaults if None. `robot` (the CLI's --robot) replaces the file's robot."""
    raw = {} if filename is None else read_yaml_mapping(filename, Scenario, "scenario")
    where = f"--robot {robot!r}"
    if robot is None:
        robot_section = raw.get("robot") or {}
        robot = robot_section.get("description", DEFAULT_ROBOT)
        where = f"robot.description = {robot!r}"
    try:
        load_robot_description(robot)
    except InputError as e:
        raise InputError(f"{where}: {e}") from None
    defaults = default_scenario(robot)
    if isinstance((raw.get("robot") or {}).get("servos"), dict):
        # Servo gains named in the file change the robot's own, one by one.
        defaults.robot.servos = copy.deepcopy(defaults.robot_description().servos)
    if filename is None:
        scenario = defaults
    else:
        scenario = load_yaml_file(filename, Scenario, "scenario", defaults=defaults)
        scenario.robot.description = robot
    scenario.validate()
    return scenario
