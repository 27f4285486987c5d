# Tests of drake_manip.robots.models against hand-derived dynamics of the chapter's robots.
"""Tests of :mod:`drake_manip.robots.models`.

Every expected number comes from closed forms derived by hand (Lagrange's equations for point
masses and rigid links), not from Drake.
"""

import math
import re

import numpy as np
import pytest
from pydrake.autodiffutils import AutoDiffXd
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import JointIndex, MultibodyForces
from pydrake.systems.framework import DiagramBuilder

from drake_manip.robots import (
    DEFAULT_EFFORT_LIMIT,
    END_EFFECTOR_FRAME,
    MODELS_DIR,
    FlexibleJointParams,
    LoadedModel,
    PrismaticParams,
    RPParams,
    TwoLinkParams,
    add_model,
    add_model_to_builder,
    default_params,
    flexible_joint_resonance,
    make_control_model,
    make_plant,
    model_names,
    model_path,
    model_urdf,
    scale_inertias_in_urdf,
)

G = 9.81
RNG = np.random.default_rng(7223)
SAMPLE_Q = RNG.uniform(-math.pi, math.pi, size=(5, 2))
SAMPLE_V = RNG.uniform(-3.0, 3.0, size=(5, 2))


def _context(plant, q, v=None):
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, np.asarray(q, dtype=float))
    if v is not None:
        plant.SetVelocities(context, np.asarray(v, dtype=float))
    return context


def _force_elements(plant, context):
    forces = MultibodyForces(plant)
    plant.CalcForceElementsContribution(context, forces)
    return forces.generalized_forces().copy()


# ----------------------------------------------------------------------------- closed forms


def two_link_M(q, m1, m2, l1, l2):
    c2 = math.cos(q[1])
    m11 = m1 * l1**2 + m2 * (l1**2 + l2**2 + 2 * l1 * l2 * c2)
    m12 = m2 * (l2**2 + l1 * l2 * c2)
    m22 = m2 * l2**2
    return np.array([[m11, m12], [m12, m22]])


def two_link_bias(q, v, m2, l1, l2):
    # (7.53): [m112; 0] v1 v2 + [0 m122; -m112/2 0] [v1^2; v2^2],
    # m112 = dM11/dq2 = -2 m2 l1 l2 sin q2, m122 = dM12/dq2 = -m2 l1 l2 sin q2.
    m112 = -2 * m2 * l1 * l2 * math.sin(q[1])
    m122 = -m2 * l1 * l2 * math.sin(q[1])
    return np.array([m112 * v[0] * v[1] + m122 * v[1] ** 2, -m112 / 2 * v[0] ** 2])


def two_link_g(q, m1, m2, l1, l2):
    # q measured from the horizontal, positive raising the arm.
    c1, c12 = math.cos(q[0]), math.cos(q[0] + q[1])
    return np.array([(m1 + m2) * G * l1 * c1 + m2 * G * l2 * c12, m2 * G * l2 * c12])


def rp_M(q, p):
    d2 = q[1]
    return np.diag([p.izz1 + p.m1 * p.l1**2 + p.izz2 + p.m2 * d2**2, p.m2])


def rp_bias(q, v, p):
    # M11 depends on d2 only: dM11/dd2 = 2 m2 d2.
    d2 = q[1]
    return np.array([2 * p.m2 * d2 * v[0] * v[1], -p.m2 * d2 * v[0] ** 2])


def rp_g(q, p):
    return np.array(
        [(p.m1 * p.l1 + p.m2 * q[1]) * G * math.cos(q[0]), p.m2 * G * math.sin(q[0])]
    )


# ----------------------------------------------------------------------------- catalog


def test_catalog_and_files():
    assert model_names() == ("prismatic_1dof", "two_link_arm", "rp_arm", "flexible_joint", "iiwa14")
    assert (MODELS_DIR / "package.xml").is_file()
    for name in model_names():
        path = model_path(name)
        assert path.is_file() and path.parent == MODELS_DIR
        text = path.read_text()
        assert "<mesh" not in text
        assert isinstance(default_params(name), type(default_params(name)))


@pytest.mark.parametrize("name", ["prismatic_1dof", "two_link_arm", "rp_arm", "flexible_joint"])
def test_files_hold_the_defaults(name):
    # Parsing the raw file (no edits) gives the same M, g and damping as the loader's defaults.
    raw = MultibodyPlant(0.0)
    Parser(raw).AddModels(str(model_path(name)))
    raw.Finalize()
    plant, _ = make_plant(name)
    assert raw.num_velocities() == plant.num_velocities()
    for q in SAMPLE_Q:
        q = q[: plant.num_positions()].copy()
        if name == "rp_arm":
            q[1] = 0.75  # inside the prismatic joint's limits
        c_raw, c = _context(raw, q), _context(plant, q)
        np.testing.assert_allclose(raw.CalcMassMatrix(c_raw), plant.CalcMassMatrix(c), atol=1e-12)
        np.testing.assert_allclose(
            raw.CalcGravityGeneralizedForces(c_raw),
            plant.CalcGravityGeneralizedForces(c),
            atol=1e-12,
        )
    for i in range(raw.num_joints()):
        joint = raw.get_joint(JointIndex(i))
        other = plant.GetJointByName(joint.name())
        np.testing.assert_array_equal(joint.default_damping_vector(), other.default_damping_vector())


@pytest.mark.parametrize(
    "name, n_actuators, actuators",
    [
        ("prismatic_1dof", 1, ["x_actuator"]),
        ("two_link_arm", 2, ["joint1_actuator", "joint2_actuator"]),
        ("rp_arm", 2, ["joint1_actuator", "joint2_actuator"]),
        ("flexible_joint", 1, ["motor_actuator"]),
    ],
)
def test_actuators_and_frames(name, n_actuators, actuators):
    plant, model = make_plant(name)
    assert isinstance(model, LoadedModel) and model.name == name
    assert plant.is_finalized() and plant.time_step() == 0.0
    assert plant.num_actuators() == n_actuators
    if name != "flexible_joint":
        assert plant.num_actuators() == plant.num_velocities()
    else:
        assert plant.num_velocities() == 2
    for actuator_name in actuators:
        actuator = plant.GetJointActuatorByName(actuator_name, model.instance)
        assert actuator.effort_limit() == DEFAULT_EFFORT_LIMIT
    frame = model.end_effector_frame(plant)
    assert frame.name() == END_EFFECTOR_FRAME
    assert plant.GetFrameByName(END_EFFECTOR_FRAME, model.instance).index() == frame.index()
    # No floating base: everything is welded to the world.
    assert plant.num_positions() == plant.num_velocities() == len(plant.GetPositionNames())


def test_effort_limit_override():
    plant, model = make_plant("two_link_arm", effort_limit=(50.0, 20.0))
    assert plant.GetJointActuatorByName("joint1_actuator").effort_limit() == 50.0
    assert plant.GetJointActuatorByName("joint2_actuator").effort_limit() == 20.0
    plant, _ = make_plant("prismatic_1dof", effort_limit=7.0)
    assert plant.GetJointActuatorByName("x_actuator").effort_limit() == 7.0
    _, model = make_plant("rp_arm", effort_limit=5.0)
    assert model.params.effort_limit == (5.0, 5.0)


# ----------------------------------------------------------------------------- prismatic


def test_prismatic_mass_gravity_spring_damping():
    plant, model = make_plant("prismatic_1dof")
    assert model.params == PrismaticParams()
    c = _context(plant, [0.4], [1.0])
    np.testing.assert_allclose(plant.CalcMassMatrix(c), [[1.0]])
    np.testing.assert_allclose(plant.CalcGravityGeneralizedForces(c), [0.0], atol=1e-15)
    np.testing.assert_allclose(_force_elements(plant, c), [0.0], atol=1e-15)
    assert plant.num_force_elements() == 1  # gravity only: no spring when stiffness = 0

    plant, model = make_plant(
        "prismatic_1dof", mass=2.5, stiffness=50.0, spring_reference=0.3, damping=3.0, coulomb=1.5
    )
    assert model.params.coulomb == 1.5
    np.testing.assert_allclose(plant.CalcMassMatrix(_context(plant, [0.0])), [[2.5]])
    for x, v in [(0.7, 0.0), (-1.2, 0.0), (0.7, 2.0)]:
        c = _context(plant, [x], [v])
        np.testing.assert_allclose(_force_elements(plant, c), [-50.0 * (x - 0.3) - 3.0 * v])
    # The joint is along world x.
    c = _context(plant, [0.7])
    p_WE = model.end_effector_frame(plant).CalcPoseInWorld(c).translation()
    np.testing.assert_allclose(p_WE, [0.7, 0.0, 0.0], atol=1e-15)


# ----------------------------------------------------------------------------- two-link arm


@pytest.mark.parametrize(
    "overrides",
    [{}, {"m1": 3.0, "m2": 0.5, "l1": 0.7, "l2": 1.3}],
)
def test_two_link_dynamics_match_closed_form(overrides):
    plant, model = make_plant("two_link_arm", **overrides)
    p = model.params
    assert isinstance(p, TwoLinkParams) and p.plane == "vertical"
    frame_E = model.end_effector_frame(plant)
    for q, v in zip(SAMPLE_Q, SAMPLE_V):
        c = _context(plant, q, v)
        np.testing.assert_allclose(
            plant.CalcMassMatrix(c), two_link_M(q, p.m1, p.m2, p.l1, p.l2), atol=1e-12
        )
        np.testing.assert_allclose(
            plant.CalcBiasTerm(c), two_link_bias(q, v, p.m2, p.l1, p.l2), atol=1e-12
        )
        # Drake's gravity generalized force is on the right-hand side: -g(q).
        np.testing.assert_allclose(
            plant.CalcGravityGeneralizedForces(c), -two_link_g(q, p.m1, p.m2, p.l1, p.l2),
            atol=1e-12,
        )
        # Vertical plane: x-z, q = 0 along +x, positive q up.
        x = p.l1 * math.cos(q[0]) + p.l2 * math.cos(q[0] + q[1])
        z = p.l1 * math.sin(q[0]) + p.l2 * math.sin(q[0] + q[1])
        np.testing.assert_allclose(
            frame_E.CalcPoseInWorld(c).translation(), [x, 0.0, z], atol=1e-12
        )


def test_two_link_overrides_change_M():
    q = [0.3, 1.1]
    M0 = make_plant("two_link_arm")[0]
    M1 = make_plant("two_link_arm", m2=3.0, l2=0.5)[0]
    M0 = M0.CalcMassMatrix(_context(M0, q))
    M1 = M1.CalcMassMatrix(_context(M1, q))
    assert not np.allclose(M0, M1)
    np.testing.assert_allclose(M1, two_link_M(q, 2.0, 3.0, 1.0, 0.5), atol=1e-12)


def test_two_link_horizontal_plane():
    plant, model = make_plant("two_link_arm", plane="horizontal")
    p = model.params
    for q, v in zip(SAMPLE_Q, SAMPLE_V):
        c = _context(plant, q, v)
        np.testing.assert_allclose(plant.CalcGravityGeneralizedForces(c), [0.0, 0.0], atol=1e-12)
        np.testing.assert_allclose(
            plant.CalcMassMatrix(c), two_link_M(q, p.m1, p.m2, p.l1, p.l2), atol=1e-12
        )
        x = p.l1 * math.cos(q[0]) + p.l2 * math.cos(q[0] + q[1])
        y = p.l1 * math.sin(q[0]) + p.l2 * math.sin(q[0] + q[1])
        np.testing.assert_allclose(
            model.end_effector_frame(plant).CalcPoseInWorld(c).translation(), [x, y, 0.0],
            atol=1e-12,
        )


def test_two_link_damping():
    plant, model = make_plant("two_link_arm", damping=(0.5, 0.2), plane="horizontal")
    assert model.params.damping == (0.5, 0.2)
    c = _context(plant, [0.1, 0.2], [2.0, -3.0])
    np.testing.assert_allclose(_force_elements(plant, c), [-1.0, 0.6], atol=1e-12)
    _, model = make_plant("two_link_arm", damping=0.4)
    assert model.params.damping == (0.4, 0.4)


# ----------------------------------------------------------------------------- RP arm


@pytest.mark.parametrize("overrides", [{}, {"m1": 2.0, "m2": 0.5, "l1": 0.3, "izz1": 0.2, "izz2": 0.01}])
def test_rp_dynamics_match_closed_form(overrides):
    plant, model = make_plant("rp_arm", **overrides)
    p = model.params
    assert isinstance(p, RPParams)
    frame_E = model.end_effector_frame(plant)
    for q, v in zip(SAMPLE_Q, SAMPLE_V):
        q = np.array([q[0], 0.5 + 0.5 * abs(q[1]) / math.pi])
        c = _context(plant, q, v)
        np.testing.assert_allclose(plant.CalcMassMatrix(c), rp_M(q, p), atol=1e-12)
        np.testing.assert_allclose(plant.CalcBiasTerm(c), rp_bias(q, v, p), atol=1e-12)
        np.testing.assert_allclose(plant.CalcGravityGeneralizedForces(c), -rp_g(q, p), atol=1e-12)
        # The end effector (link 2's centre of mass) is at distance d2 from joint 1.
        expected = [q[1] * math.cos(q[0]), 0.0, q[1] * math.sin(q[0])]
        np.testing.assert_allclose(frame_E.CalcPoseInWorld(c).translation(), expected, atol=1e-12)


def test_rp_defaults_and_limits():
    plant, model = make_plant("rp_arm")
    p = model.params
    assert (p.m1, p.m2, p.l1, p.izz1, p.izz2) == (1.0, 0.8, 0.2, 0.1, 0.07)
    # M at d2 = 0.75: 0.1 + 1 * 0.04 + 0.07 + 0.8 * 0.5625 = 0.66.
    c = plant.CreateDefaultContext()
    np.testing.assert_allclose(plant.GetPositions(c), [0.0, 0.75])
    np.testing.assert_allclose(plant.CalcMassMatrix(c), np.diag([0.66, 0.8]), atol=1e-12)
    joint2 = plant.GetJointByName("joint2", model.instance)
    np.testing.assert_array_equal(joint2.position_lower_limits(), [0.5])
    np.testing.assert_array_equal(joint2.position_upper_limits(), [1.0])
    np.testing.assert_array_equal(
        plant.GetJointByName("joint1").position_lower_limits(), [-np.inf]
    )
    plant, _ = make_plant("rp_arm", d2_min=0.2, d2_max=0.4)
    joint2 = plant.GetJointByName("joint2")
    assert (joint2.position_lower_limits()[0], joint2.position_upper_limits()[0]) == (0.2, 0.4)
    np.testing.assert_allclose(plant.GetPositions(plant.CreateDefaultContext()), [0.0, 0.3])
    plant, _ = make_plant("rp_arm", plane="horizontal")
    c = _context(plant, [0.4, 0.8])
    np.testing.assert_allclose(plant.CalcGravityGeneralizedForces(c), [0.0, 0.0], atol=1e-12)


# ----------------------------------------------------------------------------- flexible joint


def _stiffness_matrix(plant, q0, h=1e-4):
    K = np.zeros((2, 2))
    for j in range(2):
        dq = np.zeros(2)
        dq[j] = h
        tau_plus = _force_elements(plant, _context(plant, q0 + dq, [0, 0]))
        tau_minus = _force_elements(plant, _context(plant, q0 - dq, [0, 0]))
        K[:, j] = -(tau_plus - tau_minus) / (2 * h)
    return K


@pytest.mark.parametrize(
    "overrides", [{}, {"motor_inertia": 0.01, "link_inertia": 0.5, "stiffness": 100.0}]
)
def test_flexible_joint_resonance(overrides):
    plant, model = make_plant("flexible_joint", **overrides)
    p = model.params
    q0 = np.array([0.3, -0.1])
    M = plant.CalcMassMatrix(_context(plant, q0))
    np.testing.assert_allclose(
        M,
        [[p.motor_inertia + p.link_inertia, p.link_inertia], [p.link_inertia, p.link_inertia]],
        atol=1e-12,
    )
    K = _stiffness_matrix(plant, q0)
    np.testing.assert_allclose(K, [[0.0, 0.0], [0.0, p.stiffness]], atol=1e-6)
    eig = np.sort(np.linalg.eigvals(np.linalg.solve(M, K)).real)
    assert abs(eig[0]) < 1e-6
    omega = math.sqrt(eig[1])
    assert omega == pytest.approx(flexible_joint_resonance(p), rel=1e-8)
    assert omega == pytest.approx(
        math.sqrt(p.stiffness * (p.motor_inertia + p.link_inertia) / (p.motor_inertia * p.link_inertia)),
        rel=1e-8,
    )
    assert p.resonant_frequency == flexible_joint_resonance(p)
    # Rotor held still: the link alone on the spring.
    assert flexible_joint_resonance(p, clamped_motor=True) == pytest.approx(
        math.sqrt(K[1, 1] / M[1, 1]), rel=1e-8
    )
    # Gravity does nothing; the spring's damping acts on the deflection rate only.
    np.testing.assert_allclose(plant.CalcGravityGeneralizedForces(_context(plant, q0)), 0.0, atol=1e-12)
    tau = _force_elements(plant, _context(plant, [0.0, 0.0], [1.0, 2.0]))
    np.testing.assert_allclose(tau, [0.0, -p.damping * 2.0], atol=1e-12)


def test_flexible_joint_default_resonance_is_in_range():
    omega = flexible_joint_resonance()
    assert 10.0 <= omega <= 30.0
    assert omega == pytest.approx(20.0)
    assert flexible_joint_resonance(clamped_motor=True) == pytest.approx(math.sqrt(16.0 / 0.2))


# ----------------------------------------------------------------------------- control model


@pytest.mark.parametrize("name", ["prismatic_1dof", "two_link_arm", "rp_arm", "flexible_joint"])
def test_control_model_scales_M_and_g(name):
    true_plant, true_model = make_plant(name)
    plant, model = make_control_model(name, mass_scale=1.2)
    assert plant.is_finalized() and plant.time_step() == 0.0
    q = [0.4, 0.7][: plant.num_positions()]
    c_true, c = _context(true_plant, q), _context(plant, q)
    np.testing.assert_allclose(
        plant.CalcMassMatrix(c), 1.2 * true_plant.CalcMassMatrix(c_true), atol=1e-12
    )
    np.testing.assert_allclose(
        plant.CalcGravityGeneralizedForces(c),
        1.2 * true_plant.CalcGravityGeneralizedForces(c_true),
        atol=1e-12,
    )
    # The recorded parameters are the estimates, and rebuild the same M.
    rebuilt, _ = make_plant(name, params=model.params)
    np.testing.assert_allclose(
        rebuilt.CalcMassMatrix(_context(rebuilt, q)), plant.CalcMassMatrix(c), atol=1e-12
    )
    assert model.params != true_model.params


def test_control_model_damping_and_overrides():
    plant, model = make_control_model(
        "two_link_arm", include_damping=False, damping=(0.5, 0.5), m2=2.0
    )
    assert model.params.damping == (0.0, 0.0) and model.params.m2 == 2.0
    c = _context(plant, [0.1, 0.2], [1.0, 1.0])
    # Gravity goes to body forces, not generalized forces: these are the damping torques.
    np.testing.assert_allclose(_force_elements(plant, c), [0.0, 0.0], atol=1e-12)
    true_plant, _ = make_plant("two_link_arm", damping=(0.5, 0.5), m2=2.0)
    np.testing.assert_allclose(
        _force_elements(true_plant, _context(true_plant, [0.1, 0.2], [1.0, 1.0])), [-0.5, -0.5]
    )
    plant, model = make_control_model("two_link_arm", damping=(0.5, 0.25))
    assert model.params.damping == (0.5, 0.25)
    assert plant.GetJointByName("joint2").default_damping() == 0.25
    _, model = make_control_model("prismatic_1dof", include_damping=False, damping=1.0, coulomb=2.0)
    assert (model.params.damping, model.params.coulomb) == (0.0, 0.0)
    _, model = make_control_model("rp_arm", mass_scale=0.5)
    assert (model.params.m1, model.params.izz2, model.params.l1) == (0.5, 0.035, 0.2)


def test_scale_inertias_in_urdf_user_text():
    text = """<robot name="r" xmlns:drake="http://drake.mit.edu">
      <link name="a"><inertial><mass value="2"/>
        <inertia ixx="0.1" ixy="0.01" ixz="0" iyy="0.2" iyz="0" izz="0.3"/></inertial></link>
      <joint name="j" type="continuous"><parent link="world"/><child link="a"/>
        <axis xyz="0 0 1"/></joint>
      <transmission type="SimpleTransmission" name="t"><joint name="j"/>
        <actuator name="u"><drake:rotor_inertia value="0.5"/></actuator></transmission>
    </robot>"""
    scaled = scale_inertias_in_urdf(text, 3.0)
    assert re.search(r'mass value="6\.0"', scaled)
    assert 'izz="0.8999999999999999"' in scaled or 'izz="0.9"' in scaled
    assert 'ixy="0.03"' in scaled
    assert re.search(r'rotor_inertia value="1\.5"', scaled)
    plant = MultibodyPlant(0.0)
    Parser(plant).AddModelsFromString(scaled, "urdf")
    plant.Finalize()
    # izz + rotor inertia (gear ratio 1): 3 * (0.3 + 0.5).
    np.testing.assert_allclose(plant.CalcMassMatrix(plant.CreateDefaultContext()), [[2.4]])
    with pytest.raises(ValueError, match=r"scale_inertias_in_urdf\.scale must be positive"):
        scale_inertias_in_urdf(text, 0.0)
    with pytest.raises(ValueError, match="not valid XML"):
        scale_inertias_in_urdf("<robot", 2.0)


# ----------------------------------------------------------------------------- builder, parser


def test_add_model_to_builder():
    builder = DiagramBuilder()
    plant, scene_graph, model = add_model_to_builder(builder, "two_link_arm", time_step=1e-3, m2=1.5)
    assert plant.get_name() == "plant" and plant.is_finalized() and plant.time_step() == 1e-3
    assert model.params.m2 == 1.5
    assert scene_graph.model_inspector().num_geometries() == 5
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    plant_context = plant.GetMyContextFromRoot(context)
    M = plant.CalcMassMatrix(plant_context)
    np.testing.assert_allclose(M, two_link_M([0, 0], 2.0, 1.5, 1.0, 1.0), atol=1e-12)


def test_add_two_models_with_prefixed_parsers_and_autodiff():
    plant = MultibodyPlant(0.0)
    left = add_model(plant, "two_link_arm", parser=Parser(plant, "left"))
    right = add_model(plant, "flexible_joint", parser=Parser(plant, "right"), stiffness=4.0)
    spring = add_model(plant, "prismatic_1dof", stiffness=2.0)
    plant.Finalize()
    assert plant.num_velocities() == 5 and plant.num_actuators() == 4
    assert plant.GetModelInstanceName(left.instance) == "left::two_link_arm"
    assert right.params.stiffness == 4.0 and spring.params.stiffness == 2.0
    assert left.end_effector_frame(plant).body().name() == "link2"
    # Springs and point masses convert to AutoDiffXd (controllers' Linearize).
    plant_ad = plant.ToScalarType[AutoDiffXd]()
    assert plant_ad.num_force_elements() == plant.num_force_elements() == 3


# ----------------------------------------------------------------------------- bad arguments


@pytest.mark.parametrize(
    "cls, kwargs, message",
    [
        (PrismaticParams, {"mass": 0.0}, r"PrismaticParams\.mass must be positive \(kg\)"),
        (PrismaticParams, {"mass": float("nan")}, r"PrismaticParams\.mass must be finite \(kg\)"),
        (PrismaticParams, {"damping": -1.0}, r"PrismaticParams\.damping must be non-negative"),
        (PrismaticParams, {"stiffness": -2.0}, r"PrismaticParams\.stiffness must be non-negative"),
        (PrismaticParams, {"coulomb": -0.1}, r"PrismaticParams\.coulomb must be non-negative"),
        (PrismaticParams, {"spring_reference": math.inf}, r"PrismaticParams\.spring_reference must be finite"),
        (PrismaticParams, {"effort_limit": 0.0}, r"PrismaticParams\.effort_limit must be positive"),
        (PrismaticParams, {"mass": "heavy"}, r"PrismaticParams\.mass must be a real number, got 'heavy'"),
        (TwoLinkParams, {"m1": -2.0}, r"TwoLinkParams\.m1 must be positive \(kg\)"),
        (TwoLinkParams, {"m2": 0.0}, r"TwoLinkParams\.m2 must be positive"),
        (TwoLinkParams, {"l1": 0.0}, r"TwoLinkParams\.l1 must be positive \(m\)"),
        (TwoLinkParams, {"l2": -1.0}, r"TwoLinkParams\.l2 must be positive"),
        (TwoLinkParams, {"plane": "sideways"}, r"TwoLinkParams\.plane must be one of \('vertical', 'horizontal'\)"),
        (TwoLinkParams, {"damping": (0.1, -0.1)}, r"TwoLinkParams\.damping must be non-negative.*at index 1"),
        (TwoLinkParams, {"damping": (0.1, 0.1, 0.1)}, r"TwoLinkParams\.damping must be a scalar or have length 2"),
        (TwoLinkParams, {"effort_limit": (1.0, 0.0)}, r"TwoLinkParams\.effort_limit must be positive.*at index 1"),
        (RPParams, {"m1": 0.0}, r"RPParams\.m1 must be positive"),
        (RPParams, {"m2": -1.0}, r"RPParams\.m2 must be positive"),
        (RPParams, {"l1": 0.0}, r"RPParams\.l1 must be positive"),
        (RPParams, {"izz1": 0.0}, r"RPParams\.izz1 must be positive \(kg m\^2\)"),
        (RPParams, {"izz2": -0.1}, r"RPParams\.izz2 must be positive"),
        (RPParams, {"d2_min": 1.0, "d2_max": 0.5}, r"RPParams\.d2_max must be greater than d2_min = 1\.0"),
        (RPParams, {"d2_max": math.inf}, r"RPParams\.d2_max must be finite"),
        (RPParams, {"plane": "Vertical"}, r"RPParams\.plane must be one of"),
        (RPParams, {"damping": -1.0}, r"RPParams\.damping must be non-negative"),
        (FlexibleJointParams, {"motor_inertia": 0.0}, r"FlexibleJointParams\.motor_inertia must be positive"),
        (FlexibleJointParams, {"link_inertia": -1.0}, r"FlexibleJointParams\.link_inertia must be positive"),
        (FlexibleJointParams, {"stiffness": 0.0}, r"FlexibleJointParams\.stiffness must be positive"),
        (FlexibleJointParams, {"damping": -0.5}, r"FlexibleJointParams\.damping must be non-negative"),
    ],
)
def test_bad_params(cls, kwargs, message):
    with pytest.raises(ValueError, match=message):
        cls(**kwargs)


def test_bad_loader_arguments():
    with pytest.raises(
        ValueError,
        match=r"unknown model 'three_link'; the models are: prismatic_1dof, two_link_arm, rp_arm, flexible_joint",
    ):
        make_plant("three_link")
    for fn in (model_path, default_params):
        with pytest.raises(ValueError, match="unknown model"):
            fn("nope")
    with pytest.raises(
        ValueError,
        match=r"unknown override 'mass' for model 'two_link_arm'; valid keys: m1, m2, l1, l2, plane, damping, effort_limit",
    ):
        make_plant("two_link_arm", mass=2.0)
    with pytest.raises(ValueError, match="unknown override 'm3'"):
        make_control_model("rp_arm", m3=1.0)
    with pytest.raises(ValueError, match="unknown override 'k'"):
        add_model_to_builder(DiagramBuilder(), "flexible_joint", k=1.0)
    with pytest.raises(ValueError, match=r"TwoLinkParams\.m1 must be positive"):
        make_plant("two_link_arm", m1=-1.0)
    with pytest.raises(ValueError, match=r"make_plant\.time_step must be non-negative"):
        make_plant("two_link_arm", time_step=-0.1)
    with pytest.raises(ValueError, match=r"add_model_to_builder\.time_step must be non-negative"):
        add_model_to_builder(DiagramBuilder(), "two_link_arm", time_step=-1.0)
    with pytest.raises(ValueError, match=r"make_control_model\.mass_scale must be positive"):
        make_control_model("two_link_arm", mass_scale=0.0)
    with pytest.raises(ValueError, match="params for model 'rp_arm' must be a RPParams, got TwoLinkParams"):
        make_plant("rp_arm", params=TwoLinkParams())
    with pytest.raises(ValueError, match="must be a FlexibleJointParams"):
        flexible_joint_resonance(RPParams())
    finalized, _ = make_plant("prismatic_1dof")
    with pytest.raises(ValueError, match="plant must not be finalized"):
        add_model(finalized, "two_link_arm")
    plant, other = MultibodyPlant(0.0), MultibodyPlant(0.0)
    with pytest.raises(ValueError, match="parser must be a Parser of the given plant"):
        add_model(plant, "two_link_arm", parser=Parser(other))


def test_model_urdf_applies_overrides_without_touching_the_file():
    before = model_path("two_link_arm").read_text()
    text = model_urdf("two_link_arm", l1=0.25, plane="horizontal")
    assert 'xyz="0.25 0.0 0.0"' in text and 'rpy="0.0 0.0 0.0"' in text
    assert model_path("two_link_arm").read_text() == before
