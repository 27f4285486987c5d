# Section 7.4.1: the limits on the closed-loop frequency: sampling rate, time delay, structural resonance.
"""Control gain limitations (section 7.4.1), three runs.

The chapter's rules of thumb bound the closed-loop frequency omega:
omega < omega_sampling / 5, omega < omega_delay / 3, omega < omega_resonant / 2,
with the conventions of :func:`drake_manip.design.gains.max_admissible_omega`
(omega_sampling = 1 / T, the sampling rate, like omega_delay = 1 / delay;
omega_resonant in rad/s).
Each run designs the unit-mass goal servo for several omega, below and beyond
its limit, and measures how far the response strays from the design's closed
form (7.22): the *deviation*, max |x(t) - x_design(t)| over the run, as a
fraction of the step.  A response within :data:`DESIGN_BAND` (10 % of the
step) of the design's is taken as behaving as designed.

- ``limit_sampling``: the servo sampled every T seconds, its command held
  between samples, at 0.5, 1, 2.5 and 5.5 times omega_s / 5 = 1 / (5 T).
  Predicted exactly by the recursion of the held command on the unit mass
  (:func:`held_command_response`).  Within the rule the response stays within
  :data:`DESIGN_BAND` of the design, at 2.5 times it strays beyond, and at
  5.5 times (past the stability boundary omega T = 1 of zeta = 1) the loop
  diverges: the run stops with :class:`~drake_manip.loops.simulation.SimulationDiverged`,
  the figure keeps what was logged and its sampled-loop pole, identified from
  the logged samples, is compared with the eigenvalue of the exact
  discretization.
- ``limit_delay``: the force delayed on its way to the actuator by Drake's
  ``DiscreteTimeDelay`` (N = 20 samples per delay), predicted exactly by the
  same recursion with N samples of delay.
- ``limit_resonance``: the ``flexible_joint`` model (motor, torsional spring,
  link) driven by a servo designed on the rigid inertia I_m + I_L, the spring
  ignored.  omega_resonant is the lowest resonance of the structure,
  sqrt(k / I_L), the link's mode against a held motor, towards which the link
  mode moves as the motor loop stiffens (the free two-inertia mode,
  sqrt(k (I_m + I_L) / (I_m I_L)), is higher; both are in the run's notes).
  Predicted by the linear model M q'' + C q' + K q = B tau (numpy): near the
  resonance the link rings at the frequency and damping of the least-damped
  closed-loop eigenvalue, measured on the logged deflection.

With omega_sampling = 1 / T the rule admits omega T <= 0.2: the sampled PD
loop with zeta = 1 strays by 4 % of the step at the limit, by 10 % from 2.35
times it (omega T = 0.47), and is unstable from 5 times it (omega T = 1,
``stable_up_to_ratio`` in the notes).  Read as 2 pi / T the rule would admit
omega T up to 1.26, past that boundary.  The delay and resonance rules leave
the response within about 10 % of the design at their limit.
"""

from __future__ import annotations

import math

import numpy as np

from .._checks import check_positive
from ..design.gains import analyze_second_order, max_admissible_omega, unit_mass_gains
from ..analysis.measurements import crossing_times, damped_frequency, damping_ratio_from_extrema, extrema
from ..robots.models import FlexibleJointParams, flexible_joint_resonance
from ..loops.one_dof import build_one_dof_loop
from ..output.plotting import finish_axes, plot_prediction, plot_simulated
from ..loops.simulation import SimulationDiverged
from . import Comparison, Figure, FigureRun, register
from ._options import PRECISE, duration_or_default, integrate_rk4, zeta_option

__all__ = ["DESIGN_BAND", "FIGURE_DELAY", "FIGURE_RESONANCE", "FIGURE_SAMPLING", "SAMPLING_DIVERGENCE_LIMIT",
           "diagram_delay", "diagram_resonance", "diagram_sampling", "flexible_joint_closed_loop",
           "held_command_response", "run_delay", "run_resonance", "run_sampling"]

DESIGN_BAND = 0.1
"""Deviation from the design's response (fraction of the step) taken as "behaving as designed"."""

GOAL = 1.0  # step of the goal [m or rad], from rest at 0
SAMPLING_RATIOS = (0.5, 1.0, 2.5, 5.5)  # omega / (omega_s / 5), omega_s = 1 / T; unstable from 5
SAMPLING_DIVERGENCE_LIMIT = 1e3  # a plant position or velocity 1000 times the step (m, m/s): diverged
DELAY_RATIOS = (0.5, 1.0, 1.5, 3.0)  # omega / (omega_delay / 3)
RESONANCE_RATIOS = (0.5, 1.0, 2.0)  # omega / (omega_res / 2); 2.0 is omega = omega_res
DELAY = 0.05  # s
DELAY_STEPS = 20
LOGS_PER_PERIOD = 20  # samples of the sampled servo's log per sampling period
# The chapter's loops are linear: no actuator saturation (MultibodyPlant clamps u to the effort limit).
UNLIMITED = dict(effort_limit=1e12)


# ----------------------------------------------------------------------------------------------
# Independent predictions (numpy)
# ----------------------------------------------------------------------------------------------
def held_command_response(t, *, kp_prime, kv_prime, period, delay_steps=0, x0=0.0, v0=0.0,
                          goal=GOAL):
    """Exact response of the unit mass 1 x'' = u under a held, possibly delayed, servo command.

    The command f'_k = -k'_p (x_k - x_d) - k'_v v_k is computed from the state at
    the sample t_k = k T and applied, held, over [t_{k+N}, t_{k+N+1}) (zero before
    t_N): the sampled servo for N = 0, the delay line N T for N > 0.  Between
    samples the motion is the exact parabola x = x_k + v_k s + u_k s^2 / 2.

    Args:
        t: Times [s] at which to evaluate x.
        kp_prime, kv_prime: Unit-mass gains.
        period: T [s].
        delay_steps: N.
        x0, v0: Initial state.
        goal: x_d.

    Returns:
        ``(x, samples)``: x(t), and a dict of the sample times ``t_k`` and states ``x_k``, ``v_k``.
    """
    t = np.asarray(t, dtype=float)
    n = int(math.floor(t.max() / period + 1e-9)) + 1
    x, v, u = np.empty(n + 1), np.empty(n + 1), np.zeros(n)
    f = np.empty(n)
    x[0], v[0] = x0, v0
    for k in range(n):
        f[k] = -kp_prime * (x[k] - goal) - kv_prime * v[k]
        u[k] = f[k - delay_steps] if k >= delay_steps else 0.0
        x[k + 1] = x[k] + period * v[k] + 0.5 * period**2 * u[k]
        v[k + 1] = v[k] + period * u[k]
    k = np.minimum(np.floor(t / period + 1e-9).astype(int), n - 1)
    s = t - k * period
    return x[k] + v[k] * s + 0.5 * u[k] * s**2, dict(t_k=np.arange(n + 1) * period, x_k=x, v_k=v)


def _held_poles(kp_prime, kv_prime, period, delay_steps=0):
    """Eigenvalues of the held-command loop's sample-to-sample map."""
    T, N = period, delay_steps
    A = np.zeros((2 + N, 2 + N))
    A[0, :2] = [1.0, T]
    A[1, :2] = [0.0, 1.0]
    row = np.array([-kp_prime, -kv_prime])  # f' of the current sample
    if N == 0:
        A[0, :2] += 0.5 * T**2 * row
        A[1, :2] += T * row
    else:
        A[0, 2] += 0.5 * T**2  # the oldest buffered command acts now
        A[1, 2] += T
        for i in range(2, 1 + N):
            A[i, i + 1] = 1.0
        A[1 + N, :2] = row
    return np.linalg.eigvals(A)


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


def _stability_boundary(is_stable, lo, hi, *, tol=1e-6):
    """The ratio where ``is_stable`` turns False, by bisection on [lo, hi] (nan if it does not)."""
    if not is_stable(lo) or is_stable(hi):
        return float("nan")
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if is_stable(mid) else (lo, mid)
    return 0.5 * (lo + hi)


def _deviation(x, x_design, step=GOAL):
    return float(np.max(np.abs(np.asarray(x) - x_design)) / abs(step))


def _simulate(loop, duration, **kwargs):
    """Simulates; a diverging run returns what was logged until it stopped, and the error."""
    try:
        return loop.simulate(duration, positions=kwargs.pop("positions", None), **kwargs), None
    except SimulationDiverged as err:
        return err.result, err


# ----------------------------------------------------------------------------------------------
# Shared plot
# ----------------------------------------------------------------------------------------------
def _plot_limit(fig, runs, design, sweep, *, limit_label, variable, title, ylabel="position x [m]",
                stable_up_to=None, normalized=True):
    ax = fig.add_subplot(1, 2, 1)
    if normalized:  # one design curve for every omega
        tau = np.linspace(0.0, 12.0, 600)
        plot_prediction(ax, tau, design(tau), "design (7.22)")
    for i, (r, item) in enumerate(runs.items()):
        t, x, omega = item["t"], item["x"], item["omega"]
        keep = omega * t <= 12.0 if normalized else np.ones(t.shape, dtype=bool)
        shown = np.where(np.abs(x[keep]) < 3.0 * GOAL, x[keep], np.nan)
        label = f"omega = {r:g} x limit = {omega:.3g} rad/s" + (" (diverged)" if item["diverged"] else "")
        plot_simulated(ax, (omega if normalized else 1.0) * t[keep], shown, label, alpha=0.85)
        if not normalized:
            plot_prediction(ax, t, design(omega * t), "design (7.22)" if i == 0 else None)
    ax.set_ylim(-0.6 * GOAL, 2.2 * GOAL)
    finish_axes(ax, ylabel, xlabel="normalized time omega t" if normalized else "time t [s]",
                fontsize=7, loc="upper right", title=title)
    ax = fig.add_subplot(1, 2, 2)
    ratios, deviation = sweep
    plot_prediction(ax, ratios, deviation, f"exact prediction ({variable})", color="gray")
    for r, item in runs.items():
        if item["deviation"] is not None:
            ax.plot(r, item["deviation"], "o", markersize=6, label=f"simulated, {r:g} x limit")
        elif item["diverged"]:  # no deviation to show: marked at the top of the axis
            when = item.get("diverged_at", float("nan"))
            ax.plot(r, 7.0, "x", markersize=8, markeredgewidth=2,
                    label=f"simulated, {r:g} x limit: diverged at t = {when:.3g} s")
    ax.axvline(1.0, color="C3", linewidth=1.0, label=limit_label)
    if stable_up_to is not None and np.isfinite(stable_up_to):
        ax.axvline(stable_up_to, color="C3", linestyle="--", linewidth=1.0,
                   label=f"stable up to {stable_up_to:.2f} x limit (exact poles)")
    ax.axhline(DESIGN_BAND, color="gray", linestyle=":", linewidth=1.0, label="10 % of the step")
    ax.set_yscale("log")
    ax.set_ylim(1e-3, 10.0)
    finish_axes(ax, "max |x - x_design| / step", xlabel="omega / limit", fontsize=7, loc="upper left",
                title="deviation from the design")


# ----------------------------------------------------------------------------------------------
# The loops
# ----------------------------------------------------------------------------------------------
def _zeta(zeta) -> float:
    """The damping-ratio option, checked, or the runs' 1."""
    return zeta_option(zeta, 1.0)


def _sampling_period(period) -> float:
    """The sampling-period option T [s], checked, or 0.02 s."""
    return 0.02 if period is None else check_positive("period", period)


def _sampled_loop(omega: float, zeta: float, period: float):
    """The unit-mass goal servo sampled every ``period`` (its log: :data:`LOGS_PER_PERIOD` a period)."""
    return build_one_dof_loop(name=f"sampled servo T = {period:g} s, omega = {omega:.3g} rad/s",
                              controller="servo", omega=omega, zeta=zeta, desired=GOAL,
                              sampling_period=period, log_period=period / LOGS_PER_PERIOD,
                              plant_params=UNLIMITED)


def _delayed_loop(omega: float, zeta: float):
    """The unit-mass goal servo, its force delayed by :data:`DELAY` in :data:`DELAY_STEPS` samples."""
    return build_one_dof_loop(name=f"servo with a {DELAY:g} s delay, omega = {omega:.3g} rad/s",
                              controller="servo", omega=omega, zeta=zeta, desired=GOAL,
                              delay=DELAY, delay_steps=DELAY_STEPS, plant_params=UNLIMITED)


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


def diagram_sampling(zeta=None, period=None):
    """The Diagram :func:`run_sampling` returns, built without simulating it.

    Args:
        zeta, period: As :func:`run_sampling`.

    Returns:
        The Diagram of the sampled servo at the first ratio of :data:`SAMPLING_RATIOS`.

    Raises:
        ValueError: A non-positive period, a negative zeta.
    """
    zeta, T = _zeta(zeta), _sampling_period(period)
    omega_max, _ = max_admissible_omega(sampling_period=T)
    return _sampled_loop(SAMPLING_RATIOS[0] * omega_max, zeta, T).diagram


def diagram_delay(zeta=None):
    """The Diagram :func:`run_delay` returns, built without simulating it.

    Args:
        zeta: As :func:`run_delay`.

    Returns:
        The Diagram of the delayed servo at the first ratio of :data:`DELAY_RATIOS`.

    Raises:
        ValueError: A negative zeta.
    """
    omega_max, _ = max_admissible_omega(delay=DELAY)
    return _delayed_loop(DELAY_RATIOS[0] * omega_max, _zeta(zeta)).diagram


def diagram_resonance(zeta=None):
    """The Diagram :func:`run_resonance` returns, built without simulating it.

    Args:
        zeta: As :func:`run_resonance`.

    Returns:
        The Diagram of the flexible joint at the last ratio of :data:`RESONANCE_RATIOS`.

    Raises:
        ValueError: A negative zeta.
    """
    _, _, omega_max = _resonance_limit(FlexibleJointParams())
    return _flexible_loop(max(RESONANCE_RATIOS) * omega_max, _zeta(zeta)).diagram


# ----------------------------------------------------------------------------------------------
# limit_sampling
# ----------------------------------------------------------------------------------------------
def run_sampling(duration=None, zeta=None, period=None) -> FigureRun:
    """The sampled servo at omega / (omega_s / 5) in :data:`SAMPLING_RATIOS`, omega_s = 1 / T.

    A run whose plant state passes :data:`SAMPLING_DIVERGENCE_LIMIT` stops with
    :class:`~drake_manip.loops.simulation.SimulationDiverged`; the figure keeps what was logged, notes
    when it stopped (``diverged`` in the notes) and compares the pole identified from the logged
    samples with the exact one.

    Args:
        duration: Simulated time [s] of each run (default 2 s).
        zeta: Designed damping ratio (default 1).
        period: Sampling period T [s] (default 0.02 s).

    Returns:
        The :class:`~drake_manip.figures.FigureRun`; a diverging run keeps what was logged.

    Raises:
        ValueError: A non-positive duration or period, a negative zeta.
    """
    duration = duration_or_default(duration, FIGURE_SAMPLING.default_duration)
    zeta, T = _zeta(zeta), _sampling_period(period)
    omega_max, _ = max_admissible_omega(sampling_period=T)  # omega_s / 5 = 1 / (5 T)
    runs, results, comparisons, loop0 = {}, {}, [], None
    for r in SAMPLING_RATIOS:
        omega = r * omega_max
        kp1, kv1 = unit_mass_gains(omega, zeta)
        loop = _sampled_loop(omega, zeta, T)
        loop0 = loop0 or loop
        result, err = _simulate(loop, duration, positions=[0.0],
                                divergence_limit=SAMPLING_DIVERGENCE_LIMIT * abs(GOAL), **PRECISE)
        s = result["state"]
        design = analyze_second_order(1.0, kv1, kp1).response(s.time, 0.0, 0.0, x_eq=GOAL)
        x_exact, samples = held_command_response(s.time, kp_prime=kp1, kv_prime=kv1, period=T)
        key = f"ratio_{r:g}".replace(".", "_")
        results[key] = result
        item = dict(t=s.time, x=s["x"], omega=omega, diverged=err is not None, deviation=None,
                    diverged_at=None if err is None else err.time)
        unstable = np.max(np.abs(_held_poles(kp1, kv1, T))) >= 1.0
        if not unstable:
            item["deviation"] = _deviation(s["x"], design)
            comparisons.append(Comparison(
                f"deviation from (7.22), omega = {r:g} omega_s/5: simulated vs exact held command",
                _deviation(x_exact, design), item["deviation"], 1e-6, "=", "7.22, 7.4.1"))
        else:
            # The samples x_k of a two-state loop obey x_{k+1} = a1 x_k + a2 x_{k-1} (about x_d):
            # identify (a1, a2) from the logged samples; its roots are the sampled loop's poles.
            e = s["x"][::LOGS_PER_PERIOD] - GOAL
            e = e[np.abs(e) < 1e5][-12:]  # the last samples logged, the transient gone
            lhs = np.column_stack([e[1:-1], e[:-2]])
            a1, a2 = np.linalg.lstsq(lhs, e[2:], rcond=None)[0]
            measured = float(np.max(np.abs(np.roots([1.0, -a1, -a2]))))
            comparisons.append(Comparison(
                f"|dominant pole| of the sampled loop, omega = {r:g} omega_s/5 (> 1: diverges)",
                float(np.max(np.abs(_held_poles(kp1, kv1, T)))), measured, 1e-6, "=", "7.4.1"))
        runs[r] = item
    for r, relation, where in ((1.0, "<", "at"), (2.5, ">", "beyond")):
        if runs[r]["deviation"] is not None:
            comparisons.append(Comparison(
                f"deviation {where} the limit, omega = {r:g} omega_s/5 (design band {DESIGN_BAND:g})",
                DESIGN_BAND, runs[r]["deviation"], 0.0, relation, "7.4.1"))

    ratios = np.linspace(0.05, 6.0, 120)
    t_grid = np.linspace(0.0, duration, 4001)
    sweep = []
    for r in ratios:
        kp1, kv1 = unit_mass_gains(r * omega_max, zeta)
        x, _ = held_command_response(t_grid, kp_prime=kp1, kv_prime=kv1, period=T)
        sweep.append(_deviation(x, analyze_second_order(1.0, kv1, kp1).response(t_grid, 0, 0, x_eq=GOAL)))
    boundary = _stability_boundary(
        lambda r: np.max(np.abs(_held_poles(*unit_mass_gains(r * omega_max, zeta), T))) < 1.0, 0.01, 20.0)

    def plot(fig):
        unit = analyze_second_order(1.0, 2 * zeta, 1.0)
        _plot_limit(fig, runs, lambda tau: unit.response(tau, 0.0, 0.0, x_eq=GOAL),
                    (ratios, np.minimum(sweep, 10.0)),
                    limit_label=f"omega_s/5 = 1/(5T) = {omega_max:.3g} rad/s", variable="held command",
                    title=f"servo sampled every T = {T:g} s, zeta = {zeta:g}", stable_up_to=boundary)

    return FigureRun(diagram=loop0.diagram, results=results, comparisons=comparisons, plot=plot,
                     notes=dict(sampling_period=T, omega_sampling=1 / T, omega_max=omega_max,
                                zeta=zeta, ratios=SAMPLING_RATIOS,
                                stable_up_to_ratio=boundary, stable_up_to_omega_T=boundary * omega_max * T,
                                divergence_limit=SAMPLING_DIVERGENCE_LIMIT * abs(GOAL),
                                diverged={str(r): runs[r].get("diverged_at") for r in runs},
                                **PRECISE))


# ----------------------------------------------------------------------------------------------
# limit_delay
# ----------------------------------------------------------------------------------------------
def run_delay(duration=None, zeta=None) -> FigureRun:
    """A delay of :data:`DELAY` in the actuation, at omega / (omega_delay / 3) in :data:`DELAY_RATIOS`.

    Args:
        duration: Simulated time [s] of each run (default 4 s).
        zeta: Designed damping ratio (default 1).

    Returns:
        The :class:`~drake_manip.figures.FigureRun`; a diverging run keeps what was logged.

    Raises:
        ValueError: A non-positive duration, a negative zeta.
    """
    duration = duration_or_default(duration, FIGURE_DELAY.default_duration)
    zeta = _zeta(zeta)
    omega_max, _ = max_admissible_omega(delay=DELAY)  # omega_delay / 3 = 1 / (3 delay)
    h = DELAY / DELAY_STEPS
    runs, results, comparisons, loop0 = {}, {}, [], None
    for r in DELAY_RATIOS:
        omega = r * omega_max
        kp1, kv1 = unit_mass_gains(omega, zeta)
        loop = _delayed_loop(omega, zeta)
        loop0 = loop0 or loop
        result, err = _simulate(loop, duration, positions=[0.0], **PRECISE)
        s = result["state"]
        design = analyze_second_order(1.0, kv1, kp1).response(s.time, 0.0, 0.0, x_eq=GOAL)
        x_exact, _ = held_command_response(s.time, kp_prime=kp1, kv_prime=kv1, period=h,
                                           delay_steps=DELAY_STEPS)
        results[f"ratio_{r:g}".replace(".", "_")] = result
        item = dict(t=s.time, x=s["x"], omega=omega, diverged=err is not None,
                    deviation=_deviation(s["x"], design))
        scale = max(1.0, float(np.max(np.abs(x_exact))))
        comparisons.append(Comparison(
            f"max |x - exact delayed command| / max(1, |x|), omega = {r:g} omega_delay/3", 0.0,
            float(np.max(np.abs(s["x"] - x_exact))) / scale, 1e-6, "=", "7.4.1"))
        runs[r] = item
    comparisons += [
        Comparison(f"deviation within the limit, omega = 0.5 omega_delay/3 (design band {DESIGN_BAND:g})",
                   DESIGN_BAND, runs[0.5]["deviation"], 0.0, "<", "7.4.1"),
        Comparison(f"deviation beyond the limit, omega = 1.5 omega_delay/3 (design band {DESIGN_BAND:g})",
                   DESIGN_BAND, runs[1.5]["deviation"], 0.0, ">", "7.4.1"),
    ]
    ratios = np.linspace(0.1, 3.0, 59)
    t_grid = np.linspace(0.0, duration, 4001)
    sweep = []
    for r in ratios:
        kp1, kv1 = unit_mass_gains(r * omega_max, zeta)
        x, _ = held_command_response(t_grid, kp_prime=kp1, kv_prime=kv1, period=h, delay_steps=DELAY_STEPS)
        sweep.append(_deviation(x, analyze_second_order(1.0, kv1, kp1).response(t_grid, 0, 0, x_eq=GOAL)))
    boundary = _stability_boundary(
        lambda r: np.max(np.abs(_held_poles(*unit_mass_gains(r * omega_max, zeta), h, DELAY_STEPS))) < 1.0,
        0.01, 10.0)

    def plot(fig):
        unit = analyze_second_order(1.0, 2 * zeta, 1.0)
        _plot_limit(fig, runs, lambda tau: unit.response(tau, 0.0, 0.0, x_eq=GOAL),
                    (ratios, np.minimum(sweep, 10.0)),
                    limit_label=f"omega_delay/3 = {omega_max:.3g} rad/s", variable="delayed command",
                    title=f"actuation delayed by {DELAY:g} s, zeta = {zeta:g}", stable_up_to=boundary)

    return FigureRun(diagram=loop0.diagram, results=results, comparisons=comparisons, plot=plot,
                     notes=dict(delay=DELAY, delay_steps=DELAY_STEPS, omega_delay=1 / DELAY,
                                omega_max=omega_max, zeta=zeta, ratios=DELAY_RATIOS,
                                stable_up_to_ratio=boundary,
                                **PRECISE))


# ----------------------------------------------------------------------------------------------
# limit_resonance
# ----------------------------------------------------------------------------------------------
def run_resonance(duration=None, zeta=None) -> FigureRun:
    """The flexible joint under a rigid-inertia design, omega / (omega_res / 2) in :data:`RESONANCE_RATIOS`.

    Args:
        duration: Simulated time [s] of each run (default 6 s; the ringing is measured on its
            second half).
        zeta: Designed damping ratio (default 1).

    Returns:
        The :class:`~drake_manip.figures.FigureRun`.

    Raises:
        ValueError: A non-positive duration, a negative zeta.
    """
    duration = duration_or_default(duration, FIGURE_RESONANCE.default_duration)
    zeta = _zeta(zeta)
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
        result, err = _simulate(loop, duration, positions=[0.0, 0.0], **PRECISE)
        link = result["link"]
        design = analyze_second_order(1.0, kv1, kp1).response(link.time, 0.0, 0.0, x_eq=GOAL)
        A = flexible_joint_closed_loop(params, inertia * kp1, inertia * kv1)
        y = _free_response(A, [-GOAL, 0.0, 0.0, 0.0], link.time)
        predicted_link = GOAL + y[:, 0] + y[:, 1]
        results[f"ratio_{r:g}".replace(".", "_")] = result
        runs[r] = dict(t=link.time, x=link["theta_L"], omega=omega, diverged=err is not None,
                       deviation=_deviation(link["theta_L"], design))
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
        sweep.append(_deviation(GOAL + y[:, 0] + y[:, 1], design))

    def plot(fig):
        unit = analyze_second_order(1.0, 2 * zeta, 1.0)
        _plot_limit(fig, runs, lambda tau: unit.response(tau, 0.0, 0.0, x_eq=GOAL),
                    (ratios, np.minimum(sweep, 10.0)),
                    limit_label=f"omega_res/2 = {omega_max:.3g} rad/s", variable="linear flexible model",
                    title=f"flexible joint, design on I_m + I_L = {inertia:g} kg m^2",
                    ylabel="link angle theta_L [rad]", normalized=False)

    return FigureRun(diagram=loops[near].diagram, results=results, comparisons=comparisons, plot=plot,
                     notes=dict(resonant_frequency=omega_res, free_resonant_frequency=omega_free,
                                omega_max=omega_max, zeta=zeta,
                                inertia=inertia, ratios=RESONANCE_RATIOS,
                                least_damped_mode={str(r): ringing[r] for r in ringing}, **PRECISE))


FIGURE_SAMPLING = register(Figure(
    name="limit_sampling", number="7.4.1", title="Gain limit: a sampled servo, omega against omega_s / 5",
    section="7.4.1", equations=("7.22",), run=run_sampling, options=("zeta", "period"),
    default_duration=2.0, diagram=diagram_sampling,
    blocks=("goal x_d", "servo", "model-based portion", "plant")))

FIGURE_DELAY = register(Figure(
    name="limit_delay", number="7.4.1", title="Gain limit: a time delay, omega against omega_delay / 3",
    section="7.4.1", equations=("7.22",), run=run_delay, options=("zeta",), default_duration=4.0,
    diagram=diagram_delay,
    blocks=("goal x_d", "servo", "model-based portion", "time delay", "plant")))

FIGURE_RESONANCE = register(Figure(
    name="limit_resonance", number="7.4.1",
    title="Gain limit: a flexible joint, omega against omega_res / 2",
    section="7.4.1", equations=("7.22",), run=run_resonance, options=("zeta",), default_duration=6.0,
    diagram=diagram_resonance,
    blocks=("goal x_d", "servo", "model-based portion", "plant", "motor encoder", "link angle")))
