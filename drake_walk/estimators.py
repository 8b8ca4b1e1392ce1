"""What the robot measures: the ZMP from foot forces, the CoM from joint encoders.

The paper's robot has ankle force/torque sensors and joint encoders (Sec. V, Fig. 4).
In simulation the soles' contact forces stand in for the force sensors, and the CoM is
computed by forward kinematics from the measured joint angles, anchored at the base
(support) sole, with no knowledge of the true floating-base pose.
"""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.multibody.plant import ContactResults
from pydrake.systems.framework import LeafSystem, ValueProducer

from drake_walk.resolver import LEG_OF_SIDE
from drake_walk.robot import SOLE_BODY_NAMES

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

    def __init__(self, plant, sole_body_names=SOLE_BODY_NAMES,
                 min_normal_force: float = MIN_NORMAL_FORCE):
        super().__init__()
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

    def _estimate(self, context) -> dict:
        return self._cache.Eval(context)

    def _calc_estimate(self, context, value):
        results = self._contact_port.Eval(context)
        if results.num_hydroelastic_contacts() > 0:
            raise RuntimeError(
                "ZmpEstimator reads point contacts only: use plant.contact_model "
                "'point' (the soles are point-contact spheres)")
        points, forces = [[], []], [[], []]
        for i in range(results.num_point_pair_contacts()):
            info = results.point_pair_contact_info(i)
            body_a, body_b = info.bodyA_index(), info.bodyB_index()
            for k, foot in enumerate(self._feet):
                if foot == body_b or foot == body_a:
                    force = info.contact_force()
                    points[k].append(info.contact_point())
                    forces[k].append(force if foot == body_b else -force)
                    break
        per_foot = [(np.array(p).reshape(-1, 3), np.array(f).reshape(-1, 3))
                    for p, f in zip(points, forces)]
        cops, normal_forces = [], []
        for foot_points, foot_forces in per_foot:
            cop, fz = zmp_on_ground(foot_points, foot_forces, self._min_normal_force)
            cops.append(cop)
            normal_forces.append(fz)
        zmp, _ = zmp_on_ground(np.vstack([p for p, _ in per_foot]),
                               np.vstack([f for _, f in per_foot]),
                               self._min_normal_force)
        value.set_value(dict(zmp=zmp, valid=bool(np.all(np.isfinite(zmp))), cop=cops,
                             normal_forces=np.array(normal_forces)))


class ComEstimator(LeafSystem):
    """The CoM from measured joint angles, anchored at the base sole (paper Fig. 4).

    Forward kinematics of a kinematic model of the humanoid with the measured joint
    positions, its floating base placed so the base sole sits at its anchor pose: what
    joint encoders tell, assuming the support foot is flat where it was planted.

    .. pydrake_system::

        name: ComEstimator
        input_ports:
        - plant_state      # the simulated plant's state (q; v); joints are read
        - base_sole_pose   # RigidTransform of the base sole in world
        - base_limb        # 0 left leg, 1 right leg
        output_ports:
        - com_measured     # [m], (x, y, z) in world
    """

    def __init__(self, humanoid, plant_num_positions: int, plant_num_velocities: int):
        """`humanoid` lives in a kinematic plant of its own with the simulated plant's q
        layout."""
        super().__init__()
        self._humanoid = humanoid
        self._plant = humanoid.plant
        self._context = self._plant.CreateDefaultContext()
        self._pelvis = humanoid.body_center_frame().body()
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
            self._context, self._humanoid.body_center_frame(),
            self._humanoid.end_frame(LEG_OF_SIDE[base]))
        plant.SetFreeBodyPose(self._context, self._pelvis,
                              self._anchor_port.Eval(context) @ X_PS.inverse())
        output.SetFromVector(plant.CalcCenterOfMassPositionInWorld(self._context))


class GroundContactMonitor(LeafSystem):
    """Counts ground contacts of anything but the soles (a fall shows up here).

    .. pydrake_system::

        name: GroundContactMonitor
        input_ports:
        - contact_results      # the plant's ContactResults
        output_ports:
        - non_sole_contacts    # number of contact points on bodies other than the feet
    """

    def __init__(self, plant, model_instance, sole_body_names=SOLE_BODY_NAMES):
        super().__init__()
        feet = {plant.GetBodyByName(name, model_instance).index()
                for name in sole_body_names}
        self._robot_bodies = {index for index in plant.GetBodyIndices(model_instance)
                              if index not in feet}
        self._contact_port = self.DeclareAbstractInputPort(
            "contact_results", AbstractValue.Make(ContactResults()))
        self.DeclareVectorOutputPort("non_sole_contacts", 1, self._calc_count)

    def _calc_count(self, context, output):
        results = self._contact_port.Eval(context)
        count = sum(
            1 for i in range(results.num_point_pair_contacts())
            if {results.point_pair_contact_info(i).bodyA_index(),
                results.point_pair_contact_info(i).bodyB_index()} & self._robot_bodies)
        output.SetFromVector([float(count)])


class ZmpFilter(LeafSystem):
    """The measured ZMP, low-pass filtered (first order), as the controller's feedback.

    The ZMP holds -c_z cddot / g: fed back through Eq. (31), which commands cdot, it
    makes a derivative feedback of the commanded velocity. Sampled at the control
    period with servo and sensor delays, that loop chatters at the control rate unless
    the ZMP signal is band-limited below it: a time constant tau_f above k_p / omega_n^2
    keeps the loop gain at high frequency below one, and in the rolling-sphere model
    the error dynamics (tau_f + k_p / omega_n^2) s^2 + (1 + k_c tau_f) s + k_c - k_p
    stay stable for any tau_f >= 0. When no foot is loaded (NaN), the filter holds.

    .. pydrake_system::

        name: ZmpFilter
        input_ports:
        - zmp_measured    # [m], NaN when no foot is loaded
        output_ports:
        - zmp_filtered    # [m], (x, y)
    """

    def __init__(self, time_constant: float, period: float, initial_zmp):
        super().__init__()
        self._alpha = min(1.0, period / time_constant) if time_constant > 0 else 1.0
        self._measured = self.DeclareVectorInputPort("zmp_measured", 2)
        self._state = self.DeclareDiscreteState(np.asarray(initial_zmp, dtype=float))
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        self.DeclareStateOutputPort("zmp_filtered", self._state)

    def _update(self, context, discrete_state):
        filtered = context.get_discrete_state(self._state).value()
        measured = self._measured.Eval(context)
        if np.all(np.isfinite(measured)):
            filtered = filtered + self._alpha * (measured - filtered)
        discrete_state.get_mutable_vector(self._state).SetFromVector(filtered)
