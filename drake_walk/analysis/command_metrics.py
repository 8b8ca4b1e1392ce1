"""Figures of a walk steered by commands, from its log: the body center path
against the integrated command, the stop, clipping and replans."""

import numpy as np

# The CoM velocity at rest is measured over windows this long (a central difference of
# the true CoM), so that the servos' millimetre-scale vibration at the log rate does
# not count as motion.
REST_VELOCITY_WINDOW = 0.1  # [s]
# The robot is judged at rest from this long after the plan is at rest.
REST_SETTLING_TIME = 0.5  # [s]


def _path_distance(points: np.ndarray, path: np.ndarray) -> np.ndarray:
    """Per point (N, 2), its distance to the polyline `path` (M, 2)."""
    a, b = path[:-1], path[1:]
    ab = b - a
    length2 = np.maximum((ab ** 2).sum(axis=1), 1e-18)
    out = np.empty(len(points))
    for i, p in enumerate(points):
        s = np.clip(((p - a) * ab).sum(axis=1) / length2, 0.0, 1.0)
        out[i] = np.sqrt((((a + s[:, None] * ab) - p) ** 2).sum(axis=1)).min()
    return out


def command_metrics(log: dict, body_center_xy: np.ndarray) -> dict:
    """body_center_xy: (N, 2) the true body center position per sample."""
    t = log["t"]
    reference = log["reference_pose"]
    raw, applied = log["walk_command"], log["walk_command_applied"]
    # The command path, carried to where the body center stands: its initial offset
    # from the reference pose, turned with the reference heading.
    offset0 = body_center_xy[0] - reference[0, :2]
    turn = reference[:, 2] - reference[0, 2]
    c, s = np.cos(turn), np.sin(turn)
    expected = reference[:, :2] + np.column_stack([c * offset0[0] - s * offset0[1],
                                                   s * offset0[0] + c * offset0[1]])
    to_command = _path_distance(body_center_xy, expected)
    to_body_center = _path_distance(expected, body_center_xy)
    clipped = np.any(np.abs(raw - applied) > 1e-12, axis=1)

    # The stop: after the last change of the command to zero, how many landings were
    # decided (liftoffs), and whether the robot stays at rest once the plan is.
    moving = np.any(applied != 0.0, axis=1)
    result = {
        "body_center_path_max_distance_to_command_m": float(max(to_command.max(),
                                                           to_body_center.max())),
        "body_center_final_distance_to_command_m": float(np.hypot(
            *(body_center_xy[-1] - expected[-1]))),
        "command_clipped_fraction": float(clipped.mean()),
        "command_max_clipping": np.abs(raw - applied).max(axis=0).tolist(),
    }
    status = log["replan_status"][-1]
    result.update(replans_accepted=int(status[0]), replans_refused=int(status[1]),
                  replan_max_com_jump=float(status[2]),
                  replan_max_zmp_offset_m=float(status[3]))
    if moving.any() and not moving[-1]:
        stop_index = int(np.flatnonzero(moving)[-1]) + 1
        t_stop = float(t[stop_index])
        liftoffs = np.asarray(log["liftoff_times"])
        com_desired = log["com_desired"][:, :2]
        change = np.abs(np.diff(com_desired, axis=0)).max(axis=1) > 1e-9
        rest_index = int(np.flatnonzero(change)[-1]) + 1 if change.any() else 0
        t_rest = float(t[rest_index])
        com = log["com_measured"][:, :2]
        half = max(1, int(round(0.5 * REST_VELOCITY_WINDOW / (t[1] - t[0]))))
        speed = np.hypot(*(com[2 * half:] - com[:-2 * half]).T) / (t[2 * half:]
                                                                    - t[:-2 * half])
        centers = t[half:-half]
        window = centers >= t_rest + REST_SETTLING_TIME
        result.update(
            stop_command_time_s=t_stop,
            steps_after_stop=int(np.sum(liftoffs >= t_stop)),
            plan_at_rest_time_s=t_rest,
            com_speed_at_rest_max_m_s=(float(speed[window].max()) if window.any()
                                       else None),
            rest_window_s=float(t[-1] - t_rest - REST_SETTLING_TIME))
    return result
