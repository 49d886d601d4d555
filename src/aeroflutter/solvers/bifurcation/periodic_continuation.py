"""Continuation of periodic orbits in one parameter (:func:`continue_orbits`), for any
:class:`~aeroflutter.solvers.bifurcation.periodic.PeriodicDiscretisation`.

Pseudo-arclength (Keller 1977) in y = (u, mu): from a point y_k with unit tangent t_k
(J_y t_k = 0, |t_k|_W = 1), the predictor y_k + h t_k is corrected by Newton's method on the
bordered system

    r(u, mu) = 0,   t_k^T W (y - y_k) = h                                          (1)

whose Jacobian [[r_u, r_mu], [(W t_k)^T]] is nonsingular at regular points and at folds of
cycles (turning points in mu), so the branch passes through folds. W weights the state part
by 1/size (a mean square, as AUTO's L2 norm of the profile) and mu by 1. The step h grows
after quick convergence and is halved after a failed corrector, or a tangent turning by
more than ``max_turn``; below ``min_step`` the branch ends.

Floquet multipliers are computed at every orbit (the trivial one, nearest 1, is set aside;
its distance from 1 is the quality measure ``trivial_error``). Events are detected between
consecutive orbits and located by the Illinois (regula falsi) method in the arclength of
the step, on a continuous test function:

* fold of cycles: the mu-component of the tangent (a real multiplier passes +1);
* period doubling: 1 + mu_r of the real multiplier mu_r nearest -1, when the number of real
  multipliers below -1 changes;
* Neimark-Sacker: |mu_c| - 1 of the complex multiplier nearest the unit circle, when the
  number of complex multipliers outside it changes.

Branch statuses: "bound" (the parameter reached an end of its range: the last orbit is
located on it), "max-steps", "step-too-small", "period-diverging" (T beyond ``max_period``:
a homoclinic or infinite-period end), "mesh-too-coarse" (the discretisation's error estimate
above ``mesh_tol``), "hopf-point" (the orbits shrink below
``min_amplitude``: the branch ends at a Hopf point), "closed" (an isola: back to the start),
"singular" (no unique tangent) and "not-converged" (the start is not an orbit).

A :class:`~aeroflutter.system.ComputationError` raised by the discretisation (a shooting
discretisation's ``SwitchingError`` where the flow grazes or slides along a switching
surface, or cannot be integrated) is a failed step: the step is halved, and when no step down
to ``min_step`` succeeds after such an error the branch ends with the error's ``status``
(e.g. "grazing", "sliding"; "computation-failed" for an error without one) and its message.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sps
import scipy.sparse.linalg as spla

from ...jsonout import to_json_value
from ...results import json_number
from ...errors import ComputationError
from .periodic import PeriodicDiscretisation
from ...resultview import result_type

#: status values of an :class:`OrbitBranch` (besides these, the ``status`` of a
#: :class:`~aeroflutter.system.ComputationError` raised by the discretisation, e.g. a shooting
#: discretisation's "grazing" or "sliding", see :func:`error_status`)
BRANCH_STATUSES = ("bound", "max-steps", "step-too-small", "period-diverging",
                   "mesh-too-coarse", "hopf-point", "closed", "singular",
                   "not-converged", "degenerate-hopf", "computation-failed")

#: event kinds along a branch of periodic orbits
ORBIT_EVENT_KINDS = ("fold", "period-doubling", "neimark-sacker", "branch-point", "bound")

_IMAG = 1e-8      # relative |Im| below which a multiplier is real


@result_type
@dataclass(frozen=True)
class PeriodicOrbit:
    """One periodic orbit of any discretisation (collocation or shooting), with its stability:
    a point of a branch (:func:`continue_orbits`) or a single corrected orbit
    (:func:`~aeroflutter.solvers.bifurcation.shooting.orbit`); built by :func:`orbit_at`.

    Attributes
    ----------
    parameter : name of the continuation parameter; ``value`` its value [its units].
    period : T [model time].
    t : (k,) time over one period, 0 to T; ``x`` (k, n) the state there [state units].
    multipliers : (n,) complex Floquet multipliers, trivial one included, by decreasing
        modulus.
    trivial_error : |mu_trivial - 1| of the multiplier nearest 1 (0 for an exact
        discretisation) [1].
    stable : whether every non-trivial multiplier has modulus < 1.
    residual : max |r| of the discretised system at the orbit.
    error_estimate : the discretisation's error estimate (collocation: relative defect),
        None when it has none.
    u : the discretisation's unknowns, on the mesh of the time the orbit was computed (a
        remeshing discretisation restarts from ``t``, ``x`` instead); its first n entries
        are the start point :attr:`x0`.
    crossings : the switch crossings over one period (shooting's
        :class:`~aeroflutter.solvers.bifurcation.shooting.SwitchCrossing`, in time order);
        () for a discretisation without switches.
    switch_crossings : {switch: crossings per period} of every live switch ({} without).
    status : "converged", or why a single orbit failed (a
        :class:`Correction` status: the profile
        and multipliers are then empty).
    message : account.
    """

    parameter: str
    value: float
    period: float
    t: np.ndarray
    x: np.ndarray
    multipliers: np.ndarray
    trivial_error: float
    stable: bool
    residual: float
    error_estimate: float | None
    u: np.ndarray = field(repr=False, default=None)
    crossings: tuple = ()
    switch_crossings: dict = field(default_factory=dict)
    status: str = "converged"
    message: str = ""

    @property
    def x0(self) -> np.ndarray:
        """(n,) the start point, t = 0 (shooting: on the phase hyperplane)."""
        return self.u[:self.x.shape[1]]

    @property
    def amplitude(self) -> np.ndarray:
        """(n,) half peak-to-peak of every state over the orbit [state units]."""
        return 0.5 * (self.x.max(axis=0) - self.x.min(axis=0))

    @property
    def mean(self) -> np.ndarray:
        """(n,) time average of every state over the orbit (trapezoidal) [state units]."""
        return np.trapezoid(self.x, self.t, axis=0) / self.period

    @property
    def nontrivial(self) -> np.ndarray:
        """The multipliers without the trivial one."""
        return _nontrivial(self.multipliers)[0]

    def to_dict(self, state_names=None) -> dict:
        names = state_names or [f"x[{i}]" for i in range(self.x.shape[1])]
        return {self.parameter: json_number(self.value), "period": json_number(self.period),
                "stable": self.stable,
                "amplitudes": {k: json_number(v) for k, v in zip(names, self.amplitude)},
                "means": {k: json_number(v) for k, v in zip(names, self.mean)},
                "floquet": to_json_value(list(self.multipliers), complex_as="dict"),
                "trivial_error": json_number(self.trivial_error),
                "residual": json_number(self.residual),
                "error_estimate": json_number(self.error_estimate)}


@result_type
@dataclass(frozen=True)
class OrbitEvent:
    """A special point of a branch of periodic orbits.

    Attributes
    ----------
    kind : one of :data:`ORBIT_EVENT_KINDS`.
    index : position of ``orbit`` in :attr:`OrbitBranch.orbits`.
    orbit : the orbit at the event.
    status : "located" (test function zero to ``tol``), "bracketed" (between two orbits of
        the branch: the location did not converge or no test function applies).
    test : the test function's value at ``orbit``.
    message : account of the event.
    """

    kind: str
    index: int
    orbit: PeriodicOrbit
    status: str
    test: float
    message: str

    def to_dict(self) -> dict:
        o = self.orbit
        return {"kind": self.kind, "index": self.index, o.parameter: json_number(o.value),
                "period": json_number(o.period), "status": self.status,
                "test": json_number(self.test), "message": self.message}


@result_type(rows="orbits")
@dataclass(frozen=True)
class OrbitBranch:
    """A continued branch of periodic orbits.

    Attributes
    ----------
    parameter : the continuation parameter.
    orbits : PeriodicOrbit tuple in arclength order (the start first; event orbits included).
    events : OrbitEvent tuple in arclength order.
    status : how it ended (:data:`BRANCH_STATUSES`).
    message : human-readable account.
    """

    parameter: str
    orbits: tuple
    events: tuple
    status: str
    message: str

    def values(self) -> np.ndarray:
        return np.array([o.value for o in self.orbits])

    def to_dict(self, state_names=None) -> dict:
        return {"parameter": self.parameter, "status": self.status, "message": self.message,
                "orbits": [o.to_dict(state_names) for o in self.orbits],
                "events": [e.to_dict() for e in self.events]}


# ---------------------------------------------------------------------------------------------
# multipliers and test functions
# ---------------------------------------------------------------------------------------------
def error_status(exc: ComputationError) -> str:
    """The branch status of a discretisation's error: its ``status`` attribute (a shooting
    ``SwitchingError``: "grazing", "sliding", "integration-failed", ...) or
    "computation-failed"."""
    st = getattr(exc, "status", None)
    return st if isinstance(st, str) and st else "computation-failed"


def _error_message(exc) -> str:
    return str(getattr(exc, "message", None) or exc)


def _nontrivial(mult) -> tuple[np.ndarray, float]:
    """(multipliers without the one nearest 1, |that one - 1|)."""
    mult = np.asarray(mult, complex)
    k = int(np.argmin(np.abs(mult - 1)))
    return np.delete(mult, k), float(abs(mult[k] - 1))


def _real(z):
    return np.abs(z.imag) <= _IMAG * np.maximum(1.0, np.abs(z))


def _counts(mult) -> tuple[int, int, int]:
    """(real multipliers > 1, real < -1, complex outside the unit circle) of the non-trivial
    ones."""
    z, _e = _nontrivial(mult)
    re = _real(z)
    return (int(np.sum(re & (z.real > 1))), int(np.sum(re & (z.real < -1))),
            int(np.sum(~re & (np.abs(z) > 1))))


def _pd_test(mult) -> float:
    z, _e = _nontrivial(mult)
    r = z[_real(z)].real
    return float(r[np.argmin(np.abs(r + 1))] + 1) if r.size else math.nan


def _ns_test(mult) -> float:
    z, _e = _nontrivial(mult)
    c = z[~_real(z)]
    return float(np.abs(c)[np.argmin(np.abs(np.abs(c) - 1))] - 1) if c.size else math.nan


# ---------------------------------------------------------------------------------------------
# linear algebra of the bordered system
# ---------------------------------------------------------------------------------------------
def _bordered(Ju, Jmu, row):
    """[[Ju, Jmu], [row]] as a sparse CSC or a dense array (as Ju)."""
    if sps.issparse(Ju):
        top = sps.hstack([Ju, sps.csc_matrix(Jmu[:, None])])
        return sps.vstack([top, sps.csr_matrix(row[None, :])], format="csc")
    return np.block([[np.asarray(Ju), Jmu[:, None]], [row[None, :]]])


def _solve(M, b):
    """Solve M d = b (sparse LU or dense LU); None when singular or non-finite."""
    try:
        if sps.issparse(M):
            # minimum degree on A^T + A with a relaxed pivot threshold: the dense border rows
            # and columns (period, parameter, phase, arclength) then fill little (model B:
            # 0.2 M nonzeros in L + U instead of 1.5 M); one step of iterative refinement
            # restores the accuracy partial pivoting would give
            lu = spla.splu(M, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.01,
                           options={"SymmetricMode": True})
            d = lu.solve(b)
            d = d + lu.solve(b - M @ d)
        else:
            lu = sla.lu_factor(M, check_finite=True)
            if np.min(np.abs(np.diag(lu[0]))) <= 1e-14 * np.max(np.abs(np.diag(lu[0]))):
                return None
            d = sla.lu_solve(lu, b)
    except (RuntimeError, ValueError, np.linalg.LinAlgError):
        return None
    return d if np.all(np.isfinite(d)) else None


# ---------------------------------------------------------------------------------------------
# the engine
# ---------------------------------------------------------------------------------------------
class _Engine:
    def __init__(self, disc: PeriodicDiscretisation, parameter, bounds, tol, max_iter):
        self.d = disc
        self.parameter = parameter
        self.lo, self.hi = bounds
        self.tol = tol
        self.max_iter = max_iter
        self.error = None            # the ComputationError of the last failed corrector
        self.jacobian = None         # (y, Ju, Jmu) of the last converged corrector
        size = disc.size
        self.w = np.concatenate([np.full(size, 1.0 / size), [1.0]])

    def norm(self, v) -> float:
        return float(math.sqrt(np.dot(self.w * v, v)))

    def correct(self, y_pred, row, target):
        """Newton on [r(y); row . y - target] from y_pred: ((y, iterations, max |r|), "")
        or (None, reason). Converged when max |r| <= tol (1 + max |u| over the states, T
        excluded) and the last row to tol (1 + |target|); the Jacobian evaluated at the
        converged point is kept (:attr:`jacobian`) for the tangent there."""
        d = self.d
        y = y_pred.copy()
        res_prev = math.inf
        self.error = None
        self.jacobian = None
        for it in range(self.max_iter + 1):
            try:
                r, Ju, Jmu = d.residual(y[:-1], y[-1])
            except ComputationError as exc:
                self.error = exc
                return None, f"{error_status(exc)}: {exc}"
            g = np.concatenate([r, [float(row @ y - target)]])
            res = float(np.abs(r).max())
            if not np.all(np.isfinite(g)):
                return None, "non-finite residual"
            if res <= self.tol * (1 + np.abs(y[:-2]).max()) and \
                    abs(g[-1]) <= self.tol * (1 + abs(target)):
                self.jacobian = (y, Ju, Jmu)
                return (y, it, res), ""
            if it == self.max_iter:
                break
            if it >= 2 and res > 2 * res_prev:
                return None, f"Newton diverging (max |r| {res:.3g})"
            res_prev = res
            dy = _solve(_bordered(Ju, Jmu, row), -g)
            if dy is None:
                return None, "singular bordered Jacobian"
            y = y + dy
        return None, f"no convergence in {self.max_iter} iterations (max |r| {res:.3g})"

    def tangent(self, y, t_prev):
        """Unit (W-norm) tangent at y, oriented along t_prev; None when singular. The
        Jacobian is the corrector's when it converged at y (:attr:`jacobian`: the same
        numbers, the discretisation's phase reference being unchanged in between), else it
        is evaluated."""
        jac = self.jacobian
        if jac is not None and np.array_equal(jac[0], y):
            _y, Ju, Jmu = jac
        else:
            _r, Ju, Jmu = self.d.residual(y[:-1], y[-1])
        rhs = np.zeros(self.d.size + 1)
        rhs[-1] = 1.0
        t = _solve(_bordered(Ju, Jmu, self.w * t_prev), rhs)
        if t is None:
            return None
        t = t / self.norm(t)
        return t if np.dot(self.w * t, t_prev) >= 0 else -t

    def orbit(self, y, res) -> PeriodicOrbit:
        return orbit_at(self.d, y[:-1], y[-1], self.parameter, res)


def orbit_at(disc: PeriodicDiscretisation, u, mu, parameter: str, residual: float,
             message: str = "") -> PeriodicOrbit:
    """The :class:`PeriodicOrbit` of the solution ``u`` of ``disc`` at ``mu`` (max |r| =
    ``residual``): multipliers, profile, the error estimate where the discretisation has
    one (``error_estimate``) and its switch crossings where it has them (``crossings`` and
    ``switch_names``, shooting). The discretisation's caches (e.g. shooting's flows of the
    last residual call at ``u``) are reused."""
    u, mu = np.array(u, dtype=float), float(mu)
    mult = np.asarray(disc.multipliers(u, mu), complex)
    mult = mult[np.argsort(-np.abs(mult), kind="stable")]
    z, err = _nontrivial(mult)
    t, x = disc.profile(u, mu)
    est = getattr(disc, "error_estimate", None)
    cross = tuple(disc.crossings(u, mu)) if hasattr(disc, "crossings") else ()
    names = getattr(disc, "switch_names", ())
    return PeriodicOrbit(parameter, mu, float(disc.period(u)), t, x, mult, err,
                         bool(np.all(np.abs(z) < 1)), float(residual),
                         None if est is None else float(est(u, mu)), u, cross,
                         {nm: sum(c.switch == nm for c in cross) for nm in names},
                         "converged", message)


@result_type
@dataclass(frozen=True)
class Correction:
    """A periodic orbit corrected at fixed mu (:func:`correct_orbit`).

    Attributes
    ----------
    u : the unknowns reached (the corrected orbit when converged).
    mu : the parameter value.
    residual : max |r| at ``u``.
    iterations : Newton steps taken.
    history : max |r| before each step.
    status : "converged", "not-converged", "singular" (the Jacobian), or the ``status`` of a
        :class:`~aeroflutter.system.ComputationError` the discretisation raised (shooting:
        "grazing", "sliding", ... :data:`~.shooting.SWITCHING_STATUSES`).
    message : account.
    """

    u: np.ndarray
    mu: float
    residual: float
    iterations: int
    history: tuple
    status: str
    message: str

    @property
    def converged(self) -> bool:
        return self.status == "converged"


def correct_orbit(disc: PeriodicDiscretisation, u, mu, *, tol: float = 1e-10,
                  max_iter: int = 20) -> Correction:
    """Newton's method on ``disc.residual(u, mu)`` at fixed ``mu`` from the guess ``u``, with
    the phase reference the discretisation holds (e.g. the guess itself, set by
    ``Collocation.initial_guess``), and backtracking on max |r|; the converged orbit becomes
    the reference (``disc.accept``).

    Converged when max |r| <= ``tol`` (1 + max |u| over the states, the period excluded, as
    the continuation's corrector); "not-converged" after ``max_iter`` steps, at a non-finite
    residual, or when halving the Newton step down to 1/64 does not decrease max |r| (from a
    good guess Newton converges quadratically: a slow iteration is a bad guess, which the
    caller must improve, e.g. by a shorter continuation step); "singular" when the linear
    solve (:func:`_solve`) fails; a :class:`~aeroflutter.system.ComputationError` of the
    discretisation (a shooting ``SwitchingError``) ends it with its status, except at a
    trial point of the backtracking larger than 1/64 of the step, which is halved instead.
    """
    u = np.array(u, dtype=float).ravel()
    mu = float(mu)
    hist = []

    def result(status, message, iterations):
        return Correction(u, mu, hist[-1] if hist else math.inf, iterations, tuple(hist),
                          status, message)
    try:
        r, J, _ = disc.residual(u, mu)
        for it in range(max_iter + 1):
            res = float(np.abs(r).max()) if np.all(np.isfinite(r)) else math.inf
            hist.append(res)
            if res <= tol * (1 + np.abs(u[:-1]).max()):
                disc.accept(u, mu)
                return result("converged", f"max |r| = {res:.3g} after {it} Newton steps", it)
            if not math.isfinite(res):
                return result("not-converged", f"non-finite residual at Newton step {it}", it)
            if it == max_iter:
                break
            du = _solve(J.tocsc() if sps.issparse(J) else np.asarray(J), -r)
            if du is None:
                return result("singular", f"singular Jacobian at Newton step {it}", it)
            lam, rn = 1.0, None
            while lam >= 1.0 / 64:
                try:
                    rn, Jn, _ = disc.residual(u + lam * du, mu)
                    if np.abs(rn).max() < res:
                        break
                except ComputationError:
                    if lam <= 1.0 / 64:
                        raise
                rn = None
                lam *= 0.5
            if rn is None:
                return result("not-converged", f"no decrease of max |r| = {res:.3g} along the "
                              f"Newton step (backtracked to 1/64) after {it} steps", it)
            u, r, J = u + lam * du, rn, Jn
    except ComputationError as exc:
        return result(error_status(exc), _error_message(exc), len(hist))
    return result("not-converged", f"no convergence in {max_iter} Newton steps (max |r| "
                                   f"{hist[-1]:.3g})", max_iter)


def continue_orbits(disc: PeriodicDiscretisation, u0, mu0, *, parameter: str = "mu",
                    bounds: tuple = (-math.inf, math.inf), direction: float = 1.0,
                    tangent=None, step: float = 0.05, min_step: float = 1e-6,
                    max_step: float = 1.0, max_steps: int = 200, tol: float = 1e-9,
                    max_iter: int = 8, max_turn: float = 0.5, max_period: float | None = None,
                    mesh_tol: float = 1e-3, amplitude: Callable | None = None,
                    min_amplitude: float | None = None,
                    locate: bool = True,
                    remesh_every: int = 3,
                    callback: Callable | None = None) -> OrbitBranch:
    """Continue the branch of periodic orbits through the orbit ``u0`` at ``mu0``.

    Parameters
    ----------
    disc : any :class:`PeriodicDiscretisation`; ``u0`` solves it at ``mu0`` (to ``tol``).
    parameter : the name of mu (labels only).
    bounds : (lo, hi) of mu; the branch ends on them (status "bound").
    direction : sign of the initial dmu (used when ``tangent`` is None).
    tangent : optional (size + 1,) guess of the initial tangent in (u, mu) (e.g. a secant
        from a Hopf point); its orientation is kept.
    step, min_step, max_step : initial, smallest and largest arclength step (W-norm).
    max_steps : continuation steps.
    tol : corrector tolerance on max |r| (relative to 1 + max |u| over the states) and on the
        arclength row.
    max_iter : Newton iterations per corrector.
    max_turn : largest angle [rad] between consecutive tangents; a larger turn halves the step.
    max_period : the branch ends with "period-diverging" beyond it (default 20 T0).
    mesh_tol : largest error estimate of the discretisation ("mesh-too-coarse" above).
    amplitude, min_amplitude : ``amplitude(orbit)`` below ``min_amplitude`` ends the branch
        ("hopf-point").
    locate : locate the events (else they are reported as bracketed).
    remesh_every : a discretisation with ``remesh(u, *vectors)`` (e.g. collocation's mesh
        equidistribution; optional, with ``restore_mesh()`` to undo it) is remeshed every
        this many steps, and whenever its error estimate passes 0.1 ``mesh_tol``; the orbit
        is then corrected on the new mesh (the old mesh is kept if that fails).
    callback : optional ``callback(orbit)`` called with every orbit added to the branch (e.g.
        progress lines of a slow discretisation).
    """
    remesh = getattr(disc, "remesh", None)
    lo, hi = float(bounds[0]), float(bounds[1])
    eng = _Engine(disc, parameter, (lo, hi), tol, max_iter)
    y = np.concatenate([np.asarray(u0, float), [float(mu0)]])
    try:
        disc.accept(y[:-1], y[-1])
        r0, Ju0, Jmu0 = disc.residual(y[:-1], y[-1])
        eng.jacobian = (y, Ju0, Jmu0)
    except ComputationError as exc:
        return OrbitBranch(parameter, (), (), error_status(exc),
                           f"at the start: {_error_message(exc)}")
    res0 = float(np.abs(r0).max())
    lim = 10 * tol * (1 + np.abs(y[:-2]).max())
    if not res0 <= lim:
        return OrbitBranch(parameter, (), (), "not-converged",
                           f"the start is not an orbit (max |r| {res0:.3g} > {lim:.3g})")
    if tangent is None:
        tangent = np.zeros(disc.size + 1)
        tangent[-1] = 1.0 if direction >= 0 else -1.0
    try:
        t = eng.tangent(y, np.asarray(tangent, float))
        if t is None:
            return OrbitBranch(parameter, (), (), "singular",
                               "no unique tangent at the start (a branch point?)")
        orbits = [eng.orbit(y, res0)]
    except ComputationError as exc:
        return OrbitBranch(parameter, (), (), error_status(exc),
                           f"at the start: {_error_message(exc)}")
    events: list[OrbitEvent] = []

    def add(o):
        orbits.append(o)
        if callback is not None:
            callback(o)
    if callback is not None:
        callback(orbits[0])
    T0 = orbits[0].period
    max_period = 20 * T0 if max_period is None else float(max_period)
    y_start, h = y.copy(), float(step)
    w_t0, side_prev = eng.w * t, 0.0

    def step_from(y, t, h):
        """Corrected point at arclength h from (y, t): (y_new, iterations, res) or None."""
        row = eng.w * t
        out, _m = eng.correct(y + h * t, row, float(row @ y) + h)
        return out

    est_fn = getattr(disc, "error_estimate", None)
    status, msg = "max-steps", f"{max_steps} steps taken"
    try:
        for k in range(max_steps):
            remeshed = False
            err_seen = None      # a ComputationError met while halving this step
            while True:
                # a step is taken when the corrector converges near the predictor (within half
                # a step: otherwise it may have jumped to another branch), the orbit is resolved
                # by the mesh (remeshing once first) and the tangent turns by <= max_turn
                why, est = "the corrector failed", None
                out = step_from(y, t, h)
                if out is None and eng.error is not None:
                    why, err_seen = "error", eng.error
                t_new = None
                if out is not None:
                    if eng.norm(out[0] - (y + h * t)) > 0.5 * h:
                        why = "the corrector left the predictor by more than half a step"
                    elif est_fn is not None and \
                            (est := est_fn(out[0][:-1], out[0][-1])) > mesh_tol:
                        why = "coarse"
                        if remesh is not None and not remeshed:
                            remeshed = True
                            got = _remeshed(eng, remesh, y, t)
                            if got is not None:
                                y, t, orbits[-1] = got
                                continue
                    else:
                        t_new = eng.tangent(out[0], t)
                        if t_new is None:
                            why = "no unique tangent"
                        else:
                            turn = math.acos(max(-1.0, min(1.0, float(np.dot(eng.w * t_new, t)))))
                            if turn <= max_turn:
                                break
                            why = f"the tangent turned by {turn:.2g} rad"
                h *= 0.5
                if h < min_step:
                    out = None
                    break
            if out is None:
                if err_seen is not None:  # a ComputationError of the discretisation ends it
                    status, msg = error_status(err_seen), (
                        f"no step down to the minimum step {min_step:g} from {parameter} = "
                        f"{y[-1]:.10g}: {_error_message(err_seen)}"
                        + ("" if why == "error" else f" (the smallest steps: {why})"))
                elif why == "coarse":
                    status, msg = "mesh-too-coarse", (f"the collocation error estimate {est:.3g} "
                                                      f"exceeds {mesh_tol:g} next to {parameter} "
                                                      f"= {y[-1]:.10g}, down to the minimum step: "
                                                      f"use more mesh intervals")
                else:
                    status, msg = "step-too-small", (f"no step down to the minimum step "
                                                     f"{min_step:g} at {parameter} = "
                                                     f"{y[-1]:.10g} ({why})")
                break
            y_new, iters, res = out
            orb = eng.orbit(y_new, res)
            prev = orbits[-1]
            # -- bound: the last orbit on it -----------------------------------------------------
            if not lo <= y_new[-1] <= hi:
                b = hi if y_new[-1] > hi else lo
                row = np.zeros(disc.size + 1)
                row[-1] = 1.0
                frac = (b - y[-1]) / (y_new[-1] - y[-1])
                got, _m = eng.correct(y + frac * (y_new - y), row, b)
                if got is not None:
                    ob = eng.orbit(got[0], got[2])
                    add(ob)
                    events.append(OrbitEvent("bound", len(orbits) - 1, ob, "located", 0.0,
                                             f"{parameter} = {b:g} reached"))
                status, msg = "bound", f"{parameter} reached its bound {b:g}"
                break
            # -- events between prev and orb -----------------------------------------------------
            found = _events(eng, prev, orb, y, t, h, t_new, step_from, locate)
            for ev_orbit, kind, st, test, text in found:
                add(ev_orbit)
                events.append(OrbitEvent(kind, len(orbits) - 1, ev_orbit, st, test, text))
            disc.accept(y_new[:-1], y_new[-1])
            y, t = y_new, t_new
            if remesh is not None and (k % remesh_every == remesh_every - 1 or (
                    orb.error_estimate is not None and orb.error_estimate > 0.1 * mesh_tol)):
                got = _remeshed(eng, remesh, y, t)
                if got is not None:
                    y, t, orb = got
            add(orb)
            # -- ends ------------------------------------------------------------------------------
            if orb.period > max_period:
                status, msg = "period-diverging", (f"the period {orb.period:.6g} exceeds "
                                                   f"{max_period:.6g} at {parameter} = "
                                                   f"{orb.value:.10g} (an infinite-period or "
                                                   f"homoclinic end?)")
                break
            if orb.error_estimate is not None and orb.error_estimate > mesh_tol:
                status, msg = "mesh-too-coarse", (f"the collocation error estimate "
                                                  f"{orb.error_estimate:.3g} exceeds {mesh_tol:g} "
                                                  f"at {parameter} = {orb.value:.10g}: use more "
                                                  f"mesh intervals")
                break
            if min_amplitude is not None and amplitude is not None and \
                    amplitude(orb) < min_amplitude:
                status, msg = "hopf-point", (f"the orbits shrink to the equilibrium (amplitude "
                                             f"{amplitude(orb):.3g}) at {parameter} = "
                                             f"{orb.value:.10g}: a Hopf point")
                break
            # closed (an isola): the branch crosses the hyperplane through the start normal to
            # the start tangent, forwards, within half a step of the start, at an orbit of the
            # start's period (1 %) and amplitudes (5 % of the largest)
            side = float(np.dot(w_t0, y - y_start))
            first = orbits[0]
            same = abs(orb.period - first.period) <= 0.01 * first.period and \
                np.abs(orb.amplitude - first.amplitude).max() <= 0.05 * first.amplitude.max()
            if k >= 4 and side_prev < 0 <= side and eng.norm(y - y_start) < 0.5 * h and same:
                status, msg = "closed", f"the branch closed on its start after {k + 1} steps"
                break
            side_prev = side
            if iters <= 3:
                h = min(max_step, 1.5 * h)
            elif iters >= 6:
                h = max(min_step, 0.7 * h)
    except ComputationError as exc:     # e.g. a finer profile grid finds a grazing point
        status, msg = error_status(exc), (f"after {parameter} = {orbits[-1].value:.10g}: "
                                          f"{_error_message(exc)}")
    return OrbitBranch(parameter, tuple(orbits), tuple(events), status,
                       f"{len(orbits)} orbits; {status}: {msg}")


def _remeshed(eng, remesh, y, t):
    """(y, t, orbit) corrected on the discretisation's new mesh, or None (mesh kept)."""
    d = eng.d
    u_new, tu_new = remesh(y[:-1], t[:-1])
    y2 = np.concatenate([u_new, [y[-1]]])
    t2 = np.concatenate([tu_new, [t[-1]]])
    t2 = t2 / eng.norm(t2)
    row = eng.w * t2
    out, _m = eng.correct(y2, row, float(row @ y2))
    t3 = None if out is None else eng.tangent(out[0], t2)
    if t3 is None:
        restore = getattr(d, "restore_mesh", None)      # back to the old mesh
        if restore is not None:
            restore()
        return None
    d.accept(out[0][:-1], out[0][-1])
    return out[0], t3, eng.orbit(out[0], out[2])


def _events(eng, prev, orb, y, t, h, t_new, step_from, locate):
    """Events between ``prev`` (at y, tangent t) and ``orb`` (arclength h further)."""
    out = []
    c0, c1 = _counts(prev.multipliers), _counts(orb.multipliers)
    tests = []
    if np.sign(t[-1]) != np.sign(t_new[-1]) and t[-1] != 0:
        tests.append(("fold", lambda yy, tt, o: float(tt[-1]), float(t[-1]), float(t_new[-1])))
    elif c0[0] != c1[0]:
        out.append((orb, "branch-point", "bracketed", math.nan,
                    f"a real multiplier crosses +1 without a fold between {prev.value:.10g} "
                    f"and {orb.value:.10g}: a branch point of cycles (bracketed)"))
    if c0[1] != c1[1]:
        tests.append(("period-doubling", lambda yy, tt, o: _pd_test(o.multipliers),
                      _pd_test(prev.multipliers), _pd_test(orb.multipliers)))
    if c0[2] != c1[2]:
        tests.append(("neimark-sacker", lambda yy, tt, o: _ns_test(o.multipliers),
                      _ns_test(prev.multipliers), _ns_test(orb.multipliers)))
    names = {"fold": "fold of cycles", "period-doubling": "period doubling (a multiplier "
             "through -1)", "neimark-sacker": "Neimark-Sacker (a complex pair through the unit "
             "circle)"}
    for kind, g, ga, gb in tests:
        located = None
        if locate and math.isfinite(ga) and math.isfinite(gb) and ga * gb < 0:
            located = _illinois(eng, y, t, h, g, ga, gb, step_from)
        if located is None:
            out.append((orb, kind, "bracketed", gb, f"{names[kind]} between "
                        f"{eng.parameter} = {prev.value:.10g} and {orb.value:.10g} (bracketed)"))
        else:
            o, gv = located
            out.append((o, kind, "located", gv, f"{names[kind]} at {eng.parameter} = "
                        f"{o.value:.12g}, period {o.period:.10g}"))
    out.sort(key=lambda e: abs(e[0].value - prev.value))
    return out


def _illinois(eng, y, t, h, g, ga, gb, step_from, max_iter=20):
    """Root of the test function g along the step (arclength s in (0, h)) by the Illinois
    method; (orbit, g) or None. Converged when |g| <= 1e-8 or the bracket is below 1e-9 h."""
    a, b = 0.0, h
    side = 0
    best = None
    for _ in range(max_iter):
        s = b - gb * (b - a) / (gb - ga) if gb != ga else 0.5 * (a + b)
        if not min(a, b) < s < max(a, b):
            s = 0.5 * (a + b)
        out = step_from(y, t, s)
        if out is None:
            return best
        ts = eng.tangent(out[0], t)
        if ts is None:
            return best
        o = eng.orbit(out[0], out[2])
        gs = g(out[0], ts, o)
        if not math.isfinite(gs):
            return best
        best = (o, gs)
        if abs(gs) <= 1e-8 or abs(b - a) <= 1e-9 * h:
            return best
        if gs * gb < 0:
            a, ga = b, gb
            side = 0
        else:
            if side == 1:
                ga *= 0.5
            side = 1
        b, gb = s, gs
    return best
