"""Whether a simulated run did what it was asked: the reasons it failed, if any.

A run that fell, that did not complete its steps, whose measured ZMP left the support
polygon for much of single support (the robot hopped or tipped on an edge), or whose
figures are not finite is a failed run: the command says so and exits 1, though its
files are written (they show what went wrong).
"""

# A walk whose measured ZMP is inside the support polygon for less than this fraction of
# single support did not walk on its soles. The paper's walk and its feed-forward
# baseline score 100 %.
MIN_ZMP_INSIDE_SUPPORT_FRACTION = 0.9


def run_failures(metrics: dict) -> list[str]:
    """One short reason per failure of the run whose metrics.json is `metrics`."""
    reasons = []
    kind = metrics.get("kind")
    if kind in ("walk", "dance") and metrics.get("fell"):
        fall = metrics.get("fall") or {}
        reasons.append("the robot fell" + (f": {fall['description']}"
                                           if fall.get("description") else ""))
    if kind == "walk":
        planned, done = metrics.get("steps_planned"), metrics.get("steps_completed")
        if planned is not None and done is not None and done < planned:
            reasons.append(f"only {done} of {planned} steps landed on their footprints")
        inside = metrics.get("zmp_inside_support_fraction")
        if inside is not None and inside < MIN_ZMP_INSIDE_SUPPORT_FRACTION:
            reasons.append(
                f"the measured ZMP was inside the support polygon for only "
                f"{100 * inside:.0f} % of single support (at least "
                f"{100 * MIN_ZMP_INSIDE_SUPPORT_FRACTION:.0f} % is walking on the soles)")
    non_finite = metrics.get("non_finite_figures") or []
    if non_finite:
        shown = ", ".join(non_finite[:4]) + (", ..." if len(non_finite) > 4 else "")
        reasons.append(f"figures not finite (null in metrics.json): {shown}")
    return reasons
