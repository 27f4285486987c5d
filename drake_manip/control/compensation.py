# The 1-DOF model-based portion f = alpha f' + beta with alpha = m^, beta = b^(x, x') (7.30-7.32).
"""Mass and friction compensation, the model-based portion of section 7.3.1.

.. math::  f = \\alpha f' + \\beta, \\quad \\alpha = \\hat m, \\quad \\beta = \\hat b(x, \\dot x)

(7.30-7.32).  With perfect estimates the system m x'' + b(x, x') = f seen
from f' is the unit mass 1 x'' = f', so the unit-mass servo's design holds.
Per axis (a diagonal alpha) it also serves several independent joints.

beta is any function of (x, x'): a callable ``beta(x, xdot) -> force`` (numpy
vectors of the system's scalar type, so float or AutoDiffXd), or a sequence
of them, summed.  Ready-made terms:

- :class:`SpringTerm` k^ (x - x_0), a spring to ground;
- :class:`ViscousTerm` b^ x', viscous friction;
- :class:`FrictionTerm` b^(x') of a :class:`~drake_manip.robots.friction.FrictionModel`
  (a ``FrictionModel`` is itself a term);
- :class:`GravityTerm` m^ g a_up, the weight along a prismatic axis whose
  upward component is a_up;

and :func:`plant_beta` gives the terms of a ``prismatic_1dof`` model's own
spring, damping and Coulomb friction.  A beta of linear terms is
beta = K [x; x'] + c (:func:`linear_beta`), which Drake's ``MatrixGain`` computes.

Example::

    # 3 x'' + 12 x' + 30 x = f: alpha = 3, beta = 12 x' + 30 x
    comp = MassFrictionCompensation(3.0, beta=[ViscousTerm(12.0), SpringTerm(30.0)])
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from pydrake.autodiffutils import AutoDiffXd
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from .. import _template_scope  # noqa: F401  (before the template systems below)
from .._checks import as_gain_vector, check_array, check_per_joint, check_sampling_period, check_size
from ..robots.friction import FrictionModel
from ..robots.parameters import PrismaticParams
from .law_system import ControlLawSystem

__all__ = ["FrictionTerm", "GravityTerm", "MassFrictionCompensation", "MassFrictionCompensation_",
           "SpringTerm", "ViscousTerm", "as_beta", "linear_beta", "plant_beta"]

STANDARD_GRAVITY = 9.81
"""|g| [m/s^2], MultibodyPlant's default gravity field."""


def _immutable(*values) -> bool:
    """Every value a Python number or a tuple of them (what a per-axis vector may be kept for)."""
    return all(isinstance(v, (int, float)) or (isinstance(v, tuple)
                                               and all(isinstance(e, (int, float)) for e in v))
               for v in values)


def _per_axis(term, n: int, make, *fields):
    """``make(n)``, the term's per-axis vectors for n axes, made once per n and kept on the term
    when its ``fields`` are numbers or tuples (they cannot change); made on every call otherwise."""
    kept = term.__dict__.get("_per_axis_vectors")
    if kept is not None and n in kept:
        return kept[n]
    value = make(n)
    if _immutable(*(getattr(term, f) for f in fields)):
        if kept is None:
            kept = {}
            object.__setattr__(term, "_per_axis_vectors", kept)
        kept[n] = value
    return value


@dataclass(frozen=True)
class SpringTerm:
    """beta = k^ (x - x_0): the estimate of a spring to ground.

    Args:
        stiffness: k^ [N/m or N m/rad], scalar or per axis (>= 0).
        reference: Rest position x_0 [m or rad], scalar or per axis.
    """

    stiffness: float | tuple
    reference: float | tuple = 0.0

    def __post_init__(self):
        check_array("stiffness", self.stiffness, "nonnegative", unit="N/m", owner="SpringTerm")
        check_array("reference", self.reference, "finite", unit="m", owner="SpringTerm")

    def _vectors(self, n):
        k = as_gain_vector("stiffness", self.stiffness, n)
        k.setflags(write=False)
        x0 = check_per_joint("reference", self.reference, n, "finite")
        x0.setflags(write=False)
        return k, x0

    def __call__(self, x, xdot):
        k, x0 = _per_axis(self, np.size(x), self._vectors, "stiffness", "reference")
        return k * (np.asarray(x) - x0)


@dataclass(frozen=True)
class ViscousTerm:
    """beta = b^ x': the estimate of viscous friction.

    Args:
        damping: b^ [N s/m or N m s/rad], scalar or per axis (>= 0).
    """

    damping: float | tuple

    def __post_init__(self):
        check_array("damping", self.damping, "nonnegative", unit="N s/m", owner="ViscousTerm")

    def _vector(self, n):
        b = as_gain_vector("damping", self.damping, n)
        b.setflags(write=False)
        return b

    def __call__(self, x, xdot):
        return _per_axis(self, np.size(xdot), self._vector, "damping") * np.asarray(xdot)


@dataclass(frozen=True)
class FrictionTerm:
    """beta = b^(x') of a :class:`~drake_manip.robots.friction.FrictionModel` (viscous and Coulomb).

    Args:
        friction: The friction estimate.
    """

    friction: FrictionModel

    def __post_init__(self):
        if not isinstance(self.friction, FrictionModel):
            raise ValueError(f"friction must be a FrictionModel, got {type(self.friction).__name__}")

    def __call__(self, x, xdot):
        return self.friction.force(np.asarray(xdot))


@dataclass(frozen=True)
class GravityTerm:
    """beta = m^ |g| a_up: the weight a prismatic axis carries, cancelled by the actuator.

    With gravity -|g| z, the generalized gravity force on a prismatic joint
    whose unit axis has upward component a_up is -m |g| a_up; the model-based
    portion adds its opposite.

    Args:
        mass: m^ [kg], scalar or per axis (>= 0).
        axis_up: a_up, the axis's component along world +z, in [-1, 1]
            (1: vertical upward, 0: horizontal), scalar or per axis.
        gravity: |g| [m/s^2] (default 9.81, MultibodyPlant's).
    """

    mass: float | tuple
    axis_up: float | tuple = 1.0
    gravity: float = STANDARD_GRAVITY

    def __post_init__(self):
        check_array("mass", self.mass, "nonnegative", unit="kg", owner="GravityTerm")
        check_array("axis_up", self.axis_up, "finite", owner="GravityTerm")
        if np.any(np.abs(np.asarray(self.axis_up, dtype=float)) > 1.0):
            raise ValueError(f"GravityTerm.axis_up must lie in [-1, 1], got {self.axis_up!r}")
        check_array("gravity", self.gravity, "nonnegative", unit="m/s^2", owner="GravityTerm")

    def _weight(self, n):
        w = (as_gain_vector("mass", self.mass, n) * check_per_joint("axis_up", self.axis_up, n, "finite")
             * float(self.gravity))
        w.setflags(write=False)
        return w

    def __call__(self, x, xdot):
        return _per_axis(self, np.size(x), self._weight, "mass", "axis_up", "gravity") + 0.0 * np.asarray(x)


def plant_beta(params) -> tuple:
    """The terms of b(x, x') of a ``prismatic_1dof`` model: its spring, damping and Coulomb friction.

    The joint is horizontal, so gravity does no work and has no term.

    Args:
        params: The model's :class:`~drake_manip.robots.parameters.PrismaticParams`
            (``loaded_model.params``).

    Returns:
        A tuple of terms (empty for a free mass without damping).
    """
    if not isinstance(params, PrismaticParams):
        raise ValueError(f"params must be PrismaticParams, got {type(params).__name__}")
    terms = []
    if params.stiffness > 0.0:
        terms.append(SpringTerm(params.stiffness, params.spring_reference))
    if params.damping > 0.0 or params.coulomb > 0.0:
        terms.append(FrictionTerm(FrictionModel(viscous=params.damping, coulomb=params.coulomb)))
    return tuple(terms)


class _Beta:
    """The sum of beta terms, each a callable (x, xdot) -> force."""

    def __init__(self, terms):
        self.terms = tuple(terms)

    def __call__(self, x, xdot):
        f = 0.0 * np.asarray(xdot)
        for term in self.terms:
            f = f + np.asarray(term(x, xdot))
        return f

    def __repr__(self):
        return " + ".join(map(repr, self.terms)) or "0"


def as_beta(beta, num_dofs: int, *, friction=None):
    """Checks beta and returns the summed callable beta(x, xdot), or None for beta = 0.

    Args:
        beta: None, a callable ``beta(x, xdot) -> force`` or a sequence of them.
        num_dofs: n: x, xdot and the force are n-vectors.
        friction: A :class:`FrictionModel` estimate added as a :class:`FrictionTerm`.

    Raises:
        ValueError: beta is not callable, or gives a force of the wrong size at x = x' = 0.
    """
    if beta is None:
        terms = []
    elif callable(beta):
        terms = [beta]
    elif isinstance(beta, Sequence) and not isinstance(beta, str):
        terms = list(beta)
    else:
        raise ValueError(f"beta must be a callable (x, xdot) -> force or a sequence of them, "
                         f"got {type(beta).__name__}")
    if friction is not None:
        terms.append(FrictionTerm(friction))
    for term in terms:
        if not callable(term):
            raise ValueError(f"beta terms must be callables (x, xdot) -> force, got {type(term).__name__}")
    if not terms:
        return None
    summed = _Beta(terms)
    value = np.asarray(summed(np.zeros(num_dofs), np.zeros(num_dofs)), dtype=float)
    if value.shape not in ((num_dofs,), ()):
        raise ValueError(f"beta must give a force of size {num_dofs}, got shape {value.shape}")
    return summed


def linear_beta(beta, num_dofs: int):
    """beta = K [x; x'] + c for a beta of linear terms: returns (K, c).

    :class:`SpringTerm` adds diag(k^) to K's x columns and -k^ x_0 to c,
    :class:`ViscousTerm` diag(b^) to its x' columns, :class:`GravityTerm`
    m^ |g| a_up to c, and a :class:`FrictionTerm` (or ``FrictionModel``) without
    Coulomb friction its viscous b_v to the x' columns.

    Args:
        beta: None, one term or a sequence of terms (as :func:`as_beta`).
        num_dofs: n: K is n x 2n, c has n entries.

    Returns:
        ``(K, c)`` as float arrays.

    Raises:
        ValueError: beta holds a term that is not linear in (x, x'): a callable,
            or friction with a Coulomb level (its tanh).

    Example::

        K, c = linear_beta([ViscousTerm(12.0), SpringTerm(30.0)], 1)   # [[30, 12]], [0]
    """
    n = check_size("num_dofs", num_dofs)
    if beta is None:
        terms = []
    elif isinstance(beta, Sequence) and not isinstance(beta, str):
        terms = list(beta)
    else:
        terms = [beta]
    as_beta(terms, n)  # the checks of any beta
    K, c = np.zeros((n, 2 * n)), np.zeros(n)
    for term in terms:
        friction = term.friction if isinstance(term, FrictionTerm) else term
        if isinstance(term, SpringTerm):
            k = as_gain_vector("stiffness", term.stiffness, n)
            K[:, :n] += np.diag(k)
            c -= k * check_per_joint("reference", term.reference, n, "finite")
        elif isinstance(term, ViscousTerm):
            K[:, n:] += np.diag(as_gain_vector("damping", term.damping, n))
        elif isinstance(term, GravityTerm):
            c += np.asarray(term(np.zeros(n), np.zeros(n)), dtype=float)
        elif isinstance(friction, FrictionModel) and not np.any(friction.coefficients(n)[1] > 0.0):
            K[:, n:] += np.diag(friction.coefficients(n)[0])
        else:
            raise ValueError(
                f"beta must be linear in (x, x') here (SpringTerm, ViscousTerm, GravityTerm, or "
                f"friction without a Coulomb level); its term {term!r} is not")
    return K, c


@TemplateSystem.define("MassFrictionCompensation_", T_list=[float, AutoDiffXd])
def MassFrictionCompensation_(T):
    class Impl(LeafSystem_[T], ControlLawSystem):
        """Model-based portion f = m^ f' + b^(x, x') (7.30-7.32).

        .. pydrake_system::

            name: MassFrictionCompensation
            input_ports:
            - estimated_state
            - commanded_acceleration
            output_ports:
            - generalized_force

        Args:
            mass: The estimate m^ [kg or kg m^2], scalar or per axis.
            friction: A friction estimate b^(x') as a :class:`FrictionModel`, or
                None (no friction compensation); a :class:`FrictionTerm` of beta.
            beta: Further terms of beta = b^(x, x'): a callable
                ``beta(x, xdot) -> force`` or a sequence of them (see
                :class:`SpringTerm`, :class:`ViscousTerm`, :class:`GravityTerm`),
                summed with ``friction``.
            num_dofs: Number of axes (default: the length of ``mass``).
            sampling_period: None for a continuous law, else the period [s] of a
                sampled law (first sample at initialization, held between samples).

        Example::

            compensation = builder.AddSystem(
                MassFrictionCompensation(m_hat, FrictionModel(viscous=b_hat)))
            builder.Connect(plant.get_state_output_port(), compensation.get_input_port_estimated_state())
            builder.Connect(servo.get_output_port_commanded_acceleration(),
                            compensation.get_input_port_commanded_acceleration())
            builder.Connect(compensation.get_output_port_generalized_force(),
                            plant.get_actuation_input_port())
        """

        def _construct(self, mass, friction=None, *, beta=None, num_dofs=None,
                       sampling_period=None, converter=None):
            LeafSystem_[T].__init__(self, converter)
            n = check_size("num_dofs", num_dofs if num_dofs is not None else max(1, np.size(mass)))
            self._n = n
            self._mass = as_gain_vector("mass", mass, n, positive=True)
            if friction is not None and not isinstance(friction, FrictionModel):
                raise ValueError(f"friction must be a FrictionModel or None, got {type(friction).__name__}")
            if friction is not None:
                friction.coefficients(n)
            self._friction = friction
            self._beta_terms = beta
            self._beta = as_beta(beta, n, friction=friction)
            self._period = check_sampling_period(sampling_period)
            self._args = dict(mass=self._mass, friction=friction, beta=beta, num_dofs=n,
                              sampling_period=self._period)
            self._state = self.DeclareVectorInputPort("estimated_state", 2 * n)
            self._accel = self.DeclareVectorInputPort("commanded_acceleration", n)
            self._declare_law_output("generalized_force", n, self._period)

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, converter=converter, **other._args)

        def get_input_port_estimated_state(self):
            return self._state

        def get_input_port_commanded_acceleration(self):
            return self._accel

        def get_output_port_generalized_force(self):
            return self._law_port

        @property
        def beta(self):
            """The summed beta(x, xdot) (None for beta = 0)."""
            return self._beta

        def _law(self, context):
            f = self._mass * self._accel.Eval(context)
            if self._beta is not None:
                state = self._state.Eval(context)
                f = f + self._beta(state[:self._n], state[self._n:])
            return f

    return Impl


MassFrictionCompensation = MassFrictionCompensation_[None]
