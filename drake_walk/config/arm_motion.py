"""The arm motion of a walk (a scenario's walk.arm_motion): waves, hand tasks and arm
swing, embedded in the CoM Jacobian as the swing leg is (paper Eq. 14-27).

- `waves`: per-joint waves with the dance's envelope (drake_walk.dance.arm_waves),
  or `robot_dance`, the robot description's own dance, played while walking.
- `hands`: a hand pose task per arm. In the "body" frame the hand is held at its pose
  relative to the body center (carrying a load), shifted by `offset`; the task is
  resolved in the arm's joint space, where it is exact (the hand's pose relative to the
  body center depends on the arm's joints only). In the "world" frame (one arm) the
  hand keeps its nominal world orientation and rides the planned CoM, shifted by
  `offset`: an end-point motion in world, Eq. (19) with its coupling to the base limb.
- `swing`: each hand moves fore and aft in the body frame by `gain` times the
  opposite foot's lead (the planned soles, along the walk's heading), so the arms'
  angular momentum about the vertical opposes the swing leg's.
- `compensate` false leaves the arms' share of the CoM velocity out of the resolver:
  the arms move as asked, the legs do not make room for them.
"""

import math
import typing
from dataclasses import dataclass, field

from drake_walk.common.errors import InputError
from drake_walk.dance.arm_waves import ArmJointWave

HAND_FRAMES = ("body", "world")
# A hand target further than this from its nominal position is out of any arm's reach
# on the bundled robots (their arms are 0.4-0.6 m long); the reach itself is judged
# on the robot before the run (drake_walk.runs.preflight).
MAX_HAND_OFFSET = 1.0  # [m]
MAX_SWING_GAIN = 2.0  # [m/m], hand lead per metre of the opposite foot's lead


@dataclass
class HandPoseTask:
    """One hand held at a pose: its nominal pose shifted by `offset`, eased in and out
    with the arm motion's envelope."""

    arm: str = ""  # an arm (a limb name of the robot description)
    # "body": held relative to the body center (carrying); "world": its nominal world
    # orientation kept, riding the planned CoM (one hand at most).
    frame: str = "body"
    # [m], x y z in that frame, from the nominal hand position (eased in and out).
    offset: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])

    def validate(self, where: str) -> None:
        if self.frame not in HAND_FRAMES:
            raise InputError(f"{where}.frame = {self.frame!r}: must be one of "
                             f"{', '.join(HAND_FRAMES)}")
        if len(self.offset) != 3 or not all(math.isfinite(x) for x in self.offset):
            raise InputError(f"{where}.offset = {self.offset!r}: must be three finite "
                             f"numbers (x, y, z) in m")
        if math.sqrt(sum(x * x for x in self.offset)) > MAX_HAND_OFFSET:
            raise InputError(f"{where}.offset = {self.offset!r}: must be within "
                             f"{MAX_HAND_OFFSET:g} m of the nominal hand position")
        if not self.arm:
            raise InputError(f"{where}.arm is missing: name the arm whose hand holds "
                             f"the pose")


@dataclass
class ArmSwingConfig:
    """Counter-phase arm swing: each hand leads (along the body's x) by `gain` times
    the opposite foot's lead over the other foot (0: no swing)."""

    # [m/m], the hand's fore-aft lead per metre of the opposite foot's lead.
    gain: float = 0.0
    # Choose the gain from the plan before the run: the one whose arms' yaw moment best
    # cancels the planned free moment of the support sole (drake_walk.planning.
    # arm_swing_gain); `gain` is then replaced by it (metrics.json's scenario shows it).
    match_momentum: bool = False

    @property
    def on(self) -> bool:
        return self.gain > 0 or self.match_momentum

    def validate(self) -> None:
        if not (math.isfinite(self.gain) and 0.0 <= self.gain <= MAX_SWING_GAIN):
            raise InputError(f"walk.arm_motion.swing.gain = {self.gain!r}: must be in "
                             f"[0, {MAX_SWING_GAIN:g}] m/m (0: no swing)")


@dataclass
class ArmMotionConfig:
    """Arm motion while walking (module docstring). Unset (null): the arms are held
    at their nominal posture, as they always were; set with nothing moving: the same
    walk, with the soles' contact wrenches logged (the arms-still reference)."""

    # The envelope of waves and hand offsets: eased in over ramp_time from start_time,
    # out over ramp_time before start_time + duration (null: until the walk's end).
    start_time: float = 1.0  # [s]
    duration: typing.Optional[float] = None  # [s], null: until the walk ends
    ramp_time: float = 1.0  # [s], each ramp
    # Per-joint waves (the dance's kind: joint labels of the robot description).
    waves: list[ArmJointWave] = field(default_factory=list)
    # Play the robot description's own dance (its `dance` waves) while walking.
    robot_dance: bool = False
    # Hand pose tasks, one per arm at most (an arm with one takes no wave).
    hands: list[HandPoseTask] = field(default_factory=list)
    # Counter-phase arm swing (both arms; not with `hands`).
    swing: ArmSwingConfig = field(default_factory=ArmSwingConfig)
    # False: the resolver leaves the arms' CoM motion out (the legs do not compensate).
    compensate: bool = True

    def waves_for(self, robot_dance: list[ArmJointWave]) -> list[ArmJointWave]:
        """The waves to play: the robot's own dance (if asked) and these."""
        return (list(robot_dance) if self.robot_dance else []) + list(self.waves)

    def validate(self) -> None:
        where = "walk.arm_motion"
        if not (math.isfinite(self.start_time) and self.start_time >= 0):
            raise InputError(f"{where}.start_time = {self.start_time!r}: must be >= 0 s")
        if self.duration is not None and not (math.isfinite(self.duration)
                                              and self.duration > 0):
            raise InputError(f"{where}.duration = {self.duration!r}: must be > 0 s "
                             f"(null: until the walk ends)")
        if not (math.isfinite(self.ramp_time) and self.ramp_time > 0):
            raise InputError(f"{where}.ramp_time = {self.ramp_time!r}: must be > 0 s")
        if self.duration is not None and self.ramp_time > self.duration / 2:
            raise InputError(f"{where}.ramp_time = {self.ramp_time!r}: must be at most "
                             f"duration/2 = {self.duration / 2:g} s")
        for i, wave in enumerate(self.waves):
            wave.validate(f"{where}.waves[{i}]")
        for i, hand in enumerate(self.hands):
            hand.validate(f"{where}.hands[{i}]")
            earlier = [h.arm for h in self.hands[:i]]
            if hand.arm in earlier:
                raise InputError(f"{where}.hands[{i}].arm = {hand.arm!r}: already given "
                                 f"a task by {where}.hands[{earlier.index(hand.arm)}]")
        world = [i for i, hand in enumerate(self.hands) if hand.frame == "world"]
        if len(world) > 1:
            raise InputError(f"{where}.hands[{world[1]}].frame = 'world': one hand at "
                             f"most holds a world pose (hands[{world[0]}] does); use "
                             f"'body' for the others")
        if world and not self.compensate:
            raise InputError(f"{where}.compensate = False with {where}.hands[{world[0]}]"
                             f".frame = 'world': a world-frame hand is an end-point "
                             f"motion of the resolver, always embedded; use 'body' or "
                             f"compensate: true")
        self.swing.validate()
        if self.swing.on and self.hands:
            raise InputError(f"{where}.swing.gain = {self.swing.gain!r} with "
                             f"{where}.hands set: a hand either swings or holds a pose; "
                             f"set one of them")

    @property
    def moves(self) -> bool:
        """Whether any arm moves (or only the contact wrenches are logged)."""
        return bool(self.waves or self.robot_dance or self.hands or self.swing.on)

    def envelope_timing(self, walk_duration: float):
        """(start_time, duration, ramp_time) [s] of the envelope for a walk of
        `walk_duration` [s] (an object with those attributes, as arm_motion takes)."""
        duration = (self.duration if self.duration is not None
                    else max(walk_duration - self.start_time, 2 * self.ramp_time))
        return _Timing(self.start_time, duration, self.ramp_time)


@dataclass(frozen=True)
class _Timing:
    start_time: float
    duration: float
    ramp_time: float


def check_arm_motion_for_robot(config: ArmMotionConfig, description,
                               steered: bool = False) -> None:
    """InputError naming the field that the robot of `description` (a
    RobotDescription) cannot do: an arm it does not have, a joint label it does not
    have, any motion on a robot without arms; a matched swing of a `steered` walk."""
    where = "walk.arm_motion"
    arms = [arm.name for arm in description.arms]
    if config.swing.match_momentum and steered:
        raise InputError(f"{where}.swing.match_momentum = True with a steered walk "
                         f"(walk.commands): the gain is matched to a whole plan, and a "
                         f"steered walk is planned step by step; give swing.gain")
    if config.moves and not arms:
        field_name = ("waves" if config.waves else "robot_dance" if config.robot_dance
                      else "hands" if config.hands else "swing")
        raise InputError(f"{where}.{field_name}: robot '{description.name}' has no arms "
                         f"(its description lists none); leave walk.arm_motion out")
    if config.robot_dance and not description.dance:
        raise InputError(f"{where}.robot_dance = True: robot '{description.name}' has "
                         f"no dance of its own (its description's `dance` is empty); "
                         f"give walk.arm_motion.waves instead")
    for i, hand in enumerate(config.hands):
        if hand.arm not in arms:
            raise InputError(f"{where}.hands[{i}].arm = {hand.arm!r}: must be one of the "
                             f"arms of robot '{description.name}': {', '.join(arms)}")
    labels = description.arm_joint_labels
    for i, wave in enumerate(config.waves):
        if wave.joint not in labels:
            raise InputError(f"{where}.waves[{i}].joint = {wave.joint!r}: must be one of "
                             f"the arm joint labels of robot '{description.name}': "
                             f"{', '.join(labels) or '(none)'}")
