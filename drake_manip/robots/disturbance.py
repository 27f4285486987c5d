# Disturbance forces f_dist(t) entering at the plant input (Fig 7.13, 7.38).
"""Disturbance sources.

The chapter's disturbance f_dist enters at the plant input,
m x'' + b(x, x') = f + f_dist (7.38).  :class:`DisturbanceSource` emits a sum
of components (constant, step, sinusoid, seeded noise) sized to the plant;
wire it into the plant's ``applied_generalized_force``, not into the
actuation, so that command and disturbance stay separate signals.

Example::

    source = builder.AddSystem(DisturbanceSource(plant.num_velocities(), Step(1.0, 2.0)))
    builder.Connect(source.get_output_port(), plant.get_applied_generalized_force_input_port())
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from pydrake.autodiffutils import AutoDiffXd
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from .. import _template_scope  # noqa: F401  (before the template systems below)
from .._checks import check_array, check_nonnegative, check_number, check_period, check_size

__all__ = ["Constant", "Step", "Sinusoid", "Noise", "DisturbanceSource", "DisturbanceSource_"]


def _vector(name, value, size=None, domain="finite", unit="N or N m", owner=None):
    arr = np.atleast_1d(check_array(name, value, domain, unit=unit, owner=owner))
    if arr.ndim != 1:
        raise ValueError(f"{name} must be a scalar or a vector, got shape {arr.shape}")
    if size is not None and arr.shape[0] != size:
        if arr.shape[0] != 1:
            raise ValueError(f"{name} has {arr.shape[0]} values; the disturbance has size {size}")
        arr = np.full(size, arr[0])
    return arr


class _Component:
    """What every component has: f_dist(t) at a size, as a function (:meth:`at_size`) or a value."""

    def evaluate(self, t: float, size: int) -> np.ndarray:
        """f_dist(t) as a vector of ``size``.

        Args:
            t: Time in s.
            size: The disturbance's size; a scalar component is applied to every coordinate.
        """
        return self.at_size(size)(t)


@dataclass(frozen=True)
class Constant(_Component):
    """f_dist(t) = value for all t (the chapter's constant disturbance, 7.39).

    Args:
        value: The force in N or N m, a scalar or one per coordinate.
    """

    value: object

    def __post_init__(self):
        _vector("value", self.value, owner="Constant")

    def at_size(self, size: int):
        """f_dist as a function of t for ``size`` coordinates, the value checked and sized once.

        Args:
            size: The disturbance's size.
        """
        value = _vector("value", self.value, size)
        return lambda t: value


@dataclass(frozen=True)
class Step(_Component):
    """f_dist(t) = value for t >= time, zero before.

    Args:
        time: The step's time in s, >= 0.
        value: The force after it in N or N m, a scalar or one per coordinate.
    """

    time: float
    value: object

    def __post_init__(self):
        check_nonnegative("time", self.time, unit="s", owner="Step")
        _vector("value", self.value, owner="Step")

    def at_size(self, size: int):
        """f_dist as a function of t for ``size`` coordinates, the value checked and sized once.

        Args:
            size: The disturbance's size.
        """
        value = _vector("value", self.value, size)
        zero = 0.0 * value
        return lambda t: value if t >= self.time else zero


@dataclass(frozen=True)
class Sinusoid(_Component):
    """f_dist(t) = amplitude sin(frequency t + phase).

    Args:
        amplitude: In N or N m, a scalar or one per coordinate.
        frequency: In rad/s, >= 0.
        phase: In rad.
    """

    amplitude: object
    frequency: float
    phase: float = 0.0

    def __post_init__(self):
        check_nonnegative("frequency", self.frequency, unit="rad/s", owner="Sinusoid")
        check_number("phase", self.phase, unit="rad", owner="Sinusoid")
        _vector("amplitude", self.amplitude, owner="Sinusoid")

    def at_size(self, size: int):
        """f_dist as a function of t for ``size`` coordinates, the amplitude checked and sized once.

        Args:
            size: The disturbance's size.
        """
        amplitude = _vector("amplitude", self.amplitude, size)
        return lambda t: amplitude * math.sin(self.frequency * t + self.phase)


@dataclass(frozen=True)
class Noise(_Component):
    """Zero-mean Gaussian noise, held constant over each ``period``.

    The sample of interval k = floor(t / period) is drawn from a generator seeded by (seed, k),
    so the noise is a pure function of time, the same whichever steps the integrator takes.

    Args:
        std: Standard deviation in N or N m, >= 0, a scalar or one per coordinate.
        period: The hold period in s, at least 1 us.
        seed: A non-negative integer.
    """

    std: object
    period: float = 0.01
    seed: int = 0

    def __post_init__(self):
        check_period("period", self.period, owner="Noise")
        if (isinstance(self.seed, bool) or not isinstance(self.seed, (int, np.integer))
                or self.seed < 0):
            raise ValueError(f"Noise.seed must be a non-negative integer, got {self.seed!r}")
        _vector("std", self.std, domain="nonnegative", owner="Noise")

    def at_size(self, size: int):
        """f_dist as a function of t for ``size`` coordinates, the deviation checked and sized once.

        Args:
            size: The disturbance's size.
        """
        std = _vector("std", self.std, size)

        def noise(t):
            k = int(math.floor(t / self.period + 1e-9))
            return std * np.random.default_rng([self.seed, max(k, 0)]).standard_normal(size)

        return noise


_COMPONENTS = (Constant, Step, Sinusoid, Noise)


@TemplateSystem.define("DisturbanceSource_", T_list=[float, AutoDiffXd])
def DisturbanceSource_(T):
    class Impl(LeafSystem_[T]):
        """A disturbance force f_dist(t): the sum of its components.

        Each component's value is a scalar (applied to every coordinate) or a
        vector of the source's size.

        .. pydrake_system::

            name: DisturbanceSource
            output_ports:
            - generalized_force

        Args:
            size: Number of generalized forces (the plant's num_velocities()).
            components: :class:`Constant`, :class:`Step`, :class:`Sinusoid`
                and :class:`Noise` terms, summed.

        Example::

            DisturbanceSource(plant.num_velocities(), Step(1.0, 2.0), Noise(0.1, seed=3))
        """

        def _construct(self, size, *components, converter=None):
            LeafSystem_[T].__init__(self, converter)
            n = check_size("size", size)
            for c in components:
                if not isinstance(c, _COMPONENTS):
                    raise ValueError(
                        "components must be Constant, Step, Sinusoid or Noise, "
                        f"got {type(c).__name__}")
            self._n, self._components = n, tuple(components)
            # Raises when a component's size does not fit.
            self._terms = tuple(c.at_size(n) for c in components)
            self._output = self.DeclareVectorOutputPort(
                "generalized_force", n, self._calc,
                prerequisites_of_calc={self.time_ticket()})

        def _construct_copy(self, other, converter=None):
            Impl._construct(self, other._n, *other._components, converter=converter)

        def get_output_port_generalized_force(self):
            return self._output

        @property
        def components(self):
            return self._components

        def value(self, t: float) -> np.ndarray:
            """f_dist(t) as a float vector at time ``t`` in s, for plotting and prediction."""
            total = np.zeros(self._n)
            for term in self._terms:
                total = total + term(t)
            return total

        def _calc(self, context, output):
            t = context.get_time()
            t = t.value() if hasattr(t, "value") else float(t)
            output.SetFromVector(self.value(t))

    return Impl


DisturbanceSource = DisturbanceSource_[None]
