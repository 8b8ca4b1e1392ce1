"""A faster ComEstimator: the same ports and numbers, one forward kinematics a tick.

`ComEstimator` (the reference) places the model's floating base so that the base sole
sits at its anchor and then asks for the CoM: two forward kinematics (the sole's pose
relative to the body center, then the CoM at the new base pose). The CoM relative to
the sole does not depend on where the floating base is, so one forward kinematics at
the measured q gives it, p_S = X_WS(q)^-1 p_WCoM(q), and the anchored CoM is
X_anchor p_S. Equal to the reference up to round-off (tests/test_fast_blocks.py).
"""

from drake_walk.systems.com_estimator import ComEstimator


class FastComEstimator(ComEstimator):
    """ComEstimator's constructor and ports (see its docstring), with one forward
    kinematics for the estimate."""

    def _calc_com(self, context, output):
        base = self._set_measured(context)
        com = self._plant.CalcCenterOfMassPositionInWorld(self._context)
        X_WS = self._sole_frames[base].CalcPoseInWorld(self._context).GetAsMatrix34()
        com_in_sole = X_WS[:, :3].T @ (com - X_WS[:, 3])
        X_anchor = self._anchor(context, base, X_WS[:, :3]).GetAsMatrix34()
        output.SetFromVector(X_anchor[:, :3] @ com_in_sole + X_anchor[:, 3])
