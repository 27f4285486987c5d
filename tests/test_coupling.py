# Tests of independent-joint gains (7.56, 7.57) and the coupling torques of Fig 7.18 against (7.54, 7.55).
"""Tests of :mod:`drake_manip.control.coupling`.

Expected values: the scalar equations (7.54, 7.55) of the two-link arm with
point masses, written out by hand here, and the RP arm's hand-derived mass
matrix (diagonal: a prismatic joint along the link has no inertial coupling).
"""

import math

import numpy as np
from pydrake.systems.primitives import ConstantVectorSource

from drake_manip.control.coupling import (
    COUPLING_TERMS,
    JointCoupling,
    independent_joint_gains,
    joint_inertias,
)
from drake_manip.robots.models import make_plant
from drake_manip.control.pd import PDController
from drake_manip.loops.simulation import LoopBuilder

G0 = 9.81
M1, M2, L1, L2 = 2.0, 1.0, 1.0, 1.0


def scalar_equations(q, w, a):
    """(7.54), (7.55): the two joints' equations split into own inertia and the rest."""
    q1, q2 = q
    c2, s2 = math.cos(q2), math.sin(q2)
    m11 = M1 * L1**2 + M2 * (L1**2 + L2**2 + 2 * L1 * L2 * c2)
    m12 = M2 * (L2**2 + L1 * L2 * c2)
    m22 = M2 * L2**2
    m112, m122 = -2 * M2 * L1 * L2 * s2, -M2 * L1 * L2 * s2
    G1 = G0 * ((M1 + M2) * L1 * math.cos(q1) + M2 * L2 * math.cos(q1 + q2))
    G2 = G0 * M2 * L2 * math.cos(q1 + q2)
    inertial = np.array([-m12 * a[1], -m12 * a[0]])
    velocity = np.array([-(m112 * w[0] * w[1] + m122 * w[1] ** 2), m112 / 2 * w[0] ** 2])
    gravity = -np.array([G1, G2])
    return np.array([m11, m22]), inertial, velocity, gravity


def test_joint_inertias_and_gains_from_the_diagonal():
    plant, _ = make_plant("two_link_arm")
    q0 = np.array([0.3, 1.1])
    m, *_ = scalar_equations(q0, (0, 0), (0, 0))
    np.testing.assert_allclose(joint_inertias(plant, q0), m, atol=1e-12)
    kp, kv = independent_joint_gains(plant, omega=[4.0, 6.0], zeta=0.7, positions=q0)
    np.testing.assert_allclose(kp, m * [16.0, 36.0], atol=1e-12)
    np.testing.assert_allclose(kv, m * [2 * 0.7 * 4.0, 2 * 0.7 * 6.0], atol=1e-12)
    geared, _ = make_plant("two_link_arm", rotor_inertia=1e-4, gear_ratio=(100.0, 50.0))
    np.testing.assert_allclose(joint_inertias(geared, q0), m + [1.0, 0.25], atol=1e-12)


def test_coupling_terms_are_those_of_7_54_and_7_55():
    damping = np.array([0.3, 0.2])
    plant, _ = make_plant("two_link_arm", damping=damping)
    q0 = np.array([0.0, 1.2])
    coupling = JointCoupling(plant, positions=q0)
    m0, *_ = scalar_equations(q0, (0, 0), (0, 0))
    np.testing.assert_allclose(coupling.nominal_inertias, m0)
    rng = np.random.default_rng(718)
    for _ in range(5):
        q, w, a = rng.uniform(-3, 3, 2), rng.uniform(-2, 2, 2), rng.uniform(-5, 5, 2)
        context = coupling.CreateDefaultContext()
        coupling.get_input_port_estimated_state().FixValue(context, np.concatenate([q, w]))
        coupling.get_input_port_generalized_acceleration().FixValue(context, a)
        m, inertial, velocity, gravity = scalar_equations(q, w, a)
        out = {name: coupling.GetOutputPort(name).Eval(context)
               for name in ("coupling_torque", "loop_disturbance") + COUPLING_TERMS}
        np.testing.assert_allclose(out["inertial_coupling"], inertial, atol=1e-11)
        np.testing.assert_allclose(out["coriolis_centrifugal"], velocity, atol=1e-11)
        np.testing.assert_allclose(out["gravity"], gravity, atol=1e-11)
        np.testing.assert_allclose(out["inertia_variation"], -(m - m0) * a, atol=1e-11)
        np.testing.assert_allclose(out["passive"], -damping * w, atol=1e-12)
        np.testing.assert_allclose(out["coupling_torque"], inertial + velocity + gravity, atol=1e-11)
        np.testing.assert_allclose(
            out["loop_disturbance"], inertial + velocity + gravity - (m - m0) * a - damping * w,
            atol=1e-11)


def test_rp_arm_has_no_inertial_coupling():
    """RP arm: M = diag(I1 + m1 l1^2 + I2 + m2 d2^2, m2), v = (2 m2 d2 d2' q1', -m2 d2 q1'^2)."""
    plant, loaded = make_plant("rp_arm", plane="horizontal")
    p = loaded.params
    coupling = JointCoupling(plant)
    q, w, a = np.array([0.4, 0.8]), np.array([1.5, -0.5]), np.array([2.0, 3.0])
    context = coupling.CreateDefaultContext()
    coupling.get_input_port_estimated_state().FixValue(context, np.concatenate([q, w]))
    coupling.get_input_port_generalized_acceleration().FixValue(context, a)
    np.testing.assert_allclose(coupling.get_output_port_inertial_coupling().Eval(context), 0.0,
                               atol=1e-12)
    d2 = q[1]
    np.testing.assert_allclose(coupling.get_output_port_coriolis_centrifugal().Eval(context),
                               [-2 * p.m2 * d2 * w[1] * w[0], p.m2 * d2 * w[0] ** 2], atol=1e-12)
    m11 = p.izz1 + p.m1 * p.l1**2 + p.izz2 + p.m2 * d2**2
    m11_0 = p.izz1 + p.m1 * p.l1**2 + p.izz2 + p.m2 * (0.5 * (p.d2_min + p.d2_max)) ** 2
    np.testing.assert_allclose(coupling.nominal_inertias, [m11_0, p.m2], atol=1e-12)
    np.testing.assert_allclose(coupling.get_output_port_inertia_variation().Eval(context),
                               [-(m11 - m11_0) * a[0], 0.0], atol=1e-12)


def test_each_loop_sees_its_nominal_inertia_plus_the_disturbance():
    """Along an independent-PD run, m_ii(q_0) q_i'' = tau_i + d_i at every logged step."""
    damping = (0.2, 0.1)
    plant, _ = make_plant("two_link_arm", damping=damping)
    model, _ = make_plant("two_link_arm", damping=damping)
    q0 = np.array([0.0, 0.5])
    kp, kv = independent_joint_gains(model, omega=5.0, zeta=0.8, positions=q0)
    loop = LoopBuilder("independent PD")
    loop.add("plant", plant)
    pd = loop.add("PD", PDController(kp, kv))
    goal = loop.add("q_d", ConstantVectorSource([1.0, -0.5, 0.0, 0.0]))
    coupling = loop.add("coupling", JointCoupling(model, positions=q0))
    loop.connect(plant.get_state_output_port(), pd.get_input_port_estimated_state())
    loop.connect(goal.get_output_port(), pd.get_input_port_desired_state())
    loop.connect(pd.get_output_port_generalized_force(), plant.get_actuation_input_port())
    loop.connect(plant.get_state_output_port(), coupling.get_input_port_estimated_state())
    loop.connect(plant.get_generalized_acceleration_output_port(),
                 coupling.get_input_port_generalized_acceleration())
    loop.log("tau", pd.get_output_port_generalized_force(), publish_period=0.01)
    loop.log("a", plant.get_generalized_acceleration_output_port(), publish_period=0.01)
    loop.log("d", coupling.get_output_port_loop_disturbance(), publish_period=0.01)
    loop.log("coupling", coupling.get_output_port_coupling_torque(), publish_period=0.01)
    result = loop.build(plant).simulate(1.0, positions=q0)
    m0 = coupling.nominal_inertias
    tau, a, d = result["tau"].values, result["a"].values, result["d"].values
    assert len(tau) == 101
    np.testing.assert_allclose(m0 * a, tau + d, atol=1e-9)
    # Gravity alone is ~30 N m on joint 1: the coupling is anything but small.
    assert np.max(np.abs(result["coupling"].values[:, 0])) > 20.0
