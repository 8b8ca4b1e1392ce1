"""The walking controller (paper Eq. 31) and the algebra of its stability (Eq. 32-38)."""

import warnings

import numpy as np
import pytest
from numpy.testing import assert_allclose
from pydrake.systems.framework import DiagramBuilder

from drake_walk.control.gains import (
    GainConditionWarning,
    check_gains,
    control_input,
    error_dynamics_eigenvalues,
    error_dynamics_matrix,
    exactly_stable,
    lyapunov_conditions_hold,
    lyapunov_function,
    remark1_conditions_hold,
    theorem_conditions_hold,
)
from drake_walk.common.errors import InputError
from drake_walk.systems.simplified_biped import SimplifiedBipedPlant
from drake_walk.systems.walking_controller import WalkingController

W = np.sqrt(9.81 / 0.687)  # omega_n of the paper, 3.7788 rad/s
PAPER = {"x": (3.0, 6.6), "y": (1.8, 3.8)}


def _controller_output(system, values):
    context = system.CreateDefaultContext()
    for name, value in values.items():
        system.GetInputPort(name).FixValue(context, np.asarray(value, dtype=float))
    return system.GetOutputPort("com_velocity_command").Eval(context)


INPUTS = dict(com_desired=[0.10, 0.05, 0.687], com_velocity_desired=[0.2, -0.1, 0.0],
              zmp_desired=[0.12, 0.09], com_measured=[0.08, 0.06, 0.7],
              zmp_measured=[0.15, 0.07])


def test_control_law_on_every_input():
    k_p, k_c = np.array([3.0, 1.8]), np.array([6.6, 3.8])
    u = _controller_output(WalkingController(k_p, k_c, W), INPUTS)
    # By hand: u = cdot^d - k_p (p^d - p) + k_c (c^d - c).
    expected = [0.2 - 3.0 * (0.12 - 0.15) + 6.6 * (0.10 - 0.08),
                -0.1 - 1.8 * (0.09 - 0.07) + 3.8 * (0.05 - 0.06)]
    assert_allclose(u, expected, rtol=0, atol=1e-14)
    assert_allclose(control_input(INPUTS["com_desired"][:2], INPUTS["com_velocity_desired"][:2],
                                  INPUTS["zmp_desired"], INPUTS["com_measured"][:2],
                                  INPUTS["zmp_measured"], k_p, k_c), expected, atol=1e-14)
    # Each input moves the output with its own sign (the ZMP term is negative feedback).
    for name, index, slope in (("com_desired", 0, 6.6), ("com_measured", 0, -6.6),
                               ("zmp_desired", 1, -1.8), ("zmp_measured", 1, 1.8),
                               ("com_velocity_desired", 0, 1.0)):
        bumped = {k: list(v) for k, v in INPUTS.items()}
        bumped[name][index] += 0.01
        du = _controller_output(WalkingController(k_p, k_c, W), bumped) - expected
        axis = index if name != "com_velocity_desired" else 0
        assert_allclose(du[axis], slope * 0.01, atol=1e-12)
        assert_allclose(du[1 - axis], 0.0, atol=1e-12)


def test_ports_names_sizes_and_name():
    c = WalkingController([3.0, 1.8], [6.6, 3.8], W)
    assert c.get_name() == "walking_controller"
    assert [(c.get_input_port(i).get_name(), c.get_input_port(i).size())
            for i in range(c.num_input_ports())] == [
        ("com_desired", 3), ("com_velocity_desired", 3), ("zmp_desired", 2),
        ("com_measured", 3), ("zmp_measured", 2)]
    assert [(c.get_output_port(i).get_name(), c.get_output_port(i).size())
            for i in range(c.num_output_ports())] == [("com_velocity_command", 2)]
    assert c.num_continuous_states() == 0 and c.num_discrete_state_groups() == 0
    assert ".. pydrake_system::" in WalkingController.__doc__


def test_feedforward_only_baseline():
    c = WalkingController(0.0, 0.0, W, feedforward_only=True)
    assert_allclose(_controller_output(c, INPUTS), [0.2, -0.1], atol=0)
    # Narrow prerequisites: only the desired velocity feeds through.
    assert c.HasDirectFeedthrough(1, 0)
    for i in (0, 2, 3, 4):
        assert not c.HasDirectFeedthrough(i, 0)
    with pytest.raises(InputError, match="feedforward_only"):
        WalkingController(1.0, 2.0, W, feedforward_only=True)
    with pytest.raises(InputError, match="unstable"):
        WalkingController(0.0, 0.0, W)  # zero gains without the flag


def test_error_dynamics_matrix_from_a_numerical_linearisation():
    """Build A independently: simulate-free finite differences of the ideal closed loop
    written as edot_c = cdot^d - cdot with u from `control_input`, and the ZMP error
    e_p = e_c - eddot_c / omega_n^2 solved for edot_p."""
    k_p, k_c = 3.0, 6.6
    A = error_dynamics_matrix(k_p, k_c, W)

    def f(x):
        e_c, e_p = x
        # Plant (30) with eps = 0 and references at zero: cdot = u, u from Eq. (31)
        # with c = -e_c, p = -e_p.
        u = control_input(0.0, 0.0, 0.0, -e_c, -e_p, k_p, k_c)
        edot_c = -u
        # d/dt of (34): k_p edot_p = eddot_c + k_c edot_c, eddot_c = w^2 (e_c - e_p) (33).
        edot_p = (W ** 2 * (e_c - e_p) + k_c * edot_c) / k_p
        return np.array([edot_c, edot_p])

    h = 1e-6
    J = np.column_stack([(f(np.eye(2)[j] * h) - f(-np.eye(2)[j] * h)) / (2 * h)
                         for j in range(2)])
    assert_allclose(A, J, rtol=1e-8, atol=1e-8)
    ev = error_dynamics_eigenvalues(k_p, k_c, W)
    assert_allclose(np.sort_complex(ev), np.sort_complex(np.linalg.eigvals(J)), rtol=1e-8)
    # Closed form: s^2 + (w^2/k_p) s + w^2 (k_c - k_p)/k_p.
    assert_allclose(np.sort_complex(ev),
                    np.sort_complex(np.roots([1, W ** 2 / k_p, W ** 2 * (k_c - k_p) / k_p])),
                    rtol=1e-10)


def test_eigenvalues_match_the_drake_closed_loop():
    """The controller + plant in Drake, linearised by finite differences of
    CalcTimeDerivatives: its two slow poles tend to the analytic ones as the ZMP sensor
    bandwidth grows (the sensor perturbs them by O(1/w_f))."""
    from drake_walk.studies.iss import closed_loop_eigenvalues
    k_p, k_c = PAPER["x"]
    exact = error_dynamics_eigenvalues(k_p, k_c, W)
    gaps = []
    for w_f in (200.0, 2000.0, 20000.0):
        ev = closed_loop_eigenvalues(k_p, k_c, W, zmp_sensor_bandwidth=w_f)
        slow = np.sort_complex(ev[np.argsort(np.abs(ev))[:2]])
        gaps.append(np.max(np.abs(slow - np.sort_complex(exact))))
        assert np.max(np.abs(ev)) > 10 * np.max(np.abs(exact))  # one fast sensor pole
    assert gaps[0] < 0.2 and gaps[-1] < 2e-3
    assert gaps[0] > gaps[1] > gaps[2]  # converges
    # A finite servo bandwidth adds a pole and keeps the slow pair close.
    ev = closed_loop_eigenvalues(k_p, k_c, W, servo_bandwidth=500.0,
                                 zmp_sensor_bandwidth=2000.0)
    assert ev.size == 4 and np.all(ev.real < 0)


def test_exact_region_is_0_lt_kp_lt_kc():
    for k_p, k_c, stable in ((3.0, 6.6, True), (1.8, 3.8, True), (1.0, 2.0, True),
                             (5.0, 8.0, True), (6.0, 5.0, False), (-0.5, 3.0, False),
                             (2.0, 2.0, False), (0.0, 5.0, False)):
        assert exactly_stable(k_p, k_c, W) is stable, (k_p, k_c)
    with pytest.raises(InputError, match="k_p = 0"):
        error_dynamics_matrix(0.0, 5.0, W)


def test_paper_gains_satisfy_remark1_and_eq32_but_x_not_the_lyapunov_proof():
    for axis, (k_p, k_c) in PAPER.items():
        assert remark1_conditions_hold(k_p, k_c, W), axis
        assert theorem_conditions_hold(k_p, k_c, W), axis
        assert exactly_stable(k_p, k_c, W), axis
    # Eq. (38)'s e_p^2 coefficient needs k_p k_c < w^2 = 14.28: 3.0 * 6.6 = 19.8 fails,
    # 1.8 * 3.8 = 6.84 holds.
    assert not lyapunov_conditions_hold(*PAPER["x"], W)
    assert lyapunov_conditions_hold(*PAPER["y"], W)


def test_eq32_supremum_is_omega_n():
    from drake_walk.control.gains import eq32_kp_bound
    # Any k_p < w is reachable with small beta, gamma; k_p >= w never is.
    assert eq32_kp_bound(W, 1e-3, 1e-3) > W - 1e-5
    betas = np.linspace(1e-6, W * 0.999, 200)
    gammas = np.sqrt((W ** 2 - betas ** 2) / W) * 0.999
    assert np.all(eq32_kp_bound(W, betas, 1e-6) < W)
    assert np.all(eq32_kp_bound(W, betas, gammas) > 0)
    assert theorem_conditions_hold(W - 1e-6, W + 1, W)
    assert not theorem_conditions_hold(W, W + 1, W)
    assert not theorem_conditions_hold(1.0, W, W)


def test_lyapunov_derivative_identity_of_eq38():
    """V-dot along (35)-(36) equals the paper's expansion before its bound (38)."""
    rng = np.random.default_rng(0)
    k_p, k_c = 1.8, 3.8
    A = error_dynamics_matrix(k_p, k_c, W)
    for _ in range(20):
        e_c, e_p, eps, deps = rng.normal(size=4)
        x = np.array([e_c, e_p])
        xdot = A @ x + np.array([-eps, (deps - k_c * eps) / k_p])
        P = np.diag([k_c ** 2 - W ** 2, k_p ** 2])
        vdot = x @ P @ xdot
        paper = (-k_c * (k_c ** 2 - W ** 2) * e_c ** 2 - k_p * (W ** 2 - k_p * k_c) * e_p ** 2
                 - (k_c ** 2 - W ** 2) * e_c * eps + k_p * e_p * deps - k_p * k_c * e_p * eps)
        assert_allclose(vdot, paper, rtol=1e-10)
        assert_allclose(lyapunov_function(e_c, e_p, k_p, k_c, W), 0.5 * x @ P @ x)


def test_check_gains_raises_for_unstable_and_warns_outside_remark1():
    with pytest.raises(InputError, match=r"axis y .*unstable.*0 < k_p < k_c"):
        check_gains(6.0, 5.0, W, axis="y")
    with pytest.raises(InputError, match="finite"):
        check_gains(float("nan"), 5.0, W)
    assert check_gains(*PAPER["x"], W) == [] and check_gains(*PAPER["y"], W) == []
    # Stable (0 < 1 < 2) but k_c < omega_n: outside Remark 1.
    assert exactly_stable(1.0, 2.0, W) and not remark1_conditions_hold(1.0, 2.0, W)
    messages = check_gains(1.0, 2.0, W, axis="x")
    assert len(messages) == 1 and "Remark 1" in messages[0]
    with pytest.warns(GainConditionWarning, match="axis y"):
        WalkingController([3.0, 1.0], [6.6, 2.0], W)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        WalkingController([3.0, 1.8], [6.6, 3.8], W)  # the paper's gains: no warning
    with pytest.raises(InputError, match="axis x"):
        WalkingController([6.0, 1.8], [5.0, 3.8], W)
    WalkingController([6.0, 1.8], [5.0, 3.8], W, validate=False)  # allowed, for iss


def test_plant_ports_and_no_direct_feedthrough():
    plant = SimplifiedBipedPlant(W)
    assert plant.get_name() == "simplified_biped"
    assert [plant.get_input_port(i).get_name() for i in range(2)] == [
        "com_velocity_command", "disturbance"]
    assert [(plant.get_output_port(i).get_name(), plant.get_output_port(i).size())
            for i in range(2)] == [("com", 3), ("zmp", 2)]
    for i in range(2):
        for o in range(2):
            assert not plant.HasDirectFeedthrough(i, o)
    assert SimplifiedBipedPlant(W, servo_bandwidth=50.0).num_continuous_states() == 8
    with pytest.raises(InputError, match="servo_bandwidth"):
        SimplifiedBipedPlant(W, servo_bandwidth=-1.0)
    # The closed loop builds: no algebraic loop.
    builder = DiagramBuilder()
    c = builder.AddNamedSystem("walking_controller", WalkingController(3.0, 6.6, W))
    p = builder.AddNamedSystem("simplified_biped", plant)
    builder.Connect(p.GetOutputPort("com"), c.GetInputPort("com_measured"))
    builder.Connect(p.GetOutputPort("zmp"), c.GetInputPort("zmp_measured"))
    builder.Connect(c.GetOutputPort("com_velocity_command"),
                    p.GetInputPort("com_velocity_command"))
    diagram = builder.Build()
    ctx = diagram.CreateDefaultContext()
    for name, size in (("com_desired", 3), ("com_velocity_desired", 3), ("zmp_desired", 2)):
        c.GetInputPort(name).FixValue(c.GetMyMutableContextFromRoot(ctx), np.zeros(size))
    p.GetInputPort("disturbance").FixValue(p.GetMyMutableContextFromRoot(ctx), np.zeros(2))
    diagram.CalcTimeDerivatives(ctx, diagram.AllocateTimeDerivatives())


def test_plant_zmp_is_the_rolling_sphere_zmp_in_steady_acceleration():
    """With the sensor state on the trajectory c = a t^2 / 2, the measured ZMP is
    c - a/omega_n^2 delayed by the sensor lag: check the ZMP equation (Eq. 1-2)."""
    w_f = 200.0
    plant = SimplifiedBipedPlant(W, zmp_sensor_bandwidth=w_f)
    ctx = plant.CreateDefaultContext()
    a = np.array([0.5, -0.3])
    c, v = np.array([0.1, 0.02]), np.array([0.2, 0.1])
    # Steady state of F(s) = w^2/(s+w)^2 on c(t) = c + v t + a t^2/2 at t = 0:
    # q = c - (2/w) v + (3/w^2) a, qdot = v - (2/w) a, qddot = a.
    q, qdot = c - 2 * v / w_f + 3 * a / w_f ** 2, v - 2 * a / w_f
    ctx.SetContinuousState(np.concatenate([c, q, qdot]))
    zmp = plant.GetOutputPort("zmp").Eval(ctx)
    assert_allclose(zmp, q - a / W ** 2, atol=1e-12)
    assert_allclose(plant.GetOutputPort("com").Eval(ctx), [0.1, 0.02, 9.81 / W ** 2])
