"""Continuation of a curve of Hopf points in two named parameters by pseudo-arclength
(:func:`continue_hopf`): chord corrector on the arclength-bordered augmented system."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Mapping, Sequence

import numpy as np

from ...results import json_number
from ._linalg import _canonical, _lu_solve, _null_vector
from .corrector import _Bordered, _Corrected, _bordered_tangent, _chord_correct, _factor
from .location import _DIVERGE, HopfPoint, _free_indices, _full_params, _newton
from .problem import HopfProblem, _ticks
from ...resultview import result_type


#: status values of a :class:`HopfCurve`
CURVE_STATUSES = ("bound", "stopped", "closed", "max-steps", "step-too-small", "singular")


def _check_range(name: str, lo, hi) -> tuple[float, float]:
    try:
        lo, hi = float(lo), float(hi)
    except (TypeError, ValueError):
        raise ValueError(f"range of `{name}` must be two numbers (lo, hi), got {lo!r}, {hi!r}")
    if math.isnan(lo) or math.isnan(hi):
        raise ValueError(f"range of `{name}` contains NaN: ({lo}, {hi})")
    if not lo < hi:
        raise ValueError(f"range of `{name}` is empty or reversed: ({lo}, {hi}); need lo < hi")
    return lo, hi


@result_type
@dataclass(frozen=True)
class HopfCurveEvent:
    """A special point met while continuing a Hopf curve.

    Attributes
    ----------
    kind : "fold" (the tangent's component in the first free parameter changes sign),
        "bound" (an end of a requested parameter range), "stop" (the user predicate fired).
    index : position of ``point`` in :attr:`HopfCurve.points`.
    point : the curve point at the event (located to the continuation tolerance).
    parameter : the parameter concerned (fold: the first free parameter; bound: the bounded
        one), None for "stop".
    message : human-readable account (for "stop", the predicate's string).
    outside : for "stop", the first located point where the predicate fired (beyond
        ``point``), else None.
    """

    kind: str
    index: int
    point: HopfPoint
    parameter: str | None
    message: str
    outside: HopfPoint | None = None


@result_type(rows="points")
@dataclass(frozen=True)
class HopfCurve:
    """A continued curve of Hopf points in two parameters.

    Attributes
    ----------
    free : the two free parameter names.
    points : HopfPoint tuple in arclength order (start first; fold points included).
    events : HopfCurveEvent tuple in arclength order.
    status : how it ended: "bound", "stopped", "closed" (returned to the start),
        "max-steps", "step-too-small" (the corrector failed at the minimum step) or
        "singular" (no unique tangent: a branch point).
    message : human-readable account.
    """

    free: tuple
    points: tuple
    events: tuple
    status: str
    message: str

    def values(self, name: str) -> np.ndarray:
        """(N,) values of parameter ``name`` along the curve."""
        if not self.points or name not in self.points[0].parameters:
            raise ValueError(f"unknown parameter `{name}`")
        return np.array([pt.parameters[name] for pt in self.points])

    @property
    def omegas(self) -> np.ndarray:
        """(N,) Hopf frequencies along the curve [rad/time]."""
        return np.array([pt.omega for pt in self.points])

    @property
    def states(self) -> np.ndarray:
        """(N, n) fixed points along the curve [state units]."""
        return np.array([pt.x for pt in self.points])

    def to_dict(self) -> dict:
        """The curve as JSON-safe data: the free parameters and frequency of every point."""
        num = json_number
        return {"free": list(self.free), "status": self.status, "message": self.message,
                "points": [{**{n: num(pt.parameters[n]) for n in self.free},
                            "frequency": num(pt.omega), "residual": num(pt.residual)}
                           for pt in self.points],
                "events": [{"kind": e.kind, "index": e.index, "parameter": e.parameter,
                            "message": e.message} for e in self.events]}


# ---------------------------------------------------------------------------------------------
# continuation in two parameters
# ---------------------------------------------------------------------------------------------
_FOLD_SAFETY = 10.0    # margin on the chord tangent's error in the fold test
# relative and absolute (times 1 + |y|) slack of a bound by the triangle inequality on a
# distance computed in floating point (its rounding is below 1e-13 of either on these sizes)
_SLACK = 1e-10
_BOUND_ITER = 30       # corrections allowed in the location of a point on a bound
# The products of two vectors on the hot paths are ``a.dot(b)``, not ``a @ b``: the same BLAS
# dot (the same value), without matmul's generalized-ufunc dispatch, which costs about as
# much again as the dot of a few dozen values.


def _check_steps(step, max_step, min_step, max_steps):
    """The (max_step, min_step) of :func:`continue_hopf` (defaults 4 step, step / 1024),
    checked with ``step`` and ``max_steps``."""
    if not (step > 0 and np.isfinite(step)):
        raise ValueError("`step` must be finite and > 0")
    max_step = 4 * step if max_step is None else float(max_step)
    min_step = step / 1024 if min_step is None else float(min_step)
    if not (0 < min_step <= step <= max_step):
        raise ValueError("need 0 < `min_step` <= `step` <= `max_step`")
    if int(max_steps) < 1:
        raise ValueError("`max_steps` must be >= 1")
    return max_step, min_step


def _check_bounds(problem: HopfProblem, bounds, free, start: HopfPoint) -> dict:
    """{name: (lo, hi)} of ``bounds``, each a free parameter whose range holds the start."""
    box = {}
    for name, rng in (bounds or {}).items():
        if name not in problem._index:
            raise ValueError(f"unknown parameter `{name}` in `bounds`; "
                             f"the problem has {_ticks(problem.names)}")
        if name not in free:
            raise ValueError(f"`bounds` names `{name}`, which is not free ({_ticks(free)})")
        try:
            lo, hi = rng
        except (TypeError, ValueError):
            raise ValueError(f"bounds of `{name}` must be a pair (lo, hi)") from None
        box[name] = _check_range(name, lo, hi)
        val = start.parameters[name]
        if not box[name][0] <= val <= box[name][1]:
            raise ValueError(f"start value {name} = {val} is outside its bounds {box[name]}")
    return box


class _Continuation:
    """One run of :func:`continue_hopf`: its state, and the stages of the method as methods.

    State: the problem with its fixed parameter vector ``p_fixed`` and the free parameters
    (``f1``, ``f2``, their positions ``ip`` in y, ``i1`` that of f1); the arclength weights
    ``W`` (zero on the eigenvector); the bounds ``box`` (and ``box_idx``, by position in y);
    the bordered evaluator ``bs`` and the current normalisation vector ``c``; the options;
    the curve so far (``points``, ``events``); the step state: the current point ``y``, its
    unit tangent ``t``, the step ``h``, the turning rate ``kappa`` of the last step (None:
    a linear predictor), the count of accepted steps, and the start (``y_start``,
    ``wt_start``) for the closed-curve test.

    :meth:`begin` sets up the start point, :meth:`take_step` takes one step; each returns the
    finished :class:`HopfCurve` when the curve ends there, else None.
    """

    _COS_MAX = 0.8          # smallest cosine of the tangent's turn over an accepted step

    def __init__(self, problem: HopfProblem, start: HopfPoint, free, free_idx, p_fixed, box,
                 *, step, max_step, min_step, stop, direction, tol, max_corrector, stop_tol,
                 eigenvalues):
        self.problem, self.start, self.p_fixed, self.box = problem, start, p_fixed, box
        self.f1, self.f2 = free
        self.free_idx = free_idx
        self.max_step, self.min_step, self.stop, self.direction = (max_step, min_step, stop,
                                                                  direction)
        self.tol, self.max_corrector, self.stop_tol = tol, max_corrector, stop_tol
        self.eigenvalues = eigenvalues
        n = self.n = problem.n
        N = self.N = 3 * n + 3
        self.ip = {self.f1: 3 * n + 1, self.f2: 3 * n + 2}
        self.i1 = self.ip[self.f1]
        self.box_idx = [(self.ip[nm], lo, hi) for nm, (lo, hi) in box.items()]
        self.W = np.ones(N)
        self.W[n:3 * n] = 0.0
        self._e_last = np.zeros(N)      # e_N, the right-hand side of a bordered tangent
        self._e_last[-1] = 1.0
        self.resjac = problem._aug(free_idx)
        self.base_params = dict(zip(problem.names, (float(v) for v in p_fixed)))
        self.points: list = []
        self.events: list = []
        self.h = float(step)
        self.accepted = 0
        self.kappa = None   # (t_k - t_{k-1}) / h_{k-1}: curvature of the last step

    # -- weighted products, normalisation, tangents, correctors ---------------------------------
    def wdot(self, a, b):
        return float((self.W * a).dot(b))

    def wnorm(self, a):
        return math.sqrt(max(self.wdot(a, a), 0.0))

    def norm_c(self, y):
        n = self.n
        v = y[n:2 * n] + 1j * y[2 * n:3 * n]
        v = v / np.linalg.norm(v)
        y = y.copy()
        y[n:2 * n], y[2 * n:3 * n] = v.real, v.imag
        return y, np.concatenate([v.real, v.imag])

    def tangent(self, y, t_prev, fresh=True):
        """Exact unit (W-norm) tangent at y oriented like t_prev.

        With t_prev None (the start): a null vector of J, from the bordered system with the
        border e_p1 (nonsingular when the tangent has a p1 component, e.g. at a point located
        in p2), else e_p2, else by SVD; its orientation is arbitrary. ``fresh=False`` reuses
        the Jacobian in ``bs.M`` (already evaluated at y).
        """
        bs, N = self.bs, self.N
        if fresh:
            bs.jacobian(y)
        if t_prev is not None:
            bs.M[-1] = self.W * t_prev
            lu, piv, _rc = _factor(bs.M)
            return None if lu is None else _bordered_tangent(lu, piv, self.wnorm, N,
                                                             self._e_last)
        for k in (self.ip[self.f1], self.ip[self.f2]):     # (J in M is kept for the next)
            bs.M[-1] = 0.0
            bs.M[-1, k] = 1.0
            lu, piv, _rc = _factor(bs.M, overwrite=False)
            t = None if lu is None else _bordered_tangent(lu, piv, self.wnorm, N)
            if t is not None:
                return t
        t, _s = _null_vector(bs.M[:-1])
        t = t.real
        nt = self.wnorm(t)
        return None if nt == 0 else t / nt

    def newton_correct(self, y_base, t, h):
        """Newton's corrector (exact Jacobian at every iterate), for the fold location."""
        y_pred = y_base + h * t
        wt = self.W * t

        def rj(yy):
            r, J = self.resjac(yy, self.p_fixed, self.c)
            return np.append(r, np.dot(wt, yy - y_base) - h), np.vstack([J, wt])

        return _newton(rj, y_pred, self.tol, self.max_corrector, diverge=1e3)

    def exact_tangent_from(self, J_ext):
        """Unit tangent from the bordered Jacobian [J(y); (W t_prev)^T] at a Newton point."""
        rhs = np.zeros(self.N)
        rhs[-1] = 1.0
        t, _rc = _lu_solve(J_ext, rhs)
        nt = 0.0 if t is None else self.wnorm(t)
        return None if nt == 0 else t / nt

    def step_tangent(self, cr: _Corrected, y_lin, t, wt, h, dev):
        """Unit tangent at the corrected point of a step of length h from (y, t) (wt = W t,
        y_lin = y + h t the linear predictor, ``dev`` >= |y_pred - y_lin|), or None: step
        rejected.

        The chord tangent of :meth:`chord_tangent`; the step is rejected if the corrector
        failed or went beyond 2 h from the linear predictor, or the tangent turned too much
        (or is not defined). The W-norm |y_new - y_lin|_W is at most the 2-norm, at most
        dev + the corrector's step lengths (``cr.moved``): only where that bound is above
        2 h is the distance computed (the same decisions).
        """
        if cr.status != "converged":
            return None
        if (cr.moved + dev) * (1 + _SLACK) + _SLACK * (1 + cr.reach) > 2 * h \
                and not self.wnorm(cr.y - y_lin) <= 2 * h:
            return None
        t_new = self.chord_tangent(cr, t, wt, h)
        if t_new is None or float(wt.dot(t_new)) < self._COS_MAX:
            return None
        return t_new

    def chord_tangent(self, cr: _Corrected, t, wt, h, orient=False):
        """Unit (W-norm) tangent at the corrector's point ``cr.y`` from its last LU, oriented
        like t (wt = W t), h the arclength from the previous point; None if not defined.
        With the border wt (a step) the solve orients it (wt.t_new > 0); another border (a
        bound's) needs ``orient``.

        The chord tangent: the null vector of J(y_lu) (the bordered solve with e_N, whatever
        the border row), y_lu the predictor or the last refresh point, so no extra
        evaluation. Its error, O(|y_new - y_lu|), only steers the next predictor and the
        turn test; where the sign of its p1 component is in doubt (a sign change, or a
        component within ``_FOLD_SAFETY`` times an error estimate, turning rate times
        |y_new - y_lu|) the exact tangent at ``cr.y`` replaces it, so the fold test compares
        exact signs.
        """
        t_new = _bordered_tangent(cr.lu, cr.piv, self.wnorm, self.N, self._e_last)
        if t_new is None:
            return None
        if orient and float(wt.dot(t_new)) < 0:
            t_new = -t_new
        g0, g1 = t[self.i1], t_new[self.i1]
        if (g0 > 0) != (g1 > 0):
            return self.tangent(cr.y, t)
        # the estimate uses |t_new - t| <= 2 (unit vectors) before computing it, and
        # |y_new - y_lu|_W <= the corrector's step lengths since y_lu before computing that
        if abs(g1) > 2 * _FOLD_SAFETY / h * (cr.moved_lu * (1 + _SLACK)
                                              + _SLACK * (1 + cr.reach)):
            return t_new
        shift = _FOLD_SAFETY / h * self.wnorm(cr.y - cr.y_lu)
        if abs(g1) <= 2 * shift and abs(g1) <= shift * self.wnorm(t_new - t):
            return self.tangent(cr.y, t)
        return t_new

    # -- curve points and the result ------------------------------------------------------------
    def point(self, y, hist, iters, msg=""):
        n, f1, f2 = self.n, self.f1, self.f2
        params = dict(self.base_params)
        params[f1], params[f2] = float(y[3 * n + 1]), float(y[3 * n + 2])
        x = y[:n].copy()
        eigs = None
        if self.eigenvalues:
            eigs = self.problem.eigenvalues(x, _full_params(self.p_fixed, self.free_idx, y, n))
        v = np.empty(n, dtype=complex)      # v_re + i v_im, without the complex products
        v.real, v.imag = y[n:2 * n], y[2 * n:3 * n]
        return HopfPoint(parameters=params, free=(f1, f2), omega=float(y[3 * n]),
                         eigenvector=_canonical(v), x=x,
                         residual=float(hist[-1]), residual_history=tuple(hist),
                         iterations=iters, status="converged", message=msg,
                         eigenvalues=eigs, crossing_rate=None)

    def outcome(self, status, message):
        bs, self.bs = self.bs, None         # the run ends here: its evaluator back to the pool
        if bs is not None:
            bs.give_back(self.resjac)
        return HopfCurve(free=(self.f1, self.f2), points=tuple(self.points),
                         events=tuple(self.events), status=status, message=message)

    # -- the start and the steps ----------------------------------------------------------------
    def begin(self) -> HopfCurve | None:
        """The start point and its exact tangent, oriented by ``direction``; the stop
        predicate at the start."""
        start, ip, f1, f2 = self.start, self.ip, self.f1, self.f2
        v0 = start.eigenvector
        y = np.concatenate([start.x, v0.real, v0.imag, [start.omega],
                            [start.parameters[f1]], [start.parameters[f2]]])
        y, self.c = self.norm_c(y)
        bs = self.bs = _Bordered.take(self.resjac, self.p_fixed, self.c,
                                      self.problem._aug_chord(self.free_idx))
        self.points.append(self.point(y, (start.residual,), 0, "start"))
        # the start's tangent, or the one the last run left with bs if it started here (the
        # other direction of a curve: the same y, p and c, so the same tangent), used once
        key = (y.tobytes(), bs.data.tobytes())
        if bs.start_tangent is not None and bs.start_tangent[0] == key:
            t = bs.start_tangent[1]
            bs.start_tangent = None
        else:
            t = self.tangent(y, None)
            if t is None or not np.all(np.isfinite(t)):
                return self.outcome("singular", "no tangent at the start point")
            # the start must be a regular point: the bordered system must be nonsingular
            t = self.tangent(y, t, fresh=False)
            if t is None:
                return self.outcome("singular", "singular augmented Jacobian at the start "
                                                "(a branch point or a degenerate Hopf point)")
            bs.start_tangent = (key, t)
        lead = ip[f1] if abs(t[ip[f1]]) > 1e-8 else ip[f2]
        if np.sign(t[lead]) != self.direction:
            t = -t
        if self.stop is not None:
            why = self.stop(self.points[0])
            if why:
                self.events.append(HopfCurveEvent("stop", 0, self.points[0], None, str(why)))
                return self.outcome("stopped", f"stop predicate fired at the start: {why}")
        self.y, self.t = y, t
        self.y_start, self.t_start = y.copy(), t.copy()
        self.wt_start = self.W * self.t_start
        return None

    def take_step(self) -> HopfCurve | None:
        """One pseudo-arclength step from (y, t) with step h: predictor, chord corrector,
        tangent; a rejected step halves h. An accepted step is checked in turn for a bound
        crossed (its end replaced by the point on the bound), the stop predicate and a fold
        in p1, then the curve moves on (:meth:`advance`) unless it closed."""
        y, t, h = self.y, self.t, self.h
        wt = self.W * t
        y_lin = y + h * t
        if self.kappa is None:
            y_pred, dev = y_lin, 0.0
        else:                       # dev >= |y_pred - y_lin| (for step_tangent's test)
            y_pred = y_lin + (0.5 * h * h) * self.kappa
            dev = 0.5 * h * h * math.sqrt(float(self.kappa.dot(self.kappa)))
        cr = _chord_correct(self.bs, y_pred, wt, float(wt.dot(y)) + h, self.tol,
                            self.max_corrector)
        t_new = self.step_tangent(cr, y_lin, t, wt, h, dev)
        if t_new is None:
            self.h = h = h * 0.5
            if h < self.min_step:
                return self.outcome("step-too-small",
                                    f"corrector failed at the minimum step "
                                    f"{self.min_step:.3g} after {self.accepted} steps "
                                    f"({cr.message})")
            return None
        self.accepted += 1
        y_new, hist, it = cr.y, cr.hist, cr.iters
        h_eff = h

        # ends of the requested ranges: replace the step's end by the point on the bound
        hit = None
        if any(not lo <= y_new[k] <= hi for k, lo, hi in self.box_idx):
            cb, name, edge = self.locate_bound(y, y_new, t, t_new, h)
            side = "upper" if edge == self.box[name][1] else "lower"
            yb = cb.y
            h_eff = self.wdot(t, yb - y)
            tb = None
            if cb.status == "converged":    # (the chord tangent's error scales with 1 / h_eff)
                tb = (self.chord_tangent(cb, t, wt, h_eff, orient=True) if h_eff > 0
                      else self.tangent(yb, t))
            if tb is None:
                return self.bound_not_located(name, edge, side, cb.message)
            y_new, hist, it, t_new = yb, cb.hist, cb.iters, tb
            hit = (name, edge, side)

        kappa_step = (t_new - t) / h_eff if h_eff > 0 else np.zeros(self.N)
        pt = self.point(y_new, hist, it, "" if hit is None else
                        f"on the {hit[2]} bound {hit[0]} = {hit[1]:g}")
        if self.stop is not None:
            why = self.stop(pt)
            if why:
                return self.stopped(y, t, wt, h_eff, kappa_step, pt, why)

        # fold in p1: sign change of the tangent's p1 component
        g0, g1 = t[self.i1], t_new[self.i1]
        if g0 != 0 and g1 != 0 and (g0 > 0) != (g1 > 0):
            self.add_fold(y, t, h_eff, g0, g1, (y_new, hist, it, t_new))

        if hit is not None:
            return self.reached_bound(pt, *hit)
        self.points.append(pt)
        # closed curve: back at the start, having passed its normal plane (the W-norm is at
        # least the p1 component's modulus: that test first)
        y_start, wt_start = self.y_start, self.wt_start
        if self.accepted >= 3 and abs(y_new[self.i1] - y_start[self.i1]) <= h \
                and self.wnorm(y_new - y_start) <= h \
                and float(wt_start.dot(y_start - y)) > 0 >= float(wt_start.dot(y_start - y_new)):
            return self.outcome("closed", f"the curve closed on its start after "
                                          f"{self.accepted} steps")
        return self.advance(y_new, t_new, kappa_step, it, cr.refreshes)

    def advance(self, y, t, kappa, iters, refreshes) -> HopfCurve | None:
        """Move to the accepted point (y, t); renormalise the eigenvector (new c, exact
        tangent) when it has grown; grow the step after an easy corrector."""
        n = self.n
        vr, vi = y[n:2 * n], y[2 * n:3 * n]
        if float(vr.dot(vr) + vi.dot(vi)) > 4.0:
            y, self.c = self.norm_c(y)
            self.bs.set_c(self.c)
            t2 = self.tangent(y, t)
            if t2 is None:
                return self.outcome("singular", f"singular augmented Jacobian after "
                                                f"{self.accepted} steps")
            t, kappa = t2, None       # the eigenvector's scale changed: a linear predictor
        self.y, self.t, self.kappa = y, t, kappa
        if iters <= 4 and refreshes == 0:
            self.h = min(1.5 * self.h, self.max_step)
        return None

    # -- events ---------------------------------------------------------------------------------
    def locate_bound(self, y_in, y_out, t_in, t_out, h_io):
        """Point on the first bound crossed between y_in (inside) and y_out (outside).

        The augmented system with the bounded parameter held on the bound (the other free
        parameter solved for), by the chord corrector of the curve's own bordered system
        with the border row e_k (k the bounded parameter's position; the chord refreshes J
        where it contracts slowly, so the iteration limit and divergence threshold are
        Newton's, :data:`_BOUND_ITER` and ``location._DIVERGE``), from the quadratic arc
        through y_in with tangents t_in, t_out at arclength 0, h_io.
        """
        ip, N = self.ip, self.N
        best = None
        for name, (lo, hi) in self.box.items():
            a, b = y_in[ip[name]], y_out[ip[name]]
            for edge in (lo, hi):
                if (a - edge) * (b - edge) <= 0 and b != a and (b < lo or b > hi):
                    s = (edge - a) / (b - a)
                    if best is None or s < best[0]:
                        best = (s, name, edge)
        s, name, edge = best
        k = ip[name]
        kappa = (t_out - t_in) / h_io
        s *= h_io                     # arclength of the chord's crossing; one Newton step on
        a_s = t_in[k] + s * kappa[k]  # the arc's k-component for the arc's own crossing
        if a_s != 0:
            s_arc = s - (y_in[k] + s * t_in[k] + 0.5 * s * s * kappa[k] - edge) / a_s
            if 0 <= s_arc <= 2 * h_io:
                s = s_arc
        yg = y_in + s * t_in + (0.5 * s * s) * kappa
        e_k = np.zeros(N)
        e_k[k] = 1.0
        cr = _chord_correct(self.bs, yg, e_k, edge, self.tol, _BOUND_ITER, _DIVERGE, fix=k)
        return cr, name, edge

    def bound_not_located(self, name, edge, side, bmsg) -> HopfCurve:
        """End at the last point inside: a bound was crossed but the point on it not found."""
        points = self.points
        self.events.append(HopfCurveEvent("bound", len(points) - 1, points[-1], name,
                                          f"{side} bound {name} = {edge:g} crossed, but "
                                          f"the point on it was not located ({bmsg}); "
                                          f"the last point inside is reported"))
        return self.outcome("bound", f"crossed the {side} bound of `{name}` after "
                                     f"{self.accepted} steps")

    def reached_bound(self, pt, name, edge, side) -> HopfCurve:
        """End on the point ``pt`` located on a bound."""
        self.points.append(pt)
        self.events.append(HopfCurveEvent("bound", len(self.points) - 1, pt, name,
                                          f"{side} bound {name} = {edge:g} reached"))
        return self.outcome("bound", f"reached the {side} bound of `{name}` ({edge:g}) after "
                                     f"{self.accepted} steps")

    def stopped(self, y, t, wt, h_eff, kappa_step, pt, why) -> HopfCurve:
        """End where the stop predicate fired at ``pt`` (the step's end from y): bisection in
        arclength, to ``stop_tol``, for the last point where it returns None."""
        s_lo, s_hi, inside, outside, why_last = 0.0, h_eff, None, pt, str(why)
        while s_hi - s_lo > self.stop_tol:
            s = 0.5 * (s_lo + s_hi)
            cs = _chord_correct(self.bs, y + s * t + (0.5 * s * s) * kappa_step, wt,
                                float(wt.dot(y)) + s, self.tol, self.max_corrector)
            if cs.status != "converged":
                break
            ps_ = self.point(cs.y, cs.hist, cs.iters)
            w_ = self.stop(ps_)
            if w_:
                s_hi, outside, why_last = s, ps_, str(w_)
            else:
                s_lo, inside = s, ps_
        if inside is not None:
            self.points.append(inside)
        self.events.append(HopfCurveEvent("stop", len(self.points) - 1, self.points[-1], None,
                                          why_last, outside=outside))
        return self.outcome("stopped", f"stop predicate fired after {self.accepted} steps: "
                                       f"{why_last}")

    def locate_fold(self, y0, t0, h0, g0, g1, fallback):
        """Zero of the tangent's p1 component in arclength s in (0, h0): Illinois method."""
        i1 = self.i1
        a_s, b_s, ga, gb = 0.0, h0, g0, g1
        yf, fh, fit, tf = fallback
        side = 0
        for _ in range(60):
            s = (a_s * gb - b_s * ga) / (gb - ga)
            ys, sh, sit, sst, _m, Jx = self.newton_correct(y0, t0, s)
            ts = self.exact_tangent_from(Jx) if sst == "converged" else None
            if ts is None:
                break
            yf, fh, fit, tf = ys, sh, sit, ts
            gs = ts[i1]
            if abs(gs) <= 1e-13 or (b_s - a_s) <= 1e-15 * max(1.0, h0):
                break
            if np.sign(gs) == np.sign(ga):
                a_s, ga = s, gs
                if side == -1:
                    gb *= 0.5
                side = -1
            else:
                b_s, gb = s, gs
                if side == 1:
                    ga *= 0.5
                side = 1
        return self.point(yf, fh, fit, f"fold in {self.f1} (tangent component {tf[i1]:.2g})")

    def add_fold(self, y0, t0, h0, g0, g1, fallback):
        """Locate the fold in p1 within the step from y0 and add it (point and event)."""
        f1, f2 = self.f1, self.f2
        fp = self.locate_fold(y0, t0, h0, g0, g1, fallback)
        self.points.append(fp)
        self.events.append(HopfCurveEvent(
            "fold", len(self.points) - 1, fp, f1,
            f"fold of the Hopf curve in `{f1}` at {f1} = {fp.parameters[f1]:.12g}, "
            f"{f2} = {fp.parameters[f2]:.12g}"))

def continue_hopf(problem: HopfProblem, start: HopfPoint, free: Sequence[str],
                  bounds: Mapping | None = None, *, step: float = 0.05,
                  max_step: float | None = None, min_step: float | None = None,
                  max_steps: int = 500, stop: Callable | None = None, direction: int = 1,
                  tol: float = 1e-11, max_corrector: int = 8, stop_tol: float = 1e-9,
                  eigenvalues: bool = False) -> HopfCurve:
    """Continue a curve of Hopf points in two named parameters by pseudo-arclength.

    The unknowns are y = (x, v_re, v_im, omega, p1, p2); the 3n + 2 augmented equations
    define a curve. Arclength is measured on (x, omega, p1, p2) (the eigenvector, whose scale
    is fixed by the normalisation, is left out). A step from y_k with unit tangent t:

    * predictor y_k + h t + (h^2 / 2) kappa, kappa = (t - t_prev) / h_prev the tangent's
      turning rate over the last step (none on the first step and after a change of the
      normalisation vector c). It only sets the corrector's starting point: the point is
      defined by the augmented system and the hyperplane (W t).(y - y_k) = h.
    * chord (Shamanskii) corrector on that bordered system (:func:`~.corrector._chord_correct`): the
      bordered Jacobian [J; (W t)^T] is evaluated and factorised once, at the predictor;
      an iteration costs a residual-only evaluation and a back-substitution; J is
      re-evaluated and refactorised at the current iterate only when the residual contracts
      by less than 4 per iteration, or too slowly to reach ``tol`` within ``max_corrector``.
      Convergence is tested on the true residual 2-norm of the full bordered system: every
      accepted point satisfies it to ``tol``.
    * tangent at the new point from the corrector's last factorisation,
      [J(y_lu); (W t)^T] t_new = e_N, y_lu the predictor or the last refresh point (the
      chord tangent: no extra evaluation; its error, O(|y_new - y_lu|), only steers the
      next predictor and the turn test). Where the sign of its p1 component is in doubt (a
      sign change, or a component within ``_FOLD_SAFETY`` times an error estimate, turning
      rate times |y_new - y_lu|) the exact tangent at y_new replaces it, so the fold test
      compares exact signs.

    Exact tangents (J evaluated at the point) are used at the start (a null vector of J by
    the bordered system with border e_p1, else e_p2, else by SVD, then refined with the
    border W t), after a change of c, on a bound, and in the fold location. Folds are
    located by the Illinois method on the exact tangent's p1 component, with Newton's
    corrector (:func:`_newton`) at each trial arclength; bound points by the chord
    corrector of the same bordered system with the border row e_k (the bounded unknown held
    on the bound, the other free parameter solved for), from the quadratic arc through the
    step's end points (:meth:`_Continuation.locate_bound`); both to ``tol``.

    The step is halved when the corrector fails or the tangent turns by more than ~37
    degrees, and grown by 1.5 (up to ``max_step``) after a corrector that converged in <= 4
    iterations without a Jacobian refresh (a predictor well inside the chord method's fast
    contraction range, where Newton's method needs <= 3 iterations).

    Parameters
    ----------
    problem : the problem.
    start : a converged HopfPoint of ``problem`` (e.g. from :func:`locate_hopf`).
    free : the two parameter names (p1, p2); folds are reported in p1.
    bounds : {name: (lo, hi)} for either free parameter; the curve stops on the first bound
        it meets, with the end point located exactly on it ("bound" event).
    step, max_step, min_step : initial, largest (default 4 step) and smallest (default
        step / 1024) arclength step.
    max_steps : limit on accepted steps.
    stop : optional predicate point -> str | None, called on every new point; a string
        stops the curve at the (bisected, to ``stop_tol`` in arclength) last point where it
        returns None, reported as a "stop" event with that string.
    direction : +1 or -1: the sign of the initial tangent component in p1 (in p2 if the
        start is a fold in p1).
    tol : corrector tolerance on the residual 2-norm.
    max_corrector : corrector iteration limit (corrections per step, chord or Newton).
    stop_tol : arclength resolution of a "stop" event.
    eigenvalues : compute the pencil's eigenvalues at every point (one eigensolve each).
    """
    (f1, f2), free_idx = _free_indices(problem, free, 2)
    if not isinstance(start, HopfPoint):
        raise ValueError("`start` must be a HopfPoint")
    if start.status != "converged":
        raise ValueError(f"`start` is not converged (status {start.status!r})")
    if direction not in (1, -1):
        raise ValueError("`direction` must be +1 or -1")
    max_step, min_step = _check_steps(step, max_step, min_step, max_steps)
    if not (tol > 0 and math.isfinite(tol)):
        raise ValueError("`tol` must be finite and > 0")
    p_fixed = problem.parameter_vector(start.parameters)
    box = _check_bounds(problem, bounds, (f1, f2), start)
    run = _Continuation(problem, start, (f1, f2), free_idx, p_fixed, box, step=step,
                        max_step=max_step, min_step=min_step, stop=stop, direction=direction,
                        tol=tol, max_corrector=max_corrector, stop_tol=stop_tol,
                        eigenvalues=eigenvalues)
    end = run.begin()
    while end is None and run.accepted < int(max_steps):
        end = run.take_step()
    if end is None:
        end = run.outcome("max-steps", f"stopped after max_steps = {max_steps} steps")
    return end
