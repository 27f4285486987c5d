# The measured closed-loop poles as (omega_n, zeta) per mode, beside the design the controller was built with.
"""Closed-loop poles against the design.

Every controller of the chapter is designed by a closed-loop frequency omega
and damping ratio zeta per axis: k'_p = omega^2, k'_v = 2 zeta omega (7.27,
7.28) for a unit-mass servo, whose error then obeys e'' + k'_v e' + k'_p e = 0
(7.36, 7.68, 7.86) with the poles -zeta omega +- j omega sqrt(1 - zeta^2); with
an integral gain k'_i the roots of s^3 + k'_v s^2 + k'_p s + k'_i (7.43).  A PD
controller in physical units on an inertia m has omega = sqrt(k_p / m),
zeta = k_v / (2 sqrt(k_p m)) (7.25, 7.26), m the diagonal of the plant's mass
matrix at the operating point.

:func:`design_check` linearizes the loop, writes every measured pole as its
natural frequency and damping ratio (a discrete pole z as s = ln(z) / T), and
sets the nearest design pole beside each.
"""

from __future__ import annotations

import cmath
import math
from dataclasses import dataclass, field

import control
import numpy as np
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.framework import Diagram
from pydrake.systems.primitives import MatrixGain

from .._checks import ArgumentTypeError, check_nonnegative
from ..loops import ControlLoop
from .linearization import _diagram_of, closed_loop, find_plant, operating_context

__all__ = ["Design", "DesignCheck", "Mode", "design_check", "design_of", "mode_of"]


@dataclass(frozen=True)
class Mode:
    """A pole as natural frequency and damping ratio.

    Args:
        pole: The continuous-time pole s [1/s].
        omega_n: |s| [rad/s].
        zeta: -Re(s) / |s| (1 for a pole at the origin).
    """

    pole: complex
    omega_n: float
    zeta: float


def mode_of(pole, dt=0.0) -> Mode:
    """The :class:`Mode` of a pole (a discrete pole z of period dt as s = ln(z) / dt).

    Args:
        pole: The pole, a finite complex number (s, or z when ``dt`` > 0).
        dt: 0 for a continuous pole, else the sampling period [s] of a discrete one.

    Raises:
        ValueError: ``pole`` is not finite or ``dt`` is negative or not finite
            (ArgumentTypeError, also a TypeError, for a ``pole`` that is not a number).
    """
    if pole is None or isinstance(pole, (bool, str, bytes)):
        raise ArgumentTypeError(f"pole must be a complex number, got {pole!r}")
    try:
        p = complex(pole)
    except (TypeError, ValueError):
        raise ArgumentTypeError(f"pole must be a complex number, got {pole!r}") from None
    if not cmath.isfinite(p):
        raise ValueError(f"pole must be finite, got {pole!r}")
    dt = check_nonnegative("dt", dt, unit="s", owner="mode_of")
    if dt:
        p = complex(np.log(p)) / dt if p != 0 else complex(-math.inf, 0.0)
    w = abs(p)
    return Mode(p, w, -p.real / w if w > 0 and math.isfinite(w) else 1.0)


@dataclass(frozen=True)
class Design:
    """The gains a controller was designed with, per axis.

    Args:
        omega, zeta: Designed closed-loop frequency [rad/s] and damping ratio per axis.
        ki: Unit-mass integral gain k'_i per axis (0 for PD).
        source: The subsystem the design was read from.
    """

    omega: tuple
    zeta: tuple
    ki: tuple
    source: str = ""

    @property
    def poles(self) -> np.ndarray:
        """The design's closed-loop poles (two per axis, three with k'_i)."""
        out = []
        for w, z, ki in zip(self.omega, self.zeta, self.ki):
            out += list(np.roots([1.0, 2 * z * w, w * w, ki] if ki else [1.0, 2 * z * w, w * w]))
        return np.sort_complex(np.array(out, dtype=complex))

    def as_dict(self) -> dict:
        """``{omega, zeta}`` (scalars when every axis has the same) and ``ki`` when nonzero."""
        def one(v):
            return float(v[0]) if len(set(v)) == 1 else [float(x) for x in v]
        out = dict(omega=one(self.omega), zeta=one(self.zeta))
        if any(self.ki):
            out["ki"] = one(self.ki)
        return out


def _from_unit_mass(kp, kv, ki, source):
    kp, kv = np.atleast_1d(np.asarray(kp, float)), np.atleast_1d(np.asarray(kv, float))
    ki = np.zeros_like(kp) if ki is None else np.broadcast_to(np.asarray(ki, float), kp.shape)
    omega = np.sqrt(kp)
    return Design(tuple(float(w) for w in omega), tuple(float(v / (2 * w)) for v, w in zip(kv, omega)),
                  tuple(float(k) for k in ki), source)


#: Names of the ``MatrixGain`` laws of :func:`~drake_manip.loops.one_dof.build_one_dof_loop`
#: (``primitives=True``) and whether their gains are physical (PD) or unit-mass (servo).
_GAIN_BLOCKS = {"PD controller": True, "servo": False}


def _matrix_gain_law(system):
    """(physical, k_p, k_v) of a 1-DOF law ``MatrixGain`` [-k_p, -k_v, k_p, k_v(, 1 or 0)], else None.

    The row reads [x; x'; x_d; x'_d(; x''_d)] (7.20, 7.35); a gain of another name or shape is not
    a law of the chapter and gives None.
    """
    physical = _GAIN_BLOCKS.get(system.get_name())
    if physical is None or not isinstance(system, MatrixGain):
        return None
    D = system.D()
    if D.shape[0] != 1 or D.shape[1] not in (4, 5):
        return None
    kp, kv = -float(D[0, 0]), -float(D[0, 1])
    if D[0, 2] != kp or D[0, 3] != kv:
        return None
    return physical, kp, kv


def _controllers(diagram):
    """Subsystems that carry gains (or are a 1-DOF law's ``MatrixGain``), depth first; a Diagram
    with gains hides its parts."""
    for system in diagram.GetSystems():
        if isinstance(system, MultibodyPlant):
            continue
        if hasattr(type(system), "gains") or _matrix_gain_law(system) is not None:
            yield system
        elif isinstance(system, Diagram):
            yield from _controllers(system)


def _physical_design(loop, at, kp, kv, name):
    """The unit-mass design of physical PD gains on the diagonal m of the plant's mass matrix (7.25, 7.26)."""
    plant = find_plant(loop)
    context = operating_context(loop, at)
    m = np.diag(plant.CalcMassMatrix(plant.GetMyContextFromRoot(context)))
    kp, kv = (np.atleast_1d(np.asarray(g, float)) for g in (kp, kv))
    return _from_unit_mass(kp / m, kv / m, None, name)


def design_of(loop, at=None) -> Design | None:
    """The design (omega, zeta per axis) of the loop's controller, read from its gains.

    A unit-mass servo (any controller whose ``gains`` are k'_p, k'_v[, k'_i])
    gives omega = sqrt(k'_p), zeta = k'_v / (2 omega); a PD controller in
    physical units (``PDController``) is read against the diagonal of the
    plant's mass matrix at the operating point ``at``.  The 1-DOF loop built
    from Drake's blocks (``build_one_dof_loop(primitives=True)``) is read from
    its ``MatrixGain`` law: ``PD controller`` [-k_p, -k_v, k_p, k_v] (physical)
    or ``servo`` [-k'_p, -k'_v, k'_p, k'_v, 1] (unit-mass).

    Args:
        loop: A :class:`~drake_manip.loops.ControlLoop` or Diagram.
        at: The operating point (see :func:`~drake_manip.analysis.linearization.operating_context`).

    Returns:
        The :class:`Design`, or None when no subsystem carries gains.
    """
    diagram = _diagram_of(loop)
    for system in _controllers(diagram):
        name = system.get_name()
        law = _matrix_gain_law(system)
        if law is not None:
            physical, kp, kv = law
            if physical:
                return _physical_design(loop, at, kp, kv, name)
            return _from_unit_mass(kp, kv, None, name)
        gains = system.gains
        if type(system).__name__.startswith("PDController"):
            return _physical_design(loop, at, gains[0], gains[1], name)
        if len(gains) >= 2:
            return _from_unit_mass(gains[0], gains[1], gains[2] if len(gains) > 2 else None, name)
    return None


@dataclass
class DesignCheck:
    """The measured closed-loop modes beside the design.

    Args:
        poles: The measured closed-loop poles in continuous time (a discrete
            pole z as ln(z) / T; z = 0, a held sample, has no mode and is left out).
        modes: Their :class:`Mode`, one per pole with Im >= 0.
        design: The :class:`Design` (None if unknown).
        matched: For each design pole, the nearest measured pole.
        dt: The model's period (0: continuous).
        model_poles: The model's own poles (z-plane for a discrete model).
    """

    poles: np.ndarray
    modes: list
    design: Design | None
    matched: list = field(default_factory=list)
    dt: float = 0.0
    model_poles: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=complex))

    @property
    def max_error(self) -> float:
        """max |measured - design| over the design's poles (nan without a design)."""
        if self.design is None:
            return math.nan
        return max((abs(p - d) for d, p in self.matched), default=0.0)

    def rows(self) -> list[dict]:
        """One row per measured mode: omega_n, zeta and the nearest design mode's."""
        rows = []
        design = self.design.poles if self.design is not None else np.zeros(0)
        for m in self.modes:
            row = dict(pole=m.pole, omega_n=m.omega_n, zeta=m.zeta)
            if design.size and math.isfinite(m.omega_n):
                d = design[int(np.argmin(np.abs(design - m.pole)))]
                dm = mode_of(d)
                row.update(design_omega=dm.omega_n, design_zeta=dm.zeta)
            rows.append(row)
        return rows


def design_check(loop, at=None, *, design: Design | None = None, pade: int | None = None) -> DesignCheck:
    """The measured closed-loop poles as (omega_n, zeta) per mode, beside the design.

    Args:
        loop: A :class:`~drake_manip.loops.ControlLoop`, a Diagram, or a
            ``control`` StateSpace already linearized (then ``design`` is needed
            to compare).
        at: The operating point.
        design: The design to compare with (default: :func:`design_of` the loop).
        pade: As :func:`~drake_manip.analysis.linearization.closed_loop`.

    Returns:
        The :class:`DesignCheck`.

    Example:
        >>> check = design_check(build_one_dof_loop(controller="servo", omega=8.0, zeta=0.5))
        >>> check.max_error  # ~1e-15
    """
    if isinstance(loop, control.StateSpace):
        sys = loop
    elif isinstance(loop, (ControlLoop, Diagram)):
        sys = closed_loop(loop, at, pade=pade)
        if design is None:
            design = design_of(loop, at)
    else:
        raise TypeError(f"loop must be a ControlLoop, a Diagram or a StateSpace, got {type(loop).__name__}")
    if design is not None and not isinstance(design, Design):
        raise TypeError(f"design must be a Design or None, got {type(design).__name__}")
    dt = float(sys.dt) if sys.isdtime(strict=True) else 0.0
    z = np.asarray(control.poles(sys), dtype=complex)
    modes_all = [mode_of(p, dt) for p in z if not (dt and abs(p) < 1e-12)]
    poles = np.array([m.pole for m in modes_all], dtype=complex)
    order = np.argsort([m.omega_n for m in modes_all], kind="stable")
    modes = [modes_all[i] for i in order if modes_all[i].pole.imag >= -1e-12]
    matched = []
    if design is not None:
        remaining = list(poles[np.isfinite(poles)])
        for d in design.poles:
            if not remaining:
                break
            i = int(np.argmin(np.abs(np.array(remaining) - d)))
            matched.append((complex(d), complex(remaining.pop(i))))
    return DesignCheck(poles, modes, design, matched, dt, z)
