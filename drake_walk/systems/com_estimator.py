"""The ComEstimator system: the CoM from joint encoders, anchored at the base sole.

The paper's robot knows its joint angles, not its floating-base pose (Sec. V, Fig. 4):
the CoM comes from forward kinematics of the measured joints, with the floating base
placed so the base (support) sole sits where it was planted.
"""

from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem


class ComEstimator(LeafSystem):
    """The CoM from measured joint angles, anchored at the base sole (paper Fig. 4).

    Forward kinematics of a kinematic model of the robot with the measured joint
    positions, its floating base placed so the base sole sits at its anchor pose: what
    joint encoders tell, assuming the support foot is flat where it was planted.

    .. pydrake_system::

        name: ComEstimator
        input_ports:
        - plant_state      # the simulated plant's state (q; v); joints are read
        - base_sole_pose   # RigidTransform of the base sole in world
        - base_limb        # 0 the first (left) leg, 1 the second (right) leg
        output_ports:
        - com_measured     # [m], (x, y, z) in world
    """

    def __init__(self, robot, plant_num_positions: int, plant_num_velocities: int):
        """`robot` lives in a kinematic plant of its own with the simulated plant's q
        layout."""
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
        self.DeclareVectorOutputPort("com_measured", 3, self._calc_com)

    def _calc_com(self, context, output):
        plant = self._plant
        plant.SetPositions(self._context, self._state_port.Eval(context)[:self._nq])
        base = int(round(self._base_port.Eval(context)[0]))
        X_PS = plant.CalcRelativeTransform(
            self._context, self._body_center_frame, self._sole_frames[base])
        plant.SetFreeBodyPose(self._context, self._body_center,
                              self._anchor_port.Eval(context) @ X_PS.inverse())
        output.SetFromVector(plant.CalcCenterOfMassPositionInWorld(self._context))
