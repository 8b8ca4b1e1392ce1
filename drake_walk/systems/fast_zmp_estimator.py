"""A faster ZmpEstimator: the same ports and numbers, fewer calls per control tick.

`ZmpEstimator` (the reference) gathers each foot's contact points and forces into numpy
arrays and calls `zmp_on_ground` per foot and for both: about 150 us a tick, mostly
numpy's per-call overhead on 3-vectors. This one reads each contact once (its bodies,
force and point, as Python floats), sums the foot's force and its moment about the
world origin on the fly, and forms the same quotients p_x = -M_y / F_z,
p_y = M_x / F_z. The sums run in another order than numpy's dot products, so the
results agree to round-off (tests/test_fast_blocks.py holds it to the reference).
"""

import math

from pydrake.common.value import AbstractValue
from pydrake.multibody.plant import ContactResults
from pydrake.systems.framework import LeafSystem, ValueProducer

from drake_walk.systems.zmp_estimator import MIN_NORMAL_FORCE, require_point_contacts

_NAN2 = (math.nan, math.nan)


def _zmp(force_z: float, moment_x: float, moment_y: float, min_normal_force: float):
    """(zmp (x, y), normal force) as zmp_on_ground forms them from the sums."""
    if force_z < min_normal_force:
        return _NAN2, max(force_z, 0.0)
    return (-moment_y / force_z, moment_x / force_z), force_z


def _moved_up(row, extra, z_c: float):
    """(F_z, M_x, M_y) with the moments about (0, 0, z_c) instead of the origin:
    M_x + z_c F_y, M_y - z_c F_x (extra: F_x, F_y, sum z f_z)."""
    return (row[0], row[1] + z_c * extra[1], row[2] - z_c * extra[0])


class FastZmpEstimator(LeafSystem):
    """ZmpEstimator's ports and outputs (see its docstring), computed with scalar
    sums."""

    def __init__(self, plant, sole_body_names, min_normal_force: float = MIN_NORMAL_FORCE,
                 contact_plane: bool = False):
        super().__init__()
        self._contact_plane = bool(contact_plane)
        # BodyIndex -> foot number (0 left, 1 right); BodyIndex hashes as its value.
        self._foot_of = {plant.GetBodyByName(name).index(): k
                         for k, name in enumerate(sole_body_names)}
        self._min_normal_force = float(min_normal_force)
        self._contact_port = self.DeclareAbstractInputPort(
            "contact_results", AbstractValue.Make(ContactResults()))
        self._cache = self.DeclareCacheEntry(
            description="zmp_estimate",
            value_producer=ValueProducer(
                allocate=lambda: AbstractValue.Make(()), calc=self._calc_estimate),
            prerequisites_of_calc={self._contact_port.ticket()})
        depends = {self._cache.ticket()}
        outputs = (("zmp_measured", 2, 0), ("zmp_valid", 1, 1), ("left_cop", 2, 2),
                   ("right_cop", 2, 3), ("foot_normal_forces", 2, 4))
        for name, size, item in outputs:
            self.DeclareVectorOutputPort(
                name, size, lambda context, output, item=item: output.SetFromVector(
                    self._cache.Eval(context)[item]),
                prerequisites_of_calc=depends)

    def _calc_estimate(self, context, value):
        results = self._contact_port.Eval(context)
        require_point_contacts(results)
        foot_of = self._foot_of
        # Per foot: F_z, M_x, M_y about the world origin.
        sums = [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]
        # With contact_plane: per foot F_x, F_y and sum z f_z, to move the moments'
        # point up to the contacts' plane (ZmpEstimator's zmp_on_ground).
        plane = [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]
        loaded = [False, False]
        for i in range(results.num_point_pair_contacts()):
            info = results.point_pair_contact_info(i)
            foot_a = foot_of.get(info.bodyA_index())
            foot_b = foot_of.get(info.bodyB_index())
            if foot_b is None:
                if foot_a is None:
                    continue
                foot, sign = foot_a, -1.0  # the force acts on B: the foot gets -f
            elif foot_a is not None and foot_a < foot_b:
                foot, sign = foot_a, -1.0  # foot on foot: the first foot's, as the reference
            else:
                foot, sign = foot_b, 1.0
            fx, fy, fz = info.contact_force().tolist()
            x, y, z = info.contact_point().tolist()
            row = sums[foot]
            loaded[foot] = True
            row[0] += sign * fz
            row[1] += sign * (y * fz - z * fy)
            row[2] += sign * (z * fx - x * fz)
            if self._contact_plane:
                extra = plane[foot]
                extra[0] += sign * fx
                extra[1] += sign * fy
                extra[2] += sign * z * fz
        both = [sums[0][k] + sums[1][k] for k in range(3)]
        if self._contact_plane:
            # Each CoP on its foot's contact plane, the ZMP on all contacts' plane.
            sums = [_moved_up(row, extra, extra[2] / row[0]) if row[0] > 0 else row
                    for row, extra in zip(sums, plane)]
            if both[0] > 0:
                extra = [plane[0][k] + plane[1][k] for k in range(3)]
                both = _moved_up(both, extra, extra[2] / both[0])
        cops, normal = [], []
        for k in (0, 1):
            if loaded[k]:
                cop, fz = _zmp(*sums[k], self._min_normal_force)
            else:
                cop, fz = _NAN2, 0.0
            cops.append(cop)
            normal.append(fz)
        if loaded[0] or loaded[1]:
            zmp, _ = _zmp(*both, self._min_normal_force)
        else:
            zmp = _NAN2
        valid = not (math.isnan(zmp[0]) or math.isnan(zmp[1]))
        value.set_value((zmp, (1.0 if valid else 0.0,), cops[0], cops[1], tuple(normal)))
