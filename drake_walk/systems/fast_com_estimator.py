"""A faster ComEstimator: the same ports and numbers, one forward kinematics a tick.

`ComEstimator` (the reference) places the model's floating base so that the base sole
sits at its anchor and then asks for the CoM: two forward kinematics (the sole's pose
relative to the body center, then the CoM at the new base pose). The CoM relative to
the sole does not depend on where the floating base is, so one forward kinematics at
the measured q gives it, p_S = X_WS(q)^-1 p_WCoM(q), and the anchored CoM is
X_anchor p_S. Equal to the reference up to round-off (tests/test_fast_blocks.py).
"""

from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem


class FastComEstimator(LeafSystem):
    """ComEstimator's ports and output (see there), with one forward kinematics.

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
        super().__init__()
        self._plant = robot.plant
        self._context = self._plant.CreateDefaultContext()
        self._sole_frames = robot.sole_frames()
        self._state_port = self.DeclareVectorInputPort(
            "plant_state", plant_num_positions + plant_num_velocities)
        self._anchor_port = self.DeclareAbstractInputPort(
            "base_sole_pose", AbstractValue.Make(RigidTransform()))
        self._base_port = self.DeclareVectorInputPort("base_limb", 1)
        self._nq = plant_num_positions
        self.DeclareVectorOutputPort("com_measured", 3, self._calc_com)

    def _calc_com(self, context, output):
        plant, model = self._plant, self._context
        plant.SetPositions(model, self._state_port.Eval(context)[:self._nq])
        com = plant.CalcCenterOfMassPositionInWorld(model)
        base = int(round(self._base_port.Eval(context)[0]))
        X_WS = self._sole_frames[base].CalcPoseInWorld(model).GetAsMatrix34()
        com_in_sole = X_WS[:, :3].T @ (com - X_WS[:, 3])
        X_anchor = self._anchor_port.Eval(context).GetAsMatrix34()
        output.SetFromVector(X_anchor[:, :3] @ com_in_sole + X_anchor[:, 3])
