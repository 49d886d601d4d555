"""The stability scan along one parameter: one skeleton for every model.

:func:`scan_crossings` detects the crossings of the imaginary axis
(:func:`~aeroflutter.solvers.bifurcation.detection.detect_crossings`), classifies each bracket
(boundary, else hopf for a complex pair, else real) and locates it with the model's
locators; :func:`first_onset` and :func:`stays_stable_above` pick the flutter event.

:func:`scan` is the adaptor for any generated model (``aeroflutter.System.scan``): boundaries
where the equilibrium crosses a switching surface, Hopf points by the augmented system
(:func:`~aeroflutter.solvers.bifurcation.location.locate_hopf`) or, undamped, the Jordan chain
of a coalescence (:func:`~aeroflutter.solvers.bifurcation.coalescence.locate_coalescence`),
real crossings by the root of the critical real eigenvalue.
"""
from __future__ import annotations

import math
from typing import Callable, NamedTuple

import numpy as np

from ...results import ScanEvent, StabilityScan
from ._linalg import EPS
from .coalescence import locate_coalescence
from .detection import CrossingSearch, detect_crossings
from .location import locate_hopf
from .lyapunov import first_lyapunov


class CrossingScan(NamedTuple):
    """The detection and the located events of :func:`scan_crossings`."""

    search: CrossingSearch
    events: list


def scan_crossings(eigs: Callable, grid, hopf: Callable, real: Callable | None = None, *,
                   boundary: Callable | None = None, boundary_event: Callable | None = None,
                   surfaces: Callable | None = None, order: Callable | None = None,
                   batch: Callable | None = None, **detect) -> CrossingScan:
    """Detect, classify and locate every crossing of ``eigs`` (value -> eigenvalues) on
    ``grid``.

    ``surfaces(values)``: events found between neighbouring evaluated values (switching
    surfaces), located before any bracket. ``boundary(crossing, surface_events)``: whether
    the bracket is a boundary (then ``boundary_event(crossing)`` gives its event, or none
    is added). Other brackets: ``hopf(crossing)`` for a complex pair, else
    ``real(crossing)`` (None: not reported). Events: the brackets' in order, then the
    surface events; sorted by the key ``order`` when given. ``batch`` and ``detect`` go to
    :func:`~aeroflutter.solvers.bifurcation.detection.detect_crossings`.
    """
    search = detect_crossings(eigs, grid, batch=batch, **detect)
    found = list(surfaces(search.values)) if surfaces is not None else []
    events = []
    for cr in search:
        if boundary is not None and boundary(cr, found):
            if boundary_event is not None:
                events.append(boundary_event(cr))
            continue
        locate = hopf if cr.kind == "complex-pair" else real
        if locate is not None:
            events.append(locate(cr))
    events += found
    if order is not None:
        events.sort(key=order)
    return CrossingScan(search, events)


def first_onset(events, stable_at_start: bool):
    """Flutter onset: the first destabilising event from a stable start, else None."""
    if not stable_at_start:
        return None
    return next((e for e in events if e.direction == "destabilising"), None)


def unresolved(search, below: float | None = None) -> str | None:
    """Why a detection (a :class:`~aeroflutter.solvers.bifurcation.detection.CrossingSearch`)
    cannot support a verdict of "first onset at ``below``" (None: onset not found), or None
    when it can: its evaluation budget ran out (narrow features may be missed anywhere), or
    a crossing it could not classify lies below the onset (the onset may be that one)."""
    if search.status == "budget-exhausted":
        return (f"the detection used its whole evaluation budget ({search.evaluations}) "
                f"without resolving [{search.values[0]:.6g}, {search.values[-1]:.6g}]: its "
                "grid is too coarse for the range, and crossings may be missed; narrow the "
                "range")
    odd = [c for c in search.crossings if c.kind == "unclassified"
           and (below is None or c.hi <= below)]
    if odd:
        c = odd[0]
        return (f"an unclassified crossing in [{c.lo:.6g}, {c.hi:.6g}] ({c.message}) "
                + ("precedes the onset" if below is not None else "was not located")
                + ": the detection does not resolve the range; narrow it")
    return None


def stays_stable_above(events, stable_at_end: bool):
    """The event above which the system stays stable to the end of the range (the last
    one, when stable at the end), else None."""
    return events[-1] if events and stable_at_end else None


def scan(system, name: str, lo: float, hi: float, points: int = 201, *,
         scale: str = "linear", x0=None, xtol: float | None = None,
         lyapunov: bool = False) -> StabilityScan:
    """Every stability event of the equilibrium of ``system`` (an :class:`aeroflutter.System`)
    along parameter ``name`` in [lo, hi], on a ``points`` grid (``scale`` linear or log)
    from the equilibrium near ``x0``; brackets to ``xtol`` (default 1e-10 of the range);
    ``lyapunov`` adds l1 to every Hopf point (see the module docstring).
    """
    grid = system._grid(name, lo, hi, points, scale)
    lo, hi = float(grid[0]), float(grid[-1])
    xtol = 1e-10 * (hi - lo) if xtol is None else float(xtol)
    at = system._tracker(name, x0)
    first = at(grid[0])
    if not first.converged:  # continue the equilibrium down from the other end
        for v in grid[::-1]:
            at(v)
        first = at(grid[0])
    if not first.converged:
        return StabilityScan(name, system.units[name], (lo, hi), (), False, False, 0,
                             "equilibrium-not-converged",
                             f"no equilibrium at {name} = {lo:g} ({first.message})",
                             system._time_units)
    eig_scale = max(1.0, float(np.abs(system.eigenvalues(first.x, **{name: lo})).max()))
    # rounding margin of "Re > 0": the neutral eigenvalues of an undamped second-order model
    # sit on the axis to rounding
    re_tol = (1e-9 if system.reversible(**{name: lo}) else 100 * EPS) * eig_scale

    def eigs(v):
        e = at(v)
        return np.linalg.eigvals(system.frozen_jacobian(e.x, **{name: v}))

    def surfaces(values):
        if system._margins is None:
            return []
        sides = [system._sides(at(v).x, {name: v}) for v in values]
        return [_boundary(system, at, name, values[k], values[k + 1], int(i), xtol)
                for k in range(len(values) - 1)
                for i in np.flatnonzero(sides[k] * sides[k + 1] < 0)]

    def boundary(cr, found):
        # the linearisation jumps there: a boundary, not a crossing
        return any(cr.lo - xtol <= ev.value <= cr.hi + xtol for ev in found)

    search, events = scan_crossings(
        eigs, grid, lambda cr: _locate_pair(system, at, name, cr, lyapunov, re_tol),
        lambda cr: _locate_real(system, at, name, cr, xtol, (lo, hi)), boundary=boundary,
        surfaces=surfaces, order=lambda e: e.value, xtol=xtol, re_tol=re_tol)
    counts = np.asarray(search.counts)
    ok = search.status == "ok" and all(e.status != "not-converged" for e in events)
    eq_ok = all(at(v).converged for v in search.values)
    status = ("ok" if ok and eq_ok else "equilibrium-not-converged" if not eq_ok
              else search.status if search.status != "ok" else "not-converged")
    kinds = ", ".join(f"{e.kind} at {e.value:.10g}" for e in events) or "no event"
    msg = f"{kinds} in [{lo:g}, {hi:g}] ({search.evaluations} eigenvalue evaluations)"
    return StabilityScan(name, system.units[name], (lo, hi), tuple(events),
                         bool(counts[0] == 0), bool(counts[-1] == 0), search.evaluations,
                         status, msg, system._time_units)


def _boundary(system, at, name, a, b, i, xtol) -> ScanEvent:
    """Bisect the sign change of switching margin ``i`` on [a, b]."""
    sa = system._sides(at(a).x, {name: a})[i]
    while b - a > xtol:
        m = 0.5 * (a + b)
        if system._sides(at(m).x, {name: m})[i] == sa:
            a = m
        else:
            b = m
    switch = system.model.switches[i][0]
    g = float(system._margins(at(b).x, system._lam({name: b}))[0][i])
    return ScanEvent("boundary", 0.5 * (a + b), None, "none", "bracketed", "bisection",
                     abs(g), (a, b), f"the equilibrium crosses the switching surface of "
                     f"`{switch}` ({system.model.switches[i][1]})", x=at(b).x,
                     switches=(switch,))


def _inside(cr, value, resolution: float = 0.0) -> bool:
    """Whether a located value lies in its detection bracket (to twice its width, plus the
    bracket's ``resolution``: how far rounding may put it off the crossing)."""
    w = 2 * (cr.hi - cr.lo) + 1e-12 * (1 + abs(cr.value)) + resolution
    return cr.lo - w <= value <= cr.hi + w


#: rounding level of a computed real part, in units of EPS ||J||_F (:func:`_resolution`)
_EIG_ROUNDING = 64.0


def _resolution(J, rate, re_tol) -> float:
    """How far the detector's bracket of a Hopf crossing may lie from the crossing itself
    [parameter units]: (re_tol + 64 EPS ||J||_F) / |d Re(lambda) / d parameter|.

    The bisection follows the sign of Re(lambda) - re_tol (the count's margin), so its
    bracket sits where Re(lambda) = re_tol, re_tol / |rate| from the crossing; and the real
    parts it compares carry rounding errors of order EPS ||J|| (a backward-stable
    eigensolver; measured on model B: up to 5 EPS ||J||_F), so the sign is decided only to
    about 64 EPS ||J||_F / |rate|. Where the eigenvalue crosses slowly against ||J|| this is
    wider than the bracket (model B simplified along mu near 21.87: |rate| 0.0105, ||J||_F
    3.2e3: 4e-9 against a bracket of 1e-10). 0 when the rate is unknown or zero.
    """
    if rate is None or not (abs(rate) > 0 and math.isfinite(rate)):
        return 0.0
    return (re_tol + _EIG_ROUNDING * EPS * float(np.linalg.norm(J))) / abs(rate)


def _unclassified(system, at, name, cr) -> ScanEvent:
    """A bracket the two detectors disagree on: reported as detected, not located."""
    kind = "hopf" if abs(cr.count_hi - cr.count_lo) % 2 == 0 else "real"
    return ScanEvent(kind, cr.value, cr.omega, cr.direction, "bracketed", "detection",
                     math.nan, (cr.lo, cr.hi), f"unclassified crossing: {cr.message}",
                     x=at(cr.value).x)


def _locate_pair(system, at, name, cr, lyapunov, re_tol: float = 0.0) -> ScanEvent:
    """The Hopf point of a complex-pair bracket: Newton on the augmented system from the
    equilibrium at the bracket (a coalescence for an undamped model). The located point is
    the bracket's crossing when it lies in the bracket widened by :func:`_resolution`;
    otherwise Newton went to another point ("not-converged")."""
    direction = cr.direction
    x0 = at(cr.value).x
    if system.reversible(**{name: cr.value}):
        res = locate_coalescence(system, name, cr.value, cr.omega)
        ok = res["converged"] and _inside(cr, res["value"])
        msg = res["message"] if _inside(cr, res["value"]) else (
            f"Newton left the bracket [{cr.lo:.10g}, {cr.hi:.10g}] (reached "
            f"{res['value']:.10g})")
        return ScanEvent("hopf", res["value"] if ok else cr.value, res["frequency"],
                         direction, "converged" if ok else "not-converged",
                         "coalescence-newton", res["residual"], (cr.lo, cr.hi), msg, x=x0)
    problem = system.hopf_problem.bind(system.frozen_data(x0, **{name: cr.value}))
    vals = dict(zip(system.names, system._lam({name: cr.value})))
    J = system.frozen_jacobian(x0, **{name: cr.value})
    w0 = max(abs(cr.omega or 1.0), 1e-300)
    tol = 16 * EPS * (np.linalg.norm(J) / max(w0, 1.0) + max(w0, 1.0)) * \
        (1 + np.linalg.norm(x0))
    tol = max(tol, 1e-13)
    hp = locate_hopf(problem, x0, vals, name, omega0=cr.omega, tol=tol)
    if not hp.converged:
        # Newton on the augmented system can stall above its tolerance in a badly scaled
        # system (e.g. wake states in other units than the structure); the crossing is still
        # located, by the detector's bisection on Re(lambda), to its bracket
        return ScanEvent("hopf", cr.value, cr.omega, direction, "bracketed", "detection",
                         float(hp.residual), (cr.lo, cr.hi),
                         f"Newton on the augmented Hopf system did not converge ({hp.message}); "
                         f"the crossing is bracketed to [{cr.lo:.12g}, {cr.hi:.12g}] by "
                         "bisection on Re(lambda)", x=x0)
    l1 = first_lyapunov(problem, hp).l1 if lyapunov else None
    value = hp.parameters[name]
    inside = _inside(cr, value, _resolution(J, (hp.crossing_rate or {}).get(name), re_tol))
    msg = hp.message if inside else (f"Newton left the bracket [{cr.lo:.10g}, "
                                     f"{cr.hi:.10g}] (reached {value:.10g})")
    return ScanEvent("hopf", value if inside else cr.value,
                     float(hp.omega), direction, "converged" if inside else "not-converged",
                     "hopf-newton", float(hp.residual), (cr.lo, cr.hi), msg,
                     x=hp.x, lyapunov=l1)


def _locate_real(system, at, name, cr, xtol, system_range) -> ScanEvent:
    """Root of the real eigenvalue nearest zero (Illinois regula falsi on the bracket);
    of lambda^2 for an undamped second-order model, whose eigenvalues +-sqrt(s) pass
    from the imaginary to the real axis through 0 (s = lambda^2 is the smooth one)."""
    if cr.kind != "real":
        return _unclassified(system, at, name, cr)
    reversible = system.reversible(**{name: cr.value})

    def g(v):
        lam = np.linalg.eigvals(system.frozen_jacobian(at(v).x, **{name: v}))
        if reversible:
            z = lam[np.argmin(np.abs(lam))]
            return float((z * z).real)
        real = lam[np.abs(lam.imag) <= 1e-9 * (1 + np.abs(lam))]
        return float(real.real[np.argmin(np.abs(real.real))]) if real.size else math.nan

    a, b = float(cr.lo), float(cr.hi)
    ga, gb = g(a), g(b)
    g_lo, g_hi = ga, gb
    if not (math.isfinite(ga) and math.isfinite(gb)) or ga * gb > 0:
        return ScanEvent("real", cr.value, None, cr.direction, "bracketed", "real-root",
                         math.nan, (a, b), "real crossing bracketed; no sign change of a "
                         "real eigenvalue to refine", x=at(cr.value).x)
    side = 0
    for _ in range(200):
        c = b - gb * (b - a) / (gb - ga) if gb != ga else 0.5 * (a + b)
        gc = g(c)
        if gc == 0 or abs(b - a) <= 1e-3 * xtol:
            a = b = c
            break
        if gc * gb < 0:
            a, ga = b, gb
            side = 0
        else:
            ga = ga * 0.5 if side == 1 else ga
            side = 1
        b, gb = c, gc
    value = 0.5 * (a + b)
    what = "lambda^2" if reversible else "real eigenvalue"
    g_value = g(value)
    if _jumps(g, float(cr.lo), float(cr.hi), g_lo, g_hi, system_range) or \
            abs(g_value) > 0.01 * abs(g_hi - g_lo):
        return ScanEvent("real", value, None, cr.direction, "bracketed", "real-root",
                         abs(g_value), (cr.lo, cr.hi),
                         f"the {what} jumps across the bracket: a change of branch of the "
                         f"equilibrium, not a smooth crossing", x=at(value).x)
    return ScanEvent("real", value, None, cr.direction, "converged", "real-root",
                     abs(g_value), (cr.lo, cr.hi),
                     f"{what} {g_value:.3g} at {name} = {value:.12g}", x=at(value).x)


def _jumps(g, a: float, b: float, g_a: float, g_b: float, bounds) -> bool:
    """Whether g (g_a, g_b at a, b) changes sign on [a, b] by a jump: a smooth g changes
    about 200 times more over the bracket widened 100 times each side (clipped to
    ``bounds``) than over it."""
    d = 100.0 * (b - a)
    a2, b2 = max(bounds[0], a - d), min(bounds[1], b + d)
    inner = abs(g_b - g_a)
    outer = abs(g(b2) - g(a2))
    widening = (b2 - a2) / (b - a) if b > a else 1.0
    return widening > 20 and outer < 0.1 * widening * inner
