"""Metrics and plots from a recorded run's log.npz: `drake-walk report DIR`.

One module computes them for the runs (`dance`, `walk`) and for saved runs alike, so a
figure in metrics.json always follows from log.npz by the same code.
"""

import zipfile
import zlib
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import yaml  # noqa: E402
from pydrake.common.yaml import yaml_load  # noqa: E402

from drake_walk.analysis.arm_metrics import arm_motion_metrics  # noqa: E402
from drake_walk.analysis.log_schema import check_log  # noqa: E402
from drake_walk.analysis.plots import (  # noqa: E402
    plot_zmp_com_against_time,
    save_figure,
)
from drake_walk.analysis.falls import run_fall  # noqa: E402
from drake_walk.analysis.strict_json import dumps, non_finite_paths  # noqa: E402
from drake_walk.config.perturbations import ground_height  # noqa: E402
from drake_walk.analysis.walk_metrics import (  # noqa: E402
    ground_tilt_of,
    walk_metrics,
    write_walk_plots,
)
from drake_walk.common.errors import InputError  # noqa: E402
from drake_walk.robots import (  # noqa: E402
    DEFAULT_ROBOT,
    RobotDescription,
    description_from_yaml,
    load_robot_description,
    make_robot_plant,
)

LOG_NAME = "log.npz"
METRICS_NAME = "metrics.json"


def true_com(q: np.ndarray, description: RobotDescription) -> np.ndarray:
    """The robot's CoM (N, 3) in world for each configuration row of q (true state)."""
    plant, _ = make_robot_plant(description)
    context = plant.CreateDefaultContext()
    com = np.empty((len(q), 3))
    for i, row in enumerate(q):
        plant.SetPositions(context, row)
        com[i] = plant.CalcCenterOfMassPositionInWorld(context)
    return com


# What reading a damaged log.npz raises: numpy's and zipfile's errors for a truncated,
# flipped or foreign file, ValueError for an object array (allow_pickle=False).
_READ_ERRORS = (OSError, EOFError, ValueError, zipfile.BadZipFile, zipfile.LargeZipFile,
                zlib.error, KeyError, TypeError, RuntimeError, NotImplementedError,
                MemoryError)
# What computing figures from a log that reads but does not hold together raises.
# (PyYAML's errors: Drake's YAML reader is PyYAML, for the recorded robot and scenario.)
COMPUTE_ERRORS = (ValueError, IndexError, KeyError, TypeError, RuntimeError,
                   ArithmeticError, yaml.YAMLError)


def error_reason(error: BaseException) -> str:
    text = " ".join(str(error).split()) or type(error).__name__
    return text[:200]


def load_log(folder: str | Path) -> dict:
    """log.npz of a run folder, as a dict of arrays; InputError (one line naming the
    file and what is wrong) if missing, foreign, damaged or inconsistent."""
    path = Path(folder) / LOG_NAME
    if not path.is_file():
        raise InputError(f"'{path}' does not exist: expected a folder written by "
                         f"'drake-walk dance' or 'drake-walk walk'")
    if path.stat().st_size == 0:
        raise InputError(f"'{path}' is empty (0 bytes): the run that wrote it was cut "
                         f"short; run it again")
    try:
        data = np.load(path, allow_pickle=False)
        if not isinstance(data, np.lib.npyio.NpzFile):
            raise InputError(f"'{path}' holds a single array, not a drake-walk run log "
                             f"(an .npz archive of named arrays)")
        with data:
            log = {key: data[key] for key in data.files}
    except InputError:
        raise
    except _READ_ERRORS as e:
        raise InputError(f"'{path}' is damaged or not a NumPy .npz archive: "
                         f"{error_reason(e)}") from None
    if "kind" not in log or log["kind"].shape != () or str(log["kind"]) not in (
            "dance", "walk"):
        raise InputError(f"'{path}' is not a drake-walk run log (no kind 'dance' or "
                         f"'walk')")
    check_log(log, path)
    return log


def _first_finite(rows: np.ndarray) -> np.ndarray:
    finite = np.all(np.isfinite(rows), axis=1)
    if not finite.any():
        return np.full(rows.shape[1], np.nan)
    return rows[np.argmax(finite)]


def dance_metrics(log: dict) -> dict:
    """How still the CoM and ZMP stayed while the arms danced (from the true state),
    measured from the dance's start (after the robot settled onto its servos), and
    whether the robot fell (its body center left its height, or the run stopped
    early)."""
    dancing = log["t"] >= float(log["dance_start_time"]) - 1e-9
    if not dancing.any():
        dancing = np.ones(len(log["t"]), dtype=bool)  # stopped before the dance began
    com = log["com_measured"][dancing]
    zmp = log["zmp_measured"][dancing]
    com_deviation = np.linalg.norm(com[:, :2] - com[0, :2], axis=1)
    zmp_deviation = np.abs(zmp - _first_finite(zmp))
    _, robot = make_robot_plant(log_robot(log))
    q = log["q"]
    height = q[:, robot.body_center_height_index()]
    height_deviation = float(np.max(np.abs(height - height[0])))
    stopped_early = ("planned_duration_s" in log and float(log["sim_time_s"])
                     < float(log["planned_duration_s"]) - 1e-6)
    # Judged over the whole run, standing included: the reference is the height the
    # CoM stood at above the ground when the run began.
    whole = log["com_measured"]
    ground = ground_height(ground_tilt_of(log), whole[:, 0], whole[:, 1])
    falls = run_fall(log["t"], whole, np.full(len(whole), whole[0, 2] - ground[0]),
                     ground, q[:, robot.floating_q_indices()[:4]],
                     log["non_sole_contacts"][:, 0] if "non_sole_contacts" in log
                     else None, robot.leg_length(), stopped_early)
    return {
        "com_initial_m": com[0].tolist(),
        "com_max_horizontal_deviation_m": float(com_deviation.max()),
        "com_max_deviation_x_m": float(np.abs(com[:, 0] - com[0, 0]).max()),
        "com_max_deviation_y_m": float(np.abs(com[:, 1] - com[0, 1]).max()),
        "zmp_initial_m": _first_finite(zmp).tolist(),
        "zmp_max_deviation_m": (float(np.nanmax(zmp_deviation))
                                if np.isfinite(zmp_deviation).any() else float("nan")),
        "zmp_unloaded_fraction": float(np.mean(~np.all(np.isfinite(zmp), axis=1))),
        # A body center lowered by the legs holding the CoM is not a fall.
        "body_center_max_height_deviation_m": height_deviation,
        **falls,
    }


def servo_torque_metrics(log: dict) -> dict:
    """The servo torques against the model's effort limits: per joint the peak |torque|
    over its limit, the largest of them, and the fraction of samples at which any
    actuator sat at its limit (Drake clamps the servo torque there)."""
    if "actuation" not in log:
        return {}
    torque = np.abs(log["actuation"])
    limits = np.asarray(log["effort_limits"], dtype=float)
    ratio = torque.max(axis=0) / limits
    saturated = (torque >= limits * (1 - 1e-9)).any(axis=1)
    names = [str(name) for name in log["actuator_names"]]
    worst = int(np.argmax(ratio))
    return {
        "servo_peak_torque_over_limit": dict(zip(names, ratio.tolist())),
        "servo_peak_torque_over_limit_max": float(ratio[worst]),
        "servo_peak_torque_over_limit_joint": names[worst],
        "servo_saturated_fraction": float(saturated.mean()),
    }


def common_metrics(log: dict) -> dict:
    sim_time = float(log["sim_time_s"])
    wall_time = float(log["wall_time_s"])
    return {
        "robot": log_robot(log).name,
        "model_file": str(log["model_file"]),
        "sim_time_s": sim_time,
        "wall_time_s": wall_time,
        "real_time_factor": sim_time / wall_time if wall_time > 0 else None,
        "scenario": yaml_load(data=str(log["scenario_yaml"])),
        **servo_torque_metrics(log),
    }


def log_robot(log: dict) -> RobotDescription:
    """The robot a log was recorded with (logs older than robot descriptions: the
    default robot, the only one there was)."""
    if "robot_yaml" in log:
        return description_from_yaml(str(log["robot_yaml"]))
    return load_robot_description(DEFAULT_ROBOT)


def compute_metrics(log: dict) -> dict:
    """The figures of metrics.json; `non_finite_figures` lists any that are not finite
    (they are written as null, and the run counts as failed)."""
    kind = str(log["kind"])
    metrics = {"kind": kind, **common_metrics(log)}
    if kind == "dance":
        metrics["compensation"] = bool(log["compensation"])
        metrics.update(dance_metrics(log))
    else:
        metrics.update(walk_metrics(log, log_robot(log)))
        metrics.update(arm_motion_metrics(log, log_robot(log)))
    figures = {key: value for key, value in metrics.items()
               if key not in ("scenario", "real_time_factor")}
    metrics["non_finite_figures"] = non_finite_paths(figures)
    return metrics


def plot_arm_joints(path, log: dict) -> None:
    """Like the paper's Fig. 5: the arm joints against time, commanded and measured."""
    t = log["t"]
    names = [str(n) for n in log["arm_joint_names"]]
    commanded = log["arm_positions_desired"]
    measured = log["q"][:, log["arm_q_indices"]]
    arms = log_robot(log).arms
    fig, axes = plt.subplots(max(len(arms), 1), 1, figsize=(9, 3 * max(len(arms), 1)),
                             sharex=True, squeeze=False)
    axes = axes[:, 0]
    start = 0
    for arm, ax in zip(arms, axes):
        for column in range(start, start + len(arm.joints)):
            line, = ax.plot(t, commanded[:, column], "--", linewidth=1)
            ax.plot(t, measured[:, column], color=line.get_color(), linewidth=1.2,
                    label=names[column])
        start += len(arm.joints)
        ax.set_ylabel(f"{arm.name} [rad]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, ncol=3, loc="upper right")
    axes[-1].set_xlabel("time [s] (dashed: commanded, solid: measured)")
    axes[0].set_title("Arm joint trajectories while dancing (cf. paper Fig. 5)")
    save_figure(fig, path)


def write_plots(log: dict, folder: Path) -> None:
    kind = str(log["kind"])
    if kind == "dance":
        plot_arm_joints(folder / "arm_joints.png", log)
        com_desired = log["com_desired"]
        zmp_reference = np.tile(_first_finite(log["zmp_measured"]), (len(log["t"]), 1))
        plot_zmp_com_against_time(
            folder / "com_zmp.png", log["t"], com_desired, zmp_reference,
            com_measured=log["com_measured"], zmp_measured=log["zmp_measured"],
            title="CoM and ZMP while dancing (cf. paper Fig. 6; dashed: CoM target and "
                  "initial ZMP)")
    else:
        write_walk_plots(log, folder, log_robot(log))


def write_report(log: dict, folder: Path) -> dict:
    """Writes metrics.json and the plots of `log` into `folder`; returns the metrics."""
    metrics = compute_metrics(log)
    (folder / METRICS_NAME).write_text(dumps(metrics))
    write_plots(log, folder)
    return metrics


def save_log(folder: Path, log: dict) -> None:
    np.savez_compressed(folder / LOG_NAME, **log)


