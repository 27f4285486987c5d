# Tests of the control-model mixin, its checks and the actuation pseudoinverse.
"""Tests of :mod:`drake_manip.robots.control_model` and :mod:`drake_manip.control.law_system`.

The mixin is exercised through small LeafSystems: one outputs M^(q) of its
control model, whose expected value is the closed form of the two-link
point-mass arm; one outputs the law tau = -k x of its input, continuous or
sampled, with u = B^+ tau for a permuted actuation matrix.  B^+ is compared
with numpy's pinv.
"""

import math

import numpy as np
import pytest
from pydrake.autodiffutils import AutoDiffXd
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder, LeafSystem
from pydrake.systems.primitives import ConstantVectorSource

from drake_manip.control.law_system import ControlLawSystem
from drake_manip.robots.control_model import actuation_pseudoinverse, check_control_model
from drake_manip.robots.models import make_plant
from plants import add_two_revolute


class _MassMatrixOutput(LeafSystem, ControlLawSystem):
    """Outputs M^(q) (row-major) of its control model, read through the mixin."""

    def __init__(self, control_model):
        LeafSystem.__init__(self)
        n = control_model.num_velocities()
        port = self.DeclareVectorInputPort("estimated_state", 2 * n)
        self._declare_control_model(control_model, port)
        self.DeclareVectorOutputPort("mass_matrix", n * n, self._calc,
                                     prerequisites_of_calc={self.all_input_ports_ticket()})

    def _calc(self, context, output):
        model_context = self._control_context(context)
        output.SetFromVector(self.control_model.CalcMassMatrix(model_context).ravel())


def _mass_matrix_closed_form(q2, m1=2.0, m2=1.0, l1=1.0, l2=1.0):
    """M(q) of the planar RR arm with point masses at the link ends."""
    c2 = math.cos(q2)
    m22 = m2 * l2**2
    m12 = m2 * (l2**2 + l1 * l2 * c2)
    m11 = (m1 + m2) * l1**2 + m2 * (l2**2 + 2 * l1 * l2 * c2)
    return np.array([[m11, m12], [m12, m22]])


def test_mixin_sets_the_control_context_from_the_estimated_state():
    model, _ = make_plant("two_link_arm")
    system = _MassMatrixOutput(model)
    assert system.control_model is model
    for q2 in (0.0, 0.8, -2.4):
        context = system.CreateDefaultContext()
        system.get_input_port().FixValue(context, [0.3, q2, 0.0, 0.0])
        M = np.reshape(system.get_output_port().Eval(context), (2, 2))
        np.testing.assert_allclose(M, _mass_matrix_closed_form(q2), atol=1e-12)


def test_mixin_context_is_per_context_and_follows_the_input():
    model, _ = make_plant("two_link_arm")
    system = _MassMatrixOutput(model)
    a, b = system.CreateDefaultContext(), system.CreateDefaultContext()
    system.get_input_port().FixValue(a, [0.0, 0.5, 0.0, 0.0])
    system.get_input_port().FixValue(b, [0.0, 1.9, 0.0, 0.0])
    out = system.get_output_port()
    for _ in range(2):
        np.testing.assert_allclose(np.reshape(out.Eval(a), (2, 2)), _mass_matrix_closed_form(0.5), atol=1e-12)
        np.testing.assert_allclose(np.reshape(out.Eval(b), (2, 2)), _mass_matrix_closed_form(1.9), atol=1e-12)
    system.get_input_port().FixValue(a, [0.0, -1.0, 0.0, 0.0])
    np.testing.assert_allclose(np.reshape(out.Eval(a), (2, 2)), _mass_matrix_closed_form(-1.0), atol=1e-12)
    # The controller's model context is its own, not the model's default context.
    np.testing.assert_allclose(model.GetPositions(model.CreateDefaultContext()), [0.0, 0.0])


def test_actuation_pseudoinverse_identity_and_permutation():
    np.testing.assert_array_equal(actuation_pseudoinverse(add_two_revolute(MultibodyPlant(0.0))), np.eye(2))
    reversed_plant = add_two_revolute(MultibodyPlant(0.0), actuated=("j2", "j1"))
    B = reversed_plant.MakeActuationMatrix()
    np.testing.assert_allclose(actuation_pseudoinverse(reversed_plant), np.linalg.pinv(B), atol=1e-15)
    np.testing.assert_allclose(actuation_pseudoinverse(reversed_plant), [[0, 1], [1, 0]], atol=1e-15)


def test_actuation_pseudoinverse_of_an_autodiff_plant_is_float():
    plant_ad = add_two_revolute(MultibodyPlant(0.0), actuated=("j2", "j1")).ToAutoDiffXd()
    Binv = actuation_pseudoinverse(plant_ad)
    assert Binv.dtype == float
    np.testing.assert_allclose(Binv, [[0, 1], [1, 0]], atol=1e-15)
    tau = np.array([AutoDiffXd(1.0, [1.0, 0.0]), AutoDiffXd(2.0, [0.0, 1.0])])
    u = Binv @ tau
    assert u[0].value() == 2.0 and u[0].derivatives().tolist() == [0.0, 1.0]


@pytest.mark.parametrize("actuated, count", [(("j1",), 1), ((), 0)])
def test_actuation_pseudoinverse_needs_full_actuation(actuated, count):
    with pytest.raises(ValueError, match=f"the plant has {count} actuators for 2 velocities"):
        actuation_pseudoinverse(add_two_revolute(MultibodyPlant(0.0), actuated=actuated))


def test_check_control_model():
    two_link, _ = make_plant("two_link_arm")
    check_control_model(two_link, two_link)  # matching sizes: no error
    prismatic, _ = make_plant("prismatic_1dof")
    with pytest.raises(ValueError, match=r"control_model has num_positions\(\) = 1, but the plant has 2"):
        check_control_model(prismatic, two_link)
    with pytest.raises(ValueError, match=r"my_model must be finalized"):
        check_control_model(MultibodyPlant(0.0), name="my_model")
    with pytest.raises(ValueError, match="control_model must be a MultibodyPlant, got float"):
        check_control_model(1.0)


class _SpringLaw(LeafSystem, ControlLawSystem):
    """tau = -k x of its 2-vector input; counts its periodic samples in a discrete state."""

    def __init__(self, k, sampling_period=None, actuation_inverse=None):
        LeafSystem.__init__(self)
        self._k = k
        self._x = self.DeclareVectorInputPort("x", 2)
        self.evaluations = 0
        self._declare_law_output("generalized_force", 2, sampling_period,
                                 actuation_inverse=actuation_inverse, on_sample=self._count)
        self._samples = self.DeclareDiscreteState(1) if sampling_period else None

    def _law(self, context):
        self.evaluations += 1
        return -self._k * self._x.Eval(context)

    def _count(self, context, discrete_state):
        n = context.get_discrete_state(self._samples).GetAtIndex(0)
        discrete_state.get_mutable_vector(self._samples).SetAtIndex(0, n + 1.0)


SWAP = np.array([[0.0, 1.0], [1.0, 0.0]])


def test_continuous_law_output_and_actuation_from_the_cached_torque():
    system = _SpringLaw(3.0, actuation_inverse=SWAP)
    context = system.CreateDefaultContext()
    system.get_input_port().FixValue(context, [1.0, -2.0])
    np.testing.assert_array_equal(system._law_port.Eval(context), [-3.0, 6.0])
    np.testing.assert_array_equal(system._actuation_port.Eval(context), [6.0, -3.0])
    assert system.evaluations == 1  # u reads the output port's cached tau
    assert system.num_discrete_state_groups() == 0


def test_continuous_law_without_actuation():
    system = _SpringLaw(1.0)
    assert system._actuation_port is None and system.num_output_ports() == 1
    assert system.control_model is None


def _sampled(h):
    builder = DiagramBuilder()
    x = builder.AddSystem(ConstantVectorSource([1.0, 2.0]))
    law = builder.AddSystem(_SpringLaw(2.0, sampling_period=h, actuation_inverse=SWAP))
    builder.Connect(x.get_output_port(), law.get_input_port())
    simulator = Simulator(builder.Build())
    return law, simulator


def test_sampled_law_takes_its_first_sample_at_initialization():
    h = 0.1
    law, simulator = _sampled(h)
    simulator.Initialize()
    context = law.GetMyContextFromRoot(simulator.get_context())
    np.testing.assert_array_equal(law._law_port.Eval(context), [-2.0, -4.0])
    np.testing.assert_array_equal(law._actuation_port.Eval(context), [-4.0, -2.0])
    # on_sample runs at the periodic samples only: t = 0, h, 2h by t = 2.5 h.
    assert context.get_discrete_state(2).GetAtIndex(0) == 0.0
    simulator.AdvanceTo(2.5 * h)
    assert context.get_discrete_state(2).GetAtIndex(0) == 3.0
    assert law.GetUniquePeriodicDiscreteUpdateAttribute().period_sec() == h
