"""Orbits of a :class:`~aeroflutter.system.System` by shooting (:mod:`.shooting`): from a
guess, from the settled motion of a free response, and their check against a brute-force
integration (``docs/limit-cycles.md``, "Live switches")."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .periodic_continuation import PeriodicOrbit
from .shooting import (ShootingDiscretisation, SwitchedField, SwitchingError, failed_orbit,
                       orbit)
from ..oscillation import section_returns
from ...resultview import result_type


@result_type
@dataclass(frozen=True)
class SettledMotion:
    """Period and section point of the settled part of a free response.

    Attributes
    ----------
    x0 : state at the last upward crossing of the section.
    period : mean spacing of the last ``cycles`` returns to the section [time]: one return
        every ``multiple`` upward crossings.
    multiple : 1 for a motion that repeats at every upward crossing; k > 1 for one that
        repeats every k crossings (e.g. 2 after a period doubling).
    spread : max |spacing - period| / period over those returns (1e-6 for a settled
        periodic motion; large for a transient, quasi-periodic or chaotic one).
    crossings : the return times used.
    status : "periodic" (spread <= tolerance), "not-settled" or "no-oscillation".
    message : account.
    """

    x0: np.ndarray
    period: float
    spread: float
    crossings: np.ndarray
    status: str
    message: str
    multiple: int = 1


def settled_motion(t, x, state: int, *, cycles: int = 6, tol: float = 1e-3,
                   max_multiple: int = 4) -> SettledMotion:
    """The period of a sampled response from successive upward crossings of the Poincare
    section x[state] = (max + min)/2 of its last third
    (:func:`~aeroflutter.solvers.oscillation.section_returns`: linear interpolation of the
    crossing times and states); the smallest multiple k <= ``max_multiple`` of crossings per
    period whose ``cycles`` last returns agree to ``tol``."""
    t = np.asarray(t, float)
    x = np.asarray(x, float)
    y = x[:, state]
    tail = y[2 * len(y) // 3:]
    if not tail.max() - tail.min() > 1e-4 * (y.max() - y.min()):
        return SettledMotion(x[-1], math.nan, math.inf, np.zeros(0), "no-oscillation",
                             f"the response decays to a fixed point (the range of its last "
                             f"third, {tail.max() - tail.min():.2g}, is below 1e-4 of the "
                             "whole record's)")
    sec = section_returns(t, x, state, 0.5 * (tail.max() + tail.min()), cycles=cycles,
                          tol=tol, max_multiple=max_multiple)
    k, period, spread, ret = sec.multiple, sec.period, sec.spread, sec.returns
    if sec.periodic:
        return SettledMotion(sec.states[-1], period, spread, ret, "periodic",
                             f"period {period:.8g} from {cycles} returns (one every {k} "
                             f"upward crossings), spread {spread:.2g}", k)
    if sec.status == "too-few":
        return SettledMotion(x[-1], math.nan, math.inf, np.zeros(0), "not-settled",
                             f"only {sec.times.size} upward crossings of the section")
    return SettledMotion(sec.states[-1], period, spread, ret, "not-settled",
                         f"no period within {max_multiple} upward crossings: the closest, "
                         f"{period:.8g} (one every {k}), has spread {spread:.2g} > {tol:g} "
                         "(a transient, quasi-periodic or chaotic motion)", k)


def periodic_orbit(system, x0, period, parameter: str, *, segments: int = 1,
                   samples: int = 400, tol: float = 1e-9) -> PeriodicOrbit:
    """The periodic orbit of a :class:`~aeroflutter.system.System` near the guess (``x0``,
    ``period``), with its live switches as events (switches the ``System`` forces stay
    frozen: a smooth orbit), at the system's value of ``parameter``; Newton by
    :func:`~.shooting.orbit`, multipliers from the saltation-corrected monodromy."""
    mu = system.values[parameter]
    try:
        disc = ShootingDiscretisation(SwitchedField.from_system(system, parameter), x0, mu,
                                      period, segments=segments, samples=samples)
        u = disc.initial_u(x0, period, mu)
    except SwitchingError as exc:
        return failed_orbit(np.concatenate([np.asarray(x0, float).ravel(), [float(period)]]),
                            mu, parameter, system.n, exc.status, exc.message)
    return orbit(disc, u, mu, parameter, tol=tol)


def orbit_from_simulation(system, x0, t_settle: float, parameter: str, *, state: int,
                          n_out: int | None = None, **kwargs) -> tuple:
    """(:class:`PeriodicOrbit` or None, :class:`SettledMotion`): integrate from ``x0`` for
    ``t_settle`` (:meth:`System.simulate`, switches live inside f), take the period and a
    start point from the upward crossings of a section in ``state``
    (:func:`settled_motion`), then correct by :func:`periodic_orbit` (``kwargs``). None when
    the motion has not settled on a periodic one."""
    n_out = int(20 * t_settle) + 1 if n_out is None else n_out
    tr = system.simulate(x0, t_settle, n_out=n_out)
    if tr.status != 0:
        return None, SettledMotion(tr.x[-1], math.nan, math.inf, np.zeros(0),
                                   "not-settled", f"integration failed: {tr.message}")
    sm = settled_motion(tr.t, tr.x, state)
    if sm.status != "periodic":
        return None, sm
    return periodic_orbit(system, sm.x0, sm.period, parameter, **kwargs), sm


@result_type
@dataclass(frozen=True)
class TimeCheck:
    """A shooting orbit against a brute-force integration from its start point
    (:meth:`System.simulate`: scipy LSODA with the switches evaluated inside f and no event
    location, an integrator independent of the shooting's).

    Attributes
    ----------
    periods : periods integrated.
    state : index of the state compared.
    amplitude : half peak-to-peak of that state over the last period of the integration.
    period : mean spacing of its upward section crossings [time].
    return_error : max |x(k T) - x0| / max(1, max |x0|) over k = 1..periods (grows like
        |lambda|^k on an unstable orbit).
    passed : amplitude and period agree with the orbit's to ``tol`` relative.
    message : account.
    """

    periods: int
    state: int
    amplitude: float
    period: float
    return_error: float
    passed: bool
    message: str


def time_check(system, o: PeriodicOrbit, state: int, *, periods: int = 4,
               tol: float = 1e-4, per_period: int = 4000) -> TimeCheck:
    """Integrate ``o.x0`` for ``periods`` periods by brute force and compare the amplitude of
    ``state`` and the period (:class:`TimeCheck`). ``tol`` covers the sampling of the peaks
    (``per_period`` samples: (2 pi / per_period)^2 / 8 = 3e-7 relative) and LSODA's error
    across the switches."""
    tr = system.simulate(o.x0, periods * o.period, n_out=periods * per_period + 1,
                         method="LSODA", rtol=1e-10, atol=1e-12)
    if tr.status != 0:
        return TimeCheck(periods, state, math.nan, math.nan, math.inf, False,
                         f"brute-force integration failed: {tr.message}")
    ends = tr.x[per_period::per_period]
    ret = float(np.abs(ends - o.x0).max() / max(1.0, np.abs(o.x0).max()))
    last = tr.x[-per_period - 1:, state]
    amp = 0.5 * float(last.max() - last.min())
    sm = settled_motion(tr.t, tr.x, state, cycles=periods - 1)
    amp_o = float(o.amplitude[state])
    d_amp = abs(amp - amp_o) / max(abs(amp_o), 1e-300)
    d_per = abs(sm.period - o.period) / o.period if math.isfinite(sm.period) else math.inf
    passed = bool(d_amp <= tol and d_per <= tol)
    msg = (f"brute force over {periods} periods: amplitude {amp:.8g} (rel. diff. "
           f"{d_amp:.1e}), period {sm.period:.8g} (rel. diff. {d_per:.1e}), return error "
           f"{ret:.1e}")
    return TimeCheck(periods, state, amp, sm.period, ret, passed, msg)
