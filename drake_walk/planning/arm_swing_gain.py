"""The arm swing gain that cancels the swing leg's yaw moment, from the plan.

The support sole's free moment is the vertical component of what the ground must
give about the center of pressure p: with the whole body's momenta about the world
origin, P and L_O, and f = dP/dt + m g e_z,

    tau_z = dL_O,z/dt - (p_x f_y - p_y f_x).

Along the plan's multibody motion (the resolver fed the plan open loop,
drake_walk.planning.multibody_plan) with the arms held, tau_z is what the swing leg
and the body make the sole resist; the arm swing adds a term proportional to its gain
g (the hands' excursion is g times the foot lead, small enough for the arms' inverse
kinematics to be linear in it). The matched gain minimises the sum of tau_z^2 over
the single supports: g = -<tau_0, a> / <a, a>, a the swing's share per unit gain,
measured by resolving the plan once more with a trial gain.
"""

import copy

import numpy as np

from drake_walk.config.arm_motion import MAX_SWING_GAIN
from drake_walk.config.scenario import Scenario
from drake_walk.gait.footsteps import SupportPhase
from drake_walk.kinematics.multibody_zmp import momentum_of_positions, piecewise_gradient
from drake_walk.planning.arm_plan import planned_arm_references
from drake_walk.planning.multibody_plan import COM_GAIN, phase_boundaries
from drake_walk.planning.resolved_plan import resolve_plan

TRIAL_GAIN = 0.25  # [m/m], the swing resolved to measure its share of tau_z


def planned_free_moment(scenario: Scenario, model, q0: np.ndarray, footsteps, plan,
                        arm_references=None) -> tuple[np.ndarray, np.ndarray]:
    """(t (N,), tau_z (N,) [N m]) of the plan's multibody motion (module docstring),
    about the plan's desired ZMP, NaN in double support."""
    t, q, com = resolve_plan(model, q0, footsteps, plan, scenario.control_period,
                             step_height=scenario.walk.step_height,
                             gains=scenario.resolver, com_gain=COM_GAIN,
                             arm_references=arm_references)
    breaks = phase_boundaries(footsteps)
    _, momentum = momentum_of_positions(model.plant, t, q, breaks, com=com)
    P_dot = piecewise_gradient(momentum.linear, t, breaks)
    L_dot = piecewise_gradient(momentum.angular, t, breaks)
    force = P_dot.copy()
    force[:, 2] += momentum.mass * 9.81
    p = plan.zmp(t)
    tau = L_dot[:, 2] - (p[:, 0] * force[:, 1] - p[:, 1] * force[:, 0])
    single = np.isin(np.round(plan.support_phase(t)),
                     [int(SupportPhase.LEFT), int(SupportPhase.RIGHT)])
    return t, np.where(single, tau, np.nan)


def matched_swing_gain(scenario: Scenario, model, q0: np.ndarray, footsteps, plan
                       ) -> dict:
    """The swing gain [m/m] that best cancels the planned free moment, clipped to
    [0, MAX_SWING_GAIN], with the planned peak |tau_z| [N m] with the arms held and
    with the swing at that gain (a linear prediction)."""
    dt = scenario.control_period
    t_ticks = np.arange(int(np.floor(plan.duration / dt + 1e-9)) + 1) * dt
    t, held = planned_free_moment(scenario, model, q0, footsteps, plan)
    trial = copy.deepcopy(scenario)
    motion = trial.walk.arm_motion
    motion.swing.gain, motion.swing.match_momentum = TRIAL_GAIN, False
    motion.waves, motion.robot_dance, motion.hands = [], False, []
    references = planned_arm_references(trial, model, q0, footsteps, t_ticks)
    _, swung = planned_free_moment(trial, model, q0, footsteps, plan, references)
    share = (swung - held) / TRIAL_GAIN
    rows = np.isfinite(held) & np.isfinite(share)
    gain = float(-held[rows] @ share[rows] / max(share[rows] @ share[rows], 1e-12))
    gain = min(max(gain, 0.0), MAX_SWING_GAIN)
    return dict(gain=gain, planned_peak_held_nm=float(np.abs(held[rows]).max()),
                planned_peak_swing_nm=float(np.abs(held[rows] + gain * share[rows]).max()))


def resolve_swing_gain(scenario: Scenario, model, q0: np.ndarray, footsteps, plan
                       ) -> None:
    """With walk.arm_motion.swing.match_momentum, writes the matched gain into the
    scenario's swing.gain, once: preflight does it (so the run and its metrics carry
    the gain used), and the diagram's builder if nothing did (a gain already there is
    kept). A matched gain of 0 (a plan whose legs need no yaw moment) is kept as 1e-9,
    so that it is not computed again."""
    config = scenario.walk.arm_motion
    if config is None or not config.swing.match_momentum or config.swing.gain > 0:
        return
    gain = matched_swing_gain(scenario, model, q0, footsteps, plan)["gain"]
    config.swing.gain = max(gain, 1e-9)
