# Tests of the joint-space decoupling (7.64) against the closed forms of the two-link arm (7.53).
"""Tests of :mod:`drake_manip.decoupling` and :mod:`drake_manip.two_link`.

The expected values are the hand-derived point-mass dynamics of (7.53),
written out again here (not imported), and Drake's own MultibodyPlant
queries, which the closed forms are checked against first.
"""

import math

import numpy as np
import pytest
from pydrake.autodiffutils import AutoDiffXd
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.analysis import Simulator

from drake_manip.decoupling import JointSpaceDecoupling, JointSpaceDecoupling_
from drake_manip.models import TwoLinkParams, make_control_model, make_plant
from drake_manip.two_link import two_link_terms

G0 = 9.81
RNG = np.random.default_rng(753)
STATES = [(RNG.uniform(-math.pi, math.pi, 2), RNG.uniform(-3, 3, 2)) for _ in range(6)]


def hand_terms(q, w, m1, m2, l1, l2, vertical=True):
    """(7.53) for point masses, derived by hand: M, [m112 q1'q2' + m122 q2'^2, -m112/2 q1'^2], g."""
    q1, q2 = q
    c2, s2 = math.cos(q2), math.sin(q2)
    M = np.array([[m1 * l1**2 + m2 * (l1**2 + l2**2 + 2 * l1 * l2 * c2), m2 * (l2**2 + l1 * l2 * c2)],
                  [m2 * (l2**2 + l1 * l2 * c2), m2 * l2**2]])
    h = m2 * l1 * l2 * s2
    v = np.array([-2 * h * w[0] * w[1] - h * w[1] ** 2, h * w[0] ** 2])
    if vertical:
        g = G0 * np.array([(m1 + m2) * l1 * math.cos(q1) + m2 * l2 * math.cos(q1 + q2),
                           m2 * l2 * math.cos(q1 + q2)])
    else:
        g = np.zeros(2)
    return M, v, g


@pytest.mark.parametrize("plane", ["vertical", "horizontal"])
def test_plant_matches_closed_form_7_53(plane):
    params = dict(m1=1.7, m2=0.9, l1=0.8, l2=0.6, plane=plane)
    plant, _ = make_plant("two_link_arm", **params)
    context = plant.CreateDefaultContext()
    for q, w in STATES:
        plant.SetPositions(context, q)
        plant.SetVelocities(context, w)
        M, v, g = hand_terms(q, w, 1.7, 0.9, 0.8, 0.6, plane == "vertical")
        np.testing.assert_allclose(plant.CalcMassMatrix(context), M, atol=1e-12)
        np.testing.assert_allclose(plant.CalcBiasTerm(context), v, atol=1e-12)
        np.testing.assert_allclose(-plant.CalcGravityGeneralizedForces(context), g, atol=1e-12)
        terms = two_link_terms(q, w, TwoLinkParams(**params))
        np.testing.assert_allclose(terms.M, M, atol=1e-12)
        np.testing.assert_allclose(terms.v, v, atol=1e-12)
        np.testing.assert_allclose(terms.g, g, atol=1e-12)
        # The chapter's coefficients: v = [m112 q1'q2' + m122 q2'^2, -m112/2 q1'^2].
        np.testing.assert_allclose(
            [terms.m112 * w[0] * w[1] + terms.m122 * w[1] ** 2, -terms.m112 / 2 * w[0] ** 2], v,
            atol=1e-12)


def _fixed(system, x, a):
    context = system.CreateDefaultContext()
    system.get_input_port_estimated_state().FixValue(context, x)
    system.get_input_port_commanded_acceleration().FixValue(context, a)
    return context


def test_decoupling_is_M_tau_prime_plus_v_plus_g_plus_damping():
    damping = (0.4, 0.25)
    plant, _ = make_plant("two_link_arm", damping=damping)
    law = JointSpaceDecoupling(plant)
    for q, w in STATES:
        a = RNG.normal(size=2)
        context = _fixed(law, np.concatenate([q, w]), a)
        M, v, g = hand_terms(q, w, 2.0, 1.0, 1.0, 1.0)
        expected = M @ a + v + g + np.array(damping) * w
        np.testing.assert_allclose(law.get_output_port_generalized_force().Eval(context),
                                   expected, atol=1e-11)
        np.testing.assert_allclose(law.get_output_port_actuation().Eval(context), expected,
                                   atol=1e-11)


def test_decoupling_includes_reflected_rotor_inertia():
    plant, _ = make_plant("two_link_arm", rotor_inertia=(2e-4, 1e-4), gear_ratio=(50.0, 80.0))
    law = JointSpaceDecoupling(plant)
    q, w = STATES[0]
    a = np.array([0.7, -1.3])
    context = _fixed(law, np.concatenate([q, w]), a)
    M, v, g = hand_terms(q, w, 2.0, 1.0, 1.0, 1.0)
    M = M + np.diag([50.0**2 * 2e-4, 80.0**2 * 1e-4])
    np.testing.assert_allclose(law.get_output_port_generalized_force().Eval(context),
                               M @ a + v + g, atol=1e-11)


def test_control_model_estimates_scale_with_mass_scale():
    """A control model with masses off by 20% gives M^ = 1.2 M, g^ = 1.2 g, v^ = 1.2 v."""
    model, _ = make_control_model("two_link_arm", mass_scale=1.2, include_damping=False)
    law = JointSpaceDecoupling(model)
    q, w = STATES[1]
    a = np.array([-0.3, 2.0])
    context = _fixed(law, np.concatenate([q, w]), a)
    M, v, g = hand_terms(q, w, 2.0, 1.0, 1.0, 1.0)
    np.testing.assert_allclose(law.get_output_port_generalized_force().Eval(context),
                               1.2 * (M @ a + v + g), atol=1e-11)


def test_autodiff_gradient_is_the_mass_matrix():
    plant, _ = make_plant("two_link_arm")
    law = JointSpaceDecoupling_[AutoDiffXd](plant.ToScalarType[AutoDiffXd]())
    q, w = STATES[2]
    context = law.CreateDefaultContext()
    law.get_input_port_estimated_state().FixValue(
        context, np.array([AutoDiffXd(x) for x in np.concatenate([q, w])]))
    a = np.array([AutoDiffXd(0.5, [1.0, 0.0]), AutoDiffXd(-0.5, [0.0, 1.0])])
    law.get_input_port_commanded_acceleration().FixValue(context, a)
    tau = law.get_output_port_generalized_force().Eval(context)
    M, _, _ = hand_terms(q, w, 2.0, 1.0, 1.0, 1.0)
    np.testing.assert_allclose(np.vstack([t.derivatives() for t in tau]), M, atol=1e-12)
    converted = JointSpaceDecoupling(plant).ToAutoDiffXd()
    assert converted.control_model.num_velocities() == 2


def test_sampled_decoupling_holds_the_sample():
    plant, _ = make_plant("two_link_arm")
    law = JointSpaceDecoupling(plant, sampling_period=0.01)
    q, w = STATES[3]
    a = np.array([1.0, 2.0])
    context = _fixed(law, np.concatenate([q, w]), a)
    np.testing.assert_array_equal(law.get_output_port_generalized_force().Eval(context), [0, 0])
    simulator = Simulator(law, context)
    simulator.AdvanceTo(0.005)
    M, v, g = hand_terms(q, w, 2.0, 1.0, 1.0, 1.0)
    np.testing.assert_allclose(law.get_output_port_generalized_force().Eval(context),
                               M @ a + v + g, atol=1e-11)
    np.testing.assert_allclose(law.get_output_port_actuation().Eval(context), M @ a + v + g,
                               atol=1e-11)
    assert law.sampling_period == 0.01


def test_underactuated_model_has_no_actuation_output():
    plant, _ = make_plant("flexible_joint")
    law = JointSpaceDecoupling(plant)
    with pytest.raises(RuntimeError, match="not fully actuated"):
        law.get_output_port_actuation()
    assert law.get_output_port_generalized_force().size() == 2


def test_bad_arguments():
    with pytest.raises(ValueError, match="control_model must be a MultibodyPlant"):
        JointSpaceDecoupling("two_link_arm")
    with pytest.raises(ValueError, match="control_model must be finalized"):
        JointSpaceDecoupling(MultibodyPlant(0.0))
    plant, _ = make_plant("two_link_arm")
    with pytest.raises(ValueError, match="sampling_period must be positive"):
        JointSpaceDecoupling(plant, sampling_period=-0.1)


def test_cloned_contexts_keep_their_own_control_model_state():
    plant, _ = make_plant("two_link_arm", damping=DAMPING_FOR_CLONE)
    law = JointSpaceDecoupling(plant)
    (q, w), (q2, w2) = STATES[4], STATES[5]
    a = np.array([0.2, -0.4])
    context = _fixed(law, np.concatenate([q, w]), a)
    before = law.get_output_port_generalized_force().Eval(context).copy()
    clone = context.Clone()
    np.testing.assert_array_equal(law.get_output_port_generalized_force().Eval(clone), before)
    law.get_input_port_estimated_state().FixValue(clone, np.concatenate([q2, w2]))
    M, v, g = hand_terms(q2, w2, 2.0, 1.0, 1.0, 1.0)
    np.testing.assert_allclose(law.get_output_port_generalized_force().Eval(clone),
                               M @ a + v + g + np.array(DAMPING_FOR_CLONE) * w2, atol=1e-11)
    np.testing.assert_array_equal(law.get_output_port_generalized_force().Eval(context), before)


DAMPING_FOR_CLONE = (0.3, 0.6)
