# Orientation errors for task-space control: the rotation vector of R_WE R_WD^T, on either hemisphere.
"""Orientation error of an end effector with respect to a desired orientation.

The orientation part of an operational-space servo (7.85) needs an error
e_o that vanishes when the end effector's orientation R_WE equals the desired
R_WD and that behaves like a position error for small errors.  drake_manip
uses the rotation vector (the logarithm) of the relative rotation

.. math::  R_{err} = R_{WE} R_{WD}^T = \\exp([e_o]_\\times), \\qquad e_o = \\theta\\,\\hat k_W,

the rotation, expressed in the world frame, that carries the desired
orientation onto the actual one, with angle theta in [0, pi].  It is computed
from the unit quaternion of R_err, whose sign is chosen with a non-negative
scalar part, so that q and -q (the two quaternions of one orientation, one on
each hemisphere) give the same error.  Because only the relative rotation
enters, the error stays small and continuous while the orientations
themselves pass through 180 degrees about any axis (no angle wrap, unlike
differences of Euler or roll-pitch-yaw angles).  Exactly at a relative
rotation of 180 degrees the two shortest rotations +pi k and -pi k are
equally valid; the error then has magnitude pi along the axis of the
quaternion Drake returns.

Its rate is the angular-velocity error w_WE - w_WD to first order, so the
servo's damping acts on the angular-velocity error.

Every function works on float and AutoDiffXd arrays (for ``Linearize``).
Quaternions are (w, x, y, z) arrays or Drake ``Quaternion`` objects.
"""

from __future__ import annotations

import math

import numpy as np
from pydrake.math import RotationMatrix_, atan2

__all__ = [
    "orientation_error",
    "quaternion_error",
    "relative_rotation_vector",
    "rotation_vector_from_quaternion",
]

# Below this |q.xyz| the series 2 v / w (1 - |v|^2 / (3 w^2)) replaces 2 atan2(|v|, w) v / |v|.
_SMALL = 1e-7


def _value(x) -> float:
    return x.value() if hasattr(x, "value") else float(x)


def _rotation_vector_gain(w: float, s2: float) -> float:
    """k with theta u = k (x, y, z) for a quaternion (w >= 0, |xyz|^2 = s2)."""
    s = math.sqrt(s2)
    if s > _SMALL:
        return 2.0 * math.atan2(s, w) / s
    return (2.0 / w) * (1.0 - s2 / (3.0 * w * w))


def _rotation_vector_floats(w: float, x: float, y: float, z: float) -> tuple:
    """:func:`rotation_vector_from_quaternion` on Python floats, as a tuple of three floats."""
    if w < 0.0:
        w, x, y, z = -w, -x, -y, -z
    k = _rotation_vector_gain(w, x * x + y * y + z * z)
    return (k * x, k * y, k * z)


def _offset_rotation_vector_floats(R, q_WD) -> tuple:
    """Rotation vector of R_WE R_WD^T on Python floats, as a tuple of three floats.

    Args:
        R: R_WE as three rows of Python floats (extra columns are ignored).
        q_WD: The unit quaternion (w, x, y, z) of R_WD, Python floats.

    The quaternion of R_WE comes from Shepperd's method (the largest of
    1 + tr R and 1 + 2 R_ii - tr R gives the component computed by a square
    root, so no division is by a small number), then the relative
    quaternion q_WE q_WD^-1 is brought to w >= 0 and mapped to theta k as in
    :func:`rotation_vector_from_quaternion`; one function, no numpy.
    """
    (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = R[0][:3], R[1][:3], R[2][:3]
    tr = r00 + r11 + r22
    if tr >= r00 and tr >= r11 and tr >= r22:
        s = 2.0 * math.sqrt(1.0 + tr)
        w1, x1, y1, z1 = 0.25 * s, (r21 - r12) / s, (r02 - r20) / s, (r10 - r01) / s
    elif r00 >= r11 and r00 >= r22:
        s = 2.0 * math.sqrt(1.0 + 2.0 * r00 - tr)
        w1, x1, y1, z1 = (r21 - r12) / s, 0.25 * s, (r01 + r10) / s, (r02 + r20) / s
    elif r11 >= r22:
        s = 2.0 * math.sqrt(1.0 + 2.0 * r11 - tr)
        w1, x1, y1, z1 = (r02 - r20) / s, (r01 + r10) / s, 0.25 * s, (r12 + r21) / s
    else:
        s = 2.0 * math.sqrt(1.0 + 2.0 * r22 - tr)
        w1, x1, y1, z1 = (r10 - r01) / s, (r02 + r20) / s, (r12 + r21) / s, 0.25 * s
    w2, x2, y2, z2 = q_WD
    w = w1 * w2 + x1 * x2 + y1 * y2 + z1 * z2
    x = w2 * x1 - w1 * x2 - (y1 * z2 - z1 * y2)
    y = w2 * y1 - w1 * y2 - (z1 * x2 - x1 * z2)
    z = w2 * z1 - w1 * z2 - (x1 * y2 - y1 * x2)
    if w < 0.0:
        w, x, y, z = -w, -x, -y, -z
    s2 = x * x + y * y + z * z
    s = math.sqrt(s2)
    k = 2.0 * math.atan2(s, w) / s if s > _SMALL else (2.0 / w) * (1.0 - s2 / (3.0 * w * w))
    return (k * x, k * y, k * z)


def rotation_vector_from_quaternion(w, xyz) -> np.ndarray:
    """The rotation vector theta k of the unit quaternion (w, xyz), theta in [0, pi].

    The quaternion is first brought to the hemisphere w >= 0, so (w, xyz) and
    (-w, -xyz) give the same vector.

    Args:
        w: Scalar part (float or AutoDiffXd).
        xyz: Vector part, length 3.

    Returns:
        The rotation vector, length 3, of the same scalar type.
    """
    x, y, z = xyz[0], xyz[1], xyz[2]
    if isinstance(w, float) and isinstance(x, float):
        return np.array(_rotation_vector_floats(w, x, y, z))
    if _value(w) < 0.0:
        w, x, y, z = -w, -x, -y, -z
    s2 = x * x + y * y + z * z
    if isinstance(s2, float):
        k = _rotation_vector_gain(w, s2)
        return np.array([k * x, k * y, k * z])
    if math.sqrt(_value(s2)) > _SMALL:
        s = np.sqrt(s2)
        k = 2.0 * atan2(s, w) / s
    else:
        # theta = 2 atan2(s, w): its series in s keeps the derivative exact at zero error.
        k = (2.0 / w) * (1.0 - s2 / (3.0 * w * w))
    return np.array([k * x, k * y, k * z])


def relative_rotation_vector(q_WE, q_WD) -> np.ndarray:
    """Rotation vector of q_WE * conj(q_WD), i.e. of R_WE R_WD^T, for unit quaternions.

    Args:
        q_WE: (w, x, y, z) of the actual orientation (unit norm).
        q_WD: (w, x, y, z) of the desired orientation (unit norm).

    Returns:
        e_o (world frame), length 3; the same for either sign of either quaternion.
    """
    w1, x1, y1, z1 = q_WE[0], q_WE[1], q_WE[2], q_WE[3]
    w2, x2, y2, z2 = q_WD[0], q_WD[1], q_WD[2], q_WD[3]
    w = w1 * w2 + x1 * x2 + y1 * y2 + z1 * z2
    ex = w2 * x1 - w1 * x2 - (y1 * z2 - z1 * y2)
    ey = w2 * y1 - w1 * y2 - (z1 * x2 - x1 * z2)
    ez = w2 * z1 - w1 * z2 - (x1 * y2 - y1 * x2)
    return rotation_vector_from_quaternion(w, (ex, ey, ez))


def quaternion_wxyz(quaternion) -> np.ndarray:
    """(w, x, y, z) array of a ``quaternion``: a Drake ``Quaternion`` or a length-4 sequence."""
    if hasattr(quaternion, "wxyz"):
        return np.asarray(quaternion.wxyz())
    q = np.asarray(quaternion)
    if q.shape != (4,):
        raise ValueError(f"quaternion must have 4 entries (w, x, y, z), got shape {q.shape}")
    return q


def orientation_error(R_WD, R_WE) -> np.ndarray:
    """Rotation vector e_o of R_WE R_WD^T, expressed in the world frame.

    Args:
        R_WD: Desired orientation: a ``RotationMatrix`` or a 3x3 array.
        R_WE: Actual orientation: a ``RotationMatrix`` or a 3x3 array.

    Returns:
        e_o = theta k_W, length 3: zero when R_WE = R_WD; for a rotation of
        the end effector by a small angle phi about the world axis k away from
        R_WD, e_o = phi k.
    """
    A = R_WD.matrix() if hasattr(R_WD, "matrix") else np.asarray(R_WD)
    B = R_WE.matrix() if hasattr(R_WE, "matrix") else np.asarray(R_WE)
    T = type(A.flat[0]) if A.dtype == object else (type(B.flat[0]) if B.dtype == object else float)
    R_err = B @ A.T
    if T is float:
        q = RotationMatrix_[float](np.asarray(R_err, dtype=float)).ToQuaternion()
    else:
        q = RotationMatrix_[T](R_err).ToQuaternion()
    return rotation_vector_from_quaternion(q.w(), q.xyz())


def quaternion_error(q_WD, q_WE) -> np.ndarray:
    """Rotation vector e_o of q_WE q_WD^-1 (world frame), from quaternions.

    Neither quaternion needs to be on a particular hemisphere: q and -q give
    the same error.  They are normalized first.

    Args:
        q_WD: Desired orientation, (w, x, y, z) or a ``Quaternion``.
        q_WE: Actual orientation, (w, x, y, z) or a ``Quaternion``.

    Returns:
        e_o, length 3, as :func:`orientation_error`.
    """
    a = quaternion_wxyz(q_WD)
    b = quaternion_wxyz(q_WE)
    return relative_rotation_vector(b / np.sqrt(b @ b), a / np.sqrt(a @ a))
