"""The planners of Fig. 4 as Drake C++ primitives: the same ports, no Python per tick.

`FootstepZmpPlanner` and `ComPlanner` (the reference systems) evaluate the closed-form
plan in Python at every control tick. The plan is fixed before the walk starts, so it
can be held as `PiecewisePolynomial`s in `TrajectorySource`s, each a Diagram named and
ported like the reference system it stands for:

- the ZMP is linear on every plan segment (it jumps at some boundaries): a first-order
  piece per segment, exact up to round-off;
- the support phase is constant per segment: a zero-order hold, exact;
- the CoM, its velocity and acceleration: on every segment a cubic Hermite of the
  stacked (c, cdot, cddot) with derivative (cdot, cddot, cdddot) at knots every
  `knot_period` (the control period) and at the segment's ends. Its error is
  h^4 / 384 max|d^4 x / dt^4|; for the paper's gait that is ~1e-10 m at h = 5 ms
  (`tests/test_fast_blocks.py` measures it over a whole walk, between the knots too).
  At the knots (the control ticks) it is the plan's value up to round-off. The jerk
  cdddot, which the plan does not give, comes from a central finite difference of the
  acceleration inside the segment (one-sided at its ends, where the acceleration jumps
  with the ZMP): its error enters the acceleration only, at ~1e-10 m/s^2.

The CoM rows include its height (c_z on flat ground; it follows the soles' heights on
stairs, with the same closed form, hence the same Hermite error). Only the plan's
public interface is used: `duration`, `boundary_times`, `zmp(t)`,
`support_phase(t)`, `com(t)`, `com_velocity(t)`, `com_acceleration(t)` (arrays of t), so
any plan with it (a CoM plan with multibody compensation too) can be held this way.
Times past the plan are clamped to its ends, as the reference does.
"""

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import Demultiplexer, TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

# The finite-difference step [s] of the jerk estimate (see the module docstring).
JERK_STEP = 1e-4


def plan_segments(plan) -> list[tuple[float, float]]:
    """The plan's segments (t_start, t_end), in time order, from its boundary times."""
    times = [0.0, *[float(t) for t in plan.boundary_times], float(plan.duration)]
    return [(a, b) for a, b in zip(times[:-1], times[1:]) if b > a]


def _concatenate(pieces: list[PiecewisePolynomial]) -> PiecewisePolynomial:
    result = pieces[0]
    for piece in pieces[1:]:
        result.ConcatenateInTime(piece)
    return result


def zmp_trajectory(plan) -> PiecewisePolynomial:
    """The desired ZMP (2 rows), linear on each segment; a segment's end value comes
    from its start and middle values (it is linear), as the reference jumps there."""
    pieces = []
    for start, end in plan_segments(plan):
        first, middle = plan.zmp(np.array([start, 0.5 * (start + end)]))
        pieces.append(PiecewisePolynomial.FirstOrderHold(
            [start, end], np.column_stack([first, 2.0 * middle - first])))
    return _concatenate(pieces)


def support_trajectory(plan) -> PiecewisePolynomial:
    """The support phase (1 row), constant on each segment."""
    segments = plan_segments(plan)
    breaks = [start for start, _ in segments] + [segments[-1][1]]
    phases = plan.support_phase(np.array(breaks[:-1], dtype=float)).astype(float)
    return PiecewisePolynomial.ZeroOrderHold(
        breaks, np.append(phases, phases[-1])[None, :])


def _knots(start: float, end: float, period: float, margin: float) -> np.ndarray:
    """start, the multiples of `period` inside (start + margin, end - margin), end (the
    margin keeps a knot's finite differences inside its segment)."""
    first = np.floor(start / period) + 1
    inside = period * np.arange(first, np.ceil(end / period))
    inside = inside[(inside > start + margin) & (inside < end - margin)]
    return np.concatenate([[start], inside, [end]])


def _stacked(plan, t: np.ndarray) -> np.ndarray:
    """(9, N): CoM, velocity and acceleration at the times t."""
    return np.vstack([plan.com(t).T, plan.com_velocity(t).T, plan.com_acceleration(t).T])


def com_trajectory(plan, knot_period: float) -> PiecewisePolynomial:
    """(c; cdot; cddot) (9 rows) as cubic Hermites per segment (module docstring)."""
    pieces = []
    for start, end in plan_segments(plan):
        step = min(JERK_STEP, 0.25 * (end - start))
        knots = _knots(start, end, knot_period, 2 * step)
        values = _stacked(plan, knots)
        # Central differences inside the segment. At its start, a one-sided difference
        # forward; at its end the acceleration and jerk jump (the ZMP does), and the
        # plan at `end` is already the next segment's: its left limits are extrapolated
        # from three samples before it (a quadratic through them).
        ahead = plan.com_acceleration(knots + step).T
        behind = plan.com_acceleration(knots - step).T
        jerk = (ahead - behind) / (2 * step)
        a0, a1, a2 = plan.com_acceleration(start + step * np.arange(3.0))
        jerk[:, 0] = (-3 * a0 + 4 * a1 - a2) / (2 * step)
        a1, a2, a3 = plan.com_acceleration(end - step * np.arange(1.0, 4.0))
        values[6:, -1] = 3 * a1 - 3 * a2 + a3
        jerk[:, -1] = (2.5 * a1 - 4 * a2 + 1.5 * a3) / step
        derivatives = np.vstack([values[3:], jerk])
        pieces.append(PiecewisePolynomial.CubicHermite(knots, values, derivatives))
    return _concatenate(pieces)


def make_fast_zmp_planner(plan, name: str = "zmp_planner"):
    """A Diagram named like FootstepZmpPlanner with its output ports (zmp_desired,
    support_phase), as two TrajectorySources."""
    builder = DiagramBuilder()
    zmp = builder.AddNamedSystem("zmp_trajectory", TrajectorySource(zmp_trajectory(plan)))
    support = builder.AddNamedSystem(
        "support_phase_trajectory", TrajectorySource(support_trajectory(plan)))
    builder.ExportOutput(zmp.get_output_port(), "zmp_desired")
    builder.ExportOutput(support.get_output_port(), "support_phase")
    diagram = builder.Build()
    diagram.set_name(name)
    return diagram


def make_fast_com_planner(plan, knot_period: float, name: str = "com_planner"):
    """A Diagram named like ComPlanner with its output ports (com_desired,
    com_velocity_desired, com_acceleration_desired): a TrajectorySource of the stacked
    Hermite and a Demultiplexer."""
    builder = DiagramBuilder()
    source = builder.AddNamedSystem(
        "com_trajectory", TrajectorySource(com_trajectory(plan, knot_period)))
    split = builder.AddNamedSystem("com_split", Demultiplexer([3, 3, 3]))
    builder.Connect(source.get_output_port(), split.get_input_port())
    for index, port in enumerate(("com_desired", "com_velocity_desired",
                                  "com_acceleration_desired")):
        builder.ExportOutput(split.get_output_port(index), port)
    diagram = builder.Build()
    diagram.set_name(name)
    return diagram
