"""Limit cycles of any generated model along one parameter (:func:`lco_analysis`, the
adaptor behind ``aeroflutter.System.lco``).

Branches of periodic orbits (collocation, :mod:`.periodic`; continuation,
:mod:`.periodic_continuation`) start

* from every Hopf point the stability scan locates in the range (first orbit from the
  first Lyapunov coefficient, :mod:`.periodic_start`), continued away from the Hopf point
  (the other way the orbits shrink into it);
* from the settled motion of free responses at a few parameter values (so that branches
  not connected to a Hopf point in the range are found), continued both ways.

A start whose orbit already lies on a branch is merged into it. Every orbit passes a
time-integration check (:func:`check_orbit`): integrated from a point of the orbit over a few
periods with ``System.simulate``, the response must stay on the orbit and give the same
amplitude and period; an orbit that fails is not reported as an orbit (its status and
message say why). For a model with switches, everything runs on the system with the switches
frozen where the branch starts (at the Hopf point, or at the equilibrium of a free
response): such branches are labelled "frozen", and each orbit counts the switching surfaces
it crosses (where the live system would switch).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ...errors import backticked
from ...jsonout import to_json_value
from ...results import json_number
from ..oscillation import section_returns
from .lyapunov import first_lyapunov
from .periodic import Collocation, orbit_from_trajectory
from .periodic_continuation import PeriodicOrbit, continue_orbits, correct_orbit
from .periodic_start import start_from_hopf
from ...resultview import result_type

#: statuses of an :class:`LCOAnalysis`
ANALYSIS_STATUSES = ("ok", "partial", "failed", "none-found")
#: ends of a branch that are its nature, not a failure
_NORMAL_ENDS = ("bound", "closed", "hopf-point", "hopf")


@result_type
@dataclass(frozen=True)
class OrbitCheck:
    """The time-integration check of one orbit (:func:`check_orbit`).

    Attributes
    ----------
    status : "confirmed", "failed" or "unconfirmed" (too unstable to follow for the periods
        asked: the integration must leave it).
    deviation : max |x_sim - x_orbit| of the amplitude state over the integration, relative
        to the orbit's amplitude [1].
    amplitude : half peak-to-peak of the amplitude state over the last integrated period.
    period : the integrated period (mean time between up-crossings of the orbit's mid-level).
    message : account.
    """

    status: str
    deviation: float
    amplitude: float
    period: float
    message: str

    def to_dict(self) -> dict:
        return {"status": self.status, "deviation": json_number(self.deviation),
                "amplitude": json_number(self.amplitude), "period": json_number(self.period),
                "message": self.message}


@result_type(rows="orbits")
@dataclass(frozen=True)
class LCOBranch:
    """One branch of limit cycles.

    Attributes
    ----------
    id : its number in the analysis.
    origin : "hopf" or "simulation".
    start : the parameter value it starts from (the Hopf point or the free response).
    label : "smooth" (a model without switches) or "frozen" (switches frozen at the start).
    orbits : PeriodicOrbit tuple along the branch (one end to the other).
    checks : OrbitCheck per orbit.
    events : OrbitEvent tuple (indices into ``orbits``).
    ends : the statuses of the two ends (:data:`BRANCH_STATUSES`, "hopf" for the Hopf point
        it is born at).
    status : "ok" when both ends are natural (a bound, a Hopf point, closed) and every orbit
        is confirmed, else the first abnormal end or "unconfirmed-orbits"; "degenerate-hopf" or
        "not-converged" for a start that gave no orbit.
    message : account.
    switches : {switch: frozen value} for a frozen branch.
    """

    id: int
    origin: str
    start: float
    label: str
    orbits: tuple
    checks: tuple
    events: tuple
    ends: tuple
    status: str
    message: str
    switches: dict = field(default_factory=dict)
    crossings: tuple = ()

    def to_dict(self) -> dict:
        return {"id": self.id, "origin": self.origin, "start": json_number(self.start),
                "label": self.label, "orbits": len(self.orbits), "ends": list(self.ends),
                "status": self.status, "message": self.message,
                "switches": dict(self.switches)}


@result_type(rows="branches")
@dataclass(frozen=True)
class LCOAnalysis:
    """Limit cycles of a system along one parameter.

    Attributes
    ----------
    parameter, units : the parameter; ``range`` (lo, hi) searched.
    amplitude_state : index of the state whose half peak-to-peak is the amplitude.
    state_names : names of the states.
    scan : the stability scan of the equilibrium (:class:`~aeroflutter.results.StabilityScan`).
    hopf : ((ScanEvent, LyapunovCoefficient or None), ...) the Hopf points used.
    branches : LCOBranch tuple.
    fixed_points : (values, max Re lambda, stable) along the range (for the diagram).
    merged : ((parameter value, branch id), ...): free responses whose settled motion lay on
        a branch already computed, merged into it.
    status : "ok", "partial" (some branch or orbit failed), "failed" (starts, but no
        confirmed orbit) or "none-found" (no Hopf point and no settled oscillation).
    message : account.
    """

    parameter: str
    units: str
    range: tuple
    amplitude_state: int
    state_names: tuple
    scan: object
    hopf: tuple
    branches: tuple
    fixed_points: tuple
    status: str
    message: str
    merged: tuple = ()

    def confirmed(self):
        """[(branch, orbit, check, crossings)] of every confirmed orbit."""
        return [(b, o, c, k) for b in self.branches
                for o, c, k in zip(b.orbits, b.checks, b.crossings) if c.status == "confirmed"]

    def to_dict(self) -> dict:
        i = self.amplitude_state
        name = self.state_names[i]
        orbits = [{"branch": b.id, self.parameter: json_number(o.value),
                   "amplitude": json_number(o.amplitude[i]), "amplitude_state": name,
                   "mean": json_number(o.mean[i]), "period": json_number(o.period),
                   "stable": o.stable,
                   "floquet": to_json_value(list(o.multipliers), complex_as="dict"),
                   "trivial_error": json_number(o.trivial_error),
                   "residual": json_number(o.residual),
                   "error_estimate": json_number(o.error_estimate),
                   "switch_crossings": k, "check": c.to_dict()}
                  for b, o, c, k in self.confirmed()]
        events = []
        for ev, l1 in self.hopf:
            events.append({"kind": "hopf", self.parameter: json_number(ev.value),
                           "frequency": json_number(ev.frequency),
                           "l1": None if l1 is None else json_number(l1.l1),
                           "criticality": None if l1 is None else l1.criticality,
                           "status": ev.status, "message": ev.message})
        for b in self.branches:
            for e in b.events:
                events.append({**e.to_dict(), "branch": b.id,
                               "amplitude": json_number(e.orbit.amplitude[i])})
        return {"parameter": self.parameter, "units": self.units,
                "range": [json_number(v) for v in self.range], "amplitude_state": name,
                "orbits": orbits, "branches": [b.to_dict() for b in self.branches],
                "merged": [{self.parameter: json_number(v), "branch": k}
                           for v, k in self.merged],
                "events": events, "status": self.status, "message": self.message}


# ---------------------------------------------------------------------------------------------
# helpers
# ---------------------------------------------------------------------------------------------
def amplitude_state(system, state: str | None = None) -> int:
    """Index of ``state``, else of the first rotational degree of freedom (the first state in
    rad), else 0."""
    names = system.state_names
    if state is not None:
        if state not in names:
            raise ValueError(f"unknown state `{state}`; states: {backticked(names)}")
        return names.index(state)
    units = [row[1] for row in system.states]
    return units.index("rad") if "rad" in units else 0


def frozen_system(system, x, name, value):
    """(system with every live switch frozen at its side at x, {switch: value}); the system
    itself for a model without live switches."""
    if not system.model.switches:
        return system, {}
    data = system.frozen_data(x, **{name: value})
    n_o = len(system.model.options)
    sw = {row[0]: bool(data[n_o + k] > 0.5) for k, row in enumerate(system.model.switches)}
    frozen = type(system)(system.model, system.system, values=system.values,
                          options=system.options, switches=sw)
    frozen.preset = system.preset
    return frozen, sw


def crossings_by_switch(system, orbit: PeriodicOrbit, name) -> dict:
    """{switch: crossings of its surface by the orbit} (sign changes of its margin around
    the closed profile; every switch of the model, frozen or not); {} for a model without
    switches."""
    if system._margins is None:
        return {}
    lam = system._lam({name: orbit.value})
    g = np.array([system._margins(x, lam)[0] for x in orbit.x])
    s = np.sign(g)
    s = np.vstack([s, s[:1]])
    counts = np.sum(s[1:] * s[:-1] < 0, axis=0)
    names = [row[0] for row in system.model.switches]
    return {nm: int(c) for nm, c in zip(names, counts)}


def switch_crossings(system, orbit: PeriodicOrbit, name) -> int:
    """Crossings of the switching surfaces by the orbit, all surfaces together
    (:func:`crossings_by_switch`); 0 for a model without switches."""
    return int(sum(crossings_by_switch(system, orbit, name).values()))


def check_orbit(system, orbit: PeriodicOrbit, name: str, state: int, *, periods: int = 3,
                tol: float = 1e-3, max_growth: float = 1e3) -> OrbitCheck:
    """Residual and time-integration check of an orbit: its discretised residual must be
    below 1e-8 (1 + max |x|) (the continuation's tolerance is 1e-9 of that); then
    ``system.simulate`` from its first point over ``periods`` periods (rtol 1e-10), compared
    with the orbit at the same times.

    Confirmed when the deviation of the amplitude state relative to the orbit's amplitude,
    the relative amplitude difference over the last period and the relative period
    difference are all below ``tol`` times the growth allowance max(1, |mu|_max^periods)
    (an error e of the starting point grows by |mu|_max per period along the most unstable
    multiplier). Beyond ``max_growth`` the orbit cannot be followed by integration: status
    "unconfirmed".
    """
    nan = float("nan")
    T = orbit.period
    res_tol = 1e-8 * (1.0 + float(np.abs(orbit.x).max()))
    if not orbit.residual <= res_tol:
        return OrbitCheck("failed", nan, nan, nan, f"the discretised residual "
                                                   f"{orbit.residual:.3g} exceeds {res_tol:.3g}")
    growth = max(1.0, float(np.abs(orbit.nontrivial).max(initial=0.0)) ** periods)
    if growth > max_growth:
        return OrbitCheck("unconfirmed", nan, nan, nan,
                          f"too unstable for a time-integration check over {periods} periods "
                          f"(largest multiplier {np.abs(orbit.nontrivial).max():.3g})")
    n_out = 200 * periods + 1
    traj = system.simulate(orbit.x[0], periods * T, n_out=n_out, rtol=1e-10, atol=1e-12,
                           **{name: orbit.value})
    if traj.status != 0:
        return OrbitCheck("failed", nan, nan, nan, f"the integration failed: {traj.message}")
    y = traj.x[:, state]
    ref = np.interp(np.mod(traj.t, T), orbit.t, orbit.x[:, state])
    amp = float(orbit.amplitude[state])
    if not amp > 0:
        return OrbitCheck("failed", nan, nan, nan, "the orbit has no amplitude in the "
                                                   "amplitude state")
    dev = float(np.abs(y - ref).max() / amp)
    last = traj.t >= (periods - 1) * T
    amp_sim = 0.5 * float(np.ptp(y[last]))
    # the period from every return to the section at the orbit's own mid-level
    sec = section_returns(traj.t, traj.x, state,
                          float(0.5 * (orbit.x[:, state].max() + orbit.x[:, state].min())))
    T_sim = sec.period
    allow = tol * growth
    errs = (dev, abs(amp_sim - amp) / amp, abs(T_sim - T) / T if math.isfinite(T_sim) else nan)
    ok = all(math.isfinite(e) and e <= allow for e in errs)
    msg = (f"over {periods} periods: deviation {errs[0]:.2g}, amplitude {errs[1]:.2g}, period "
           f"{errs[2]:.2g} (relative; allowed {allow:.2g})")
    return OrbitCheck("confirmed" if ok else "failed", dev, amp_sim, T_sim, msg)


def _settled(system, name, value, state, x_eq, kick, periods_max):
    """A settled oscillation of the free response at ``value`` from x_eq + kick in ``state``,
    or None (with a reason)."""
    lam = np.linalg.eigvals(system.frozen_jacobian(x_eq, **{name: value}))
    osc = lam[np.abs(lam.imag) > 1e-9 * np.maximum(1.0, np.abs(lam))]
    if not osc.size:
        return None, "no oscillatory mode"
    # the least damped oscillatory mode sets the time scale
    w = float(abs(osc[np.argmax(osc.real)].imag))
    T = 2 * math.pi / w
    x0 = np.array(x_eq, float)
    x0[state] += kick
    traj = system.simulate(x0, periods_max * T, n_out=60 * periods_max + 1, **{name: value})
    if traj.status != 0:
        return None, f"the free response failed ({traj.message})"
    so = orbit_from_trajectory(traj.t, traj.x, state=state, rtol=1e-2)
    if so.status != "periodic":
        return None, so.message
    return so, so.message


def _not_generic(ev, name) -> str:
    if ev.locator == "coalescence-newton":
        return (f"the flutter point at {name} = {ev.value:.10g} is a frequency coalescence of "
                f"an undamped model, not a generic Hopf point: no branch of limit cycles "
                f"starts there (add damping)")
    return (f"the Hopf point at {name} = {ev.value:.10g} is not located by the augmented "
            f"Hopf system ({ev.locator}, {ev.status}): no branch started")


# ---------------------------------------------------------------------------------------------
# the analysis
# ---------------------------------------------------------------------------------------------
def lco_analysis(system, name: str, lo: float, hi: float, *, points: int = 201,
                 from_hopf: bool = True, simulations: int = 3, state: str | None = None,
                 intervals: int = 40, degree: int = 4, step: float | None = None,
                 max_steps: int = 100, check_periods: int = 3, check_tol: float = 1e-3,
                 kick: float | None = None, settle_periods: int = 150) -> LCOAnalysis:
    """Limit cycles of ``system`` (an :class:`aeroflutter.System`) along ``name`` in [lo, hi].

    Parameters
    ----------
    points : grid of the stability scan of the equilibrium.
    from_hopf : start branches at the scan's Hopf points.
    simulations : number of free responses (at the centres of equal parts of the range)
        whose settled motion starts a branch (0: none).
    state : the state whose half peak-to-peak is the amplitude (default: the first in rad).
    intervals, degree : the collocation mesh.
    step : first arclength step (default 1 % of the range).
    max_steps : continuation steps per direction.
    check_periods, check_tol : the time-integration check (:func:`check_orbit`).
    kick : initial displacement of the amplitude state for the free responses (default: 0.01
        (1 + |x_eq|) of that state, then 0.1 (1 + |x_eq|) when the first does not settle).
    settle_periods : length of a free response, in periods of its least damped mode.
    """
    if int(simulations) < 0:
        raise ValueError(f"`simulations` must be >= 0, got {simulations}")
    if int(check_periods) < 2:
        raise ValueError(f"`check_periods` must be >= 2, got {check_periods}")
    lo, hi = float(lo), float(hi)
    system.index(name)
    i_amp = amplitude_state(system, state)
    scan = system.scan(name, lo, hi, points)
    sweep = system.sweep(name, lo, hi, min(points, 401))
    stable = np.array([system.unstable(lam, **{name: v}) == 0
                       for lam, v in zip(sweep.eigenvalues, sweep.values)])
    fixed = (sweep.values, sweep.max_real, stable)
    step = 0.01 * (hi - lo) if step is None else float(step)
    label = "frozen" if system.model.switches else "smooth"
    branches: list[LCOBranch] = []
    hopfs = []
    merged = []

    def amp_of(o):
        return float(o.amplitude[i_amp])

    def run(fs, disc, u, mu, tangent, direction, min_amp):
        return continue_orbits(disc, u, mu, parameter=name, bounds=(lo, hi),
                               tangent=tangent, direction=direction, step=step,
                               max_step=max(step, 0.05 * (hi - lo)), max_steps=max_steps,
                               amplitude=amp_of, min_amplitude=min_amp)

    def finish(fs, sw, origin, start, parts, ends, extra=""):
        """One LCOBranch from its continued part(s): parts = [(branch, reverse)]."""
        orbits, events = [], []
        for br, reverse in parts:
            seq = list(br.orbits)
            evs = list(br.events)
            if reverse:
                seq = seq[::-1]
                evs = [(len(seq) - 1 - e.index, e) for e in evs[::-1]]
            else:
                evs = [(e.index, e) for e in evs]
            if orbits:          # both halves share the start orbit
                seq = seq[1:]
                evs = [(k - 1, e) for k, e in evs if k > 0]
            off = len(orbits)
            events += [type(e)(e.kind, k + off, e.orbit, e.status, e.test, e.message)
                       for k, e in evs]
            orbits += seq
        checks = tuple(check_orbit(fs, o, name, i_amp, periods=check_periods, tol=check_tol)
                       for o in orbits)
        crossings = tuple(switch_crossings(system, o, name) for o in orbits)
        bad = [e for e in ends if e not in _NORMAL_ENDS]
        unconf = sum(c.status != "confirmed" for c in checks)
        status = bad[0] if bad else ("unconfirmed-orbits" if unconf else "ok")
        msg = "; ".join(f"{side}: {br.message}" for side, (br, _r) in zip(
            ("end",) if len(parts) == 1 else ("one end", "other end"), parts))
        if unconf:
            msg += f"; {unconf} of {len(orbits)} orbits fail the time-integration check"
        branches.append(LCOBranch(len(branches) + 1, origin, start, label, tuple(orbits),
                                  checks, tuple(events), tuple(ends), status, msg + extra,
                                  sw, crossings))

    def covered(value, orbit_amp, period):
        """Whether (value, amplitude, period) lies on a branch already computed."""
        for b in branches:
            for o1, o2 in zip(b.orbits[:-1], b.orbits[1:]):
                a, c = sorted((o1.value, o2.value))
                if a - 1e-9 <= value <= c + 1e-9:
                    f = 0.0 if c == a else (value - o1.value) / (o2.value - o1.value)
                    amp = amp_of(o1) + f * (amp_of(o2) - amp_of(o1))
                    T = o1.period + f * (o2.period - o1.period)
                    if abs(amp - orbit_amp) <= 0.02 * max(amp, orbit_amp) and \
                            abs(T - period) <= 0.02 * T:
                        return b
        return None

    # -- from the Hopf points -----------------------------------------------------------------
    events = [e for e in scan.events if e.kind == "hopf"] if from_hopf else []
    done_hopf: set = set()
    for ev in events:
        # a Hopf event of the augmented system is relocated here (hopf_point), also when
        # the scan flagged it (e.g. Newton landing a rounding error outside a tiny bracket)
        if ev.locator != "hopf-newton":
            hopfs.append((ev, None))
            branches.append(LCOBranch(len(branches) + 1, "hopf", ev.value, label, (), (), (),
                                      (), "not-converged", _not_generic(ev, name), {}, ()))
            continue
        fs, sw = frozen_system(system, ev.x, name, ev.value)
        hp = fs.hopf_point(ev, name)
        problem = fs._frozen_problem(ev, name)
        l1 = first_lyapunov(problem, hp) if hp.converged else None
        hopfs.append((ev, l1))
        if any(abs(ev.value - v) <= 1e-6 * max(1.0, abs(v)) for v in done_hopf):
            continue            # reached by an earlier branch: the same branch
        if l1 is None:
            branches.append(LCOBranch(len(branches) + 1, "hopf", ev.value, label, (), (), (),
                                      (), "not-converged", hp.message, sw, ()))
            continue
        disc = Collocation(problem, name, hp.parameters, intervals=intervals, degree=degree)
        st = start_from_hopf(disc, problem, hp, l1, name)
        if st.status != "converged":
            branches.append(LCOBranch(len(branches) + 1, "hopf", ev.value, label, (), (), (),
                                      (), st.status, st.message, sw, ()))
            continue
        # the branch ends in a Hopf point when its orbits shrink to 5 % of the first one
        first_amp = 0.5 * float(np.ptp(disc.states(st.u)[:, i_amp]))
        br = run(fs, disc, st.u, st.mu, st.tangent, st.side, 0.05 * first_amp)
        if br.status == "hopf-point":
            done_hopf.add(br.orbits[-1].value)
        finish(fs, sw, "hopf", ev.value, [(br, False)], ("hopf", br.status),
               f" (from the Hopf point at {name} = {ev.value:.10g}, l1 = {l1.l1:.4g}, "
               f"{l1.criticality}; {st.message})")

    # -- from free responses ----------------------------------------------------------------
    tracker = system._tracker(name)
    for k in range(int(simulations)):
        v = lo + (k + 0.5) * (hi - lo) / int(simulations)
        eq = tracker(v)
        if not eq.converged:
            continue
        fs, sw = frozen_system(system, eq.x, name, v)
        kicks = [f * (1.0 + abs(eq.x[i_amp])) for f in (0.01, 0.1)] if kick is None \
            else [float(kick)]
        for kk in kicks:   # a small kick finds a cycle round an unstable fixed point, a
            so, _why = _settled(fs, name, v, i_amp, eq.x, kk, int(settle_periods))
            if so is not None:     # larger one a cycle that coexists with a stable one
                break
        if so is None:
            continue
        on = covered(v, so.amplitude, so.period)
        if on is not None:
            merged.append((v, on.id))
            continue
        problem = fs.hopf_problem.bind(fs._data)
        disc = Collocation(problem, name, {**dict(zip(fs.names, fs._lam())), name: v},
                           intervals=intervals, degree=degree)
        c = correct_orbit(disc, disc.initial_guess(so.t, so.x), v)
        u = c.u
        amp_u = 0.5 * float(np.ptp(disc.states(u)[:, i_amp])) if c.converged else 0
        if not c.converged or abs(amp_u - so.amplitude) > 0.2 * so.amplitude:
            branches.append(LCOBranch(len(branches) + 1, "simulation", v, label, (), (), (),
                                      (), "not-converged",
                                      f"the settled motion at {name} = {v:.10g} ({so.message}) "
                                      f"did not converge to an orbit ({c.message})", sw, ()))
            continue
        on = covered(v, amp_u, disc.period(u))
        if on is not None:
            merged.append((v, on.id))
            continue
        parts = []
        for direction in (1.0, -1.0):
            if parts:   # the first half remeshed: the start again, on the current mesh
                first = parts[0][0].orbits[0]
                u = correct_orbit(disc, disc.initial_guess(first.t, first.x), v).u
            disc.accept(u, v)
            br = run(fs, disc, u.copy(), v, None, direction, 1e-6 * (1 + abs(eq.x[i_amp])))
            parts.append((br, direction > 0))
            if br.status == "closed" or not br.orbits:
                break
        ends = tuple(b.status for b, _r in parts)
        finish(fs, sw, "simulation", v, parts, ends,
               f" (from the free response at {name} = {v:.10g}: {so.message})")

    n_conf = sum(1 for b in branches for c in b.checks if c.status == "confirmed")
    if not branches:
        status = "none-found"
        msg = (f"no Hopf point and no settled oscillation of {simulations} free responses in "
               f"{name} = [{lo:g}, {hi:g}]")
    elif n_conf == 0:
        status = "failed"
        msg = "no confirmed orbit: " + "; ".join(f"branch {b.id}: {b.status} ({b.message})"
                                                 for b in branches)
    else:
        status = "ok" if all(b.status == "ok" for b in branches) else "partial"
        msg = (f"{n_conf} confirmed orbits on {len(branches)} branch(es): "
               + "; ".join(f"branch {b.id} ({b.origin}) {b.status}" for b in branches)
               + "".join(f"; the free response at {name} = {v:.10g} settled on branch {k}"
                         for v, k in merged))
    return LCOAnalysis(name, system.units[name], (lo, hi), i_amp, system.state_names, scan,
                       tuple(hopfs), tuple(branches), fixed, status, msg, tuple(merged))
