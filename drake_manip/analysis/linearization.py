# A closed-loop Drake Diagram as a python-control StateSpace: closed loop and loop transfer.
"""Linear models of a closed loop, as ``control.StateSpace``.

Every subsystem of the Diagram is linearized at the operating point by
automatic differentiation of the Diagram's AutoDiffXd copy (the derivatives
Drake's ``Linearize`` and ``FirstOrderTaylorApproximation`` take), each in a
Context of its own with its connected inputs at their values there, and the
pieces are joined along the Diagram's connections:

- a subsystem with neither state nor connected inputs (a goal, a trajectory, a
  disturbance source) is exogenous: its outputs are the model's inputs;
- subsystems with continuous state or none form the continuous part; those with
  periodic discrete state (a sampled servo, Drake's ``DiscreteTimeDelay``) the
  discrete part, all of one period T;
- a loop with a discrete part is discrete-time: the continuous part is
  discretized exactly by a zero-order hold (it is driven by held commands),
  the discrete updates at t_k read the signals at t_k, and the continuous part
  then runs on the updated, held outputs over [t_k, t_k + T), as Drake's
  Simulator does.

The linearization at a point that is not an equilibrium is the first-order
Taylor approximation there (its constant terms dropped: the model is that of
deviations).  A delay line may also be replaced by its Pade approximation
(``control.pade``) of a stated order, which keeps a continuous loop continuous.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import control
import numpy as np
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.framework import Context, Diagram, InputPortIndex, PortDataType
from pydrake.autodiffutils import ExtractGradient, InitializeAutoDiff
from pydrake.systems.primitives import DiscreteTimeDelay

from ..loops import ControlLoop
from .interconnection import _assemble, _signal_name

__all__ = ["closed_loop", "find_plant", "loop_transfer", "operating_context"]


# ----------------------------------------------------------------------------------------------
# Operating point
# ----------------------------------------------------------------------------------------------
def _diagram_of(loop):
    if isinstance(loop, ControlLoop):
        return loop.diagram
    if isinstance(loop, Diagram):
        return loop
    raise TypeError(f"loop must be a ControlLoop or a Diagram, got {type(loop).__name__}")


def find_plant(loop) -> MultibodyPlant:
    """The loop's MultibodyPlant (a ControlLoop's ``plant``, else the Diagram's only one).

    Raises:
        ValueError: The Diagram holds no MultibodyPlant or more than one.
    """
    if isinstance(loop, ControlLoop):
        return loop.plant
    plants = [s for s in _diagram_of(loop).GetSystems() if isinstance(s, MultibodyPlant)]
    if len(plants) != 1:
        raise ValueError(f"loop must hold exactly one MultibodyPlant, it holds {len(plants)}")
    return plants[0]


def _desired_state(diagram, context, plant):
    """The value at a connected ``desired_state`` input of the plant's size, if any."""
    nx = plant.num_positions() + plant.num_velocities()
    for (system, index), _ in diagram.connection_map().items():
        port = system.get_input_port(index)
        if port.get_name() == "desired_state" and port.size() == nx:
            return port.Eval(system.GetMyContextFromRoot(context))
    return None


def operating_context(loop, at=None) -> Context:
    """The root Context of the operating point ``at``.

    Args:
        loop: A :class:`~drake_manip.loops.ControlLoop` or a Diagram.
        at: None (time 0, the plant at the loop's goal at rest: the value at the
            controller's ``desired_state`` input when it has the plant's state
            size, else the default state), a time [s] (the same at that time),
            a mapping with ``time``, ``positions``, ``velocities`` (each
            optional), or a prepared root Context (used as it is).

    Raises:
        TypeError: ``at`` of another kind.
        ValueError: Positions or velocities of the wrong size, unknown keys.
    """
    diagram = _diagram_of(loop)
    if isinstance(at, Context):
        return at
    if at is None:
        spec = {}
    elif isinstance(at, Mapping):
        spec = dict(at)
        unknown = set(spec) - {"time", "positions", "velocities"}
        if unknown:
            raise ValueError(f"at takes the keys time, positions, velocities, got {sorted(unknown)}")
    elif isinstance(at, (int, float, np.floating)) and not isinstance(at, bool):
        spec = {"time": float(at)}
    else:
        raise TypeError(f"at must be None, a time, a mapping or a Context, got {type(at).__name__}")
    time = float(spec.get("time", 0.0))
    if not np.isfinite(time):
        raise ValueError(f"at time must be finite, got {time!r}")
    context = diagram.CreateDefaultContext()
    context.SetTime(time)
    plant = find_plant(loop)
    plant_context = plant.GetMyMutableContextFromRoot(context)
    nq, nv = plant.num_positions(), plant.num_velocities()
    if "positions" not in spec and "velocities" not in spec:
        goal = _desired_state(diagram, context, plant)
        if goal is not None:
            plant.SetPositions(plant_context, goal[:nq])
            plant.SetVelocities(plant_context, np.zeros(nv))
    for key, n, setter in (("positions", nq, plant.SetPositions), ("velocities", nv, plant.SetVelocities)):
        if key in spec:
            value = np.atleast_1d(np.asarray(spec[key], dtype=float))
            if value.shape != (n,) or not np.all(np.isfinite(value)):
                raise ValueError(f"at {key} must be {n} finite numbers, got {spec[key]!r}")
            setter(plant_context, value)
    return context


# ----------------------------------------------------------------------------------------------
# Blocks: the subsystems linearized one by one
# ----------------------------------------------------------------------------------------------
@dataclass
class _Block:
    system: object
    A: np.ndarray
    B: np.ndarray  # columns: the connected vector inputs, in ``inputs`` order
    C: np.ndarray  # rows: the used vector outputs, in ``outputs`` order
    D: np.ndarray
    inputs: list  # [(port index, size)]
    outputs: list
    period: float = 0.0  # 0: continuous (or no state)
    source: bool = False
    names: list = field(default_factory=list)  # state names


def _is_vector(port):
    return port.get_data_type() == PortDataType.kVectorValued


def _pade_delay(system, period, order):
    """A DiscreteTimeDelay's continuous Pade model of its delay N T, per channel."""
    size = system.get_input_port(0).size()
    n = system.CreateDefaultContext().get_discrete_state_vector().size()
    delay = (n // size - 1) * period
    num, den = control.pade(delay, order)
    one = control.ss(control.tf(num, den))
    parts = [one] * size
    sys = parts[0] if size == 1 else control.append(*parts)
    return np.asarray(sys.A), np.asarray(sys.B), np.asarray(sys.C), np.asarray(sys.D)


def _linearize_block(system, system_ad, context, inputs, outputs, pade):
    """(A, B, C, D, period) of one subsystem by automatic differentiation.

    The derivatives are those of the AutoDiffXd copy of the subsystem in a Context
    of its own: the state and the connected vector inputs at their values in the
    root ``context``, seeded with unit derivatives.
    """
    sub = system.GetMyContextFromRoot(context)
    nc = sub.num_continuous_states()
    nd = sub.get_discrete_state_vector().size() if sub.num_discrete_state_groups() else 0
    if nc and nd:
        raise ValueError(f"subsystem '{system.get_name()}' has both continuous and discrete state; "
                         "split it into a continuous and a sampled part")
    if sub.num_discrete_state_groups() > 1:
        raise ValueError(f"subsystem '{system.get_name()}' has more than one discrete state group")
    period = 0.0
    if nd:
        attribute = system.GetUniquePeriodicDiscreteUpdateAttribute()
        if attribute is None:
            raise ValueError(f"subsystem '{system.get_name()}' has discrete state without one "
                             "periodic update")
        period = float(attribute.period_sec())
        if pade is not None and isinstance(system, DiscreteTimeDelay):
            A, B, C, D = _pade_delay(system, period, pade)
            return A, B, C, D, 0.0
    n = nc + nd
    x0 = (sub.get_continuous_state_vector().CopyToVector() if nc else
          sub.get_discrete_state_vector().CopyToVector() if nd else np.zeros(0))
    u0 = [np.asarray(system.get_input_port(i).Eval(sub), dtype=float) for i, _ in inputs]
    z = InitializeAutoDiff(np.concatenate([x0] + u0) if (n or u0) else np.zeros(0)).ravel()
    own = system_ad.CreateDefaultContext()
    own.SetTime(sub.get_time())
    if nc:
        own.SetContinuousState(z[:n])
    elif nd:
        own.SetDiscreteState(z[:n])
    k = n
    for (i, size) in inputs:
        system_ad.get_input_port(i).FixValue(own, z[k:k + size])
        k += size
    nz = z.size

    def jac(values):
        values = np.atleast_1d(values)
        J = ExtractGradient(values) if values.size else np.zeros((0, nz))
        return J.reshape(values.size, nz) if J.size else np.zeros((values.size, nz))

    if nc:
        F = jac(system_ad.EvalTimeDerivatives(own).CopyToVector())
    elif nd:
        F = jac(system_ad.EvalUniquePeriodicDiscreteUpdate(own).get_vector().CopyToVector())
    else:
        F = np.zeros((0, nz))
    rows = [jac(system_ad.get_output_port(j).Eval(own)) for j, _ in outputs]
    G = np.vstack(rows) if rows else np.zeros((0, nz))
    return F[:, :n], F[:, n:], G[:, :n], G[:, n:], period


def _blocks(diagram, context, pade):
    connections = {(dst, int(di)): (src, int(si))
                   for (dst, di), (src, si) in diagram.connection_map().items()}
    used_outputs, fed_inputs = {}, {}
    for (dst, di), (src, si) in connections.items():
        if _is_vector(dst.get_input_port(di)) and _is_vector(src.get_output_port(si)):
            fed_inputs.setdefault(dst, set()).add(int(di))
            used_outputs.setdefault(src, set()).add(int(si))
    for k in range(diagram.num_output_ports()):
        if _is_vector(diagram.get_output_port(k)):
            src, si = diagram.get_output_port_locator(k)
            used_outputs.setdefault(src, set()).add(int(si))
    exported = {}
    for k in range(diagram.num_input_ports()):
        if _is_vector(diagram.get_input_port(k)):
            for dst, di in diagram.GetInputPortLocators(InputPortIndex(k)):
                fed_inputs.setdefault(dst, set()).add(int(di))
                exported[(dst, int(di))] = k
    blocks = []
    converted = None
    for index, system in enumerate(diagram.GetSystems()):
        outs = [(j, system.get_output_port(j).size()) for j in sorted(used_outputs.get(system, ()))]
        ins = [(i, system.get_input_port(i).size()) for i in sorted(fed_inputs.get(system, ()))]
        sub = system.GetMyContextFromRoot(context)
        if not outs:
            continue  # a sink (a logger) or a system whose outputs nothing reads
        if not ins and sub.num_total_states() == 0:
            C = np.zeros((sum(s for _, s in outs), 0))
            blocks.append(_Block(system, np.zeros((0, 0)), np.zeros((0, 0)), C,
                                 np.zeros((C.shape[0], 0)), [], outs, source=True))
            continue
        if converted is None:
            converted = diagram.ToAutoDiffXd().GetSystems()
        A, B, C, D, period = _linearize_block(system, converted[index], context, ins, outs, pade)
        names = [_signal_name(f"{system.get_name()}:x[{k}]") for k in range(A.shape[0])]
        blocks.append(_Block(system, A, B, C, D, ins, outs, period, names=names))
    return blocks, connections, exported


def _resolve_break(blocks, break_at):
    """The (system, input port index, [channels]) of a named connection."""
    if isinstance(break_at, tuple) and len(break_at) == 2:
        name, port_name = break_at
        systems = [b.system for b in blocks if b.system.get_name() == name]
        if not systems:
            raise ValueError(f"break_at names no subsystem {name!r}")
        system = systems[0]
        if not system.HasInputPort(port_name):
            raise ValueError(f"break_at: subsystem {name!r} has no input port {port_name!r}")
        port = system.GetInputPort(port_name)
    else:
        raise TypeError("break_at must be None or a (subsystem name, input port name) pair, "
                        f"got {break_at!r}")
    return system, int(port.get_index()), port.size()



# ----------------------------------------------------------------------------------------------
# Public
# ----------------------------------------------------------------------------------------------
def closed_loop(loop, at=None, *, pade: int | None = None):
    """The closed loop linearized at an operating point, as a ``control.StateSpace``.

    Inputs are the exogenous signals (the goal's or trajectory's outputs, a
    disturbance source's, the Diagram's exported inputs), named
    ``"<system>:<port>[k]"``; outputs are every used output port of the other
    subsystems, named the same way (e.g. ``"plant:state[0]"``).  Sampled loops
    and loops with a delay line are discrete-time with their period; the
    states are those of the continuous part, then the discrete ones.

    Args:
        loop: A :class:`~drake_manip.loops.ControlLoop` or any Diagram with one MultibodyPlant.
        at: The operating point (see :func:`operating_context`).
        pade: Replace every ``DiscreteTimeDelay`` by a Pade approximation of
            this order of its delay (None: the delay line exactly, in discrete time).

    Returns:
        The ``control.StateSpace``.

    Example:
        >>> loop = build_one_dof_loop(controller="servo", omega=10.0, zeta=0.7)
        >>> control.poles(closed_loop(loop))  # -7 +- 7.14j
    """
    model, _ = _model(loop, at, pade, False)
    return model.ss


def _check_pade(pade):
    if pade is None:
        return None
    if isinstance(pade, bool) or not isinstance(pade, (int, np.integer)) or pade < 1:
        raise ValueError(f"pade must be None or a positive integer order, got {pade!r}")
    return int(pade)


def _model(loop, at, pade, cut, break_at=None, channel=None):
    diagram = _diagram_of(loop)
    pade = _check_pade(pade)
    context = operating_context(loop, at)
    blocks, connections, exported = _blocks(diagram, context, pade)
    breaks = []
    if cut:
        if break_at is None:
            system = find_plant(loop)
            port = system.get_actuation_input_port()
            if (system, int(port.get_index())) not in connections:
                port = system.get_applied_generalized_force_input_port()
            if (system, int(port.get_index())) not in connections:
                raise ValueError("the plant's actuation is not connected; name the connection "
                                 "with break_at")
            index, size = int(port.get_index()), port.size()
        else:
            system, index, size = _resolve_break(blocks, break_at)
            if (system, index) not in connections:
                raise ValueError(f"break_at {break_at!r} is not fed by another subsystem")
        if channel is None:
            chans = range(size)
        else:
            if isinstance(channel, bool) or not isinstance(channel, (int, np.integer)) \
                    or not 0 <= channel < size:
                raise ValueError(f"channel must be an integer in [0, {size}), got {channel!r}")
            chans = [int(channel)]
        breaks = [(system, index, k) for k in chans]
    return _assemble(diagram, blocks, connections, exported, breaks), breaks


def loop_transfer(loop, break_at=None, *, at=None, channel: int | None = None,
                  pade: int | None = None):
    """The open-loop transfer L at a connection, negative-feedback convention.

    The connection into ``break_at`` is cut: a signal w is injected there and
    the signal that fed it comes back as -L w, so that closing w = -(-L w)
    restores the loop and ``control.stability_margins(L)`` gives the gain,
    phase and delay margins of that loop.  For the unit mass under PD,
    L(s) = (k'_v s + k'_p) / s^2.  With ``channel`` only that component is cut,
    the other channels stay closed (loop-at-a-time margins of a multi-joint
    loop).  In a discrete-time loop w is held over each period.

    Args:
        loop: A :class:`~drake_manip.loops.ControlLoop` or a Diagram.
        break_at: ``(subsystem name, input port name)`` (default: the plant's
            actuation input, or its applied generalized force when the
            actuation is not connected).
        at: The operating point (see :func:`operating_context`).
        channel: One component of the port to cut (default: all).
        pade: As :func:`closed_loop`.

    Returns:
        L as a square ``control.StateSpace`` (one input and output per cut channel).

    Raises:
        ValueError: An unknown subsystem or port, an unconnected one, a bad channel.
    """
    model, breaks = _model(loop, at, pade, True, break_at, channel)
    ss = model.ss
    n_out = ss.noutputs - len(breaks)
    n_in = ss.ninputs - len(breaks)
    G = ss[list(range(n_out, ss.noutputs)), list(range(n_in, ss.ninputs))]
    return -G
