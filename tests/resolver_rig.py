"""A kinematic resolver of the humanoid alone, its inputs fixed, run tick by tick: the
rig of the resolver tests of the compliant ground (sole sink, sole tilt, foot force feedback)."""

import numpy as np
from humanoid_model import make_humanoid_plant, nominal_posture
from pydrake.common.value import AbstractValue

from drake_walk.systems.kinematic_resolver import KinematicResolver

DT = 0.005  # [s], the control period
COM_HEIGHT = 0.687  # [m]


def resolver_rig(**options):
    """A KinematicResolver of the humanoid (KinematicResolver options as keywords) with
    fixed inputs, its soles planned where the nominal posture has them; returns
    (resolver, run, planned sole poses, left and right sole xy). run(support, zmp,
    ticks, tilt, forces) runs `ticks` updates with those inputs and returns the
    commanded sole poses; run.context is the resolver's context."""
    plant, humanoid = make_humanoid_plant()
    q0 = nominal_posture(humanoid, COM_HEIGHT)
    resolver = KinematicResolver(humanoid, q0, DT, COM_HEIGHT, initial_base=1, **options)
    context = resolver.CreateDefaultContext()
    plant_context = plant.CreateDefaultContext()
    plant.SetPositions(plant_context, q0)
    soles = humanoid.sole_frames()
    planned = [frame.CalcPoseInWorld(plant_context) for frame in soles]
    for name, value in {"com_velocity_command": np.zeros(2),
                        "body_orientation_desired": np.zeros(3),
                        "left_sole_velocity_desired": np.zeros(6),
                        "right_sole_velocity_desired": np.zeros(6)}.items():
        resolver.GetInputPort(name).FixValue(context, value)
    for side, pose in zip(("left", "right"), planned):
        resolver.GetInputPort(f"{side}_sole_pose_desired").FixValue(
            context, AbstractValue.Make(pose))
    arms = q0[humanoid.arm_q_indices()]
    resolver.GetInputPort("arm_positions_desired").FixValue(context, arms)
    resolver.GetInputPort("arm_velocities_desired").FixValue(context, np.zeros(len(arms)))

    def run(support, zmp, ticks=200, tilt=None, forces=None):
        resolver.GetInputPort("support_phase").FixValue(context, [float(support)])
        if resolver.HasInputPort("zmp_desired"):
            resolver.GetInputPort("zmp_desired").FixValue(context, np.asarray(zmp))
        if tilt is not None:
            resolver.GetInputPort("base_sole_tilt").FixValue(context, tilt)
        if forces is not None:
            resolver.GetInputPort("foot_normal_forces").FixValue(context, forces)
        for _ in range(ticks):
            context.SetDiscreteState(resolver.EvalUniquePeriodicDiscreteUpdate(context))
            context.SetTime(context.get_time() + DT)
        plant.SetPositions(plant_context, resolver.GetOutputPort("q_desired").Eval(context))
        return [frame.CalcPoseInWorld(plant_context) for frame in soles]

    run.context = context  # to fix the inputs an option adds (com_desired, ...)
    left, right = (pose.translation()[:2] for pose in planned)
    return resolver, run, planned, left, right
