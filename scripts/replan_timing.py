"""Time the exact replans of an online walk: the bundled steered tour,
planned without a simulator, every liftoff timed.

    python scripts/replan_timing.py [--out DIR] [--quick]

Two figures per replan, measured interleaved on the same states: the ZMP/CoM replan
alone (`replan_zmp_and_com`: the sweep from the CoM state) and the whole online replan
(`replan_walk`: footsteps from the command, the footstep plan, the ZMP/CoM replan, the
swing trajectories and the checks). Prints the medians and maxima and writes
replan_timing.json into DIR.
"""

import argparse
import json
import time
from pathlib import Path

import numpy as np

from drake_walk.gait import (
    FootstepPlan,
    GaitParameters,
    Side,
    StepLimits,
    advance_walk,
    initial_walk_state,
    replan_walk,
    replan_zmp_and_com,
    steps_ahead,
)
from drake_walk.common.paths import scenarios_dir
from drake_walk.config.scenario import load_scenario

DT = 0.005  # [s], the control period


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", default="replan_timing", help="output folder")
    parser.add_argument("--quick", action="store_true", help="fewer repeats")
    args = parser.parse_args()
    repeats = 20 if args.quick else 200

    scenario = load_scenario(scenarios_dir() / "steered_tour.yaml")
    gait: GaitParameters = scenario.gait
    limits = StepLimits.for_robot(
        [(leg.sole.length, leg.sole.width) for leg in scenario.robot_description().legs],
        gait)
    rows = [(c.time, limits.clip((c.forward, c.lateral, c.yaw_rate), gait.step_period))
            for c in scenario.walk.commands]
    state = initial_walk_state((0, gait.half_step_width, 0), (0, -gait.half_step_width, 0),
                               gait)
    solve, full, solve_cpu, full_cpu = [], [], [], []
    t, end = 0.0, rows[-1][0] + 4 * gait.step_period
    while t < end:
        command = np.zeros(3)
        for start, u in rows:
            if start <= t + 1e-9:
                command = u
        piece = state.piece
        due = piece.next_replan_time
        if due is not None and due <= t + 0.5 * DT:
            # The inputs of this replan, then both timed on them, interleaved.
            t_r = due
            swing = piece.footsteps.steps[piece.next_step].side
            feet = piece.footsteps.foot_poses(t_r)
            steps = steps_ahead(feet, swing, state.reference, command, t_r, t_r,
                                gait.step_period, limits)
            footsteps = FootstepPlan(feet[Side.LEFT], feet[Side.RIGHT], tuple(steps),
                                     initial_standing_time=t_r / 2,
                                     start_shift_time=t_r / 2)
            sample = piece.plan.sample(t_r)
            for _ in range(repeats):
                start, cpu = time.perf_counter(), time.thread_time()
                replan_zmp_and_com(footsteps, gait, t_r, sample.com, sample.com_velocity)
                solve.append(time.perf_counter() - start)
                solve_cpu.append(time.thread_time() - cpu)
                start, cpu = time.perf_counter(), time.thread_time()
                replan_walk(piece, state.reference, command, gait, limits)
                full.append(time.perf_counter() - start)
                full_cpu.append(time.thread_time() - cpu)
        state = advance_walk(state, t, DT, command, gait, limits)
        t = round(t + DT, 9)
    def spread(values):
        return {"median": 1e6 * float(np.median(values)),
                "p99": 1e6 * float(np.percentile(values, 99)),
                "max": 1e6 * float(np.max(values))}

    result = {
        "replans": state.replans, "refused": state.rejected, "repeats": repeats,
        "largest_com_jump": state.max_jump, "largest_zmp_offset_m": state.max_zmp_offset,
        # Wall time, and this thread's CPU time (what preemption by other processes on
        # a loaded machine does not inflate).
        "zmp_com_replan_us": spread(solve), "zmp_com_replan_cpu_us": spread(solve_cpu),
        "online_replan_us": spread(full), "online_replan_cpu_us": spread(full_cpu),
    }
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "replan_timing.json").write_text(json.dumps(result, indent=2) + "\n")
    solve_text = ", ".join(f"{k} {v:.0f}" for k, v in result["zmp_com_replan_us"].items())
    solve_cpu_text = ", ".join(f"{k} {v:.0f}"
                               for k, v in result["zmp_com_replan_cpu_us"].items())
    full_text = ", ".join(f"{k} {v:.0f}" for k, v in result["online_replan_us"].items())
    full_cpu_text = ", ".join(f"{k} {v:.0f}"
                              for k, v in result["online_replan_cpu_us"].items())
    print(f"replan_timing: {state.replans} replans ({state.rejected} refused), largest "
          f"CoM jump {state.max_jump:.1e}; ZMP/CoM replan [us] wall {solve_text}; CPU "
          f"{solve_cpu_text}; whole online replan [us] wall {full_text}; CPU "
          f"{full_cpu_text}; wrote {out}")


if __name__ == "__main__":
    main()
