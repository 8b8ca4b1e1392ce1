"""Closed-loop ISS simulations and the `drake-walk iss` back end (paper Sec. V)."""

import json

import numpy as np
import pytest

from drake_walk.studies.iss import judge_run, run_iss, run_iss_map
from drake_walk.builders.iss import reference_trajectories, simulate_iss
from drake_walk.common.errors import InputError
from drake_walk.gait.parameters import GaitParameters, natural_frequency
from drake_walk.gait.periodic import periodic_reference

W = natural_frequency(0.687)


def test_reference_trajectories_reproduce_the_paper_references():
    gait = GaitParameters()
    com, velocity, zmp = reference_trajectories(gait, 4.0)
    # Sample off the phase changes (there the ZMP jumps and either side is right).
    t = np.linspace(0.0, 4.0, 4001)[:-1] + 3e-4
    s = periodic_reference(gait, t)
    c = np.array([com.value(x)[:, 0] for x in t])
    v = np.array([velocity.value(x)[:, 0] for x in t])
    p = np.array([zmp.value(x)[:, 0] for x in t])
    np.testing.assert_allclose(c[:, :2], s.com, atol=1e-8)  # Hermite error ~6e-9 m
    np.testing.assert_allclose(c[:, 2], gait.com_height)
    np.testing.assert_allclose(v[:, :2], s.com_velocity, atol=1e-7)
    # Piecewise linear, so exact up to the 1e-9 s nudge of the end samples into their
    # own phase (slope K/t_d = 0.29 m/s: 3e-10 m).
    np.testing.assert_allclose(p, s.zmp, atol=1e-9)


@pytest.fixture(scope="module")
def paper_x_runs():
    return {a: simulate_iss(3.0, 6.6, "x", a, 10.0) for a in (0.0, 0.01, 0.02)}


def test_paper_gains_errors_bounded_settle_and_scale(paper_x_runs):
    base = paper_x_runs[0.0]
    bounds = {}
    for a in (0.01, 0.02):
        run = paper_x_runs[a]
        verdict = judge_run(run, window=2.0)
        assert not run.diverged and verdict.stable
        # Bounded: within a centimetre or two of the reference (|eps| <= 2 cm/s).
        assert verdict.max_com_error_m < 0.01 and verdict.max_zmp_error_m < 0.03
        # Settles: what is not periodic decays by orders of magnitude over the run.
        d = verdict.periodicity_defects_m
        assert d[-1] < 1e-3 * d[0]
        final = run.t > 8.0
        bounds[a] = max(np.abs(run.e_c - base.e_c)[final].max(),
                        np.abs(run.e_p - base.e_p)[final].max())
    # The disturbance-driven ultimate bound doubles with the disturbance (linear loop;
    # 1e-6 integration accuracy leaves < 1 % of slack).
    assert bounds[0.01] > 1e-3
    assert bounds[0.02] / bounds[0.01] == pytest.approx(2.0, rel=0.01)


def test_unstable_pair_diverges():
    run = simulate_iss(6.0, 5.0, "x", 0.01, 10.0)  # k_p > k_c: a real root > 0
    assert run.diverged and run.end_time < 10.0
    assert np.all(np.isfinite(run.e_c)) and np.all(np.isfinite(run.e_p))
    assert not judge_run(run, window=2.0).stable


def test_unstable_slow_growth_is_judged_unstable():
    # k_c < k_p by a little: one root ~ +0.25 1/s, no blow-up within 8 s.
    run = simulate_iss(0.5, 0.25, "x", 0.01, 8.0)
    verdict = judge_run(run, window=2.0)
    assert not run.diverged and not verdict.stable
    assert verdict.periodicity_defects_m[-1] > verdict.periodicity_defects_m[-2]


def test_run_iss_writes_all_keys(tmp_path):
    out = tmp_path / "iss"
    m = run_iss(1.8, 3.8, axis="y", disturbance=0.01, out_dir=out, duration=6.0)
    assert sorted(p.name for p in out.iterdir() if not p.name.startswith(".")) == ["errors.png", "lyapunov.png",
                                                    "metrics.json"]
    data = json.loads((out / "metrics.json").read_text())
    for key in ("stable", "theorem_conditions_hold", "remark1_conditions_hold",
                "lyapunov_conditions_hold", "eigenvalues", "max_zmp_error_m",
                "max_com_error_m", "ultimate_bound_m", "disturbance_amplitude_m_per_s",
                "ultimate_bound_per_disturbance_s", "disturbance_ultimate_bound_m",
                "k_p", "k_c", "omega_n", "axis"):
        assert key in data, key
    assert data == json.loads(json.dumps(m))
    assert data["stable"] is True and data["axis"] == "y"
    assert data["theorem_conditions_hold"] and data["remark1_conditions_hold"]
    assert data["omega_n"] == pytest.approx(W)
    ev = np.array(data["eigenvalues"])
    assert ev.shape == (2, 2) and np.all(ev[:, 0] < 0)
    assert data["ultimate_bound_per_disturbance_s"] == pytest.approx(
        data["ultimate_bound_m"] / 0.01)
    assert "NaN" not in (out / "metrics.json").read_text()


def test_run_iss_unstable_pair_reports_divergence(tmp_path):
    # k_p > k_c with a root at +2.0 1/s: the error passes 1 m within the run.
    m = run_iss(7.0, 3.0, axis="x", out_dir=tmp_path / "bad", duration=6.0)
    assert m["stable"] is False and m["diverged"] is True
    assert m["exactly_stable"] is False
    text = (tmp_path / "bad" / "metrics.json").read_text()
    assert "NaN" not in text and "Infinity" not in text
    assert max(np.array(m["eigenvalues"])[:, 0]) > 0


@pytest.mark.parametrize("kwargs, match", [
    (dict(k_p=float("nan"), k_c=6.6), "k_p"),
    (dict(k_p=3.0, k_c=float("inf")), "k_c"),
    (dict(k_p=3.0, k_c=6.6, axis="z"), "axis"),
    (dict(k_p=3.0, k_c=6.6, disturbance=-0.01), "disturbance"),
    (dict(k_p=0.0, k_c=6.6), "k_p = 0"),
    (dict(k_p=3.0, k_c=6.6, duration=2.0), "duration"),
])
def test_run_iss_bad_input(tmp_path, kwargs, match):
    with pytest.raises(InputError, match=match):
        run_iss(out_dir=tmp_path / "x", **kwargs)
    assert not (tmp_path / "x").exists()


def test_run_iss_map_tiny_grid(tmp_path):
    out = tmp_path / "map"
    # 2 x 2: (k_p, k_c) in {1, 5} x {2, 6}: (1, 2) stable outside Remark 1, (5, 2)
    # unstable, (1, 6) inside Remark 1, (5, 6) stable with k_p > omega_n.
    s = run_iss_map(out, k_p_range=(1.0, 5.0), k_c_range=(2.0, 6.0), grid=(2, 2),
                    duration=6.0, workers=1)
    assert sorted(p.name for p in out.iterdir() if not p.name.startswith(".")) == ["map.json", "map.png"]
    data = json.loads((out / "map.json").read_text())
    assert data["counts"]["simulated"] == 4
    outcome = {(p["k_p"], p["k_c"]): p["simulated_stable"] for p in data["points"]}
    assert outcome == {(1.0, 2.0): True, (5.0, 2.0): False, (1.0, 6.0): True,
                       (5.0, 6.0): True}
    assert data["counts"]["simulation_disagrees_with_exact"] == 0
    assert data["counts"]["stable_outside_remark1"] == 2
    assert set(data["regions"]) >= {"exact", "theorem_eq32", "remark1", "lyapunov_eq38"}
    assert s["omega_n"] == pytest.approx(W)
    with pytest.raises(InputError, match="grid"):
        run_iss_map(tmp_path / "m2", grid=(0, 3))
