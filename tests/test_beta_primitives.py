# Tests of a linear beta = b^(x, x') (7.32) built from Drake's C++ blocks in the 1-DOF loop.
"""beta = 12 x' + 30 x on the C++ path of ``build_one_dof_loop(primitives=True)``.

The plant 3 x'' + 12 x' + 30 x = f with alpha = 3 and beta = 12 x' + 30 x is the
unit mass seen from f' (7.30-7.32); k'_p = 16, k'_v = 8 give (s + 4)^2 (omega 4,
zeta 1, 7.27, 7.28), and a constant 6 N disturbance rests at e = 6 / (alpha k'_p)
= 6 / 48 (7.40, 7.41).  A linear beta is beta = K [x; x'] + c, here K = [30, 12].
"""

import numpy as np
import pytest
from pydrake.systems.framework import InputPortSelection, OutputPortSelection
from pydrake.systems.primitives import Linearize

import drake_manip
from drake_manip.control import (ANTI_WINDUP, FrictionTerm, GravityTerm, SpringTerm, ViscousTerm,
                                 as_beta, linear_beta, plant_beta)
from drake_manip.control.compensation import MassFrictionCompensation
from drake_manip.loops.one_dof import build_one_dof_loop
from drake_manip.robots.disturbance import Constant
from drake_manip.robots.friction import FrictionModel

MASS, DAMPING, STIFFNESS = 3.0, 12.0, 30.0
KP, KV, F_DIST = 16.0, 8.0, 6.0
PLANT = dict(mass=MASS, damping=DAMPING, stiffness=STIFFNESS)
REST = F_DIST / (MASS * KP)  # 6 / 48


def _loop(beta, primitives, plant=PLANT, desired=0.0):
    return build_one_dof_loop(plant_params=plant, controller="servo", kp=KP, kv=KV, beta=beta,
                              desired=desired, disturbance=(Constant(F_DIST),),
                              primitives=primitives, log_period=0.01)


def test_the_exports():
    for name in ("SpringTerm", "ViscousTerm", "FrictionTerm", "GravityTerm", "plant_beta",
                 "as_beta", "linear_beta", "ANTI_WINDUP"):
        assert name in drake_manip.control.__all__
        assert getattr(drake_manip, name) is getattr(drake_manip.control, name)
    assert drake_manip.ANTI_WINDUP == ANTI_WINDUP == ("clamp", "conditional")
    assert drake_manip.plant_beta is plant_beta and drake_manip.as_beta is as_beta


def test_linear_beta_is_the_matrix_of_its_terms():
    K, c = linear_beta([ViscousTerm(DAMPING), SpringTerm(STIFFNESS)], 1)
    np.testing.assert_array_equal(K, [[STIFFNESS, DAMPING]])
    np.testing.assert_array_equal(c, [0.0])
    terms = [SpringTerm([10.0, 20.0], reference=[0.1, -0.2]), ViscousTerm([1.0, 2.0]),
             GravityTerm(2.0, axis_up=[1.0, 0.5]), FrictionTerm(FrictionModel(viscous=0.5))]
    K, c = linear_beta(terms, 2)
    # Against the terms' own formulas at an arbitrary state.
    x, xdot = np.array([0.3, -0.7]), np.array([1.5, -2.5])
    np.testing.assert_allclose(K @ np.concatenate([x, xdot]) + c, as_beta(terms, 2)(x, xdot),
                               rtol=1e-14)
    np.testing.assert_allclose(c, [-1.0 + 2 * 9.81, 4.0 + 9.81], rtol=1e-14)
    # An axis pointing down (a_up < 0) carries a negative weight term.
    K, c = linear_beta(GravityTerm(2.0, axis_up=-0.5), 1)
    np.testing.assert_array_equal(K, [[0.0, 0.0]])
    np.testing.assert_allclose(c, [-0.5 * 2.0 * 9.81], rtol=1e-15)


@pytest.mark.parametrize("beta", [[ViscousTerm(DAMPING), SpringTerm(STIFFNESS)], "plant"],
                         ids=["terms", "plant"])
def test_both_paths_rest_at_6_over_48_and_agree(beta):
    cpp, python = _loop(beta, True), _loop(beta, False)
    # The C++ path has no Python law: the servo and the model-based portion are MatrixGains.
    assert "model-based portion" in {s.get_name() for s in cpp.diagram.GetSystems()}
    assert not isinstance(cpp.system("model-based portion"), MassFrictionCompensation)
    assert isinstance(python.system("model-based portion"), MassFrictionCompensation)
    # Its closed loop is s^2 + k'_v s + k'_p (the spring and damper cancelled).
    context = cpp.create_context(positions=[REST], velocities=[0.0])
    A = Linearize(cpp.diagram, context, InputPortSelection.kNoInput,
                  OutputPortSelection.kNoOutput).A()
    np.testing.assert_allclose(np.real(np.poly(np.linalg.eigvals(A))), [1.0, KV, KP], atol=1e-9)
    # (s + 4)^2 from e(0) = -6/48: |e - 6/48| = (6/48) (1 + 4 t) e^(-4 t) < 1e-7 at t = 5 s.
    runs = [loop.simulate(5.0, positions=[0.0], velocities=[0.0]) for loop in (cpp, python)]
    for run in runs:
        assert run["state"]["x"][-1] == pytest.approx(REST, abs=1e-6)
    for log in ("state", "force", "commanded_acceleration", "desired"):
        a, b = runs[0][log], runs[1][log]
        np.testing.assert_array_equal(a.time, b.time)
        np.testing.assert_allclose(a.values, b.values, rtol=0, atol=1e-12)


def test_an_affine_beta_goes_through_the_constant():
    # A spring resting at x_0 = 0.1: beta = 30 (x - 0.1) + 12 x' cancels it, so e still rests at 6/48.
    plant = dict(PLANT, spring_reference=0.1)
    beta = [ViscousTerm(DAMPING), SpringTerm(STIFFNESS, reference=0.1)]
    cpp = _loop(beta, True, plant=plant)
    assert cpp.system("beta^ constant") is not None
    run = cpp.simulate(5.0, positions=[0.0], velocities=[0.0])
    assert run["state"]["x"][-1] == pytest.approx(REST, abs=1e-6)
    python = _loop(beta, False, plant=plant).simulate(5.0, positions=[0.0], velocities=[0.0])
    np.testing.assert_allclose(run["state"].values, python["state"].values, rtol=0, atol=1e-12)


@pytest.mark.parametrize("beta", [
    [FrictionTerm(FrictionModel(viscous=DAMPING, coulomb=1.0))],
    lambda x, xdot: DAMPING * xdot + STIFFNESS * x,
    [SpringTerm(STIFFNESS), lambda x, xdot: 0.0 * x],
], ids=["coulomb", "callable", "a callable among terms"])
def test_a_nonlinear_beta_is_refused_on_the_cpp_path(beta):
    with pytest.raises(ValueError, match=r"primitives=True computes beta .*beta must be linear"):
        _loop(beta, True)
    _loop(beta, False)  # the Python path takes it


def test_the_plant_beta_with_coulomb_friction_is_refused_on_the_cpp_path():
    with pytest.raises(ValueError, match=r"beta must be linear.*FrictionTerm"):
        _loop("plant", True, plant=dict(PLANT, coulomb=2.0))
