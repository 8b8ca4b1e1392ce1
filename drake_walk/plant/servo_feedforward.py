"""Feed-forward torques for the joint servos: gravity and the planned ground reaction.

Stiff position servos alone sag under load, so the loaded leg sits a millimetre or two
lower than the unloaded one. With two feet planted that decides how the weight is
shared, whatever the plan says, and the ZMP in double support jumps between the feet.
Real servo drives add a feed-forward torque; here it is the static torque that holds
the commanded posture against gravity and the planned ground reaction: m (g + cddot^d)
shared between the soles as the desired ZMP says (all of it on the support sole in
single support, split along the line between the soles in double support).
"""

import numpy as np
from pydrake.multibody.tree import JacobianWrtVariable
from pydrake.systems.framework import LeafSystem

from drake_walk.gait.footsteps import SupportPhase
from drake_walk.gait.load_share import load_share_left

GRAVITY = np.array([0.0, 0.0, 9.81])


class ServoFeedforward(LeafSystem):
    """Static joint torques holding the commanded posture under the planned load,
    recomputed each control period (a plant step would not need more).

    tau = -(tau_g(q^d) + sum_feet J_v,foot(q^d)^T f_foot) on the actuated joints, where
    f_foot = share * m (cddot^d + g) acts at the sole center.

    .. pydrake_system::

        name: ServoFeedforward
        input_ports:
        - q_desired                  # the commanded model's configuration
        - zmp_desired                # [m]
        - com_acceleration_desired   # [m/s^2]
        - support_phase              # 0 double, 1 left, 2 right
        output_ports:
        - actuation_feedforward      # [N m], actuated joints in actuator order
    """

    def __init__(self, robot, actuated_v_indices, period: float):
        """`robot` lives in a kinematic plant of its own (the commanded model). The
        torques are recomputed every `period` [s] (the control period) and held."""
        super().__init__()
        self._soles = robot.sole_frames()
        self._plant = robot.plant
        self._context = self._plant.CreateDefaultContext()
        self._mass = self._plant.CalcTotalMass(self._context)
        self._world = self._plant.world_frame()
        self._origin = np.zeros(3)
        self._gravity = np.array(self._plant.gravity_field().gravity_vector())
        # The mass matrix's rows of the floating base's translational velocity (in
        # world) hold the linear momentum's Jacobian, M_tot J_c.
        translational = robot.floating_v_indices()[3:]
        self._momentum_rows = slice(int(translational[0]), int(translational[-1]) + 1)
        self._actuated_v = np.asarray(actuated_v_indices, dtype=int)
        self._q_port = self.DeclareVectorInputPort(
            "q_desired", self._plant.num_positions())
        self._zmp_port = self.DeclareVectorInputPort("zmp_desired", 2)
        self._acceleration_port = self.DeclareVectorInputPort(
            "com_acceleration_desired", 3)
        self._support_port = self.DeclareVectorInputPort("support_phase", 1)
        self._torques = self.DeclareDiscreteState(len(self._actuated_v))
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        self.DeclareStateOutputPort("actuation_feedforward", self._torques)

    def _update(self, context, discrete_state):
        plant, world = self._plant, self._world
        plant.SetPositions(self._context, self._q_port.Eval(context))
        # tau_g = sum_i m_i J_i^T g = M_tot J_c^T g, from the mass matrix's momentum
        # rows: Drake's composite-body mass matrix costs half its gravity forces.
        generalized = self._gravity.dot(plant.CalcMassMatrix(self._context)[
            self._momentum_rows])
        soles = self._soles
        support = int(round(float(self._support_port.Eval(context)[0])))
        left = right = None  # single support puts the load on one sole, wherever it is
        if support == SupportPhase.DOUBLE:
            left, right = (sole.CalcPoseInWorld(self._context).translation()[:2]
                           for sole in soles)
        share = load_share_left(self._zmp_port.Eval(context), left, right, support)
        reaction = self._mass * (self._acceleration_port.Eval(context) + GRAVITY)
        for sole, fraction in zip(soles, (share, 1.0 - share)):
            if fraction == 0.0:
                continue
            J = plant.CalcJacobianTranslationalVelocity(
                self._context, JacobianWrtVariable.kV, sole, self._origin, world, world)
            generalized = generalized + J.T @ (fraction * reaction)
        discrete_state.get_mutable_vector(self._torques).SetFromVector(
            -generalized[self._actuated_v])
