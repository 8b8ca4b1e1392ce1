"""Figures of a walk with arm motion, from its log: the support sole's free moment and
yaw slip, and how closely each hand held its pose in the body center's frame.

- The free moment is the z component of the support sole's contact moment about its
  center of pressure (the log's sole_wrenches, drake_walk.systems.SoleWrenches): the
  yaw torque the ground gives so that the sole does not turn. A swing leg's angular
  momentum about the vertical needs it; counter-phase arm swing lowers it. It is
  taken where the support sole carries the robot alone (a swing foot that touches
  down early shares it, with an impact).
- The yaw slip is how far the support sole turns while it supports alone (its yaw from
  the true state, largest minus smallest over each single support).
- A hand's error is its position in the body center's frame (from the true state)
  against its target (the log's hand_positions_desired); of a swinging hand, its
  fore-aft position (the one it holds).
"""

import numpy as np

from drake_walk.robots import make_robot_plant
from drake_walk.systems.zmp_estimator import MIN_NORMAL_FORCE

# support_phase values: 1 the left sole supports alone, 2 the right.
_SINGLE_SUPPORTS = ((1, 0), (2, 1))


def free_moments(sole_wrenches: np.ndarray, support: np.ndarray,
                 min_normal_force: float = MIN_NORMAL_FORCE) -> np.ndarray:
    """The support sole's free moment [N m] at each sample (N) where it carries the
    robot alone: the z torque about its center of pressure, of the left sole (wrench
    columns 0-5) when support is 1, of the right (6-11) when 2; NaN in double support
    and wherever the other sole touches with `min_normal_force` [N] or more (a swing
    foot landing early shares the yaw moment, and its impact is no leg's swing)."""
    phase = np.round(np.asarray(support, dtype=float).reshape(-1))
    wrenches = np.asarray(sole_wrenches, dtype=float)
    moment = np.full(len(phase), np.nan)
    for value, sole in _SINGLE_SUPPORTS:
        other = 1 - sole
        rows = (phase == value) & (wrenches[:, 6 * other + 5] < min_normal_force)
        moment[rows] = wrenches[rows, 6 * sole + 2]
    return moment


def support_intervals(support: np.ndarray) -> list[tuple[int, int, int]]:
    """(first sample, end sample (exclusive), sole index) of each single support."""
    phase = np.round(np.asarray(support, dtype=float).reshape(-1))
    intervals, start = [], 0
    for i in range(1, len(phase) + 1):
        if i == len(phase) or phase[i] != phase[start]:
            for value, sole in _SINGLE_SUPPORTS:
                if phase[start] == value:
                    intervals.append((start, i, sole))
            start = i
    return intervals


def yaw_slips(sole_yaws: np.ndarray, support: np.ndarray) -> np.ndarray:
    """How far [rad] the support sole turns in each single support: the largest minus
    the smallest of its yaw (sole_yaws (N, 2), left and right, unwrapped)."""
    return np.array([np.ptp(sole_yaws[a:b, sole]) for a, b, sole
                     in support_intervals(support) if b > a])


def _sole_yaws_and_hands(log: dict, robot_description, hand_arms):
    """The soles' yaws (N, 2) [rad] and each listed arm's hand pose in the body center's
    frame (positions (N, k, 3), rotations (N, k, 3, 3)), from the logged q."""
    _, robot = make_robot_plant(robot_description)
    plant = robot.plant
    context = plant.CreateDefaultContext()
    soles = robot.sole_frames()
    body = robot.body_center_frame()
    hands = [robot.end_frame(name) for name in hand_arms]
    q = log["q"]
    yaws = np.zeros((len(q), 2))
    positions = np.zeros((len(q), len(hands), 3))
    rotations = np.zeros((len(q), len(hands), 3, 3))
    for i, row in enumerate(q):
        plant.SetPositions(context, row)
        for k, sole in enumerate(soles):
            R = sole.CalcPoseInWorld(context).rotation().matrix()
            yaws[i, k] = np.arctan2(R[1, 0], R[0, 0])
        for k, hand in enumerate(hands):
            X = plant.CalcRelativeTransform(context, body, hand)
            positions[i, k] = X.translation()
            rotations[i, k] = X.rotation().matrix()
    return np.unwrap(yaws, axis=0), positions, rotations


def arm_motion_metrics(log: dict, robot_description) -> dict:
    """The figures of metrics.json of a walk with arm motion (none without its log)."""
    if "sole_wrenches" not in log:
        return {}
    moment = free_moments(log["sole_wrenches"], log["support"])
    finite = moment[np.isfinite(moment)]
    arms = [str(a) for a in log.get("hand_task_arms", [])]
    swings = list(log.get("hand_task_swings", [False] * len(arms)))
    if (len(swings) != len(arms) or "hand_positions_desired" not in log
            or log["hand_positions_desired"].shape[1] != 3 * len(arms)):
        arms, swings = [], []  # no hand targets to judge (or a log that disagrees)
    yaws, positions, rotations = _sole_yaws_and_hands(log, robot_description, arms)
    slips = yaw_slips(yaws, log["support"])
    metrics = {
        "support_free_moment_peak_nm": float(np.abs(finite).max()) if finite.size
        else float("nan"),
        "support_free_moment_rms_nm": float(np.sqrt(np.mean(finite**2))) if finite.size
        else float("nan"),
        "support_yaw_slip_max_rad": float(slips.max()) if slips.size else 0.0,
        "support_yaw_slip_mean_rad": float(slips.mean()) if slips.size else 0.0,
        "body_yaw_drift_rad": float(abs(yaws[-1].mean() - yaws[0].mean())),
    }
    if arms:
        targets = np.asarray(log["hand_positions_desired"], dtype=float).reshape(
            len(log["t"]), len(arms), 3)
        errors = np.linalg.norm(positions - targets, axis=2)
        # A swinging hand holds its fore-aft position only.
        swinging = np.array(swings, dtype=bool)
        errors[:, swinging] = np.abs(positions - targets)[:, swinging, 0]
        # The orientation error against the hand's pose at the start (the nominal).
        relative = np.einsum("nkji,kjl->nkil", rotations, rotations[0])
        angles = np.arccos(np.clip((np.trace(relative, axis1=2, axis2=3) - 1) / 2,
                                   -1.0, 1.0))
        metrics["hand_tasks"] = {
            arm: {"kind": "swing" if swing else "pose",
                  "position_rms_error_m": float(np.sqrt(np.mean(errors[:, k] ** 2))),
                  "position_max_error_m": float(errors[:, k].max()),
                  **({} if swing else {
                      "orientation_rms_error_rad": float(np.sqrt(np.mean(
                          angles[:, k] ** 2)))})}
            for k, (arm, swing) in enumerate(zip(arms, swings))}
    if "world_hand_position_desired" in log:
        metrics["world_hand_task"] = world_hand_metrics(log, robot_description)
    return metrics


def world_hand_metrics(log: dict, robot_description) -> dict:
    """The world-frame hand's position error against its target, and its orientation
    error against its pose at the start (the nominal one it keeps), from the true
    state."""
    _, robot = make_robot_plant(robot_description)
    plant = robot.plant
    context = plant.CreateDefaultContext()
    arm = str(log["world_hand_arm"])
    frame = robot.end_frame(arm)
    positions, angles, start = [], [], None
    for row in log["q"]:
        plant.SetPositions(context, row)
        X = frame.CalcPoseInWorld(context)
        start = X.rotation() if start is None else start
        positions.append(X.translation())
        relative = start.inverse().multiply(X.rotation()).matrix()
        angles.append(np.arccos(np.clip((np.trace(relative) - 1) / 2, -1.0, 1.0)))
    errors = np.linalg.norm(np.array(positions) - log["world_hand_position_desired"],
                            axis=1)
    return {"arm": arm, "position_rms_error_m": float(np.sqrt(np.mean(errors**2))),
            "position_max_error_m": float(errors.max()),
            "orientation_rms_error_rad": float(np.sqrt(np.mean(np.square(angles))))}


def plot_free_moment(path, logs: dict) -> None:
    """The support sole's free moment against time, one line per log (label -> a walk
    log with arm motion), e.g. with and without arm swing."""
    from drake_walk.analysis.plots import plt, save_figure

    fig, ax = plt.subplots(figsize=(9, 3.2))
    for label, log in logs.items():
        moment = free_moments(log["sole_wrenches"], log["support"])
        peak = np.nanmax(np.abs(moment))
        ax.plot(log["t"], moment, linewidth=1, label=f"{label} (peak {peak:.2f} N m)")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("free moment [N m]")
    ax.set_title("Support sole's free moment about z (single support)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="upper right")
    save_figure(fig, path)
