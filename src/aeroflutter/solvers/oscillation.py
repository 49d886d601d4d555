"""The settled oscillation at the end of a time response: section returns and period
(:func:`section_returns`, the one period detector of the toolkit), amplitude, mean, drift
(:func:`settled_oscillation`).

A sampled response x(t) is cut by the Poincare section x[state] = level: its upward
crossings (linear interpolation between the samples, of the time and of the whole state)
are the returns to the section, and the mean spacing of the last ``cycles`` returns is the
period. A motion that repeats only every k crossings (after a period doubling) is found by
taking every k-th crossing; the spread max |spacing - period| / period of those returns
says whether the motion is periodic. The callers choose the level (the mid-level of the
tail of the record, or of an orbit) and the reading: a start point and period for shooting
(:func:`~aeroflutter.solvers.bifurcation.shooting_orbits.settled_motion`), one period of
samples for collocation (:func:`~aeroflutter.solvers.bifurcation.periodic.orbit_from_trajectory`),
the time-integration check of an orbit
(:func:`~aeroflutter.solvers.bifurcation.lco.check_orbit`), and the amplitude and drift
below.

A limit cycle reached by time integration (``System.simulate``) is measured on one state:
the up-crossings of its mean level give the periods, and the last ``cycles`` periods give the
amplitude (half the peak-to-peak, each extremum refined by the parabola through the three
samples around it, so that the sampling step h costs O(h^3) instead of the (omega h)^2/8 of
the raw samples) and the mean. The same measure over the ``cycles`` periods before gives the
drift, the relative change of the amplitude from one window to the next: a motion still
converging to (or leaving) its cycle shows it. This is the time-integration side of the
comparison of a periodic-orbit branch with brute-force integration (issue 11): an orbit
(U, amplitude, period) of the branch must equal the settled oscillation of a long response
at the same U.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class SettledOscillation:
    """The oscillation of one state over the last periods of a time response.

    Attributes
    ----------
    state : name of the measured state.
    amplitude : half the peak-to-peak of the state over the last ``cycles`` periods [state
        units]; NaN unless at least ``2 cycles + 1`` up-crossings were found.
    mean : (max + min)/2 over the same periods [state units].
    period : mean period of the last ``cycles`` periods [time units].
    drift : |A_last - A_before| / A_last, A_before the amplitude over the ``cycles`` periods
        before [1].
    cycles : periods per window.
    status : "settled" (drift <= ``rtol``), "drifting" (a cycle is not yet reached, or the
        motion grows or decays), "decayed" (peak-to-peak/2 over the last half of the record
        below ``atol``: the motion went to a fixed point) or "not-oscillating" (too few
        crossings of the mean in the record).
    message : human-readable account.
    """

    state: str
    amplitude: float
    mean: float
    period: float
    drift: float
    cycles: int
    status: str
    message: str

    @property
    def settled(self) -> bool:
        return self.status == "settled"

    def to_dict(self) -> dict:
        def num(v):
            return None if not math.isfinite(v) else float(v)
        return {"state": self.state, "amplitude": num(self.amplitude), "mean": num(self.mean),
                "period": num(self.period), "drift": num(self.drift), "cycles": self.cycles,
                "status": self.status, "message": self.message}


@dataclass(frozen=True)
class SectionReturns:
    """The upward crossings of a section x[state] = level by a sampled response, and the
    period of its last returns (:func:`section_returns`).

    Attributes
    ----------
    level : the section [state units].
    times : (k,) every upward crossing time, in order [time units].
    states : (k, n) the state there (linear interpolation between the samples).
    returns : the crossing times used for the period: the last ``cycles`` + 1 of every
        ``multiple``-th crossing (empty when there are too few crossings).
    period : (returns[-1] - returns[0]) / cycles [time units]; NaN without returns.
    spread : max |spacing - period| / period over the returns [1]; inf without returns.
    multiple : crossings per period (1, or k > 1 for a motion repeating every k crossings).
    status : "periodic" (spread <= ``tol``), "not-periodic" (no multiple up to
        ``max_multiple`` within ``tol``: the closest one is reported) or "too-few" (fewer
        than ``cycles`` + 1 crossings).
    """

    level: float
    times: np.ndarray
    states: np.ndarray
    returns: np.ndarray
    period: float
    spread: float
    multiple: int
    status: str

    @property
    def periodic(self) -> bool:
        return self.status == "periodic"


def section_returns(t, x, state: int, level: float, *, cycles: int | None = None,
                    tol: float = math.inf, max_multiple: int = 1) -> SectionReturns:
    """The returns of the sampled response ``x`` (k, n) at times ``t`` (k,) to the section
    x[state] = ``level`` (module docstring): the upward crossings (y[i] < level <= y[i+1],
    y = x[:, state], crossing at the fraction w = (level - y[i]) / (y[i+1] - y[i]) of the
    interval, for the time and the state), and the smallest multiple k <= ``max_multiple`` of
    crossings per period whose last ``cycles`` returns (default: every crossing, k = 1) agree
    to ``tol`` (relative spread)."""
    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float)
    y = x[:, state]
    up = np.flatnonzero((y[:-1] < level) & (y[1:] >= level))
    w = (level - y[up]) / (y[up + 1] - y[up])
    tc = t[up] + w * (t[up + 1] - t[up])
    xc = x[up] + w[:, None] * (x[up + 1] - x[up])
    if cycles is None:
        cycles, max_multiple = max(tc.size - 1, 1), 1
    best = None
    for k in range(1, int(max_multiple) + 1):
        if tc.size < k * cycles + 1:
            break
        ret = tc[::-k][:cycles + 1][::-1]
        period = float((ret[-1] - ret[0]) / cycles)
        spread = float(np.abs(np.diff(ret) - period).max() / period)
        if best is None or spread < best[2]:
            best = (k, period, spread, ret)
        if spread <= tol:
            return SectionReturns(float(level), tc, xc, ret, period, spread, k, "periodic")
    if best is None:
        return SectionReturns(float(level), tc, xc, np.zeros(0), math.nan, math.inf, 1,
                              "too-few")
    k, period, spread, ret = best
    return SectionReturns(float(level), tc, xc, ret, period, spread, k, "not-periodic")


def _extremum(x, k):
    """Value of the parabola through samples k-1, k, k+1 at its vertex (x[k] at the ends)."""
    if k == 0 or k == len(x) - 1:
        return float(x[k])
    a, b, c = x[k - 1], x[k], x[k + 1]
    den = a - 2 * b + c
    if den == 0:
        return float(b)
    s = 0.5 * (a - c) / den            # vertex offset in samples, |s| <= 1/2 at an extremum
    return float(b - 0.25 * (a - c) * s)


def _window(t, x, t0, t1):
    """(amplitude, mean) of x over t0 <= t <= t1, extrema refined."""
    idx = np.nonzero((t >= t0) & (t <= t1))[0]
    seg = x[idx]
    hi = _extremum(x, int(idx[np.argmax(seg)]))
    lo = _extremum(x, int(idx[np.argmin(seg)]))
    return 0.5 * (hi - lo), 0.5 * (hi + lo)


def settled_oscillation(trajectory, state: str, *, cycles: int = 5, rtol: float = 1e-3,
                        atol: float = 1e-9) -> SettledOscillation:
    """The settled oscillation of ``state`` at the end of ``trajectory``
    (:class:`~aeroflutter.results.SystemTrajectory`), see the module docstring.

    The record must resolve the period (tens of samples a period: the refinement of the
    extrema is exact for a parabola); ``rtol`` bounds the drift of a settled motion.
    """
    names = tuple(trajectory.state_names)
    if state not in names:
        raise ValueError(f"unknown state `{state}`; states: {', '.join(names)}")
    if int(cycles) < 1:
        raise ValueError(f"`cycles` must be >= 1, got {cycles}")
    cycles = int(cycles)
    t = np.asarray(trajectory.t, dtype=float)
    X = np.asarray(trajectory.x, dtype=float)
    i = names.index(state)
    x = X[:, i]
    nan = float("nan")
    half = x[len(x) // 2:]
    if 0.5 * (half.max() - half.min()) < atol:
        return SettledOscillation(state, 0.5 * float(half.max() - half.min()),
                                  float(half.mean()), nan, nan, cycles, "decayed",
                                  f"peak-to-peak/2 of `{state}` below {atol:g} over the last "
                                  "half of the record")
    sec = section_returns(t, X, i, 0.5 * (half.max() + half.min()), cycles=cycles)
    crossings = sec.times
    if len(crossings) < 2 * cycles + 1:
        return SettledOscillation(state, nan, nan, nan, nan, cycles, "not-oscillating",
                                  f"{len(crossings)} up-crossings of the mean of `{state}`; "
                                  f"{2 * cycles + 1} needed for two windows of {cycles} periods")
    t_last = sec.returns
    t_before = crossings[-2 * cycles - 1:-cycles]
    amp, mean = _window(t, x, t_last[0], t_last[-1])
    amp0, _ = _window(t, x, t_before[0], t_before[-1])
    period = sec.period
    drift = abs(amp - amp0) / amp
    status = "settled" if drift <= rtol else "drifting"
    return SettledOscillation(state, amp, mean, period, drift, cycles, status,
                              f"amplitude {amp:.6g}, period {period:.6g}, drift {drift:.2g} "
                              f"between the last two windows of {cycles} periods "
                              f"({'<=' if status == 'settled' else '>'} {rtol:g})")
