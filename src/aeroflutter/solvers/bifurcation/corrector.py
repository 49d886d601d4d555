"""The chord (Shamanskii) corrector of a bordered system, for the pseudo-arclength steps and
the bound points of :func:`~.continuation.continue_hopf`: the curve's augmented system
R(y) = 0 (3n + 2 equations in 3n + 3 unknowns, :meth:`HopfProblem._aug <.problem.HopfProblem._aug>`
with two free parameters) and one border row, wt.y = target.

:class:`_Bordered` holds the evaluations bound to preallocated buffers, :func:`_chord_correct`
the loop (in Python, or in one call of the compiled chord driver of
:func:`aeroflutter.newton_driver.chord_driver` on the compiled path), :func:`_corrected` the
result of an exit code for both, :func:`_bordered_tangent` the tangent from the LU.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ._linalg import _RCOND_MIN, _getrf, _getrs
from .location import _HALVINGS, _STAGNATION
from ...newton_driver import (CONVERGED, DIVERGED, MAX_ITER, NONFINITE_CORRECTION,
                              NONFINITE_START, NONFINITE_STEP, SINGULAR, STAGNATED)
from ...kernels import is_compiled
from .problem import _Evaluator

_CHORD_RATIO = 0.25    # residual contraction above which the chord corrector refreshes J
# The products of two vectors on the hot paths are ``a.dot(b)``, not ``a @ b``: the same BLAS
# dot (the same value), without matmul's generalized-ufunc dispatch, which costs about as
# much again as the dot of a few dozen values.


class _Bordered:
    """The augmented system of a curve at fixed (p, c), with its arclength-bordered Jacobian.

    ``M`` is the (N, N) Fortran-ordered bordered matrix [J(y); w^T]: :meth:`jacobian` writes
    J(y) into its first N - 1 rows, the caller writes the border row w. ``rhs`` is the (N,)
    bordered residual [R(y); g]: both evaluations write R(y) into ``rhs[:-1]`` (the view
    ``r``), the caller writes the border row's residual g into ``rhs[-1]``, and ``rhs`` is the
    right-hand side of the corrector's back-substitution as it stands (no copy). Both CasADi
    functions (residual and Jacobian, residual alone) are bound once, through CasADi's buffer
    interface, to these preallocated arrays, so an evaluation costs the CasADi call and one
    copy of y. The residual returned is ``r``, overwritten by the next evaluation: use it
    before evaluating again.

    On CasADi's virtual machine the Jacobian comes from the function with J sparse
    (``resjac.sparse_function()``: its 491 nonzeros on model B's full system instead of
    the 2550 entries of the dense one, 6028 -> 3968 virtual-machine instructions, the same
    expressions, so the same values), scattered into ``M[:-1]`` over zeros; a compiled
    kernel keeps the dense J (no second compilation).
    """

    def __init__(self, resjac: _Evaluator, p, c, driver=None):
        self.driver = driver
        funs = (driver.function(), driver.residual_function()) if driver else (None, None)
        if None in funs:    # (the driver's library holds both functions, compiled)
            funs = resjac.fun, resjac.residual_function()
        self._fun_rj, self._fun_r = funs
        N = self._fun_rj.size1_in(0)
        self.N = N
        self.M = np.zeros((N, N), order="F")
        self.rhs = np.zeros(N)
        self.r = self.rhs[:-1]              # R(y) of the last evaluation (a view of rhs)
        self._y = np.zeros(N)
        self._p = np.array(p, dtype=float)
        self._c = np.array(c, dtype=float)
        self.data = np.concatenate([self._p, self._c])     # the driver's data inputs (p, c)
        self._keep = []                     # the FunctionBuffer objects must stay alive
        self.start_tangent = None           # (key, t) of continue_hopf's last start here
        self._call_r = self._bind(self._fun_r, (self.r,))
        self._nz = None
        if driver is None and not is_compiled(self._fun_rj):
            fun = resjac.sparse_function()
            rows, cols = fun.sparsity_out(1).get_triplet()
            self._nz = np.empty(len(rows))      # J's nonzeros, column by column
            self._at = np.asarray(cols, dtype=np.intp) * N + np.asarray(rows, dtype=np.intp)
            self._flat = self.M.reshape(-1, order="F")      # a view of M in memory order
            self._call_rj = self._bind(fun, (self.r, self._nz))
        else:
            self._jt = np.empty((N, N - 1))     # J^T in C order = J in CasADi's column order
            self._call_rj = self._bind(self._fun_rj, (self.r, self._jt))

    def _bind(self, fun, outs):
        buf, call = fun.buffer()
        for i, a in enumerate((self._y, self._p, self._c)):
            buf.set_arg(i, memoryview(a))
        for i, a in enumerate(outs):
            buf.set_res(i, memoryview(a))
        self._keep.append(buf)
        return call

    def set_c(self, c):
        """New normalisation vector c (2n,)."""
        self._c[:] = c
        self.data[self._p.size:] = c

    @classmethod
    def take(cls, resjac: _Evaluator, p, c, driver=None) -> "_Bordered":
        """A :class:`_Bordered` of ``resjac`` at (p, c): one its last user gave back
        (:meth:`give_back`) or a new one. Binding the buffers costs about as much as a step's
        corrector on the virtual machine, and a continuation needs them for its whole run
        only; the pool is a list on ``resjac`` per driver (``list.pop`` and ``append`` are
        atomic, so threads continuing curves of one problem each get their own)."""
        pool = resjac.__dict__.setdefault("_bordered_pool", {}).setdefault(driver, [])
        try:
            bs = pool.pop()
        except IndexError:
            return cls(resjac, p, c, driver)
        bs._p[:] = p
        bs.data[:bs._p.size] = p
        bs.set_c(c)
        return bs

    def give_back(self, resjac: _Evaluator):
        """Return this to the pool of :meth:`take` (its user no longer touches it)."""
        resjac.__dict__.setdefault("_bordered_pool", {}).setdefault(self.driver, []).append(self)

    def residual(self, y) -> np.ndarray:
        """(N - 1,) augmented residual at y (without the arclength row), in ``r``."""
        self._y[:] = y
        self._call_r()
        return self.r

    def jacobian(self, y) -> np.ndarray:
        """Residual at y, as :meth:`residual`; J(y) goes into ``M[:-1]``."""
        self._y[:] = y
        self._call_rj()
        if self._nz is None:
            self.M[:-1] = self._jt.T
        else:                   # (an LU in place has filled M's zeros)
            self.M[:-1] = 0.0
            self._flat[self._at] = self._nz
        return self.r


def _factor(M: np.ndarray, overwrite: bool = True):
    """LU of M (LAPACK dgetrf) as (lu, piv, pivot ratio); lu None if singular or non-finite.

    With ``overwrite`` (M Fortran-ordered, as :attr:`_Bordered.M`) the factors overwrite M
    and ``lu`` is M itself (no copy of M, no new array): the caller writes M anew before
    the next factorisation, and uses ``lu`` only until then.
    Same singularity test as :func:`_lu_solve` (pivot ratio <= ``_RCOND_MIN``; NaN fails it).
    The smallest and largest pivot moduli are the ends of the sorted moduli (one NumPy call
    for both: the same two values as ``min`` and ``max``; a NaN sorts last and fails the test).
    """
    lu, piv, info = _getrf(M, overwrite_a=overwrite)
    if info > 0:
        return None, None, 0.0
    u = np.abs(lu.diagonal())
    u.sort()
    umax = u[-1]
    ratio = float(u[0] / umax) if umax > 0 else 0.0
    if not ratio > _RCOND_MIN:
        return None, None, ratio
    return lu, piv, ratio


class _Corrected(NamedTuple):
    """Outcome of :func:`_chord_correct`; ``message`` is written when asked for (a
    continuation reads it only where a step fails)."""

    y: np.ndarray                # last iterate
    hist: tuple                  # residual 2-norm at every iterate, the predictor first
    iters: int                   # corrections taken
    status: str                  # as HopfPoint.status
    code: int                    # the exit code (aeroflutter.newton_driver's codes)
    lu: np.ndarray | None        # LU factors of [J(y_lu); wt^T] last used (None: singular);
    piv: np.ndarray | None       # on the Python loop these are _Bordered.M, overwritten by
    y_lu: np.ndarray             # its next factorisation. y_lu: where that J was evaluated
    refreshes: int               # Jacobian evaluations after the predictor's
    rcond: float                 # pivot ratio of the last LU
    tol: float
    max_iter: int
    # bounds in exact arithmetic (the triangle inequality; inf where unknown, as from the
    # compiled driver): |y - y_pred| <= moved, |y - y_lu| <= moved_lu, |y| <= reach (2-norms)
    moved: float = math.inf
    moved_lu: float = math.inf
    reach: float = math.inf

    @property
    def message(self) -> str:
        it, res, tol = self.iters, self.hist[-1], self.tol
        code = self.code
        if code == CONVERGED:
            return (f"converged in {it} iterations ({self.refreshes} Jacobian refreshes), "
                    f"residual {res:.3g} <= tol {tol:.3g}")
        if code == SINGULAR:
            return (f"augmented Jacobian singular at iteration {it} (LU pivot ratio "
                    f"{self.rcond:.2g})")
        if code == NONFINITE_CORRECTION:
            return f"non-finite correction at iteration {it}"
        return {
            NONFINITE_START: "non-finite residual at the predictor",
            NONFINITE_STEP: f"non-finite residual along the corrector step at iteration {it}",
            DIVERGED: f"corrector diverged (residual {res:.3g} at iteration {it})",
            STAGNATED: f"corrector stagnated at residual {res:.3g} > tol {tol:.3g} (round-off "
                       f"floor?)",
            MAX_ITER: f"no convergence in {self.max_iter} iterations (residual {res:.3g} > "
                      f"tol {tol:.3g})",
        }.get(code, "")


def _bordered_norm(r, g) -> float:
    """sqrt(|r|^2 + g^2); inf (not an overflow warning) when a trial step's residual is
    beyond the float range: the callers halve such a step.

    ``np.vdot(r, r)`` is the BLAS dot of ``r @ r`` (the same value) without NumPy's
    floating-point error check, which would warn on the overflow (cheaper than an
    ``np.errstate`` block around ``r @ r``, on the corrector's every iteration).
    """
    return math.sqrt(float(_vdot(r, r)) + g * g)


# np.vdot's C function without the Python-level dispatcher of NumPy's __array_function__
# protocol (the same function, on the corrector's every iteration)
_vdot = getattr(np.vdot, "_implementation", np.vdot)

_STATUS = {CONVERGED: "converged", SINGULAR: "singular", NONFINITE_CORRECTION: "singular"}


def _corrected(code, y, hist, it, refreshes, rcond, lu, piv, y_lu, tol, max_iter,
               moved=math.inf, moved_lu=math.inf, reach=math.inf):
    """The :class:`_Corrected` of an exit ``code`` of the chord loop (the codes of
    :mod:`aeroflutter.newton_driver`), for the Python loop and the compiled one alike."""
    if code == SINGULAR or code == NONFINITE_START:
        lu = piv = None
    return _Corrected(y, tuple(hist), it, _STATUS.get(code, "not-converged"), code, lu, piv,
                      y_lu, refreshes, rcond, tol, max_iter, moved, moved_lu, reach)


def _chord_correct(bs: _Bordered, y_pred, wt, target, tol, max_iter, diverge=1e3,
                   fix=None) -> _Corrected:
    """Chord (Shamanskii) corrector of a bordered system.

    Solves R(y) = 0, wt.y = target from the predictor ``y_pred`` (a pseudo-arclength step
    from y_k: wt = W t, target = wt.y_k + h; a point on a bound: wt = e_k, target the bound,
    with ``fix = k``: the k-th unknown is held at ``target`` exactly, so the row's residual
    is zero, as for Newton's method in the other unknowns). The bordered matrix [J; wt^T] is
    evaluated and factorised at the predictor and reused: an iteration costs one
    residual-only evaluation and one back-substitution (dgetrs). The Jacobian and its LU are
    refreshed at the current iterate when the residual does not contract by
    ``_CHORD_RATIO``, or when at the observed rate the remaining iterations cannot reach
    ``tol``; after a refresh the iteration is a Newton step. Convergence is tested on the
    true residual 2-norm of the full bordered system (R and the border row), never on the
    update size, with :func:`_newton`'s guards: halving a step only when it gives
    non-finite values, divergence by ``diverge``, stagnation at round-off, "singular" for a
    singular (or non-finite) bordered Jacobian at the predictor or a refresh.
    ``iters`` counts the corrections (back-substitutions), bounded by ``max_iter``.

    Where ``bs`` has a compiled chord driver (:func:`aeroflutter.newton_driver.chord_driver`:
    the compiled path) the whole loop is one call of it, test for test the loop below; the
    LU there is the driver's (unblocked, LAPACK dgetf2's algorithm), so the two paths agree
    to rounding.
    """
    if bs.driver is not None:
        y, hist, it, code, refreshes, rcond, lu, piv, y_lu = bs.driver(
            y_pred, bs.data, wt, target, tol, max_iter, diverge, fix, _RCOND_MIN, _HALVINGS,
            _STAGNATION, _CHORD_RATIO)
        return _corrected(code, y, hist, it, refreshes, rcond, lu, piv, y_lu, tol, max_iter)
    M, rhs, r = bs.M, bs.rhs, bs.r
    if fix is not None:
        y_pred = y_pred.copy()
        y_pred[fix] = target
    y = y_lu = y_pred
    bs.jacobian(y)
    M[-1] = wt
    g = rhs[-1] = float(wt.dot(y)) - target
    res = _bordered_norm(r, g)
    if not math.isfinite(res):
        return _corrected(NONFINITE_START, y, (float("inf"),), 0, 0, 0.0, None, None, y_lu,
                          tol, max_iter)
    hist = [res]
    lu, piv, rcond = _factor(M)
    if lu is None:
        return _corrected(SINGULAR, y, hist, 0, 0, rcond, None, None, y_lu, tol, max_iter)
    diverged = diverge * max(res, tol)
    # the stagnation test |step d| <= 4 eps (1 + |y|) needs |y| only where |step d| is at most
    # 4 eps (1 + y_bound), y_bound = |y_pred| + the step lengths so far >= |y| (the triangle
    # inequality; holding the fixed unknown only shortens a step): the same decisions
    y_bound = math.sqrt(float(y.dot(y)))
    moved = moved_lu = 0.0      # the step lengths since the predictor, since the last refresh
    refreshes = 0
    it = 0
    code = MAX_ITER
    while True:
        if res <= tol:
            code = CONVERGED
            break
        if it == max_iter:
            break
        d, _info = _getrs(lu, piv, rhs)     # rhs = [R(y); g] as the last evaluation left it
        dd = float(d.dot(d))
        if not math.isfinite(dd):
            code = NONFINITE_CORRECTION
            break
        step = 1.0
        for _ in range(_HALVINGS):
            y_try = y - d if step == 1.0 else y - step * d
            if fix is not None:
                y_try[fix] = target
            bs.residual(y_try)
            g = rhs[-1] = float(wt.dot(y_try)) - target
            res_try = math.sqrt(float(_vdot(r, r)) + g * g)     # _bordered_norm(r, g)
            if math.isfinite(res_try):
                break
            step *= 0.5
        else:
            code = NONFINITE_STEP
            break
        y = y_try
        it += 1
        hist.append(res_try)
        if res_try > diverged:
            code = DIVERGED
            break
        size = step * math.sqrt(dd)
        y_bound += size
        moved += size
        moved_lu += size
        if res_try > tol and size <= _STAGNATION * (1 + y_bound) \
                and size <= _STAGNATION * (1 + math.sqrt(float(y.dot(y)))):
            code = STAGNATED
            break
        rate, res = res_try / res, res_try
        if res > tol and it < max_iter and (
                rate > _CHORD_RATIO
                or math.log(tol / res) / math.log(rate) > max_iter - it):
            bs.jacobian(y)
            M[-1] = wt
            y_lu = y
            moved_lu = 0.0
            refreshes += 1
            lu, piv, rcond = _factor(M)
            if lu is None:
                code = SINGULAR
                break
    return _corrected(code, y, hist, it, refreshes, rcond, lu, piv, y_lu, tol, max_iter, moved,
                      moved_lu, y_bound)


def _bordered_tangent(lu, piv, wnorm, N, e_last=None):
    """Unit (W-norm) solution of [J; w^T] t = e_N from LU factors, or None (non-finite/zero);
    ``e_last`` is e_N if the caller has it (it is not overwritten)."""
    if e_last is None:
        e_last = np.zeros(N)
        e_last[-1] = 1.0
    t, info = _getrs(lu, piv, e_last)
    nt = wnorm(t) if info == 0 else float("nan")
    if not (nt > 0 and math.isfinite(nt)):
        return None
    return t / nt
