# The metrics of one run, computed from its logs, named as the chapter names them.
"""Metrics of one simulated run, from its logs.

With e(t) = q(t) - q_d(t) the position error (the ``state`` log's positions
minus the ``desired`` log's, or the ``task_error`` log's e of an operational
space loop) and u(t) the commanded force or torque (the
``force`` or ``tau`` log):

- ``diverged``, ``diverged_time``: the run stopped on divergence, and when [s];
- ``stable``: max |e| over the last fifth of the run below max |e| over its
  first fifth, or, for a run that settles at an offset, e varying over the
  last fifth by at most 2 % of max |e| (a diverged run is not stable);
- ``overshoot``, ``rise_time`` (10 % to 90 %), ``settling_time`` (within 2 % of
  the step for good), on the coordinate of the largest initial error, as a
  step from e(0) to 0 (NaN when e(0) = 0, a tracking run);
- ``steady_state_error``: |e| at the end of the run (and the signed
  ``steady_state_error_<q>`` per coordinate when there are several);
- ``peak_error``: max |e|; ``rms_tracking_error``: the root mean square of |e|;
- ``peak_torque``: max |u_i|; ``saturated_fraction``: the share of the logged
  samples at which some |u_i| reached its effort limit;
- ``measured_omega``, ``measured_zeta``: the natural frequency and damping
  ratio of the second-order recursion e_{k+2} = a_1 e_{k+1} + a_2 e_k + c fitted
  to the logged error samples (its poles z give s = ln z / h), for a fixed goal.

|.| is the Euclidean norm over the coordinates.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["METRICS", "run_metrics"]

METRICS = ("diverged", "diverged_time", "stable", "overshoot", "rise_time", "settling_time",
           "steady_state_error", "peak_error", "rms_tracking_error", "peak_torque",
           "saturated_fraction", "measured_omega", "measured_zeta")
"""The metrics every run has (NaN where a run has no value)."""

NAN = float("nan")


def _fifths_stable(t, e, err):
    span = t[-1] - t[0]
    if span <= 0:
        return False
    first = err[t <= t[0] + span / 5]
    tail = t >= t[-1] - span / 5
    last = err[tail]
    if not (first.size and last.size):
        return False
    if np.max(last) < np.max(first):
        return True
    # Settled at a constant error (a run that starts on its goal and drifts to an offset).
    spread = np.max(np.ptp(e[tail], axis=0))
    return bool(spread <= 0.02 * np.max(err))


def _step_metrics(t, q, q_goal, q0):
    step = q_goal - q0
    if abs(step) < 1e-12:
        return NAN, NAN, NAN
    progress = (q - q0) / step  # 0 at the start, 1 at the goal
    overshoot = max(0.0, float(np.max(progress) - 1.0))
    above10 = np.flatnonzero(progress >= 0.1)
    above90 = np.flatnonzero(progress >= 0.9)
    rise = float(t[above90[0]] - t[above10[0]]) if above90.size and above10.size else NAN
    outside = np.flatnonzero(np.abs(progress - 1.0) > 0.02)
    if outside.size == 0:
        settle = float(t[0])
    elif outside[-1] == t.size - 1:
        settle = NAN
    else:
        settle = float(t[outside[-1] + 1] - t[0])
    return overshoot, rise, settle


def _fit_second_order(t, e):
    """(omega, zeta) of the recursion e_{k+2} = a1 e_{k+1} + a2 e_k + c fitted to the samples."""
    if t.size < 8:
        return NAN, NAN
    h = float(np.median(np.diff(t)))
    scale = np.max(np.abs(e))
    keep = np.abs(e) > 1e-6 * scale
    last = np.flatnonzero(keep)
    if scale == 0 or last.size < 8:
        return NAN, NAN
    e = e[: last[-1] + 1]
    lhs = np.column_stack([e[1:-1], e[:-2], np.ones(e.size - 2)])  # c: a steady-state offset
    (a1, a2, _), *_ = np.linalg.lstsq(lhs, e[2:], rcond=None)
    z = np.roots([1.0, -a1, -a2]).astype(complex)
    if np.any(np.abs(z) == 0):
        return NAN, NAN
    s = np.log(z) / h
    slow = s[np.argmax(s.real)]  # the dominant pole
    if abs(s[0] - np.conj(s[1])) < 1e-9 * max(abs(s[0]), 1.0) and abs(s[0].imag) > 0:
        omega = abs(s[0])
        return float(omega), float(-s[0].real / omega)
    # Two real poles: omega^2 = s1 s2, 2 zeta omega = -(s1 + s2).
    prod, total = float(np.real(s[0] * s[1])), float(np.real(s[0] + s[1]))
    if prod <= 0 or not np.isfinite(slow.real):
        return NAN, NAN
    omega = math.sqrt(prod)
    return omega, -total / (2 * omega)


def run_metrics(loop, result, *, diverged_time=None) -> dict:
    """The :data:`METRICS` of one run.

    Args:
        loop: The :class:`~drake_manip.loops.ControlLoop` that ran.
        result: Its :class:`~drake_manip.loops.SimulationResult` (what was
            logged until it stopped, for a diverged run).
        diverged_time: When the run stopped on divergence [s] (None: it did not).
    """
    out = {m: NAN for m in METRICS}
    out["diverged"] = diverged_time is not None
    out["diverged_time"] = NAN if diverged_time is None else float(diverged_time)
    out["stable"] = False
    state = result["state"]
    if "task_error" in result:  # an operational-space loop: its task error e and e'
        e_log = result["task_error"]
        n = e_log.values.shape[1] // 2
        t, e, labels = e_log.time, e_log.values[:, :n], e_log.labels[:n]
        goal_fixed = True
    else:
        desired = result["desired"]
        n = desired.values.shape[1] // 2
        t = state.time
        q_d = desired.values[: t.size, :n]
        e = state.values[: q_d.shape[0], :n] - q_d
        t = t[: q_d.shape[0]]
        labels = state.labels[:n]
        goal_fixed = bool(np.allclose(q_d, q_d[-1], rtol=0, atol=1e-12)) if t.size else True
    if t.size < 2:
        return out
    err = np.linalg.norm(e, axis=1)
    out["stable"] = (diverged_time is None) and _fifths_stable(t, e, err)
    out["peak_error"] = float(np.max(err))
    out["rms_tracking_error"] = float(np.sqrt(np.mean(err**2)))
    out["steady_state_error"] = float(err[-1])
    if n > 1:
        for j, label in enumerate(labels):
            out[f"steady_state_error_{label}"] = float(e[-1, j])
    j = int(np.argmax(np.abs(e[0])))
    out["overshoot"], out["rise_time"], out["settling_time"] = _step_metrics(
        t - t[0], -e[:, j], 0.0, -e[0, j])
    if goal_fixed and diverged_time is None:
        out["measured_omega"], out["measured_zeta"] = _fit_second_order(t, e[:, j])
    torque = next((result[name] for name in ("force", "tau") if name in result), None)
    if torque is not None and torque.time.size:
        u = np.abs(torque.values)
        out["peak_torque"] = float(np.max(u))
        limits = np.array([loop.plant.get_joint_actuator(a).effort_limit()
                           for a in loop.plant.GetJointActuatorIndices()])
        if limits.size == u.shape[1]:
            out["saturated_fraction"] = float(np.mean(np.any(u >= limits * (1 - 1e-12), axis=1)))
    return out
