# Tests of beta = b^(x, x') (7.32) in the model-based portion and the 1-DOF loop.
"""beta as any function of (x, x'): the mass-spring-damper 3 x'' + 12 x' + 30 x = f.

With alpha = m^ = 3 and beta = 12 x' + 30 x the plant seen from f' is the unit
mass (7.30-7.32), so the servo k'_p = 16, k'_v = 8 gives the closed loop
s^2 + 8 s + 16 = (s + 4)^2 (omega = 4, zeta = 1, 7.27, 7.28) and a constant
disturbance f_dist rests at e = f_dist / (alpha k'_p) = 6 / 48 (7.40, 7.41).
Without beta the spring stays in the loop: 3 x'' + 12 x' + 30 x + 3 (8 x' + 16 x)
= f_dist, resting at 6 / (30 + 48) = 6 / 78.
"""

import numpy as np
import pytest
from pydrake.autodiffutils import AutoDiffXd
from pydrake.systems.framework import InputPortSelection, OutputPortSelection
from pydrake.systems.primitives import Linearize

from drake_manip.control.compensation import (FrictionTerm, GravityTerm, MassFrictionCompensation,
                                              SpringTerm, ViscousTerm, plant_beta)
from drake_manip.loops.one_dof import build_one_dof_loop
from drake_manip.robots.disturbance import Constant
from drake_manip.robots.friction import FrictionModel
from drake_manip.robots.models import make_plant

MASS, DAMPING, STIFFNESS = 3.0, 12.0, 30.0
KP, KV, F_DIST = 16.0, 8.0, 6.0
PLANT = dict(mass=MASS, damping=DAMPING, stiffness=STIFFNESS)


def _loop(beta, **kwargs):
    return build_one_dof_loop(plant_params=PLANT, controller="servo", kp=KP, kv=KV, beta=beta,
                              desired=0.0, disturbance=(Constant(F_DIST),), **kwargs)


def _poles(loop):
    # Linearize at the predicted rest x = f_dist / (alpha k'_p): Drake checks it is an equilibrium.
    context = loop.create_context(positions=[F_DIST / (MASS * KP)], velocities=[0.0])
    linear = Linearize(loop.diagram, context, InputPortSelection.kNoInput,
                       OutputPortSelection.kNoOutput)
    return linear.A()


BETAS = {
    "terms": [ViscousTerm(DAMPING), SpringTerm(STIFFNESS)],
    "callable": lambda x, xdot: DAMPING * xdot + STIFFNESS * x,
    "plant": "plant",
}


@pytest.mark.parametrize("beta", BETAS.values(), ids=BETAS.keys())
def test_mass_spring_damper_with_beta_is_the_unit_mass_loop(beta):
    loop = _loop(beta)
    A = _poles(loop)
    # The characteristic polynomial of the closed loop is s^2 + k'_v s + k'_p = (s + 4)^2.
    np.testing.assert_allclose(np.real(np.poly(np.linalg.eigvals(A))), [1.0, KV, KP], atol=1e-6)
    omega = np.sqrt(KP)
    assert omega == pytest.approx(4.0) and KV / (2 * omega) == pytest.approx(1.0)
    result = loop.simulate(8.0, positions=[0.0], velocities=[0.0])
    # e = x - x_d rests at f_dist / (alpha k'_p) (7.41); (s + 4)^2 decays by 8 s to < 1e-11.
    assert result["state"]["x"][-1] == pytest.approx(F_DIST / (MASS * KP), abs=1e-6)


def test_without_beta_the_spring_stays_in_the_loop():
    result = _loop(None).simulate(8.0, positions=[0.0], velocities=[0.0])
    # 3 x'' + (12 + 24) x' + (30 + 48) x = 6: the roots of 3 s^2 + 36 s + 78 are below -2.
    assert result["state"]["x"][-1] == pytest.approx(F_DIST / (STIFFNESS + MASS * KP), abs=1e-6)


def test_the_plant_is_the_mass_spring_damper():
    plant, loaded = make_plant("prismatic_1dof", **PLANT)
    context = plant.CreateDefaultContext()
    x, xdot, f = 0.2, -0.5, 1.5
    plant.SetPositionsAndVelocities(context, [x, xdot])
    plant.get_actuation_input_port().FixValue(context, [f])
    xddot = plant.EvalTimeDerivatives(context).CopyToVector()[1]
    assert xddot == pytest.approx((f - DAMPING * xdot - STIFFNESS * x) / MASS, rel=1e-12)
    assert plant_beta(loaded.params)[0] == SpringTerm(STIFFNESS, 0.0)


def test_terms_evaluate_their_formulas():
    x, xdot = np.array([0.3, -0.1]), np.array([2.0, -1.0])
    np.testing.assert_allclose(SpringTerm([10.0, 20.0], reference=0.1)(x, xdot), [2.0, -4.0])
    np.testing.assert_allclose(ViscousTerm(3.0)(x, xdot), [6.0, -3.0])
    friction = FrictionModel(viscous=0.5, coulomb=2.0, smoothing_velocity=0.01)
    np.testing.assert_allclose(FrictionTerm(friction)(x, xdot),
                               0.5 * xdot + 2.0 * np.tanh(xdot / 0.01))
    np.testing.assert_allclose(GravityTerm(2.0, axis_up=[1.0, 0.5])(x, xdot),
                               [2.0 * 9.81, 2.0 * 9.81 * 0.5])


def test_compensation_sums_friction_and_beta():
    friction = FrictionModel(viscous=1.5)
    system = MassFrictionCompensation(2.0, friction, beta=[SpringTerm(30.0), GravityTerm(2.0)])
    context = system.CreateDefaultContext()
    x, xdot, fprime = 0.1, 0.4, -3.0
    system.get_input_port_estimated_state().FixValue(context, [x, xdot])
    system.get_input_port_commanded_acceleration().FixValue(context, [fprime])
    f = system.get_output_port_generalized_force().Eval(context)[0]
    assert f == pytest.approx(2.0 * fprime + 1.5 * xdot + 30.0 * x + 2.0 * 9.81, rel=1e-12)


def test_autodiff_gives_the_jacobian_of_beta():
    system = MassFrictionCompensation(3.0, beta=lambda x, xdot: STIFFNESS * x**3 + DAMPING * xdot)
    ad = system.ToAutoDiffXd()
    context = ad.CreateDefaultContext()
    x0 = 0.5
    state = np.array([AutoDiffXd(x0, [1.0, 0.0]), AutoDiffXd(0.0, [0.0, 1.0])])
    ad.get_input_port_estimated_state().FixValue(context, state)
    ad.get_input_port_commanded_acceleration().FixValue(context, [AutoDiffXd(0.0)])
    f = ad.get_output_port_generalized_force().Eval(context)[0]
    np.testing.assert_allclose(f.derivatives(), [3 * STIFFNESS * x0**2, DAMPING], rtol=1e-12)


@pytest.mark.parametrize("kwargs, message", [
    (dict(beta=3.0), "beta"),
    (dict(beta=[SpringTerm(1.0), 2.0]), "beta"),
    (dict(beta=lambda x, xdot: np.zeros(3)), "beta"),
])
def test_bad_beta(kwargs, message):
    with pytest.raises(ValueError, match=message):
        MassFrictionCompensation(1.0, **kwargs)


def test_loop_refuses_beta_it_cannot_use():
    with pytest.raises(ValueError, match="beta"):
        build_one_dof_loop(controller="pd", omega=4.0, beta=[SpringTerm(1.0)])
    with pytest.raises(ValueError, match="beta"):
        build_one_dof_loop(controller="servo", omega=4.0, beta="spring")
    with pytest.raises(ValueError, match="beta"):
        build_one_dof_loop(controller="servo", omega=4.0, primitives=True,
                           beta=[FrictionTerm(FrictionModel(coulomb=1.0))])
    with pytest.raises(ValueError, match="SpringTerm.stiffness"):
        SpringTerm(-1.0)


def test_a_friction_model_is_a_beta_term():
    friction = FrictionModel(viscous=0.5, coulomb=2.0, smoothing_velocity=0.1)
    system = MassFrictionCompensation(2.0, beta=[friction, SpringTerm(30.0)])
    context = system.CreateDefaultContext()
    x, xdot = 0.1, 0.05
    system.get_input_port_estimated_state().FixValue(context, [x, xdot])
    system.get_input_port_commanded_acceleration().FixValue(context, [0.0])
    f = system.get_output_port_generalized_force().Eval(context)[0]
    assert f == pytest.approx(0.5 * xdot + 2.0 * np.tanh(xdot / 0.1) + 30.0 * x, rel=1e-12)
