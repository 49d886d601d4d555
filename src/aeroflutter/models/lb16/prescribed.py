"""Prescribed motion of model B (``lb16``): the aerodynamics alone, seed 001 Sections 3 and 4.

The structure is replaced by a prescribed periodic motion of the section: pitch theta(S) about
a named axis and plunge xi(S) = h/b of that axis (S = 2Vt/c, nondimensional time in
semichords). Only the twelve aerodynamic states x1..x12 of the Leishman-Beddoes model are
integrated; they see the motion through

    x13 = theta, x14 = theta', x15 = xi, x16 = xi',   x14' = theta'', x16' = xi'',

once with the full pitch rate q_f (``lb16_rhs_full`` with this prescribed x', eq. 15) and once
with the simplified q_s (``lb16_rhs_simplified``, eq. 20). The outputs are the generated
C_N, C_C, C_L, C_D and C_M of both systems and the effective incidence alpha of eq. (9).

Motions (each has a period T in S units, a fundamental reduced frequency k = 2 pi/T and the S
of its first sample):

- :class:`SinusoidalPitch`: theta = a0 + a1 sin(kS), xi = 0 (Section 3, Figs. 3-4; the
  measured dynamic-stall frames); the first sample is at kS = -90 deg, the minimum of theta.
- :class:`SinusoidalPlunge`: theta fixed, xi = A sin(kS) (Section 4, Figs. 5-9; the first
  sample is at S = 0).
- :class:`SeriesMotion`: one period of theta(S) [and xi(S)] read from a CSV file, with its
  rates from the file or from periodic cubic splines.

The pitch axis is the elastic axis a_h of the parameters (semichords aft of mid-chord): the
calculation point of eqs. (8)-(14) is then r = 2 x_ac - 1 - a_h aft of it (``calc_point``
reading), zero for pitch about the quarter chord, where the effective incidence equals theta
exactly. About any other axis alpha and q_f carry the r theta' and r theta'' terms.

The time-constant rule is a reading (``docs/readings/lb16.md``, "Prescribed motion"):
``time_constants="switched"`` applies item 12 (T_f = Tf_factor T_f0 in f10 while |x9| > C_N1,
as Appendix A and Section 5 use it); ``"fixed"`` holds T_f = T_f0 and T_v = T_v0 throughout,
as Section 4 does; ``"lb89"`` applies the rule of Leishman & Beddoes 1989 (option ``tf_rule``:
T_f = T_f0/2 while the vortex is on the chord, 0 < tau_v <= T_vl, 4 T_f0 for one passage time
after it has left, T_f0 otherwise; T_v = T_v0, halved after the passage under vortex=lb89). The vortex reading ``vortex`` (:class:`.parameters.LBOptions`): under
``appendix`` (Appendix A as printed) x11 has no source, starts at zero and stays zero, so T_v
(``Tv_factor``) cannot act and is rejected by name; under ``lb89`` (Leishman & Beddoes 1989)
x11 is fed by dC_v/dS while the vortex builds up. The vortex time tau_v is an event-driven
timer integrated beside each system: tau_v' = 1 while |x9| > C_N1, and tau_v is reset to zero
at the end of any step where |x9| <= C_N1; it replaces the ``tau_v`` reading (rejected when
set), in the x11 source and decay (lb89) and in the centre-of-pressure term of C_M.

Integrator
----------
Classical fixed-step Runge-Kutta (RK4), one CasADi call per cycle (a ``fold`` over the steps of
each sample interval, a ``mapaccum`` over the N intervals), both systems at once (24 states and
the two vortex timers); the motion enters as numbers evaluated by NumPy at every RK4 stage
(three rows of six per step), so one compiled cycle function serves every motion. Why
fixed-step and one call per cycle (rather than ``scipy.integrate.solve_ivp``): see
:mod:`.forced`, whose plunge case is one motion of this module; in short the cycle map is then
a deterministic function of the initial state (the cycle-to-cycle change decays to round-off),
every sample falls on a step boundary, and a whole cycle costs one call (~0.05-0.2 s) instead
of ~1e5 Python callbacks.

The step is h = T/(N m) with the smallest integer m such that h <= ``max_step`` (default 0.02
S units). The right-hand side is continuous with kinks only under ``"fixed"``; under
``"switched"`` the f10 time constant jumps at |x9| = C_N1 and the branches of f10 and f12
switch at |x9|/C_N_alpha = alpha_1 and |x13| = alpha_1: RK4 drops to first order locally at
those crossings. The achieved accuracy is therefore measured, not assumed: the converged cycle
is integrated again with h/2 and the largest change of the sampled coefficients, divided by
the reference system's range, is ``step_error``.

Convergence: cycles are integrated from the static state at theta(S_start) (the generated
``lb16_fixed_point_state``, first twelve entries) until the cycle-to-cycle change (the largest
change of the sampled C_N, C_L and C_M of each requested system between consecutive cycles,
divided by the reference system's max - min) is below ``tol``; a cycle that does not converge
within ``max_cycles`` is a result with ``status = "not-converged"``, never an exception.
"""
from __future__ import annotations

import csv
import math
import time
from dataclasses import dataclass, field, replace
from functools import lru_cache
from pathlib import Path

import casadi as ca
import numpy as np

from ...errors import backticked
from ...loader import load_model
from ...resultview import result_type
from ...results import json_number
from .fixed_points import StaticEquilibrium
from .layout import (LIVE, N_STATES, OPTION_NAMES, PARAMETER, PARAMETER_NAMES, X9, X13,
                     X14, X15, X16)
from .parameters import LBOptions, LBParameters, resolve

#: Number of aerodynamic states integrated per system (x1..x12, the states before x13).
N_AERO = X13
if (X14, X15, X16) != (X13 + 1, X13 + 2, X13 + 3) or X16 != N_STATES - 1:
    raise ImportError("the prescribed motion needs the generated state order x1..x12, x13, "
                      "x14, x15, x16")

#: Default largest RK4 step [S units] (see the module docstrings here and in :mod:`.forced`).
DEFAULT_MAX_STEP = 0.02
#: The two systems: full (q_f, eq. 15) and simplified (q_s, eq. 20).
SYSTEMS = ("full", "simplified")
#: The generated coefficients, in the row order of the sampled output (per system).
COEFFICIENTS = ("C_N", "C_C", "C_L", "C_D", "C_M")
#: The coefficients whose cycle-to-cycle change decides convergence.
CONVERGENCE_COEFFICIENTS = ("C_N", "C_L", "C_M")
#: The time-constant readings (first = default of :func:`prescribed_motion`).
TIME_CONSTANT_RULES = ("switched", "fixed", "lb89")
#: Named pitch axes [semichords aft of mid-chord] (the elastic axis a_h of the parameters).
AXES = {"quarter-chord": -0.5, "mid-chord": 0.0, "three-quarter-chord": 0.5}
#: Readings that cannot act on a prescribed motion: the structure (f16) and tau_v (the vortex
#: timer replaces it); under vortex=appendix also Tv_factor (x11 has no source and stays 0).
INERT_OPTIONS = ("f16", "tau_v")

_N_P, _N_O = len(PARAMETER_NAMES), len(OPTION_NAMES)
#: integrated per cycle: x1..x12 of the full, x1..x12 of the simplified system, and the
#: vortex timer tau_v of each (time since |x9| > C_N1 began [S units], zero otherwise)
_N_Z = 2 * N_AERO + 2
#: rows of one motion sample: theta, theta', theta'', xi, xi', xi''
_N_M = 6
#: the sampled output rows: alpha, then COEFFICIENTS of the full, then of the simplified system
_ALPHA = 0


def _row(system: str, name: str) -> int:
    return 1 + SYSTEMS.index(system) * len(COEFFICIENTS) + COEFFICIENTS.index(name)


# -- checks -------------------------------------------------------------------------------------

def check_int(name, value, lo, what) -> int:
    """``value`` as an int >= ``lo``, else a ValueError naming ``name``."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise ValueError(f"`{name}` ({what}) must be an integer >= {lo}, got {value!r}")
    if value < lo:
        raise ValueError(f"`{name}` ({what}) must be an integer >= {lo}, got {value!r}")
    return int(value)


def check_real(name, value, what, lo=-math.inf, hi=math.inf, positive=False) -> float:
    """``value`` as a finite float in (lo, hi) (and > 0 with ``positive``), else a ValueError
    naming ``name`` and the range."""
    bad = isinstance(value, (bool, np.bool_)) or not isinstance(
        value, (int, float, np.integer, np.floating))
    v = math.nan if bad else float(value)
    ok = math.isfinite(v) and lo < v < hi and (v > 0 or not positive)
    if not ok:
        rng = "> 0 and finite" if positive else f"in ({lo:g}, {hi:g})"
        raise ValueError(f"`{name}` must be {rng} ({what}), got {value!r}")
    return v


def eq21(model: np.ndarray, reference: np.ndarray) -> float:
    """Eq. (21): rms(model - reference) / (max reference - min reference) over one cycle
    [fraction, not percent]; NaN when the reference has no range."""
    model = np.asarray(model, float)
    reference = np.asarray(reference, float)
    span = float(np.ptp(reference))
    rms = float(np.sqrt(np.mean((model - reference) ** 2)))
    return rms / span if span > 0 else math.nan


def pitch_axis(axis) -> float:
    """The pitch axis [semichords aft of mid-chord] of a name in :data:`AXES` or a number in
    (-1, 1)."""
    if isinstance(axis, str):
        if axis in AXES:
            return AXES[axis]
        try:
            axis = float(axis)
        except ValueError:
            raise ValueError(f"`axis` must be one of {', '.join(AXES)} or a number in (-1, 1) "
                             f"(semichords aft of mid-chord), got {axis!r}") from None
    return check_real("axis", axis, "pitch axis, semichords aft of mid-chord", -1.0, 1.0)


def read_lines(path, what: str) -> list:
    """The lines of a text file, or a ValueError naming the file (``what``: "motion file")."""
    try:
        return Path(path).read_text().splitlines()
    except OSError as exc:
        raise ValueError(f"{path}: cannot read the {what} ({exc.strerror})") from None


# -- motions ------------------------------------------------------------------------------------

class _Harmonic:
    """Period 2 pi/k [S units] of a motion with a reduced frequency ``k``."""

    @property
    def period(self) -> float:
        """2 pi/k [S units]."""
        return 2.0 * math.pi / self.k


@dataclass(frozen=True)
class SinusoidalPitch(_Harmonic):
    """theta(S) = a0 + a1 sin(kS), xi = 0: pitch oscillation (seed 001, Section 3).

    Attributes
    ----------
    alpha_mean_deg : a0, mean pitch angle [deg], in (-90, 90).
    amplitude_deg : a1, pitch amplitude [deg], >= 0, with |a0| + a1 < 90.
    k : reduced frequency omega b/V [1] (per unit S), > 0.
    """

    alpha_mean_deg: float
    amplitude_deg: float
    k: float

    def __post_init__(self):
        a0 = check_real("alpha_mean_deg", self.alpha_mean_deg, "mean pitch angle, deg",
                        -90.0, 90.0)
        a1 = check_real("amplitude_deg", self.amplitude_deg, "pitch amplitude, deg", -1e-300,
                        90.0)
        if abs(a0) + a1 >= 90.0:
            raise ValueError(f"`alpha_mean_deg` +- `amplitude_deg` must stay inside (-90, 90) "
                             f"deg, got {a0:g} +- {a1:g}")
        object.__setattr__(self, "alpha_mean_deg", a0)
        object.__setattr__(self, "amplitude_deg", a1)
        object.__setattr__(self, "k", check_real("k", self.k, "reduced frequency",
                                                 positive=True))

    @property
    def S_start(self) -> float:
        """S of the first sample: kS = -90 deg, the minimum of theta."""
        return -0.5 * math.pi / self.k

    def values(self, S) -> np.ndarray:
        """(6, n): theta [rad], theta', theta'' [rad per S, per S^2], xi, xi', xi'' at S."""
        S = np.asarray(S, float)
        a0, a1, k = math.radians(self.alpha_mean_deg), math.radians(self.amplitude_deg), self.k
        s, c, z = np.sin(k * S), np.cos(k * S), np.zeros_like(S)
        return np.vstack([a0 + a1 * s, a1 * k * c, -a1 * k * k * s, z, z, z])

    def describe(self) -> dict:
        return {"kind": "pitch", "alpha_mean_deg": self.alpha_mean_deg,
                "amplitude_deg": self.amplitude_deg, "k": self.k}


@dataclass(frozen=True)
class SinusoidalPlunge(_Harmonic):
    """theta fixed, xi(S) = A sin(kS): plunge oscillation (seed 001, Section 4, A = 1).

    Attributes
    ----------
    theta_deg : fixed pitch angle [deg], in (-90, 90).
    amplitude : A, plunge amplitude h/b [semichords], >= 0 (xi positive downward, eq. 8).
    k : reduced frequency [1], > 0.
    """

    theta_deg: float
    amplitude: float
    k: float

    def __post_init__(self):
        object.__setattr__(self, "theta_deg", check_real(
            "theta_deg", self.theta_deg, "fixed incidence, deg", -90.0, 90.0))
        object.__setattr__(self, "amplitude", check_real(
            "amplitude", self.amplitude, "plunge amplitude, semichords", -1e-300, math.inf))
        object.__setattr__(self, "k", check_real("k", self.k, "reduced frequency",
                                                 positive=True))

    @property
    def S_start(self) -> float:
        """S of the first sample: 0 (xi = 0, rising)."""
        return 0.0

    def values(self, S) -> np.ndarray:
        S = np.asarray(S, float)
        A, k = self.amplitude, self.k
        s, c = np.sin(k * S), np.cos(k * S)
        z = np.zeros_like(S)
        return np.vstack([np.full_like(S, math.radians(self.theta_deg)), z, z, A * s,
                          A * k * c, -A * k * k * s])

    def describe(self) -> dict:
        return {"kind": "plunge", "theta_deg": self.theta_deg, "amplitude": self.amplitude,
                "k": self.k}


@dataclass(frozen=True)
class SeriesMotion:
    """One period of a prescribed motion given at samples (read by :meth:`from_csv`).

    theta and xi are interpolated by periodic cubic splines through the samples (the last
    sample closes the period and must repeat the first); their rates come from the given rate
    samples when present (then theta'' and xi'' from the spline of the rate), otherwise from
    the derivatives of the splines.

    Attributes
    ----------
    S : (n,) nondimensional time [S units], strictly increasing; period S[-1] - S[0].
    theta : (n,) pitch angle [rad]; ``xi`` (n,) plunge h/b [semichords].
    theta_dot, xi_dot : (n,) rates [per unit S] or None (from the splines).
    source : where the samples came from (file name), for messages.
    """

    S: np.ndarray = field(repr=False)
    theta: np.ndarray = field(repr=False)
    xi: np.ndarray = field(repr=False)
    theta_dot: np.ndarray | None = field(default=None, repr=False)
    xi_dot: np.ndarray | None = field(default=None, repr=False)
    source: str = "series"

    def __post_init__(self):
        from scipy.interpolate import CubicSpline

        S = np.asarray(self.S, float)
        if S.ndim != 1 or S.size < 5 or not np.all(np.isfinite(S)):
            raise ValueError(f"{self.source}: `S` must hold at least 5 finite samples")
        if np.any(np.diff(S) <= 0):
            i = int(np.argmax(np.diff(S) <= 0))
            raise ValueError(f"{self.source}: S must increase strictly (sample {i + 2} after "
                             f"sample {i + 1})")
        splines = {}
        for name in ("theta", "xi", "theta_dot", "xi_dot"):
            y = getattr(self, name)
            if y is None:
                continue
            y = np.asarray(y, float)
            if y.shape != S.shape or not np.all(np.isfinite(y)):
                raise ValueError(f"{self.source}: `{name}` must be {S.size} finite samples")
            scale = max(1.0, float(np.max(np.abs(y))))
            if abs(y[-1] - y[0]) > 1e-9 * scale:
                raise ValueError(f"{self.source}: the last sample must close the period "
                                 f"(repeat the first): {name} = {y[0]:g} then {y[-1]:g}")
            y = y.copy()
            y[-1] = y[0]
            splines[name] = CubicSpline(S, y, bc_type="periodic")
        object.__setattr__(self, "_splines", splines)

    @classmethod
    def from_csv(cls, path, *, mach: float | None = None, chord: float = 1.0,
                 a_sound: float = 340.3) -> "SeriesMotion":
        """Read a motion CSV: a header row naming the columns, then one row per sample.

        Columns (any order): the time, ``S`` (nondimensional, semichords of travel) or ``t``
        [s], and ``alpha_deg`` (pitch angle, deg) are required; ``xi`` (plunge h/b, default
        0), ``alpha_dot_deg`` and ``xi_dot`` (rates per unit of the time column: per unit S,
        or per second with ``t``) are optional. Lines starting with ``#`` are comments. With
        ``t`` the time is converted by S = 2 V t / c, V = ``mach`` ``a_sound`` (item 1: the
        model's a = 340.3 m/s and c = 1 m unless given), and ``mach`` is required.

        Raises
        ------
        ValueError
            A missing column, an unparsable value (naming the file and the line), the time not
            increasing, a period not closed, ``t`` without ``mach``.
        """
        path = Path(path)
        rows, header, lines = [], None, []
        for lineno, raw in enumerate(read_lines(path, "motion file"), 1):
            line = raw.strip()
            if not line or line.startswith("#"):
                continue
            cells = [c.strip() for c in next(csv.reader([line]))]
            if header is None:
                header = cells
                missing = [c for c in ("alpha_deg",) if c not in header]
                if "S" not in header and "t" not in header:
                    missing.insert(0, "S` or `t")
                if missing:
                    raise ValueError(f"{path}:{lineno}: missing column(s) "
                                     + backticked(missing)
                                     + f" in the header (found {', '.join(header)})")
                continue
            if len(cells) != len(header):
                raise ValueError(f"{path}:{lineno}: {len(cells)} values for {len(header)} "
                                 "columns")
            try:
                rows.append([float(c) for c in cells])
            except ValueError:
                raise ValueError(f"{path}:{lineno}: not a number in {line!r}") from None
            lines.append(lineno)
        if header is None or len(rows) < 5:
            raise ValueError(f"{path}: needs a header row and at least 5 samples")
        data = np.array(rows)
        col = {name: data[:, header.index(name)] for name in header}
        time_name, scale = "S", 1.0
        if "S" not in col:
            if mach is None:
                raise ValueError(f"{path}: a `t` column [s] needs the Mach number to convert "
                                 "it to S = 2 V t / c")
            time_name = "t"
            scale = 2.0 * check_real("mach", mach, "Mach number", positive=True) * check_real(
                "a_sound", a_sound, "speed of sound, m/s", positive=True) / check_real(
                "chord", chord, "chord, m", positive=True)
        bad = np.flatnonzero(np.diff(col[time_name]) <= 0)
        if bad.size:
            raise ValueError(f"{path}:{lines[bad[0] + 1]}: {time_name} must increase strictly")
        bad = np.flatnonzero(np.abs(col["alpha_deg"]) >= 90)
        if bad.size:
            raise ValueError(f"{path}:{lines[bad[0]]}: alpha_deg = "
                             f"{col['alpha_deg'][bad[0]]:g} outside (-90, 90) deg")
        rad = math.pi / 180.0
        rate = (lambda name, unit=1.0: None if name not in col  # noqa: E731
                else col[name] * unit / scale)
        return cls(S=col[time_name] * scale, theta=col["alpha_deg"] * rad,
                   xi=col.get("xi", np.zeros(len(rows))),
                   theta_dot=rate("alpha_dot_deg", rad), xi_dot=rate("xi_dot"),
                   source=str(path))

    @property
    def period(self) -> float:
        return float(self.S[-1] - self.S[0])

    @property
    def k(self) -> float:
        """Fundamental reduced frequency 2 pi/T [1]."""
        return 2.0 * math.pi / self.period

    @property
    def S_start(self) -> float:
        return float(self.S[0])

    def values(self, S) -> np.ndarray:
        S = np.asarray(S, float)
        Sm = self.S_start + np.mod(S - self.S_start, self.period)
        sp = self._splines
        out = []
        for name, rate in (("theta", "theta_dot"), ("xi", "xi_dot")):
            if rate in sp:
                out += [sp[name](Sm), sp[rate](Sm), sp[rate](Sm, 1)]
            else:
                out += [sp[name](Sm), sp[name](Sm, 1), sp[name](Sm, 2)]
        return np.vstack(out)

    def describe(self) -> dict:
        return {"kind": "series", "source": self.source, "samples": int(np.size(self.S)),
                "period_S": self.period, "k": self.k}


# -- result -------------------------------------------------------------------------------------

@result_type
@dataclass(frozen=True)
class PrescribedResponse:
    """Converged cycle of model B's aerodynamics under a prescribed motion.

    Attributes
    ----------
    motion : the motion (:class:`SinusoidalPitch`, :class:`SinusoidalPlunge`,
        :class:`SeriesMotion`).
    mach : Mach number [1].
    axis : pitch axis a_h [semichords aft of mid-chord].
    time_constants : the time-constant reading, "switched", "fixed" or "lb89".
    systems : the systems reported, a subset of ("full", "simplified") in that order.
    S : (N,) nondimensional time of the samples of the final cycle [S units], equally spaced
        over one period from the motion's first sample, endpoint excluded.
    phase_deg : (N,) k (S - n T) in degrees, n the number of whole cycles before the final
        one: the phase of the motion over one cycle (for :class:`SinusoidalPitch` -90 (the
        minimum of theta) to 270 - 360/N; for :class:`SinusoidalPlunge` 0 to 360 - 360/N).
    theta : (N,) prescribed pitch angle [rad] (what measured frames call alpha).
    alpha : (N,) effective incidence of eq. (9) at the calculation point [rad] (equal to
        theta for pitch about the aerodynamic centre without plunge).
    coefficients : {system: {name: (N,) array}} of C_N, C_C, C_L, C_D, C_M [1] (C_M about
        the quarter chord, C_L and C_D under the ``chord_force`` reading).
    cycles : cycles integrated, the transient included [1].
    cycle_change : change between the last two cycles [fraction]: the largest
        max |C^(n) - C^(n-1)| of C_N, C_L, C_M of the reported systems divided by the
        reference system's (full if reported) max - min of that coefficient.
    status : "converged" (cycle_change < tol) or "not-converged" (``max_cycles`` reached or
        a non-finite state; the series then hold the last finite cycle, NaN if none).
    message : human-readable account (cycles, change, step, step_error, time).
    step_error : largest change of the sampled C_N, C_L, C_M when the final cycle is
        recomputed with half the step, over the reference range [fraction]; NaN if not
        computed.
    step : RK4 step h [S units].
    """

    motion: object
    mach: float
    axis: float
    time_constants: str
    systems: tuple
    S: np.ndarray = field(repr=False)
    phase_deg: np.ndarray = field(repr=False)
    theta: np.ndarray = field(repr=False)
    alpha: np.ndarray = field(repr=False)
    coefficients: dict = field(repr=False)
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

    def coefficient(self, system: str, name: str) -> np.ndarray:
        """The (N,) series of coefficient ``name`` (C_N, C_C, C_L, C_D, C_M) of ``system``."""
        if system not in self.coefficients:
            raise ValueError(f"`system` must be one of {', '.join(self.coefficients)}, got "
                             f"{system!r}")
        if name not in COEFFICIENTS:
            raise ValueError(f"`name` must be one of {', '.join(COEFFICIENTS)}, got {name!r}")
        return self.coefficients[system][name]

    def to_dict(self, system: str) -> dict:
        """JSON-ready dict of one system: ``cycle`` (lists phase_deg, alpha_deg (= theta),
        alpha_effective_deg, CN, CM, CL, CC, CD), converged, status, message, cycles,
        cycle_change, step_error, step, motion, mach, axis, time_constants, system."""
        c = self.coefficients[system]
        num = lambda a: [json_number(v) for v in a]  # noqa: E731
        return {
            "system": system,
            "cycle": {"phase_deg": num(self.phase_deg), "alpha_deg": num(np.degrees(self.theta)),
                      "alpha_effective_deg": num(np.degrees(self.alpha)),
                      "CN": num(c["C_N"]), "CM": num(c["C_M"]), "CL": num(c["C_L"]),
                      "CC": num(c["C_C"]), "CD": num(c["C_D"])},
            "converged": self.converged, "status": self.status, "message": self.message,
            "cycles": int(self.cycles), "cycle_change": json_number(self.cycle_change),
            "step_error": json_number(self.step_error), "step": json_number(self.step),
            "motion": self.motion.describe(), "mach": json_number(self.mach),
            "axis": self.axis, "time_constants": self.time_constants,
        }


# -- CasADi functions (built once per process) --------------------------------------------------

@lru_cache(maxsize=None)
def _functions() -> tuple[ca.Function, ca.Function]:
    """(RK4 step, coefficients) of both systems under a prescribed motion.

    ``step(z, m, h, par) -> z_next`` advances z = [x1..x12 full; x1..x12 simplified] by one
    classical RK4 step; m (18) holds the motion [theta, theta', theta'', xi, xi', xi''] at the
    start, the middle and the end of the step; par = [p, o]. ``coefficients(z, m6, par)`` ->
    [alpha, C_N..C_M full, C_N..C_M simplified]. The generated functions are called
    symbolically with every branch live (s = -1).
    """
    model = load_model("lb16")
    rhs_full = model.function("lb16_rhs_full")
    rhs_simpl = model.function("lb16_rhs_simplified")
    coef_full = model.function("lb16_coefficients_full")
    coef_simpl = model.function("lb16_coefficients_simplified")
    kinematics = model.function("lb16_kinematics")

    z = ca.SX.sym("z", _N_Z)
    m = ca.SX.sym("m", 3 * _N_M)
    m6 = ca.SX.sym("m6", _N_M)
    par = ca.SX.sym("par", _N_P + _N_O)
    h = ca.SX.sym("h")
    p, o = par[:_N_P], par[_N_P:]
    s = ca.DM(LIVE)
    i_tau, C_N1 = PARAMETER["tau_v"], par[PARAMETER["C_N1"]]

    def state(xa, mm):
        # x13 = theta, x14 = theta', x15 = xi, x16 = xi'
        return ca.vertcat(xa, mm[0], mm[1], mm[3], mm[4])

    def rate(mm):
        # the prescribed x' of the motion rows; f1..f12 read only x14' = theta'' and
        # x16' = xi'' (the derivation's affine_columns check)
        return ca.vertcat(ca.SX.zeros(N_AERO), mm[1], mm[2], mm[4], mm[5])

    def timed(tau):
        # the vortex time tau_v of the generated functions is the timer of this system
        return ca.vertcat(p[:i_tau], tau, p[i_tau + 1:])

    def split(z_):
        return (z_[:N_AERO], z_[N_AERO:2 * N_AERO]), (z_[2 * N_AERO], z_[2 * N_AERO + 1])

    def active(xa):
        # the vortex condition |x9| > C_N1 of the generated `vortex` switch
        return ca.fabs(xa[X9]) > C_N1

    def rhs(z_, mm):
        (xf, xs), (tf, ts) = split(z_)
        f_f = rhs_full(x=state(xf, mm), xdot=rate(mm), p=timed(tf), o=o, s=s)["f"]
        f_s = rhs_simpl(x=state(xs, mm), p=timed(ts), o=o, s=s)["f"]
        return ca.vertcat(f_f[:N_AERO], f_s[:N_AERO], ca.if_else(active(xf), 1.0, 0.0),
                          ca.if_else(active(xs), 1.0, 0.0))

    F = ca.Function("lb16_prescribed_rhs", [z, m6, par], [rhs(z, m6)])
    m0, mh, m1 = m[:_N_M], m[_N_M:2 * _N_M], m[2 * _N_M:]
    k1 = F(z, m0, par)
    k2 = F(z + h / 2 * k1, mh, par)
    k3 = F(z + h / 2 * k2, mh, par)
    k4 = F(z + h * k3, m1, par)
    z_rk = z + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    # the timer restarts when the vortex condition ends (checked at the end of every step)
    (xf, xs), (tf, ts) = split(z_rk)
    z_next = ca.vertcat(xf, xs, ca.if_else(active(xf), tf, 0.0),
                        ca.if_else(active(xs), ts, 0.0))
    step = ca.Function("lb16_prescribed_rk4", [z, m, h, par], [z_next],
                       ["z", "m", "h", "par"], ["z_next"])

    (xf, xs), (tf, ts) = split(z)
    cf = coef_full(x=state(xf, m6), xdot=rate(m6), p=timed(tf), o=o, s=s)
    cs = coef_simpl(x=state(xs, m6), p=timed(ts), o=o, s=s)
    alpha = kinematics(x=state(xf, m6), xdot=rate(m6), p=p)["alpha"]
    rows = [alpha] + [cf[n] for n in COEFFICIENTS] + [cs[n] for n in COEFFICIENTS]
    coefficients = ca.Function("lb16_prescribed_coefficients", [z, m6, par],
                               [ca.vertcat(*rows)], ["z", "m", "par"], ["c"])
    return step, coefficients


@lru_cache(maxsize=32)
def _cycle_function(samples: int, substeps: int) -> ca.Function:
    """One cycle in one call: (z0, motion (18 x N m), h, par) -> z at the end of every sample
    interval (26 x N); each interval folds ``substeps`` RK4 steps, ``mapaccum`` chains the N
    intervals (memory O(N m) for the motion, O(N) for the states)."""
    step, _ = _functions()
    z = ca.MX.sym("z", _N_Z)
    mcols = ca.MX.sym("m", 3 * _N_M, substeps)
    h = ca.MX.sym("h")
    par = ca.MX.sym("par", _N_P + _N_O)
    interval = ca.Function("lb16_prescribed_interval", [z, mcols, h, par],
                           [step.fold(substeps)(z, mcols, h, par)])
    return interval.mapaccum("lb16_prescribed_cycle", samples)


@lru_cache(maxsize=32)
def _sample_function(n_samples: int) -> ca.Function:
    _, coefficients = _functions()
    return coefficients.map(n_samples)


# -- engine -------------------------------------------------------------------------------------

def _integrate_cycle(motion, z0, S0, samples, substeps, par):
    """One cycle from S0: (sample S (N,), output rows (11, N), state at S0 + T (26,))."""
    period = motion.period
    h = period / (samples * substeps)
    S_steps = S0 + h * np.arange(samples * substeps)
    mot = np.vstack([motion.values(S_steps), motion.values(S_steps + h / 2),
                     motion.values(S_steps + h)])
    Z = np.asarray(_cycle_function(samples, substeps)(z0, mot, h, par))
    S = S_steps[::substeps]
    Zs = np.column_stack([z0, Z[:, :-1]])
    C = np.asarray(_sample_function(samples)(Zs, motion.values(S), par))
    return S, C, Z[:, -1].copy()


def _change(new, old, systems):
    reference = "full" if "full" in systems else systems[0]
    out = 0.0
    for name in CONVERGENCE_COEFFICIENTS:
        span = np.ptp(new[_row(reference, name)])
        for system in systems:
            diff = float(np.max(np.abs(new[_row(system, name)] - old[_row(system, name)])))
            out = max(out, diff / span if span > 0 else (0.0 if diff == 0 else math.inf))
    return out


def converged_cycle(motion, p, o, *, systems=SYSTEMS, tol=1e-6, max_cycles=40, samples=360,
                    max_step=DEFAULT_MAX_STEP, axis=-0.5, mach=math.nan,
                    time_constants="fixed") -> PrescribedResponse:
    """The engine: integrate cycle by cycle until the change is below ``tol``.

    ``p`` and ``o`` are the resolved generated vectors (:func:`.parameters.resolve`); the
    readings they carry are the caller's business (:func:`prescribed_motion` and
    :func:`.forced.forced_oscillation` resolve them). ``axis``, ``mach`` and
    ``time_constants`` are recorded in the result only. Arguments as
    :func:`prescribed_motion`.
    """
    tol = check_real("tol", tol, "cycle-to-cycle convergence threshold", positive=True)
    max_cycles = check_int("max_cycles", max_cycles, 2, "most cycles integrated")
    samples = check_int("samples", samples, 16, "samples per cycle")
    max_step = check_real("max_step", max_step, "largest RK4 step in S units", positive=True)
    systems = tuple(s for s in SYSTEMS if s in systems)
    if not systems:
        raise ValueError(f"`systems` must name at least one of {', '.join(SYSTEMS)}")
    period = motion.period
    substeps = max(1, math.ceil(period / samples / max_step))
    h = period / (samples * substeps)
    S_start = motion.S_start
    theta0 = float(motion.values(np.array([S_start]))[0, 0])
    x_static = StaticEquilibrium(load_model("lb16"), o).state(theta0, p)[:N_AERO]
    z = np.concatenate([x_static, x_static, [0.0, 0.0]])
    par = np.concatenate([p, o]).astype(float)

    started = time.perf_counter()
    previous, last = None, None
    change, status, failure, cycles, n = math.inf, "not-converged", "", 0, 0
    for n in range(max_cycles):
        S0 = S_start + n * period
        S, C, z_end = _integrate_cycle(motion, z, S0, samples, substeps, par)
        cycles = n + 1
        if not (np.all(np.isfinite(C)) and np.all(np.isfinite(z_end))):
            failure = (f"non-finite state or coefficient in cycle {cycles} (S from {S0:.6g}); "
                       "the series hold the last finite cycle")
            cycles = n
            break
        last = (S, C, z)
        if previous is not None:
            change = _change(C, previous, systems)
            if change < tol:
                status = "converged"
                break
        previous = C
        z = z_end
    phase = np.degrees(motion.k * S_start) + 360.0 * np.arange(samples) / samples
    if last is None:
        nan = np.full(samples, math.nan)
        S = S_start + n * period + period * np.arange(samples) / samples
        return PrescribedResponse(
            motion=motion, mach=mach, axis=axis, time_constants=time_constants,
            systems=systems, S=S, phase_deg=phase, theta=motion.values(S)[0], alpha=nan,
            coefficients={s: {c: nan for c in COEFFICIENTS} for s in systems},
            cycles=cycles, cycle_change=math.nan, status="not-converged",
            message=f"not converged: {failure}", step=h)
    S, C, z_start = last
    step_error = math.nan
    if not failure:
        _, C_half, _ = _integrate_cycle(motion, z_start, S[0], samples, 2 * substeps, par)
        if np.all(np.isfinite(C_half)):
            step_error = _change(C_half, C, systems)
    elapsed = time.perf_counter() - started
    change_text = "n/a (one cycle)" if not math.isfinite(change) else f"{change:.3g}"
    detail = (f"RK4 step {h:.4g} S units ({samples * substeps} steps per cycle), "
              f"step-halving change {step_error:.2g}, {elapsed:.2f} s")
    if status == "converged":
        message = (f"converged after {cycles} cycles: cycle-to-cycle change {change_text} "
                   f"< tol = {tol:g}; {detail}")
    elif failure:
        message = f"not converged: {failure}; last change {change_text}; {detail}"
    else:
        message = (f"not converged after max_cycles = {max_cycles} cycles: cycle-to-cycle "
                   f"change {change_text} >= tol = {tol:g}; results are from the last cycle; "
                   f"{detail}")
    coefficients = {s: {c: C[_row(s, c)].copy() for c in COEFFICIENTS} for s in systems}
    return PrescribedResponse(
        motion=motion, mach=mach, axis=axis, time_constants=time_constants, systems=systems,
        S=S, phase_deg=phase, theta=motion.values(S)[0], alpha=C[_ALPHA].copy(),
        coefficients=coefficients, cycles=cycles, cycle_change=change, status=status,
        message=message, step_error=step_error, step=h)


def resolved_vectors(motion, mach, options, axis, time_constants):
    """(p, o, a_h) for a prescribed motion: the parameters at the motion's first pitch angle
    with the elastic axis at the pitch axis; the structure does not enter (omega_bar = mu = 1
    are placeholders: only rows x1..x12 are used, and they see the structure only through
    the prescribed x13..x16)."""
    if options is None:
        options = LBOptions()
    elif not isinstance(options, LBOptions):
        raise ValueError(f"`options` must be an LBOptions or None, got {type(options).__name__}")
    if time_constants not in TIME_CONSTANT_RULES:
        raise ValueError(f"`time_constants` must be one of {', '.join(TIME_CONSTANT_RULES)}, "
                         f"got {time_constants!r}")
    default = LBOptions()
    if options.tf_rule != default.tf_rule:
        raise ValueError("option `tf_rule` is set by `time_constants` in a prescribed motion "
                         "(time_constants=lb89 for the rule of Leishman & Beddoes 1989)")
    names = list(INERT_OPTIONS)
    if options.vortex == "appendix":
        names.append("Tv_factor")
    if time_constants in ("fixed", "lb89"):
        names += ["Tf_factor", "f12_switched", "Tv_factor"]
    inert = [n for n in dict.fromkeys(names) if getattr(options, n) != getattr(default, n)]
    if inert:
        raise ValueError("option(s) " + backticked(inert) + " have no effect "
                         f"on a prescribed motion with time_constants={time_constants} and "
                         f"vortex={options.vortex} (the structure is prescribed, tau_v is the "
                         "vortex timer" + ("; x11 has no source in Appendix A and stays zero"
                                           if options.vortex == "appendix" else "")
                         + ("; T_f = T_f0 and T_v = T_v0 throughout"
                            if time_constants == "fixed" else "")
                         + ("; the time constants of Leishman & Beddoes 1989 replace the "
                            "item-12 factors" if time_constants == "lb89" else "") + ")")
    if time_constants == "fixed":
        options = replace(options, Tf_factor=1.0, Tv_factor=1.0)
    elif time_constants == "lb89":
        options = replace(options, tf_rule="lb89")
    a_h = pitch_axis(axis)
    theta0_deg = math.degrees(float(motion.values(np.array([motion.S_start]))[0, 0]))
    params = LBParameters.from_spec(theta0_deg=theta0_deg, mach=mach, omega_bar=1.0, mu=1.0,
                                    a_h=a_h)
    p, o = resolve(params, options)
    return p, o, a_h, params.M


def prescribed_motion(motion, mach: float = 0.3, options: LBOptions | None = None, *,
                      systems=SYSTEMS, axis="quarter-chord", time_constants="switched",
                      tol: float = 1e-6, max_cycles: int = 40, samples: int = 360,
                      max_step: float = DEFAULT_MAX_STEP) -> PrescribedResponse:
    """Converged cycle of the LB aerodynamics (x1..x12) under a prescribed motion.

    Parameters
    ----------
    motion : :class:`SinusoidalPitch`, :class:`SinusoidalPlunge` or :class:`SeriesMotion`.
    mach : Mach number, 0.3 <= mach <= 0.8 (Table 1).
    options : readings (:class:`LBOptions`); ``f16``, ``tau_v`` and ``Tv_factor`` cannot act
        and are rejected by name when set, as are ``Tf_factor`` and ``f12_switched`` under
        ``time_constants="fixed"``.
    systems : the systems reported ("full", "simplified" or both); both are integrated.
    axis : pitch axis, a name of :data:`AXES` or a number in (-1, 1) [semichords aft of
        mid-chord]; default the quarter chord (the experiments of Section 3).
    time_constants : "switched" (item 12 applied when |x9| > C_N1), "fixed" (T_f = T_f0,
        Section 4) or "lb89" (the vortex-time rule of Leishman & Beddoes 1989).
    tol : threshold of the cycle-to-cycle change [fraction], > 0.
    max_cycles : most cycles, >= 2. samples : N samples per cycle, >= 16.
    max_step : largest RK4 step [S units], > 0.

    Returns
    -------
    PrescribedResponse
        ``status`` "converged" or "not-converged"; never raises for non-convergence.

    Raises
    ------
    ValueError
        An invalid motion, Mach number, option, axis, rule or setting, naming it.
    """
    if not isinstance(motion, (SinusoidalPitch, SinusoidalPlunge, SeriesMotion)):
        raise ValueError("`motion` must be a SinusoidalPitch, SinusoidalPlunge or "
                         f"SeriesMotion, got {type(motion).__name__}")
    if isinstance(systems, str):
        systems = (systems,)
    bad = [s for s in systems if s not in SYSTEMS]
    if bad or not systems:
        raise ValueError(f"`systems` must name one or both of {', '.join(SYSTEMS)}, got "
                         f"{systems!r}")
    p, o, a_h, mach = resolved_vectors(motion, mach, options, axis, time_constants)
    return converged_cycle(motion, p, o, systems=systems, tol=tol, max_cycles=max_cycles,
                           samples=samples, max_step=max_step, axis=a_h, mach=mach,
                           time_constants=time_constants)


def static_curves(alpha_deg, mach: float = 0.3, options: LBOptions | None = None, *,
                  time_constants="switched") -> dict:
    """The model's static C_N, C_C, C_L, C_D, C_M at incidences ``alpha_deg`` [deg].

    Each point is the steady state at theta = alpha (``lb16_fixed_point_state``, eq. 22's
    f(x, 0) = 0 for the aerodynamic rows) with theta' = xi = xi' = 0, where both systems
    coincide; the time-constant rule cannot act on it (it changes rates, not steady states)
    and is accepted only to check the options alike.
    """
    a = np.atleast_1d(np.asarray(alpha_deg, float))
    if a.ndim != 1 or not np.all(np.isfinite(a)) or np.any(np.abs(a) >= 90):
        raise ValueError("`alpha_deg` must be finite incidences in (-90, 90) deg")
    motion = SinusoidalPitch(0.0, 0.0, 1.0)
    p, o, _, _ = resolved_vectors(motion, mach, options, "quarter-chord", time_constants)
    eq = StaticEquilibrium(load_model("lb16"), o)
    Z = np.column_stack([np.concatenate([np.tile(eq.state(math.radians(v), p)[:N_AERO], 2),
                                         [0.0, 0.0]]) for v in a])
    M = np.zeros((_N_M, a.size))
    M[0] = np.radians(a)
    C = np.asarray(_sample_function(a.size)(Z, M, np.concatenate([p, o])))
    return {name: C[_row("simplified", name)] for name in COEFFICIENTS}
