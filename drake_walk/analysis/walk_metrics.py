"""Walking metrics and plots from a walk's log (true state and contact forces)."""

import numpy as np

from drake_walk.analysis.plots import (
    plot_top_view,
    plot_zmp_com_against_time,
    sole_corners,
)
from pydrake.common.yaml import yaml_load

from drake_walk.analysis.command_metrics import command_metrics
from drake_walk.analysis.falls import run_fall
from drake_walk.gait.footsteps import SupportPhase
from drake_walk.config.perturbations import ground_height
from drake_walk.robots import make_robot_plant
from drake_walk.systems.zmp_estimator import MIN_NORMAL_FORCE

# A footstep counts as completed when the sole lands within this of its footprint.
FOOTSTEP_TOLERANCE = 0.05  # [m]


def sole_poses(q: np.ndarray, robot) -> list[np.ndarray]:
    """Per sole (left, right), its (x, y, yaw) in world (N, 3) for each configuration
    row of q; `robot` is a Robot on a kinematic plant of its own."""
    plant = robot.plant
    context = plant.CreateDefaultContext()
    frames = robot.sole_frames()
    poses = [np.empty((len(q), 3)) for _ in frames]
    for i, row in enumerate(q):
        plant.SetPositions(context, row)
        for frame, out in zip(frames, poses):
            X = frame.CalcPoseInWorld(context)
            R = X.rotation().matrix()
            out[i] = (X.translation()[0], X.translation()[1], np.arctan2(R[1, 0], R[0, 0]))
    return poses


def inside_sole(point: np.ndarray, sole: np.ndarray, sole_size) -> np.ndarray:
    """Whether each point (N, 2) lies in the sole rectangle (`sole_size`: length,
    width) at each pose (N, 3)."""
    offset = point - sole[:, :2]
    c, s = np.cos(sole[:, 2]), np.sin(sole[:, 2])
    forward = c * offset[:, 0] + s * offset[:, 1]
    lateral = -s * offset[:, 0] + c * offset[:, 1]
    return ((np.abs(forward) <= sole_size.length / 2)
            & (np.abs(lateral) <= sole_size.width / 2))


def _cross_2d(a, b):
    """z of the cross product of 2-D vectors (arrays of them broadcast)."""
    a, b = np.asarray(a), np.asarray(b)
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def convex_hull(points: np.ndarray) -> np.ndarray:
    """The convex hull (counter-clockwise vertices) of 2-D points (Andrew's chain)."""
    points = sorted(map(tuple, points))

    def half(sequence):
        chain = []
        for p in sequence:
            while len(chain) >= 2 and _cross_2d(np.subtract(chain[-1], chain[-2]),
                                                np.subtract(p, chain[-2])) <= 0:
                chain.pop()
            chain.append(p)
        return chain[:-1]

    return np.array(half(points) + half(reversed(points)))


def inside_polygon(point: np.ndarray, hull: np.ndarray) -> bool:
    """Whether a point lies in a convex polygon (counter-clockwise vertices)."""
    edges = np.roll(hull, -1, axis=0) - hull
    return bool(np.all(_cross_2d(edges, point - hull) >= -1e-12))


def zmp_inside_support_polygon(zmp, soles_left, soles_right, loaded,
                               sole_sizes) -> np.ndarray:
    """Per sample, whether the ZMP is inside the support polygon of the soles that
    carry load (loaded: (N, 2) bools, left and right): one sole's rectangle, or the
    convex hull of both (`sole_sizes`: the left and right rectangles)."""
    inside = np.zeros(len(zmp), dtype=bool)
    for i, (point, left, right, (l_on, r_on)) in enumerate(
            zip(zmp, soles_left, soles_right, loaded)):
        if not np.all(np.isfinite(point)) or not (l_on or r_on):
            continue
        corners = [sole_corners(*pose, size) for pose, size, on in
                   ((left, sole_sizes[0], l_on), (right, sole_sizes[1], r_on)) if on]
        inside[i] = inside_polygon(point, convex_hull(np.vstack(corners)))
    return inside


def ground_tilt_of(log: dict) -> list[float]:
    """The run's ground tilt [degrees] (scenario.ground; flat for older logs)."""
    if "scenario_yaml" not in log:
        return [0.0, 0.0]
    scenario = yaml_load(data=str(log["scenario_yaml"])) or {}
    return list((scenario.get("ground") or {}).get("tilt_degrees", [0.0, 0.0]))


def _has_features(log: dict) -> bool:
    """Whether the run's ground has ramps, stairs or steps (scenario.ground)."""
    if "scenario_yaml" not in log:
        return False
    ground = (yaml_load(data=str(log["scenario_yaml"])) or {}).get("ground") or {}
    return any(ground.get(kind) for kind in ("ramps", "stairs", "steps"))


def _rms(error: np.ndarray) -> list[float]:
    return np.sqrt(np.nanmean(error**2, axis=0)).tolist()


def walk_metrics(log: dict, description) -> dict:
    """The walk's figures from its log (true state and contact forces); `description`
    is the walking robot's RobotDescription."""
    _, robot = make_robot_plant(description)
    sole_sizes = robot.sole_sizes
    t = log["t"]
    q = log["q"]
    support = np.round(log["support"][:, 0]).astype(int)
    com, com_desired = log["com_measured"], log["com_desired"]
    zmp, zmp_desired = log["zmp_measured"], log["zmp_desired"]
    soles = sole_poses(q, robot)
    # Height above the ground under the body center (a tilted ground rises and falls
    # under a robot that walks on it).
    floating = robot.floating_q_indices()
    height = q[:, floating[6]] - ground_height(ground_tilt_of(log), q[:, floating[4]],
                                               q[:, floating[5]])
    if _has_features(log):
        # Up stairs or a ramp the body center rises with the planned CoM height: what
        # it must keep is its height above that plan.
        height = height - (com_desired[:, 2] - com_desired[0, 2])
    height_deviation = np.abs(height - height[0])
    non_sole = log["non_sole_contacts"][:, 0] > 0
    stopped_early = float(log["sim_time_s"]) < float(log["planned_duration_s"]) - 1e-6
    tilt_degrees = ground_tilt_of(log)
    falls = run_fall(t, com, com_desired[:, 2], ground_height(tilt_degrees, com[:, 0],
                                                              com[:, 1]),
                     q[:, floating[:4]], log["non_sole_contacts"][:, 0],
                     robot.leg_length(), stopped_early)
    fell = falls["fell"]

    single = (support == SupportPhase.LEFT) | (support == SupportPhase.RIGHT)
    # Inside the planned support sole, and inside the polygon of the soles actually
    # carrying load (the foot lifting at the start of single support is still on the
    # ground for a sample or two).
    inside = np.zeros(len(t), dtype=bool)
    finite = np.all(np.isfinite(zmp), axis=1)
    for leg, phase in enumerate((SupportPhase.LEFT, SupportPhase.RIGHT)):
        rows = (support == phase) & finite
        inside[rows] = inside_sole(zmp[rows], soles[leg][rows], sole_sizes[leg])
    loaded = log["foot_normal_forces"] >= MIN_NORMAL_FORCE
    inside_contacts = zmp_inside_support_polygon(
        zmp, soles[0], soles[1], loaded, sole_sizes)
    footsteps = log["footsteps"]
    touchdowns = log["touchdown_times"]
    completed = 0
    for (side, x, y, _), t_land in zip(footsteps[2:], touchdowns):
        after = np.searchsorted(t, t_land + 0.05)
        if after >= len(t) or fell and t_land > t[-1]:
            break
        if np.hypot(*(soles[int(side)][after, :2] - (x, y))) > FOOTSTEP_TOLERANCE:
            break
        completed += 1
    # From the second sample: at t = 0 no plant step has started or been measured.
    step_start = (log["zmp_desired_step_start"][1:] if "zmp_desired_step_start" in log
                  else None)
    metrics = {
        "steps_planned": int(len(touchdowns)),
        "steps_completed": completed,
        **falls,
        "body_center_max_height_deviation_m": float(height_deviation.max()),
        "non_sole_ground_contact": bool(non_sole.any()),
        "zmp_rms_error_m": _rms(zmp_desired - zmp),
        # The same against the desired ZMP at the start of the plant step whose contact
        # forces the measured ZMP is (older logs lack it).
        "zmp_rms_error_step_aligned_m": (
            _rms(step_start - zmp[1:]) if step_start is not None else None),
        # zmp_rms_error_m of a robot whose ZMP is the desired one exactly, one plant step
        # late (as the measured one must be): the least the same-instant figure can be.
        "zmp_rms_error_same_instant_floor_m": (
            _rms(zmp_desired[1:] - step_start) if step_start is not None else None),
        "com_rms_error_m": _rms(com_desired[:, :2] - com[:, :2]),
        "zmp_max_error_m": np.nanmax(np.abs(zmp_desired - zmp), axis=0).tolist(),
        "com_max_error_m": np.abs(com_desired[:, :2] - com[:, :2]).max(axis=0).tolist(),
        "zmp_inside_support_fraction": (float(inside_contacts[single].mean())
                                        if single.any() else None),
        "zmp_inside_planned_support_sole_fraction": (float(inside[single].mean())
                                                     if single.any() else None),
        "single_support_time_both_feet_loaded_fraction": (
            float(loaded[single].all(axis=1).mean()) if single.any() else None),
        "distance_planned_m": float(np.linalg.norm(com_desired[-1, :2]
                                                   - com_desired[0, :2])),
        "distance_travelled_m": float(np.linalg.norm(com[-1, :2] - com[0, :2])),
        "feedforward_only": bool(log["feedforward_only"]),
    }
    if "reference_pose" in log:  # steered by commands
        body_center_x = robot.floating_q_indices()[4]
        metrics.update(command_metrics(log, q[:, body_center_x:body_center_x + 2]))
    return metrics


def write_walk_plots(log: dict, folder, description) -> None:
    t = log["t"]
    plot_zmp_com_against_time(
        folder / "com_zmp.png", t, log["com_desired"], log["zmp_desired"],
        com_measured=log["com_measured"], zmp_measured=log["zmp_measured"],
        title="CoM and ZMP while walking (cf. paper Fig. 7)")
    plot_top_view(
        folder / "top_view.png", log["footsteps"], log["zmp_desired"], log["com_desired"],
        make_robot_plant(description)[1].sole_sizes, zmp_measured=log["zmp_measured"], com_measured=log["com_measured"],
        title="Footprints (planned), ZMP and CoM paths")
