"""The servo feed-forward: static torques for gravity and the planned ground reaction."""

import numpy as np
import pytest
from humanoid_model import make_humanoid_plant, nominal_posture
from numpy.testing import assert_allclose
from pydrake.multibody.tree import JacobianWrtVariable
from pydrake.systems.analysis import Simulator

from drake_walk.plant.servo_feedforward import ServoFeedforward, load_share_left


def test_load_share_follows_the_zmp_between_the_soles():
    left, right = np.array([0.0, 0.09]), np.array([0.0, -0.09])
    assert load_share_left(np.zeros(2), left, right, support=0) == pytest.approx(0.5)
    assert load_share_left(np.array([0.0, 0.045]), left, right, 0) == pytest.approx(0.75)
    assert load_share_left(np.array([0.3, 0.2]), left, right, 0) == 1.0  # clipped
    assert load_share_left(np.zeros(2), left, right, support=1) == 1.0
    assert load_share_left(np.zeros(2), left, right, support=2) == 0.0


@pytest.mark.parametrize("support, zmp", [(0, (0.0, 0.0)), (1, (0.0, 0.09))])
def test_torques_balance_gravity_with_the_planned_reaction(support, zmp):
    """With the torques applied, gravity and the planned sole forces, the joint rows of
    the static equation vanish by construction, and so do the floating base's rows
    (nothing left for the base to fall with) when the reaction's CoP is under the CoM."""
    plant, humanoid = make_humanoid_plant()
    q = nominal_posture(humanoid)
    actuated = np.concatenate([limb.v_indices for limb in humanoid.limbs.values()])
    system = ServoFeedforward(humanoid, actuated, period=0.005)
    context = system.CreateDefaultContext()
    system.GetInputPort("q_desired").FixValue(context, q)
    system.GetInputPort("zmp_desired").FixValue(context, np.array(zmp))
    system.GetInputPort("com_acceleration_desired").FixValue(context, np.zeros(3))
    system.GetInputPort("support_phase").FixValue(context, [float(support)])
    Simulator(system, context).AdvanceTo(1e-4)  # the update at t = 0 has run
    tau = system.get_output_port().Eval(context)

    plant_context = plant.CreateDefaultContext()
    plant.SetPositions(plant_context, q)
    generalized = plant.CalcGravityGeneralizedForces(plant_context)
    weight = plant.CalcTotalMass(plant_context) * 9.81
    shares = {0: (0.5, 0.5), 1: (1.0, 0.0)}[support]
    for limb, share in zip(("left_leg", "right_leg"), shares):
        J = plant.CalcJacobianTranslationalVelocity(
            plant_context, JacobianWrtVariable.kV, humanoid.end_frame(limb), np.zeros(3),
            plant.world_frame(), plant.world_frame())
        generalized = generalized + J.T @ np.array([0.0, 0.0, share * weight])
    generalized[actuated] += tau
    assert_allclose(generalized[actuated], 0.0, atol=1e-9)
    if support == 0:  # CoM over the midpoint of the soles: the base is in balance too
        base = humanoid.floating_v_indices()
        assert_allclose(generalized[base], 0.0, atol=1e-6 * weight)
    assert np.abs(tau).max() > 10.0  # the legs do carry the weight
