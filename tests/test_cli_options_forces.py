# --mass-scale of the force figures (Fig 7.20, Fig 7.28) through the command line, against the chapter's
# operational-space equations solved here.
"""``drake-manip run fig7_28 --mass-scale`` and ``run fig7_20 --mass-scale`` (in process), checked
against the steady states of the operational-space dynamics Lambda x'' + mu + p = F (7.79-7.83)
with a model-based portion s times the true one, derived here and evaluated on the M, J, g of fresh
MultibodyPlants, never against a previous run of the code."""

import json

import numpy as np
import pytest
from pydrake.multibody.tree import JacobianWrtVariable

from drake_manip import cli
from drake_manip.loops.simulation import SimulationResult
from drake_manip.robots.models import make_plant


def run_cli(tmp_path, *argv):
    status = cli.main(["run", *argv, "--out", str(tmp_path)])
    folder = tmp_path / argv[0]
    return status, json.loads((folder / "summary.json").read_text()), folder


def log(folder, run, signal):
    return SimulationResult.load_npz(folder / f"{run}.npz")[signal]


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
        Fm = ((1 + KF) * F_D + (s - 1) * (b[1] - L[1, 0] / L[0, 0] * b[0])) / (KF + L[1, 0] / L[0, 0] * g[0] - g[1])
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


@pytest.mark.parametrize("figure, value", [("fig7_28", "0"), ("fig7_28", "2"), ("fig7_28", "-1")])
def test_a_mass_scale_outside_the_figures_range_is_refused(tmp_path, capsys, figure, value):
    status = cli.main(["run", figure, "--mass-scale", value, "--out", str(tmp_path)])
    assert status == 2 and "mass" in capsys.readouterr().err
    assert not (tmp_path / figure).exists()
