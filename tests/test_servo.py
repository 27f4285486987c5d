# Tests of the unit-mass servo against the chapter's laws (7.27, 7.28, 7.35, 7.43).
"""Tests of :mod:`drake_manip.control.servo`.

Expected values are the servo laws written out with numpy:
f' = xdd_d - k'_v (v - v_d) - k'_p (q - q_d) - k'_i z, k'_p = omega^2,
k'_v = 2 zeta omega, dz/dt = e, z[k+1] = z[k] + h e[k].
"""

import numpy as np
import pytest
from pydrake.autodiffutils import AutoDiffXd
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import (ConstantVectorSource, Integrator, Linearize, Multiplexer,
                                        TrajectorySource)
from pydrake.trajectories import PiecewisePolynomial

from drake_manip.control.servo import LinearUnitMassServo, LinearUnitMassServo_, UnitMassServo, servo_gains

X = np.array([0.3, -1.2, 0.7, 0.4])  # [q; v] for two axes
XD = np.array([0.1, 0.5, -0.2, 1.1])  # [q_d; v_d]
XDD = np.array([2.0, -3.0])
KP, KV, KI = np.array([4.0, 9.0]), np.array([1.5, 2.5]), np.array([0.5, 0.25])


def _expected(x, xd, xdd, kp, kv, ki=0.0, z=0.0):
    n = len(x) // 2
    return xdd - kv * (x[n:] - xd[n:]) - kp * (x[:n] - xd[:n]) - ki * np.asarray(z)


def _fixed_context(servo, x=X, xd=XD, xdd=XDD):
    context = servo.CreateDefaultContext()
    servo.get_input_port_estimated_state().FixValue(context, x)
    servo.get_input_port_desired_state().FixValue(context, xd)
    if xdd is not None:
        servo.get_input_port_desired_acceleration().FixValue(context, xdd)
    return context


def _output(servo, context):
    return np.asarray(servo.get_output_port_commanded_acceleration().Eval(context))


# ----------------------------------------------------------------------------- the law

def test_pd_tracking_law_with_feedforward():
    servo = UnitMassServo(2, kp=KP, kv=KV)
    context = _fixed_context(servo)
    np.testing.assert_allclose(_output(servo, context), _expected(X, XD, XDD, KP, KV), rtol=0, atol=1e-12)


def test_desired_acceleration_unconnected_is_zero():
    servo = UnitMassServo(2, kp=KP, kv=KV)
    context = _fixed_context(servo, xdd=None)
    np.testing.assert_allclose(_output(servo, context), _expected(X, XD, np.zeros(2), KP, KV), atol=1e-12)


def test_pid_law_uses_integral_state():
    servo = UnitMassServo(2, kp=KP, kv=KV, ki=KI)
    context = _fixed_context(servo)
    z = np.array([0.8, -0.6])
    context.SetContinuousState(z)
    np.testing.assert_allclose(_output(servo, context), _expected(X, XD, XDD, KP, KV, KI, z), atol=1e-12)


def test_scalar_gains_broadcast_to_every_axis():
    servo = UnitMassServo(2, kp=4.0, kv=3.0)
    kp, kv, ki = servo.gains
    np.testing.assert_array_equal(kp, [4.0, 4.0])
    np.testing.assert_array_equal(kv, [3.0, 3.0])
    np.testing.assert_array_equal(ki, [0.0, 0.0])
    assert servo.num_continuous_states() == 0  # no integral without k'_i


@pytest.mark.parametrize("omega, zeta", [(2.0, 1.0), (10.0, 0.3), ([3.0, 7.0], [0.5, 2.0])])
def test_gains_from_frequency_and_damping(omega, zeta):
    servo = UnitMassServo(2, omega=omega, zeta=zeta)
    kp, kv, _ = servo.gains
    w, z = np.broadcast_to(omega, 2), np.broadcast_to(zeta, 2)
    np.testing.assert_allclose(kp, w**2, rtol=1e-15)  # (7.27)
    np.testing.assert_allclose(kv, 2 * z * w, rtol=1e-15)  # (7.28)


def test_default_zeta_is_critical_damping():
    kp, kv, ki = servo_gains(1, omega=5.0)
    assert kp[0] == 25.0 and kv[0] == 10.0 and ki[0] == 0.0


def _servo_on_unit_mass(servo):
    """Closes ``servo`` around x'' = f' (integrators for v and q, state [q; v] by a Multiplexer)."""
    builder = DiagramBuilder()
    servo = builder.AddSystem(servo)
    v_int = builder.AddSystem(Integrator(1))
    q_int = builder.AddSystem(Integrator(1))
    mux = builder.AddSystem(Multiplexer([1, 1]))
    goal = builder.AddSystem(ConstantVectorSource(np.zeros(2)))
    builder.Connect(servo.get_output_port_commanded_acceleration(), v_int.get_input_port())
    builder.Connect(v_int.get_output_port(), q_int.get_input_port())
    builder.Connect(q_int.get_output_port(), mux.get_input_port(0))
    builder.Connect(v_int.get_output_port(), mux.get_input_port(1))
    builder.Connect(mux.get_output_port(), servo.get_input_port_estimated_state())
    builder.Connect(goal.get_output_port(), servo.get_input_port_desired_state())
    return builder.Build()


def _poles(diagram):
    lin = Linearize(diagram, diagram.CreateDefaultContext())  # AutoDiffXd conversion
    return np.sort_complex(np.linalg.eigvals(lin.A()))


def test_closed_loop_poles_match_design():
    """Servo on a unit mass: poles -zeta w +- i w sqrt(1 - zeta^2)."""
    omega, zeta = 4.0, 0.4
    poles = _poles(_servo_on_unit_mass(UnitMassServo(1, omega=omega, zeta=zeta)))
    wd = omega * np.sqrt(1 - zeta**2)
    np.testing.assert_allclose(poles, np.sort_complex([-zeta * omega - 1j * wd, -zeta * omega + 1j * wd]),
                               atol=1e-12)


def test_pid_closed_loop_poles():
    """PID on a unit mass: roots of s^3 + k'_v s^2 + k'_p s + k'_i (7.45)."""
    kp, kv, ki = 16.0, 6.0, 10.0
    poles = _poles(_servo_on_unit_mass(UnitMassServo(1, kp=kp, kv=kv, ki=ki, integral_limit=100.0)))
    np.testing.assert_allclose(poles, np.sort_complex(np.roots([1.0, kv, kp, ki])), atol=1e-9)


# ----------------------------------------------------------------------------- integral

def test_integral_rate_is_the_error():
    servo = UnitMassServo(2, kp=KP, kv=KV, ki=KI)
    context = _fixed_context(servo)
    rate = servo.EvalTimeDerivatives(context).CopyToVector()
    np.testing.assert_allclose(rate, X[:2] - XD[:2], atol=1e-15)


def test_anti_windup_stops_integration_at_the_limit():
    limit = np.array([0.5, 0.5])
    servo = UnitMassServo(2, kp=KP, kv=KV, ki=KI, integral_limit=limit)
    e = X[:2] - XD[:2]  # [0.2, -1.7]: pushes axis 0 up, axis 1 down
    context = _fixed_context(servo)

    context.SetContinuousState([0.5, -0.5])  # both at the limit, error pushing outward
    np.testing.assert_array_equal(servo.EvalTimeDerivatives(context).CopyToVector(), [0.0, 0.0])

    context.SetContinuousState([-0.5, 0.5])  # at the limit, error pushing back inside
    np.testing.assert_allclose(servo.EvalTimeDerivatives(context).CopyToVector(), e, atol=1e-15)

    context.SetContinuousState([0.1, -0.2])  # inside: integrates normally
    np.testing.assert_allclose(servo.EvalTimeDerivatives(context).CopyToVector(), e, atol=1e-15)


def test_anti_windup_clamps_the_integral_effect():
    limit = np.array([0.5, 0.5])
    servo = UnitMassServo(2, kp=KP, kv=KV, ki=KI, integral_limit=limit)
    context = _fixed_context(servo)
    context.SetContinuousState([3.0, -7.0])  # beyond the limit (e.g. set by a user)
    expected = _expected(X, XD, XDD, KP, KV, KI, z=[0.5, -0.5])
    np.testing.assert_allclose(_output(servo, context), expected, atol=1e-12)


def test_integral_in_simulation_ramps_with_constant_error():
    """Constant error e: z(t) = e t, the output falls by k'_i e t."""
    builder = DiagramBuilder()
    servo = builder.AddSystem(UnitMassServo(1, kp=1.0, kv=1.0, ki=2.0))
    x = builder.AddSystem(ConstantVectorSource(np.array([0.25, 0.0])))
    xd = builder.AddSystem(ConstantVectorSource(np.zeros(2)))
    builder.Connect(x.get_output_port(), servo.get_input_port_estimated_state())
    builder.Connect(xd.get_output_port(), servo.get_input_port_desired_state())
    diagram = builder.Build()
    simulator = Simulator(diagram)
    simulator.AdvanceTo(1.5)
    context = servo.GetMyContextFromRoot(simulator.get_context())
    np.testing.assert_allclose(context.get_continuous_state_vector().CopyToVector(), [0.375], rtol=1e-9)
    np.testing.assert_allclose(_output(servo, context), [-0.25 - 2.0 * 0.375], rtol=1e-9)


def test_servo_without_integral_in_a_diagram_with_continuous_state():
    """A stateless servo beside continuous state elsewhere (an Integrator)."""
    builder = DiagramBuilder()
    servo = builder.AddSystem(UnitMassServo(1, kp=4.0, kv=4.0))
    src = builder.AddSystem(ConstantVectorSource(np.array([1.0, 0.0])))
    goal = builder.AddSystem(ConstantVectorSource(np.zeros(2)))
    integ = builder.AddSystem(Integrator(1))
    builder.Connect(src.get_output_port(), servo.get_input_port_estimated_state())
    builder.Connect(goal.get_output_port(), servo.get_input_port_desired_state())
    builder.Connect(servo.get_output_port_commanded_acceleration(), integ.get_input_port())
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    np.testing.assert_allclose(diagram.EvalTimeDerivatives(context).CopyToVector(), [-4.0])


# ----------------------------------------------------------------------------- sampled

def _sampled_loop(h, **gains):
    """Servo fed q(t) = 1 + t, v = 0, q_d = 0: e(t) = 1 + t."""
    builder = DiagramBuilder()
    servo = builder.AddSystem(UnitMassServo(1, sampling_period=h, **gains))
    ramp = PiecewisePolynomial.FirstOrderHold([0.0, 10.0], np.array([[1.0, 11.0], [0.0, 0.0]]))
    x = builder.AddSystem(TrajectorySource(ramp))
    goal = builder.AddSystem(ConstantVectorSource(np.zeros(2)))
    builder.Connect(x.get_output_port(), servo.get_input_port_estimated_state())
    builder.Connect(goal.get_output_port(), servo.get_input_port_desired_state())
    diagram = builder.Build()
    return diagram, servo, Simulator(diagram)


def test_sampled_output_holds_between_samples():
    h, kp = 0.1, 3.0
    diagram, servo, simulator = _sampled_loop(h, kp=kp, kv=1.0)
    assert servo.sampling_period == h
    assert servo.num_continuous_states() == 0
    simulator.Initialize()
    for k in range(3):  # updates at t = 0, h, 2h
        for frac in (0.25, 0.5, 0.9):
            simulator.AdvanceTo((k + frac) * h)
            context = servo.GetMyContextFromRoot(simulator.get_context())
            held = -kp * (1.0 + k * h)  # f' sampled at t = k h, e = 1 + k h
            np.testing.assert_allclose(_output(servo, context), [held], rtol=1e-12)


def test_sampled_servo_takes_its_first_sample_at_initialization():
    """Before the first step the output already holds f'(0) = -k'_p e(0) - k'_i z(0), e(0) = 1, z(0) = 0."""
    h, kp = 0.1, 3.0
    diagram, servo, simulator = _sampled_loop(h, kp=kp, kv=1.0, ki=2.0)
    simulator.Initialize()
    context = servo.GetMyContextFromRoot(simulator.get_context())
    np.testing.assert_allclose(_output(servo, context), [-kp * 1.0], rtol=1e-12)
    np.testing.assert_array_equal(context.get_discrete_state(1).CopyToVector(), [0.0])  # not integrated


def test_sampled_discrete_integral():
    """z[k+1] = z[k] + h e[k] with e[k] = 1 + k h; the held f' uses z[k]."""
    h, kp, ki = 0.1, 3.0, 2.0
    diagram, servo, simulator = _sampled_loop(h, kp=kp, kv=1.0, ki=ki)
    simulator.Initialize()
    z = 0.0
    for k in range(4):
        held = -kp * (1.0 + k * h) - ki * z
        z = z + h * (1.0 + k * h)
        simulator.AdvanceTo((k + 0.5) * h)
        context = servo.GetMyContextFromRoot(simulator.get_context())
        np.testing.assert_allclose(_output(servo, context), [held], rtol=1e-12)
        np.testing.assert_allclose(context.get_discrete_state(1).CopyToVector(), [z], rtol=1e-12)


def test_sampled_discrete_integral_respects_the_limit():
    h, limit = 0.1, 0.15
    diagram, servo, simulator = _sampled_loop(h, kp=1.0, kv=1.0, ki=1.0, integral_limit=limit)
    simulator.AdvanceTo(0.95)  # unclamped z would be sum of h (1 + k h) > 1
    context = servo.GetMyContextFromRoot(simulator.get_context())
    np.testing.assert_allclose(context.get_discrete_state(1).CopyToVector(), [limit], rtol=1e-12)


# ----------------------------------------------------------------------------- scalar types

@pytest.mark.parametrize("kwargs", [
    dict(kp=KP, kv=KV),
    dict(kp=KP, kv=KV, ki=KI, integral_limit=[0.5, 0.5]),
    dict(omega=[2.0, 3.0], zeta=0.7, ki=KI, sampling_period=0.01),
])
def test_autodiff_matches_float(kwargs):
    servo = UnitMassServo(2, **kwargs)
    servo_ad = servo.ToAutoDiffXd()
    assert servo_ad.gains[0].tolist() == servo.gains[0].tolist()
    c, c_ad = _fixed_context(servo), _fixed_context(servo_ad)
    if servo.num_continuous_states():
        c.SetContinuousState([0.9, -0.2])
        c_ad.SetContinuousState([AutoDiffXd(0.9), AutoDiffXd(-0.2)])
        rate = servo.EvalTimeDerivatives(c).CopyToVector()
        rate_ad = servo_ad.EvalTimeDerivatives(c_ad).CopyToVector()
        np.testing.assert_array_equal([r.value() for r in rate_ad], rate)
    if servo.sampling_period is None:
        y, y_ad = _output(servo, c), _output(servo_ad, c_ad)
    else:
        up = servo.EvalUniquePeriodicDiscreteUpdate(c)
        up_ad = servo_ad.EvalUniquePeriodicDiscreteUpdate(c_ad)
        y, y_ad = up.get_vector(0).CopyToVector(), up_ad.get_vector(0).CopyToVector()
        np.testing.assert_allclose(y, _expected(X, XD, XDD, *servo.gains), atol=1e-12)
    assert isinstance(y_ad[0], AutoDiffXd)
    np.testing.assert_array_equal([v.value() for v in y_ad], y)


# ----------------------------------------------------------------------------- bad arguments

@pytest.mark.parametrize("kwargs, message", [
    (dict(omega=2.0, kp=1.0, kv=1.0), "not both"),
    (dict(omega=2.0, kv=1.0), "not both"),
    (dict(), "either omega"),
    (dict(kp=1.0), "both kp and kv"),
    (dict(omega=-1.0), "omega must be positive"),
    (dict(omega=0.0), "omega must be positive"),
    (dict(omega=2.0, zeta=-0.1), "zeta must be non-negative"),
    (dict(kp=[1.0, 2.0, 3.0], kv=1.0), r"kp must be a scalar or have length 2"),
    (dict(kp=1.0, kv=[1.0]), r"kv must be a scalar or have length 2"),
    (dict(kp=-1.0, kv=1.0), "kp must be non-negative"),
    (dict(kp=1.0, kv=1.0, ki=-1.0), "ki must be non-negative"),
    (dict(kp=1.0, kv=1.0, ki=1.0, integral_limit=-1.0), "integral_limit must be positive"),
    (dict(kp=1.0, kv=1.0, sampling_period=0.0), "sampling_period must be positive"),
    (dict(kp=1.0, kv=1.0, sampling_period=-0.01), "sampling_period must be positive"),
    (dict(kp=np.nan, kv=1.0), "kp must be finite"),
])
def test_bad_arguments(kwargs, message):
    with pytest.raises(ValueError, match=message):
        UnitMassServo(2, **kwargs)


@pytest.mark.parametrize("num_dofs", [0, -1, 1.5, True, "2"])
def test_bad_num_dofs(num_dofs):
    with pytest.raises(ValueError, match="num_dofs must be a positive integer"):
        UnitMassServo(num_dofs, kp=1.0, kv=1.0)


# ----------------------------------------------------------------------------- the linear servo

@pytest.mark.parametrize("xdd", [XDD, None])
def test_linear_servo_output_is_the_tracking_law(xdd):
    """Drake's Multiplexer + MatrixGain compute (7.35); unconnected xdd_d is zero."""
    servo = LinearUnitMassServo(2, kp=KP, kv=KV)
    rng = np.random.default_rng(35)
    for x, xd in [(X, XD)] + [(rng.uniform(-3, 3, 4), rng.uniform(-3, 3, 4)) for _ in range(4)]:
        context = _fixed_context(servo, x=x, xd=xd, xdd=xdd)
        ff = np.zeros(2) if xdd is None else xdd
        np.testing.assert_allclose(_output(servo, context), _expected(x, xd, ff, KP, KV),
                                   rtol=0, atol=1e-12)


def test_linear_servo_has_the_ports_and_gains_of_unit_mass_servo():
    servo = LinearUnitMassServo(2, omega=[3.0, 5.0], zeta=0.5)
    for name in ("estimated_state", "desired_state", "desired_acceleration"):
        assert getattr(servo, f"get_input_port_{name}")().get_name() == name
    assert servo.get_output_port_commanded_acceleration().get_name() == "commanded_acceleration"
    assert servo.get_input_port_estimated_state().size() == 4
    kp, kv, ki = servo.gains
    np.testing.assert_allclose(kp, [9.0, 25.0], rtol=1e-15)  # (7.27)
    np.testing.assert_allclose(kv, [3.0, 5.0], rtol=1e-15)  # (7.28)
    np.testing.assert_array_equal(ki, [0.0, 0.0])
    assert servo.sampling_period is None
    assert servo.num_continuous_states() == 0 and servo.num_discrete_state_groups() == 0
    np.testing.assert_array_equal(
        servo.gain_matrix, [[-9, 0, -3, 0, 9, 0, 3, 0, 1, 0], [0, -25, 0, -5, 0, 25, 0, 5, 0, 1]])


def test_linear_servo_closed_loop_poles_match_design():
    """Linearize converts the Diagram of Drake blocks to AutoDiffXd: poles -zeta w +- i w sqrt(1 - zeta^2)."""
    omega, zeta = 4.0, 0.4
    poles = _poles(_servo_on_unit_mass(LinearUnitMassServo(1, omega=omega, zeta=zeta)))
    wd = omega * np.sqrt(1 - zeta**2)
    np.testing.assert_allclose(poles, np.sort_complex([-zeta * omega - 1j * wd, -zeta * omega + 1j * wd]),
                               atol=1e-12)


def test_linear_servo_autodiff_gradient_is_the_gain_matrix():
    servo = LinearUnitMassServo(2, kp=KP, kv=KV).ToAutoDiffXd()
    assert isinstance(servo, LinearUnitMassServo_[AutoDiffXd])
    inputs = np.concatenate([X, XD, XDD])
    seeded = [AutoDiffXd(v, np.eye(10)[i]) for i, v in enumerate(inputs)]
    context = _fixed_context(servo, x=seeded[:4], xd=seeded[4:8], xdd=seeded[8:])
    f = _output(servo, context)
    np.testing.assert_allclose([v.value() for v in f], _expected(X, XD, XDD, KP, KV), atol=1e-12)
    K = np.hstack([-np.diag(KP), -np.diag(KV), np.diag(KP), np.diag(KV), np.eye(2)])
    np.testing.assert_array_equal(np.vstack([v.derivatives() for v in f]), K)


@pytest.mark.parametrize("kwargs, message", [
    (dict(omega=2.0, kp=1.0, kv=1.0), "not both"),
    (dict(kp=1.0), "both kp and kv"),
    (dict(omega=-1.0), "omega must be positive"),
    (dict(kp=[1.0, 2.0, 3.0], kv=1.0), r"kp must be a scalar or have length 2"),
])
def test_linear_servo_bad_arguments(kwargs, message):
    with pytest.raises(ValueError, match=message):
        LinearUnitMassServo(2, **kwargs)
    with pytest.raises(ValueError, match="num_dofs must be a positive integer"):
        LinearUnitMassServo(0, kp=1.0, kv=1.0)
