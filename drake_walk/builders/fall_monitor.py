"""The simulator monitor that ends a run whose robot fell."""

from pydrake.systems.framework import EventStatus
from drake_walk.config.perturbations import ground_height


# The run stops as a fall when the body center leaves its nominal height by more than
# this.
FALL_HEIGHT_DEVIATION = 0.15  # [m]


def fall_monitor(walk):
    """A simulator monitor that stops the run once the body center's height is off by
    more than FALL_HEIGHT_DEVIATION (the robot fell)."""
    plant = walk.plant
    # The body center is the floating base: its height is a position of q itself;
    # measured above the ground under it (a tilted ground rises under the robot).
    x_index, y_index, height_index = walk.robot.floating_q_indices()[4:7]
    tilt = walk.ground_tilt_degrees
    # Up stairs or a ramp the body center rises with the planned CoM height.
    plan = getattr(walk, "plan", None)  # a dance has none
    plan = plan if not getattr(plan, "flat", True) else None
    nominal_height = None

    def monitor(root_context):
        nonlocal nominal_height
        context = plant.GetMyContextFromRoot(root_context)
        q = plant.GetPositions(context)
        height = q[height_index] - (ground_height(tilt, q[x_index], q[y_index])
                                    if any(tilt) else 0.0)
        if plan is not None:
            height -= plan.com(float(root_context.get_time()))[0, 2]
        if nominal_height is None:
            nominal_height = height
        if abs(height - nominal_height) > FALL_HEIGHT_DEVIATION:
            return EventStatus.ReachedTermination(None, "the robot fell")
        return EventStatus.Succeeded()

    return monitor


