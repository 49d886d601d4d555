"""Hopf curves of model B (``lb16``) in (omega_bar, mu).

:func:`hopf_curve` continues the Hopf curve in (omega_bar, mu) with
:func:`~aeroflutter.solvers.bifurcation.continue_hopf`, stops where the fixed point leaves the
frozen region (event "region-boundary", naming the boundary), and samples it on an
omega_bar grid for tables, with Delta mu and delta mu of eq. (23) between the systems.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ...solvers.bifurcation import continue_hopf, locate_hopf, locate_hopf_many
from .branch import (BOUNDARY_NAMES, LB16Hopf, REGION_SWITCHES, SYSTEMS, _BOUNDARY_ORDER,
                     _as_model, _check_system, _mu_range)
from .hopf import HopfEvent, _lyapunov, find_hopf_points
from .layout import SWITCH, X9, X13
from ...resultview import result_type


#: relative tolerance on omega_bar grid values when matching curve points [1]
_GRID_RTOL = 1e-9


# ---------------------------------------------------------------------------------------------
# Hopf curves in (omega_bar, mu)
# ---------------------------------------------------------------------------------------------
@result_type
@dataclass(frozen=True)
class CurveEvent:
    """A special point of a Hopf curve in (omega_bar, mu).

    Attributes
    ----------
    kind : "region-boundary" (the fixed point reaches a discontinuity surface: the frozen
        problem no longer describes the model beyond it), "bound" (an end of the omega_bar
        or mu range), "fold" (the curve turns back in omega_bar).
    omega_bar, mu : the last point of the curve in the frozen region / on the bound / at the
        fold [1].
    boundary : for "region-boundary", the surface reached (:data:`BOUNDARY_NAMES`), else
        None; for "bound", the bounded parameter ("omega_bar" or "mu").
    region_beyond : region of the fixed point just past a "region-boundary" event.
    message : human-readable account.
    """

    kind: str
    omega_bar: float
    mu: float
    boundary: str | None
    region_beyond: int | None
    message: str

    def to_dict(self) -> dict:
        return {"kind": self.kind, "omega_bar": self.omega_bar, "mu": self.mu,
                "boundary": self.boundary, "region_beyond": self.region_beyond,
                "message": self.message}


@result_type(rows="events")
@dataclass(frozen=True)
class LBHopfCurve:
    """A continued Hopf curve of one system in (omega_bar, mu), switches frozen.

    Attributes
    ----------
    system : "full" or "simplified".
    start : the :class:`HopfEvent` (the flutter boundary at ``start_omega_bar``) the curve
        was continued from.
    switches : (4,) frozen switch values of the curve's problem.
    omega_bar, mu, omega : (N,) along the curve in increasing arclength from its
        lower-omega_bar end [1], [1], [rad/S].
    theta, x9, x13 : (N,) equilibrium pitch [rad], lagged normal force C'_N [1] and x13
        [rad] of the fixed point along the curve.
    x9_minus_CN1, x13_minus_alpha1 : (N,) distances to the vortex and stall surfaces.
    region : (N,) region of the fixed point (1, 2, 3; seed 001, Fig. 11).
    points : the :class:`~aeroflutter.solvers.bifurcation.HopfPoint` tuple of the ``ln_mu``
        problem (parameters in ``ln_mu``).
    events : :class:`CurveEvent` tuple (low-omega_bar end first).
    status : "ok" (both ends reached a bound or a region boundary), "no-start" (no generic
        Hopf flutter point at any start candidate), or the status of a continuation that
        ended otherwise ("max-steps", "step-too-small", "singular").
    message : human-readable account.
    """

    system: str
    start: HopfEvent | None
    switches: np.ndarray
    omega_bar: np.ndarray
    mu: np.ndarray
    omega: np.ndarray
    theta: np.ndarray
    x9: np.ndarray
    x13: np.ndarray
    x9_minus_CN1: np.ndarray
    x13_minus_alpha1: np.ndarray
    region: np.ndarray
    points: tuple
    events: tuple
    status: str
    message: str

    def to_dict(self) -> dict:
        return {"system": self.system, "omega_bar": self.omega_bar.tolist(),
                "mu": self.mu.tolist(), "omega": self.omega.tolist(),
                "x9": self.x9.tolist(), "x13": self.x13.tolist(),
                "region": [int(r) for r in self.region],
                "events": [e.to_dict() for e in self.events],
                "switches": [int(v) for v in self.switches],
                "status": self.status, "message": self.message}


@result_type
@dataclass(frozen=True)
class CurveSample:
    """One Hopf point of one system at a grid omega_bar (a table entry).

    Attributes
    ----------
    omega_bar : [1].
    mu : Hopf (or flutter-boundary) mass ratio [1]; None when there is none.
    omega : frequency [rad/S] or None.
    region : region of the fixed point, or None.
    x9, x13 : fixed-point C'_N [1] and pitch [rad], or None.
    kind : "hopf" or "boundary" (a fill-in from a search whose flutter boundary is a
        boundary event), None when ``mu`` is None.
    source : "curve" (located by Newton in mu at this omega_bar, seeded from a continued
        segment), "search" (no segment covers this omega_bar and the flutter boundary of
        :func:`find_hopf_points` here is not a generic Hopf point, or there is none, so no
        segment could start: ``status`` is the search's), "none" (``fill=False``).
    residual : augmented Newton residual [1] or None; iterations : Newton iterations.
    status : "converged", "not-converged", "outside-curve", or a :class:`HopfSearch` status.
    message : human-readable account.
    l1 : first Lyapunov coefficient of the frozen-branch system (:data:`L1_NOTE`) at a
        Hopf entry, else None; criticality : its reading ("supercritical", ...), else None.
    """

    omega_bar: float
    mu: float | None
    omega: float | None
    region: int | None
    x9: float | None
    x13: float | None
    kind: str | None
    source: str
    residual: float | None
    iterations: int
    status: str
    message: str
    l1: float | None = None
    criticality: str | None = None


@result_type
@dataclass(frozen=True)
class HopfTableRow:
    """A row of the Hopf table: both systems at one omega_bar and eq. (23).

    Attributes
    ----------
    omega_bar : [1].
    full, simplified : :class:`CurveSample` of each system (None when not computed).
    delta_mu : Delta mu = |mu_f - mu_s| (eq. 23) [1], None unless both exist.
    rel_delta_mu : delta mu = Delta mu / mu_f (eq. 23) [1], None unless both exist.
    """

    omega_bar: float
    full: CurveSample | None
    simplified: CurveSample | None
    delta_mu: float | None
    rel_delta_mu: float | None

    def to_dict(self) -> dict:
        out = {"omega_bar": self.omega_bar}
        for tag, smp in (("f", self.full), ("s", self.simplified)):
            out.update({f"mu_{tag}": None if smp is None else smp.mu,
                        f"x9_{tag}": None if smp is None else smp.x9,
                        f"x13_{tag}": None if smp is None else smp.x13,
                        f"region_{tag}": None if smp is None else smp.region,
                        f"kind_{tag}": None if smp is None else smp.kind,
                        f"l1_{tag}": None if smp is None else smp.l1,
                        f"source_{tag}": None if smp is None else smp.source,
                        f"status_{tag}": None if smp is None else smp.status})
        out.update({"delta_mu": self.delta_mu, "rel_delta_mu": self.rel_delta_mu})
        return out


@result_type(rows="table")
@dataclass(frozen=True)
class HopfCurves:
    """Hopf curves of one or both systems and the sampled table.

    Attributes
    ----------
    curves : {system: tuple of :class:`LBHopfCurve` segments} in the order they were
        started (one segment per frozen region the flutter boundary passes through; a
        single "no-start" segment when none could start).
    table : :class:`HopfTableRow` tuple on the omega_bar grid (empty when no grid asked).
    omega_bar_range, mu_range : the continuation bounds [1].
    fixed : named parameter values held fixed (omega_bar and mu excluded).
    status : "ok" when every segment has status "ok", else "partial".
    message : human-readable account.
    """

    curves: dict
    table: tuple
    omega_bar_range: tuple
    mu_range: tuple
    fixed: dict
    status: str
    message: str


def _grid(lo, hi, step) -> np.ndarray:
    if not (step > 0 and math.isfinite(step)):
        raise ValueError(f"`step` must be finite and > 0, got {step!r}")
    n = int(math.floor((hi - lo) / step * (1 + 1e-12) + 1e-9))
    g = lo + step * np.arange(n + 1)
    return np.round(g, 12)


def _live_stop(setup_ln: LB16Hopf, frozen: tuple):
    """Stop predicate: the live switch state (x_hat tie excluded) differs from ``frozen``."""

    def stop(pt):
        bp = setup_ln.at_state(pt.parameters, pt.x)
        if bp.state == frozen:
            return None
        changed = [k for k in _BOUNDARY_ORDER
                   if bp.state[REGION_SWITCHES.index(k)] != frozen[REGION_SWITCHES.index(k)]]
        return " and ".join(BOUNDARY_NAMES[k] for k in changed)

    return stop


def _continue_one(setup_ln: LB16Hopf, start: HopfEvent, w_range, mu_range, step, max_steps):
    """Continue both ways from ``start``; returns (points, events, status, message)."""
    frozen = tuple(int(start.switches[i]) for i in REGION_SWITCHES)
    problem = setup_ln.problem(start.switches)
    hp = start.point
    vals = dict(hp.parameters)
    vals["ln_mu"] = math.log(vals.pop("mu"))
    vals = {n: vals[n] for n in setup_ln.names}
    # the seed's eigenvalues and crossing rates are not used (the curve's start point is
    # continue_hopf's own): not computed
    seed = locate_hopf(problem, hp.x, vals, "ln_mu", omega0=hp.omega, v0=hp.eigenvector,
                       eigenvalues=False, rates=False)
    if seed.status != "converged":
        return (), (), "singular", f"the start point did not converge in ln_mu: {seed.message}"
    bounds = {"omega_bar": tuple(w_range), "ln_mu": (math.log(mu_range[0]),
                                                     math.log(mu_range[1]))}
    stop = _live_stop(setup_ln, frozen)
    pieces, events, statuses, msgs = [], [], [], []
    for direction in (-1, 1):
        curve = continue_hopf(problem, seed, ("omega_bar", "ln_mu"), bounds, step=step,
                              max_step=4 * step, max_steps=max_steps, stop=stop,
                              direction=direction, eigenvalues=False)
        pts = list(curve.points)
        evs = []
        for ev in curve.events:
            w, mu = ev.point["omega_bar"], math.exp(ev.point["ln_mu"])
            if ev.kind == "stop":
                beyond = None
                if ev.outside is not None:
                    beyond = setup_ln.at_state(ev.outside.parameters, ev.outside.x).region
                evs.append(CurveEvent("region-boundary", w, mu, ev.message, beyond,
                                      f"the fixed point reaches the {ev.message} at "
                                      f"omega_bar = {w:.10g}, mu = {mu:.10g} (region "
                                      f"{start.region} -> {beyond}): the curve of the frozen "
                                      f"problem ends here"))
            elif ev.kind == "bound":
                name = "mu" if ev.parameter == "ln_mu" else ev.parameter
                evs.append(CurveEvent("bound", w, mu, name, None, ev.message.replace(
                    "ln_mu", "ln(mu)")))
            else:
                evs.append(CurveEvent(ev.kind, w, mu, None, None, ev.message.replace(
                    "ln_mu", "ln(mu)")))
        if direction == -1:
            pts, evs = pts[::-1], evs[::-1]
        pieces.append(pts)
        events.append(evs)
        statuses.append(curve.status)
        msgs.append(f"{'decreasing' if direction < 0 else 'increasing'} omega_bar: "
                    f"{curve.message}")
    joined = pieces[0] + pieces[1][1:]
    points = []
    for pt in joined:      # a start on a bound is repeated as that bound's end point
        if points and abs(pt["omega_bar"] - points[-1]["omega_bar"]) <= 1e-13 \
                and abs(pt["ln_mu"] - points[-1]["ln_mu"]) <= 1e-13:
            continue
        points.append(pt)
    points = tuple(points)
    events = tuple(events[0] + events[1])
    ok = all(st in ("bound", "stopped") for st in statuses)
    status = "ok" if ok else next(st for st in statuses if st not in ("bound", "stopped"))
    return points, events, status, "; ".join(msgs)


def _curve_result(setup_ln: LB16Hopf, system, start, points, events, status, message):
    n = len(points)
    arr = {k: np.empty(n) for k in ("w", "mu", "om", "th", "x9", "x13", "d9", "d13")}
    region = np.zeros(n, dtype=int)
    bps = setup_ln.at_states([pt.parameters for pt in points], [pt.x for pt in points])
    for i, (pt, bp) in enumerate(zip(points, bps)):
        arr["w"][i], arr["mu"][i] = pt["omega_bar"], math.exp(pt["ln_mu"])
        arr["om"][i], arr["th"][i] = pt.omega, pt.x[X13]
        arr["x9"][i], arr["x13"][i] = pt.x[X9], pt.x[X13]
        arr["d9"][i], arr["d13"][i] = bp.x9_minus_CN1, bp.x13_minus_alpha1
        region[i] = bp.region
    return LBHopfCurve(system=system, start=start,
                       switches=(np.zeros(len(SWITCH)) if start is None
                                 else start.switches.copy()),
                       omega_bar=arr["w"], mu=arr["mu"], omega=arr["om"], theta=arr["th"],
                       x9=arr["x9"], x13=arr["x13"], x9_minus_CN1=arr["d9"],
                       x13_minus_alpha1=arr["d13"], region=region, points=tuple(points),
                       events=tuple(events), status=status, message=message)


def _curve_start(setup: LB16Hopf, curve: LBHopfCurve, w: float, fixed: dict):
    """(x0, omega0, v0, values) of Newton in mu at omega_bar = w, seeded from the curve's
    interpolated point and eigenvector; None when w is off the curve. ``fixed``: the
    set-up's values with the segment's fixed parameters (:func:`_segment_values`)."""
    wb = curve.omega_bar
    if wb.size < 1:
        return None
    best = None
    # the intervals [wb[i], wb[i + 1]] that hold w (to _GRID_RTOL), found at once
    lo, hi = np.minimum(wb[:-1], wb[1:]), np.maximum(wb[:-1], wb[1:])
    slack = _GRID_RTOL * abs(w)
    for i in np.flatnonzero((lo - slack <= w) & (w <= hi + slack)).tolist():
        a, b = wb[i], wb[i + 1]
        t = 0.0 if a == b else min(max((w - a) / (b - a), 0.0), 1.0)
        j = i if t < 0.5 else i + 1
        mu0 = math.exp((1 - t) * math.log(curve.mu[i]) + t * math.log(curve.mu[i + 1]))
        cand = (i, t, j, mu0)
        if best is None or mu0 > best[3]:     # a fold: the upper branch
            best = cand
    if best is None:
        if wb.size == 1 and abs(wb[0] - w) <= _GRID_RTOL * max(1.0, abs(w)):
            best = (0, 0.0, 0, float(curve.mu[0]))
        else:
            return None
    i, t, j, mu0 = best
    pts = curve.points
    k = min(i + 1, len(pts) - 1)
    x0 = (1 - t) * pts[i].x + t * pts[k].x
    om0 = (1 - t) * pts[i].omega + t * pts[k].omega
    vals = dict(fixed)
    vals.update(omega_bar=float(w), mu=float(mu0))
    return x0, om0, pts[j].eigenvector, vals


def _segment_values(setup: LB16Hopf, curve: LBHopfCurve) -> dict:
    """The set-up's values with those of the segment's points (the parameters other than
    omega_bar and ln_mu are the same at every point of a continued segment)."""
    return setup.merged(**{n: v for n, v in curve.points[0].parameters.items()
                           if n in setup.names})


def _sample_curve_many(setup: LB16Hopf, curve: LBHopfCurve, ws, tol: float) -> dict:
    """{w: (CurveSample without l1, HopfPoint) or None (w off the curve)} for every w of
    ``ws``: Newton in mu at omega_bar = w from the curve (:func:`_curve_start`), the solves
    of all of them batched (:func:`~aeroflutter.solvers.bifurcation.location.locate_hopf_many`:
    each point the one :func:`~aeroflutter.solvers.bifurcation.locate_hopf` gives)."""
    fixed = _segment_values(setup, curve) if curve.points else None
    starts = {w: _curve_start(setup, curve, w, fixed) for w in ws}
    on = [w for w, s in starts.items() if s is not None]
    hps = locate_hopf_many(setup.problem(curve.switches), [starts[w][0] for w in on],
                           [starts[w][3] for w in on], "mu", [starts[w][1] for w in on],
                           [starts[w][2] for w in on], tol=tol)
    bps = setup.at_states([hp.parameters for hp in hps], [hp.x for hp in hps])
    out = dict.fromkeys(ws)
    for w, hp, bp in zip(on, hps, bps):
        out[w] = (_curve_sample(curve, w, hp, bp), hp)
    return out


def _curve_sample(curve: LBHopfCurve, w: float, hp, bp):
    """The table entry (without l1) of the point ``hp`` located at omega_bar = w on
    ``curve``, its fixed point classified as ``bp`` (:meth:`LB16Hopf.at_state`)."""
    status, msg = hp.status, hp.message
    frozen = tuple(int(curve.switches[q]) for q in REGION_SWITCHES)
    if status == "converged" and bp.state != frozen:
        status = "not-converged"
        msg += "; the located point lies outside the curve's frozen region"
    ok = status == "converged"
    return CurveSample(omega_bar=float(w), mu=float(hp["mu"]) if ok else None,
                       omega=float(hp.omega) if ok else None, region=bp.region if ok else None,
                       x9=float(hp.x[X9]) if ok else None, x13=float(hp.x[X13]) if ok else None,
                       kind="hopf" if ok else None, source="curve", residual=hp.residual,
                       iterations=hp.iterations, status=status, message=msg, l1=None,
                       criticality=None)


def hopf_curve(model, system: str = "both", omega_bar_range=(0.4, 1.2), *,
               step: float | None = None, start_omega_bar: float | None = None,
               mu_range=(1.0, 5000.0), fill: bool = True, options=None,
               u_star: str = "tied", arclength_step: float = 0.05, max_steps: int = 2000,
               tol: float = 1e-12, lyapunov: bool = True, fast: bool = False,
               kernel=None, **fixed) -> HopfCurves:
    """Hopf curves in (omega_bar, mu) for one or both systems, and the eq. (23) table.

    For each system, the grid omega_bar values (``step``; without a table, 9 values across
    the range, or ``start_omega_bar`` alone) are visited in increasing order:

    1. if a curve segment already covers the value, the table entry is located there
       directly: Newton in mu (the ``mu`` problem, the segment's frozen switches) from the
       segment's interpolated point and eigenvector (source "curve");
    2. otherwise :func:`find_hopf_points` runs there; when its flutter boundary is a
       generic Hopf point, a new segment starts from it: the problem frozen at its switch
       state, relocated in ln mu and continued both ways by
       :func:`~aeroflutter.solvers.bifurcation.continue_hopf` in (omega_bar, ln mu) within the
       ranges, stopping where the fixed point's live switch state (the x_hat tie ``xhat_x10``
       excluded) leaves the frozen one ("region-boundary", naming the surface, located to
       1e-9 in arclength). When the flutter boundary is a boundary event or there is none,
       the search result is the entry (source "search") and no segment starts.

    ln mu rather than mu is continued so that a step means the same on curves whose mu
    spans decades (theta0 = 18 deg, spec). Where segments overlap at a grid value, the
    entry with the largest mu is kept (the flutter boundary is the highest crossing).
    Delta mu and delta mu (eq. 23) where both systems have a value.

    Parameters
    ----------
    model : :class:`LB16` or :class:`LBParameters` (with ``options``).
    system : "full", "simplified" or "both".
    omega_bar_range : (lo, hi) continuation bounds and table range, 0 < lo < hi.
    step : table spacing in omega_bar (None: no table).
    start_omega_bar : start the (single) first segment here instead of at the grid values
        (no further segments are started unless ``step`` is given).
    mu_range : (lo, hi) bounds in mu for the searches and the continuation.
    fill : start new segments (or report the search) off the existing segments; without
        it only the first segment is computed and entries off it are "outside-curve".
    arclength_step : initial continuation step in (x, omega, omega_bar, ln mu); the
        largest is 4 times it.
    max_steps : continuation step limit per direction and segment.
    tol : Newton tolerance on the augmented residual.
    lyapunov : compute the first Lyapunov coefficient of every table entry (default True;
        without it the entries' ``l1`` and ``criticality`` are None, and the curves and mu
        values are unchanged).
    fast : the searches that start segments use the ``fast`` route of
        :func:`find_hopf_points` (same located mu to Newton's tolerance; a narrower
        detection margin, see there).
    kernel : "compiled", "vm" or "auto" (None: the model's): the path of the CasADi
        evaluations (:mod:`aeroflutter.kernels`).
    **fixed : other named parameters (e.g. ``theta0``), overriding the model's.
    """
    systems = SYSTEMS if system == "both" else (_check_system(system),)
    try:
        w_lo, w_hi = (float(v) for v in omega_bar_range)
    except (TypeError, ValueError):
        raise ValueError(f"`omega_bar_range` must be two numbers (lo, hi), got "
                         f"{omega_bar_range!r}") from None
    if not (math.isfinite(w_lo) and math.isfinite(w_hi)) or w_lo <= 0:
        raise ValueError(f"`omega_bar_range` must be finite with lo > 0, got ({w_lo}, {w_hi})")
    if not w_lo < w_hi:
        raise ValueError(f"`omega_bar_range` is empty or reversed: ({w_lo}, {w_hi}); need "
                         f"lo < hi")
    mu_rng = _mu_range(mu_range)
    for k in ("omega_bar", "mu"):
        if k in fixed:
            raise ValueError(f"`{k}` is a curve parameter: give the ranges, not `{k}`")
    grid = _grid(w_lo, w_hi, step) if step is not None else np.array([])
    if start_omega_bar is not None:
        s0 = float(start_omega_bar)
        if not w_lo <= s0 <= w_hi:
            raise ValueError(f"`start_omega_bar` = {s0} is outside `omega_bar_range` "
                             f"({w_lo}, {w_hi})")
    base = _as_model(model, options, kernel)
    curves, samples, fixed_out = {}, {}, {}
    for sysname in systems:
        setup = LB16Hopf(base, sysname, u_star=u_star)
        setup_ln = LB16Hopf(base, sysname, u_star=u_star, mu_variable="ln_mu")
        setup.values = setup.merged(**fixed)
        setup_ln.values = dict(setup_ln.values, **{k: v for k, v in setup.values.items()
                                                   if k in setup_ln.names})
        fixed_out = {k: v for k, v in setup.values.items() if k not in ("omega_bar", "mu")}
        segments: list = []
        notes: list = []

        def start_segment(w0, _setup=setup, _setup_ln=setup_ln, _segments=segments,
                          _notes=notes, _sys=sysname):
            res = find_hopf_points(_setup, _sys, mu_rng, omega_bar=float(w0),
                                   lyapunov=lyapunov, fast=fast)
            fl = res.flutter
            if fl is None or fl.kind != "hopf" or fl.status != "converged":
                _notes.append(f"omega_bar = {w0:g}: {res.status}"
                              + ("" if fl is None else f" ({fl.kind})"))
                return res
            pts, evs, st, msg = _continue_one(_setup_ln, fl, (w_lo, w_hi), mu_rng,
                                              arclength_step, max_steps)
            _segments.append(_curve_result(
                _setup_ln, _sys, fl, pts, evs, st,
                f"started at omega_bar = {w0:g}, mu = {fl.mu:.10g} (region {fl.region}); "
                + msg))
            return res

        if start_omega_bar is not None:
            start_segment(float(start_omega_bar))
        visit = list(grid) if grid.size else ([] if start_omega_bar is not None
                                              else list(np.linspace(w_lo, w_hi, 9)))
        row_samples = {}
        visit = [float(w) for w in visit]
        cache: dict = {}
        for q, w in enumerate(visit):
            best = _best_sample(setup, segments, w, tol, lyapunov, cache, visit[q:])
            if best is None and (fill or not segments):
                res = start_segment(w)
                best = _best_sample(setup, segments, w, tol, lyapunov, cache, visit[q:])
                if best is None:
                    best = _search_sample(w, res, "no segment covers this omega_bar")
            elif best is None:
                best = CurveSample(omega_bar=w, mu=None, omega=None, region=None, x9=None,
                                   x13=None, kind=None, source="none", residual=None,
                                   iterations=0, status="outside-curve",
                                   message="off the continued curve (fill=False)")
            row_samples[w] = best
        samples[sysname] = row_samples
        if not segments:
            notes_txt = "; ".join(notes) or "no start value"
            segments.append(_curve_result(setup_ln, sysname, None, (), (), "no-start",
                                          "no generic Hopf flutter point to start from: "
                                          + notes_txt))
        curves[sysname] = tuple(segments)
    rows = []
    for w in grid:
        w = float(w)
        f = samples.get("full", {}).get(w)
        s_ = samples.get("simplified", {}).get(w)
        dmu = rel = None
        if f is not None and s_ is not None and f.mu is not None and s_.mu is not None:
            dmu = abs(f.mu - s_.mu)
            rel = dmu / f.mu
        rows.append(HopfTableRow(omega_bar=w, full=f, simplified=s_, delta_mu=dmu,
                                 rel_delta_mu=rel))
    ok = all(seg.status == "ok" for segs in curves.values() for seg in segs)
    msg = "; ".join(
        f"{k}: {len(segs)} segment(s) ("
        + ", ".join(f"{seg.status}, {len(seg.points)} points, "
                    f"{sum(e.kind == 'region-boundary' for e in seg.events)} region "
                    f"boundary event(s)" for seg in segs) + ")"
        for k, segs in curves.items())
    return HopfCurves(curves=curves, table=tuple(rows), omega_bar_range=(w_lo, w_hi),
                      mu_range=mu_rng, fixed=fixed_out, status="ok" if ok else "partial",
                      message=msg)


def _best_sample(setup, segments, w, tol, lyapunov, cache: dict, pending):
    """The converged segment sample with the largest mu at w, or None (l1 computed for
    that one only, with ``lyapunov``).

    A segment met for the first time is sampled at every omega_bar of ``pending`` (w and
    the grid values not visited yet) in one batched Newton (:func:`_sample_curve_many`),
    kept in ``cache`` for the later visits: the same entries as sampling it value by value,
    since each entry depends on its segment and omega_bar only."""
    best = best_hp = best_seg = None
    for seg in (seg for seg in segments if seg.points):
        if id(seg) not in cache:
            cache[id(seg)] = (seg, _sample_curve_many(setup, seg, pending, tol))
        got = cache[id(seg)][1].get(w)
        if got is None:
            continue
        smp, hp = got
        if smp.status == "converged" and (best is None or smp.mu > best.mu):
            best, best_hp, best_seg = smp, hp, seg
    if best is not None and lyapunov:
        l1, crit, _m = _lyapunov(setup.problem(best_seg.switches), best_hp)
        best = replace(best, l1=l1, criticality=crit)
    return best


def _search_sample(w, res, why) -> CurveSample:
    ev = res.flutter
    if ev is None:
        return CurveSample(omega_bar=float(w), mu=None, omega=None, region=None, x9=None,
                           x13=None, kind=None, source="search", residual=None, iterations=0,
                           status=res.status, message=f"{why}; {res.message}")
    return CurveSample(omega_bar=float(w), mu=ev.mu, omega=ev.omega, region=ev.region,
                       x9=ev.x9, x13=ev.x13, kind=ev.kind, source="search",
                       residual=ev.residual, iterations=ev.iterations, status=res.status,
                       message=f"{why}; {res.message}", l1=ev.l1, criticality=ev.criticality)
