"""The multibody ZMP of a motion: what the whole robot's momentum does to the ZMP.

From sampled q, v of a robot the momenta about the world origin O, P = m cdot and L_O
(Drake's CalcSpatialMomentumInWorldAboutPoint), differentiated along the motion, give
the ZMP on flat ground (z = 0). Newton-Euler about O with the contact wrench reduced to
a force f at the ZMP p = (p_x, p_y, 0) and a vertical moment:

    dL_O/dt = c x (m g_vec) + p x f,        f = dP/dt + m g e_z,

whose x and y rows give

    p_x = (m g c_x - dL_O,y/dt) / f_z,       p_y = (m g c_y + dL_O,x/dt) / f_z.

For a rolling sphere (L about the CoM zero, c_z constant) this is p = c - c_z cddot/g,
the CoM planner's own relation (paper Eq. 1-2), so the difference between this ZMP and
a plan's is the multibody error: the centroidal angular momentum rate and any CoM
height motion. Plain functions over a plant; `drake_walk.planning.multibody_plan` applies
them to the resolved motion of a gait plan.
"""

from dataclasses import dataclass

import numpy as np

from drake_walk.gait.parameters import GRAVITY  # the rolling-sphere model's g


@dataclass
class MomentumSamples:
    """Whole-body CoM and momenta about the world origin along a motion (world frame)."""

    t: np.ndarray  # (N,) [s]
    com: np.ndarray  # (N, 3) [m]
    linear: np.ndarray  # (N, 3) [kg m/s], P
    angular: np.ndarray  # (N, 3) [kg m^2/s], L_O
    mass: float  # [kg]


def momentum_samples(plant, t, q, v, context=None) -> MomentumSamples:
    """CoM, P and L_O of `plant` at each row of q, v (Drake's spatial momentum about O)."""
    return _momentum_pass(plant, t, q, v=v, context=context)[1]


def _momentum_pass(plant, t, q, v=None, qdot=None, com=None, context=None):
    """(v, MomentumSamples) in one pass over the samples (one SetPositions each): v
    given, or mapped from `qdot` at each q; the CoM given (N, 3), or computed."""
    context = plant.CreateDefaultContext() if context is None else context
    n = len(t)
    if v is None:
        v = np.empty((n, plant.num_velocities()))
        map_velocities = True
    else:
        map_velocities = False
    linear, angular = np.empty((n, 3)), np.empty((n, 3))
    have_com = com is not None
    com = np.array(com, dtype=float) if have_com else np.empty((n, 3))
    origin = np.zeros(3)
    for i in range(n):
        plant.SetPositions(context, q[i])
        if map_velocities:
            v[i] = plant.MapQDotToVelocity(context, qdot[i])
        plant.SetVelocities(context, v[i])
        h = plant.CalcSpatialMomentumInWorldAboutPoint(context, origin)
        angular[i], linear[i] = h.rotational(), h.translational()
        if not have_com:
            com[i] = plant.CalcCenterOfMassPositionInWorld(context)
    mass = float(plant.CalcTotalMass(context))
    return v, MomentumSamples(np.asarray(t, dtype=float), com, linear, angular, mass)


def piecewise_gradient(values: np.ndarray, t: np.ndarray, breaks=()) -> np.ndarray:
    """d values / dt along axis 0 by np.gradient within each piece between `breaks`
    (times where the derivative may jump: a sample at a break starts the next piece),
    so that a step is not smeared over the samples beside it."""
    t = np.asarray(t, dtype=float)
    cuts = np.searchsorted(t, np.asarray(sorted(breaks), dtype=float) - 1e-9)
    edges = np.unique(np.r_[0, cuts[(cuts > 0) & (cuts < len(t))], len(t)])
    out = np.empty_like(np.asarray(values, dtype=float))
    for start, stop in zip(edges[:-1], edges[1:]):
        if stop - start >= 3:
            out[start:stop] = np.gradient(values[start:stop], t[start:stop], axis=0,
                                          edge_order=2)
        elif stop - start == 2:
            out[start:stop] = np.gradient(values[start:stop], t[start:stop], axis=0)
        else:  # a lone sample: the one-sided difference to its neighbour
            j = start + 1 if start + 1 < len(t) else start - 1
            out[start:stop] = (values[j] - values[start]) / (t[j] - t[start])
    return out


def zmp_from_momentum(samples: MomentumSamples, breaks=(),
                      gravity: float = GRAVITY) -> np.ndarray:
    """The flat-ground ZMP (N, 2) [m] of sampled momenta (module docstring); the
    momentum rates are finite differences along t that do not cross `breaks` (the
    plan's phase boundaries, where the planned ZMP, hence the momentum rate, steps)."""
    t = samples.t
    P_dot = piecewise_gradient(samples.linear, t, breaks)
    L_dot = piecewise_gradient(samples.angular, t, breaks)
    mg = samples.mass * gravity
    f_z = P_dot[:, 2] + mg
    p_x = (mg * samples.com[:, 0] - L_dot[:, 1]) / f_z
    p_y = (mg * samples.com[:, 1] + L_dot[:, 0]) / f_z
    return np.column_stack([p_x, p_y])


def multibody_zmp_of_states(plant, t, q, v, breaks=(), gravity: float = GRAVITY
                            ) -> np.ndarray:
    """The flat-ground ZMP (N, 2) of a sampled motion q(t), v(t) of `plant`."""
    return zmp_from_momentum(momentum_samples(plant, t, q, v), breaks, gravity)


def velocities_from_positions(plant, t, q, breaks=(), context=None) -> np.ndarray:
    """v (N, nv) from sampled q by central differences of q that do not cross `breaks`
    (second-order one-sided at the ends of each piece: the velocity is continuous at a
    break but its rate steps), mapped to v with MultibodyPlant.MapQDotToVelocity."""
    context = plant.CreateDefaultContext() if context is None else context
    qdot = piecewise_gradient(np.asarray(q, dtype=float), t, breaks)
    v = np.empty((len(t), plant.num_velocities()))
    for i in range(len(t)):
        plant.SetPositions(context, q[i])
        v[i] = plant.MapQDotToVelocity(context, qdot[i])
    return v


def momentum_of_positions(plant, t, q, breaks=(), com=None, context=None):
    """(v (N, nv), MomentumSamples) of a motion sampled as positions only: v as
    `velocities_from_positions` gives it, the momenta as `momentum_samples` at (q, v),
    in one pass over the samples (one SetPositions per sample for both). `com` (N, 3):
    the samples' CoM if the caller has it (it is then not computed again)."""
    q = np.asarray(q, dtype=float)
    return _momentum_pass(plant, t, q, qdot=piecewise_gradient(q, t, breaks), com=com,
                          context=context)


def error_statistics(error: np.ndarray) -> dict:
    """Max |e| and RMS per axis (x, y) [m] of an (N, 2) ZMP error."""
    error = np.asarray(error, dtype=float)
    return dict(max=np.abs(error).max(axis=0).tolist(),
                rms=np.sqrt(np.mean(error ** 2, axis=0)).tolist())
