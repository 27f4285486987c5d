# Analysis of closed loops: logged responses, and linear models with python-control.
"""Analysis of closed loops.

Logged responses (frequencies, damping, overshoot, step metrics), and the
linear models of a loop on python-control: the closed loop and the loop
transfer at a connection, their margins, the closed-loop poles against the
design, and the exact gain limit of a loop family.
"""

import sys
import types

from .._lazy import lazy_exports

# Each public name and the module it is imported from on first use (module __getattr__), so that
# importing the logged-response measurements does not import python-control.
_HOMES = {
    "Design": "design_check", "DesignCheck": "design_check", "Mode": "design_check",
    "design_check": "design_check", "design_of": "design_check", "mode_of": "design_check",
    "closed_loop": "linearization", "find_plant": "linearization",
    "loop_transfer": "linearization", "operating_context": "linearization",
    "Margins": "margins", "margins": "margins",
    "crossing_times": "measurements", "damped_frequency": "measurements",
    "damping_ratio_from_extrema": "measurements", "extrema": "measurements",
    "interpolate_cubic": "measurements", "overshoot": "measurements",
    "rule_against_exact": "stability_limit", "spectral_abscissa": "stability_limit",
    "stability_limit": "stability_limit", "step_metrics": "step_metrics",
}


# Each name is imported from its module on first use.
__getattr__, __dir__ = lazy_exports(__name__, _HOMES)


#: The public functions named like the module that holds them.
_SAME_NAMES = frozenset(name for name, home in _HOMES.items() if name == home)


class _Package(types.ModuleType):
    """This package: ``design_check``, ``margins``, ``stability_limit`` and ``step_metrics`` are
    the functions, not their modules.

    Importing a submodule binds it as an attribute of the package; the functions named like
    their modules are returned in its place, as the package's public names.
    """

    def __getattribute__(self, name):
        value = super().__getattribute__(name)
        if name in _SAME_NAMES and isinstance(value, types.ModuleType):
            return getattr(value, name)
        return value


sys.modules[__name__].__class__ = _Package


__all__ = sorted(_HOMES)  # the public names are the table's
