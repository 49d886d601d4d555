"""Forced plunge oscillation of model B (``lb16``): added-mass effects, seed 001 Section 4.

The aerofoil is held at a fixed incidence theta and driven in plunge, xi = sin(kS) (S = 2Vt/c,
k the reduced frequency). With the structure prescribed, only the twelve aerodynamic states
x1..x12 of the Leishman-Beddoes model are integrated; they see the motion through

    x13 = theta, x14 = theta' = 0, x15 = sin(kS), x16 = xi' = k cos(kS),
    x14' = theta'' = 0, x16' = xi'' = -k^2 sin(kS),

once with the full pitch rate q_f (``lb16_rhs_full`` with this prescribed x', eq. 15) and once
with the simplified q_s (``lb16_rhs_simplified``, eq. 20). With theta fixed, q_s vanishes
identically, while q_f = 2 xi''/(1 + xi'^2) = 2 d(alpha)/dS: the added-mass term the simplified
system drops is exactly the pitch rate induced by the plunge acceleration.

The settings of Section 4 (``docs/readings/lb16.md``, "Forced oscillation") are applied through
:func:`.parameters.resolve` with ``forced=True``: T_f = T_f0, T_v = T_v0 and
alpha_1 = alpha_10 throughout; x11 stays zero (Appendix A gives it no source); every branch is
evaluated live (switch vector s = -1). The differences are measured with eq. (21) with the full
system as the reference (fractions, not percent).

Integrator
----------
The forced plunge is one motion of :mod:`.prescribed` (:class:`.prescribed.SinusoidalPlunge`
with A = 1 under the ``"fixed"`` time-constant rule), integrated by its engine: classical
fixed-step Runge-Kutta (RK4), one CasADi call per cycle (a ``fold`` over the steps of each
sample interval, a ``mapaccum`` over the N intervals), both systems at once (24 states). Why
not ``scipy.integrate.solve_ivp``: every right-hand side call from Python into CasADi costs
~50-100 microseconds, and an error-controlled explicit solve at the tolerance the
cycle-to-cycle test of 1e-6 needs takes ~1e5 calls per case (seconds to tens of seconds); a
whole cycle in one CasADi call costs ~0.05 s. Why fixed-step:

- the cycle map is then a deterministic function of the initial state, so the cycle-to-cycle
  change decays geometrically to round-off instead of stalling at adaptive-step noise;
- every one of the N samples falls on a step boundary (no dense-output interpolation);
- the right-hand side is continuous with kinks only: with T_f = T_f0 and T_v = T_v0 the
  vortex switch |x9| > C_N1 changes no time constant, the two branches of f10 meet at
  x10 = 0.70, x13 = theta never crosses alpha_1, so RK4 loses at most one order locally at
  the kinks (close to second-order convergence observed at k = 0.2, fourth-order at
  k = 0.05).

The slowest aerodynamic state is x1 (rate b1 beta^2 = 0.127 per unit S at M = 0.3), so the
transient from the static state decays by exp(-0.8/k) per cycle: 3 to 5 cycles reach 1e-6
over 0.05 <= k <= 0.2.

The step is h = T/(N m) with the smallest integer m such that h <= ``max_step`` (default 0.02
S units, i.e. at most 1/1500 of the period over 0 < k <= 0.2): the fastest aerodynamic state
(x6, rate 5(1-M)/M = 11.7 per unit S at M = 0.3) then has h lambda <= 0.24, far inside the RK4
stability limit 2.78 and resolved to ~1e-6 per step, and the kinks are crossed in steps of
1/1500 of a period. The achieved accuracy is measured, not assumed: the converged cycle is
integrated again with h/2 and the largest change of the sampled C_L, C_M divided by the full
system's range is reported as ``step_error`` (measured at theta = 10 deg: 5e-7 at k = 0.2,
2e-9 at k = 0.05).

The structural parameters omega_bar, mu and U* (and x_theta, r_theta, the damping ratios) do
not enter: only rows x1..x12 of the generated right-hand sides are used, and those depend on
the structure only through the prescribed x13..x16 and the calculation point r (here
multiplied by x14 = 0). The parameter vector is therefore built with
``LBParameters.from_spec(theta0_deg=theta, mach=mach, omega_bar=1.0, mu=1.0)``.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from ...errors import backticked
from ...results import json_number
from .parameters import LBOptions, LBParameters, resolve
from .prescribed import (DEFAULT_MAX_STEP, SinusoidalPlunge, check_int, check_real,
                         converged_cycle, eq21)
from ...resultview import result_type

@result_type
@dataclass(frozen=True)
class ForcedResponse:
    """Converged cycle of the forced plunge oscillation xi = sin(kS) (seed 001, Section 4).

    Attributes
    ----------
    theta_deg : fixed geometric incidence theta [deg].
    k : reduced frequency of the plunge motion [1] (per unit S; period 2 pi/k in S units).
    mach : Mach number [1].
    S : (N,) nondimensional time S = 2Vt/c of the samples [S units, i.e. semichords of
        travel] over the final cycle, equally spaced, starting at a cycle boundary
        S = (cycles - 1) 2 pi/k (so sin(kS) starts at zero and rises), endpoint excluded.
    alpha_full, alpha_simplified : (N,) effective incidence alpha of eq. (9) [rad]. It depends
        only on the prescribed x13..x16, so the two are identical by construction
        (alpha = theta + atan(k cos kS)); both are kept for the figures.
    C_L_full, C_M_full : (N,) lift and pitching-moment coefficients of the full system
        (q = q_f) [1].
    C_L_simplified, C_M_simplified : (N,) the same for the simplified system (q = q_s) [1].
    delta_CL, delta_CM : eq. (21) with the full system as reference [fraction, not percent]:
        rms over the cycle of (C_simplified - C_full) divided by (max - min) of C_full over
        the cycle.
    lag_S_CL : time lag of the simplified C_L behind the full C_L [S units]: the circular
        shift maximising their cross-correlation (mean removed), refined to sub-sample by a
        parabola through the three largest correlation values; positive when the simplified
        response occurs later. The phase lag is k * lag_S_CL [rad].
    lag_S_CM : the same from C_M [S units].
    cycles : number of cycles integrated, the initial transient included [1].
    cycle_change : change between the last two cycles [fraction]: the largest of
        max |C^(n) - C^(n-1)| over the N samples, over C_N, C_L and C_M of both systems,
        divided by the full system's max - min of that coefficient (the engine's measure,
        :func:`.prescribed.converged_cycle`).
    status : "converged" (cycle_change < tol) or "not-converged" (``max_cycles`` reached or
        the integration produced a non-finite state; then the series hold the last finite
        cycle, or NaN if there is none, and ``message`` says which).
    message : human-readable account of the run (cycles, change, step, step_error).
    step_error : discretisation-error estimate [fraction]: largest change of the sampled
        C_N, C_L, C_M (both systems) when the final cycle is recomputed with half the RK4 step,
        divided by the full system's range; NaN when not computed (non-finite run).
    step : the RK4 step h used [S units].
    """

    theta_deg: float
    k: float
    mach: float
    S: np.ndarray = field(repr=False)
    alpha_full: np.ndarray = field(repr=False)
    alpha_simplified: np.ndarray = field(repr=False)
    C_L_full: np.ndarray = field(repr=False)
    C_M_full: np.ndarray = field(repr=False)
    C_L_simplified: np.ndarray = field(repr=False)
    C_M_simplified: np.ndarray = field(repr=False)
    delta_CL: float
    delta_CM: float
    lag_S_CL: float
    lag_S_CM: float
    cycles: int
    cycle_change: float
    status: str
    message: str
    step_error: float = math.nan
    step: float = math.nan

    @property
    def converged(self) -> bool:
        """Whether ``status == "converged"``."""
        return self.status == "converged"

    @property
    def period(self) -> float:
        """Period of the plunge motion 2 pi/k [S units]."""
        return 2.0 * math.pi / self.k

    @property
    def phase_lag_CL(self) -> float:
        """Phase lag k * lag_S_CL of the simplified C_L [rad]."""
        return self.k * self.lag_S_CL

    @property
    def phase_lag_CM(self) -> float:
        """Phase lag k * lag_S_CM of the simplified C_M [rad]."""
        return self.k * self.lag_S_CM

    def to_dict(self, include_series: bool = False) -> dict:
        """Plain JSON-serialisable dict (non-finite numbers become None).

        Keys: theta_deg, k, delta_CL, delta_CM, lag_S (= lag_S_CL), lag_S_CM, cycles,
        cycle_change, status, message; with ``include_series`` also ``series``, a dict of
        lists S, alpha_full, alpha_simplified, C_L_full, C_M_full, C_L_simplified,
        C_M_simplified.
        """
        out = {
            "theta_deg": json_number(self.theta_deg),
            "k": json_number(self.k),
            "delta_CL": json_number(self.delta_CL),
            "delta_CM": json_number(self.delta_CM),
            "lag_S": json_number(self.lag_S_CL),
            "lag_S_CM": json_number(self.lag_S_CM),
            "cycles": int(self.cycles),
            "cycle_change": json_number(self.cycle_change),
            "status": self.status,
            "message": self.message,
        }
        if include_series:
            out["series"] = {
                name: [json_number(v) for v in getattr(self, name)]
                for name in ("S", "alpha_full", "alpha_simplified", "C_L_full", "C_M_full",
                             "C_L_simplified", "C_M_simplified")
            }
        return out


def circular_lag(reference: np.ndarray, delayed: np.ndarray, dS: float) -> float:
    """Shift [S units] that maximises the circular correlation of ``delayed`` with
    ``reference``; positive when ``delayed`` occurs later.

    Both series sample one period at spacing ``dS``. With the means removed,
    c[m] = sum_j r[j] d[(j + m) mod N] (by FFT); if d(S) = r(S - L) the maximum sits at
    m = L/dS. The integer maximum is refined by the vertex of the parabola through
    c[m-1], c[m], c[m+1]; the result is wrapped into (-N/2, N/2] samples.
    """
    r = np.asarray(reference, dtype=float)
    d = np.asarray(delayed, dtype=float)
    n = r.size
    r = r - r.mean()
    d = d - d.mean()
    c = np.fft.irfft(np.conj(np.fft.rfft(r)) * np.fft.rfft(d), n=n)
    m0 = int(np.argmax(c))
    cm, c0, cp = c[(m0 - 1) % n], c[m0], c[(m0 + 1) % n]
    curvature = cm - 2.0 * c0 + cp
    offset = 0.5 * (cm - cp) / curvature if curvature < 0 else 0.0
    m = m0 + offset
    if m > n / 2:
        m -= n
    return float(m * dS)


# -- public API -------------------------------------------------------------------------------

#: readings that cannot act on the forced oscillation (fixed by Section 4, or multiplying
#: quantities that vanish there: r theta' with theta' = 0, x11 = 0, the structure)
INERT_OPTIONS = ("alpha_1", "Tf_factor", "Tv_factor", "f12_switched", "x_ac", "calc_point",
                 "C_N1", "tau_v", "f16", "vortex", "tf_rule")
#: readings that do act on it
ACTIVE_OPTIONS = ("eta", "K_q", "c27", "chord_force", "x_hat_tie")


#: default most cycles one forced case integrates
MAX_CYCLES = 40


def forced_oscillation(theta_deg: float, k: float, mach: float = 0.3,
                       options: LBOptions | None = None, *, tol: float = 1e-6,
                       max_cycles: int = MAX_CYCLES, samples: int = 720,
                       max_step: float = DEFAULT_MAX_STEP) -> ForcedResponse:
    """Forced plunge xi = sin(kS) at fixed incidence: full (q_f) vs simplified (q_s) system.

    Both systems start from the static state at theta (``lb16_fixed_point_state``, its first
    twelve entries) and are integrated cycle by cycle (period T = 2 pi/k) until the
    cycle-to-cycle change of the sampled C_N, C_L and C_M is below ``tol`` for both systems, or
    ``max_cycles`` is reached. On the last cycle eq. (21) and the time lags are evaluated.
    See the module docstring for the integrator and its step; omega_bar, mu and U* do not
    enter.

    Parameters
    ----------
    theta_deg : fixed geometric incidence [deg], -90 < theta_deg < 90 (seed 001: 0 to 20).
    k : reduced frequency [1], > 0 (seed 001: 0.05 to 0.20).
    mach : Mach number, 0.3 <= mach <= 0.8 (Table 1; checked by the parameters module).
    options : readings (:class:`LBOptions`); the forced setting T_f = T_f0, T_v = T_v0,
        alpha_1 = alpha_10 overrides the corresponding ones.
    tol : convergence threshold of the cycle-to-cycle change [fraction], > 0.
    max_cycles : most cycles integrated, >= 2 (two are needed to compare).
    samples : N samples per cycle, >= 16.
    max_step : largest RK4 step [S units], > 0.

    Returns
    -------
    ForcedResponse
        ``status`` "converged" or "not-converged" (with ``message``); never raises for
        numerical non-convergence.

    Raises
    ------
    ValueError
        ``k`` <= 0 or non-finite; ``theta_deg`` outside (-90, 90); ``mach`` outside Table 1
        (raised by :class:`LBParameters`); ``tol``, ``max_cycles``, ``samples`` or
        ``max_step`` invalid.
    """
    k = check_real("k", k, "reduced frequency", positive=True)
    theta_deg = check_real("theta_deg", theta_deg, "fixed incidence, deg", -90.0, 90.0)
    check_real("tol", tol, "cycle-to-cycle convergence threshold", positive=True)
    check_int("max_cycles", max_cycles, 2, "most cycles integrated")
    check_int("samples", samples, 16, "samples per cycle")
    check_real("max_step", max_step, "largest RK4 step in S units", positive=True)
    if options is None:
        options = LBOptions()
    elif not isinstance(options, LBOptions):
        raise ValueError(f"`options` must be an LBOptions or None, got {type(options).__name__}")
    inert = [name for name in INERT_OPTIONS
             if getattr(options, name) != getattr(LBOptions(), name)]
    if inert:
        raise ValueError("option(s) " + backticked(inert) + " have no effect "
                         "on the forced oscillation of Section 4 (T_f = T_f0, T_v = T_v0, "
                         "alpha_1 = alpha_10 and x11 = 0 (vortex=appendix) are fixed there; "
                         "theta' = theta'' = 0 and no structure); the readings that act are: "
                         + ", ".join(ACTIVE_OPTIONS))
    params = LBParameters.from_spec(theta0_deg=theta_deg, mach=mach, omega_bar=1.0, mu=1.0)
    p, o = resolve(params, options, forced=True)
    r = converged_cycle(SinusoidalPlunge(theta_deg, 1.0, k), p, o, tol=tol,
                        max_cycles=max_cycles, samples=samples, max_step=max_step,
                        axis=params.a_h, mach=params.M, time_constants="fixed")
    full, simplified = r.coefficients["full"], r.coefficients["simplified"]
    dS = r.motion.period / samples
    finite = np.all(np.isfinite(full["C_L"]))
    lag = (lambda name: circular_lag(full[name], simplified[name], dS) if finite  # noqa: E731
           else math.nan)
    return ForcedResponse(
        theta_deg=theta_deg, k=k, mach=params.M, S=r.S, alpha_full=r.alpha.copy(),
        alpha_simplified=r.alpha.copy(), C_L_full=full["C_L"], C_M_full=full["C_M"],
        C_L_simplified=simplified["C_L"], C_M_simplified=simplified["C_M"],
        delta_CL=eq21(simplified["C_L"], full["C_L"]),
        delta_CM=eq21(simplified["C_M"], full["C_M"]),
        lag_S_CL=lag("C_L"), lag_S_CM=lag("C_M"), cycles=r.cycles,
        cycle_change=r.cycle_change, status=r.status, message=r.message,
        step_error=r.step_error, step=r.step)


def forced_sweep(thetas_deg, ks, mach: float = 0.3, options: LBOptions | None = None,
                 progress=None, **kw) -> tuple[ForcedResponse, ...]:
    """:func:`forced_oscillation` over every (theta, k), theta-major (seed 001, Fig. 9).

    Parameters
    ----------
    thetas_deg : iterable of incidences [deg].
    ks : iterable of reduced frequencies [1].
    mach, options : as :func:`forced_oscillation`.
    progress : optional callable(str), called with one line after each case.
    **kw : keyword arguments of :func:`forced_oscillation` (tol, max_cycles, samples,
        max_step).

    Returns
    -------
    tuple of ForcedResponse, ordered ``[(theta_0, k_0), (theta_0, k_1), ..., (theta_1, k_0),
    ...]``.

    Raises
    ------
    ValueError
        An empty ``thetas_deg`` or ``ks``, or any invalid value (checked before the first
        integration).
    """
    thetas = [check_real("theta_deg", t, "fixed incidence, deg", -90.0, 90.0)
              for t in thetas_deg]
    freqs = [check_real("k", k, "reduced frequency", positive=True) for k in ks]
    if not thetas:
        raise ValueError("`thetas_deg` must contain at least one incidence")
    if not freqs:
        raise ValueError("`ks` must contain at least one reduced frequency")
    if progress is not None and not callable(progress):
        raise ValueError("`progress` must be a callable taking one string, or None")
    out = []
    total = len(thetas) * len(freqs)
    for theta in thetas:
        for k in freqs:
            started = time.perf_counter()
            r = forced_oscillation(theta, k, mach, options, **kw)
            out.append(r)
            if progress is not None:
                progress(f"[{len(out)}/{total}] theta = {theta:g} deg, k = {k:g}: {r.status}, "
                         f"delta_CL = {r.delta_CL:.4f}, delta_CM = {r.delta_CM:.4f}, "
                         f"lag_S = {r.lag_S_CL:.3f} ({r.cycles} cycles, "
                         f"{time.perf_counter() - started:.2f} s)")
    return tuple(out)
