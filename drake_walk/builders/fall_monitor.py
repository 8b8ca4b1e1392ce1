"""The simulator monitor that ends a run whose robot fell (drake_walk.analysis.falls)."""

from pydrake.systems.framework import EventStatus

from drake_walk.analysis.falls import body_tilt, first_fall
from drake_walk.builders.stepping import context_of
from drake_walk.config.perturbations import ground_height

# The monitor judges the state this often: a fall takes a few hundred milliseconds,
# and the CoM costs a kinematics pass that every plant step need not pay.
CHECK_PERIOD = 0.01  # [s]


def fall_monitor(run):
    """A simulator monitor that stops the run at the first fall (a body other than the
    soles on the ground, the CoM dropped, the body center tilted: see
    drake_walk.analysis.falls), judged from the plant's true state every CHECK_PERIOD.

    `run` is a WalkDiagram or DanceDiagram: its plant, robot, ground tilt, contact
    monitor and, for a walk, the plan whose CoM height is the reference (a dance's is
    the height the robot stands at when the run starts)."""
    plant, robot = run.plant, run.robot
    instances = [robot.model_instance]
    quaternion = robot.floating_q_indices()[:4]
    tilt = run.ground_tilt_degrees
    plan = getattr(run, "plan", None)
    contacts = run.contact_monitor
    leg_length = robot.leg_length()
    state = dict(next_check=0.0, reference=None)

    def monitor(root_context):  # a Diagram's root context or a stepped LoopContext
        time = root_context.get_time()
        # (Within round-off: the checks fall on control ticks, where a stepped loop
        # calls the monitor.)
        if time < state["next_check"] - 1e-9:
            return EventStatus.Succeeded()
        state["next_check"] = time + CHECK_PERIOD
        context = context_of(plant, root_context)
        com = plant.CalcCenterOfMassPositionInWorld(context, instances)
        height = com[2] - (ground_height(tilt, com[0], com[1]) if any(tilt) else 0.0)
        if plan is not None:
            reference = float(plan.com(time)[0, 2])
        else:
            if state["reference"] is None:
                state["reference"] = height
            reference = state["reference"]
        non_sole = None
        if contacts is not None:
            non_sole = contacts.GetOutputPort("non_sole_contacts").Eval(
                context_of(contacts, root_context))
        fall = first_fall([time], [reference - height],
                          [body_tilt(plant.GetPositions(context)[quaternion])],
                          non_sole, leg_length)
        if fall is not None:
            return EventStatus.ReachedTermination(None, fall.describe())
        return EventStatus.Succeeded()

    return monitor
