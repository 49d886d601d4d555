"""Limit cycles of model B (``lb16``) with live or frozen switches.

The generic pieces are :mod:`aeroflutter.solvers.bifurcation.shooting` (event-located switch
crossings, saltation-corrected monodromy) and
:mod:`~aeroflutter.solvers.bifurcation.periodic_continuation` (``correct_orbit``, Newton at
fixed mu, and ``continue_orbits``, the shared pseudo-arclength engine) on the generic :class:`~aeroflutter.system.System` of the
generated model, and for frozen switches :meth:`System.lco` (collocation); this module only
binds model B's parameters and readings to a ``System``, starts an orbit from the settled
motion of a free response (:meth:`LB16.simulate`), continues live branches
(:func:`lco_branch`) or runs the frozen route (:func:`lco_frozen`), checks every orbit
against a brute-force integration and reports it in the units of seed 001 (theta in
degrees, time in S).

``switches="live"``: every switch (the f10 and f12 branches, the vortex time constants and the
x_hat rule) is evaluated along the orbit; a crossing of its surface is an event. ``"frozen"``:
the switches are fixed at the fixed point's values (the frozen-branch smooth system of the
linear analysis), so the orbit has no events and is labelled as such; along a branch they
stay those of the fixed point where the branch started.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ...jsonout import to_json_value
from ...system import System
from ...solvers.bifurcation.periodic_continuation import PeriodicOrbit
from ...solvers.bifurcation.shooting import ShootingDiscretisation, SwitchedField
from ...solvers.bifurcation.shooting_orbits import (TimeCheck, periodic_orbit, settled_motion,
                                                    time_check)
from .layout import OPTION_NAMES, OPTION_VALUES, PARAMETER_NAMES, SWITCH, X13
from .model import LB16, SYSTEMS
from ...resultview import result_type

#: the continuation parameter of model B's LCO branches
PARAMETER = "mu"
SWITCH_MODES = ("live", "frozen")


def lb16_system(model: LB16, system: str = "full", switches: str = "live",
                fixed_point=None) -> System:
    """The generic :class:`System` of ``model`` (its resolved ``p`` by name, its readings as
    options); ``switches="frozen"`` forces every switch to its value at ``fixed_point``."""
    if system not in SYSTEMS:
        raise ValueError(f"`system` must be one of {SYSTEMS}, got {system!r}")
    if switches not in SWITCH_MODES:
        raise ValueError(f"`switches` must be one of {SWITCH_MODES}, got {switches!r}")
    options = {name: OPTION_VALUES[i][int(code)]
               for i, (name, code) in enumerate(zip(OPTION_NAMES, model.o))}
    forced = {}
    if switches == "frozen":
        if fixed_point is None:
            raise ValueError("frozen switches need the `fixed_point` they are frozen at")
        forced = {name: bool(fixed_point.switches[i] > 0.5) for name, i in SWITCH.items()}
    return System(model.generated, system, values=dict(zip(PARAMETER_NAMES, model.p)),
                  options=options, switches=forced)


@result_type
@dataclass(frozen=True)
class LBOrbit:
    """A periodic orbit of model B at one mu.

    Attributes
    ----------
    mu : mass ratio [1]. system : "full" or "simplified". switches : "live" or "frozen".
    amplitude_deg : half peak-to-peak of theta over the orbit [deg].
    mean_deg : mean of theta over one period (time average) [deg].
    period_S : period [S].
    stable : every non-trivial Floquet multiplier inside the unit circle.
    floquet : Floquet multipliers (saltation-corrected monodromy), decreasing modulus.
    switch_crossings : {switch: crossings per period} (all 0 for frozen switches).
    residual : max |r| of the shooting equations.
    check : the :class:`~aeroflutter.solvers.bifurcation.shooting_orbits.TimeCheck` on theta
        (amplitude in rad; None where not run), or for a collocation orbit its
        :class:`~aeroflutter.solvers.bifurcation.lco.OrbitCheck`.
    status : "converged" (and the check passed where run), "check-failed", or the status of
        the shooting/free response ("not-settled", "grazing", ...).
    message : account.
    orbit : the :class:`PeriodicOrbit` (shooting, or collocation on the frozen route), with
        its profile ``t``, ``x``; None without an orbit.
    """

    mu: float
    system: str
    switches: str
    amplitude_deg: float
    mean_deg: float
    period_S: float
    stable: bool
    floquet: np.ndarray
    switch_crossings: dict
    residual: float
    check: TimeCheck | None
    status: str
    message: str
    orbit: PeriodicOrbit | None = None

    def to_dict(self, branch=None) -> dict:
        """The orbit row of ``aeroflutter lb lco --json`` (issue 11, section 4)."""
        return {"branch": branch, "mu": self.mu, "system": self.system,
                "switches": self.switches, "amplitude_deg": self.amplitude_deg,
                "mean_deg": self.mean_deg, "period_S": self.period_S, "stable": self.stable,
                "floquet": to_json_value(list(self.floquet)),
                "switch_crossings": dict(self.switch_crossings), "residual": self.residual,
                "check": _check_dict(self.check),
                "status": self.status, "message": self.message}


def _check_dict(check) -> dict | None:
    """A time-integration check in model B's units: the shooting route's
    :class:`TimeCheck` or the collocation route's ``OrbitCheck``."""
    if check is None:
        return None
    if isinstance(check, TimeCheck):
        return {"method": "time_check", "periods": check.periods,
                "amplitude_deg": math.degrees(check.amplitude), "period_S": check.period,
                "return_error": check.return_error, "passed": check.passed,
                "message": check.message}
    return {"method": "check_orbit", "amplitude_deg": math.degrees(check.amplitude),
            "period_S": check.period, "deviation": check.deviation,
            "passed": check.status == "confirmed", "message": check.message}


def _mean(t, y) -> float:
    return float(np.trapezoid(y, t) / (t[-1] - t[0]))


def describe_orbit(o: PeriodicOrbit, system: str, switches: str, check=None) -> LBOrbit:
    """The model-B view of a generic orbit (theta in degrees, time in S)."""
    if o.status != "converged":
        return LBOrbit(o.value, system, switches, math.nan, math.nan, o.period, False,
                       o.multipliers, {}, o.residual, None, o.status, o.message, o)
    status, msg = o.status, o.message
    if check is not None and not check.passed:
        status, msg = "check-failed", msg + "; " + check.message
    elif check is not None:
        msg += "; " + check.message
    return LBOrbit(mu=o.value, system=system, switches=switches,
                   amplitude_deg=math.degrees(o.amplitude[X13]),
                   mean_deg=math.degrees(_mean(o.t, o.x[:, X13])), period_S=o.period,
                   stable=o.stable, floquet=o.multipliers,
                   switch_crossings=dict(o.switch_crossings), residual=o.residual,
                   check=check, status=status, message=msg, orbit=o)


def orbit_from_free_response(model: LB16, *, system: str = "full", switches: str = "live",
                             amplitude: float = 0.02, S_settle: float = 2000.0,
                             samples: int = 400, segments: int = 1,
                             check: bool = True) -> LBOrbit:
    """The LCO the free response settles on: integrate from the fixed point perturbed in
    pitch by ``amplitude`` [rad] for ``S_settle``, take the period and a start point from
    successive upward crossings of the section theta = (max + min)/2
    (:func:`~aeroflutter.solvers.bifurcation.shooting_orbits.settled_motion`), then correct by
    shooting and check by brute force."""
    fp = model.find_fixed_point()
    if fp.status not in ("converged", "near-boundary"):
        return _failed(model, system, switches, fp.status, fp.message)
    tr = model.simulate(fp, system=system, switches=switches, amplitude=amplitude,
                        S_end=S_settle, n_out=int(20 * S_settle) + 1, direction="pitch")
    if tr.status != 0:
        return _failed(model, system, switches, "integration-failed", tr.message)
    sm = settled_motion(tr.S, tr.x, X13)
    if sm.status != "periodic":
        return _failed(model, system, switches, sm.status, "free response: " + sm.message)
    sys_ = lb16_system(model, system, switches, fp)
    o = periodic_orbit(sys_, sm.x0, sm.period, PARAMETER, samples=samples, segments=segments)
    chk = time_check(sys_, o, X13) if (check and o.status == "converged") else None
    return describe_orbit(o, system, switches, chk)


def discretisation(sys_: System, x0, period, *, samples: int = 400,
                   segments: int = 1) -> ShootingDiscretisation:
    """The shooting discretisation of a model-B ``System`` in mu (live switches as events)."""
    mu = sys_.values[PARAMETER]
    return ShootingDiscretisation(SwitchedField.from_system(sys_, PARAMETER), x0, mu, period,
                                  segments=segments, samples=samples)


def _failed(model, system, switches, status, message) -> LBOrbit:
    return LBOrbit(model.params.mu, system, switches, math.nan, math.nan, math.nan, False,
                   np.zeros(0, complex), {}, math.inf, None, status, message)


# ---------------------------------------------------------------------------------------------
# branches along mu
# ---------------------------------------------------------------------------------------------
#: statuses of :class:`LCOBranch` (besides the ends of
#: :data:`~aeroflutter.solvers.bifurcation.periodic_continuation.BRANCH_STATUSES` and the
#: :data:`~aeroflutter.solvers.bifurcation.shooting.SWITCHING_STATUSES` of a live branch)
BRANCH_STATUSES = ("ok", "unconfirmed-orbits", "not-converged", "no-orbit")
#: the ends of a branch that are natural, not failures
NORMAL_ENDS = ("bound", "hopf-point", "fixed-point", "closed", "hopf")


@result_type(rows="orbits")
@dataclass(frozen=True)
class LCOBranch:
    """One branch of periodic orbits of model B along mu.

    Attributes
    ----------
    id : branch number.
    origin : "hopf" (born at a frozen-branch Hopf point) or "simulation" (started from the
        settled motion of a free response at ``start_mu``).
    start_mu : where it started [1].
    orbits : the :class:`LBOrbit` of every confirmed orbit, in arclength order (through
        folds of cycles mu goes back and forth).
    events : {"kind", "mu", "amplitude_deg", "period_S", "status", "message"}: folds of
        cycles, period doublings and Neimark-Sacker points of the continuation, grazing
        points stepped over, changes of the crossing counts, and the two ends.
    ends : how the branch ends at ``orbits[0]`` and at ``orbits[-1]`` (continuation
        statuses; "hopf" for the Hopf point a branch is born at; a live branch starts with
        its increasing-mu direction).
    status : "ok" when both ends are natural (:data:`NORMAL_ENDS`) and every orbit passed its
        checks; else the first abnormal end, or "unconfirmed-orbits".
    message : account.
    label : "live" or "frozen" (switches frozen at ``frozen`` where the branch starts).
    frozen : {switch: frozen value} of a frozen branch.
    rejected : orbits computed but not reported (failed residual or time-integration
        check), with the reason.
    """

    id: int
    origin: str
    start_mu: float
    orbits: tuple
    events: tuple
    ends: tuple
    status: str
    message: str
    label: str = "live"
    frozen: dict = field(default_factory=dict)
    rejected: tuple = ()

    def to_dict(self) -> dict:
        return {"id": self.id, "origin": self.origin, "start_mu": self.start_mu,
                "switches": self.label, "frozen": dict(self.frozen),
                "orbits": len(self.orbits), "rejected": len(self.rejected),
                "ends": list(self.ends), "status": self.status, "message": self.message}


@result_type(rows="branches")
@dataclass(frozen=True)
class LCOBranches:
    """The LCO branches of model B in a mu range (``aeroflutter lb lco``).

    Attributes
    ----------
    system : "full" or "simplified". switches : "live" or "frozen" (the label of every
        orbit).
    mu_range : (lo, hi).
    starts : {mu: what the free response started there gave}.
    branches : the :class:`LCOBranch` tuple.
    hopf : ({"mu", "frequency", "l1", "criticality", "status", "message"}, ...) the
        frozen-branch Hopf points in the range (also of a live result, for comparison).
    fixed_points : (mu, stable) arrays: the fixed point and the stability of its frozen-branch
        linearisation (for the diagram; with live switches a fixed point on a switching
        surface can be stable where that linearisation is not).
    status : "ok" (every branch "ok"), "partial" (some branch ended abnormally or lost
        orbits to a check), "failed" (starts but no confirmed orbit), "no-orbit" (no Hopf
        point started a branch and no free response settled on a periodic motion).
    message : account.
    """

    system: str
    switches: str
    mu_range: tuple
    starts: dict
    branches: tuple
    hopf: tuple
    fixed_points: tuple
    status: str
    message: str

    def live_boundary(self):
        """The mu where a live branch shrinks onto the fixed point (its end "fixed-point":
        the amplitude extrapolated linearly to zero from the last two orbits), or None."""
        for b in self.branches:
            for e in b.events:
                if e["kind"] == "end" and e["status"] == "fixed-point":
                    return e.get("mu_extrapolated", e["mu"])
        return None

    def fixed_point_stable(self, mu) -> bool:
        """Whether the fixed point at ``mu`` is stable: frozen, by its frozen-branch
        linearisation (the nearest sample of ``fixed_points`` on the same side of every Hopf
        point); live, above the live boundary
        (where the small live LCO ends on it; False without one)."""
        if self.switches == "live":
            mb = self.live_boundary()
            return mb is not None and mu > mb
        mus, stable = (np.asarray(v) for v in self.fixed_points)
        # the nearest sample on the same side of every Hopf point (the stability changes
        # there, not halfway between samples)
        same = np.ones(mus.size, bool)
        for h in self.hopf:
            same &= np.sign(mus - h["mu"]) == np.sign(mu - h["mu"])
        if not same.any():
            return False
        k = np.flatnonzero(same)[int(np.argmin(np.abs(mus[same] - mu)))]
        return bool(stable[k])

    def to_dict(self) -> dict:
        """``{"orbits": [...], "branches": [...], "events": [...], "status": ...}`` (issue 11,
        section 4), with the labels ``system`` and ``switches``."""
        events = [{"kind": "hopf", **h} for h in self.hopf]
        events += [{"branch": b.id, **e} for b in self.branches for e in b.events]
        return {"system": self.system, "switches": self.switches,
                "mu_range": list(self.mu_range),
                "orbits": [o.to_dict(b.id) for b in self.branches for o in b.orbits],
                "branches": [b.to_dict() for b in self.branches], "events": events,
                "starts": {f"{k:g}": v for k, v in self.starts.items()},
                "status": self.status, "message": self.message}


def _model_at(theta0_deg, mach, omega_bar, options, spec):
    def at(mu):
        return LB16.from_spec(theta0_deg, mach, omega_bar, mu, options=options, **spec)
    return at


def _checked_range(mu_range):
    lo, hi = (float(v) for v in mu_range)
    if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo < hi):
        raise ValueError(f"`mu_range` must be 0 < LO < HI, got {mu_range!r}")
    return lo, hi


def _fixed_points(sys_, lo, hi, points=101):
    sw = sys_.sweep(PARAMETER, lo, hi, points)
    stable = np.array([sys_.unstable(lam, mu=v) == 0
                       for lam, v in zip(sw.eigenvalues, sw.values)])
    return np.asarray(sw.values, float), stable


def _status(branches, starts) -> tuple[str, str]:
    n_conf = sum(len(b.orbits) for b in branches)
    if not branches:
        return "no-orbit", ("no branch: " + "; ".join(f"mu = {k:g}: {v}"
                                                      for k, v in starts.items()))
    msg = "; ".join(f"branch {b.id} ({b.origin}): {len(b.orbits)} orbits, {b.status}"
                    for b in branches)
    if n_conf == 0:
        return "failed", "no confirmed orbit: " + msg
    return ("ok" if all(b.status == "ok" for b in branches) else "partial"), msg


def _on_branch(branch, orb, rel=2e-2):
    """The branch ``orb`` lies on: amplitude and period within ``rel`` of the branch's,
    interpolated between consecutive orbits (in arclength order, so through folds) whose mu
    bracket the orbit's; with hysteresis two branches share a range of mu but not their
    amplitudes."""
    for a, b in zip(branch.orbits, branch.orbits[1:]):
        m0, m1 = sorted((a.mu, b.mu))
        if m0 - 1e-9 <= orb.mu <= m1 + 1e-9:
            f = 0.0 if b.mu == a.mu else (orb.mu - a.mu) / (b.mu - a.mu)
            amp = a.amplitude_deg + f * (b.amplitude_deg - a.amplitude_deg)
            per = a.period_S + f * (b.period_S - a.period_S)
            if abs(amp - orb.amplitude_deg) <= rel * orb.amplitude_deg and \
                    abs(per - orb.period_S) <= rel * orb.period_S:
                return True
    return False


def _event(kind, mu, message, status="", amplitude_deg=None, period_S=None) -> dict:
    return {"kind": kind, "mu": mu, "amplitude_deg": amplitude_deg, "period_S": period_S,
            "status": status, "message": message}


def _crossing_events(orbits) -> list:
    return [_event("crossings-change", [a.mu, b.mu],
                   f"switch crossings {a.switch_crossings} -> {b.switch_crossings}: a "
                   f"grazing point in between")
            for a, b in zip(orbits, orbits[1:]) if a.switch_crossings != b.switch_crossings]


# -- live switches: shooting and the shared continuation --------------------------------------
def lco_branch(theta0_deg: float, mach: float, omega_bar: float, mu_range, *,
               system: str = "full", starts: int = 3, step: float = 0.05,
               max_step: float = 0.25, max_steps: int = 60, options=None, progress=None,
               **spec) -> LCOBranches:
    """Periodic orbits of model B with live switches along mu in ``mu_range``: started from
    the settled motion of free responses at ``starts`` values of mu (evenly spaced, ends
    included), each continued both ways by pseudo-arclength
    (:func:`~aeroflutter.solvers.bifurcation.periodic_continuation.continue_orbits` on the
    :class:`ShootingDiscretisation` with the switch crossings as events), through folds of
    cycles, to the ends of the range, to the fixed point (the orbits shrink below 0.1 deg +
    0.5 % of the start's amplitude: end "fixed-point", with the mu where the amplitude
    extrapolates linearly to zero, the live stability boundary) or to a grazing point that
    cannot be stepped over. A start whose orbit lies on a branch already
    found is not continued again. Every reported orbit passed its residual check and its
    brute-force time-integration check (:func:`time_check`); the others are counted in the
    branch's ``rejected``.

    Parameters
    ----------
    step, max_step : first and largest arclength step of the continuation (about mu) [1].
    max_steps : continuation steps per direction.
    options : :class:`LBOptions`; ``spec`` : further :meth:`LB16.from_spec` arguments.
    progress : optional ``progress(text)`` called with one line per orbit (stderr in the
        CLI: a branch of 50 orbits takes a few minutes).
    """
    lo, hi = _checked_range(mu_range)
    if not (isinstance(starts, int) and starts >= 1):
        raise ValueError(f"`starts` must be an integer >= 1, got {starts!r}")
    for label, v in (("step", step), ("max_step", max_step)):
        if not (math.isfinite(v) and v > 0):
            raise ValueError(f"`{label}` must be > 0, got {v!r}")
    model_at = _model_at(theta0_deg, mach, omega_bar, options, spec)
    say = progress or (lambda _text: None)
    grid = np.linspace(lo, hi, starts) if starts > 1 else np.array([0.5 * (lo + hi)])
    branches, start_status = [], {}
    for mu0 in grid:
        say(f"free response at mu = {mu0:g} ({system} system, live switches)")
        first = orbit_from_free_response(model_at(mu0), system=system, switches="live")
        start_status[float(mu0)] = first.status
        if first.status != "converged":
            continue
        same = [b.id for b in branches if _on_branch(b, first)]
        if same:
            start_status[float(mu0)] = f"converged, on branch {same[0]}"
            continue
        branches.append(_live_branch(len(branches) + 1, first, model_at, lo, hi, step,
                                     max_step, max_steps, system, say))
    sys_ = lb16_system(model_at(0.5 * (lo + hi)), system, "live")
    fixed = _fixed_points(sys_, lo, hi)
    status, msg = _status(branches, start_status)
    return LCOBranches(system, "live", (lo, hi), start_status, tuple(branches),
                       _frozen_hopf_points(sys_, lo, hi), fixed, status, msg)


def _frozen_hopf_points(sys_, lo, hi, points=101) -> tuple:
    """The Hopf points of the frozen-branch linearisation in [lo, hi] with their l1 (for
    comparison with the live branches; no live branch starts there)."""
    out = []
    for ev in sys_.scan(PARAMETER, lo, hi, points).events:
        if ev.kind != "hopf" or ev.locator != "hopf-newton":
            continue
        l1 = sys_.lyapunov(ev, PARAMETER)
        out.append({"mu": ev.value, "frequency": ev.frequency, "l1": l1.l1,
                    "criticality": l1.criticality, "status": ev.status,
                    "message": ev.message + " (switches frozen at the fixed point)"})
    return tuple(out)


def _live_branch(bid, first, model_at, lo, hi, step, max_step, max_steps, system,
                 say) -> LCOBranch:
    """Continue the orbit ``first`` both ways (:func:`_continue_live`) and check its
    orbits."""
    from ...solvers.bifurcation.shooting import describe
    o0 = first.orbit
    sys_ = lb16_system(model_at(first.mu), system, "live")
    disc = discretisation(sys_, o0.x0, o0.period)
    u0 = np.concatenate([o0.x0, [o0.period]])
    halves, events, ends = [], [], []
    for direction in (+1.0, -1.0):
        disc.accept(u0, first.mu)
        orbs, evs, end = _continue_live(disc, u0, first.mu, direction, lo, hi, step, max_step,
                                        max_steps, first.amplitude_deg, bid, say)
        halves.append(orbs)
        events += evs
        ends.append(end)
    generic = halves[0][::-1] + halves[1][1:]  # from the up end through the start (as ends)
    kept, rejected = [], []
    say(f"branch {bid}: {len(generic)} orbits, checking each by brute-force integration")
    for g in generic:
        res_tol = 1e-8 * (1.0 + float(np.abs(g.u[:-1]).max()))
        if not g.residual <= res_tol:
            rejected.append((g.value, f"residual {g.residual:.3g} above {res_tol:.3g}"))
            continue
        po = describe(g)    # the branch's orbit carries its multipliers and profile
        chk = time_check(sys_.with_values(**{PARAMETER: g.value}), po, X13)
        lb = describe_orbit(po, system, "live", chk)
        if lb.status != "converged":
            rejected.append((g.value, lb.message))
            continue
        kept.append(lb)
    events += _crossing_events(kept)
    bad = [e for e in ends if e not in NORMAL_ENDS]
    status = bad[0] if bad else ("unconfirmed-orbits" if rejected else "ok")
    msg = (f"{len(kept)} confirmed orbits" + (f" in mu [{min(o.mu for o in kept):g}, "
                                              f"{max(o.mu for o in kept):g}]" if kept else "")
           + f"; ends: {ends[0]} (increasing mu), {ends[1]} (decreasing mu)")
    if rejected:
        msg += f"; {len(rejected)} orbits failed a check (first at mu = " \
               f"{rejected[0][0]:.6g}: {rejected[0][1]})"
    return LCOBranch(bid, "simulation", first.mu, tuple(kept), tuple(events), tuple(ends),
                     status, msg, "live", {}, tuple(rejected))


def _continue_live(disc, u0, mu0, direction, lo, hi, step, max_step, max_steps, amp0, bid,
                   say, max_restarts: int = 4):
    """One direction of a live branch: ``continue_orbits`` from (u0, mu0), restarted past a
    grazing point or a kink (where the crossing count changes; the engine ends with
    "grazing" or "step-too-small") by a natural
    step in mu of 0.02, 0.05 then 0.1 along the secant of the last two orbits (from the start
    alone: in mu only), corrected at fixed mu (:func:`correct_orbit`, which makes it the
    phase reference), at most ``max_restarts`` times. Returns (the generic orbits in
    arclength order, the events, the end status)."""
    from ...solvers.bifurcation.periodic_continuation import continue_orbits, correct_orbit
    orbits, events = [], []
    u, mu, tangent, left = np.asarray(u0, float), float(mu0), None, int(max_steps)

    def amp(o):
        return float(o.amplitude[X13])

    def report(o):
        say(f"branch {bid}, {'up' if direction > 0 else 'down'}: mu = {o.value:.6g}, "
            f"amplitude {math.degrees(amp(o)):.5g} deg, period {o.period:.8g} S, "
            f"{'stable' if o.stable else 'unstable'}")

    end = "max-steps"
    for restart in range(max_restarts + 1):
        br = continue_orbits(disc, u, mu, parameter=PARAMETER, bounds=(lo, hi),
                             direction=direction, tangent=tangent, step=step, min_step=1e-3,
                             max_step=max_step, max_steps=left, amplitude=amp,
                             min_amplitude=math.radians(0.1 + 0.005 * amp0),
                             callback=report)
        seq = list(br.orbits)       # a restart's first orbit is the one past the grazing
        orbits += seq
        # the orbits shrinking onto the fixed point (it sits on the x_hat surface): the
        # engine's "hopf-point" end, which for the live system is no Hopf point
        end = "fixed-point" if br.status == "hopf-point" else br.status
        for e in br.events:
            o = e.orbit
            events.append(_event(e.kind, o.value, e.message, e.status,
                                 math.degrees(amp(o)), o.period))
        left -= len(seq)
        if br.status not in SWITCHING_END or not orbits or left <= 0 \
                or restart == max_restarts:
            ev = _event("end", orbits[-1].value if orbits else mu, br.message, end)
            if end == "fixed-point" and len(orbits) >= 2:
                ev["mu_extrapolated"] = _zero_amplitude(orbits[-2], orbits[-1], amp)
                ev["message"] += (f"; amplitude extrapolated linearly to 0 at mu = "
                                  f"{ev['mu_extrapolated']:.5g}")
            events.append(ev)
            break
        b = orbits[-1]
        if len(orbits) >= 2:        # the secant of the last two orbits
            a = orbits[-2]
            sec = np.concatenate([b.u - a.u, [b.value - a.value]])
        else:                       # the start itself grazes onwards: a step in mu alone
            sec = np.zeros(b.u.size + 1)
            sec[-1] = direction
        if abs(sec[-1]) < 1e-9:
            events.append(_event("end", b.value, br.message, br.status))
            break
        got = None
        for dmu in (0.02, 0.05, 0.1):
            mu_new = b.value + math.copysign(dmu, sec[-1])
            if not lo <= mu_new <= hi:
                break
            guess = b.u + sec[:-1] * (mu_new - b.value) / sec[-1]
            disc.accept(b.u, b.value)
            c = correct_orbit(disc, guess, mu_new, tol=1e-9, max_iter=12)
            if c.converged:
                got = c
                break
        if got is None:
            events.append(_event("end", b.value, br.message + "; no orbit found past it "
                                 "by a natural step of up to 0.1 in mu", br.status))
            break
        events.append(_event(br.status, b.value, f"{br.message}; stepped over to mu = "
                             f"{got.mu:.6g} (a kink of the branch where a crossing appears "
                             f"or disappears)", "stepped-over"))
        # the next part starts along the step just taken
        u, mu = got.u, got.mu
        tangent = np.concatenate([got.u - b.u, [got.mu - b.value]])
    return orbits, events, end


def _zero_amplitude(a, b, amp) -> float:
    """mu where the amplitude, linear through the orbits ``a`` and ``b``, is zero (the live
    LCO near the fixed point on the x_hat surface shrinks linearly in mu)."""
    return float(b.value - amp(b) * (b.value - a.value) / (amp(b) - amp(a)))


#: continuation ends of a live branch that a natural step may get past: a grazing point, and
#: a kink where no pseudo-arclength step converges (a crossing pair appears or disappears
#: just past the last orbit, so the branch is not differentiable there)
SWITCHING_END = ("grazing", "step-too-small")


# -- frozen switches: collocation (System.lco) --------------------------------------------------
def lco_frozen(theta0_deg: float, mach: float, omega_bar: float, mu_range, *,
               system: str = "full", simulations: int = 3, options=None, progress=None,
               **spec) -> LCOBranches:
    """Periodic orbits of model B with the switches frozen, by orthogonal collocation: the
    generic :meth:`System.lco` (:func:`~aeroflutter.solvers.bifurcation.lco.lco_analysis`)
    on model B's ``System``, which starts a branch at every Hopf point of the frozen-branch
    linearisation in the range (switches frozen at the Hopf point) and at the settled motion
    of ``simulations`` free responses (switches frozen at that fixed point), continues each
    both ways and checks every orbit (residual and time integration of the frozen system).
    The result in model B's units (theta in degrees, time in S), labelled ``frozen``; orbits
    that failed a check are not reported."""
    from ...solvers.bifurcation.lco import crossings_by_switch, lco_analysis
    lo, hi = _checked_range(mu_range)
    model_at = _model_at(theta0_deg, mach, omega_bar, options, spec)
    say = progress or (lambda _text: None)
    sys_ = lb16_system(model_at(0.5 * (lo + hi)), system, "live")
    say(f"collocation branches in mu = {lo:g}..{hi:g} ({system} system, frozen switches)")
    res = lco_analysis(sys_, PARAMETER, lo, hi, simulations=simulations,
                       state=sys_.state_names[X13])
    branches = []
    for b in res.branches:
        kept, rejected = [], []
        for o, c in zip(b.orbits, b.checks):
            if c.status != "confirmed":
                rejected.append((o.value, c.message))
                continue
            kept.append(LBOrbit(
                mu=o.value, system=system, switches="frozen",
                amplitude_deg=math.degrees(o.amplitude[X13]),
                mean_deg=math.degrees(o.mean[X13]), period_S=o.period, stable=o.stable,
                floquet=o.multipliers,
                switch_crossings=crossings_by_switch(sys_, o, PARAMETER),
                residual=o.residual, check=c, status="converged", message=c.message,
                orbit=o))
        events = [_event(e.kind, e.orbit.value, e.message, e.status,
                         math.degrees(e.orbit.amplitude[X13]), e.orbit.period)
                  for e in b.events]
        events += _crossing_events(kept)
        status = b.status
        if status == "unconfirmed-orbits":
            status = "unconfirmed-orbits" if rejected else "ok"
        branches.append(LCOBranch(b.id, b.origin, b.start, tuple(kept), tuple(events),
                                  tuple(b.ends), status, b.message, "frozen",
                                  dict(b.switches), tuple(rejected)))
    hopf = tuple({"mu": ev.value, "frequency": ev.frequency,
                  "l1": None if l1 is None else l1.l1,
                  "criticality": None if l1 is None else l1.criticality,
                  "status": ev.status, "message": ev.message} for ev, l1 in res.hopf)
    starts = {float(v): f"settled, on branch {k}" for v, k in res.merged}
    for b in res.branches:
        if b.origin == "simulation":
            starts[float(b.start)] = f"branch {b.id}"
    values, _re, stable = res.fixed_points
    status = {"none-found": "no-orbit"}.get(res.status, res.status)
    return LCOBranches(system, "frozen", (lo, hi), starts, tuple(branches), hopf,
                       (np.asarray(values, float), np.asarray(stable, bool)), status,
                       res.message)
