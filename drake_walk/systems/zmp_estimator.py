"""The ZmpEstimator system: the measured ZMP from the soles' contact forces.

The paper's robot has ankle force/torque sensors (Sec. V, Fig. 4); in simulation the
soles' contact forces stand in for them. The ZMP is taken on the horizontal plane
through the contact (`on_contact_surface`, the walk's default) or on z = 0: on a slope
the soles are not on z = 0, and the difference is the contact's height times the
tangential force over the normal force (on a 3 degree slope climbed for 2 m the sole
is 10 cm up, and F_x / F_z reaches 0.1 while the CoM accelerates: 1 cm).
"""

import math

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.multibody.plant import ContactResults
from pydrake.systems.framework import LeafSystem, ValueProducer

# Below this total normal force [N] a foot (or both) counts as unloaded.
MIN_NORMAL_FORCE = 10.0


def zmp_on_ground(points: np.ndarray, forces: np.ndarray,
                  min_normal_force: float = MIN_NORMAL_FORCE):
    """The ZMP on the plane z = 0 of forces (N, 3) applied at points (N, 3), in world.

    p_x = -M_y / F_z and p_y = M_x / F_z with M the forces' moment about the origin:
    for contact points on the ground this is the center of pressure. Returns
    (zmp (2,), normal force [N]); zmp is NaN when the normal force is below the minimum.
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
    moment_x = float(np.dot(y, fz) - np.dot(z, fy))
    moment_y = float(np.dot(z, fx) - np.dot(x, fz))
    return np.array([-moment_y, moment_x]) / total_force[2], float(total_force[2])


def contact_height(points: np.ndarray, forces: np.ndarray) -> float:
    """The height [m] of the contact surface under forces (N, 3) at points (N, 3): the
    normal-force-weighted mean height of the points, h = sum(f_z z) / sum(f_z) (the
    height of their center of pressure); 0 without a positive normal force."""
    if len(points) == 0:
        return 0.0
    force_z = float(forces[:, 2].sum())
    if not force_z > 0.0:
        return 0.0
    return float(np.dot(points[:, 2], forces[:, 2])) / force_z


def zmp_on_plane(points: np.ndarray, forces: np.ndarray, height: float,
                 min_normal_force: float = MIN_NORMAL_FORCE):
    """The ZMP on the horizontal plane z = `height` [m] of forces (N, 3) at points
    (N, 3), in world: with M the forces' moment about the origin and F their sum,
    p_x = (h F_x - M_y) / F_z, p_y = (M_x + h F_y) / F_z (the point of that plane about
    which the moment has no horizontal component). Returns (zmp (2,), normal force [N])
    as zmp_on_ground, which is this at height 0."""
    zmp, force_z = zmp_on_ground(points, forces, min_normal_force)
    if height == 0.0 or not np.all(np.isfinite(zmp)):
        return zmp, force_z
    total_force = forces.sum(axis=0)
    return zmp + height * total_force[:2] / total_force[2], force_z


def require_point_contacts(results: ContactResults) -> None:
    """RuntimeError if `results` hold hydroelastic contacts: the estimators read point
    contacts only."""
    if results.num_hydroelastic_contacts() > 0:
        raise RuntimeError(
            "ZmpEstimator reads point contacts only: use plant.contact_model "
            "'point' (the soles are point-contact spheres)")


class ZmpEstimator(LeafSystem):
    """The measured ZMP from the soles' contact forces, per foot and for both.

    With `on_contact_surface` each foot's center of pressure is taken on the horizontal
    plane at that foot's contact height, and the ZMP of both on the plane at their
    contact height (`contact_height`, `zmp_on_plane`); without, both on z = 0.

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
                 on_contact_surface: bool = False):
        """`sole_body_names` are the feet, left then right (what carries the soles);
        `on_contact_surface`: see the class docstring."""
        super().__init__()
        self._on_contact_surface = bool(on_contact_surface)
        self._feet = [plant.GetBodyByName(name).index() for name in sole_body_names]
        self._foot_of = {int(body): k for k, body in enumerate(self._feet)}  # body -> k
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
        count = results.num_point_pair_contacts()
        offsets = self._force_offsets(context, count)
        # Each foot's force and moment sums (`contact_sums`), accumulated contact by
        # contact in Python floats: a handful of contacts, where numpy's per-call cost
        # on (N, 3) arrays outweighs the arithmetic.
        sums = [[0.0] * _SUMS, [0.0] * _SUMS]
        foot_of = self._foot_of
        for i in range(count):
            info = results.point_pair_contact_info(i)
            # A contact counts for the first foot (in the feet's order) that is one of
            # its two bodies; its force is the one on body B. (Body B is read first: it
            # is the foot on the ground, and when it is the first foot body A cannot
            # come before it.)
            b = foot_of.get(int(info.bodyB_index()))
            a = None if b == 0 else foot_of.get(int(info.bodyA_index()))
            if a is not None and (b is None or a < b):
                k, on_b = a, False
            elif b is not None:
                k, on_b = b, True
            else:
                continue
            force = info.contact_force()
            if offsets is not None:
                force = force + offsets[i]
            fx, fy, fz = force.tolist()
            if not on_b:
                fx, fy, fz = -fx, -fy, -fz
            add_contact(sums[k], info.contact_point().tolist(), (fx, fy, fz))
        on_surface, minimum = self._on_contact_surface, self._min_normal_force
        cops, normal_forces = [], []
        for foot_sums in sums:
            cop, fz = zmp_of_sums(foot_sums, on_surface, minimum)
            cops.append(cop)
            normal_forces.append(fz)
        zmp, _ = zmp_of_sums([a + b for a, b in zip(*sums)], on_surface, minimum)
        zmp_x, zmp_y = zmp.tolist()
        value.set_value(dict(zmp=zmp, valid=math.isfinite(zmp_x) and math.isfinite(zmp_y),
                             cop=cops, normal_forces=np.array(normal_forces)))


# The sums `add_contact` keeps: F_x, F_y, F_z, sum y f_z, sum z f_y, sum z f_x,
# sum x f_z, sum z f_z, and the number of contacts.
_SUMS = 9


def add_contact(sums: list, point, force) -> None:
    """Adds a contact force (3) [N] at a point (3) [m], in world, to `sums` (a list of
    _SUMS floats, zeros for none): what `zmp_of_sums` needs of them."""
    x, y, z = point
    fx, fy, fz = force
    sums[0] += fx
    sums[1] += fy
    sums[2] += fz
    sums[3] += y * fz
    sums[4] += z * fy
    sums[5] += z * fx
    sums[6] += x * fz
    sums[7] += z * fz
    sums[8] += 1.0


def zmp_of_sums(sums, on_contact_surface: bool,
                min_normal_force: float = MIN_NORMAL_FORCE):
    """(zmp (2,), normal force [N]) of the contacts summed in `sums` (`add_contact`):
    `zmp_on_plane` at their `contact_height` with `on_contact_surface`, else
    `zmp_on_ground`, from the sums instead of the (N, 3) arrays (equal to round-off)."""
    fx, fy, fz, y_fz, z_fy, z_fx, x_fz, z_fz, count = sums
    if count == 0:
        return np.array([math.nan, math.nan]), 0.0
    if fz < min_normal_force:
        return np.array([math.nan, math.nan]), float(max(fz, 0.0))
    moment_x, moment_y = y_fz - z_fy, z_fx - x_fz
    zmp_x, zmp_y = -moment_y / fz, moment_x / fz
    height = z_fz / fz if on_contact_surface else 0.0
    if height != 0.0:
        zmp_x, zmp_y = zmp_x + height * fx / fz, zmp_y + height * fy / fz
    return np.array([zmp_x, zmp_y]), float(fz)
