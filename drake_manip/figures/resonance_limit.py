# Section 7.4.1: the structural-resonance limit on the closed-loop frequency, omega < omega_res / 2.
"""Gain limit of an unmodelled resonance (section 7.4.1): ``limit_resonance``.

The ``flexible_joint`` model (motor, torsional spring, link) is driven by the unit-mass goal servo
designed on the rigid inertia I_m + I_L, the spring ignored, at omega / (omega_res / 2) in
:data:`RESONANCE_RATIOS`. omega_res is the structure's lowest resonance sqrt(k / I_L), the link's
mode against a held motor. The prediction is the linear model M q'' + C q' + K q = B tau (numpy):
near the resonance the link rings at the frequency and damping of the least-damped closed-loop
eigenvalue, measured on the logged deflection.
"""

from __future__ import annotations

import numpy as np

from ..analysis import crossing_times, damped_frequency, damping_ratio_from_extrema, extrema, rule_against_exact
from ..design import analyze_second_order, max_admissible_omega, unit_mass_gains
from ..loops import build_one_dof_loop
from ..robots import FlexibleJointParams, flexible_joint_resonance
from . import Comparison, Figure, FigureRun, register
from ._limits import DESIGN_BAND, GOAL, UNLIMITED, deviation, plot_limit, simulate_to_divergence, zeta_or_one
from ._options import PRECISE, duration_or_default, integrate_rk4

__all__ = ["FIGURE_RESONANCE", "RESONANCE_RATIOS", "diagram_resonance", "flexible_joint_closed_loop",
           "run_resonance"]

RESONANCE_RATIOS = (0.5, 1.0, 2.0)  # omega / (omega_res / 2); 2.0 is omega = omega_res


def flexible_joint_closed_loop(params: FlexibleJointParams, kp: float, kv: float) -> np.ndarray:
    """A of y' = A y, y = [theta_m - x_d, delta, theta_m', delta'], motor under PD.

    M q'' + C q' + K q = B tau with M = [[I_m + I_L, I_L], [I_L, I_L]],
    C = diag(0, c), K = diag(0, k), B = [1, 0], and tau = -kp (theta_m - x_d) - kv theta_m'.
    """
    im, il, k, c = params.motor_inertia, params.link_inertia, params.stiffness, params.damping
    M = np.array([[im + il, il], [il, il]])
    K = np.diag([kp, k])
    C = np.diag([kv, c])
    Minv = np.linalg.inv(M)
    return np.block([[np.zeros((2, 2)), np.eye(2)], [-Minv @ K, -Minv @ C]])



def _free_response(A, y0, t):
    """y(t) of y' = A y: by eigendecomposition, or by RK4 when A is close to defective."""
    lam, V = np.linalg.eig(A)
    t = np.asarray(t, dtype=float)
    if np.linalg.cond(V) > 1e6:
        t_rk, y = integrate_rk4(lambda _, y: A @ y, y0, float(t.max()), 1e-4)
        return np.column_stack([np.interp(t, t_rk, y[:, i]) for i in range(y.shape[1])])
    c = np.linalg.solve(V, np.asarray(y0, dtype=complex))
    return np.real((V * c) @ np.exp(np.outer(lam, t))).T



def _flexible_loop(omega: float, zeta: float):
    """The ``flexible_joint`` model under a servo designed on the rigid inertia I_m + I_L."""
    return build_one_dof_loop(name=f"flexible joint, rigid design omega = {omega:.3g} rad/s",
                              model="flexible_joint", controller="servo", omega=omega, zeta=zeta,
                              desired=GOAL, plant_params=UNLIMITED)



def _resonance_limit(params: FlexibleJointParams):
    """The flexible joint's resonances and the limit they set [rad/s].

    Returns:
        ``(omega_res, omega_free, omega_max)``: the lowest resonance sqrt(k / I_L), the free
        two-inertia mode and the admissible omega_res / 2.
    """
    omega_res = flexible_joint_resonance(params, clamped_motor=True)
    omega_max, _ = max_admissible_omega(resonant_frequency=omega_res)
    return omega_res, flexible_joint_resonance(params), omega_max



def diagram_resonance(zeta=None):
    """The Diagram of the flexible joint at the last ratio of :data:`RESONANCE_RATIOS`, not
    simulated.

    ``zeta`` as in :func:`run_resonance`.
    """
    _, _, omega_max = _resonance_limit(FlexibleJointParams())
    return _flexible_loop(max(RESONANCE_RATIOS) * omega_max, zeta_or_one(zeta)).diagram



def run_resonance(duration=None, zeta=None) -> FigureRun:
    """The flexible joint under a rigid-inertia design, omega / (omega_res / 2) in :data:`RESONANCE_RATIOS`.

    Args:
        duration: Simulated time [s] of each run (default 6 s; the ringing is measured on its
            second half).
        zeta: Designed damping ratio (default 1).

    Raises:
        ValueError: A non-positive duration, a negative zeta.
    """
    duration = duration_or_default(duration, FIGURE_RESONANCE.default_duration)
    zeta = zeta_or_one(zeta)
    params = FlexibleJointParams()
    omega_res, omega_free, omega_max = _resonance_limit(params)  # sqrt(k / I_L), free, omega_res / 2
    inertia = params.motor_inertia + params.link_inertia
    runs, results, comparisons, loops = {}, {}, [], {}
    ringing = {}
    for r in RESONANCE_RATIOS:
        omega = r * omega_max
        kp1, kv1 = unit_mass_gains(omega, zeta)
        loop = _flexible_loop(omega, zeta)
        loops[r] = loop
        result, err = simulate_to_divergence(loop, duration, positions=[0.0, 0.0], **PRECISE)
        link = result["link"]
        design = analyze_second_order(1.0, kv1, kp1).response(link.time, 0.0, 0.0, x_eq=GOAL)
        A = flexible_joint_closed_loop(params, inertia * kp1, inertia * kv1)
        y = _free_response(A, [-GOAL, 0.0, 0.0, 0.0], link.time)
        predicted_link = GOAL + y[:, 0] + y[:, 1]
        results[f"ratio_{r:g}".replace(".", "_")] = result
        runs[r] = dict(t=link.time, x=link["theta_L"], omega=omega, diverged=err is not None,
                       deviation=deviation(link["theta_L"], design))
        comparisons.append(Comparison(
            f"max |link angle - linear flexible model|, omega = {r:g} omega_res/2 [rad]", 0.0,
            float(np.max(np.abs(link["theta_L"] - predicted_link))), 1e-6, "=", "7.4.1"))
        lam = np.linalg.eigvals(A)
        slow = lam[np.argmin(-lam.real / np.abs(lam))]  # least-damped closed-loop mode
        ringing[r] = dict(frequency=abs(slow.imag), zeta=-slow.real / abs(slow))
    # Near the resonance the link rings: measure the frequency and damping of the deflection's
    # ringing once the fast modes have died out, against the least-damped eigenvalue.
    near = max(RESONANCE_RATIOS)
    res_near = results[f"ratio_{near:g}".replace(".", "_")]
    plant_state = res_near["link"]
    motor = res_near["state"]
    t = plant_state.time
    deflection = plant_state["theta_L"] - motor["x"]
    deflection_rate = plant_state["theta_L_dot"] - motor["xdot"]
    late = t > 0.5 * t[-1]  # the other modes decay at least four times faster
    zeros = crossing_times(t[late], deflection[late])
    _, peaks = extrema(t[late], deflection[late], deflection_rate[late])
    comparisons += [
        Comparison(f"deviation of the link within the limit, omega = {min(RESONANCE_RATIOS):g} omega_res/2 "
                   f"(design band {DESIGN_BAND:g})", DESIGN_BAND, runs[min(RESONANCE_RATIOS)]["deviation"],
                   0.0, "<", "7.4.1"),
        Comparison(f"deviation of the link near the resonance, omega = {near:g} omega_res/2 "
                   f"(design band {DESIGN_BAND:g})", DESIGN_BAND, runs[near]["deviation"], 0.0, ">",
                   "7.4.1"),
    ]
    if zeros.size >= 3 and peaks.size >= 3:
        comparisons += [
            Comparison(f"link ringing frequency, omega = {near:g} omega_res/2 [rad/s]",
                       ringing[near]["frequency"], float(damped_frequency(zeros[:6])), 1e-4, "=", "7.4.1"),
            Comparison(f"link ringing damping ratio, omega = {near:g} omega_res/2",
                       ringing[near]["zeta"], float(damping_ratio_from_extrema(peaks[:6])), 1e-4, "=",
                       "7.4.1"),
        ]
    ratios = np.linspace(0.1, 2.0, 58)
    t_grid = np.linspace(0.0, duration, 3001)
    sweep = []
    for r in ratios:
        kp1, kv1 = unit_mass_gains(r * omega_max, zeta)
        y = _free_response(flexible_joint_closed_loop(params, inertia * kp1, inertia * kv1),
                           [-GOAL, 0.0, 0.0, 0.0], t_grid)
        design = analyze_second_order(1.0, kv1, kp1).response(t_grid, 0.0, 0.0, x_eq=GOAL)
        sweep.append(deviation(GOAL + y[:, 0] + y[:, 1], design))

    # The rule beside the analysis: the collocated motor loop keeps positive margins at every omega.
    exact = rule_against_exact(lambda w: _flexible_loop(w, zeta), omega_max)
    comparisons.append(Comparison(
        "phase margin at the rule omega_res/2 [deg] (> 0; exact limit: "
        + ("none, stable to 20 x the rule)" if exact["exact_omega"] is None
           else f"{exact['exact_omega']:.3g} rad/s)"),
        0.0, exact["margins_at_rule"]["phase_margin_deg"], 0.0, ">", "7.4.1"))

    def plot(fig):
        plot_limit(fig, runs, zeta,
                    (ratios, np.minimum(sweep, 10.0)),
                    limit_label=f"rule omega_res/2 = {omega_max:.3g} rad/s, exact: "
                                + ("none (stable)" if exact["exact_omega"] is None
                                   else f"{exact['exact_omega']:.3g} rad/s"),
                    variable="linear flexible model",
                    title=f"flexible joint, design on I_m + I_L = {inertia:g} kg m^2",
                    ylabel="link angle theta_L [rad]", normalized=False)

    return FigureRun(diagram=loops[near].diagram, results=results, comparisons=comparisons, plot=plot,
                     notes=dict(resonant_frequency=omega_res, free_resonant_frequency=omega_free,
                                omega_max=omega_max, zeta=zeta,
                                inertia=inertia, ratios=RESONANCE_RATIOS,
                                least_damped_mode={str(r): ringing[r] for r in ringing},
                                rule_vs_exact=exact, **PRECISE))



FIGURE_RESONANCE = register(Figure(
    name="limit_resonance", number="7.4.1",
    title="Gain limit: a flexible joint, omega against omega_res / 2",
    section="7.4.1", equations=("7.22",), run=run_resonance, options=("zeta",), default_duration=6.0, min_duration=6.0,
    diagram=diagram_resonance,
    blocks=("goal x_d", "servo", "model-based portion", "plant", "motor encoder", "link angle")))
