# Fig 7.15: gear reduction, and PD gains designed with and without the reflected motor inertia (7.46-7.52).
"""Gear reduction (section 7.5, Fig 7.15).

A motor drives a carriage through a ball screw of lead 5 mm, a reduction
eta = 2 pi / lead [rad/m] (7.46, 7.47): the carriage (I_L = 1 kg, the
``prismatic_1dof`` model) feels the effective inertia I_L + eta^2 I_m and
the effective damping b_L + eta^2 b_m (7.50); the plant's actuator carries
the rotor inertia and gear ratio, so eta^2 I_m is in M(q), and the
:class:`~drake_manip.robots.actuation.GearReduction` block turns the motor torque
into the link force.  A PD acts on the carriage position; its force command
goes to the motor as tau_m = tau_L / eta.

Three runs from rest to a 1 cm step:

- gains designed with the effective inertia, k_p = (I_L + eta^2 I_m) omega^2,
  k_v = (I_L + eta^2 I_m) 2 zeta omega (7.51, 7.52): the designed response;
- the same unit-mass gains scaled by the link inertia alone: the closed loop
  runs at omega sqrt(I_L / I_eff) with damping ratio zeta sqrt(I_L / I_eff),
  as (7.23, 7.24) predict with the effective inertia;
- the 7.51 design with motor damping b_m: the response of (7.50) with the
  effective damping b_L + eta^2 b_m.

Two options change every run the way the chapter predicts:

- ``mass_scale`` s: the design's inertias are s times the true ones (I^_L = s I_L,
  I^_m = s I_m), so every gain is s times its design; the true loop
  I_eff x'' + (k_v + b_eff) x' + k_p x = k_p x_d (7.50) then runs at omega sqrt(s) with
  damping ratio zeta sqrt(s) for the 7.51 gains (7.23, 7.24);
- ``period`` T: the PD is sampled every T and its force held between samples (a
  zero-order hold from t = 0): over each period I_eff x'' + b_eff x' = tau_k, whose exact
  solution (the matrix exponential of [x, x', tau]) is the prediction of every run.
"""

from __future__ import annotations

import math

import numpy as np
from pydrake.systems.primitives import ConstantVectorSource, Gain, ZeroOrderHold
from scipy.linalg import expm

from .._checks import check_period, check_positive

from ..robots.actuation import GearReduction, reflected_inertias
from ..design import analyze_second_order, effective_inertia, geared_gains, physical_gains, unit_mass_gains
from ..analysis.measurements import crossing_times, damped_frequency, damping_ratio_from_extrema, extrema
from ..robots.models import make_plant
from ..control.pd import PDController
from ..output.plotting import finish_axes, plot_prediction, plot_simulated
from ..loops.simulation import LoopBuilder
from . import Comparison, Figure, FigureRun, register
from ._options import PRECISE, design_options, duration_or_default

__all__ = ["FIGURE", "GEAR_RATIO", "build", "diagram", "held_motion", "run"]

LINK_INERTIA = 1.0  # I_L: the carriage's mass [kg]
ROTOR_INERTIA = 2e-6  # I_m [kg m^2]
GEAR_RATIO = 2 * math.pi / 0.005  # eta [rad/m]: a 5 mm lead
MOTOR_DAMPING = 2e-6  # b_m [N m s/rad]
STEP = 0.01  # [m]


def build(kp: float, kv: float, *, motor_damping: float = 0.0, name: str = "Fig 7.15 gear reduction",
          period: float | None = None):
    """The geared 1-DOF loop: goal -> PD (link side) [-> hold] -> 1/eta -> gear reduction -> carriage.

    Args:
        kp: The PD's stiffness k_p [N/m].
        kv: Its damping k_v [N s/m].
        motor_damping: The motor's viscous damping b_m [N m s/rad].
        name: The Diagram's name.
        period: The PD's sampling period T [s]: its force is held between samples
            (None: continuous).

    Returns:
        The :class:`~drake_manip.loops.simulation.ControlLoop`; ``info`` holds the
        effective inertia and damping (7.50) and the gains.
    """
    plant, loaded = make_plant("prismatic_1dof", mass=LINK_INERTIA, rotor_inertia=ROTOR_INERTIA,
                               gear_ratio=GEAR_RATIO)
    loop = LoopBuilder(name)
    loop.add("carriage (I_L, eta^2 I_m in M)", plant)
    goal = loop.add("goal x_d", ConstantVectorSource([STEP, 0.0]))
    pd = loop.add("PD tau_L = -k_p e - k_v e'", PDController(kp, kv, num_dofs=1))
    command = loop.add("motor command tau_m = tau_L / eta", Gain(1.0 / GEAR_RATIO, 1))
    gear = loop.add("gear reduction tau_L = eta tau_m", GearReduction(plant, motor_damping=motor_damping))
    loop.connect(plant.get_state_output_port(), pd.get_input_port_estimated_state())
    loop.connect(goal.get_output_port(), pd.get_input_port_desired_state())
    force = pd.get_output_port_generalized_force()
    if period is not None:
        hold = loop.add("PD sample and hold", ZeroOrderHold(period, 1))
        loop.connect(force, hold.get_input_port())
        force = hold.get_output_port()
    loop.connect(force, command.get_input_port())
    loop.connect(command.get_output_port(), gear.get_input_port_motor_torque())
    loop.connect(plant.get_state_output_port(), gear.get_input_port_estimated_state())
    loop.connect(gear.get_output_port_actuation(), plant.get_actuation_input_port())
    loop.log("state", plant.get_state_output_port(), ("x", "xdot"), publish_period=1e-3)
    loop.log("motor_torque", command.get_output_port(), ("tau_m",), publish_period=1e-3)
    i_eff = LINK_INERTIA + float(reflected_inertias(plant)[0])
    b_eff = loaded.params.damping + float(gear.reflected_damping[0])
    return loop.build(plant, kp=kp, kv=kv, effective_inertia=i_eff, effective_damping=b_eff,
                      period=period)


_design = design_options(8.0, 0.5)  # omega [rad/s], zeta


def _options(period, mass_scale):
    """Fig 7.15's ``period`` (None: continuous) and ``mass_scale`` (default 1), checked."""
    period = None if period is None else check_period("period", period, owner="fig7_15")
    return period, 1.0 if mass_scale is None else check_positive("mass_scale", mass_scale,
                                                                  owner="fig7_15")


def _geared_gains(omega: float, zeta: float, scale: float = 1.0):
    """(k_p, k_v) from the design's effective inertia s (I_L + eta^2 I_m) (7.51, 7.52)."""
    return geared_gains(scale * LINK_INERTIA, scale * ROTOR_INERTIA, GEAR_RATIO, omega, zeta)


def _effective_design(omega: float, zeta: float, scale: float = 1.0, period=None):
    """The loop with gains from the effective inertia (7.51, 7.52)."""
    return build(*_geared_gains(omega, zeta, scale), name="Fig 7.15 gains from I_L + eta^2 I_m",
                 period=period)


def diagram(omega=None, zeta=None, period=None, mass_scale=None):
    """The Diagram of the loop with gains from I_L + eta^2 I_m (7.51, 7.52), not simulated.

    ``omega``, ``zeta``, ``period``, ``mass_scale`` as in :func:`run`.
    """
    period, scale = _options(period, mass_scale)
    return _effective_design(*_design(omega, zeta), scale, period).diagram


def held_motion(t, *, kp: float, kv: float, inertia: float, damping: float, period: float,
                goal: float = STEP) -> np.ndarray:
    """Exact x(t) of I x'' + b x' = tau_k from rest at 0, tau_k = -k_p (x_k - x_d) - k_v x'_k held.

    Over each period [kT, (k+1)T) the force is constant, so [x, x', tau] follows the matrix
    exponential of the augmented system; between samples it is evaluated the same way.

    Args:
        t: Times [s] (from 0).
        kp: The PD's stiffness [N/m].
        kv: Its damping [N s/m].
        inertia: The effective inertia I_eff (7.50) [kg].
        damping: The effective damping b_eff (7.50) [N s/m].
        period: The sampling period T [s].
        goal: The goal x_d [m].
    """
    t = np.asarray(t, dtype=float)
    a = np.array([[0.0, 1.0, 0.0], [0.0, -damping / inertia, 1.0 / inertia], [0.0, 0.0, 0.0]])
    k = np.floor(t / period + 1e-9).astype(int)
    phi = expm(a * period)
    samples, x, v = [], 0.0, 0.0
    for _ in range(int(k.max()) + 1):
        state = np.array([x, v, -kp * (x - goal) - kv * v])
        samples.append(state)
        x, v, _ = phi @ state
    offsets, where = np.unique(np.round(t - k * period, 12), return_inverse=True)
    first_rows = expm(a[None] * offsets[:, None, None])[:, 0, :]  # one exponential per offset
    return np.einsum("ij,ij->i", first_rows[where.ravel()], np.asarray(samples)[k])


def _measured_omega_zeta(t, x, xdot, rest):
    zeros = crossing_times(t, x, rest)
    _, peaks = extrema(t, x, xdot)
    if zeros.size < 2 or peaks.size < 2:
        return float("nan"), float("nan")
    wd = damped_frequency(zeros[:4])
    z = damping_ratio_from_extrema(peaks[:3], rest)
    return wd / math.sqrt(1.0 - z * z), z


def _peak_overshoot(state) -> float:
    """The first peak's excursion past the goal, as a fraction of the step (cubic-interpolated)."""
    _, peaks = extrema(state.time, state["x"], state["xdot"])
    return float((peaks[0] - STEP) / STEP) if peaks.size else float("nan")


def _designed_overshoot(zeta: float) -> float:
    """exp(-pi zeta / sqrt(1 - zeta^2)), the step overshoot of (7.22) from rest."""
    return math.exp(-math.pi * zeta / math.sqrt(1.0 - zeta * zeta)) if zeta < 1.0 else 0.0


def run(duration=None, omega=None, zeta=None, period=None, mass_scale=None) -> FigureRun:
    """Runs the three designs of Fig 7.15 and compares them with (7.50-7.52).

    Args:
        duration: Simulated time [s] (default 5).
        omega: Designed closed-loop frequency [rad/s] (default 8).
        zeta: Designed damping ratio (default 0.5).
        period: The PD's sampling period T [s] (default: continuous).
        mass_scale: The design's inertias over the true ones, s (default 1).

    Raises:
        ValueError: A non-positive duration, omega or mass_scale, a negative zeta, a period
            below the shortest accepted one.
    """
    duration = duration_or_default(duration, FIGURE.default_duration)
    omega, zeta = _design(omega, zeta)
    period, scale = _options(period, mass_scale)
    i_eff = effective_inertia(LINK_INERTIA, ROTOR_INERTIA, GEAR_RATIO)  # (7.50)
    designs = {
        "effective": _effective_design(omega, zeta, scale, period),  # (7.51, 7.52)
        "link_only": build(*physical_gains(scale * LINK_INERTIA, omega, zeta),  # (7.25, 7.26), I_L
                           name="Fig 7.15 gains from I_L alone", period=period),
        "motor_damping": build(*_geared_gains(omega, zeta, scale), motor_damping=MOTOR_DAMPING,
                               name="Fig 7.15 gains from I_eff, motor damping", period=period),
    }
    results, predicted = {}, {}
    for key, loop in designs.items():
        results[key] = loop.simulate(duration, positions=[0.0], velocities=[0.0], **PRECISE)
        s = results[key]["state"]
        # (7.50) with the PD: I_eff x'' + (k_v + b_eff) x' + k_p x = k_p x_d.
        closed = analyze_second_order(loop.info["effective_inertia"],
                                      loop.info["kv"] + loop.info["effective_damping"],
                                      loop.info["kp"])
        if period is None:
            predicted[key] = (closed, closed.response(s.time, 0.0, 0.0, x_eq=STEP))
        else:  # the force held over each period
            predicted[key] = (closed, held_motion(
                s.time, kp=loop.info["kp"], kv=loop.info["kv"], inertia=loop.info["effective_inertia"],
                damping=loop.info["effective_damping"], period=period))
    # The design's unit-mass loop (7.27, 7.28) on the true inertia: omega sqrt(s), zeta sqrt(s).
    omega_true, zeta_true = omega * math.sqrt(scale), zeta * math.sqrt(scale)
    kp_unit, kv_unit = unit_mass_gains(omega_true, zeta_true)
    designed = analyze_second_order(1.0, kv_unit, kp_unit)
    s_eff, s_link, s_damp = (results[k]["state"] for k in designs)
    x_designed = (designed.response(s_eff.time, 0.0, 0.0, x_eq=STEP) if period is None
                  else predicted["effective"][1])
    plant = designs["effective"].plant
    M = float(plant.CalcMassMatrix(plant.CreateDefaultContext())[0, 0])
    w_link, z_link = _measured_omega_zeta(s_link.time, s_link["x"], s_link["xdot"], STEP)
    closed_link = predicted["link_only"][0]

    def pct(value):
        return 100.0 * value

    comparisons = [
        Comparison("effective inertia M = I_L + eta^2 I_m [kg]", i_eff, M, 1e-9, "=", "7.50"),
        Comparison("gains from I_eff: max |x - " + ("designed response" if period is None
                   else "exact motion under the held force") + "| [m]", 0.0,
                   float(np.max(np.abs(s_eff["x"] - x_designed))), 1e-8, "=", "7.51, 7.52"),
    ]
    if zeta_true < 1.0 and period is None:
        comparisons.append(Comparison("gains from I_eff: overshoot [%]",
                                      pct(_designed_overshoot(zeta_true)),
                                      pct(_peak_overshoot(s_eff)), 1e-4, "=", "7.51, 7.52"))
    comparisons.append(Comparison("gains from I_L alone: max |x - (7.50) with I_eff| [m]", 0.0,
                                  float(np.max(np.abs(s_link["x"] - predicted["link_only"][1]))),
                                  1e-8, "=", "7.50"))
    if closed_link.zeta < 1.0 and period is None:  # omega, zeta of the continuous loop
        comparisons += [
            Comparison(f"gains from I_L alone: omega [rad/s] (designed {omega:g})",
                       closed_link.omega_n, w_link, 1e-4, "=", "7.23, 7.50"),
            Comparison(f"gains from I_L alone: zeta (designed {zeta:g})", closed_link.zeta, z_link,
                       1e-4, "=", "7.24, 7.50"),
            Comparison("gains from I_L alone: overshoot [%]",
                       pct(_designed_overshoot(closed_link.zeta)), pct(_peak_overshoot(s_link)),
                       1e-4, "=", "7.24, 7.50"),
        ]
    comparisons.append(Comparison("motor damping: max |x - (7.50) with b_L + eta^2 b_m| [m]", 0.0,
                                  float(np.max(np.abs(s_damp["x"] - predicted["motor_damping"][1]))),
                                  1e-8, "=", "7.50"))

    held = "" if period is None else f", force held every T = {period:g} s"

    def plot(fig):
        ax = fig.add_subplot(1, 1, 1)
        mm = 1e3
        plot_simulated(ax, s_eff.time, mm * s_eff["x"], "gains from I_L + eta^2 I_m (7.51, 7.52)")
        plot_simulated(ax, s_link.time, mm * s_link["x"], "gains from I_L alone")
        plot_simulated(ax, s_damp.time, mm * s_damp["x"], "I_eff gains, motor damping b_m",
                       alpha=0.8)
        plot_prediction(ax, s_eff.time, mm * x_designed,
                        f"design omega = {omega:g}, zeta = {zeta:g}" if scale == 1.0 and period is None
                        else f"(7.50) with the I_eff gains{held}")
        plot_prediction(ax, s_link.time, mm * predicted["link_only"][1],
                        f"(7.50): I_eff with the I_L gains{held}", color="gray")
        plot_prediction(ax, s_damp.time, mm * predicted["motor_damping"][1],
                        f"(7.50): effective damping b_L + eta^2 b_m{held}", color="C2")
        ax.axhline(mm * STEP, color="gray", linewidth=0.6)
        finish_axes(ax, "carriage position x [mm]", fontsize=7, loc="lower right",
                    title=f"I_L = {LINK_INERTIA:g} kg, eta^2 I_m = {i_eff - LINK_INERTIA:.3g} kg "
                          f"(eta = {GEAR_RATIO:.4g} rad/m)"
                          + ("" if scale == 1.0 else f"; designed with {scale:g} x both inertias"))

    return FigureRun(
        diagram=designs["effective"].diagram, results=results, comparisons=comparisons, plot=plot,
        notes=dict(link_inertia=LINK_INERTIA, rotor_inertia=ROTOR_INERTIA, gear_ratio=GEAR_RATIO,
                   motor_damping=MOTOR_DAMPING, effective_inertia=i_eff, omega=omega, zeta=zeta,
                   mass_scale=scale, sampling_period=period,
                   gains={k: dict(kp=v.info["kp"], kv=v.info["kv"]) for k, v in designs.items()},
                   **PRECISE))


FIGURE = register(Figure(
    name="fig7_15", number="7.15", title="Gear reduction: gains with the reflected motor inertia",
    section="7.5", equations=("7.46", "7.47", "7.48", "7.49", "7.50", "7.51", "7.52"),
    run=run, options=("omega", "zeta", "period", "mass_scale"), default_duration=5.0,
    min_duration=5.0, diagram=diagram, ranges=(("period", 1e-4, 0.05), ("mass_scale", 0.5, 2.0)),
    blocks=("goal x_d", "PD tau_L = -k_p e - k_v e'", "motor command tau_m = tau_L / eta",
            "gear reduction tau_L = eta tau_m", "carriage (I_L, eta^2 I_m in M)")))
