"""Which form of each Fig. 4 block a walking diagram is built from.

`WalkBlocks(fast=False)` builds the reference systems (readable LeafSystems named after
the paper's blocks); `WalkBlocks(fast=True)` builds, where the block's math allows it,
a faster form behind the same name and the same ports:

=====================  ==========================================  =================
block                  fast form                                   held to reference
=====================  ==========================================  =================
zmp_planner            PiecewisePolynomial TrajectorySources       exact (round-off)
com_planner            Hermite TrajectorySource + Demultiplexer    ~3e-11 m
walking_controller     Multiplexer + MatrixGain (Eq. 31)           round-off
zmp_desired_filter     discrete LinearSystem                       round-off
zmp_estimator          scalar sums in Python (FastZmpEstimator)    round-off
com_estimator          one forward kinematics (FastComEstimator)   round-off
=====================  ==========================================  =================

(`tests/test_fast_blocks.py` states and checks each tolerance over a whole walk.) The
other blocks (swing_foot_planner, kinematic_resolver, the measured-ZMP filter, which
holds on NaN, ground_contact_monitor, servo_feedforward) have one form.
"""

from dataclasses import dataclass

from drake_walk.systems.com_estimator import ComEstimator
from drake_walk.systems.com_planner import ComPlanner
from drake_walk.systems.fast_com_estimator import FastComEstimator
from drake_walk.systems.fast_linear import make_fast_walking_controller, make_fast_zmp_filter
from drake_walk.systems.fast_planners import make_fast_com_planner, make_fast_zmp_planner
from drake_walk.systems.fast_zmp_estimator import FastZmpEstimator
from drake_walk.systems.footstep_zmp_planner import FootstepZmpPlanner
from drake_walk.systems.walking_controller import WalkingController
from drake_walk.systems.zmp_estimator import ZmpEstimator
from drake_walk.systems.zmp_filter import ZmpFilter


@dataclass(frozen=True)
class WalkBlocks:
    """Factories of the Fig. 4 blocks, in their reference or fast form."""

    fast: bool = True
    control_period: float = 0.005  # [s], the CoM plan's knot spacing in the fast form

    def zmp_planner(self, plan):
        return make_fast_zmp_planner(plan) if self.fast else FootstepZmpPlanner(plan)

    def com_planner(self, plan):
        return (make_fast_com_planner(plan, self.control_period) if self.fast
                else ComPlanner(plan))

    def walking_controller(self, k_p, k_c, omega_n, feedforward_only=False,
                           validate=True):
        """`validate=False` runs gains outside the stable region (gain maps)."""
        if self.fast:
            return make_fast_walking_controller(k_p, k_c, omega_n,
                                                feedforward_only=feedforward_only,
                                                validate=validate)
        return WalkingController(k_p, k_c, omega_n, feedforward_only=feedforward_only,
                                 validate=validate)

    def zmp_filter(self, name: str, time_constant: float, period: float, initial_zmp,
                   never_nan: bool):
        """`never_nan`: the filtered signal is never NaN (a plan), so the filter need
        not hold on NaN and may be a LinearSystem."""
        if self.fast and never_nan:
            return make_fast_zmp_filter(time_constant, period, initial_zmp, name)
        return ZmpFilter(time_constant, period, initial_zmp)

    def zmp_estimator(self, plant, sole_body_names, contact_plane: bool = False):
        return (FastZmpEstimator if self.fast else ZmpEstimator)(
            plant, sole_body_names, contact_plane=contact_plane)

    def com_estimator(self, robot, plant_num_positions: int, plant_num_velocities: int,
                      sole_tilt: bool = False):
        return (FastComEstimator if self.fast else ComEstimator)(
            robot, plant_num_positions, plant_num_velocities, sole_tilt=sole_tilt)
