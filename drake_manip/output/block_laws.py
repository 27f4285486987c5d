# What a control-structure picture writes on a block and on a signal: laws and signal names.
"""Laws of the library's blocks and short names of the signals between blocks.

:data:`LAWS` maps the class name of each of the library's systems to the law
it computes, with the chapter's equation number: the second line of its
block in :func:`drake_manip.output.control_picture.control_diagram`.  A value
may be a function of the system when the law reads differently for one
joint and for many (the PD law is (7.20) on a mass, (7.59) on an arm).

:data:`SIGNALS` maps output port names to the chapter's symbol for the
signal (``state`` is ``x``, ``commanded_acceleration`` of a joint servo is
``f'``), and :func:`signal_name` adds the width, e.g. ``tau [7]``.

Example:
    >>> from pydrake.systems.primitives import Gain
    >>> law_of(Gain(2.0, 1)) is None
    True
"""

from __future__ import annotations

import re
import sys

__all__ = ["GAIN_LAWS", "LAWS", "NAMED_BLOCK_SIGNALS", "SIGNALS", "class_name", "law_of", "signal_name", "type_path"]

_TEMPLATE = re.compile(r"_\W*float\W*$|_\[.*\]$|_𝓣.*𝓤$")


def _state_width(system) -> int:
    ports = [system.get_input_port(i) for i in range(system.num_input_ports())]
    sizes = [p.size() for p in ports if p.get_name() == "estimated_state"]
    return sizes[0] if sizes else 0


def _pd_law(system) -> str:
    if _state_width(system) == 2:
        return "f = -k_p (x - x_d) - k_v x'  (7.20)"
    return "tau = -k_p (q - q_d) - k_v q'  (7.59)"


def _has_integral(system) -> bool:
    gains = getattr(system, "gains", None)
    return gains is not None and len(gains) > 2 and bool(any(k != 0.0 for k in gains[2]))


def _servo_law(system) -> str:
    """The servo's law: PD (7.35, 7.67), or PID (7.43) when it has an integral gain k'_i."""
    if _state_width(system) == 2:
        if _has_integral(system):
            return "f' = x''_d - k'_v e' - k'_p e - k'_i int(e dt)  (7.43)"
        return "f' = x''_d - k'_v e' - k'_p e  (7.35)"
    if _has_integral(system):
        return "tau' = q''_d - k'_v e' - k'_p e - k'_i int(e dt)  (7.67, 7.43)"
    return "tau' = q''_d - k'_v e' - k'_p e  (7.67)"


#: Class name (without Drake's template suffix) -> its law, or a function of the system giving it.
LAWS = {
    # joint space, one mass and n joints
    "UnitMassServo": _servo_law,
    "MassFrictionCompensation": "f = m^ f' + b^(x, x')  (7.30)",
    "PDController": _pd_law,
    "ComputedTorqueController": "tau = M^(q) tau' + v^ + g^  (7.64)",
    "JointSpaceDecoupling": "tau = M^(q) tau' + v^ + g^  (7.64)",
    "LinearUnitMassServo": _servo_law,
    "JointCoupling": "d = coupling of the other joints  (7.53)",
    "EnergyMonitor": "K + V_gravity + V_d  (7.61)",
    # references, robot-side blocks
    "DesiredTrajectorySource": "x_d, x'_d, x''_d",
    "TaskTrajectorySource": "x_d, x'_d, x''_d",
    "JointFriction": "b(x, x')  (7.29)",
    "DisturbanceSource": "f_dist  (7.38)",
    "GearReduction": "tau_L = eta tau_m  (7.47)",
    "WristForceSensor": "F_m: wrist wrench",
    "ContactForceSensor": "F_contact: contact wrench",
    # task space
    "InverseKinematicsTransformation": "q_d = f^-1(x_d)",
    "ResolvedMotionRateTransformation": "q_d = q + J^-1 (x_d - f(q))  (7.1, 7.2)",
    "JacobianTransposeController": "tau = J^T (-k_p (x - x_goal) - k_v x')  (7.71, 7.74)",
    "TaskKinematics": "x = f(q), x' = J q'",
    "TaskSpaceServo": "F' = x''_d - k'_v e' - k'_p e  (7.85)",
    "OperationalSpaceDecoupling": "F = Lambda^ F' + mu^ + p^, tau = J^T F  (7.83)",
    "OperationalSpaceController": "F = Lambda^ F' + mu^ + p^, tau = J^T F  (7.83, 7.85)",
    "ForceServo": "F_force = F_d - k_f (F_m - F_d) - k_vf x'",
    "HybridForceMotionController": "F = Lambda^ Omega F' + Omega_bar F_force + mu^ + p^",
    "CooperativeController": "F_+ = Lambda_+ F' + mu_+ + p_+  (7.85)",
}

#: Name of a Drake ``MatrixGain`` -> the law it computes: the 1-DOF laws of
#: ``build_one_dof_loop(primitives=True)`` (``[-k_p, -k_v, k_p, k_v]`` and the like).
GAIN_LAWS = {
    "PD controller": "f = -k_p (x - x_d) - k_v x'  (7.20)",
    "servo": "f' = x''_d - k'_v e' - k'_p e  (7.35)",
    "model-based portion": "f = m^ f' + b^(x, x')  (7.30)",
}

#: Output port name -> the chapter's symbol of the signal it carries.
SIGNALS = {
    "state": "x",
    "estimated_state": "x",
    "desired_state": "x_d",
    "desired_acceleration": "x''_d",
    "generalized_force": "tau",
    "actuation": "tau",
    "generalized_acceleration": "q''",
    "X_WE": "x",
    "V_WE": "x'",
    "X_WE_desired": "x_d",
    "V_WE_desired": "x'_d",
    "A_WE_desired": "x''_d",
    "F_W": "F_m",
    "commanded_force": "F_force",
    "coupling_torque": "d",
    "goal_potential": "V_goal",
    "motor_torque": "tau_m",
    "delayed_u": "u(t - T)",
}

_HYBRID_FORCE = "drake_manip.control.hybrid_force"


def _named_block_signals() -> dict:
    """Block name -> the signal that block makes: the selections S, S-bar of Fig 7.28.

    Those blocks are made by :mod:`drake_manip.control.hybrid_force`, so a diagram holds them
    only once that module is imported; drawing any other diagram does not import it.
    """
    module = sys.modules.get(_HYBRID_FORCE)
    return {} if module is None else dict(module.SELECTION_SIGNALS)


def __getattr__(name):
    """``NAMED_BLOCK_SIGNALS``: block name -> the signal that block makes (Fig 7.28's S, S-bar)."""
    if name == "NAMED_BLOCK_SIGNALS":
        import importlib

        importlib.import_module(_HYBRID_FORCE)
        return _named_block_signals()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


#: Class name -> the signal its systems make whatever their port's name (a disturbance is f_dist).
_CLASS_SIGNALS = {"DisturbanceSource": "f_dist"}

#: The command of a servo, by the servo's class: f' on a mass, tau' on joints, F' in task space.
_COMMANDS = {"UnitMassServo": ("f'", "tau'"), "TaskSpaceServo": ("F'", "F'")}

#: Port names that say nothing of the signal: the signal is then named after its source.
_GENERIC = re.compile(r"^(y|u|y\d+|u\d+|output|out|data)$")


def _symbol_of(system) -> str | None:
    """The signal a system with unnamed ports makes, read off its name.

    ``"motor command tau_m = tau_L / eta"`` makes ``tau_m``, a short name such
    as ``"F_d"`` is its own signal, and so is the part of ``"x_d (object pose)"``
    before its comment; a bundle (Multiplexer) and a long name give None.  A law's
    ``MatrixGain`` (:data:`GAIN_LAWS`) makes the left side of its law (``f``, ``f'``).
    """
    title = system.get_name()
    named = _named_block_signals()
    if title in named:
        return named[title]
    if class_name(system) == "MatrixGain" and title in GAIN_LAWS:
        return GAIN_LAWS[title].split(" = ", 1)[0]
    if " = " in title:
        return title.split(" = ", 1)[0].split()[-1]
    if class_name(system) in ("Multiplexer", "Demultiplexer"):
        return None
    head = re.split(r" \(|: ", title, maxsplit=1)[0]
    return head if len(head) <= 16 else None


def class_name(system) -> str:
    """The class name of ``system`` without Drake's template suffix (``PDController``)."""
    return _TEMPLATE.sub("", type(system).__name__)


def type_path(system) -> str:
    """``module.Class`` of ``system``: what a picture shows on hover."""
    return f"{type(system).__module__}.{class_name(system)}"


def law_of(system) -> str | None:
    """The law of one of the library's systems with its equation number, else None.

    A Drake ``MatrixGain`` named in :data:`GAIN_LAWS` is the law of that name.

    Args:
        system: A Drake System.
    """
    if class_name(system) == "MatrixGain" and system.get_name() in GAIN_LAWS:
        return GAIN_LAWS[system.get_name()]
    law = LAWS.get(class_name(system))
    if law is None or not type(system).__module__.startswith("drake_manip"):
        return None
    return law(system) if callable(law) else law


def signal_name(port) -> str:
    """The chapter's name of the signal an output port carries, with its width when above one.

    Args:
        port: A Drake OutputPort.

    Returns:
        For instance ``x [4]``, ``f'``, ``tau [7]``; an abstract signal has no width.
        A Demultiplexer named ``"p_d, v_d"`` names its outputs ``p_d`` and ``v_d``.
    """
    from pydrake.systems.framework import PortDataType

    system = port.get_system()
    name = port.get_name()
    commands = _COMMANDS.get(class_name(system))
    if class_name(system) in _CLASS_SIGNALS:
        symbol = _CLASS_SIGNALS[class_name(system)]
    elif name == "commanded_acceleration" and commands:
        width = port.size()
        symbol = commands[0] if (width == 1 or commands[0] == "F'") else commands[1]
    elif name in SIGNALS:
        symbol = SIGNALS[name]
        if symbol == "tau" and port.size() == 1:
            symbol = "f"
    elif _GENERIC.match(name):
        parts = system.get_name().split(", ")
        symbol = _symbol_of(system)
        if class_name(system) == "Demultiplexer" and len(parts) == system.num_output_ports():
            symbol = parts[port.get_index()]
        elif symbol is None and class_name(system) in ("Multiplexer", "Demultiplexer"):
            return f"[{port.size()}]" if port.size() > 1 else ""
        symbol = symbol or name
    else:
        symbol = name
    if port.get_data_type() == PortDataType.kAbstractValued or port.size() <= 1:
        return symbol
    return f"{symbol} [{port.size()}]"
