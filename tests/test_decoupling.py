# Tests of the joint-space decoupling (7.64) against the closed forms of the two-link arm (7.53).
"""Tests of :mod:`drake_manip.control.decoupling` and :mod:`drake_manip.design.two_link`.

The expected values are the hand-derived point-mass dynamics of (7.53),
written out again here (not imported), and Drake's own MultibodyPlant
queries, which the closed forms are checked against first: M a + C v - tau_g,
and (7.64) as one ``CalcInverseDynamics`` pass with the force elements
evaluated directly on the control model (what the decoupling must compute).
"""

import math

import numpy as np
import pytest
from pydrake.autodiffutils import AutoDiffXd
from pydrake.math import RigidTransform
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import (FixedOffsetFrame, MultibodyForces, RevoluteJoint, RotationalInertia,
                                    SpatialInertia)
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, Linearize

from drake_manip.control.decoupling import JointSpaceDecoupling, JointSpaceDecoupling_
from drake_manip.robots.models import TwoLinkParams, make_control_model, make_plant
from drake_manip.control.servo import LinearUnitMassServo
from drake_manip.design.two_link import two_link_terms
from plants import two_link_hand_terms

RNG = np.random.default_rng(753)
STATES = [(RNG.uniform(-math.pi, math.pi, 2), RNG.uniform(-3, 3, 2)) for _ in range(6)]


@pytest.mark.parametrize("plane", ["vertical", "horizontal"])
def test_plant_matches_closed_form_7_53(plane):
    params = dict(m1=1.7, m2=0.9, l1=0.8, l2=0.6, plane=plane)
    plant, _ = make_plant("two_link_arm", **params)
    context = plant.CreateDefaultContext()
    for q, w in STATES:
        plant.SetPositions(context, q)
        plant.SetVelocities(context, w)
        M, v, g = two_link_hand_terms(q, w, 1.7, 0.9, 0.8, 0.6, plane == "vertical")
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
        M, v, g = two_link_hand_terms(q, w, 2.0, 1.0, 1.0, 1.0)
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
    M, v, g = two_link_hand_terms(q, w, 2.0, 1.0, 1.0, 1.0)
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
    M, v, g = two_link_hand_terms(q, w, 2.0, 1.0, 1.0, 1.0)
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
    M, _, _ = two_link_hand_terms(q, w, 2.0, 1.0, 1.0, 1.0)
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
    M, v, g = two_link_hand_terms(q, w, 2.0, 1.0, 1.0, 1.0)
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
    M, v, g = two_link_hand_terms(q2, w2, 2.0, 1.0, 1.0, 1.0)
    np.testing.assert_allclose(law.get_output_port_generalized_force().Eval(clone),
                               M @ a + v + g + np.array(DAMPING_FOR_CLONE) * w2, atol=1e-11)
    np.testing.assert_array_equal(law.get_output_port_generalized_force().Eval(context), before)


DAMPING_FOR_CLONE = (0.3, 0.6)


def one_pass(plant, x, a):
    """(7.64) as one recursive pass with the plant's force elements, evaluated directly."""
    context = plant.CreateDefaultContext()
    plant.SetPositionsAndVelocities(context, x)
    forces = MultibodyForces(plant)
    plant.CalcForceElementsContribution(context, forces)
    return plant.CalcInverseDynamics(context, a, forces)


def test_decoupling_equals_closed_form_and_one_pass_to_1e_12():
    damping = (0.4, 0.25)
    plant, _ = make_plant("two_link_arm", damping=damping)
    law = JointSpaceDecoupling(plant)
    for q, w in STATES:
        x, a = np.concatenate([q, w]), RNG.normal(size=2)
        tau = law.get_output_port_generalized_force().Eval(_fixed(law, x, a))
        M, v, g = two_link_hand_terms(q, w, 2.0, 1.0, 1.0, 1.0)
        np.testing.assert_allclose(tau, M @ a + v + g + np.array(damping) * w, rtol=0, atol=1e-12)
        np.testing.assert_allclose(tau, one_pass(plant, x, a), rtol=0, atol=1e-12)


def test_seven_dof_decoupling_is_M_a_plus_bias_minus_gravity_plus_damping():
    plant, _ = make_plant("iiwa14")
    law = JointSpaceDecoupling(plant)
    n = plant.num_velocities()
    damping = np.concatenate([plant.get_joint(i).default_damping_vector()
                              for i in plant.GetJointIndices()])
    assert damping.shape == (n,)
    context = plant.CreateDefaultContext()
    rng = np.random.default_rng(764)
    for _ in range(4):
        q, w, a = rng.uniform(-1.5, 1.5, n), rng.uniform(-2, 2, n), rng.normal(size=n)
        plant.SetPositions(context, q)
        plant.SetVelocities(context, w)
        expected = (plant.CalcMassMatrix(context) @ a + plant.CalcBiasTerm(context)
                    - plant.CalcGravityGeneralizedForces(context) + damping * w)
        x = np.concatenate([q, w])
        tau = law.get_output_port_actuation().Eval(_fixed(law, x, a))
        scale = max(1.0, np.abs(expected).max())
        np.testing.assert_allclose(tau, expected, rtol=0, atol=1e-12 * scale)
        np.testing.assert_allclose(tau, one_pass(plant, x, a), rtol=0, atol=1e-12 * scale)


def permuted_actuator_arm():
    """Two point-mass links on revolute joints, actuators added in reverse joint order: B = [[0, 1], [1, 0]]."""
    plant = MultibodyPlant(0.0)
    parent, joints = plant.world_body(), []
    for i, (mass, length) in enumerate(((2.0, 1.0), (1.0, 1.0))):
        body = plant.AddRigidBody(f"link{i + 1}", SpatialInertia.MakeFromCentralInertia(
            mass, [length, 0.0, 0.0], RotationalInertia(0.0, 0.0, 0.0)))
        frame = parent.body_frame()
        if i > 0:
            frame = plant.AddFrame(FixedOffsetFrame(f"elbow{i}", frame, RigidTransform([1.0, 0.0, 0.0])))
        joints.append(plant.AddJoint(RevoluteJoint(f"joint{i + 1}", frame, body.body_frame(),
                                                   [0.0, 1.0, 0.0])))
        parent = body
    for joint in reversed(joints):
        plant.AddJointActuator(f"motor of {joint.name()}", joint)
    plant.Finalize()
    return plant


def test_actuation_is_B_pseudoinverse_tau_for_a_permuted_actuation_matrix():
    plant = permuted_actuator_arm()
    B = plant.MakeActuationMatrix()
    np.testing.assert_array_equal(B, [[0.0, 1.0], [1.0, 0.0]])
    for period in (None, 0.01):
        law = JointSpaceDecoupling(plant, sampling_period=period)
        assert law.fully_actuated
        for q, w in STATES[:3]:
            x, a = np.concatenate([q, w]), RNG.normal(size=2)
            context = _fixed(law, x, a)
            if period is not None:
                Simulator(law, context).AdvanceTo(0.5 * period)
            tau = law.get_output_port_generalized_force().Eval(context)
            np.testing.assert_allclose(tau, one_pass(plant, x, a), rtol=0, atol=1e-12)
            np.testing.assert_array_equal(law.get_output_port_actuation().Eval(context), tau[::-1])


def test_autodiff_decoupling_equals_float_and_converts_in_a_closed_loop():
    plant, _ = make_plant("two_link_arm", damping=(0.4, 0.25))
    law = JointSpaceDecoupling(plant)
    law_ad = law.ToAutoDiffXd()
    assert isinstance(law_ad, JointSpaceDecoupling_[AutoDiffXd])
    assert law_ad.fully_actuated and law_ad.sampling_period is None
    for q, w in STATES:
        x, a = np.concatenate([q, w]), RNG.normal(size=2)
        context = law_ad.CreateDefaultContext()
        law_ad.get_input_port_estimated_state().FixValue(context, [AutoDiffXd(v) for v in x])
        law_ad.get_input_port_commanded_acceleration().FixValue(context, [AutoDiffXd(v) for v in a])
        tau = law_ad.get_output_port_actuation().Eval(context)
        np.testing.assert_allclose([t.value() for t in tau], one_pass(plant, x, a), rtol=0, atol=1e-12)


def test_decoupled_unit_masses_linearize_to_the_servo_poles():
    """Servo + decoupling on the arm they model: Linearize (AutoDiffXd) gives s^2 + k'_v s + k'_p per joint."""
    plant, _ = make_plant("two_link_arm")
    kp, kv = np.array([16.0, 49.0]), np.array([4.0, 7.0])
    builder = DiagramBuilder()
    builder.AddSystem(plant)
    servo = builder.AddSystem(LinearUnitMassServo(2, kp=kp, kv=kv))
    law = builder.AddSystem(JointSpaceDecoupling(make_plant("two_link_arm")[0]))
    goal = builder.AddSystem(ConstantVectorSource([0.3, -0.5, 0.0, 0.0]))
    builder.Connect(plant.get_state_output_port(), servo.get_input_port_estimated_state())
    builder.Connect(plant.get_state_output_port(), law.get_input_port_estimated_state())
    builder.Connect(goal.get_output_port(), servo.get_input_port_desired_state())
    builder.Connect(servo.get_output_port_commanded_acceleration(),
                    law.get_input_port_commanded_acceleration())
    builder.Connect(law.get_output_port_actuation(), plant.get_actuation_input_port())
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    plant.SetPositions(plant.GetMyMutableContextFromRoot(context), [0.3, -0.5])
    poles = np.sort_complex(np.linalg.eigvals(Linearize(diagram, context).A()))
    designed = np.sort_complex(np.concatenate([np.roots([1.0, kv[i], kp[i]]) for i in range(2)]))
    np.testing.assert_allclose(poles, designed, atol=1e-9)


def test_control_model_of_the_wrong_scalar_type():
    plant, _ = make_plant("two_link_arm")
    with pytest.raises(ValueError, match="control_model must be a MultibodyPlant of scalar type AutoDiffXd"):
        JointSpaceDecoupling_[AutoDiffXd](plant)
