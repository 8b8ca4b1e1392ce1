"""Scenarios: everything a user would change, as dataclasses loaded from YAML.

The defaults are the paper's Sec. VI values. A scenario file only names what differs from
them; `load_scenario` reads it with `pydrake.common.yaml.yaml_load_typed` after checking
every key against the schema, so an unknown or misspelled field is named in the error.
"""

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Optional

from pydrake.multibody.plant import MultibodyPlantConfig
from pydrake.systems.analysis import SimulatorConfig

from drake_walk.dance.arm_waves import DanceConfig
from drake_walk.errors import InputError
from drake_walk.gait.parameters import GaitParameters
from drake_walk.kinematics.resolver_gains import ResolverGains
from drake_walk.perturbations import GroundConfig, ModelErrorConfig, SensorConfig
from drake_walk.robots import DEFAULT_ROBOT, RobotDescription, load_robot_description
from drake_walk.yaml_schema import load_yaml_file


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

    def validate(self) -> None:
        for name in ("k_p", "k_c"):
            value = getattr(self, name)
            if len(value) != 2 or not all(math.isfinite(k) for k in value):
                raise InputError(
                    f"controller.{name} = {value!r}: must be two finite numbers "
                    f"[x, y] in 1/s")
        tau = self.zmp_filter_time_constant
        if not (math.isfinite(tau) and tau >= 0):
            raise InputError(f"controller.zmp_filter_time_constant = {tau!r}: must be "
                             f">= 0 s")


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

    def validate(self) -> None:
        if self.steps < 0:
            raise InputError(f"walk.steps = {self.steps!r}: must be an integer >= 0")
        if self.first_swing not in ("left", "right"):
            raise InputError(
                f"walk.first_swing = {self.first_swing!r}: must be 'left' or 'right'")
        if not (math.isfinite(self.step_height) and self.step_height > 0):
            raise InputError(
                f"walk.step_height = {self.step_height!r}: must be > 0 m")
        self.push.validate()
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
                    f"walk.footsteps[{i}].side = {row.side!r}: must be 'left' or "
                    f"'right'")
            for name in ("x", "y", "yaw"):
                if not math.isfinite(getattr(row, name)):
                    raise InputError(
                        f"walk.footsteps[{i}].{name} = {getattr(row, name)!r}: must "
                        f"be a finite number")


@dataclass
class ServoConfig:
    """Joint servos: Drake's PD-controlled actuators (effort limits from the model)."""

    leg_kp: float = 20000.0  # [N m / rad]
    leg_kd: float = 300.0  # [N m s / rad]
    arm_kp: float = 300.0  # [N m / rad]
    arm_kd: float = 10.0  # [N m s / rad]

    def validate(self) -> None:
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if not (math.isfinite(value) and value >= 0):
                raise InputError(f"robot.servos.{f.name} = {value!r}: must be >= 0")


@dataclass
class RobotConfig:
    """The robot and its joint servos."""

    # A bundled robot's name (`drake-walk robots` lists them) or a robot description
    # file (.yaml, see drake_walk.robots.RobotDescription).
    description: str = DEFAULT_ROBOT
    servos: ServoConfig = field(default_factory=ServoConfig)
    # Add the static torque for gravity and the planned ground reaction to the servos
    # (see drake_walk.feedforward); without it the load shared in double support is set
    # by the servos' sag.
    servo_feedforward: bool = True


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
    robot: RobotConfig = field(default_factory=RobotConfig)
    resolver: ResolverGains = field(default_factory=ResolverGains)
    dance: DanceConfig = field(default_factory=DanceConfig)
    control_period: float = 0.005  # resolver and controller update period [s]
    log_period: float = 0.01  # logger sampling period [s]
    plant: MultibodyPlantConfig = field(default_factory=_default_plant_config)
    simulator: SimulatorConfig = field(default_factory=_default_simulator_config)
    random_seed: int = 0
    # Perturbations of the simulated world (drake_walk.perturbations); none by default.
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
        self.controller.validate()
        self.walk.validate()
        self.robot.servos.validate()
        robot = self.robot_description()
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


def load_scenario(filename: str | Path | None = None) -> Scenario:
    """The scenario in `filename` (YAML) over the defaults; the defaults if None."""
    if filename is None:
        scenario = Scenario()
    else:
        scenario = load_yaml_file(filename, Scenario, "scenario")
    scenario.validate()
    return scenario
