# --mass-scale of the force figures (Fig 7.20, Fig 7.28) through the command line, against the chapter's
# operational-space equations solved here.
"""``drake-manip run fig7_28 --mass-scale`` and ``run fig7_20 --mass-scale`` (in process), checked
against the steady states of the operational-space dynamics Lambda x'' + mu + p = F (7.79-7.83)
with a model-based portion s times the true one, derived here and evaluated on the M, J, g of fresh
MultibodyPlants, never against a previous run of the code."""


import numpy as np
import pytest
from pydrake.multibody.tree import JacobianWrtVariable

from drake_manip import cli
from drake_manip.robots.models import make_plant

from cli_runs import log, run_cli


# Fig 7.28's numbers: wall face x = 1.5 m, tool radius 1 cm, Coulomb mu = 0.3, F_d = 10 N, k_f = 0.5,
# motion servo omega = 20 rad/s, zeta = 1 (k'_p = 400, k'_v = 40), sliding down (-z) at 0.25 m/s
# from t = 0.9 s to 2.9 s, the servo settled 6 / (zeta omega) = 0.3 s after the start.
RADIUS, FRICTION, F_D, KF, KP, KV = 0.01, 0.3, 10.0, 0.5, 400.0, 40.0
SLIDING_FROM, SLIDING_TO = 0.9 + 0.3, 2.9  # the cruise ends at 0.9 + 2 s


def wall_terms(plant, context, q, v):
    """Rows (z, x) of the task at the tool centre: Lambda, mu + p, and g, the contact's task force
    per newton of normal force (the wall's -n and the friction -mu v_hat at the tool's surface),
    from the plant's M, J, J' v, C v and gravity:

        Lambda = (J M^-1 J^T)^-1,  mu + p = Lambda (J M^-1 (C v + g) - J' v),  g = J^-T J_C^T f
    """
    plant.SetPositions(context, q)
    plant.SetVelocities(context, v)
    E, W = plant.GetFrameByName("end_effector"), plant.world_frame()
    rows = [2, 0]
    J = plant.CalcJacobianTranslationalVelocity(context, JacobianWrtVariable.kV, E, np.zeros(3), W, W)[rows]
    Jdot_v = plant.CalcBiasTranslationalAcceleration(context, JacobianWrtVariable.kV, E, np.zeros(3),
                                                     W, W)[rows, 0]
    M = plant.CalcMassMatrix(context)
    bias = plant.CalcBiasTerm(context) - plant.CalcGravityGeneralizedForces(context)
    Lambda = np.linalg.inv(J @ np.linalg.solve(M, J.T))
    mu_p = Lambda @ (J @ np.linalg.solve(M, bias) - Jdot_v)
    X_WE = E.CalcPoseInWorld(context)
    p_EC = X_WE.inverse() @ (X_WE.translation() + [RADIUS, 0.0, 0.0])
    J_C = plant.CalcJacobianTranslationalVelocity(context, JacobianWrtVariable.kV, E, p_EC, W, W)
    f = np.array([-1.0, 0.0, FRICTION])  # per newton of normal force, sliding towards -z
    return Lambda, mu_p, np.linalg.solve(J.T, J_C.T @ f)


def wall_steady_state(q, v, s):
    """The proportional force loop's steady F_m and e_t with Lambda^ = s Lambda, mu^ + p^ = s (mu + p).

    With F = s Lambda Omega F' + Omega_bar F_force + s (mu + p) and x''_n = 0, x''_t = 0 (steady
    sliding), the task dynamics Lambda x'' + mu + p = F + F_m g read, row t (z) and row n (x):

        0 = -s Lambda_tt k'_p e_t + (s - 1)(mu + p)_t + F_m g_t
        Lambda_nt x''_t = 0 = -s Lambda_nt k'_p e_t + F_d - k_f (F_m - F_d) + (s - 1)(mu + p)_n + F_m g_n

    so s k'_p e_t = Lambda_tt^-1 [(s - 1)(mu + p)_t + F_m g_t] and
    F_m (k_f + Lambda_nt Lambda_tt^-1 g_t - g_n) = (1 + k_f) F_d + (s - 1) [(mu + p)_n - Lambda_nt
    Lambda_tt^-1 (mu + p)_t].
    """
    plant, _ = make_plant("two_link_arm")
    context = plant.CreateDefaultContext()
    F, e = [], []
    for qi, vi in zip(q, v):
        L, b, g = wall_terms(plant, context, qi, vi)
        coupling = L[1, 0] / L[0, 0]  # Lambda_nt Lambda_tt^-1, one motion row
        Fm = ((1 + KF) * F_D + (s - 1) * (b[1] - coupling * b[0])) / (KF + coupling * g[0] - g[1])
        F.append(Fm)
        e.append(((s - 1) * b[0] + Fm * g[0]) / (L[0, 0] * s * KP))
    return np.array(F), np.array(e)


def test_mass_scale_of_fig7_28_moves_the_normal_force_and_the_tangential_error_as_783_predicts(tmp_path):
    s = 1.25
    status, summary, folder = run_cli(tmp_path, "fig7_28", "--mass-scale", str(s))
    assert status == 0 and summary["notes"]["mass_scale"] == s
    assert all(c["agrees"] for c in summary["comparisons"])
    state = log(folder, "proportional", "state")
    sliding = (state.time >= SLIDING_FROM) & (state.time <= SLIDING_TO)
    q, v = state.values[sliding, :2], state.values[sliding, 2:]
    F_pred, e_steady = wall_steady_state(q, v, s)
    F_m = log(folder, "proportional", "wrist")["fx"][sliding]
    assert np.max(np.abs(F_m - F_pred) / F_pred) < 2e-3
    exact, _ = wall_steady_state(q, v, 1.0)  # the exact model's steady force is another
    assert np.mean(np.abs(F_m - exact) / exact) > 5e-3
    # The servo follows the slowly changing disturbance with its ramp lag k'_v / k'_p.
    t = state.time[sliding]
    e_pred = e_steady - KV / KP * np.gradient(e_steady, t)
    e_t = (log(folder, "proportional", "pose")["z"] - log(folder, "proportional", "desired")["z"])[sliding]
    assert np.max(np.abs(e_t - e_pred)) < 0.01 * np.max(np.abs(e_steady))
    _, e_exact = wall_steady_state(q, v, 1.0)
    assert np.max(np.abs(e_t - e_exact)) > 0.2 * np.max(np.abs(e_steady))
    # With the integral term the force loop absorbs the model's error on the normal row.
    wrist = log(folder, "integral", "wrist")
    F_pi = wrist["fx"][(wrist.time >= SLIDING_FROM) & (wrist.time <= SLIDING_TO)]
    assert np.max(np.abs(F_pi - F_D)) < 0.02 * F_D


# Fig 7.20's numbers: two iiwa14 arms with bases at y = +-0.45 m hold a 2 kg bar (0.08 x 0.5 x 0.08 m)
# at (0.6, 0, 0.45) m, flanges pointing down on its top 0.2 m either side of its centre; the bar's
# axes servo at omega = 10 rad/s, zeta = 1 (k'_p = 100).
BAR_MASS, BAR_SIZE, X_WO, GRASP_Y, KP_BAR = 2.0, (0.08, 0.5, 0.08), (0.6, 0.0, 0.45), 0.2, 100.0
BASES = {"left": 0.45, "right": -0.45}


def augmented_object(states, quaternion):
    """Lambda_+ = Lambda_L + sum Lambda_i and the p_i of each arm at O, p_+ = p_L + sum p_i, with
    Lambda_i = (J_i M_i^-1 J_i^T)^-1 and p_i = Lambda_i J_i M_i^-1 g_i (7.79-7.82) from a fresh plant of
    each arm, J_i the spatial Jacobian [w; v] of the bar's centre O as a point of the flange; the
    bar's Lambda_L = diag(R I_O R^T, m 1) with R its orientation (``quaternion``, w x y z)."""
    from pydrake.common.eigen_geometry import Quaternion
    from pydrake.math import RigidTransform, RotationMatrix
    from drake_manip.robots.scenes import make_arm_control_model

    X_WO_ = RigidTransform(np.array(X_WO))
    lx, ly, lz = BAR_SIZE
    I_O = BAR_MASS / 12.0 * np.diag([ly**2 + lz**2, lx**2 + lz**2, lx**2 + ly**2])
    R = RotationMatrix(Quaternion(np.asarray(quaternion) / np.linalg.norm(quaternion))).matrix()
    Lambda = np.zeros((6, 6))
    Lambda[:3, :3], Lambda[3:, 3:] = R @ I_O @ R.T, BAR_MASS * np.eye(3)
    p_plus, arms = np.array([0, 0, 0, 0, 0, BAR_MASS * 9.81]), {}
    for name, y in BASES.items():
        plant, _ = make_arm_control_model("iiwa14", base_pose=[0.0, y, 0.0])
        context = plant.CreateDefaultContext()
        plant.SetPositionsAndVelocities(context, states[name])
        X_WE = RigidTransform(RotationMatrix.MakeXRotation(np.pi),
                              [0.6, GRASP_Y if name == "left" else -GRASP_Y, X_WO[2] + 0.5 * BAR_SIZE[2]])
        p_EO = (X_WE.inverse() @ X_WO_).translation()
        E, W = plant.GetFrameByName("end_effector"), plant.world_frame()
        J = plant.CalcJacobianSpatialVelocity(context, JacobianWrtVariable.kV, E, p_EO, W, W)
        M = plant.CalcMassMatrix(context)
        g = -plant.CalcGravityGeneralizedForces(context)
        L = np.linalg.inv(J @ np.linalg.solve(M, J.T))
        arms[name] = (L, L @ J @ np.linalg.solve(M, g))
        Lambda += L
        p_plus = p_plus + arms[name][1]
    return Lambda, p_plus, arms


def test_mass_scale_of_fig7_20_holds_the_bar_off_its_goal_by_the_gravity_models_error(tmp_path):
    """Models s times the true ones: at rest F' = -k'_p e and every arm's and the bar's p balance
    gravity, Lambda_+ x'' + mu_+ + p_+ = s (Lambda_+ F' + mu_+ + p_+) gives
    e = (s - 1) / (s k'_p) Lambda_+^-1 p_+; arm i's own balance Lambda_i x'' + mu_i + p_i = F_i - W_i
    with F_i = s (Lambda_i F' + p_i) + W^_i leaves W_i - W^_i = (s - 1) (p_i - Lambda_i Lambda_+^-1 p_+)
    between the left grasp's weld reaction and its share: an internal wrench."""
    s = 1.2
    status, summary, folder = run_cli(tmp_path, "fig7_20", "--mass-scale", str(s))
    assert status == 0 and summary["notes"]["mass_scale"] == s
    assert all(c["agrees"] for c in summary["comparisons"])
    states = {n: log(folder, "regulation", f"state_{n}").values[-1] for n in BASES}
    Lambda, p_plus, arms = augmented_object(states, log(folder, "regulation", "X_WO").values[-1, :4])
    sag = (s - 1) / (s * KP_BAR) * np.linalg.solve(Lambda, p_plus)
    e = log(folder, "regulation", "object_error").values[-1, :6]
    assert np.max(np.abs(e - sag)) < 2e-3 * np.max(np.abs(sag))
    assert sag[5] > 0.01  # the heavier model lifts the bar by more than a centimetre
    L_left, p_left = arms["left"]
    internal = (s - 1) * (p_left - L_left @ np.linalg.solve(Lambda, p_plus))
    grasp = log(folder, "regulation", "grasp_left").values[-1]
    share = log(folder, "regulation", "shares").values[-1, :6]
    assert np.max(np.abs(grasp - share - internal)) < 0.01 * BAR_MASS * 9.81
    assert np.max(np.abs(internal)) > 0.05 * BAR_MASS * 9.81  # not the exact model's zero


@pytest.mark.parametrize("figure, value", [("fig7_28", "0"), ("fig7_28", "2"), ("fig7_28", "-1"),
                                           ("fig7_20", "0.5"), ("fig7_20", "1.5")])
def test_a_mass_scale_outside_the_figures_range_is_refused(tmp_path, capsys, figure, value):
    status = cli.main(["run", figure, "--mass-scale", value, "--out", str(tmp_path)])
    assert status == 2 and "mass" in capsys.readouterr().err
    assert not (tmp_path / figure).exists()


def test_a_scaled_arm_control_model_has_s_times_the_mass_matrix_and_gravity_of_the_arm():
    """scale_inertias_in_urdf multiplies every mass and inertia, centres of mass kept: M^ = s M, g^ = s g,
    and J (the kinematics) unchanged, at any configuration."""
    from drake_manip.robots.scenes import make_arm_control_model

    true, _ = make_arm_control_model("iiwa14", base_pose=[0.0, 0.45, 0.0])
    scaled, _ = make_arm_control_model("iiwa14", base_pose=[0.0, 0.45, 0.0], mass_scale=1.3)
    q = np.array([0.3, 0.7, -0.2, -1.1, 0.4, 0.9, -0.5])
    contexts = []
    for plant in (true, scaled):
        context = plant.CreateDefaultContext()
        plant.SetPositions(context, q)
        contexts.append(context)
    M, M_hat = (p.CalcMassMatrix(c) for p, c in zip((true, scaled), contexts))
    g, g_hat = (p.CalcGravityGeneralizedForces(c) for p, c in zip((true, scaled), contexts))
    assert np.max(np.abs(M_hat - 1.3 * M)) < 1e-12 * np.max(np.abs(M))
    assert np.max(np.abs(g_hat - 1.3 * g)) < 1e-12 * np.max(np.abs(g))
    poses = [p.GetFrameByName("end_effector").CalcPoseInWorld(c) for p, c in zip((true, scaled), contexts)]
    assert np.allclose(poses[0].GetAsMatrix4(), poses[1].GetAsMatrix4(), atol=1e-15)


@pytest.mark.parametrize("value", [0.0, -1.0, float("nan")])
def test_a_scaled_arm_control_model_refuses_a_non_positive_mass_scale(value):
    from drake_manip.robots.scenes import make_arm_control_model

    with pytest.raises(ValueError, match="mass_scale"):
        make_arm_control_model("iiwa14", mass_scale=value)
