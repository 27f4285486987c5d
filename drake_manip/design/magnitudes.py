# The physical ranges of the model parameters: masses, lengths, inertias and gear ratios that keep M(q) finite.
"""Physical ranges of the robot models' parameters, plain numpy.

A mass, length or gear ratio enters the mass matrix as a product such as m l^2 or eta^2 I_m
(7.50, 7.53): a value of 1e200 overflows it to inf (and Drake's M(q) to NaN), a value of
1e-320 makes Drake's visual geometry, sized from it, degenerate. Each kind of parameter is
therefore held to a range wide enough for any robot, from a micro-gripper to a crane:

=================  ==================  =============================================
kind               range (SI units)    what it covers
=================  ==================  =============================================
``"mass"``         1e-6 to 1e6 kg      a milligram to a thousand tonnes
``"length"``       1e-6 to 1e6 m       a micrometre to a thousand kilometres
``"inertia"``      1e-12 to 1e12       kg m^2: the products of the two above
``"gear_ratio"``   1e-6 to 1e6         any reduction or step-up
``"position"``     -1e6 to 1e6 m       a joint limit or spring rest position
=================  ==================  =============================================

so that every term of M(q) and g(q) stays below about 1e30. A non-negative field (a rotor
inertia) may also be exactly 0.

Example::

    check_magnitudes(params, {"m1": "mass", "l1": "length"})   # in a __post_init__
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

__all__ = ["MAGNITUDE_RANGES", "check_magnitudes"]

MAGNITUDE_RANGES: dict[str, tuple[float, float, str]] = {
    "mass": (1e-6, 1e6, "kg"),
    "length": (1e-6, 1e6, "m"),
    "inertia": (1e-12, 1e12, "kg m^2"),
    "gear_ratio": (1e-6, 1e6, "dimensionless"),
    "position": (0.0, 1e6, "m"),
}
"""``{kind: (smallest, largest, unit)}`` of the admissible magnitudes."""


def check_magnitudes(obj, kinds: Mapping[str, str], *, zero_allowed: tuple[str, ...] = ()) -> None:
    """Raise a ValueError naming the first field of ``obj`` whose magnitude is outside its kind's range.

    The fields have already been checked finite and of the right sign (``check_fields``); a
    per-joint field is a tuple and every entry is checked.

    Args:
        obj: The parameters (a dataclass; its class name is the messages' owner).
        kinds: ``{field: kind}`` with a kind of :data:`MAGNITUDE_RANGES`.
        zero_allowed: The fields for which exactly 0 is also accepted (e.g. a rotor inertia).

    Raises:
        ValueError: A field is outside its range; the message gives the field, its value, the
            range and why.
    """
    owner = type(obj).__name__
    for field, kind in kinds.items():
        low, high, unit = MAGNITUDE_RANGES[kind]
        values = np.atleast_1d(np.asarray(getattr(obj, field), dtype=float))
        for index, value in enumerate(values):
            if value == 0.0 and field in zero_allowed:
                continue
            if not low <= abs(value) <= high:
                where = f" at index {index}" if values.size > 1 else ""
                zero = " or 0" if field in zero_allowed else ""
                bounds = f"{low:g} and {high:g}" if low > 0.0 else f"{-high:g} and {high:g}"
                raise ValueError(
                    f"{owner}.{field} must lie between {bounds} ({unit}){zero}, got "
                    f"{float(value)!r}{where}: a value outside that range makes the mass matrix "
                    "overflow or the model's geometry degenerate")
