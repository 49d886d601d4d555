"""Hopf points: Newton on the augmented Hopf system (:func:`locate_hopf`).

Unknowns y = (x, v_re, v_im, omega, free parameters); with a fixed complex vector c
(c = v0 / |v0|^2 from the initial eigenvector v0, so that the normalisation is well
conditioned)::

    F(x, lam)                          = 0      (n)
    A v_re + omega B v_im              = 0      (n)    real and imaginary parts of
    A v_im - omega B v_re              = 0      (n)    A v = i omega B v
    Re(c^H v) = c_re.v_re + c_im.v_im  = 1
    Im(c^H v) = c_re.v_im - c_im.v_re  = 0

3n + 2 equations; with one free parameter the system is square and its Jacobian is
nonsingular at a generic Hopf point (simple pair +-i omega, no zero eigenvalue, nonzero
transversality; Griewank & Reddien 1983, Roose & Hlavacek 1985), so Newton's method
converges quadratically. With two free parameters its solutions form a curve, continued by
pseudo-arclength (:func:`continue_hopf`).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import numpy as np

from ._linalg import (EPS, _IMAG_TOL, _RCOND_MIN, _canonical, _lu_solve, _null_vector,
                      _pencil_eig, _pivot_ratio)
from .problem import HopfProblem, _ticks
from ...newton_driver import (CONVERGED, DIVERGED, MAX_ITER, NONFINITE_START, NONFINITE_STEP,
                              SINGULAR, STAGNATED)
from ...resultview import result_type


#: status values of a :class:`HopfPoint`
POINT_STATUSES = ("converged", "not-converged", "singular", "no-crossing", "unstable-at-start",
                  "unresolved")


# ---------------------------------------------------------------------------------------------
# results
# ---------------------------------------------------------------------------------------------
@result_type
@dataclass(frozen=True)
class HopfPoint:
    """A Hopf point (or the last iterate of a failed search for one).

    Attributes
    ----------
    parameters : {name: value} of every parameter of the problem [each parameter's units].
    free : names of the parameters solved for (one for :func:`locate_hopf`, two on a curve).
    omega : angular frequency of the critical pair lambda = +-i omega [rad per unit of the
        model's time].
    eigenvector : (n,) complex v with A v = i omega B v, unit 2-norm, its largest component
        real and positive [state units, normalised].
    x : (n,) fixed point [state units].
    residual : 2-norm of the augmented residual at the returned point [residual units of F].
    residual_history : augmented residual norm at every Newton iterate, initial guess first.
    iterations : Newton iterations taken.
    status : "converged", "not-converged" or "singular" (augmented Jacobian singular: a
        degenerate Hopf point, a free parameter that does not move the eigenvalues, ...);
        for a search from a range: "no-crossing", "unstable-at-start" or "unresolved" (the
        detection cannot resolve the range: see :func:`~.scan.unresolved`).
    message : human-readable account of the outcome.
    eigenvalues : finite eigenvalues of the pencil (A, B) at the point [1/time], or None when
        not computed (continuation points unless requested).
    crossing_rate : {free name: d Re(lambda) / d name} of the critical eigenvalue along the
        branch of fixed points [1/(time * parameter unit)]; > 0 means the pair moves into the
        right half-plane as the parameter increases. None when not computed.
    """

    parameters: dict
    free: tuple
    omega: float
    eigenvector: np.ndarray
    x: np.ndarray
    residual: float
    residual_history: tuple
    iterations: int
    status: str
    message: str
    eigenvalues: np.ndarray | None = None
    crossing_rate: dict | None = None

    @property
    def converged(self) -> bool:
        return self.status == "converged"

    def __getitem__(self, name: str) -> float:
        """Value of parameter ``name``."""
        if name not in self.parameters:
            raise KeyError(f"unknown parameter `{name}`")
        return self.parameters[name]


# ---------------------------------------------------------------------------------------------
# Newton
# ---------------------------------------------------------------------------------------------
#: step halvings tried when a Newton step gives non-finite values
_HALVINGS = 12
#: divergence: a residual above this times max(first residual, tol)
_DIVERGE = 1e6
#: stagnation: a step of at most this times (1 + |y|) that leaves |r| > tol
_STAGNATION = 4 * EPS


def _newton(resjac, y0, tol, max_iter, diverge=_DIVERGE):
    """Newton's method with exact Jacobian; halves a step only when it gives non-finite values.

    Returns (y, history, iterations, status, message, J at y).
    """
    y, hist, it, code, ratio, J = _newton_loop(resjac, y0, tol, max_iter, diverge)
    return (y, hist, it, *_outcome(code, hist, it, tol, max_iter, ratio), J)


def _newton_loop(resjac, y0, tol, max_iter, diverge):
    """The iteration of :func:`_newton`: (y, history, iterations, exit code, LU pivot ratio,
    J at y), the exit codes of :mod:`aeroflutter.newton_driver`, whose compiled driver runs
    the same tests in the same order."""
    y = np.array(y0, dtype=float)
    r, J = resjac(y)
    if not np.all(np.isfinite(r)):
        return y, (float("inf"),), 0, NONFINITE_START, float("nan"), J
    res = float(np.linalg.norm(r))
    hist = [res]
    for it in range(max_iter + 1):
        if res <= tol:
            return y, tuple(hist), it, CONVERGED, float("nan"), J
        if it == max_iter:
            break
        dy, rcond = _lu_solve(J, -r)
        if dy is None:
            return y, tuple(hist), it, SINGULAR, rcond, J
        step = 1.0
        for _ in range(_HALVINGS):
            y_try = y + step * dy
            r_try, J_try = resjac(y_try)
            if np.all(np.isfinite(r_try)) and np.all(np.isfinite(J_try)):
                break
            step *= 0.5
        else:
            return y, tuple(hist), it, NONFINITE_STEP, float("nan"), J
        y, r, J = y_try, r_try, J_try
        res = float(np.linalg.norm(r))
        hist.append(res)
        if res > diverge * max(hist[0], tol):
            return y, tuple(hist), it + 1, DIVERGED, float("nan"), J
        if np.linalg.norm(step * dy) <= _STAGNATION * (1 + np.linalg.norm(y)) and res > tol:
            return y, tuple(hist), it + 1, STAGNATED, float("nan"), J
    return y, tuple(hist), max_iter, MAX_ITER, float("nan"), J


def _outcome(code, hist, it, tol, max_iter, ratio):
    """(status, message) of a Newton loop that stopped with exit ``code`` after ``it``
    iterations with residual history ``hist`` (the Python loop and the compiled driver)."""
    res = hist[-1]
    if code == CONVERGED:
        return "converged", f"converged in {it} iterations, residual {res:.3g} <= tol {tol:.3g}"
    if code == SINGULAR:
        return "singular", (f"augmented Jacobian singular at iteration {it} (LU pivot ratio "
                            f"{ratio:.2g})")
    return "not-converged", {
        NONFINITE_START: "non-finite residual at the initial guess",
        NONFINITE_STEP: f"non-finite residual along the Newton step at iteration {it}",
        DIVERGED: f"Newton diverged (residual {res:.3g} at iteration {it})",
        STAGNATED: f"Newton stagnated at residual {res:.3g} > tol {tol:.3g} (round-off floor?)",
        MAX_ITER: f"no convergence in {max_iter} iterations (residual {res:.3g} > tol {tol:.3g})",
    }[code]


def _split(problem, y):
    n = problem.n
    return y[:n], y[n:2 * n] + 1j * y[2 * n:3 * n], float(y[3 * n])


def _free_indices(problem, free, count):
    if isinstance(free, str):
        free = (free,)
    free = tuple(free)
    if len(free) != count:
        raise ValueError(f"`free` must name {count} parameter(s), got {len(free)}")
    unknown = [f for f in free if f not in problem._index]
    if unknown:
        raise ValueError(f"unknown free parameter(s) {_ticks(unknown)}; "
                         f"the problem has {_ticks(problem.names)}")
    if len(set(free)) != len(free):
        raise ValueError(f"free parameters must be distinct, got {_ticks(free)}")
    return free, tuple(problem._index[f] for f in free)


def _full_params(p_fixed, free_idx, y, n):
    p = np.array(p_fixed, dtype=float)
    for j, i in enumerate(free_idx):
        p[i] = y[3 * n + 1 + j]
    return p


def _crossing_rate(problem, x, p, v, omega, free, A, B) -> dict | None:
    """d Re(lambda)/d(parameter) of the critical eigenvalue, along the fixed-point branch
    (A, B: the linearisation at x, p)."""
    m = problem.m
    lam = 1j * omega
    # left eigenvector: w^H (A - lam B) = 0  <=>  (A - lam B)^H w = 0
    w, _s = _null_vector((A - lam * B).conj().T)
    denom = np.vdot(w, B @ v)
    if abs(denom) < 1e-14 * np.linalg.norm(w) * np.linalg.norm(B @ v):
        return None
    out = {}
    Fp = problem._jac_F_p(x, p)[0]
    for name in free:
        i = problem._index[name]
        dp = np.zeros(m)
        dp[i] = 1.0
        xa, _r = _lu_solve(A, -Fp[:, i])
        if xa is None:
            return None
        dAr, dAi, dBr, dBi = problem._dir(x, p, v.real, v.imag, xa, dp)
        dAv = dAr.ravel() + 1j * dAi.ravel()
        dBv = dBr.ravel() + 1j * dBi.ravel()
        out[name] = float((np.vdot(w, dAv - lam * dBv) / denom).real)
    return out


def _make_point(problem, y, p_fixed, free, free_idx, hist, iters, status, message,
                eigenvalues=False, rates=False) -> HopfPoint:
    n = problem.n
    x, v, omega = _split(problem, y)
    p = _full_params(p_fixed, free_idx, y, n)
    eigs = None
    rate = None
    if status == "converged" and (eigenvalues or rates):
        _F, A, B = problem.linearisation(x, p)
        if eigenvalues:
            eigs = problem._finite_eigenvalues(A, B)
        if rates:
            rate = _crossing_rate(problem, x, p, v, omega, free, A, B)
    return HopfPoint(parameters=dict(zip(problem.names, p.tolist())), free=tuple(free),
                     omega=omega, eigenvector=_canonical(v), x=np.array(x, dtype=float),
                     residual=float(hist[-1]), residual_history=tuple(hist), iterations=iters,
                     status=status, message=message, eigenvalues=eigs, crossing_rate=rate)


# ---------------------------------------------------------------------------------------------
# location
# ---------------------------------------------------------------------------------------------
def locate_hopf(problem: HopfProblem, x0, lam_values: Mapping, free: str, omega0=None, v0=None,
                tol: float = 1e-12, max_iter: int = 30, *, eigenvalues: bool = True,
                rates: bool = True) -> HopfPoint:
    """Locate a Hopf point by Newton's method on the augmented system (exact Jacobian).

    On a compiled problem the whole Newton solve is one call of its compiled Newton driver
    (:mod:`aeroflutter.newton_driver`); on CasADi's virtual machine, or where the driver
    cannot be built, the same loop runs in Python (:func:`_newton`). Both stop by the same
    tests and their statuses and messages are made by the same code; the points agree to
    rounding.

    Parameters
    ----------
    problem : the problem.
    x0 : (n,) initial guess of the fixed point [state units].
    lam_values : {name: value} of every parameter; the value of ``free`` is its initial guess.
    free : name of the parameter solved for.
    omega0 : initial guess of the Hopf frequency [rad/time]. When given (and ``v0`` is not),
        the eigenvalue of the pencil (A, B) at (x0, lam_values) closest to i omega0 is used;
        otherwise the complex eigenvalue (Im > 0) closest to the imaginary axis.
    v0 : (n,) complex initial eigenvector; with ``omega0`` omitted, omega0 is the imaginary
        part of its Rayleigh quotient.
    tol : tolerance on the 2-norm of the augmented residual.
    max_iter : Newton iteration limit.
    eigenvalues, rates : compute the point's ``eigenvalues`` and ``crossing_rate`` (default
        True; without them those fields are None, the point itself is the same).

    Returns
    -------
    HopfPoint : with ``status`` "converged", "not-converged" or "singular" and a message;
        a failed search returns its last iterate, never raises for non-convergence.
    """
    (free,), free_idx = _free_indices(problem, free, 1)
    x0 = problem._state(x0)
    p = problem.parameter_vector(lam_values)
    if not (tol > 0) or int(max_iter) < 1:
        raise ValueError("`tol` must be > 0 and `max_iter` >= 1")
    n = problem.n

    def fail(msg, omega=float("nan"), v=None):
        return HopfPoint(parameters=dict(zip(problem.names, map(float, p))), free=(free,),
                         omega=omega, eigenvector=np.zeros(n, complex) if v is None else v,
                         x=x0.copy(), residual=float("inf"), residual_history=(), iterations=0,
                         status="not-converged", message=msg)

    if v0 is not None:
        v = np.asarray(v0, dtype=complex).ravel()
        if v.shape != (n,) or not np.isfinite(v).all() or np.linalg.norm(v) == 0:
            raise ValueError(f"`v0` must be a finite nonzero vector of {n} entries")
        if omega0 is None:
            _F, A, B = problem.linearisation(x0, p)
            omega0 = float((np.vdot(v, A @ v) / np.vdot(v, B @ v)).imag)
    else:
        _F, A, B = problem.linearisation(x0, p)
        lam, V = _pencil_eig(A, B if problem.has_mass else None, vectors=True)
        ok = np.isfinite(lam) & (lam.imag > _IMAG_TOL * np.maximum(1.0, np.abs(lam)))
        if not np.any(ok):
            return fail("no complex eigenvalue pair of (A, B) at the initial guess "
                        f"({free} = {p[free_idx[0]]:.6g})")
        cand = np.flatnonzero(ok)
        if omega0 is not None:
            k = cand[np.argmin(np.abs(lam[cand] - 1j * abs(float(omega0))))]
        else:
            k = cand[np.argmin(np.abs(lam[cand].real))]
        v = V[:, k]
        omega0 = float(lam[k].imag)
    if not np.isfinite(omega0):
        raise ValueError("`omega0` must be finite")
    v = v / np.linalg.norm(v)
    c = np.concatenate([v.real, v.imag])  # c^H v = 1 for c = v, |v| = 1
    y0 = np.concatenate([x0, v.real, v.imag, [omega0], [p[free_idx[0]]]])
    max_iter = int(max_iter)
    driver = problem._aug_newton(free_idx)
    if driver is not None:      # the whole loop in one compiled call
        y, hist, it, code, rcond = driver(y0, np.concatenate([p, c]), tol, max_iter, _DIVERGE,
                                          _STAGNATION, _RCOND_MIN, _HALVINGS)
    else:
        resjac = problem._aug(free_idx)
        y, hist, it, code, rcond, J = _newton_loop(lambda yy: resjac(yy, p, c), y0, tol,
                                                   max_iter, _DIVERGE)
        if code == CONVERGED:
            rcond = _pivot_ratio(J)
    status, msg = _outcome(code, hist, it, tol, max_iter, rcond)
    if status == "converged":
        if not (rcond > _RCOND_MIN):    # the test of _lu_solve, on J at the solution
            status = "singular"
            msg = (f"the residual vanishes but the augmented Jacobian is singular (LU pivot "
                   f"ratio {rcond:.2g}): the Hopf point is not isolated in `{free}` (a free "
                   f"parameter that does not move the critical pair, or a degenerate point)")
        else:
            msg = msg + f"; {free} = {y[-1]:.12g}, omega = {y[3 * n]:.12g}"
    return _make_point(problem, y, p, (free,), free_idx, hist, it, status, msg,
                       eigenvalues=eigenvalues, rates=rates)


def locate_hopf_many(problem: HopfProblem, x0s, lam_values, free: str, omega0s, v0s,
                     tol: float = 1e-12, max_iter: int = 30, *, eigenvalues: bool = False,
                     rates: bool = False) -> tuple:
    """:func:`locate_hopf` from k independent starts, the Newton iterations batched.

    Each iteration evaluates the augmented system at every start in one CasADi call (the
    problem's compiled function mapped over the k columns) and solves the k Newton systems
    in one batched LAPACK call (``numpy.linalg.solve`` on the stack: dgesv, the LU of
    :func:`locate_hopf`'s steps). A start whose iteration leaves the plain path (a
    non-finite value, a residual that grows, stagnation, no convergence in ``max_iter``, a
    singular batch) is located again on its own by :func:`locate_hopf`, so every status,
    message and failure is the one :func:`locate_hopf` gives; a converged start takes the
    full Newton steps :func:`locate_hopf` takes, and its Jacobian at the solution passes the
    same singularity test.

    Parameters
    ----------
    x0s : (k, n) initial fixed points; lam_values : k mappings {name: value} (the value of
        ``free`` is its initial guess); omega0s : (k,) initial frequencies; v0s : (k, n)
        complex initial eigenvectors (required: the starts come from known points, e.g. a
        continued curve). ``eigenvalues`` and ``rates`` as in :func:`locate_hopf`
        (default off).

    Returns
    -------
    tuple of k :class:`HopfPoint`, in the order of the starts.
    """
    (free,), free_idx = _free_indices(problem, free, 1)
    if not (tol > 0) or int(max_iter) < 1:
        raise ValueError("`tol` must be > 0 and `max_iter` >= 1")
    lam_values = list(lam_values)
    k, n = len(lam_values), problem.n
    x0s = np.asarray(x0s, dtype=float).reshape(k, n) if k else np.zeros((0, n))
    v0s = np.asarray(v0s, dtype=complex).reshape(k, n) if k else np.zeros((0, n), complex)
    omega0s = np.asarray(omega0s, dtype=float).ravel()
    if omega0s.shape != (k,):
        raise ValueError(f"`omega0s` must have {k} entries, got {omega0s.size}")
    if k == 0:
        return ()
    x0s = np.array([problem._state(x) for x in x0s])
    P = np.array([problem.parameter_vector(v) for v in lam_values]).T
    nrm = np.linalg.norm(v0s, axis=1)
    if not (np.all(np.isfinite(v0s)) and np.all(nrm > 0) and np.all(np.isfinite(omega0s))):
        raise ValueError("`v0s` must be finite and nonzero and `omega0s` finite")
    V = v0s / nrm[:, None]
    C = np.concatenate([V.real, V.imag], axis=1).T
    # one row per start (C order): the mapped function reads the transposes, column-major,
    # without a copy, and its outputs are read back the same way
    Y = np.concatenate([x0s, V.real, V.imag, omega0s[:, None], P[free_idx[0]][:, None]],
                       axis=1)
    N = Y.shape[1]
    fun = problem._aug_map(free_idx)

    def evaluate(Yc):
        """(k, N) residuals and (k, N, N) Jacobians at the rows of Yc (views of the batch's
        buffers, overwritten by the next evaluation: what is kept is copied, ``J_end``)."""
        R, J = fun(Yc.T, P, C)
        return R.T, J.T.reshape(k, N, N).transpose(0, 2, 1)

    R, J = evaluate(Y)
    res = np.linalg.norm(R, axis=1)
    RUN, DONE, ALONE = 0, 1, 2
    state = np.where(np.isfinite(R).all(axis=1) & np.isfinite(J).all(axis=(1, 2)), RUN, ALONE)
    hist = np.full((k, int(max_iter) + 1), np.nan)     # residual norm of every iterate
    hist[:, 0] = res
    iters = np.zeros(k, dtype=int)
    J_end = np.empty((k, N, N))
    for it in range(int(max_iter) + 1):
        now = (state == RUN) & (res <= tol)
        state[now], iters[now], J_end[now] = DONE, it, J[now]
        run = np.flatnonzero(state == RUN)
        if run.size == 0:
            break
        if it == max_iter:
            state[run] = ALONE
            break
        try:
            dY = np.linalg.solve(J[run], -R[run][..., None])[..., 0]
        except np.linalg.LinAlgError:
            state[run] = ALONE
            break
        Yt = Y.copy()
        Yt[run] += dY
        R, J = evaluate(Yt)       # the rows not run are evaluated again, unchanged
        rest = np.linalg.norm(R[run], axis=1)
        good = (np.isfinite(R[run]).all(axis=1) & np.isfinite(J[run]).all(axis=(1, 2))
                & (rest < res[run])
                & (np.linalg.norm(dY, axis=1) > 4 * EPS * (1 + np.linalg.norm(Yt[run],
                                                                            axis=1))))
        state[run[~good]] = ALONE
        ok = run[good]
        Y[ok], res[ok] = Yt[ok], rest[good]
        hist[ok, it + 1] = rest[good]
    out = []
    for i in range(k):
        if state[i] == DONE:
            d, _rcond = _lu_solve(J_end[i], np.zeros(N))
            if d is None:
                state[i] = ALONE
        if state[i] != DONE:
            out.append(locate_hopf(problem, x0s[i], lam_values[i], free, omega0=omega0s[i],
                                   v0=v0s[i], tol=tol, max_iter=max_iter,
                                   eigenvalues=eigenvalues, rates=rates))
            continue
        y, it = Y[i], int(iters[i])
        h = [float(v) for v in hist[i, :it + 1]]
        msg = (f"converged in {it} iterations, residual {h[-1]:.3g} <= tol {tol:.3g}; "
               f"{free} = {y[-1]:.12g}, omega = {y[3 * n]:.12g}")
        out.append(_make_point(problem, y, P[:, i], (free,), free_idx, h, it,
                               "converged", msg, eigenvalues=eigenvalues, rates=rates))
    return tuple(out)
