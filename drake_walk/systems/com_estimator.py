"""The ComEstimator system: the CoM from joint encoders, anchored at the base sole.

The paper's robot knows its joint angles, not its floating-base pose (Sec. V, Fig. 4):
the CoM comes from forward kinematics of the measured joints, with the floating base
placed so the base (support) sole sits where it was planted. With `sole_tilt` the
robot's IMU (the body orientation against gravity) also tells how the base sole is
tilted on compliant ground, and the anchor is tilted with it.
"""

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

    .. pydrake_system::

        name: ComEstimator
        input_ports:
        - plant_state      # the simulated plant's state (q; v); joints are read
        - base_sole_pose   # RigidTransform of the base sole in world
        - base_limb        # 0 the first (left) leg, 1 the second (right) leg
        output_ports:
        - com_measured     # [m], (x, y, z) in world
        - base_sole_tilt   # (with sole_tilt) [rad], rotation vector in world
    """

    def __init__(self, robot, plant_num_positions: int, plant_num_velocities: int,
                 sole_tilt: bool = False):
        """`robot` lives in a kinematic plant of its own with the simulated plant's q
        layout. `sole_tilt`: see the class docstring."""
        super().__init__()
        self._plant = robot.plant
        self._context = self._plant.CreateDefaultContext()
        self._body_center_frame = robot.body_center_frame()
        self._body_center = self._body_center_frame.body()
        self._sole_frames = robot.sole_frames()
        self._state_port = self.DeclareVectorInputPort(
            "plant_state", plant_num_positions + plant_num_velocities)
        self._anchor_port = self.DeclareAbstractInputPort(
            "base_sole_pose", AbstractValue.Make(RigidTransform()))
        self._base_port = self.DeclareVectorInputPort("base_limb", 1)
        self._nq = plant_num_positions
        self._sole_tilt = sole_tilt
        self.DeclareVectorOutputPort("com_measured", 3, self._calc_com)
        if sole_tilt:
            self.DeclareVectorOutputPort("base_sole_tilt", 3, self._calc_tilt)

    def _set_measured(self, context) -> int:
        """Sets the model to the measured q; returns the base limb."""
        self._plant.SetPositions(self._context, self._state_port.Eval(context)[:self._nq])
        return int(round(self._base_port.Eval(context)[0]))

    def _anchor(self, context, base: int, R_WS=None) -> RigidTransform:
        """The base sole's anchor, tilted as measured with sole_tilt (model at the
        measured q; R_WS: the measured base sole's rotation, if the caller has it)."""
        anchor = self._anchor_port.Eval(context)
        if not self._sole_tilt:
            return anchor
        R = anchor.rotation().matrix()
        tilt = tilt_vector(R, self._up_in_sole(base, R_WS))
        return RigidTransform(RotationMatrix(rotation_from_vector(tilt) @ R),
                              anchor.translation())

    def _up_in_sole(self, base: int, R_WS=None):
        """The world's up in the base sole's frame (model at the measured q): the IMU's
        gravity through the encoders' body-to-sole rotation, yaw-free."""
        if R_WS is None:
            R_WS = self._sole_frames[base].CalcPoseInWorld(
                self._context).rotation().matrix()
        return R_WS[2, :]

    def _calc_com(self, context, output):
        plant = self._plant
        base = self._set_measured(context)
        anchor = self._anchor(context, base)
        X_PS = plant.CalcRelativeTransform(
            self._context, self._body_center_frame, self._sole_frames[base])
        plant.SetFreeBodyPose(self._context, self._body_center, anchor @ X_PS.inverse())
        output.SetFromVector(plant.CalcCenterOfMassPositionInWorld(self._context))

    def _calc_tilt(self, context, output):
        base = self._set_measured(context)
        output.SetFromVector(tilt_vector(
            self._anchor_port.Eval(context).rotation().matrix(), self._up_in_sole(base)))
