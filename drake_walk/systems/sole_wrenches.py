"""The SoleWrenches system: each sole's contact wrench about its center of pressure.

What a six-axis sensor at the ankle would report once moved to the sole's center of
pressure: the total contact force and the moment about that point. At the center of
pressure the moment has no horizontal part (on the contact plane); what is left, its
z component, is the sole's free moment: the yaw torque the ground gives to keep the
sole from turning (drake_walk.analysis.arm_metrics reads it from the log).
"""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.multibody.plant import ContactResults
from pydrake.systems.framework import LeafSystem

from drake_walk.systems.zmp_estimator import (
    MIN_NORMAL_FORCE,
    contact_height,
    require_point_contacts,
    zmp_on_plane,
)


def wrench_about_cop(points: np.ndarray, forces: np.ndarray,
                     min_normal_force: float = MIN_NORMAL_FORCE) -> np.ndarray:
    """[torque (3); force (3)] in world of forces (N, 3) at points (N, 3), the torque
    about their center of pressure (on the horizontal plane at the contact height);
    zeros when the normal force is below the minimum (an unloaded sole)."""
    if len(points) == 0:
        return np.zeros(6)
    cop, _ = zmp_on_plane(points, forces, contact_height(points, forces),
                          min_normal_force)
    if not np.all(np.isfinite(cop)):
        return np.zeros(6)
    center = np.array([cop[0], cop[1], contact_height(points, forces)])
    torque = np.cross(points - center, forces).sum(axis=0)
    return np.concatenate([torque, forces.sum(axis=0)])


class SoleWrenches(LeafSystem):
    """Both soles' contact wrenches about their centers of pressure (module docstring).

    .. pydrake_system::

        name: SoleWrenches
        input_ports:
        - contact_results    # the plant's ContactResults (point contact)
        output_ports:
        - sole_wrenches      # [N m, N], (torque; force) of the left sole, then the right
    """

    def __init__(self, plant, sole_body_names):
        super().__init__()
        self._feet = [plant.GetBodyByName(name).index() for name in sole_body_names]
        self._contact_port = self.DeclareAbstractInputPort(
            "contact_results", AbstractValue.Make(ContactResults()))
        self.DeclareVectorOutputPort("sole_wrenches", 12, self._calc)

    def _calc(self, context, output):
        results = self._contact_port.Eval(context)
        require_point_contacts(results)
        points, forces = [[], []], [[], []]
        for i in range(results.num_point_pair_contacts()):
            info = results.point_pair_contact_info(i)
            for k, foot in enumerate(self._feet):
                if foot in (info.bodyA_index(), info.bodyB_index()):
                    force = info.contact_force()
                    points[k].append(info.contact_point())
                    forces[k].append(force if foot == info.bodyB_index() else -force)
                    break
        output.SetFromVector(np.concatenate([
            wrench_about_cop(np.array(p).reshape(-1, 3), np.array(f).reshape(-1, 3))
            for p, f in zip(points, forces)]))
