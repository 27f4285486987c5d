# Joining linearized subsystems along a Diagram's connections, continuous, sampled or both.
"""The interconnection of linearized blocks into one ``control.StateSpace``.

Each block is (A, B, C, D) of one subsystem with its connected inputs and used
outputs; the connections say which output feeds which input.  With
u = M y + E r (r: the exogenous inputs and the cut connections' injections),
the continuous part closes as

    y = (I - D M)^-1 (C x + D E r),  x' = A x + B (M y + E r).

With a discrete part of period T the continuous part is closed on its own,
discretized by a zero-order hold, and joined to the discrete blocks in the
order Drake's Simulator runs them: the updates at t_k read the signals at t_k,
then the continuous part runs over [t_k, t_k + T) on the updated outputs.
"""

from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np

__all__ = []


def _signal_name(text):
    # python-control reserves "." in signal names for "system.signal"; a middle dot reads the same.
    return text.replace(".", "\u00b7")


def _port_label(system, port):
    return _signal_name(f"{system.get_name()}:{port.get_name()}")


class _Assembly:
    """Index bookkeeping: every scalar input and output of the blocks, by (system, port, k)."""

    def __init__(self, blocks):
        self.blocks = blocks
        self.out_index, self.in_index = {}, {}
        self.out_names, self.in_names = [], []
        for b in blocks:
            for j, size in b.outputs:
                for k in range(size):
                    self.out_index[(b.system, j, k)] = len(self.out_names)
                    self.out_names.append(f"{_port_label(b.system, b.system.get_output_port(j))}[{k}]")
            for i, size in b.inputs:
                for k in range(size):
                    self.in_index[(b.system, i, k)] = len(self.in_names)
                    self.in_names.append(f"{_port_label(b.system, b.system.get_input_port(i))}[{k}]")


def _block_diag(mats, rows, cols):
    out = np.zeros((sum(rows), sum(cols)))
    r = c = 0
    for m, nr, nc in zip(mats, rows, cols):
        out[r:r + nr, c:c + nc] = m
        r, c = r + nr, c + nc
    return out


def _stack(blocks):
    """Block-diagonal (A, B, C, D) of ``blocks`` and their input/output offsets."""
    A = _block_diag([b.A for b in blocks], [b.A.shape[0] for b in blocks], [b.A.shape[0] for b in blocks])
    B = _block_diag([b.B for b in blocks], [b.A.shape[0] for b in blocks], [b.B.shape[1] for b in blocks])
    C = _block_diag([b.C for b in blocks], [b.C.shape[0] for b in blocks], [b.A.shape[0] for b in blocks])
    D = _block_diag([b.D for b in blocks], [b.C.shape[0] for b in blocks], [b.B.shape[1] for b in blocks])
    return A, B, C, D


@dataclass
class _Model:
    ss: object
    states: list


def _assemble(diagram, blocks, connections, exported, breaks):
    """The joined model. ``breaks``: [(system, port index, k)] scalar inputs cut open."""
    src_blocks = [b for b in blocks if b.source]
    cont = [b for b in blocks if not b.source and b.period == 0.0]
    disc = [b for b in blocks if not b.source and b.period > 0.0]
    periods = sorted({b.period for b in disc})
    if len(periods) > 1:
        raise ValueError(f"the loop's sampled parts run at different periods {periods}; "
                         "analysis needs one period")
    T = periods[0] if periods else 0.0
    parts = cont + disc
    asm = _Assembly(parts)
    # Exogenous inputs r: the source outputs, the Diagram's exported inputs, then the cuts.
    r_names, r_of = [], {}
    for b in src_blocks:
        for j, size in b.outputs:
            for k in range(size):
                r_of[(b.system, j, k)] = len(r_names)
                r_names.append(f"{_port_label(b.system, b.system.get_output_port(j))}[{k}]")
    for k_in in sorted(set(exported.values())):
        port = diagram.get_input_port(k_in)
        for k in range(port.size()):
            r_of[("exported", k_in, k)] = len(r_names)
            r_names.append(_signal_name(f"{port.get_name()}[{k}]"))
    cut_r = {}
    for (system, i, k) in breaks:
        cut_r[(system, i, k)] = len(r_names)
        r_names.append(f"{_port_label(system, system.get_input_port(i))}[{k}] (cut)")
    nu, ny, nr = len(asm.in_names), len(asm.out_names), len(r_names)
    M, E = np.zeros((nu, ny)), np.zeros((nu, nr))
    R = np.zeros((len(breaks), ny))  # the returned signal at each cut
    for b in parts:
        for i, size in b.inputs:
            for k in range(size):
                row = asm.in_index[(b.system, i, k)]
                key = (b.system, i)
                if key in exported:
                    E[row, r_of[("exported", exported[key], k)]] = 1.0
                    continue
                src, si = connections[key]
                if (src, int(si), k) in r_of:
                    feed_r, feed_y = r_of[(src, int(si), k)], None
                else:
                    feed_r, feed_y = None, asm.out_index[(src, int(si), k)]
                if (b.system, i, k) in cut_r:
                    E[row, cut_r[(b.system, i, k)]] = 1.0
                    if feed_y is not None:
                        R[breaks.index((b.system, i, k)), feed_y] = 1.0
                elif feed_y is not None:
                    M[row, feed_y] = 1.0
                else:
                    E[row, feed_r] = 1.0
    # Index sets of the continuous and discrete parts' signals.
    nxc = sum(b.A.shape[0] for b in cont)
    yc = np.arange(sum(b.C.shape[0] for b in cont))
    uc = np.arange(sum(b.B.shape[1] for b in cont))
    ys = np.arange(len(yc), ny)
    us = np.arange(len(uc), nu)
    Ac, Bc, Cc, Dc = _stack(cont)
    if not disc:
        A, B, C, D = _close(Ac, Bc, Cc, Dc, M, E)
        D_ret = R @ D
        C_ret = R @ C
        ss = _named_ss(A, B, np.vstack([C, C_ret]), np.vstack([D, D_ret]), 0.0, r_names,
                       asm.out_names, breaks, parts)
        return _Model(ss, _state_names(parts))
    # Continuous part closed on its own, inputs: its signals from outside it (discrete, exogenous).
    Mcc, Mcd = M[np.ix_(uc, yc)], M[np.ix_(uc, ys)]
    Mdc, Mdd = M[np.ix_(us, yc)], M[np.ix_(us, ys)]
    Ec, Ed = E[uc], E[us]
    nys = len(ys)
    Acl, Bcl, Ccl, Dcl = _close(Ac, Bc, Cc, Dc, Mcc, np.hstack([Mcd, Ec]))
    zoh = control.sample_system(control.ss(Acl, Bcl, Ccl, Dcl), T, "zoh") if nxc else None
    Ad, Bd = (np.asarray(zoh.A), np.asarray(zoh.B)) if nxc else (np.zeros((0, 0)), np.zeros((0, Bcl.shape[1])))
    Bd_s, Bd_r = Bd[:, :nys], Bd[:, nys:]
    Dcl_s, Dcl_r = Dcl[:, :nys], Dcl[:, nys:]
    As, Bs, Cs, Ds = _stack(disc)
    if np.any(Ds):
        raise ValueError("a sampled subsystem with direct feedthrough cannot be analyzed")
    nxs = As.shape[0]
    # At t_k: y_s = Cs s, y_c = Ccl xc + Dcl (y_s, r); the updates read them.
    Yc_x, Yc_s, Yc_r = Ccl, Dcl_s @ Cs, Dcl_r
    V_x, V_s, V_r = Mdc @ Yc_x, Mdc @ Yc_s + Mdd @ Cs, Mdc @ Yc_r + Ed
    S_x, S_s, S_r = Bs @ V_x, As + Bs @ V_s, Bs @ V_r  # s+ = A s + B v
    # Over [t_k, t_k + T) the continuous part runs on the updated outputs Cs s+.
    Xc_x = Ad + Bd_s @ Cs @ S_x
    Xc_s = Bd_s @ Cs @ S_s
    Xc_r = Bd_s @ Cs @ S_r + Bd_r
    A = np.block([[Xc_x, Xc_s], [S_x, S_s]])
    B = np.vstack([Xc_r, S_r])
    C_all = np.zeros((ny, nxc + nxs))
    D_all = np.zeros((ny, nr))
    C_all[yc] = np.hstack([Yc_x, Yc_s])
    D_all[yc] = Yc_r
    C_all[ys] = np.hstack([np.zeros((nys, nxc)), Cs])
    # The returned signal at a cut is the value held over the interval: updated outputs.
    post_c = np.hstack([Ccl + Dcl_s @ Cs @ S_x, Dcl_s @ Cs @ S_s])
    post_c_r = Dcl_s @ Cs @ S_r + Dcl_r
    post = np.zeros((ny, nxc + nxs))
    post_r = np.zeros((ny, nr))
    post[yc], post_r[yc] = post_c, post_c_r
    post[ys] = Cs @ np.hstack([S_x, S_s])
    post_r[ys] = Cs @ S_r
    C_ret, D_ret = R @ post, R @ post_r
    ss = _named_ss(A, B, np.vstack([C_all, C_ret]), np.vstack([D_all, D_ret]), T, r_names,
                   asm.out_names, breaks, parts)
    return _Model(ss, _state_names(cont) + _state_names(disc))


def _close(A, B, C, D, M, E):
    """x' = A x + B u, y = C x + D u with u = M y + E w, as a system from w to y."""
    ny = C.shape[0]
    F = np.linalg.solve(np.eye(ny) - D @ M, np.eye(ny)) if ny else np.zeros((0, 0))
    Cy = F @ C
    Dy = F @ D @ E
    return A + B @ M @ Cy, B @ (M @ Dy + E), Cy, Dy


def _state_names(blocks):
    return [n for b in blocks for n in b.names]


def _named_ss(A, B, C, D, dt, inputs, outputs, breaks, parts):
    ret = [f"{_port_label(s, s.get_input_port(i))}[{k}] (returned)" for s, i, k in breaks]
    names = list(outputs) + ret
    return control.ss(A, B, C, D, dt, inputs=list(inputs), outputs=names,
                      states=[n for b in parts for n in b.names] or None)
