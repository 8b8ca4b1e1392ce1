"""Foot force difference control: the soles' height difference that shares the load.

A position-controlled robot on stiff ground shares its weight between its soles by
their heights: on the point-contact plant 1 mm of height difference moves about 300 N
(G1). No model is exact to a fraction of a millimetre, so the planned share
(from the desired ZMP, `drake_walk.gait.load_share`) is fed back from the measured foot
forces, as in Kajita et al., "Biped walking stabilization based on linear inverted
pendulum tracking" (IROS 2010), its foot force difference control:

    dz/dt = K (dF_measured - dF_desired) - z / T,     dF = F_left - F_right,

with dF_desired = (2 s_left - 1) (F_left + F_right): z > 0 raises the left sole by z / 2
and lowers the right by z / 2. In single support the swing foot's desired force is
zero, so a swing foot that touches the ground early is lifted off its load. T lets z
return to zero when the error is gone (and keeps it from winding up).
"""

HEIGHT_DIFFERENCE_LIMIT = 0.005
"""[m], |z| at most: a sole that finds no ground (a fall, a step off an edge) is not
driven down without end."""


def height_difference_update(z: float, share_left: float, force_left: float,
                             force_right: float, gain: float, time_constant: float,
                             dt: float, limit: float = HEIGHT_DIFFERENCE_LIMIT) -> float:
    """z [m] one control period `dt` [s] later (explicit Euler of the law above), for
    the measured normal forces [N], the planned left share in [0, 1], `gain`
    [m/(N s)] and `time_constant` [s] > 0."""
    wanted = (2.0 * share_left - 1.0) * (force_left + force_right)
    z += dt * (gain * ((force_left - force_right) - wanted) - z / time_constant)
    return min(max(z, -limit), limit)
