# Small dense solves for the controllers' inner loops: numpy's LAPACK kernels without argument checks.
"""Dense linear algebra for per-step controller computations.

``solve``, ``inv`` and ``eigh`` call the generalized ufuncs that
``np.linalg.solve``, ``inv`` and ``eigh`` are built on (numpy's
``linalg._umath_linalg``, present in numpy 1.x and 2.x) when they are there,
and the public functions otherwise (benchmarks/NOTES.md says why).
Arguments must be finite float64 arrays of matching shapes; the callers
guarantee it.
"""

from __future__ import annotations

import numpy as np

__all__ = ["eigh", "inv", "solve"]

try:
    from numpy.linalg import _umath_linalg as _kernels
except ImportError:  # pragma: no cover
    _kernels = None

if _kernels is not None and all(hasattr(_kernels, name) for name in ("solve", "eigh_lo", "inv")):

    def solve(A: np.ndarray, B: np.ndarray) -> np.ndarray:
        """X with A X = B (A square, B a matrix with A's rows)."""
        return _kernels.solve(A, B)

    def eigh(A: np.ndarray):
        """(eigenvalues ascending, eigenvectors) of the symmetric matrix A (lower triangle)."""
        return _kernels.eigh_lo(A)

    def inv(A: np.ndarray) -> np.ndarray:
        """A^-1 of the square matrix A (NaN where A is exactly singular)."""
        return _kernels.inv(A)

else:  # pragma: no cover
    solve = np.linalg.solve
    eigh = np.linalg.eigh

    def inv(A: np.ndarray) -> np.ndarray:
        """A^-1 of the square matrix A (NaN where A is exactly singular)."""
        try:
            return np.linalg.inv(A)
        except np.linalg.LinAlgError:
            return np.full_like(A, np.nan)
