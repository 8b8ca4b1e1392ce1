"""The servo command hold: resolved joint velocities to a continuous servo command."""

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import (
    Adder,
    ConstantVectorSource,
    LinearSystem,
    Multiplexer,
)

from drake_walk.plant.simulated_robot import SimulatedRobot


def add_servo_command_hold(builder: DiagramBuilder, sim: SimulatedRobot, resolver,
                           initial_q: np.ndarray) -> None:
    """Feeds the resolver's joint commands to the servos with a first-order hold.

    Between control ticks the position command moves on at the resolved joint velocity:
    q_command = q_initial + integral of the resolver's joint velocities, summed at the
    plant's step by a discrete LinearSystem (C++: nothing in Python runs every plant
    step). A command held constant would step every tick and kick the soles with a
    torque impulse each time. It equals the resolver's own integration up to one plant
    step of lag.
    """
    plant = sim.plant
    actuated_v = sim.actuated_v_indices()
    n, h = len(actuated_v), plant.time_step()
    integrator = builder.AddNamedSystem("servo_velocity_integrator", LinearSystem(
        A=np.eye(n), B=h * np.eye(n), C=np.eye(n), D=np.zeros((n, n)), time_period=h))
    start = builder.AddNamedSystem("servo_initial_positions", ConstantVectorSource(
        np.asarray(initial_q, dtype=float)[actuated_v + 1]))
    positions = builder.AddNamedSystem("servo_position_command", Adder(2, n))
    state = builder.AddNamedSystem("servo_state_command", Multiplexer([n, n]))
    velocity = resolver.GetOutputPort("servo_velocity_desired")
    builder.Connect(velocity, integrator.get_input_port())
    builder.Connect(start.get_output_port(), positions.get_input_port(0))
    builder.Connect(integrator.get_output_port(), positions.get_input_port(1))
    builder.Connect(positions.get_output_port(), state.get_input_port(0))
    builder.Connect(velocity, state.get_input_port(1))
    builder.Connect(state.get_output_port(), sim.desired_state_input())
