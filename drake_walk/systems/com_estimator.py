"""The ComEstimator system: the CoM from joint encoders, anchored at the base sole.

The paper's robot knows its joint angles, not its floating-base pose (Sec. V, Fig. 4):
the CoM comes from forward kinematics of the measured joints, with the floating base
placed so the base (support) sole sits where it was planted. With `sole_tilt` the
robot's IMU (the body orientation against gravity) also tells how the base sole is
tilted (a compliant contact's roll, a slope the robot stands on), and the anchor is
tilted with it; low-pass filtered, the tilt the estimate uses follows a slope and
leaves out the step-by-step roll of a narrow sole.
"""

import math

from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.framework import LeafSystem

from drake_walk.kinematics.sole_tilt import rotation_from_vector, tilt_vector


class ComEstimator(LeafSystem):
    """The CoM from measured joint angles, anchored at the base sole (paper Fig. 4).

    Forward kinematics of a kinematic model of the robot with the measured joint
    positions, its floating base placed so the base sole sits at its anchor pose: what
    joint encoders tell, assuming the support foot is flat where it was planted.

    With `sole_tilt`, the measured floating base's orientation stands for an IMU: the
    base sole's measured normal (body orientation composed with the joints) against
    the anchor's gives the sole's tilt (`drake_walk.kinematics.sole_tilt`), the anchor
    is tilted by it for the estimate, and the tilt is an output for the resolver. Only
    the direction of gravity in the body frame is read from the base (what an IMU
    holds without drift): not its position, not its yaw.

    With `tilt_time_constant` T > 0 [s] the estimate uses the measured tilt low-pass
    filtered, theta_f[k+1] = theta_f[k] + a (theta[k] - theta_f[k]),
    a = 1 - exp(-period / T), updated every `period` [s] and started at the first
    measured tilt: a slope (constant) is seen in full after a few T, while the roll of
    a narrow sole on the compliant ground, which changes sign every step, is mostly
    filtered out (fed back unfiltered, G1's 5 cm sole rolls further every step and it
    falls on flat ground). The `base_sole_tilt` output stays the unfiltered tilt.

    With `min_tilt` d > 0 [rad] the estimate's tilt theta_e is scaled by
    w = clip(|theta_e| / d - 1, 0, 1): none below d, in full from 2 d. Below d the
    tilt is what a loaded sole pitches and rolls on average on the compliant ground
    (its filtered tilt stays within 0.01-0.12 degrees on the bundled robots' flat
    walks), which the estimate leaves to the encoders, as without the IMU; a slope of a
    degree or more is seen in full.

    .. pydrake_system::

        name: ComEstimator
        input_ports:
        - plant_state      # the simulated plant's state (q; v); joints are read
        - base_sole_pose   # RigidTransform of the base sole in world
        - base_limb        # 0 the first (left) leg, 1 the second (right) leg
        output_ports:
        - com_measured     # [m], (x, y, z) in world
        - base_sole_tilt   # (with sole_tilt) [rad], rotation vector in world

    State (with sole_tilt and T > 0): theta_f [rad] (3) and a flag, 1 once started.
    """

    def __init__(self, robot, plant_num_positions: int, plant_num_velocities: int,
                 sole_tilt: bool = False, tilt_time_constant: float = 0.0,
                 period: float = 0.005, min_tilt: float = 0.0):
        """`robot` lives in a kinematic plant of its own with the simulated plant's q
        layout. `sole_tilt`, `tilt_time_constant` [s], `period` [s], `min_tilt` [rad]:
        see the class docstring."""
        super().__init__()
        self._plant = robot.plant
        # The model at the measured q as it is (its floating base the plant's): the
        # tilt and the CoM read its kinematics, computed once per measured q. The
        # anchored model is that one moved rigidly, so it needs no context of its own.
        self._measured_context = self._plant.CreateDefaultContext()
        self._measured_key = None  # the bytes of the q it holds
        self._sole_frames = robot.sole_frames()
        self._state_port = self.DeclareVectorInputPort(
            "plant_state", plant_num_positions + plant_num_velocities)
        self._anchor_port = self.DeclareAbstractInputPort(
            "base_sole_pose", AbstractValue.Make(RigidTransform()))
        self._base_port = self.DeclareVectorInputPort("base_limb", 1)
        self._nq = plant_num_positions
        self._sole_tilt = sole_tilt
        self.DeclareVectorOutputPort("com_measured", 3, self._calc_com)
        self._min_tilt = float(min_tilt)
        self._filtered = sole_tilt and tilt_time_constant > 0
        if self._filtered:
            self._filter_gain = 1.0 - math.exp(-period / tilt_time_constant)
            self._tilt_index = self.DeclareDiscreteState(4)
            self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update_tilt)
        if sole_tilt:
            self.DeclareVectorOutputPort("base_sole_tilt", 3, self._calc_tilt)

    def _set_measured(self, context) -> int:
        """Sets the measured model to the measured q (unless it holds it already, bit
        for bit: a tick's CoM and tilt read the same q); returns the base limb."""
        q = self._state_port.Eval(context)[:self._nq]
        key = q.tobytes()
        if key != self._measured_key:
            self._plant.SetPositions(self._measured_context, q)
            self._measured_key = key
        return int(round(float(self._base_port.Eval(context)[0])))

    def _anchor(self, context, base: int, R_WS=None) -> RigidTransform:
        """The base sole's anchor, tilted as measured with sole_tilt (model at the
        measured q; R_WS: the measured base sole's rotation, if the caller has it)."""
        anchor = self._anchor_port.Eval(context)
        if not self._sole_tilt:
            return anchor
        filtered = (context.get_discrete_state(self._tilt_index).value()
                    if self._filtered else None)
        if filtered is not None and filtered[3] > 0.0:
            tilt = filtered[:3]
        else:
            tilt = self._measured_tilt(context, base, R_WS)
        if self._min_tilt > 0.0:
            weight = min(max(math.sqrt(float(tilt @ tilt)) / self._min_tilt - 1.0, 0.0),
                         1.0)
            if weight == 0.0:  # a flat walk's usual case: the anchor as it is
                return anchor
            tilt = tilt * weight
        return RigidTransform(RotationMatrix(rotation_from_vector(tilt)
                                             @ anchor.rotation().matrix()),
                              anchor.translation())

    def _measured_tilt(self, context, base: int, R_WS=None):
        """The base sole's tilt [rad] against its anchor as the IMU and the encoders
        measure it (model at the measured q; R_WS as in _anchor)."""
        return tilt_vector(self._anchor_port.Eval(context).rotation().matrix(),
                           self._up_in_sole(base, R_WS))

    def _up_in_sole(self, base: int, R_WS=None):
        """The world's up in the base sole's frame (model at the measured q): the IMU's
        gravity through the encoders' body-to-sole rotation, yaw-free."""
        if R_WS is None:
            R_WS = self._sole_frames[base].CalcPoseInWorld(
                self._measured_context).rotation().matrix()
        return R_WS[2, :]

    def _calc_com(self, context, output):
        # The anchored model is the measured one moved rigidly so that its base sole S
        # sits on the anchor A: its CoM is c_A = X_WA X_WS^-1 c, from the measured
        # model's sole pose and CoM (the same kinematics, to round-off, as placing the
        # floating base in a second context, for one forward kinematics instead of two).
        base = self._set_measured(context)
        measured = self._measured_context
        X_WS = self._sole_frames[base].CalcPoseInWorld(measured).GetAsMatrix34()
        c = self._plant.CalcCenterOfMassPositionInWorld(measured)
        X_WA = self._anchor(context, base, X_WS[:, :3]).GetAsMatrix34()
        c_S = (c - X_WS[:, 3]).dot(X_WS[:, :3])  # R_WS^T (c - p_WS)
        output.SetFromVector(X_WA[:, :3].dot(c_S) + X_WA[:, 3])

    def _update_tilt(self, context, discrete_state):
        x, y, z = self._measured_tilt(context, self._set_measured(context)).tolist()
        # In Python floats (the same arithmetic as numpy's on 3-vectors, without its
        # per-call cost).
        fx, fy, fz, started = context.get_discrete_state(self._tilt_index).value().tolist()
        if started > 0.0:
            a = self._filter_gain
            x, y, z = fx + a * (x - fx), fy + a * (y - fy), fz + a * (z - fz)
        discrete_state.set_value(self._tilt_index, [x, y, z, 1.0])

    def _calc_tilt(self, context, output):
        output.SetFromVector(self._measured_tilt(context, self._set_measured(context)))
