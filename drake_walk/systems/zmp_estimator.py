"""The ZmpEstimator system: the measured ZMP from the soles' contact forces.

The paper's robot has ankle force/torque sensors (Sec. V, Fig. 4); in simulation the
soles' contact forces stand in for them.
"""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.multibody.plant import ContactResults
from pydrake.systems.framework import LeafSystem, ValueProducer

# Below this total normal force [N] a foot (or both) counts as unloaded.
MIN_NORMAL_FORCE = 10.0


def zmp_on_ground(points: np.ndarray, forces: np.ndarray,
                  min_normal_force: float = MIN_NORMAL_FORCE,
                  contact_plane: bool = False):
    """The ZMP on the plane z = 0 of forces (N, 3) applied at points (N, 3), in world.

    p_x = -M_y / F_z and p_y = M_x / F_z with M the forces' moment about the origin:
    for contact points on the ground this is the center of pressure. With
    `contact_plane` the plane is z = z_c, the contact points' height weighted by their
    normal forces (M about (0, 0, z_c)): on a stair or a ramp the ZMP at the soles'
    height, where the plan puts it, not its image on z = 0 shifted by z_c F_xy / F_z.
    Returns (zmp (2,), normal force [N]); zmp is NaN when the normal force is below the
    minimum.
    """
    if len(points) == 0:
        return np.full(2, np.nan), 0.0
    total_force = forces.sum(axis=0)
    if total_force[2] < min_normal_force:
        return np.full(2, np.nan), float(max(total_force[2], 0.0))
    # The x and y moments about the origin, M = sum(p x f), written out (np.cross is
    # slow on a handful of rows, and this runs every control tick).
    x, y, z = points.T
    fx, fy, fz = forces.T
    if contact_plane:
        z = z - float(np.dot(z, fz)) / total_force[2]
    moment_x = float(np.dot(y, fz) - np.dot(z, fy))
    moment_y = float(np.dot(z, fx) - np.dot(x, fz))
    return np.array([-moment_y, moment_x]) / total_force[2], float(total_force[2])


def require_point_contacts(results: ContactResults) -> None:
    """RuntimeError if `results` hold hydroelastic contacts: the estimators read point
    contacts only."""
    if results.num_hydroelastic_contacts() > 0:
        raise RuntimeError(
            "ZmpEstimator reads point contacts only: use plant.contact_model "
            "'point' (the soles are point-contact spheres)")


class ZmpEstimator(LeafSystem):
    """The measured ZMP from the soles' contact forces, per foot and for both.

    .. pydrake_system::

        name: ZmpEstimator
        input_ports:
        - contact_results         # the plant's ContactResults
        output_ports:
        - zmp_measured            # [m], (x, y) of both feet together; NaN if unloaded
        - zmp_valid               # 1 when the feet carry >= MIN_NORMAL_FORCE, else 0
        - left_cop                # [m], center of pressure under the left sole
        - right_cop               # [m], under the right sole
        - foot_normal_forces      # [N], (left, right)
    """

    def __init__(self, plant, sole_body_names, min_normal_force: float = MIN_NORMAL_FORCE,
                 contact_plane: bool = False):
        """`sole_body_names` are the feet, left then right (what carries the soles).
        `contact_plane`: each ZMP on the plane of its contacts (`zmp_on_ground`), for
        soles off z = 0 (stairs, ramps)."""
        super().__init__()
        self._contact_plane = bool(contact_plane)
        self._feet = [plant.GetBodyByName(name).index() for name in sole_body_names]
        self._min_normal_force = min_normal_force
        self._contact_port = self.DeclareAbstractInputPort(
            "contact_results", AbstractValue.Make(ContactResults()))
        cache = self.DeclareCacheEntry(
            description="zmp_estimate",
            value_producer=ValueProducer(
                allocate=lambda: AbstractValue.Make(dict()), calc=self._calc_estimate),
            prerequisites_of_calc={self._contact_port.ticket()})
        self._cache = cache
        depends = {cache.ticket()}
        self.DeclareVectorOutputPort(
            "zmp_measured", 2, lambda c, o: o.SetFromVector(self._estimate(c)["zmp"]),
            prerequisites_of_calc=depends)
        self.DeclareVectorOutputPort(
            "zmp_valid", 1,
            lambda c, o: o.SetFromVector([float(self._estimate(c)["valid"])]),
            prerequisites_of_calc=depends)
        for k, side in enumerate(("left", "right")):
            self.DeclareVectorOutputPort(
                f"{side}_cop", 2,
                lambda c, o, k=k: o.SetFromVector(self._estimate(c)["cop"][k]),
                prerequisites_of_calc=depends)
        self.DeclareVectorOutputPort(
            "foot_normal_forces", 2,
            lambda c, o: o.SetFromVector(self._estimate(c)["normal_forces"]),
            prerequisites_of_calc=depends)

    def _force_offsets(self, context, count: int):
        """What the force sensors add to each of the `count` contact forces [N] (count,
        3), or None for ideal sensors (a noisy estimator overrides it)."""
        return None

    def _estimate(self, context) -> dict:
        return self._cache.Eval(context)

    def _calc_estimate(self, context, value):
        results = self._contact_port.Eval(context)
        require_point_contacts(results)
        points, forces = [[], []], [[], []]
        count = results.num_point_pair_contacts()
        offsets = self._force_offsets(context, count)
        for i in range(count):
            info = results.point_pair_contact_info(i)
            body_a, body_b = info.bodyA_index(), info.bodyB_index()
            for k, foot in enumerate(self._feet):
                if foot == body_b or foot == body_a:
                    force = info.contact_force()
                    if offsets is not None:
                        force = force + offsets[i]
                    points[k].append(info.contact_point())
                    forces[k].append(force if foot == body_b else -force)
                    break
        per_foot = [(np.array(p).reshape(-1, 3), np.array(f).reshape(-1, 3))
                    for p, f in zip(points, forces)]
        cops, normal_forces = [], []
        for foot_points, foot_forces in per_foot:
            cop, fz = zmp_on_ground(foot_points, foot_forces, self._min_normal_force,
                                    self._contact_plane)
            cops.append(cop)
            normal_forces.append(fz)
        zmp, _ = zmp_on_ground(np.vstack([p for p, _ in per_foot]),
                               np.vstack([f for _, f in per_foot]),
                               self._min_normal_force, self._contact_plane)
        value.set_value(dict(zmp=zmp, valid=bool(np.all(np.isfinite(zmp))), cop=cops,
                             normal_forces=np.array(normal_forces)))


