"""Small dense linear-algebra helpers of the Hopf core: LU solve with a pivot-ratio
singularity test, pencil eigenvalues, null vectors, eigenvector normalisation."""
from __future__ import annotations

import math

import numpy as np
import scipy.linalg as sla

EPS = np.finfo(float).eps
_RCOND_MIN = 10 * EPS      # LU pivot ratio below which a Jacobian is treated as singular
_IMAG_TOL = 1e-9           # relative |Im lambda| above which an eigenvalue is complex


def _np(dm) -> np.ndarray:
    return np.asarray(dm.full() if hasattr(dm, "full") else dm, dtype=float)


def _vec(dm) -> np.ndarray:
    return _np(dm).ravel()


def _canonical(v: np.ndarray) -> np.ndarray:
    """Unit 2-norm, the component of largest modulus real and positive.

    The norm is ``np.linalg.norm``'s own arithmetic for a complex vector (the dots of the
    real and imaginary parts), written out to skip its dispatch: the same value.
    """
    v = np.asarray(v, dtype=complex)
    vr, vi = v.real, v.imag
    nrm = math.sqrt(vr.dot(vr) + vi.dot(vi))
    if nrm == 0 or not math.isfinite(nrm):
        return v
    v = v / nrm
    k = int(np.abs(v).argmax())
    return v * (abs(v[k]) / v[k])


def _lu_solve(J: np.ndarray, r: np.ndarray):
    """Solve J d = r by LU (LAPACK dgetrf/dgetrs); returns (d, pivot ratio), d None if singular.

    The pivot ratio min|U_ii| / max|U_ii| of the partially pivoted LU is a cheap singularity
    test (a structurally singular Jacobian gives a pivot at round-off level); below
    ``_RCOND_MIN`` the matrix is treated as singular. Non-finite entries give d None.
    """
    lu, piv, info = _getrf(J)
    if info > 0:
        return None, 0.0
    u = np.abs(np.diagonal(lu))
    ratio = float(u.min() / u.max()) if u.max() > 0 else 0.0
    if not (ratio > _RCOND_MIN):
        return None, ratio
    d, _info = _getrs(lu, piv, r)
    if not np.all(np.isfinite(d)):
        return None, ratio
    return d, ratio


_getrf, _getrs = sla.lapack.dgetrf, sla.lapack.dgetrs


def _pivot_ratio(J: np.ndarray) -> float:
    """The pivot ratio of :func:`_lu_solve`'s LU of J alone (0 when a pivot is exactly zero):
    J is treated as singular unless it is above ``_RCOND_MIN`` (NaN included)."""
    lu, _piv, info = _getrf(J)
    if info > 0:
        return 0.0
    u = np.abs(np.diagonal(lu))
    return float(u.min() / u.max()) if u.max() > 0 else 0.0


#: LU pivot ratio of B above which the pencil (A, B) is solved as the standard problem B^-1 A
_B_RATIO_MIN = 1e-8


def _pencil_eig(A: np.ndarray, B: np.ndarray | None, vectors: bool = False):
    """Eigenvalues (and right eigenvectors) of the pencil (A, B); B None means identity.

    A well-conditioned B (LU pivot ratio above :data:`_B_RATIO_MIN`) is factorised and the
    standard problem B^-1 A solved (same eigenpairs, A v = lambda B v, and several times
    cheaper than the QZ algorithm); otherwise QZ (``scipy.linalg.eig(A, B)``), whose infinite
    eigenvalues the callers drop.
    """
    if B is not None:
        lu, piv, info = _getrf(B)
        u = np.abs(np.diagonal(lu))
        if info == 0 and u.max() > 0 and u.min() / u.max() > _B_RATIO_MIN:
            A = _getrs(lu, piv, A)[0]
        else:
            return sla.eig(A, B) if vectors else sla.eig(A, B, right=False)
    return np.linalg.eig(A) if vectors else np.linalg.eigvals(A)


def _null_vector(M: np.ndarray) -> tuple[np.ndarray, float]:
    """Right singular vector of the smallest singular value, and that value / largest."""
    _u, s, vh = np.linalg.svd(M)
    return vh[-1].conj(), float(s[-1] / max(s[0], np.finfo(float).tiny))
