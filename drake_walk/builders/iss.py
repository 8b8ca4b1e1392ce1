"""The walking controller around the rolling-sphere model (paper Sec. V), as a diagram.

The paper's periodic walking references (Eq. 4-13), the walking controller (Eq. 31)
and the simplified biped (Eq. 30, with the ZMP sensor of
`drake_walk.systems.SimplifiedBipedPlant`) under a bounded velocity disturbance
eps(t) = a sin(w t): `build_iss_diagram` and `simulate_iss`. The stability study that
runs it over gains is drake_walk.studies.iss.
"""

import math
from dataclasses import dataclass
import numpy as np
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator, SimulatorConfig
from pydrake.systems.framework import DiagramBuilder, EventStatus
from pydrake.systems.primitives import LogVectorOutput, Sine, TrajectorySource
from pydrake.trajectories import PiecewisePolynomial
from drake_walk.common.errors import InputError, SimulationFailed
from drake_walk.gait.parameters import GaitParameters, natural_frequency
from drake_walk.gait.periodic import periodic_reference
from drake_walk.systems.simplified_biped import SimplifiedBipedPlant
from drake_walk.systems.walking_controller import WalkingController


AXES = ("x", "y")


PAPER_GAINS = {"x": (3.0, 6.6), "y": (1.8, 3.8)}  # (k_p, k_c) of paper Sec. VI


DIVERGENCE_LIMIT_M = 1.0  # an error beyond this [m] ends the simulation: diverged


ZMP_SENSOR_BANDWIDTH = 200.0  # w_f [rad/s] of the plant's ZMP sensor


DISTURBANCE_CYCLES_PER_STEP = 1  # n: eps = a sin(2 pi n t / T), w = 2 pi n / T [rad/s]


# The ZMP sensor adds a fast real pole near -(2 w_f + k_p w_f^2 / omega_n^2) (about
# -9000 1/s with the paper's x gains): the loop is stiff, so an L-stable implicit scheme.
# accuracy 1e-6 resolves the fast transient after each ZMP jump well enough that the
# disturbance-driven error scales linearly to ~0.2 %; the map only needs the verdict.
SIMULATOR_CONFIG = SimulatorConfig(integration_scheme="radau3", accuracy=1e-6,
                                   max_step_size=0.01)


def disturbance_frequency(gait: GaitParameters, cycles: int) -> float:
    """w = 2 pi n / T [rad/s]: n whole disturbance cycles per step period."""
    return 2 * math.pi * cycles / gait.step_period


def log_period(gait: GaitParameters, target: float = 0.004) -> float:
    """A log period near `target` [s] that divides the step period T (every period is
    sampled at the same phases) and whose samples stay >= 0.25 period away from the ZMP
    jumps at t_d and T - t_d (a sample exactly at a jump would see either side)."""
    T, t_d = gait.step_period, gait.double_support_change_time
    n = max(1, round(T / target))
    while abs(t_d * n / T - round(t_d * n / T)) < 0.25:
        n += 1
    return T / n


def phase_change_times(gait: GaitParameters, duration: float):
    """The times kT, kT + t_d, kT + T - t_d in [0, duration) [s]: where the reference ZMP
    jumps and the CoM acceleration is discontinuous."""
    T, t_d = gait.step_period, gait.double_support_change_time
    periods = int(math.ceil(duration / T)) + 1
    return [b for b in sorted(k * T + o for k in range(periods) for o in (0.0, t_d, T - t_d))
            if b < duration]


def reference_trajectories(gait: GaitParameters, duration: float, axes=AXES,
                           sample_step: float = 0.02):
    """The paper's periodic references (Eq. 4-13) on [0, duration] as PiecewisePolynomials.

    Returns (com, com_velocity, zmp): com (x, y, c_z) [m] and com_velocity (x, y, 0)
    [m/s] are cubic Hermite interpolants of `gait.periodic_reference` (values and exact
    derivatives) at knots no more than `sample_step` apart; zmp (x, y) [m] is piecewise
    linear, which is exact. Knots include every phase change (kT, kT + t_d, kT + T - t_d),
    and segments are joined without continuity, so the ZMP jumps of Fig. 2-3 are kept
    exactly. The interpolation error is ~ sample_step^4 omega_n^4 |c| / 384 (below 1e-10 m
    at 0.02 s). Axes not in `axes` hold zero.
    """
    gait.validate()
    T = gait.step_period
    mask = np.array([a in axes for a in AXES], dtype=float)
    end = (int(math.ceil(duration / T)) + 1) * T
    breaks = phase_change_times(gait, end) + [end]
    tiny = 1e-9 * T
    com = velocity = zmp = None
    for a, b in zip(breaks[:-1], breaks[1:]):
        n = max(2, int(math.ceil((b - a) / sample_step)) + 1)
        t = np.linspace(a, b, n)
        t_eval = t.copy()
        # Both ends just inside the segment, so that round-off in kT + t_d cannot put an
        # end sample into the neighbouring phase.
        t_eval[0] = a + tiny
        t_eval[-1] = b - tiny
        s = periodic_reference(gait, t_eval)
        z = np.zeros((1, n))
        c = np.vstack([mask[:, None] * s.com.T, np.full((1, n), gait.com_height)])
        v = np.vstack([mask[:, None] * s.com_velocity.T, z])
        acc = np.vstack([mask[:, None] * s.com_acceleration.T, z])
        pieces = (PiecewisePolynomial.CubicHermite(t, c, v),
                  PiecewisePolynomial.CubicHermite(t, v, acc),
                  PiecewisePolynomial.FirstOrderHold(t, mask[:, None] * s.zmp.T))
        if com is None:
            com, velocity, zmp = pieces
        else:
            com.ConcatenateInTime(pieces[0])
            velocity.ConcatenateInTime(pieces[1])
            zmp.ConcatenateInTime(pieces[2])
    return com, velocity, zmp


@dataclass
class IssRun:
    """One simulated run of one axis (arrays over the logged times)."""

    t: np.ndarray  # [s]
    e_c: np.ndarray  # c^d - c [m]
    e_p: np.ndarray  # p^d - p_m [m] (measured ZMP)
    disturbance: np.ndarray  # eps [m/s]
    diverged: bool  # an error passed DIVERGENCE_LIMIT_M and the run was stopped
    end_time: float  # [s]


def check_finite(name, value):
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)) \
            or not math.isfinite(value):
        raise InputError(f"{name} = {value!r}: must be a finite number")
    return float(value)


def validate_iss_inputs(k_p, k_c, axis, disturbance, duration, cycles):
    k_p = check_finite("k_p", k_p)
    k_c = check_finite("k_c", k_c)
    if axis not in AXES:
        raise InputError(f"axis = {axis!r}: must be one of 'x', 'y'")
    disturbance = check_finite("disturbance", disturbance)
    if disturbance < 0:
        raise InputError(f"disturbance = {disturbance!r}: must be >= 0 m/s")
    duration = check_finite("duration", duration)
    if duration <= 0:
        raise InputError(f"duration = {duration!r}: must be > 0 s")
    if isinstance(cycles, bool) or not isinstance(cycles, (int, np.integer)) or cycles < 1:
        raise InputError(
            f"disturbance_cycles_per_step = {cycles!r}: must be an integer >= 1")
    if k_p == 0:
        raise InputError(
            "k_p = 0: the ISS model (Eq. 36) needs ZMP feedback k_p != 0; the valid "
            "region is 0 < k_p < k_c")
    return k_p, k_c, disturbance, duration, int(cycles)


def build_iss_diagram(k_p, k_c, axis="x", disturbance=0.01, duration=10.0, gait=None,
                      servo_bandwidth=None, zmp_sensor_bandwidth=ZMP_SENSOR_BANDWIDTH,
                      disturbance_cycles_per_step=DISTURBANCE_CYCLES_PER_STEP,
                      validate=False):
    """The closed loop of paper Fig. 4 for one axis (the other axis holds zero).

    Returns (diagram, handles): handles "com_desired_source", "com_velocity_desired_source",
    "zmp_desired_source" (TrajectorySources of `reference_trajectories`), "controller",
    "plant", "disturbance" (a Sine: eps = disturbance sin(2 pi n t / T) on `axis`, n =
    disturbance_cycles_per_step) and the loggers "com_desired_log", "zmp_desired_log", "com_log", "zmp_log",
    "disturbance_log". Both axes get the gains (k_p, k_c).
    """
    gait = GaitParameters() if gait is None else gait
    omega_n = natural_frequency(gait.com_height)
    i = AXES.index(axis)
    builder = DiagramBuilder()
    handles = {}
    for name, trajectory in zip(
            ("com_desired", "com_velocity_desired", "zmp_desired"),
            reference_trajectories(gait, duration, axes=(axis,))):
        handles[f"{name}_source"] = builder.AddNamedSystem(
            f"{name}_source", TrajectorySource(trajectory))
    controller = builder.AddNamedSystem(
        "walking_controller",
        WalkingController([k_p, k_p], [k_c, k_c], omega_n, validate=validate))
    plant = builder.AddNamedSystem(
        "simplified_biped",
        SimplifiedBipedPlant(omega_n, servo_bandwidth=servo_bandwidth,
                             zmp_sensor_bandwidth=zmp_sensor_bandwidth,
                             com_height=gait.com_height))
    amplitude = np.zeros(2)
    amplitude[i] = disturbance
    source = builder.AddNamedSystem(
        "disturbance", Sine(amplitude, np.full(2, disturbance_frequency(
            gait, disturbance_cycles_per_step)), np.zeros(2)))
    for name in ("com_desired", "com_velocity_desired", "zmp_desired"):
        builder.Connect(handles[f"{name}_source"].get_output_port(),
                        controller.GetInputPort(name))
    builder.Connect(plant.GetOutputPort("com"), controller.GetInputPort("com_measured"))
    builder.Connect(plant.GetOutputPort("zmp"), controller.GetInputPort("zmp_measured"))
    builder.Connect(controller.GetOutputPort("com_velocity_command"),
                    plant.GetInputPort("com_velocity_command"))
    builder.Connect(source.GetOutputPort("y0"), plant.GetInputPort("disturbance"))
    handles.update(controller=controller, plant=plant, disturbance=source)
    for name, port in (("com_desired", handles["com_desired_source"].get_output_port()),
                       ("zmp_desired", handles["zmp_desired_source"].get_output_port()),
                       ("com", plant.GetOutputPort("com")),
                       ("zmp", plant.GetOutputPort("zmp")),
                       ("disturbance", source.GetOutputPort("y0"))):
        logger = LogVectorOutput(port, builder, log_period(gait))
        logger.set_name(f"{name}_log")
        handles[f"{name}_log"] = logger
    diagram = builder.Build()
    diagram.set_name(f"iss_{axis}")
    return diagram, handles


def simulate_iss(k_p, k_c, axis="x", disturbance=0.01, duration=10.0, gait=None,
                 servo_bandwidth=None, zmp_sensor_bandwidth=ZMP_SENSOR_BANDWIDTH,
                 disturbance_cycles_per_step=DISTURBANCE_CYCLES_PER_STEP, validate=False,
                 simulator_config=None) -> IssRun:
    """Simulates `build_iss_diagram` from the reference's initial state (zero error); stops
    early (diverged) once |e_c| or |e_p| exceeds DIVERGENCE_LIMIT_M."""
    k_p, k_c, disturbance, duration, cycles = validate_iss_inputs(
        k_p, k_c, axis, disturbance, duration, disturbance_cycles_per_step)
    gait = GaitParameters() if gait is None else gait
    diagram, h = build_iss_diagram(
        k_p, k_c, axis, disturbance, duration, gait, servo_bandwidth,
        zmp_sensor_bandwidth, cycles, validate=validate)
    i = AXES.index(axis)
    simulator = Simulator(diagram)
    ApplySimulatorConfig(SIMULATOR_CONFIG if simulator_config is None else simulator_config,
                         simulator)
    root = simulator.get_mutable_context()
    plant = h["plant"]
    com_source, zmp_source = h["com_desired_source"], h["zmp_desired_source"]
    start = periodic_reference(gait, np.array([0.0]))
    mask = np.zeros(2)
    mask[i] = 1.0
    plant.SetInitialState(plant.GetMyMutableContextFromRoot(root),
                          mask * start.com[0], mask * start.com_velocity[0])

    def monitor(context):
        pc = plant.GetMyContextFromRoot(context)
        e_c = com_source.get_output_port().Eval(com_source.GetMyContextFromRoot(context))[i] \
            - plant.GetOutputPort("com").Eval(pc)[i]
        e_p = zmp_source.get_output_port().Eval(zmp_source.GetMyContextFromRoot(context))[i] \
            - plant.GetOutputPort("zmp").Eval(pc)[i]
        if not (abs(e_c) < DIVERGENCE_LIMIT_M and abs(e_p) < DIVERGENCE_LIMIT_M):
            return EventStatus.ReachedTermination(diagram, "error diverged")
        return EventStatus.Succeeded()

    simulator.set_monitor(monitor)
    simulator.Initialize()
    # Advance phase by phase: the integrator never steps across a ZMP-reference jump.
    diverged = False
    for stop in [b for b in phase_change_times(gait, duration) if b > 0] + [duration]:
        try:
            status = simulator.AdvanceTo(min(stop, duration))
        except RuntimeError as e:  # the integrator gave up (gains far too stiff)
            raise SimulationFailed(simulator.get_context().get_time(), e) from e
        if status.reason() == status.ReturnReason.kReachedTerminationCondition:
            diverged = True
            break

    def log(name):
        return h[f"{name}_log"].FindLog(root)

    t = log("com").sample_times()
    e_c = log("com_desired").data()[i] - log("com").data()[i]
    e_p = log("zmp_desired").data()[i] - log("zmp").data()[i]
    eps = log("disturbance").data()[i]
    # Clip what the monitor let through between log samples (no inf/NaN downstream).
    lim = DIVERGENCE_LIMIT_M
    e_c = np.clip(np.nan_to_num(e_c, nan=lim, posinf=lim, neginf=-lim), -lim, lim)
    e_p = np.clip(np.nan_to_num(e_p, nan=lim, posinf=lim, neginf=-lim), -lim, lim)
    return IssRun(t=t, e_c=e_c, e_p=e_p, disturbance=eps, diverged=bool(diverged),
                  end_time=float(root.get_time()))


