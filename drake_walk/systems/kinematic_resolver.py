"""The KinematicResolver system: CoM velocity commands to joint servo commands.

Each control tick resolves the CoM Jacobian with embedded motion (`com_jacobian`,
paper Eq. 14-27) on a kinematic model of the robot held in the system's discrete
state, integrates the resolved joint velocities, and emits joint position and velocity
commands for the plant's joint servos. The model is anchored at the base sole: after
each step its floating base is placed so the base sole sits exactly at its anchor pose,
so the planted foot never drifts; the embedded limbs (the other foot, the arms) track
their references with closed-loop kinematics (task-space error fed back into the
embedded velocities), so integration does not drift either.
"""

import math

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix
from pydrake.systems.framework import BasicVector, LeafSystem
from pydrake.systems.primitives import ConstantVectorSource

from drake_walk.control.foot_force_difference import height_difference_update
from drake_walk.gait.footsteps import SupportPhase
from drake_walk.gait.load_share import load_share_left
from drake_walk.kinematics.com_jacobian import contiguous_index
from drake_walk.kinematics.planted_leg import PlantedLegResolver
from drake_walk.kinematics.resolver_gains import ResolverGains
from drake_walk.kinematics.rotations import rotation_error_fast
from drake_walk.kinematics.sole_tilt import (
    SOLE_TILT_REFERENCES,
    composed_tilt,
    held_tilt,
    relative_tilt,
    target_for_tilted_base,
)
from drake_walk.kinematics.task_feedback import anchor_floating_base, feedback_twist


class KinematicResolver(LeafSystem):
    """Resolves CoM and limb motions to joint commands (paper Sec. IV, Eq. 14-27).

    The base limb is the support leg (`support_phase` 1: left, 2: right); in double
    support (0) the last base is kept. When the base changes, the new base sole is
    anchored where the model has it, so the commands do not jump.

    With `sole_sink` > 0 (the depth [m] a sole sinks into the ground under the whole
    weight, `drake_walk.plant.measure_sole_sink`) each sole is commanded that depth
    times its planned share of the weight (from `zmp_desired`) below its planned
    height: the rigid model then stands as low as the compliant contact lets the real
    robot, so the swing foot lands when planned and double support shares the load as
    planned.

    With `sole_tilt` the other sole's target allows for the base sole's measured tilt
    (`base_sole_tilt`, from ComEstimator's IMU): in single support the swing target is
    rotated back about the anchor by the tilt (`kinematics.sole_tilt`), so the real
    swing foot lands where and when planned although the loaded sole rolls on the
    compliant ground; in double support the tilt held from touchdown shrinks with the
    base sole's planned load (`held_tilt`). `sole_tilt_reference` says what the tilt is
    taken against: "anchor", the planned flat sole (flat ground: the whole tilt is the
    contact's roll, the swing foot lands flat in world); "liftoff", the base sole's
    tilt measured on its first tick of single support, taken as the ground's own tilt
    under it (an unknown slope: the swing target is carried onto the slope, and only
    the roll the loaded sole takes on during the step beyond it is allowed for).

    With `com_height_input` the CoM height follows the plan: the input ports
    `com_desired` and `com_velocity_desired` (the CoM planner's) give c_z^d and its
    rate, and the CoM's vertical velocity is cdot_z^d + k (c_z^d - c_z) (k:
    gains.com_height); without it c_z^d is the constant `com_height` and its rate 0,
    which is what the plan gives on flat ground. The base sole's anchor height is the
    planned sole's (its footprint's surface: a stair, a ramp), less the sink.

    With `anchor_landed_sole` the new base sole is anchored where it landed, not where
    the model has it: at each change of base the measured joints and the body's
    measured orientation (`plant_state`: its floating base's rotation stands for an
    IMU whose yaw is the gyro's integral, which drifts little over a walk; its
    position is not read) give the new base sole's offset from the old one, added to
    the old anchor, and its yaw (its height, roll and pitch stay the model's, the
    planned surface's). A sole that slipped in yaw under the swing leg's moment turns
    the walk unseen without it. The commanded model is moved with it, so the CoM estimate
    anchored there sees where the feet really are, and the next swing goes to its
    planned footprint in world rather than to its planned offset from a sole that
    landed off its own: landing errors no longer add up step after step.

    With `foot_force_gain` > 0 the soles' height difference is fed back from the
    measured normal forces (`foot_normal_forces`) to the planned load share
    (`control.foot_force_difference`, time constant `foot_force_time_constant`).

    .. pydrake_system::

        name: KinematicResolver
        input_ports:
        - com_velocity_command          # [m/s], (x, y); z holds the CoM height
        - com_desired                   # (with com_height_input) [m], z is read
        - com_velocity_desired          # (with com_height_input) [m/s], z is read
        - body_orientation_desired      # [rad], roll, pitch, yaw of the body center
        - left_sole_pose_desired        # RigidTransform, in world
        - left_sole_velocity_desired    # [rad/s, m/s], (omega; v) in world
        - right_sole_pose_desired
        - right_sole_velocity_desired
        - arm_positions_desired         # [rad], arm after arm (robot.arm_q_indices)
        - arm_velocities_desired        # [rad/s], the same joints
        - support_phase                 # 0 double, 1 left, 2 right
        - hand_pose_desired             # (with a hand task) RigidTransform, world
        - hand_velocity_desired         # (with a hand task) (omega; v), world
        - zmp_desired                   # (with a sink, sole_tilt or a force gain) [m]
        - base_sole_tilt                # (with sole_tilt) [rad], rotation vector
        - foot_normal_forces            # (with foot_force_gain) [N], (left, right)
        - plant_state                   # (with anchor_landed_sole) measured (q; v)
        output_ports:
        - q_desired                     # the commanded model's configuration (nq)
        - servo_state_desired           # [rad, rad/s], (q; v) of the actuated joints
        - servo_velocity_desired        # [rad/s], v of the actuated joints (held)
        - com_commanded                 # [m], CoM of the commanded model, world
        - base_sole_pose                # RigidTransform, anchor of the base sole
        - base_limb                     # 0 the left (first) leg, 1 the right
        - damping                       # largest damped-least-squares lambda used
    """

    def __init__(self, robot, initial_q: np.ndarray, control_period: float,
                 com_height: float, initial_base: int = 1,
                 gains: ResolverGains | None = None, actuated_v_indices=None,
                 hand_task_arm: int | None = None, sole_sink: float = 0.0,
                 sole_tilt: bool = False, foot_force_gain: float = 0.0,
                 foot_force_time_constant: float = 0.1,
                 sole_tilt_reference: str = "anchor", com_height_input: bool = False,
                 embed_arm_motion: bool = True, anchor_landed_sole: bool = False,
                 plant_state_size: int | None = None):
        """`robot` (drake_walk.robots.Robot) must live in a plant of its own (a
        kinematic model); its q and v layout is the simulated robot's.
        `actuated_v_indices` lists the velocity index of each actuated joint in
        actuator order (default: the limbs' joints). `hand_task_arm` (an index into
        robot.arms): that arm's hand follows the input ports `hand_pose_desired`
        (RigidTransform, world) and `hand_velocity_desired` ((omega; v), world) as an
        end-point motion, and its arm_positions/velocities_desired become the
        null-space pull of a redundant arm (the foot gains feed the hand's error
        back). `sole_sink` [m], `sole_tilt`, `foot_force_gain` [m/(N s)] and
        `foot_force_time_constant` [s], `sole_tilt_reference`, `com_height_input`: class
        docstring. `embed_arm_motion` False leaves the arms' joint motions out of the
        CoM equation (their share of cdot, Eq. 26): the legs do not compensate them.
        `anchor_landed_sole` (class docstring) needs `plant_state_size`, the size of
        the measured plant state (nq + nv)."""
        super().__init__()
        if sole_tilt_reference not in SOLE_TILT_REFERENCES:
            raise ValueError(f"sole_tilt_reference = {sole_tilt_reference!r}: one of "
                             f"{SOLE_TILT_REFERENCES}")
        self._tilt_from_liftoff = sole_tilt_reference == "liftoff"
        self._sole_sink = float(sole_sink)
        self._sole_tilt = bool(sole_tilt)
        self._force_gain = float(foot_force_gain)
        self._force_time_constant = float(foot_force_time_constant)
        # The planned load share: the sink, the force feedback and the held tilt use it.
        self._shares_load = self._sole_sink > 0 or self._force_gain > 0 or self._sole_tilt
        self._plant = robot.plant
        self._context = self._plant.CreateDefaultContext()
        self._dt = control_period
        self._com_height = com_height
        self._gains = gains if gains is not None else ResolverGains()
        self._body_center = robot.body_center()
        if actuated_v_indices is None:
            actuated_v_indices = np.concatenate(
                [limb.v_indices for limb in robot.limbs.values()])
        self._actuated_v = np.asarray(actuated_v_indices, dtype=int)
        # Joints are 1-DOF revolute: position index = velocity index + 1 (quaternion).
        self._actuated_q = self._actuated_v + 1
        for limb in robot.limbs.values():
            assert np.array_equal(limb.q_indices, limb.v_indices + 1)
        self._leg_names = tuple(leg.name for leg in robot.legs)
        # The per-tick fast path of body_kinematics + resolve (planted base leg, the
        # other leg's sole velocity, the arms in joint space), and its index views.
        self._kinematics = PlantedLegResolver(robot, hand_task_arm,
                                              embed_arm_motion=embed_arm_motion)
        self._hand_task = hand_task_arm is not None
        self._sole_frames = robot.sole_frames()
        self._body_frame = robot.body_center_frame()
        arm_q = robot.arm_q_indices()
        self._arm_q = contiguous_index(arm_q)
        limb_v = np.concatenate([limb.v_indices for limb in robot.limbs.values()])
        self._limb_v = contiguous_index(limb_v)
        self._limb_q = contiguous_index(limb_v + 1)  # q index = v index + 1, above
        self._swing_velocity = np.zeros(6)
        self._anchor_cache = (None, None)  # (anchor state as a list, its RigidTransform)

        nv = self._plant.num_velocities()
        self._plant.SetPositions(self._context, initial_q)
        anchor = self._sole_frames[initial_base].CalcPoseInWorld(self._context)
        self._q_index = self.DeclareDiscreteState(np.asarray(initial_q, dtype=float))
        self._v_index = self.DeclareDiscreteState(nv)
        # The actuated joints' share of v, held apart so that Drake's C++ serves the
        # servo_velocity_desired port (read at every plant step) without calling Python.
        self._servo_v_index = self.DeclareDiscreteState(len(self._actuated_v))
        self._base_index = self.DeclareDiscreteState([float(initial_base)])
        self._anchor_index = self.DeclareDiscreteState(_pose_to_vector(anchor))
        self._damping_index = self.DeclareDiscreteState(1)
        self._update_time_index = self.DeclareDiscreteState(1)
        if self._force_gain > 0:
            self._height_difference_index = self.DeclareDiscreteState(1)  # [m]
        if self._sole_tilt:
            # (tilt at touchdown [rad] (3), the base's planned share then; 0: not yet)
            self._held_tilt_index = self.DeclareDiscreteState(4)
            # (the ground's tilt under the base sole [rad] (3), 1 once sampled in this
            # single support)
            self._ground_tilt_index = self.DeclareDiscreteState(4)
        self.DeclarePeriodicDiscreteUpdateEvent(control_period, 0.0, self._update)

        self._com_port = self.DeclareVectorInputPort("com_velocity_command", 2)
        self._com_height_input = bool(com_height_input)
        if self._com_height_input:
            self._com_desired_port = self.DeclareVectorInputPort("com_desired", 3)
            self._com_velocity_desired_port = self.DeclareVectorInputPort(
                "com_velocity_desired", 3)
        self._rpy_port = self.DeclareVectorInputPort("body_orientation_desired", 3)
        self._sole_pose_ports, self._sole_velocity_ports = [], []
        for side in ("left", "right"):
            self._sole_pose_ports.append(self.DeclareAbstractInputPort(
                f"{side}_sole_pose_desired", AbstractValue.Make(RigidTransform())))
            self._sole_velocity_ports.append(
                self.DeclareVectorInputPort(f"{side}_sole_velocity_desired", 6))
        self._arm_q_port = self.DeclareVectorInputPort("arm_positions_desired",
                                                       len(arm_q))
        self._arm_v_port = self.DeclareVectorInputPort("arm_velocities_desired",
                                                       len(arm_q))
        self._support_port = self.DeclareVectorInputPort("support_phase", 1)
        if self._shares_load:
            self._zmp_port = self.DeclareVectorInputPort("zmp_desired", 2)
        if self._sole_tilt:
            self._tilt_port = self.DeclareVectorInputPort("base_sole_tilt", 3)
        if self._force_gain > 0:
            self._forces_port = self.DeclareVectorInputPort("foot_normal_forces", 2)
        self._anchor_landed = bool(anchor_landed_sole)
        if self._anchor_landed:
            if plant_state_size is None:
                raise ValueError("anchor_landed_sole needs plant_state_size")
            self._measured_state_port = self.DeclareVectorInputPort(
                "plant_state", plant_state_size)
            self._measured_context = self._plant.CreateDefaultContext()
        if self._hand_task:
            self._hand_pose_port = self.DeclareAbstractInputPort(
                "hand_pose_desired", AbstractValue.Make(RigidTransform()))
            self._hand_velocity_port = self.DeclareVectorInputPort(
                "hand_velocity_desired", 6)
            self._hand_velocity = np.zeros(6)

        state_only = {self.xd_ticket()}
        # Outputs that are a discrete state group as it is are state output ports: the
        # C++ framework serves them, no Python call each time they are read.
        self.DeclareStateOutputPort("q_desired", self._q_index)
        self.DeclareStateOutputPort("servo_velocity_desired", self._servo_v_index)
        self.DeclareVectorOutputPort(
            "servo_state_desired", 2 * len(self._actuated_v), self._calc_servo_state,
            prerequisites_of_calc={self.xd_ticket(), self.time_ticket()})
        self.DeclareVectorOutputPort(
            "com_commanded", 3, self._calc_com, prerequisites_of_calc=state_only)
        self.DeclareAbstractOutputPort(
            "base_sole_pose", lambda: AbstractValue.Make(RigidTransform()),
            lambda context, out: out.set_value(self._anchor_pose(  # rebuilt on change
                context.get_discrete_state(self._anchor_index).value())),
            prerequisites_of_calc=state_only)
        self.DeclareStateOutputPort("base_limb", self._base_index)
        self.DeclareStateOutputPort("damping", self._damping_index)

    def _calc_servo_state(self, context, output: BasicVector):
        # Between ticks the joint commands move on at the resolved velocity (a first-
        # order hold), so the servos see a continuous position command: a held one
        # would step every tick and kick the feet with a torque impulse each time.
        # The state already holds the configuration of the next tick (the update
        # integrates q + dt v), so the command at t is that, less what remains of dt.
        q = context.get_discrete_state(self._q_index).value()
        v = context.get_discrete_state(self._v_index).value()
        elapsed = context.get_time() - context.get_discrete_state(
            self._update_time_index).value()[0]
        remaining = min(max(self._dt - elapsed, 0.0), self._dt)
        q_joints = q[self._actuated_q] - remaining * v[self._actuated_v]
        output.SetFromVector(np.concatenate([q_joints, v[self._actuated_v]]))

    def _calc_com(self, context, output: BasicVector):
        self._plant.SetPositions(
            self._context, context.get_discrete_state(self._q_index).value())
        output.SetFromVector(self._plant.CalcCenterOfMassPositionInWorld(self._context))

    def _update(self, context, discrete_state):
        plant, gains, kin = self._plant, self._gains, self._kinematics
        state = context.get_discrete_state()  # one pybind11 call for every group read
        q = state.value(self._q_index).copy()
        base = int(state.value(self._base_index)[0])
        plant.SetPositions(self._context, q)
        kin.update(self._context)  # the kinematics snapshot (Eq. 14-27) at q

        support = int(round(float(self._support_port.Eval(context)[0])))
        wanted_base = {SupportPhase.LEFT: 0, SupportPhase.RIGHT: 1}.get(support, base)
        base_changed = wanted_base != base
        if base_changed:
            # The new base sole is anchored where the model has it (the snapshot's
            # pose), or where it landed.
            old_base, base = base, wanted_base
            if self._anchor_landed:
                old_anchor = self._anchor_pose(state.value(self._anchor_index))
                anchor_vector = self._landed_anchor(context, old_base, base,
                                                    old_anchor, kin.sole_pose[base])
            else:
                anchor_vector = _pose_to_vector(kin.sole_pose[base])
        else:
            anchor_vector = state.value(self._anchor_index)
        sinks, share_left = (0.0, 0.0), 0.5
        if self._shares_load:
            share_left = self._share_left(context, support)
            sinks = self._sinks(context, share_left, discrete_state)
            anchor_vector = anchor_vector.copy()
            # The anchor's height: the planned sole's, on its footprint's surface (z = 0
            # on flat ground), less its sink.
            planned_z = self._sole_pose_ports[base].Eval(context).translation()[2]
            anchor_vector[11] = planned_z - sinks[base]
        anchor = self._anchor_pose(anchor_vector)

        u = self._com_port.Eval(context)
        if self._com_height_input:
            com_z = self._com_desired_port.Eval(context)[2]
            com_z_rate = self._com_velocity_desired_port.Eval(context)[2]
            com_velocity = np.array(
                [u[0], u[1], com_z_rate + gains.com_height * (com_z - kin.com[2])])
        else:
            com_velocity = np.array(
                [u[0], u[1], gains.com_height * (self._com_height - kin.com[2])])
        rpy = self._rpy_port.Eval(context)
        roll, pitch, yaw = rpy.tolist()
        if roll == 0.0 and pitch == 0.0:  # upright, as the walk's plans keep the body
            R_body = RotationMatrix.MakeZRotation(yaw).matrix()
        else:
            R_body = RollPitchYaw(rpy).ToRotationMatrix().matrix()
        body_angular_velocity = gains.body_orientation * rotation_error_fast(
            R_body, kin.body_rotation)

        # The other sole's embedded motion, with its pose error fed back: [v; omega].
        other = 1 - base
        X_desired = self._sole_pose_ports[other].Eval(context).GetAsMatrix34()
        if sinks[other] != 0.0:
            X_desired = X_desired.copy()
            X_desired[2, 3] -= sinks[other]
        if self._sole_tilt:
            tilt, ground_tilt = self._base_tilt(context, support, base, share_left,
                                                base_changed, discrete_state)
            X_desired = target_for_tilted_base(X_desired, tilt, anchor.translation(),
                                               ground_tilt)
        V_desired = self._sole_velocity_ports[other].Eval(context)  # (omega; v)
        swing_velocity = feedback_twist(
            self._swing_velocity, V_desired[3:], V_desired[:3], X_desired[:, 3],
            X_desired[:, :3], kin.sole_position(other), kin.sole_rotation(other),
            gains.foot_position, gains.foot_orientation)
        # The arms' joint-space motions, with their joint errors fed back.
        arm_qdot = self._arm_v_port.Eval(context) + gains.arm_joints * (
            self._arm_q_port.Eval(context) - q[self._arm_q])

        hand_velocity = None
        if self._hand_task:  # the hand's pose error fed back, as the swing sole's
            X_hand = self._hand_pose_port.Eval(context).GetAsMatrix34()
            V_hand = self._hand_velocity_port.Eval(context)  # (omega; v)
            hand_velocity = feedback_twist(
                self._hand_velocity, V_hand[3:], V_hand[:3], X_hand[:, 3], X_hand[:, :3],
                kin.hand_pose.translation(), kin.hand_pose.rotation().matrix(),
                gains.foot_position, gains.foot_orientation)
        v = kin.resolve(self._leg_names[base], com_velocity, body_angular_velocity,
                        swing_velocity, arm_qdot, hand_velocity=hand_velocity)
        q[self._limb_q] += self._dt * v[self._limb_v]  # the limb joints, forward Euler
        q = anchor_floating_base(self._plant, self._context, q, self._sole_frames[base],
                                 self._body_frame, self._body_center, anchor)

        # One call per group written (set_value); Drake hands the update the current
        # state, so the base and its anchor are written only when they change (the
        # anchor's height follows the load share with a sole sink).
        write = discrete_state.set_value
        write(self._q_index, q)
        write(self._v_index, v)
        write(self._servo_v_index, v[self._actuated_v])
        if base_changed:
            write(self._base_index, [float(base)])
        if base_changed or self._shares_load:
            write(self._anchor_index, anchor_vector)
        write(self._damping_index, [max(kin.damping.values())])
        write(self._update_time_index, [context.get_time()])

    def _share_left(self, context, support: int) -> float:
        """The left sole's planned share of the weight, from the desired ZMP."""
        left, right = (port.Eval(context).translation()[:2]
                       for port in self._sole_pose_ports)
        return load_share_left(self._zmp_port.Eval(context), left, right, support)

    def _sinks(self, context, share_left: float, discrete_state) -> tuple[float, float]:
        """How far [m] below its planned height each sole is commanded: sole_sink times
        its planned share of the weight, less (left) or plus (right) half the height
        difference of the force feedback, which this tick updates."""
        sink_left = self._sole_sink * share_left
        sink_right = self._sole_sink * (1.0 - share_left)
        if self._force_gain > 0:
            z = context.get_discrete_state(self._height_difference_index).value()[0]
            force_left, force_right = self._forces_port.Eval(context).tolist()
            z = height_difference_update(
                z, share_left, force_left, force_right, self._force_gain,
                self._force_time_constant, self._dt)
            discrete_state.set_value(self._height_difference_index, [z])
            sink_left -= 0.5 * z
            sink_right += 0.5 * z
        return sink_left, sink_right

    def _base_tilt(self, context, support: int, base: int, share_left: float,
                   base_changed: bool, discrete_state):
        """(the base sole's tilt [rad] the other sole's target allows for, the
        ground's tilt under it or None): the tilt is measured in single support; in
        double support it is held from touchdown, its part beyond the ground's
        shrinking with the base sole's planned share (`held_tilt`). The ground's tilt
        (with sole_tilt_reference "liftoff") is the measured tilt on the first tick of
        single support on which the estimator already measures the new base sole (the
        tick after the base changed)."""
        ground = None
        if self._tilt_from_liftoff:
            ground_state = context.get_discrete_state(self._ground_tilt_index).value()
            ground = ground_state[:3]
        if support != SupportPhase.DOUBLE:
            tilt = self._tilt_port.Eval(context)
            discrete_state.set_value(self._held_tilt_index, [*tilt, 0.0])
            if ground is not None and ground_state[3] == 0.0 and not base_changed:
                ground = tilt.copy()
                discrete_state.set_value(self._ground_tilt_index, [*ground, 1.0])
            return tilt, ground
        held = context.get_discrete_state(self._held_tilt_index).value()
        base_share = share_left if base == 0 else 1.0 - share_left
        if held[3] == 0.0:  # the first tick of this double support
            held = np.r_[held[:3], max(base_share, 1e-3)]
            discrete_state.set_value(self._held_tilt_index, held)
            if ground is not None:  # sampled again in the next single support
                discrete_state.set_value(self._ground_tilt_index, [*ground, 0.0])
        if ground is None:
            return held_tilt(held[:3], base_share, held[3]), None
        beyond = held_tilt(relative_tilt(held[:3], ground), base_share, held[3])
        return composed_tilt(beyond, ground), ground

    def _landed_anchor(self, context, old_base: int, base: int,
                       old_anchor: RigidTransform, model_pose: RigidTransform):
        """The new base sole's anchor (as a state vector) where the robot's sensors
        put it: its offset from the old base sole through the joints and the body's
        measured orientation, added to the old anchor, and its measured yaw; its
        height, roll and pitch stay the model's."""
        nq = self._plant.num_positions()
        measured = self._measured_context
        self._plant.SetPositions(measured, self._measured_state_port.Eval(context)[:nq])
        X_old = self._sole_frames[old_base].CalcPoseInWorld(measured)
        X_new = self._sole_frames[base].CalcPoseInWorld(measured)
        offset = X_new.translation() - X_old.translation()
        R_model = model_pose.rotation().matrix()
        R_landed = X_new.rotation().matrix()
        yaw_change = (math.atan2(R_landed[1, 0], R_landed[0, 0])
                      - math.atan2(R_model[1, 0], R_model[0, 0]))
        rotation = RotationMatrix.MakeZRotation(yaw_change) @ model_pose.rotation()
        position = old_anchor.translation() + offset
        position[2] = model_pose.translation()[2]
        return _pose_to_vector(RigidTransform(rotation, position))

    def _anchor_pose(self, anchor_vector: np.ndarray) -> RigidTransform:
        """The anchor state as a RigidTransform, rebuilt only when it changes."""
        key = anchor_vector.tolist()
        if key != self._anchor_cache[0]:
            self._anchor_cache = (key, _vector_to_pose(anchor_vector))
        return self._anchor_cache[1]


def _pose_to_vector(pose: RigidTransform) -> np.ndarray:
    return np.concatenate([pose.rotation().matrix().ravel(), pose.translation()])


def _vector_to_pose(vector: np.ndarray) -> RigidTransform:
    return RigidTransform(RotationMatrix(vector[:9].reshape(3, 3)), vector[9:])


def connect_planned_limb_motions(builder, resolver, foot_planner, support_phase_port,
                                 arm_positions: np.ndarray, arm_source=None) -> None:
    """Feeds the resolver the planned embedded motions of a walk: both soles' poses and
    velocities and the body orientation (from `foot_planner`), the support phase, and
    the arms held at `arm_positions` [rad] (sources named for their ports), or moved
    by `arm_source` (a system with the ports arm_positions/velocities_desired)."""
    for port in ("left_sole_pose_desired", "left_sole_velocity_desired",
                 "right_sole_pose_desired", "right_sole_velocity_desired",
                 "body_orientation_desired"):
        builder.Connect(foot_planner.GetOutputPort(port), resolver.GetInputPort(port))
    builder.Connect(support_phase_port, resolver.GetInputPort("support_phase"))
    if arm_source is not None:
        for port in ("arm_positions_desired", "arm_velocities_desired"):
            builder.Connect(arm_source.GetOutputPort(port), resolver.GetInputPort(port))
        return
    for name, value in (("arm_positions_desired", arm_positions),
                        ("arm_velocities_desired", np.zeros(len(arm_positions)))):
        source = builder.AddNamedSystem(name, ConstantVectorSource(value))
        builder.Connect(source.get_output_port(), resolver.GetInputPort(name))
