"""Periodic orbits of piecewise-smooth systems by shooting: switching times located as events,
sensitivities corrected by saltation matrices (``docs/limit-cycles.md``, "Live switches").

The system is x' = f(x, mu, s), smooth in x and mu for each value of the switch vector s, with
one switching surface g_i(x, mu) = 0 per live switch (s_i = 1 where g_i > 0). Between two
crossings s is frozen and the flow is smooth; at a crossing of surface i at x* the switch
flips and the sensitivity of the state jumps by the saltation matrix (Aizerman & Gantmacher
1958; di Bernardo et al. 2008, eq. 2.38)

    S = I + (f+ - f-) n^T / (n^T f-),      n = dg_i/dx (x*),

with f-/f+ the rates before/after the flip, and the parameter sensitivity by
(f+ - f-) (dg_i/dmu) / (n^T f-). The period map is then x(T; x0) with the exact derivative
M = Phi_K S_K ... S_1 Phi_0 (the monodromy matrix): its eigenvalues are the Floquet
multipliers, one of them the trivial 1.

Integration: CasADi's CVODES (BDF, Newton with the exact AD Jacobian) on the time-scaled
field dx/dsigma = tau f(x, mu, s), sigma in [0, 1], so that one compiled integrator serves every
piece length tau and every frozen switch vector s. The piece sensitivities d x/d x0 and
d x/d mu are CVODES forward sensitivities of the AD variational equations (CasADi's
``jacobian`` of the integrator call), error-controlled to the same tolerance as the state: the
exact derivative of the flow that is computed, not a finite difference. CVODES rather than a
fixed-step Runge-Kutta map because the derivative a fixed-step map gives is exact for the map,
but the map itself has an O(h^4) error that no tolerance controls, and the orbits must agree
with long brute-force integrations of the same live system to integration accuracy.

Events: each piece is sampled on a grid (spacing at most ``T_ref / samples``); a sign change
of a live margin brackets a crossing, which is refined by safeguarded Newton on
g(x(t)) = 0 with g' = n^T f (quadratic, to |dt| <= 1e-13); a margin that turns back towards
its surface inside one interval (cubic Hermite interpolant of g and g') is checked for a
double crossing. A crossing with |n^T f-| <= ``graze_tol`` |n| |f-| (the flow tangent to the
surface), or a margin that turns back within 1e3 rtol of its surface (closer than the
integration decides), is a grazing point, where the saltation matrix is unbounded and the
crossing count changes: the shooting raises :class:`SwitchingError` (status ``"grazing"``) instead of
returning a wrong Jacobian; a crossing after which the flow points back to the surface
(sign n^T f+ != sign n^T f-, Filippov sliding) raises status ``"sliding"``.

Discretisation (:class:`ShootingDiscretisation`): u = (x_0, ..., x_{m-1}, T) for m shooting
segments of duration T/m, residual r_i = x(T/m; x_i) - x_{i+1} (cyclic), and the Poincare
phase condition f_ref . (x_0 - x_ref) = 0, the hyperplane through the last accepted orbit's
start point x_ref orthogonal to the flow there (f_ref = f(x_ref)/|f(x_ref)|): it removes the
time-shift invariance (transversal by construction, since f_ref . f(x_ref) = 1 > 0), and it
is AUTO's choice for shooting; a fixed component would fail wherever that component's rate
vanishes. It follows the ``PeriodicDiscretisation`` protocol of
:mod:`~aeroflutter.solvers.bifurcation.periodic`, so the shared continuation engine drives it.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import casadi as ca
import numpy as np

from ...errors import ComputationError
from .periodic_continuation import PeriodicOrbit, correct_orbit, orbit_at
from ...resultview import result_type

EPS = np.finfo(float).eps
#: statuses of :class:`SwitchingError` (and so of a failed
#: :class:`~.periodic_continuation.Correction` of a shooting orbit)
SWITCHING_STATUSES = ("grazing", "sliding", "integration-failed", "too-many-crossings",
                      "on-surface")


class SwitchingError(ComputationError):
    """The flow map cannot be differentiated here: ``status`` (one of
    :data:`SWITCHING_STATUSES`) and ``message`` say why (e.g. a grazing crossing). A
    :class:`~aeroflutter.system.ComputationError`: the command line reports it in one line
    with exit status 1."""

    def __init__(self, status: str, message: str):
        super().__init__(f"{status}: {message}")
        self.status = status
        self.message = message


# ---------------------------------------------------------------------------------------------
# the switched vector field
# ---------------------------------------------------------------------------------------------
class SwitchedField:
    """x' = f(x, mu, s) with switching surfaces g(x, mu) = 0, compiled for event shooting.

    Parameters
    ----------
    x : SX column (n) of the states.
    mu : SX scalar, the continuation parameter.
    s : SX column (k) of the live switch values (1 where g_i > 0, else 0).
    f : SX column (n), the rate, smooth in (x, mu) at fixed s.
    g : SX column (k), the signed distances to the surfaces (g_i > 0: s_i = 1).
    switch_names : names of the k live switches.
    rtol, atol : CVODES tolerances of every integration (state and sensitivities).
    name : prefix of the CasADi functions.
    """

    #: output points of one sampling integration
    GRID = 32

    def __init__(self, x, mu, s, f, g, switch_names, *, rtol=1e-10, atol=1e-12,
                 name="switched"):
        self.n = int(x.numel())
        self.k = int(s.numel())
        self.switch_names = tuple(switch_names)
        if len(self.switch_names) != self.k or int(g.numel()) != self.k:
            raise ValueError("`g`, `s` and `switch_names` must have one entry per live switch")
        for label, tol in (("rtol", rtol), ("atol", atol)):
            if not (math.isfinite(tol) and tol > 0):
                raise ValueError(f"`{label}` must be finite and > 0, got {tol!r}")
        self.rtol, self.atol = float(rtol), float(atol)
        G = g if self.k else ca.SX(0, 1)
        self._f = ca.Function(f"{name}_f", [x, mu, s], [f])
        self._g = ca.Function(f"{name}_g", [x, mu],
                              [G, ca.jacobian(G, x), ca.jacobian(G, mu)])
        # rate of every margin along the flow, g' = n^T f (for the double-crossing check)
        self._scan = ca.Function(f"{name}_scan", [x, mu, s],
                                 [G, ca.mtimes(ca.jacobian(G, x), f)]).map(self.GRID + 1)
        tau = ca.SX.sym("tau")
        p = ca.vertcat(tau, mu, s)
        dae = {"x": x, "p": p, "ode": tau * f}
        opts = {"abstol": self.atol, "reltol": self.rtol, "max_num_steps": 200000,
                # a branch frozen past its surface may be undefined there (NaN): CVODES
                # retries with shorter steps and the failure is handled by the caller
                "disable_internal_warnings": True, "show_eval_warnings": False}
        self._step = ca.integrator(f"{name}_step", "cvodes", dae, 0.0, 1.0, opts)
        grid = list(np.arange(1, self.GRID + 1) / self.GRID)
        self._grid = ca.integrator(f"{name}_grid", "cvodes", dae, 0.0, grid, opts)
        X0, Tau, Mu = ca.MX.sym("x0", self.n), ca.MX.sym("tau"), ca.MX.sym("mu")
        Sw = ca.MX.sym("s", self.k)
        xf = self._step(x0=X0, p=ca.vertcat(Tau, Mu, Sw))["xf"]
        self._sens = ca.Function(f"{name}_sens", [X0, Tau, Mu, Sw],
                                 [xf, ca.jacobian(xf, X0), ca.jacobian(xf, Mu)])

    @classmethod
    def from_system(cls, system, parameter: str, **kwargs) -> "SwitchedField":
        """The field of a :class:`~aeroflutter.system.System` in one named parameter: its live
        switches (those the caller did not force) are the event switches, the model's
        ``switch_margins`` function gives the surfaces; every other parameter, option and
        forced switch is a constant."""
        x, lam, data, f, _J = system._symbolic
        gen = system.model
        k = system.index(parameter)
        mu = ca.SX.sym(parameter)
        lam_v = system._lam()
        lam_e = ca.vertcat(*[mu if i == k else ca.SX(float(v)) for i, v in enumerate(lam_v)])
        n_o, n_p = len(gen.options), len(gen.parameters)
        data_v = np.asarray(system._data, float)
        live = [i for i in range(len(gen.switches)) if data_v[n_o + i] < 0]
        names = tuple(gen.switches[i][0] for i in live)
        s = ca.SX.sym("s", len(live))
        data_e = [ca.SX(float(v)) for v in data_v]
        for j, i in enumerate(live):
            data_e[n_o + i] = s[j]
        data_e = ca.vertcat(*data_e) if data_e else ca.SX(0, 1)
        F = ca.substitute(f, ca.vertcat(lam, data), ca.vertcat(lam_e, data_e))
        if live:
            margins = gen.function(gen.switch_margins)
            g_all = margins(x=x, p=lam_e[:n_p], o=data_e[:n_o])["g"]
            g = ca.vertcat(*[g_all[i] for i in live])
        else:
            g = ca.SX(0, 1)
        kwargs.setdefault("name", system._fname)
        return cls(x, mu, s, F, g, names, **kwargs)

    # -- evaluations ---------------------------------------------------------------------------
    def rate(self, x, mu, s) -> np.ndarray:
        """f(x, mu, s)."""
        return np.asarray(self._f(x, mu, s), float).ravel()

    def margins(self, x, mu):
        """(g (k,), dg/dx (k, n), dg/dmu (k,)) at x."""
        g, gx, gm = self._g(x, mu)
        return (np.asarray(g, float).ravel(), np.asarray(gx, float).reshape(self.k, self.n),
                np.asarray(gm, float).ravel())

    def sides(self, x, mu) -> np.ndarray:
        """The side (+1 / -1) of x on every live surface; on a surface (|g| within rounding)
        the side the flow enters, sign(n^T f) (the same with either value of the switch, or
        :class:`SwitchingError` ``"on-surface"``)."""
        g, gx, _gm = self.margins(x, mu)
        side = np.sign(g)
        tol = 1e3 * EPS * (1.0 + np.abs(x).max())
        for i in np.flatnonzero(np.abs(g) <= tol):
            rates = []
            for v in (0.0, 1.0):
                s = np.where(side > 0, 1.0, 0.0)
                s[i] = v
                rates.append(float(gx[i] @ self.rate(x, mu, s)))
            if not (rates[0] * rates[1] > 0):
                raise SwitchingError("on-surface", f"x lies on the `{self.switch_names[i]}` "
                                     f"surface with the flow tangent to it or sliding "
                                     f"(n^T f = {rates[0]:.3g}, {rates[1]:.3g})")
            side[i] = np.sign(rates[0])
        return side.astype(int)

    def _integrate(self, x, tau, mu, s) -> np.ndarray:
        try:
            out = self._step(x0=x, p=np.concatenate(([tau, mu], s)))["xf"]
        except RuntimeError as exc:
            raise SwitchingError("integration-failed", _cvodes(exc)) from None
        return _finite(out)

    def _samples(self, x, tau, mu, s) -> np.ndarray:
        try:
            out = self._grid(x0=x, p=np.concatenate(([tau, mu], s)))["xf"]
        except RuntimeError as exc:
            raise SwitchingError("integration-failed", _cvodes(exc)) from None
        return _finite(out).reshape(self.n, self.GRID).T

    def _window(self, x, window, h_max, mu, s) -> np.ndarray:
        """Samples over ``window``; where the integration fails the window is shortened
        (down to one sample spacing ``h_max``): a branch frozen past its surface may leave
        the model's domain (e.g. a separation point below 0) before the samples show the
        crossing, and a shorter window ends nearer to it."""
        while True:
            try:
                return self._samples(x, window, mu, s), window
            except SwitchingError:
                if window <= h_max * (1 + 1e-12):
                    raise
                window = max(window / 4, h_max)

    def _sensitivity(self, x, tau, mu, s):
        try:
            xf, Px, Pm = self._sens(x, tau, mu, s)
        except RuntimeError as exc:
            raise SwitchingError("integration-failed", _cvodes(exc)) from None
        return _finite(xf), np.asarray(Px, float), _finite(Pm)

    # -- the flow with events -------------------------------------------------------------------
    def flow(self, x0, duration: float, mu: float, *, h_max: float,
             sensitivities: bool = True, graze_tol: float = 1e-4,
             max_crossings: int = 1000) -> "SegmentFlow":
        """Integrate from ``x0`` for ``duration`` with every live switch flipped at its
        located crossing.

        Parameters
        ----------
        h_max : largest spacing of the event-detection samples [time].
        sensitivities : also return the saltation-corrected d x/d x0 and d x/d mu.
        graze_tol : a crossing with |n^T f-| <= graze_tol |n| |f-| is grazing (error).
        max_crossings : more crossings than this (chattering) is an error.

        Raises
        ------
        SwitchingError
            Grazing, sliding, a CVODES failure or too many crossings.
        """
        x0 = np.asarray(x0, float).ravel()
        duration = float(duration)
        if not (math.isfinite(duration) and duration > 0):
            raise SwitchingError("integration-failed",
                                 f"the segment duration must be > 0, got {duration:g}")
        n = self.n
        side = self.sides(x0, mu) if self.k else np.zeros(0, int)
        s = np.where(side > 0, 1.0, 0.0)
        M = np.eye(n) if sensitivities else None
        dmu = np.zeros(n) if sensitivities else None
        piece_x, piece_t = x0, 0.0      # start of the current smooth piece
        xc, tc = x0, 0.0                # last sample
        ts, xs = [0.0], [x0]
        crossings = []
        while True:
            window = min(duration - tc, self.GRID * h_max)
            X, window = self._window(xc, window, h_max, mu, s)
            T = tc + window * np.arange(1, self.GRID + 1) / self.GRID
            hit = self._first_crossing(xc, tc, X, T, mu, s, side) if self.k else None
            if hit is None:
                ts.extend(T)
                xs.extend(X)
                xc, tc = X[-1], T[-1]
                if tc >= duration * (1 - 4 * EPS):
                    break
                continue
            i, t_star, j = hit
            ts.extend(T[:j])
            xs.extend(X[:j])
            if len(crossings) >= max_crossings:
                raise SwitchingError("too-many-crossings", f"more than {max_crossings} "
                                     f"crossings in a segment of length {duration:g}")
            tau = t_star - piece_t
            if sensitivities:
                x_star, Px, Pm = self._sensitivity(piece_x, tau, mu, s)
                M = Px @ M
                dmu = Px @ dmu + Pm
            else:
                x_star = self._integrate(piece_x, tau, mu, s)
            g, gx, gm = self.margins(x_star, mu)
            nrm = gx[i]
            s_new = s.copy()
            s_new[i] = 1.0 - s[i]
            f_minus, f_plus = self.rate(x_star, mu, s), self.rate(x_star, mu, s_new)
            a, b = float(nrm @ f_minus), float(nrm @ f_plus)
            name = self.switch_names[i]
            scale = np.linalg.norm(nrm) * np.linalg.norm(f_minus)
            if not abs(a) > graze_tol * scale:
                raise SwitchingError("grazing", f"the flow grazes the `{name}` surface at t = "
                                     f"{t_star:.6g} (n^T f- = {a:.3g}, |n||f-| = "
                                     f"{scale:.3g}): the saltation matrix is unbounded")
            if not (a * b > 0 and np.sign(a) == -side[i]):
                raise SwitchingError("sliding", f"after crossing the `{name}` surface at t = "
                                     f"{t_star:.6g} the flow points back to it (n^T f- = "
                                     f"{a:.3g}, n^T f+ = {b:.3g}): Filippov sliding")
            if sensitivities:
                jump = f_plus - f_minus
                S = np.eye(n) + np.outer(jump, nrm) / a
                M = S @ M
                dmu = S @ dmu + jump * (gm[i] / a)
            crossings.append(SwitchCrossing(switch=name, time=float(t_star), x=x_star,
                                            side_after=int(-side[i]), normal_rate=a,
                                            normal_rate_after=b, margin=float(g[i])))
            side = side.copy()
            side[i] = -side[i]
            s = s_new
            piece_x, piece_t = x_star, float(t_star)
            xc, tc = x_star, float(t_star)
            ts.append(tc)
            xs.append(xc)
        tau = duration - piece_t
        if sensitivities:
            x_end, Px, Pm = self._sensitivity(piece_x, tau, mu, s)
            M = Px @ M
            dmu = Px @ dmu + Pm
        else:
            x_end = self._integrate(piece_x, tau, mu, s) if tau > 0 else piece_x
        ts[-1], xs[-1] = duration, x_end
        return SegmentFlow(x_end=x_end, rate_end=self.rate(x_end, mu, s), monodromy=M,
                           d_mu=dmu, crossings=tuple(crossings), t=np.asarray(ts),
                           x=np.asarray(xs), switches_end=s)

    def _first_crossing(self, xc, tc, X, T, mu, s, side):
        """(switch index, crossing time, index of the first sample past it) of the earliest
        crossing among the samples X at times T after (tc, xc), or None."""
        xs = np.vstack([xc, X])
        ts = np.concatenate(([tc], T))
        G, D = self._scan(xs.T, mu, s)
        G = np.asarray(G, float).T * side    # > 0: still on its side
        D = np.asarray(D, float).T * side    # its rate
        for j in range(1, len(ts)):
            found = []
            for i in np.flatnonzero(G[j] <= 0):
                found.append((self._refine(i, xs[j - 1], ts[j - 1], ts[j], mu, s, side[i]), i))
            if not found:
                for i in np.flatnonzero((D[j - 1] < 0) & (D[j] > 0)):
                    t_in = self._turning(i, xs[j - 1], ts[j - 1], ts[j], mu, s, side[i],
                                         G[j - 1, i], G[j, i], D[j - 1, i], D[j, i])
                    if t_in is not None:
                        found.append((self._refine(i, xs[j - 1], ts[j - 1], t_in, mu, s,
                                                   side[i]), i))
            if found:
                t_star, i = min(found)
                return int(i), t_star, j - 1
        return None

    def _turning(self, i, xa, ta, tb, mu, s, side, ga, gb, da, db):
        """A time inside (ta, tb) on the other side of surface i when the margin (side * g,
        values ga, gb and rates da < 0 < db at the ends) turns back inside the interval (two
        crossings between samples), else None."""
        h = tb - ta
        # cubic Hermite of side*g on [0, 1]: its minimum
        c = np.array([ga, da * h, -3 * ga - 2 * da * h + 3 * gb - db * h,
                      2 * ga + da * h - 2 * gb + db * h])
        roots = np.roots([3 * c[3], 2 * c[2], c[1]]) if abs(c[3]) + abs(c[2]) > 0 else []
        cand = [r.real for r in roots if abs(r.imag) < 1e-12 and 0 < r.real < 1]
        if not cand:
            return None
        r = min(cand, key=lambda v: np.polyval(c[::-1], v))
        if np.polyval(c[::-1], r) > 0.5 * min(ga, gb):
            return None
        t_mid = ta + r * h
        x_mid = self._integrate(xa, t_mid - ta, mu, s)
        g_mid = side * self.margins(x_mid, mu)[0][i]
        if g_mid <= 0:
            return t_mid
        if g_mid <= 1e3 * self.rtol * (1.0 + np.abs(x_mid).max()):
            # closer than the integration resolves: whether it crosses is not decided
            raise SwitchingError("grazing", f"the flow touches the `{self.switch_names[i]}` "
                                 f"surface at t = {t_mid:.6g} (margin {g_mid:.3g}) without "
                                 "crossing: a grazing orbit")
        return None

    def _refine(self, i, xa, ta, tb, mu, s, side, max_iter=60) -> float:
        """The crossing time of surface i in (ta, tb] from the sample (ta, xa): safeguarded
        Newton on g_i(x(t)) = 0 with g_i' = n^T f."""
        lo, hi = 0.0, tb - ta
        g_lo = side * self.margins(xa, mu)[0][i]
        xb = self._integrate(xa, hi, mu, s)
        g_hi = side * self.margins(xb, mu)[0][i]
        d = hi * g_lo / (g_lo - g_hi) if g_lo != g_hi else 0.5 * hi
        for _ in range(max_iter):
            x = self._integrate(xa, d, mu, s) if d > 0 else xa
            g, gx, _gm = self.margins(x, mu)
            G = side * g[i]
            if G > 0:
                lo = d
            else:
                hi = d
            rate = side * float(gx[i] @ self.rate(x, mu, s))
            step = -G / rate if rate != 0 else math.inf
            new = d + step
            if not lo < new < hi:
                new = 0.5 * (lo + hi)
            if abs(new - d) <= 1e-13 * (1.0 + abs(ta) + abs(d)) or hi - lo <= 1e-14 * (
                    1.0 + abs(ta)):
                return ta + new
            d = new
        return ta + d


def _cvodes(exc) -> str:
    return "CVODES failed: " + str(exc).strip().splitlines()[-1][:200]


def _finite(v) -> np.ndarray:
    a = np.asarray(v, float).ravel()
    if not np.all(np.isfinite(a)):
        raise SwitchingError("integration-failed", "the integration returned a non-finite "
                             "state")
    return a


# ---------------------------------------------------------------------------------------------
# results
# ---------------------------------------------------------------------------------------------
@result_type
@dataclass(frozen=True)
class SwitchCrossing:
    """One located crossing of a switching surface.

    Attributes
    ----------
    switch : name of the switch.
    time : time of the crossing from the start of its segment [time].
    x : state at the crossing.
    side_after : +1 (switch true after it) or -1.
    normal_rate, normal_rate_after : n^T f before and after the flip [margin/time] (same
        sign: a transversal crossing).
    margin : |g| left at the located point (integration accuracy).
    """

    switch: str
    time: float
    x: np.ndarray
    side_after: int
    normal_rate: float
    normal_rate_after: float
    margin: float


@dataclass(frozen=True)
class SegmentFlow:
    """The flow over one shooting segment.

    Attributes
    ----------
    x_end : state at the end.
    rate_end : f at the end (with the switches of the last piece): d x_end / d duration.
    monodromy : saltation-corrected d x_end / d x0 (None without sensitivities).
    d_mu : d x_end / d mu, crossing-time shifts included (None without sensitivities).
    crossings : the located crossings, in time order.
    t, x : the detection samples and crossing points (t[0] = 0, t[-1] = duration).
    switches_end : live switch values at the end.
    """

    x_end: np.ndarray
    rate_end: np.ndarray
    monodromy: np.ndarray | None
    d_mu: np.ndarray | None
    crossings: tuple
    t: np.ndarray
    x: np.ndarray
    switches_end: np.ndarray


# ---------------------------------------------------------------------------------------------
# the discretisation
# ---------------------------------------------------------------------------------------------
@dataclass
class ShootingDiscretisation:
    """Single (``segments=1``) or multiple shooting for a :class:`SwitchedField`, following
    the ``PeriodicDiscretisation`` protocol of :mod:`.periodic`.

    u = (x_0, ..., x_{m-1}, T); residual rows r_i = x(T/m; x_i) - x_{i+1 mod m} (n each) and
    the phase condition f_ref . (x_0 - x_ref) = 0 (module docstring), x_ref and f_ref reset
    by :meth:`accept`.

    Parameters
    ----------
    switched : the :class:`SwitchedField`.
    x_ref : a point of the (approximate) orbit, the first reference of the phase condition.
    mu_ref : the parameter value there.
    period_ref : the approximate period, which sets the event-detection spacing
        T_ref / ``samples``.
    segments : m >= 1.
    samples : event-detection samples per period.
    graze_tol : see :meth:`SwitchedField.flow`.
    """

    switched: SwitchedField
    x_ref: np.ndarray
    mu_ref: float
    period_ref: float
    segments: int = 1
    samples: int = 400
    graze_tol: float = 1e-4
    f_ref: np.ndarray = field(init=False)
    _last: dict = field(init=False, default_factory=dict)

    def __post_init__(self):
        if not (isinstance(self.segments, (int, np.integer)) and self.segments >= 1):
            raise ValueError(f"`segments` must be an integer >= 1, got {self.segments!r}")
        if not (isinstance(self.samples, (int, np.integer)) and self.samples >= 8):
            raise ValueError(f"`samples` must be an integer >= 8, got {self.samples!r}")
        if not (math.isfinite(self.period_ref) and self.period_ref > 0):
            raise ValueError(f"`period_ref` must be finite and > 0, got {self.period_ref!r}")
        self.x_ref = np.asarray(self.x_ref, float).ravel().copy()
        self.f_ref = self._direction(self.x_ref, self.mu_ref)

    @property
    def n(self) -> int:
        return self.switched.n

    @property
    def size(self) -> int:
        return self.segments * self.n + 1

    @property
    def switch_names(self) -> tuple:
        """The live switches (events), as counted in an orbit's ``switch_crossings``."""
        return self.switched.switch_names

    def _direction(self, x, mu) -> np.ndarray:
        side = self.switched.sides(x, mu)
        f = self.switched.rate(x, mu, np.where(side > 0, 1.0, 0.0))
        norm = np.linalg.norm(f)
        if not norm > 0:
            raise ValueError("the reference point of the phase condition is a fixed point "
                             "(f = 0): start from a point of the orbit")
        return f / norm

    # -- construction of u ---------------------------------------------------------------------
    def initial_u(self, x0, period, mu) -> np.ndarray:
        """u from one point and the period: the other segment starts by integration."""
        x0 = np.asarray(x0, float).ravel()
        xs = [x0]
        for _ in range(1, self.segments):
            xs.append(self._flow(xs[-1], period / self.segments, mu, False).x_end)
        return np.concatenate(xs + [np.array([float(period)])])

    def _flow(self, x, duration, mu, sens, h_max=None):
        h = self.period_ref / self.samples if h_max is None else h_max
        return self.switched.flow(x, duration, mu, h_max=h, sensitivities=sens,
                               graze_tol=self.graze_tol)

    def _split(self, u):
        u = np.asarray(u, float).ravel()
        if u.shape != (self.size,):
            raise ValueError(f"`u` must have {self.size} entries, got {u.size}")
        return u[:-1].reshape(self.segments, self.n), float(u[-1])

    # -- the protocol --------------------------------------------------------------------------
    def residual(self, u, mu):
        """(r, dr/du, dr/dmu): shooting rows and the phase row, exact (saltation-corrected)
        derivatives. Raises :class:`SwitchingError` where the flow map is not
        differentiable (grazing, sliding) or cannot be computed."""
        xs, T = self._split(u)
        m, n = self.segments, self.n
        if not (math.isfinite(T) and T > 0):
            raise SwitchingError("integration-failed", f"the period must be > 0, got {T:g}")
        r = np.zeros(self.size)
        J = np.zeros((self.size, self.size))
        dmu = np.zeros(self.size)
        flows = []
        for i in range(m):
            fl = self._flow(xs[i], T / m, mu, True)
            flows.append(fl)
            nxt = (i + 1) % m
            rows = slice(i * n, (i + 1) * n)
            r[rows] = fl.x_end - xs[nxt]
            J[rows, i * n:(i + 1) * n] += fl.monodromy
            J[rows, nxt * n:(nxt + 1) * n] -= np.eye(n)
            J[rows, -1] = fl.rate_end / m
            dmu[rows] = fl.d_mu
        r[-1] = float(self.f_ref @ (xs[0] - self.x_ref))
        J[-1, :n] = self.f_ref
        self._last = {"u": np.asarray(u, float).copy(), "mu": float(mu), "flows": flows}
        return r, J, dmu

    def period(self, u) -> float:
        return self._split(u)[1]

    def _flows(self, u, mu):
        last = self._last
        if last and last["mu"] == float(mu) and np.array_equal(last["u"], u):
            return last["flows"]
        self.residual(u, mu)
        return self._last["flows"]

    def monodromy(self, u, mu) -> np.ndarray:
        """Saltation-corrected monodromy matrix of the orbit through x_0 (product of the
        segment maps)."""
        M = np.eye(self.n)
        for fl in self._flows(u, mu):
            M = fl.monodromy @ M
        return M

    def multipliers(self, u, mu) -> np.ndarray:
        """Floquet multipliers: eigenvalues of :meth:`monodromy`, decreasing modulus."""
        lam = np.linalg.eigvals(self.monodromy(u, mu))
        return lam[np.argsort(-np.abs(lam))]

    def crossings(self, u, mu) -> tuple:
        """Every switch crossing over one period, in time order (times from t = 0)."""
        xs, T = self._split(u)
        out = []
        for i, fl in enumerate(self._flows(u, mu)):
            out.extend(SwitchCrossing(c.switch, c.time + i * T / self.segments, c.x,
                                      c.side_after, c.normal_rate, c.normal_rate_after,
                                      c.margin) for c in fl.crossings)
        return tuple(out)

    def profile(self, u, mu, points: int = 2000):
        """(t, X) over one period on a detection grid of ``points`` per period, crossing
        points included; t[0] = 0, t[-1] = T."""
        xs, T = self._split(u)
        ts, Xs = [], []
        for i in range(self.segments):
            fl = self._flow(xs[i], T / self.segments, mu, False, h_max=T / points)
            t, X = fl.t + i * T / self.segments, fl.x
            if i:
                t, X = t[1:], X[1:]
            ts.append(t)
            Xs.append(X)
        t = np.concatenate(ts)
        t[-1] = T
        return t, np.vstack(Xs)

    def accept(self, u, mu) -> None:
        """New phase reference: the accepted orbit's x_0 and its normalised rate."""
        xs, _T = self._split(u)
        self.x_ref = xs[0].copy()
        self.mu_ref = float(mu)
        self.f_ref = self._direction(self.x_ref, mu)
        self.period_ref = self.period(u)


# ---------------------------------------------------------------------------------------------
# one orbit
# ---------------------------------------------------------------------------------------------
def orbit(disc: ShootingDiscretisation, u, mu, parameter: str = "mu", *,
          tol: float = 1e-9) -> PeriodicOrbit:
    """Correct ``u`` at ``mu`` (:func:`~.periodic_continuation.correct_orbit`, at most 12
    Newton steps) and describe the orbit (multipliers, crossings, profile:
    :func:`~.periodic_continuation.orbit_at`, the generic
    :class:`~.periodic_continuation.PeriodicOrbit`)."""
    c = correct_orbit(disc, u, mu, tol=tol, max_iter=12)
    if c.converged:
        try:
            return describe(orbit_at(disc, c.u, mu, parameter, c.residual), c.message)
        except SwitchingError as exc:  # e.g. the finer profile grid finds a grazing point
            return failed_orbit(c.u, mu, parameter, disc.n, exc.status,
                                f"{c.message}; then {exc.message}", c.residual)
    return failed_orbit(c.u, mu, parameter, disc.n, c.status, c.message, c.residual)


def failed_orbit(u, mu, parameter: str, n: int, status: str, message: str,
                 residual: float = math.inf) -> PeriodicOrbit:
    """A :class:`~.periodic_continuation.PeriodicOrbit` with no orbit: empty profile and
    multipliers, the unknowns ``u`` reached (its start point the guess), ``status``."""
    u = np.asarray(u, float).ravel()
    return PeriodicOrbit(parameter, float(mu), float(u[-1]), np.zeros(0), np.zeros((0, n)),
                         np.zeros(0, complex), math.inf, False, float(residual), None, u,
                         status=status, message=message)


def describe(o: PeriodicOrbit, message: str = "converged") -> PeriodicOrbit:
    """``o`` (an orbit of a shooting discretisation, computed by
    :func:`~.periodic_continuation.orbit_at`, e.g. along a branch of
    :func:`~.periodic_continuation.continue_orbits`) with ``message`` followed by the account
    of its crossings and largest non-trivial multiplier; nothing is recomputed."""
    others = o.nontrivial
    return replace(o, message=message + f"; {len(o.crossings)} switch crossings per period; "
                   f"largest non-trivial |multiplier| "
                   f"{np.abs(others).max() if others.size else 0:.6g}")
