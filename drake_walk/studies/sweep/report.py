"""A sweep's consolidation: results.parquet, cells.parquet, summary.md and plots."""

import io
import json

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from drake_walk.studies.sweep.campaign import FEEDFORWARD_ONLY  # noqa: E402
from drake_walk.studies.sweep.store import (  # noqa: E402
    CELLS,
    RESULTS,
    atomic_write_bytes,
    atomic_write_text,
)
from drake_walk.studies.sweep.trial import OUTCOMES  # noqa: E402

PUSH_FORCE = "walk.push.force"


def cells_frame(cells: list) -> pd.DataFrame | None:
    """One row per bisection cell (None for a plain grid)."""
    results = [cell.result() for cell in cells if hasattr(cell, "result")]
    if not results:
        return None
    frame = pd.DataFrame(results)
    column = f"largest_survived.{PUSH_FORCE}"
    if column in frame:
        durations = [cell.base.scenario["walk"]["push"]["duration"] for cell in cells]
        frame["largest_survived_impulse_Ns"] = frame[column] * np.array(durations)
    return frame


def _save(fig, path) -> None:
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=110)
    plt.close(fig)
    atomic_write_bytes(path, buffer.getvalue())


def _modes(frame: pd.DataFrame):
    if FEEDFORWARD_ONLY in frame and frame[FEEDFORWARD_ONLY].nunique() > 1:
        return [(f"{'feed-forward only' if mode else 'with feedback'}",
                 frame[frame[FEEDFORWARD_ONLY] == mode])
                for mode in sorted(frame[FEEDFORWARD_ONLY].unique())]
    return [("", frame)]


def plot_survival_map(path, frame: pd.DataFrame, x: str, y: str, value: str,
                      label: str, limits=(None, None)) -> None:
    """`value` (mean per cell) over the axes x and y, one panel per run mode."""
    modes = _modes(frame)
    fig, axes = plt.subplots(1, len(modes), figsize=(5.5 * len(modes), 4.5),
                             squeeze=False)
    for ax, (title, part) in zip(axes[0], modes):
        table = part.pivot_table(index=y, columns=x, values=value, aggfunc="mean")
        image = ax.imshow(table.to_numpy(dtype=float), origin="lower", aspect="auto",
                          cmap="RdYlGn", vmin=limits[0], vmax=limits[1])
        for (i, j), v in np.ndenumerate(table.to_numpy(dtype=float)):
            if np.isfinite(v):
                ax.text(j, i, f"{v:.2g}", ha="center", va="center", fontsize=7)
        ax.set_xticks(range(len(table.columns)),
                      [f"{c:.3g}" if isinstance(c, float) else str(c)
                       for c in table.columns], rotation=45, fontsize=7)
        ax.set_yticks(range(len(table.index)),
                      [f"{c:.3g}" if isinstance(c, float) else str(c)
                       for c in table.index], fontsize=7)
        ax.set_xlabel(x)
        ax.set_ylabel(y)
        ax.set_title(title or label)
        fig.colorbar(image, ax=ax, label=label)
    fig.tight_layout()
    _save(fig, path)


def plot_push_polar(path, cells: pd.DataFrame, angle: str, series: str,
                    value: str) -> None:
    """Largest push survived against its direction (degrees), a line per `series`
    value (e.g. gait phase), one panel per run mode."""
    modes = _modes(cells)
    fig, axes = plt.subplots(1, len(modes), figsize=(5.5 * len(modes), 5),
                             subplot_kw={"projection": "polar"}, squeeze=False)
    for ax, (title, part) in zip(axes[0], modes):
        groups = part.groupby(series) if series in part else [("", part)]
        colors = plt.cm.viridis(np.linspace(0, 1, max(len(groups), 1)))
        for color, (key, group) in zip(colors, groups):
            group = group.sort_values(angle)
            theta = np.radians(group[angle].to_numpy(dtype=float))
            r = group[value].to_numpy(dtype=float)
            ax.plot(np.append(theta, theta[:1]), np.append(r, r[:1]), "-o",
                    color=color, markersize=3, linewidth=1,
                    label=f"{series} = {key:.3g}" if isinstance(key, float) else key)
        # One radial scale for every panel, so feedback and feed-forward compare.
        ax.set_ylim(0.0, 1.05 * max(float(np.nanmax(cells[value])), 1e-9))
        ax.set_title(title or value, fontsize=9)
        ax.legend(fontsize=6, loc="upper right", bbox_to_anchor=(1.35, 1.1))
    fig.suptitle(f"{value} by push direction ({angle}, 0 = forward, 90 = left)",
                 fontsize=9)
    fig.tight_layout()
    _save(fig, path)


def _table(frame: pd.DataFrame) -> str:
    header = "| " + " | ".join(map(str, frame.columns)) + " |"
    rule = "|" + "---|" * len(frame.columns)
    lines = [header, rule]
    for row in frame.itertuples(index=False):
        lines.append("| " + " | ".join(
            f"{v:.4g}" if isinstance(v, float) else str(v) for v in row) + " |")
    return "\n".join(lines)


def write_consolidation(store, loaded, cells: list, stats, engine: str) -> dict:
    """results.parquet (this campaign's rows), cells.parquet, plots and summary.md."""
    campaign = loaded.campaign
    rows = list(stats.rows.values())
    frame = pd.DataFrame(rows)
    store.write_frame(RESULTS, frame)
    cells_table = cells_frame(cells)
    if cells_table is not None:
        store.write_frame(CELLS, cells_table)
    axes = [a for a in loaded.axis_fields() if a in frame]
    plots = []
    map_axes = campaign.plots.survival_map or [a for a in axes if a != FEEDFORWARD_ONLY]
    if len(map_axes) >= 2:
        x, y = map_axes[:2]
        if cells_table is not None:
            value = next(c for c in cells_table if c.startswith("largest_survived"))
            if "largest_survived_impulse_Ns" in cells_table:
                value = "largest_survived_impulse_Ns"
            plot_survival_map(store.folder / "survival_map.png", cells_table, x, y,
                              value, value)
        else:
            data = frame.assign(survived=frame["survived"].astype(float))
            plot_survival_map(store.folder / "survival_map.png", data, x, y,
                              "survived", "fraction survived", limits=(0.0, 1.0))
        plots.append("survival_map.png")
    if cells_table is not None and campaign.plots.polar_angle:
        value = ("largest_survived_impulse_Ns" if "largest_survived_impulse_Ns"
                 in cells_table else next(c for c in cells_table
                                          if c.startswith("largest_survived")))
        plot_push_polar(store.folder / "push_polar.png", cells_table,
                        campaign.plots.polar_angle, campaign.plots.polar_series, value)
        plots.append("push_polar.png")
    atomic_write_text(store.folder / "summary.md",
                      summary_text(loaded, frame, cells_table, stats, engine, plots))
    return {"plots": plots}


def _feedback_against_feedforward(cells: pd.DataFrame) -> list:
    """Per cell, the largest push survived with feedback against feed-forward only."""
    if FEEDFORWARD_ONLY not in cells or cells[FEEDFORWARD_ONLY].nunique() < 2:
        return []
    value = next(c for c in cells if c.startswith("largest_survived."))
    keys = [c for c in cells.columns if c not in (
        value, FEEDFORWARD_ONLY, "censored_at_high", "first_failure", "probes",
        "probe_values", "probe_outcomes", "largest_survived_impulse_Ns")]
    feedback = cells[~cells[FEEDFORWARD_ONLY].astype(bool)].set_index(keys)[value]
    feedforward = cells[cells[FEEDFORWARD_ONLY].astype(bool)].set_index(keys)[value]
    paired = pd.concat({"feedback": feedback, "feed-forward only": feedforward},
                       axis=1).dropna()
    at_least = int((paired["feedback"] >= paired["feed-forward only"]).sum())
    return [f"With feedback, {at_least} of {len(paired)} cells survive a push at least "
            f"as large as with feed-forward only (mean {paired['feedback'].mean():.0f} "
            f"against {paired['feed-forward only'].mean():.0f}; {value}).", ""]


def _gain_prediction(frame: pd.DataFrame, axes: list) -> list:
    """For a k_p x k_c map (one axis of both), the simplified model's verdict
    (drake_walk.control.gains.exactly_stable) beside the humanoid's survival."""
    from drake_walk.control.gains import exactly_stable
    from drake_walk.gait.parameters import natural_frequency

    for i in (0, 1):
        k_p, k_c = f"controller.k_p[{i}]", f"controller.k_c[{i}]"
        if k_p in axes and k_c in axes:
            break
    else:
        return []
    scenarios = frame["scenario_json"].map(json.loads)
    omega = scenarios.map(lambda s: natural_frequency(s["gait"]["com_height"]))
    predicted = [exactly_stable(p, c, w) for p, c, w in zip(frame[k_p], frame[k_c],
                                                              omega)]
    survived = frame["survived"].astype(bool).tolist()
    both = sum(p and s for p, s in zip(predicted, survived))
    neither = sum(not p and not s for p, s in zip(predicted, survived))
    only_model = sum(p and not s for p, s in zip(predicted, survived))
    only_robot = sum(s and not p for p, s in zip(predicted, survived))
    table = pd.DataFrame({k_p: frame[k_p], k_c: frame[k_c],
                          "simplified model stable": predicted,
                          "humanoid survived": survived}).sort_values([k_p, k_c])
    return ["## The simplified model's exact region beside the humanoid", "",
            f"Predicted stable and survived: {both}; predicted unstable and fell: "
            f"{neither}; predicted stable but fell: {only_model}; predicted unstable "
            f"but survived: {only_robot} (of {len(frame)}).", "", _table(table), ""]


def summary_text(loaded, frame, cells_table, stats, engine, plots) -> str:
    campaign = loaded.campaign
    lines = [f"# Sweep: {loaded.path.name}", ""]
    if campaign.description:
        lines += [campaign.description.strip(), ""]
    rate = stats.trials_run / stats.wall_time_s * 3600 if stats.wall_time_s > 0 else 0
    lines += [
        f"- engine: {engine}, {stats.workers} workers; dashboard {stats.dashboard}",
        f"- trials: {stats.trials_total} ({stats.trials_run} run now, "
        f"{stats.trials_reused} already in trials/)",
        f"- this run: {stats.wall_time_s:.1f} s wall, {rate:.0f} trials/hour",
        "",
        "## Outcomes", ""]
    counts = frame["outcome"].value_counts()
    lines.append(_table(pd.DataFrame(
        {"outcome": [o for o in OUTCOMES if o in counts],
         "trials": [int(counts[o]) for o in OUTCOMES if o in counts]})))
    survived = frame["survived"].astype(bool)
    lines += ["", f"Survived (every footstep landed, no fall, no non-sole contact): "
              f"{int(survived.sum())}/{len(frame)} ({100 * survived.mean():.1f} %)", ""]
    for axis in loaded.axis_fields():
        if axis in frame and frame[axis].nunique() <= 30:
            table = frame.groupby(axis)["survived"].agg(
                trials="count", survived=lambda s: int(s.astype(bool).sum()))
            lines += [f"### By {axis}", "", _table(table.reset_index()), ""]
    figures = [c for c in ("zmp_rms_error_x_m", "zmp_rms_error_y_m", "com_rms_error_x_m",
                           "com_rms_error_y_m", "final_position_error_m",
                           "com_estimate_final_error_m", "trial_wall_time_s")
               if c in frame]
    if figures and survived.any():
        described = frame.loc[survived, figures].astype(float).describe().loc[
            ["mean", "min", "max"]].T.reset_index().rename(columns={"index": "figure"})
        lines += ["## Figures of the surviving trials", "", _table(described), ""]
    axes = [a for a in loaded.axis_fields() if a in frame]
    if cells_table is None and axes and len(frame) <= 100:
        columns = axes + ["outcome", "steps_completed"] + [
            c for c in ("zmp_rms_error_x_m", "zmp_rms_error_y_m", "com_rms_error_x_m",
                        "com_rms_error_y_m", "final_position_error_m") if c in frame]
        columns = [c for c in columns if c in frame]
        lines += ["## Every trial", "", _table(frame[columns].sort_values(axes)), ""]
    lines += _gain_prediction(frame, axes)
    if cells_table is not None:
        keep = [c for c in cells_table.columns if c not in ("probe_values",
                                                            "probe_outcomes")]
        lines += ["## Bisection cells", "", _table(cells_table[keep]), ""]
        lines += _feedback_against_feedforward(cells_table)
    errors = frame.loc[frame["outcome"] == "error", "error"]
    if len(errors):
        lines += ["## Errors", ""]
        for text, n in errors.value_counts().head(10).items():
            lines.append(f"- {n} x `{text}`")
        lines.append("")
    if plots:
        lines += ["## Plots", ""] + [f"![{p}]({p})" for p in plots] + [""]
    return "\n".join(lines)
