# Tests of joint PD control (7.20, 7.59) against numpy, Drake's PidController and closed forms.
"""Tests of :mod:`drake_manip.control.pd`.

Independent answers: the law written out with numpy, Drake's C++
``PidController`` (ki = 0), gravity from a separate MultibodyPlant and from the
closed form of the two-link point-mass arm, and the poles of m s^2 + kv s + kp.
"""

import math

import numpy as np
import pytest
from pydrake.autodiffutils import AutoDiffXd
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import RevoluteJoint, SpatialInertia, UnitInertia
from pydrake.systems.analysis import Simulator
from pydrake.systems.controllers import PidController
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, Linearize

from drake_manip.robots.models import make_plant
from drake_manip.control.pd import PDController
from plants import add_prismatic_mass

G = 9.81
RNG = np.random.default_rng(759)


def _prismatic(mass=1.0):
    """A body of ``mass`` on a prismatic joint along x, one actuator (built here, no URDF)."""
    plant = MultibodyPlant(0.0)
    add_prismatic_mass(plant, mass)
    return plant


def _reversed_actuators():
    """Two revolute joints whose actuators are declared in reverse order: B is a permutation."""
    plant = MultibodyPlant(0.0)
    inertia = SpatialInertia.SolidSphereWithMass(1.0, 0.1)
    b1 = plant.AddRigidBody("b1", inertia)
    b2 = plant.AddRigidBody("b2", inertia)
    j1 = plant.AddJoint(RevoluteJoint("j1", plant.world_frame(), b1.body_frame(), [0, 0, 1]))
    j2 = plant.AddJoint(RevoluteJoint("j2", b1.body_frame(), b2.body_frame(), [0, 0, 1]))
    plant.AddJointActuator("a2", j2)
    plant.AddJointActuator("a1", j1)
    plant.Finalize()
    return plant


def _gravity_closed_form(q, m1=2.0, m2=1.0, l1=1.0, l2=1.0):
    """g(q) = dV/dq of the vertical two-link arm with point masses at the link ends.

    V = m1 g l1 sin q1 + m2 g (l1 sin q1 + l2 sin(q1 + q2)) (q = 0 horizontal, q1 > 0 raises it).
    """
    q1, q2 = q
    g2 = m2 * G * l2 * math.cos(q1 + q2)
    g1 = (m1 + m2) * G * l1 * math.cos(q1) + g2
    return np.array([g1, g2])


def _fix(system, x, xd):
    context = system.CreateDefaultContext()
    system.get_input_port_estimated_state().FixValue(context, x)
    system.get_input_port_desired_state().FixValue(context, xd)
    return context


def _tau(pd, context):
    return np.asarray(pd.get_output_port_generalized_force().Eval(context))


# ----------------------------------------------------------------------------- the law

def test_pd_law_per_joint():
    kp, kv = np.array([100.0, 40.0, 7.0]), np.array([20.0, 3.0, 0.5])
    pd = PDController(kp, kv)
    x, xd = RNG.normal(size=6), RNG.normal(size=6)
    expected = -kp * (x[:3] - xd[:3]) - kv * (x[3:] - xd[3:])
    np.testing.assert_allclose(_tau(pd, _fix(pd, x, xd)), expected, atol=1e-12)
    np.testing.assert_array_equal(pd.gains[0], kp)


def test_scalar_gains_with_num_dofs():
    pd = PDController(5.0, 2.0, num_dofs=2)
    x, xd = np.array([1.0, 2.0, 3.0, 4.0]), np.zeros(4)
    np.testing.assert_allclose(_tau(pd, _fix(pd, x, xd)), [-5 - 6, -10 - 8])


def test_same_output_as_drake_pid_controller():
    """Drake's PidController: control = kp (q_d - q) + kd (v_d - v) with ki = 0."""
    kp, kv = np.array([30.0, 12.0]), np.array([4.0, 1.5])
    pd = PDController(kp, kv)
    pid = PidController(kp=kp, ki=np.zeros(2), kd=kv)
    for _ in range(5):
        x, xd = RNG.normal(size=4), RNG.normal(size=4)
        pid_context = _fix(pid, x, xd)
        expected = pid.get_output_port_control().Eval(pid_context)
        np.testing.assert_allclose(_tau(pd, _fix(pd, x, xd)), expected, rtol=1e-14, atol=1e-12)


# ----------------------------------------------------------------------------- gravity

@pytest.mark.parametrize("q", [(0.0, 0.0), (0.7, -1.2), (-2.0, 2.5), (math.pi / 2, 0.0)])
def test_gravity_compensation(q):
    model, _ = make_plant("two_link_arm")
    reference, _ = make_plant("two_link_arm")  # an independent plant for the expected value
    kp, kv = np.array([50.0, 20.0]), np.array([5.0, 2.0])
    pd = PDController(kp, kv, control_model=model, gravity_compensation=True)
    v = np.array([0.3, -0.4])
    x, xd = np.concatenate([q, v]), np.array([0.1, 0.2, 0.0, 0.0])
    pd_part = -kp * (np.asarray(q) - xd[:2]) - kv * v
    ref_context = reference.CreateDefaultContext()
    reference.SetPositions(ref_context, q)
    g_drake = -reference.CalcGravityGeneralizedForces(ref_context)
    np.testing.assert_allclose(g_drake, _gravity_closed_form(q), atol=1e-10)
    tau = _tau(pd, _fix(pd, x, xd))
    np.testing.assert_allclose(tau, pd_part + g_drake, atol=1e-10)
    np.testing.assert_allclose(tau, pd_part + _gravity_closed_form(q), atol=1e-10)


def test_no_gravity_term_without_gravity_compensation():
    model, _ = make_plant("two_link_arm")
    pd = PDController(10.0, 1.0, control_model=model)
    x = np.array([0.5, 0.5, 0.0, 0.0])
    np.testing.assert_allclose(_tau(pd, _fix(pd, x, np.zeros(4))), [-5.0, -5.0], atol=1e-12)


def test_control_model_context_is_per_context():
    """Two contexts of one controller, evaluated alternately, each with its own g(q)."""
    model, _ = make_plant("two_link_arm")
    pd = PDController(0.0, 0.0, control_model=model, gravity_compensation=True)
    qa, qb = np.array([0.3, 0.9]), np.array([-1.1, 0.4])
    ca = _fix(pd, np.concatenate([qa, [0, 0]]), np.zeros(4))
    cb = _fix(pd, np.concatenate([qb, [0, 0]]), np.zeros(4))
    for _ in range(3):
        np.testing.assert_allclose(_tau(pd, ca), _gravity_closed_form(qa), atol=1e-10)
        np.testing.assert_allclose(_tau(pd, cb), _gravity_closed_form(qb), atol=1e-10)
    # A new estimated state invalidates that context's model context, and only that one.
    qc = np.array([2.0, -0.5])
    pd.get_input_port_estimated_state().FixValue(ca, np.concatenate([qc, [0, 0]]))
    np.testing.assert_allclose(_tau(pd, ca), _gravity_closed_form(qc), atol=1e-10)
    np.testing.assert_allclose(_tau(pd, cb), _gravity_closed_form(qb), atol=1e-10)


# ----------------------------------------------------------------------------- actuation

def test_actuation_identity():
    model, _ = make_plant("two_link_arm")
    pd = PDController([3.0, 4.0], [1.0, 1.0], control_model=model)
    context = _fix(pd, np.array([1.0, 1.0, 0.0, 0.0]), np.zeros(4))
    u = pd.get_output_port_actuation().Eval(context)
    np.testing.assert_allclose(u, [-3.0, -4.0], atol=1e-12)


def test_actuation_is_pseudoinverse_of_b_times_tau():
    model = _reversed_actuators()
    B = model.MakeActuationMatrix()
    assert not np.array_equal(B, np.eye(2))
    pd = PDController([3.0, 4.0], [1.0, 2.0], control_model=model)
    context = _fix(pd, np.array([1.0, 1.0, 0.5, -0.5]), np.zeros(4))
    tau = _tau(pd, context)
    u = pd.get_output_port_actuation().Eval(context)
    np.testing.assert_allclose(u, np.linalg.pinv(B) @ tau, atol=1e-12)
    np.testing.assert_allclose(B @ u, tau, atol=1e-12)
    np.testing.assert_allclose(u, tau[::-1], atol=1e-12)


def test_no_actuation_port_without_control_model():
    with pytest.raises(RuntimeError, match="no control model"):
        PDController(1.0, 1.0).get_output_port_actuation()


# ----------------------------------------------------------------------------- scalar types

def _pd_on_prismatic(mass, kp, kv, **pd_kwargs):
    builder = DiagramBuilder()
    plant = builder.AddNamedSystem("plant", _prismatic(mass))
    pd = builder.AddNamedSystem("pd", PDController(kp, kv, control_model=_prismatic(mass), **pd_kwargs))
    goal = builder.AddNamedSystem("goal", ConstantVectorSource(np.zeros(2)))
    builder.Connect(plant.get_state_output_port(), pd.get_input_port_estimated_state())
    builder.Connect(goal.get_output_port(), pd.get_input_port_desired_state())
    builder.Connect(pd.get_output_port_actuation(), plant.get_actuation_input_port())
    return builder.Build()


@pytest.mark.parametrize("mass, kp, kv", [(2.0, 8.0, 3.0), (0.5, 50.0, 10.0), (3.0, 12.0, 12.0)])
def test_linearized_poles_are_roots_of_m_s2_kv_s_kp(mass, kp, kv):
    diagram = _pd_on_prismatic(mass, kp, kv, gravity_compensation=True)
    linear = Linearize(diagram, diagram.CreateDefaultContext())  # converts to AutoDiffXd
    poles = np.sort_complex(np.linalg.eigvals(linear.A()))
    np.testing.assert_allclose(poles, np.sort_complex(np.roots([mass, kv, kp])), atol=1e-9)


def test_autodiff_matches_float_with_control_model():
    model, _ = make_plant("two_link_arm")
    pd = PDController([50.0, 20.0], [5.0, 2.0], control_model=model, gravity_compensation=True)
    pd_ad = pd.ToAutoDiffXd()
    assert pd_ad.control_model is not model
    x, xd = np.array([0.7, -1.2, 0.3, -0.4]), np.array([0.1, 0.2, 0.0, 0.0])
    c, c_ad = _fix(pd, x, xd), _fix(pd_ad, x, xd)
    for port in ("generalized_force", "actuation"):
        y = pd.GetOutputPort(port).Eval(c)
        y_ad = pd_ad.GetOutputPort(port).Eval(c_ad)
        assert isinstance(y_ad[0], AutoDiffXd)
        np.testing.assert_allclose([e.value() for e in y_ad], y, rtol=1e-14, atol=1e-12)


def test_diagram_with_plant_and_pd_converts_to_autodiff():
    diagram = _pd_on_prismatic(1.0, 4.0, 2.0)
    diagram_ad = diagram.ToAutoDiffXd()
    pd_ad = diagram_ad.GetSubsystemByName("pd")
    assert pd_ad.gains[0].tolist() == [4.0]


# ----------------------------------------------------------------------------- sampled

def test_sampled_pd_holds_its_output():
    h = 0.05
    builder = DiagramBuilder()
    plant = builder.AddNamedSystem("plant", _prismatic(1.0))
    pd = builder.AddNamedSystem("pd", PDController(10.0, 0.0, control_model=_prismatic(1.0),
                                                   sampling_period=h))
    goal = builder.AddNamedSystem("goal", ConstantVectorSource(np.zeros(2)))
    builder.Connect(plant.get_state_output_port(), pd.get_input_port_estimated_state())
    builder.Connect(goal.get_output_port(), pd.get_input_port_desired_state())
    builder.Connect(pd.get_output_port_actuation(), plant.get_actuation_input_port())
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    plant.SetPositions(plant.GetMyMutableContextFromRoot(context), [1.0])
    simulator = Simulator(diagram, context)
    simulator.get_mutable_integrator().set_target_accuracy(1e-10)
    # First sample at t = 0: tau = -10 * 1; held constant, so x(t) = 1 - 5 t^2 until t = h.
    simulator.AdvanceTo(0.5 * h)
    pd_context = pd.GetMyContextFromRoot(simulator.get_context())
    np.testing.assert_allclose(pd.get_output_port_generalized_force().Eval(pd_context), [-10.0])
    np.testing.assert_allclose(pd.get_output_port_actuation().Eval(pd_context), [-10.0])
    x_h = 1.0 - 5.0 * h**2
    simulator.AdvanceTo(1.5 * h)  # second sample at t = h reads x(h)
    np.testing.assert_allclose(pd.get_output_port_generalized_force().Eval(pd_context), [-10.0 * x_h],
                               rtol=1e-8)


# ----------------------------------------------------------------------------- bad arguments

def _floating_plant():
    plant = MultibodyPlant(0.0)
    plant.AddRigidBody("free", SpatialInertia(1.0, np.zeros(3), UnitInertia(1, 1, 1)))
    plant.Finalize()
    return plant


def test_bad_arguments():
    two_link, _ = make_plant("two_link_arm")
    with pytest.raises(ValueError, match="gravity_compensation=True needs a control_model"):
        PDController(1.0, 1.0, num_dofs=2, gravity_compensation=True)
    with pytest.raises(ValueError, match="kp must be a scalar or have length 2"):
        PDController([1.0, 2.0, 3.0], 1.0, control_model=two_link)
    with pytest.raises(ValueError, match="kv must be a scalar or have length 2"):
        PDController([1.0, 2.0], [1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="kp must be non-negative"):
        PDController(-1.0, 1.0, num_dofs=1)
    with pytest.raises(ValueError, match="kv must be non-negative"):
        PDController(1.0, -1.0, num_dofs=1)
    with pytest.raises(ValueError, match="sampling_period must be positive"):
        PDController(1.0, 1.0, num_dofs=1, sampling_period=0.0)
    with pytest.raises(ValueError, match="num_dofs must be a positive integer"):
        PDController(1.0, 1.0, num_dofs=0)
    with pytest.raises(ValueError, match="num_dofs must be a positive integer"):
        PDController(1.0, 1.0, num_dofs=2.5)
    with pytest.raises(ValueError, match=r"num_dofs must be the control model's num_velocities\(\) = 2"):
        PDController(1.0, 1.0, num_dofs=3, control_model=two_link)
    with pytest.raises(ValueError, match="control_model must be a MultibodyPlant"):
        PDController(1.0, 1.0, control_model="plant")
    unfinalized = MultibodyPlant(0.0)
    with pytest.raises(ValueError, match="control_model must be finalized"):
        PDController(1.0, 1.0, control_model=unfinalized)
    with pytest.raises(ValueError, match=r"num_positions\(\) == num_velocities\(\)"):
        PDController(1.0, 1.0, control_model=_floating_plant())


def test_sampled_pd_holds_the_law_from_initialization():
    """A sampled PD's first sample is taken at initialization: tau(0) = -kp (q0 - q_d) - kv v0."""
    pd = PDController(3.0, 0.5, num_dofs=2, sampling_period=0.1)
    context = pd.CreateDefaultContext()
    pd.get_input_port_estimated_state().FixValue(context, [0.2, -0.1, 1.0, 2.0])
    pd.get_input_port_desired_state().FixValue(context, [0.0, 0.0, 0.0, 0.0])
    simulator = Simulator(pd, context)
    simulator.Initialize()
    expected = -3.0 * np.array([0.2, -0.1]) - 0.5 * np.array([1.0, 2.0])
    np.testing.assert_allclose(pd.get_output_port_generalized_force().Eval(context), expected, atol=1e-15)


# --- The PID law (7.43) in physical units --------------------------------------------------


def _pid_loop(controller, mass):
    """A body of ``mass`` on a prismatic joint driven by ``controller`` toward x_d = 0.3."""
    builder = DiagramBuilder()
    plant = builder.AddSystem(_prismatic(mass))
    ctrl = builder.AddSystem(controller)
    goal = builder.AddSystem(ConstantVectorSource([0.3, 0.0]))
    builder.Connect(plant.get_state_output_port(), ctrl.get_input_port_estimated_state())
    builder.Connect(goal.get_output_port(), ctrl.get_input_port_desired_state())
    builder.Connect(ctrl.get_output_port_control() if isinstance(controller, PidController)
                    else ctrl.get_output_port_generalized_force(),
                    plant.get_actuation_input_port())
    diagram = builder.Build()
    simulator = Simulator(diagram)
    simulator.get_mutable_integrator().set_target_accuracy(1e-10)
    return simulator, plant, diagram


def test_pid_matches_drakes_pid_controller_in_closed_loop():
    kp, kv, ki, mass = 40.0, 9.0, 30.0, 2.0   # Routh: kv kp = 360 > m ki = 60, stable
    ours, plant, diagram = _pid_loop(PDController(kp, kv, ki=ki, num_dofs=1), mass)
    drakes, plant_d, diagram_d = _pid_loop(PidController([kp], [ki], [kv]), mass)
    for t in (0.5, 1.0, 2.0, 4.0):
        ours.AdvanceTo(t)
        drakes.AdvanceTo(t)
        x = plant.GetPositions(plant.GetMyContextFromRoot(ours.get_context()))
        x_d = plant_d.GetPositions(plant_d.GetMyContextFromRoot(drakes.get_context()))
        np.testing.assert_allclose(x, x_d, atol=1e-7)


def _fixed_error(pd, e):
    context = pd.CreateDefaultContext()
    pd.get_input_port_estimated_state().FixValue(context, [e, 0.0])
    pd.get_input_port_desired_state().FixValue(context, [0.0, 0.0])
    return context


def test_continuous_integral_with_anti_windup():
    kp, ki, e, limit, max_step = 5.0, 2.0, 0.25, 0.3, 1e-3
    # The limit is not an integrator event: z can pass it by at most one step's growth e h_max.
    overshoot = e * max_step
    free = PDController(kp, 1.0, ki=ki, num_dofs=1)
    limited = PDController(kp, 1.0, ki=ki, num_dofs=1, integral_limit=limit)
    for pd, z_at_2, tol in ((free, e * 2.0, 1e-9), (limited, limit, overshoot)):
        simulator = Simulator(pd, _fixed_error(pd, e))
        simulator.get_mutable_integrator().set_maximum_step_size(max_step)
        simulator.AdvanceTo(2.0)  # z = e t, or stopped at the limit
        context = simulator.get_context()
        z = context.get_continuous_state_vector().CopyToVector()[0]
        assert z_at_2 - 1e-9 <= z <= z_at_2 + tol
        # The law uses z clamped to the limit: exactly -kp e - ki limit once wound up.
        np.testing.assert_allclose(pd.get_output_port_generalized_force().Eval(context),
                                   [-kp * e - ki * z_at_2], atol=1e-8)
    # The limited integral comes back from the bound as soon as the error reverses.
    limited.get_input_port_estimated_state().FixValue(context, [-e, 0.0])
    simulator.AdvanceTo(2.4)
    z = context.get_continuous_state_vector().CopyToVector()[0]
    assert limit - e * 0.4 - 1e-9 <= z <= limit - e * 0.4 + overshoot


def test_sampled_integral_is_a_discrete_sum():
    kp, ki, e, h = 5.0, 2.0, 0.25, 0.1
    pd = PDController(kp, 1.0, ki=ki, num_dofs=1, sampling_period=h)
    assert pd.ki.tolist() == [ki] and pd.sampling_period == h
    context = _fixed_error(pd, e)
    assert context.num_continuous_states() == 0
    simulator = Simulator(pd, context)
    simulator.AdvanceTo(7 * h + h / 2)  # samples at 0, h, ..., 7h: z[k+1] = z[k] + h e
    np.testing.assert_allclose(context.get_discrete_state(1).CopyToVector(), [8 * h * e],
                               atol=1e-12)
    # The held output is the law at the last sample, before that sample's integration.
    np.testing.assert_allclose(pd.get_output_port_generalized_force().Eval(context),
                               [-kp * e - ki * 7 * h * e], atol=1e-12)


def test_pid_converts_to_autodiff_and_checks_its_arguments():
    pd = PDController([4.0, 5.0], [1.0, 1.0], ki=[2.0, 0.0], integral_limit=1.0, num_dofs=2)
    ad = pd.ToAutoDiffXd()
    assert ad.ki.tolist() == [2.0, 0.0]
    assert ad.CreateDefaultContext().num_continuous_states() == 2
    assert PDController(4.0, 1.0, num_dofs=1).CreateDefaultContext().num_continuous_states() == 0
    with pytest.raises(ValueError, match="ki"):
        PDController(4.0, 1.0, ki=-1.0, num_dofs=1)
    with pytest.raises(ValueError, match="ki must be a scalar or have length 2"):
        PDController(4.0, 1.0, ki=[1.0, 2.0, 3.0], num_dofs=2)
    with pytest.raises(ValueError, match="integral_limit needs a nonzero ki"):
        PDController(4.0, 1.0, integral_limit=1.0, num_dofs=1)
    with pytest.raises(ValueError, match="integral_limit must be positive"):
        PDController(4.0, 1.0, ki=1.0, integral_limit=0.0, num_dofs=1)
