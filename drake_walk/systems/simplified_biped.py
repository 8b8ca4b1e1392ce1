"""The simplified biped of paper Sec. V (Eq. 30), with a ZMP sensor that breaks the loop.

Per axis i = x, y the plant is the rolling sphere (Eq. 1-3, 30):

    cdot = v + eps,     p = c - cddot / omega_n^2,

where v is the CoM velocity the joint servos realise from the command u: v = u for an
ideal servo (`servo_bandwidth=None`, the paper's model), or the first-order lag
vdot = w_s (u - v) for a finite servo bandwidth w_s [rad/s].

The algebraic loop, and how it is broken. The true ZMP contains cddot = udot + epsdot
(ideal servo) or w_s (u - v) + epsdot (finite servo): it has direct feedthrough from u
(or even needs u's derivative), while the controller's u has direct feedthrough from the
measured ZMP. A Drake diagram cannot hold that loop, and it cannot be broken by a sample
delay either: the loop gain of a delayed ZMP feedback is about k_p w_s / omega_n^2 per
sample (infinite for the ideal servo), which makes the sampled loop diverge. What the
robot really feeds back is the ankle force/torque sensors' ZMP, which is low-pass
filtered. This plant models that sensor: its `zmp` output is the true ZMP through a
critically damped second-order low-pass of bandwidth w_f (`zmp_sensor_bandwidth`),

    p_m = F(s) p,   F(s) = w_f^2 / (s + w_f)^2.

Because F is linear it commutes with p = c - cddot/omega_n^2, so p_m = q - qddot /
omega_n^2 with q = F(s) c, whose second derivative qddot = w_f^2 (c - q) - 2 w_f qdot is
a function of the state. The ZMP sensor therefore needs neither the acceleration nor
u's derivative nor epsdot, it is exact for the ideal servo, and both outputs depend on
the state only: the plant has no direct feedthrough and closes no algebraic loop. As
w_f (and w_s) -> infinity the closed loop tends to the paper's error dynamics (Eq. 33-36);
at finite w_f the sensor adds one fast pole near -(2 w_f + k_p w_f^2 / omega_n^2) and a
lag of 2/w_f s on the measured ZMP.

No `disturbance_rate` input: the CoM state already integrates eps, so epsdot enters the
(measured) ZMP through q; a separate epsdot port would have to equal d/dt of the
`disturbance` port to be consistent.
"""

import math

import numpy as np
from pydrake.systems.framework import LeafSystem

from drake_walk.common.errors import InputError


class SimplifiedBipedPlant(LeafSystem):
    """Rolling-sphere biped of paper Eq. (30) with joint-servo lag and a ZMP sensor.

    .. pydrake_system::

        name: simplified_biped
        input_ports:
        - com_velocity_command   # u [m/s], (x, y)
        - disturbance            # eps [m/s], (x, y): servo/control error of Eq. (30)
        output_ports:
        - com                    # c [m], (x, y, c_z); from the state
        - zmp                    # measured ZMP p_m [m], (x, y); from the state

    Continuous state (x then y in each block): c (2) [m]; the ZMP sensor's filtered CoM
    q (2) [m] and its rate qdot (2) [m/s]; with a finite servo bandwidth also the realised
    velocity v (2) [m/s]. Parameters: omega_n [rad/s]; servo_bandwidth w_s [rad/s] or
    None (ideal servo, v = u); zmp_sensor_bandwidth w_f [rad/s]; com_height c_z [m] (the
    constant third component of `com`, default g/omega_n^2).
    """

    def __init__(self, omega_n, servo_bandwidth=None, zmp_sensor_bandwidth=200.0,
                 com_height=None, gravity=9.81):
        super().__init__()
        if not (math.isfinite(omega_n) and omega_n > 0):
            raise InputError(f"omega_n = {omega_n!r}: must be a finite value > 0 rad/s")
        if servo_bandwidth is not None and not (
                math.isfinite(servo_bandwidth) and servo_bandwidth > 0):
            raise InputError(
                f"servo_bandwidth = {servo_bandwidth!r}: must be None (ideal) or a "
                f"finite value > 0 rad/s")
        if not (math.isfinite(zmp_sensor_bandwidth) and zmp_sensor_bandwidth > 0):
            raise InputError(
                f"zmp_sensor_bandwidth = {zmp_sensor_bandwidth!r}: must be a finite "
                f"value > 0 rad/s")
        self._omega_n = float(omega_n)
        self._w_s = None if servo_bandwidth is None else float(servo_bandwidth)
        self._w_f = float(zmp_sensor_bandwidth)
        self._com_height = gravity / omega_n ** 2 if com_height is None else float(com_height)
        self._num_states = 6 if self._w_s is None else 8

        self._command = self.DeclareVectorInputPort("com_velocity_command", 2)
        self._disturbance = self.DeclareVectorInputPort("disturbance", 2)
        self.DeclareContinuousState(self._num_states)
        self.DeclareVectorOutputPort(
            "com", 3, self._calc_com, prerequisites_of_calc={self.xc_ticket()})
        self.DeclareVectorOutputPort(
            "zmp", 2, self._calc_zmp, prerequisites_of_calc={self.xc_ticket()})
        self.set_name("simplified_biped")

    @property
    def omega_n(self):
        return self._omega_n

    @property
    def servo_bandwidth(self):
        return self._w_s

    @property
    def zmp_sensor_bandwidth(self):
        return self._w_f

    def initial_state(self, com, com_velocity):
        """The state of steady motion at CoM (x, y) [m] with velocity (x, y) [m/s].

        The sensor sits at its steady state for constant velocity (q = c - 2 v / w_f,
        qdot = v, so qddot = 0) and the servo, if any, realises v.
        """
        c = np.asarray(com, dtype=float).reshape(2)
        v = np.asarray(com_velocity, dtype=float).reshape(2)
        x = [c, c - 2.0 * v / self._w_f, v]
        if self._w_s is not None:
            x.append(v)
        return np.concatenate(x)

    def SetInitialState(self, context, com, com_velocity):
        """Writes `initial_state(com, com_velocity)` into this system's context."""
        context.SetContinuousState(self.initial_state(com, com_velocity))

    def _sensor_zmp(self, x):
        c, q, qdot = x[0:2], x[2:4], x[4:6]
        qddot = self._w_f ** 2 * (c - q) - 2.0 * self._w_f * qdot
        return q - qddot / self._omega_n ** 2

    def _calc_com(self, context, output):
        x = context.get_continuous_state_vector().CopyToVector()
        output.SetFromVector(np.array([x[0], x[1], self._com_height]))

    def _calc_zmp(self, context, output):
        output.SetFromVector(
            self._sensor_zmp(context.get_continuous_state_vector().CopyToVector()))

    def DoCalcTimeDerivatives(self, context, derivatives):
        x = context.get_continuous_state_vector().CopyToVector()
        u = self._command.Eval(context)
        eps = self._disturbance.Eval(context)
        c, q, qdot = x[0:2], x[2:4], x[4:6]
        if self._w_s is None:
            v = u
            extra = []
        else:
            v = x[6:8]
            extra = [self._w_s * (u - v)]
        qddot = self._w_f ** 2 * (c - q) - 2.0 * self._w_f * qdot
        derivatives.get_mutable_vector().SetFromVector(
            np.concatenate([v + eps, qdot, qddot] + extra))

