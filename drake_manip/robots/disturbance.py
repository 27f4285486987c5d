# Disturbance forces f_dist(t) entering at the plant input (Fig 7.13, 7.38).
"""Disturbance sources.

The chapter's disturbance f_dist enters at the plant input,
m x'' + b(x, x') = f + f_dist (7.38).  :class:`DisturbanceSource` emits a sum
of components (constant, step, sinusoid, seeded noise) sized to the plant;
wire it into the plant's ``applied_generalized_force``, never into the
actuation, so that the controller's command and the disturbance stay
separate signals in the logs and in the diagram.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from pydrake.autodiffutils import AutoDiffXd
from pydrake.systems.framework import LeafSystem_
from pydrake.systems.scalar_conversion import TemplateSystem

from .._checks import check_nonnegative, check_positive, check_size

__all__ = ["Constant", "Step", "Sinusoid", "Noise", "DisturbanceSource", "DisturbanceSource_"]


def _vector(name, value, size=None):
    arr = np.atleast_1d(np.asarray(value, dtype=float))
    if arr.ndim != 1 or not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be a finite scalar or vector, got {value!r}")
    if size is not None and arr.shape[0] != size:
        if arr.shape[0] != 1:
            raise ValueError(f"{name} has {arr.shape[0]} values; the disturbance has size {size}")
        arr = np.full(size, arr[0])
    return arr


@dataclass(frozen=True)
class Constant:
    """f_dist(t) = value for all t (the chapter's constant disturbance, 7.39)."""

    value: object

    def evaluate(self, t: float, size: int) -> np.ndarray:
        return _vector("value", self.value, size)


@dataclass(frozen=True)
class Step:
    """f_dist(t) = value for t >= time, zero before."""

    time: float
    value: object

    def __post_init__(self):
        check_nonnegative("time", self.time)

    def evaluate(self, t: float, size: int) -> np.ndarray:
        v = _vector("value", self.value, size)
        return v if t >= self.time else 0.0 * v


@dataclass(frozen=True)
class Sinusoid:
    """f_dist(t) = amplitude sin(frequency t + phase), frequency in rad/s."""

    amplitude: object
    frequency: float
    phase: float = 0.0

    def __post_init__(self):
        check_nonnegative("frequency", self.frequency)

    def evaluate(self, t: float, size: int) -> np.ndarray:
        return _vector("amplitude", self.amplitude, size) * math.sin(self.frequency * t + self.phase)


@dataclass(frozen=True)
class Noise:
    """Zero-mean Gaussian noise, held constant over each ``period``.

    The sample of interval k = floor(t / period) is drawn from a generator
    seeded by (seed, k), so the noise is a pure function of time:
    reproducible, and the same whichever steps the integrator takes.
    """

    std: object
    period: float = 0.01
    seed: int = 0

    def __post_init__(self):
        check_positive("period", self.period)
        if not isinstance(self.seed, (int, np.integer)) or self.seed < 0:
            raise ValueError(f"seed must be a non-negative integer, got {self.seed!r}")
        if np.any(_vector("std", self.std) < 0):
            raise ValueError(f"std must be non-negative, got {self.std!r}")

    def evaluate(self, t: float, size: int) -> np.ndarray:
        std = _vector("std", self.std, size)
        k = int(math.floor(t / self.period + 1e-9))
        rng = np.random.default_rng([self.seed, max(k, 0)])
        return std * rng.standard_normal(std.shape[0])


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

        Example:
            ``DisturbanceSource(plant.num_velocities(), Step(1.0, 2.0), Noise(0.1, seed=3))``
        """

        def _construct(self, size, *components, converter=None):
            LeafSystem_[T].__init__(self, converter)
            n = check_size("size", size)
            for c in components:
                if not isinstance(c, _COMPONENTS):
                    raise ValueError(
                        "components must be Constant, Step, Sinusoid or Noise, "
                        f"got {type(c).__name__}")
                c.evaluate(0.0, n)  # raises when the component's size does not fit
            self._n, self._components = n, tuple(components)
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
            """f_dist(t) as a float vector, for plotting and prediction."""
            total = np.zeros(self._n)
            for c in self._components:
                total = total + c.evaluate(t, self._n)
            return total

        def _calc(self, context, output):
            t = context.get_time()
            t = t.value() if hasattr(t, "value") else float(t)
            output.SetFromVector(self.value(t))

    return Impl


DisturbanceSource = DisturbanceSource_[None]
