"""The dance (paper Sec. VI, first experiment): arm motions, their source, the closed loop.

Three layers: arm_motion and DanceConfig (pure), ArmDanceSource (one system), and the
closed-loop dance simulated in Drake (a short one here, the paper's 12 s under -m slow),
judged on the CoM and ZMP measured from the plant's true state and contact forces.
"""

import json
import math
import shutil

import numpy as np
import pytest
from humanoid_model import (
    ARM_JOINT_NAMES,
    ARM_LAYOUT,
    DANCE_WAVES,
    LIMB_NAMES,
    MIRRORED_JOINTS,
    make_humanoid_plant,
    nominal_posture,
)
from numpy.testing import assert_allclose

from drake_walk.runs.dance import run_dance
from drake_walk.cli import main
from drake_walk.config.dance import DanceConfig
from drake_walk.dance.arm_waves import ArmJointWave, arm_motion, envelope
from drake_walk.common.errors import InputError
from drake_walk.config.scenario import Scenario
from drake_walk.systems.arm_dance_source import ArmDanceSource

NOMINAL_ARMS = np.concatenate([[0.1, 0.12, 0.0, -0.5, 0.0, 0.0],
                               [0.1, -0.12, 0.0, -0.5, 0.0, 0.0]])

LOG_KEYS = ("t", "q", "v", "position_names", "com_desired", "com_measured",
            "zmp_measured", "arm_positions_desired")
METRICS_KEYS = ("model_file", "com_max_horizontal_deviation_m", "zmp_max_deviation_m",
                "sim_time_s", "wall_time_s", "real_time_factor", "scenario")


# ----- arm_motion and DanceConfig (pure) --------------------------------------------

def test_arm_motion_starts_and_ends_at_rest():
    config = DanceConfig()
    end = config.start_time + config.duration
    t = np.concatenate([np.linspace(0.0, config.start_time, 11),
                        np.linspace(end, end + 2.0, 11)])
    positions, velocities = arm_motion(config, config.waves_for(DANCE_WAVES), ARM_LAYOUT, NOMINAL_ARMS, t)
    assert positions.shape == velocities.shape == (len(t), 12)
    assert_allclose(positions, np.tile(NOMINAL_ARMS, (len(t), 1)), rtol=0, atol=1e-15)
    assert_allclose(velocities, 0.0, rtol=0, atol=1e-15)


def test_arm_motion_velocity_is_the_derivative_of_position():
    config = DanceConfig()
    t = np.linspace(0.0, config.start_time + config.duration + 0.5, 3001)
    h = 1e-6
    positions_ahead, _ = arm_motion(config, config.waves_for(DANCE_WAVES), ARM_LAYOUT, NOMINAL_ARMS, t + h)
    positions_behind, _ = arm_motion(config, config.waves_for(DANCE_WAVES), ARM_LAYOUT, NOMINAL_ARMS, t - h)
    _, velocities = arm_motion(config, config.waves_for(DANCE_WAVES), ARM_LAYOUT, NOMINAL_ARMS, t)
    # Central differences: truncation h^2/6 |q'''| < 1e-10 for these rad/s^3 sizes, and
    # round-off 1e-16 / h = 1e-10; the quintic envelope is C2, so kinks do not arise.
    assert_allclose(velocities, (positions_ahead - positions_behind) / (2 * h),
                    rtol=0, atol=1e-6)
    assert np.abs(velocities).max() > 1.0  # it does move


def test_arm_motion_amplitude_and_mirroring():
    config = DanceConfig()
    t = np.linspace(0.0, config.start_time + config.duration, 5001)
    positions, _ = arm_motion(config, config.waves_for(DANCE_WAVES), ARM_LAYOUT, NOMINAL_ARMS, t)
    deviation = positions - NOMINAL_ARMS
    # The default dance moves the shoulders and elbows by up to 1 rad, no more.
    assert np.abs(deviation).max() <= 1.0 + 1e-12
    assert np.abs(deviation).max() > 0.9
    for j, name in enumerate(ARM_JOINT_NAMES):
        sign = -1.0 if name in MIRRORED_JOINTS else 1.0
        assert_allclose(deviation[:, 6 + j], sign * deviation[:, j], atol=1e-15,
                        err_msg=name)


def test_arm_motion_of_one_wave():
    # One joint, full envelope in the middle: q = nominal + offset + a sin(w t + phase).
    wave = ArmJointWave("elbow", offset=-0.2, amplitude=0.3, period=1.5, phase=0.4)
    config = DanceConfig(start_time=0.5, duration=10.0, ramp_time=1.0, waves=[wave])
    t = np.array([3.0, 4.2, 6.9])
    positions, velocities = arm_motion(config, config.waves_for(DANCE_WAVES), ARM_LAYOUT, NOMINAL_ARMS, t)
    tau = t - config.start_time
    w = 2 * math.pi / wave.period
    elbow = ARM_JOINT_NAMES.index("elbow")
    for column in (elbow, 6 + elbow):
        assert_allclose(positions[:, column],
                        NOMINAL_ARMS[column] - 0.2 + 0.3 * np.sin(w * tau + 0.4),
                        atol=1e-14)
        assert_allclose(velocities[:, column], 0.3 * w * np.cos(w * tau + 0.4),
                        atol=1e-13)
    others = [c for c in range(12) if c not in (elbow, 6 + elbow)]
    assert_allclose(positions[:, others], np.tile(NOMINAL_ARMS[others], (3, 1)))


def test_envelope_eases_in_and_out():
    t = np.linspace(-1.0, 11.0, 1201)
    s, ds = envelope(t, duration=10.0, ramp_time=2.0)
    assert s.min() >= 0.0 and s.max() <= 1.0
    assert_allclose(s[(t >= 2.0) & (t <= 8.0)], 1.0, atol=1e-15)
    assert_allclose(s[(t <= 0.0) | (t >= 10.0)], 0.0, atol=1e-15)
    assert_allclose(ds[(t <= 0.0) | (t >= 10.0) | ((t >= 2.0) & (t <= 8.0))], 0.0,
                    atol=1e-15)
    assert s[np.searchsorted(t, 1.0)] == pytest.approx(0.5)  # the quintic's midpoint


BAD_DANCE = {
    "start_time": (dict(start_time=-1.0), "dance.start_time"),
    "duration zero": (dict(duration=0.0), "dance.duration"),
    "duration nan": (dict(duration=math.nan), "dance.duration"),
    "ramp zero": (dict(ramp_time=0.0), "dance.ramp_time"),
    "ramp too long": (dict(duration=4.0, ramp_time=2.5), "dance.ramp_time"),
    "com_gain": (dict(com_gain=-1.0), "dance.com_gain"),
    "joint": (dict(waves=[ArmJointWave("knee")]), "dance.waves[0].joint"),
    "period": (dict(waves=[ArmJointWave(), ArmJointWave(period=0.0)]),
               "dance.waves[1].period"),
    "amplitude": (dict(waves=[ArmJointWave(amplitude=math.inf)]),
                  "dance.waves[0].amplitude"),
}


@pytest.mark.parametrize("fields, name", BAD_DANCE.values(), ids=BAD_DANCE.keys())
def test_dance_config_validation_names_the_field(fields, name):
    # Through the scenario: the wave joints are checked against its robot's labels.
    with pytest.raises(InputError) as error:
        Scenario(dance=DanceConfig(**fields)).validate()
    assert name in str(error.value)


def test_default_dance_config_is_valid():
    DanceConfig().validate()
    DanceConfig(duration=2.0, ramp_time=1.0).validate()  # ramp_time = duration / 2


# ----- ArmDanceSource (one system) --------------------------------------------------

def test_arm_dance_source_outputs_the_arm_motion():
    config = DanceConfig()
    source = ArmDanceSource(config, DANCE_WAVES, ARM_LAYOUT, NOMINAL_ARMS)
    assert source.num_input_ports() == 0
    positions_port = source.GetOutputPort("arm_positions_desired")
    velocities_port = source.GetOutputPort("arm_velocities_desired")
    assert positions_port.size() == velocities_port.size() == 12
    context = source.CreateDefaultContext()
    for t in (0.0, 0.7, 1.3, 2.25, 6.0, 12.6, 13.0, 20.0):
        context.SetTime(t)
        positions, velocities = arm_motion(config, config.waves_for(DANCE_WAVES), ARM_LAYOUT, NOMINAL_ARMS, np.array([t]))
        assert_allclose(positions_port.Eval(context), positions[0], rtol=0, atol=0)
        assert_allclose(velocities_port.Eval(context), velocities[0], rtol=0, atol=0)


def test_nominal_arms_used_here_are_the_models():
    _, humanoid = make_humanoid_plant()
    q0 = nominal_posture(humanoid)
    arms = np.concatenate([q0[humanoid.limbs[name].q_indices] for name in LIMB_NAMES[2:]])
    assert_allclose(arms, NOMINAL_ARMS, atol=1e-12)


# ----- the closed-loop dance --------------------------------------------------------

SHORT_DURATION = 3.0  # [s] of dance after the 1 s settle: the default dance, squeezed


@pytest.fixture(scope="module")
def short_runs(tmp_path_factory):
    """The short dance with and without compensation: {compensate: (folder, metrics)}."""
    runs = {}
    for compensate in (True, False):
        folder = tmp_path_factory.mktemp("dance") / ("on" if compensate else "off")
        metrics = run_dance(Scenario(), folder, duration=SHORT_DURATION,
                            compensate=compensate, replay=False)
        runs[compensate] = (folder, metrics)
    return runs


def _load_log(folder):
    with np.load(folder / "log.npz", allow_pickle=False) as data:
        return {key: data[key] for key in data.files}


def test_short_dance_writes_its_files(short_runs):
    for compensate, (folder, metrics) in short_runs.items():
        for name in ("log.npz", "metrics.json", "arm_joints.png", "com_zmp.png"):
            assert (folder / name).is_file(), name
        assert not (folder / "replay.html").exists()
        log = _load_log(folder)
        for key in LOG_KEYS:
            assert key in log, key
        n = len(log["t"])
        nq = len(log["position_names"])
        assert log["q"].shape == (n, nq)
        assert log["v"].shape == (n, nq - 1)  # the quaternion's 4 numbers, 3 velocities
        assert log["com_desired"].shape == (n, 3)
        assert log["com_measured"].shape == (n, 3)
        assert log["zmp_measured"].shape == (n, 2)
        assert log["arm_positions_desired"].shape == (n, 12)
        on_file = json.loads((folder / "metrics.json").read_text())
        for key in METRICS_KEYS:
            assert key in on_file, key
        assert on_file == json.loads(json.dumps(metrics))
        assert on_file["model_file"] == "models/humanoid/humanoid.urdf"
        assert on_file["sim_time_s"] == pytest.approx(1.0 + SHORT_DURATION)
        assert on_file["real_time_factor"] == pytest.approx(
            on_file["sim_time_s"] / on_file["wall_time_s"])
        assert on_file["scenario"]["dance"]["duration"] == SHORT_DURATION
        assert log["t"][-1] == pytest.approx(1.0 + SHORT_DURATION)


def test_short_dance_metrics_follow_from_the_true_state(short_runs):
    plant, _ = make_humanoid_plant()
    context = plant.CreateDefaultContext()
    for compensate, (folder, metrics) in short_runs.items():
        log = _load_log(folder)
        # com_measured is the true CoM of the logged configurations.
        for i in (0, len(log["t"]) // 2, -1):
            plant.SetPositions(context, log["q"][i])
            assert_allclose(log["com_measured"][i],
                            plant.CalcCenterOfMassPositionInWorld(context), atol=1e-12)
        dancing = log["t"] >= 1.0 - 1e-9
        com = log["com_measured"][dancing]
        deviation = np.linalg.norm(com[:, :2] - com[0, :2], axis=1).max()
        assert metrics["com_max_horizontal_deviation_m"] == pytest.approx(deviation)
        zmp = log["zmp_measured"][dancing]
        assert np.all(np.isfinite(zmp))  # both feet stayed loaded
        assert metrics["zmp_max_deviation_m"] == pytest.approx(
            np.abs(zmp - zmp[0]).max())


def test_short_dance_keeps_the_com_still_and_the_baseline_does_not(short_runs):
    compensated = short_runs[True][1]["com_max_horizontal_deviation_m"]
    baseline = short_runs[False][1]["com_max_horizontal_deviation_m"]
    assert compensated < 3e-3
    assert baseline > 1e-2
    assert baseline > 5 * compensated


def test_short_dance_arms_dance_and_feet_stay(short_runs):
    plant, humanoid = make_humanoid_plant()
    context = plant.CreateDefaultContext()
    for compensate, (folder, _) in short_runs.items():
        log = _load_log(folder)
        arms = log["arm_q_indices"]
        measured = log["q"][:, arms]
        # The servos (kp 300 N m/rad) follow the ~1 rad, 0.5-1 Hz motion within a few
        # hundredths of a radian; the arms really move.
        assert np.abs(measured - log["arm_positions_desired"]).max() < 0.05
        assert np.abs(measured - NOMINAL_ARMS).max() > 0.8
        # The soles neither slide nor lift (contact penetration is a fraction of a mm),
        # and the robot does not fall.
        soles = {}
        for row in (0, -1):
            plant.SetPositions(context, log["q"][row])
            soles[row] = [humanoid.end_frame(leg).CalcPoseInWorld(context).translation()
                          for leg in ("left_leg", "right_leg")]
        assert_allclose(soles[0], soles[-1], atol=1e-3)
        assert log["com_measured"][:, 2].min() > 0.68


def test_report_reproduces_the_metrics(short_runs, tmp_path, capfd):
    source, _ = short_runs[True]
    folder = tmp_path / "copy"
    shutil.copytree(source, folder)
    original = json.loads((folder / "metrics.json").read_text())
    (folder / "metrics.json").unlink()
    (folder / "com_zmp.png").unlink()
    assert main(["report", str(folder)]) == 0
    assert "report" in capfd.readouterr().out
    # Timing is kept in log.npz, so every number comes back the same.
    assert json.loads((folder / "metrics.json").read_text()) == original
    assert (folder / "com_zmp.png").is_file()
    assert (folder / "log.npz").read_bytes() == (source / "log.npz").read_bytes()


def test_run_dance_leaves_the_callers_scenario_alone(tmp_path):
    scenario = Scenario()
    scenario.dance.waves = []  # nothing to dance: only the call's side effects matter
    run_dance(scenario, tmp_path / "out", duration=0.2, replay=False)
    assert scenario.dance.duration == Scenario().dance.duration
    assert scenario.dance.ramp_time == Scenario().dance.ramp_time


def test_dance_writes_a_replay(tmp_path):
    # Starts a local Meshcat server; replay.html is a self-contained page.
    scenario = Scenario()
    scenario.dance.start_time = 0.2
    run_dance(scenario, tmp_path / "out", duration=0.4, replay=True)
    html = (tmp_path / "out" / "replay.html").read_text()
    assert "<html" in html.lower() and len(html) > 10_000


@pytest.mark.slow
def test_full_dance_meets_the_papers_result(tmp_path):
    """The paper's 12 s dance: the CoM nearly unchanged, the ZMP within +-1 cm."""
    compensated = run_dance(Scenario(), tmp_path / "on", replay=False)
    baseline = run_dance(Scenario(), tmp_path / "off", compensate=False, replay=False)
    on, off = compensated, baseline
    print(f"\nfull dance: compensated CoM {1e3 * on['com_max_horizontal_deviation_m']:.3f}"
          f" mm, ZMP {1e3 * on['zmp_max_deviation_m']:.2f} mm; uncompensated CoM "
          f"{1e3 * off['com_max_horizontal_deviation_m']:.2f} mm, ZMP "
          f"{1e3 * off['zmp_max_deviation_m']:.2f} mm; {on['real_time_factor']:.2f}x "
          f"real time")
    assert compensated["sim_time_s"] == pytest.approx(13.0)
    assert compensated["com_max_horizontal_deviation_m"] <= 2e-3
    assert compensated["zmp_max_deviation_m"] <= 1e-2
    assert compensated["zmp_unloaded_fraction"] == 0.0
    assert baseline["com_max_horizontal_deviation_m"] >= 1e-2
    assert baseline["com_max_horizontal_deviation_m"] >= \
        10 * compensated["com_max_horizontal_deviation_m"]
