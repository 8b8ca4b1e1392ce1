"""Figures like the paper's: ZMP and CoM against time (Fig. 3, 7) and a top view."""

import matplotlib

matplotlib.use("Agg")  # files only; never open a window
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Polygon  # noqa: E402


def save_figure(fig, path) -> None:
    """Writes `fig` to `path` (laid out, 120 dpi) and closes it."""
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _finish_time_axes(fig, axes, title, path, legend_columns: int) -> None:
    """Grid and legend on each of the stacked axes, time on the last, the title on the
    first; then saved."""
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper left", ncol=legend_columns, fontsize=8)
    axes[-1].set_xlabel("time [s]")
    axes[0].set_title(title)
    save_figure(fig, path)


def plot_zmp_com_against_time(path, t, com_desired, zmp_desired, com_measured=None,
                              zmp_measured=None, title=""):
    """x and y of the ZMP and CoM against time, desired and (optionally) measured."""
    fig, axes = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    for i, (ax, axis_name) in enumerate(zip(axes, "xy")):
        ax.plot(t, zmp_desired[:, i], "--", color="tab:red", label=f"$p_{axis_name}^d$")
        ax.plot(t, com_desired[:, i], "--", color="tab:blue", label=f"$c_{axis_name}^d$")
        if zmp_measured is not None:
            ax.plot(t, zmp_measured[:, i], color="tab:red", alpha=0.7,
                    label=f"$p_{axis_name}$")
        if com_measured is not None:
            ax.plot(t, com_measured[:, i], color="tab:blue", alpha=0.8,
                    label=f"$c_{axis_name}$")
        ax.set_ylabel(f"{axis_name} [m]")
    _finish_time_axes(fig, axes, title, path, legend_columns=4)


def sole_corners(x, y, yaw, sole_size):
    """The four corners (4, 2) of a sole rectangle centred at (x, y) with heading yaw;
    `sole_size` has the rectangle's `length` and `width` [m]."""
    half = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]]) * [sole_size.length / 2,
                                                              sole_size.width / 2]
    rotation = np.array([[np.cos(yaw), -np.sin(yaw)], [np.sin(yaw), np.cos(yaw)]])
    return half @ rotation.T + [x, y]


def plot_top_view(path, footsteps, zmp, com, sole_sizes, zmp_measured=None,
                  com_measured=None, title=""):
    """Footprints (rows side, x, y, yaw), with the ZMP and CoM paths seen from above;
    `sole_sizes` are the (left, right) sole rectangles (length, width)."""
    footsteps = np.asarray(footsteps, dtype=float).reshape(-1, 4)
    corners = np.vstack([sole_corners(x, y, yaw, sole_sizes[int(side)])
                         for side, x, y, yaw in footsteps]
                        + [zmp[:, :2], com[:, :2]])
    corners = corners[np.all(np.isfinite(corners), axis=1)]
    width, height = np.ptp(corners, axis=0) + 0.1
    # Equal axes: size the figure to the walk so the plot fills it.
    fig, ax = plt.subplots(figsize=(10, float(np.clip(10 * height / width + 1.2, 3, 10))))
    for side, x, y, yaw in footsteps:
        color = "tab:green" if int(side) == 0 else "tab:purple"
        ax.add_patch(Polygon(sole_corners(x, y, yaw, sole_sizes[int(side)]), closed=True,
                             fill=False,
                             edgecolor=color, linewidth=1.2))
    ax.plot(zmp[:, 0], zmp[:, 1], "--", color="tab:red", label="ZMP desired")
    ax.plot(com[:, 0], com[:, 1], "--", color="tab:blue", label="CoM desired")
    if zmp_measured is not None:
        ax.plot(zmp_measured[:, 0], zmp_measured[:, 1], color="tab:red", alpha=0.6,
                linewidth=0.8, label="ZMP measured")
    if com_measured is not None:
        ax.plot(com_measured[:, 0], com_measured[:, 1], color="tab:blue", alpha=0.8,
                label="CoM measured")
    ax.plot([], [], color="tab:green", label="left sole")
    ax.plot([], [], color="tab:purple", label="right sole")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.32), fontsize=8, ncol=6,
              frameon=False)
    ax.set_title(title)
    save_figure(fig, path)


def plot_multibody_zmp_error(path, t, error_before, error_after, passes: int, title=""):
    """x and y of the multibody ZMP error of a plan (its whole-body ZMP minus the
    desired ZMP) [mm] against time, before and after compensation."""
    fig, axes = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    for i, (ax, axis_name) in enumerate(zip(axes, "xy")):
        ax.plot(t, 1000 * error_before[:, i], color="tab:red", lw=0.8,
                label="rolling-sphere plan")
        ax.plot(t, 1000 * error_after[:, i], color="tab:blue", lw=0.8,
                label=f"compensated ({passes} passes)")
        ax.set_ylabel(f"{axis_name} error [mm]")
    _finish_time_axes(fig, axes, title, path, legend_columns=2)
