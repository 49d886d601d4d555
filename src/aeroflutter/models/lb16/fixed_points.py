"""Model B's static equilibrium: the roots of eq. (22) of seed 001 and their fixed points.

R(theta; p, o) = 0 is the generated ``lb16_static_residual`` (with its exact dR/dtheta); the
fixed-point state on a root is the generated ``lb16_fixed_point_state``. Two routes:

- robust: the sign changes of R on a theta grid (:meth:`StaticEquilibrium.scan`), refined by
  Brent's method (:meth:`~StaticEquilibrium.refine_brent`) or by Newton with the exact
  derivative safeguarded by bisection (:meth:`~StaticEquilibrium.refine_newton`);
- fast: Newton unrolled in a compiled CasADi graph (:func:`newton_expr`), accepted by
  :func:`newton_converged`.
"""
from __future__ import annotations

import math
import threading

import casadi as ca
import numpy as np
from scipy.optimize import brentq

from ...casadi_buffers import BatchedFunction, BufferedFunction
from ...kernels import check_kernel, kernel_function
from .layout import X9, X13

#: default half-width of the eq. (22) bracket around theta0 [deg]
BRACKET_HALF_WIDTH_DEG = 30.0
#: theta limit of the model (alpha = atan2(U, L) needs L > 0) [deg]
THETA_LIMIT_DEG = 89.5
#: tolerance of both refinements [rad]
REFINE_TOL = 1e-15
#: Newton steps unrolled in the compiled route, and the largest step each may take [rad]
#: (1 deg: the iterate stays near the root it starts from)
NEWTON_STEPS = 10
NEWTON_STEP_CAP = math.radians(1.0)
#: the compiled route's acceptance: last Newton step below this [rad]
NEWTON_THETA_TOL = 1e-12

#: the evaluators of each residual, per thread: a BufferedFunction/BatchedFunction holds
#: buffers (state), so threads never share one
_THREAD = threading.local()


def default_bracket_deg(theta0_deg: float) -> tuple[float, float]:
    """theta0 -+ :data:`BRACKET_HALF_WIDTH_DEG` within -+:data:`THETA_LIMIT_DEG` [deg]."""
    return (max(theta0_deg - BRACKET_HALF_WIDTH_DEG, -THETA_LIMIT_DEG),
            min(theta0_deg + BRACKET_HALF_WIDTH_DEG, THETA_LIMIT_DEG))


def checked_bracket_deg(theta0_deg: float, bracket_deg=None) -> tuple[float, float]:
    """``bracket_deg`` (lo, hi) [deg] validated, or the default one around theta0."""
    if bracket_deg is None:
        return default_bracket_deg(theta0_deg)
    try:
        lo, hi = (float(v) for v in bracket_deg)
    except (TypeError, ValueError):
        raise ValueError(f"`bracket_deg` must be two numbers (lo, hi) in degrees, got "
                         f"{bracket_deg!r}") from None
    if not (-THETA_LIMIT_DEG <= lo < hi <= THETA_LIMIT_DEG):
        raise ValueError(f"`bracket_deg` must satisfy -{THETA_LIMIT_DEG} <= lo < hi <= "
                         f"{THETA_LIMIT_DEG} degrees, got ({lo}, {hi})")
    return lo, hi


def region(d9: float, d13: float) -> int:
    """Region 1, 2, 3 (seed 001, Fig. 11) or 4 from |x9| - C_N1 and |x13| - alpha_1."""
    return {(False, False): 1, (True, False): 2, (True, True): 3,
            (False, True): 4}[(d9 > 0, d13 > 0)]


def margins(x, C_N1: float, alpha_1: float) -> tuple[float, float]:
    """(|x9| - C_N1, |x13| - alpha_1) of a state: the model is symmetric, every switch tests
    |x9| and |x13| (boundaries at -+)."""
    return float(abs(x[X9]) - C_N1), float(abs(x[X13]) - alpha_1)


def nearest(brackets, target: float):
    """The bracket (a, b, Ra, Rb) whose midpoint is nearest ``target`` [rad]."""
    mids = np.array([0.5 * (a + b) for a, b, _, _ in brackets])
    return brackets[int(np.argmin(np.abs(mids - target)))]


def newton_expr(residual: ca.Function, guess, p, o):
    """(theta, last step) after :data:`NEWTON_STEPS` Newton steps on eq. (22) from
    ``guess``, each capped at :data:`NEWTON_STEP_CAP`, with the exact dR/dtheta (symbolic)."""
    t, step = guess, ca.SX(0)
    for _ in range(NEWTON_STEPS):
        R, dR = residual(t, p, o)
        step = ca.fmin(ca.fmax(R / dR, -NEWTON_STEP_CAP), NEWTON_STEP_CAP)
        t = t - step
    return t, step


def newton_converged(theta, step):
    """Acceptance of the compiled route: finite theta, last step <= :data:`NEWTON_THETA_TOL`."""
    return np.isfinite(theta) & (np.abs(step) <= NEWTON_THETA_TOL)


class StaticEquilibrium:
    """Eq. (22) under one option vector ``o``, for any parameter vector ``p``.

    Parameters
    ----------
    generated : the loaded model (``lb16_static_residual``, ``lb16_fixed_point_state``).
    o : the option codes.
    kernel : the kernel path of the mapped residual (:mod:`aeroflutter.kernels`).
    """

    def __init__(self, generated, o, kernel=None):
        self.kernel = check_kernel(kernel)
        self.residual = generated.function("lb16_static_residual")
        self.state_fun = generated.function("lb16_fixed_point_state")
        self.o = np.asarray(o, float).ravel()
        self._one, self._batch = self._functions()

    def _functions(self) -> tuple:
        """(one point, many points with p and o shared) of (R, dR/dtheta), cached per process
        (every fixed point of a sweep builds its own model)."""
        key = (id(self.residual), self.kernel)
        maps = _THREAD.__dict__.setdefault("maps", {})
        if key not in maps:
            th, pp, oo = (ca.SX.sym("theta"), ca.SX.sym("p", self.residual.size1_in(1)),
                          ca.SX.sym("o", self.residual.size1_in(2)))
            R, dR = self.residual(th, pp, oo)
            one = ca.Function("lb16_R", [th, pp, oo], [R, dR], ["theta", "p", "o"],
                              ["R", "dR"])
            one = kernel_function(one, self.kernel)   # the map loops over the compiled one
            maps[key] = (self.residual, BufferedFunction(one, self.kernel),
                          BatchedFunction(one, self.kernel, shared=[1, 2]))
        return maps[key][1:]

    def values(self, theta, p) -> np.ndarray:
        """R at every angle of ``theta`` [rad] (one mapped call)."""
        theta = np.asarray(theta, float).ravel()
        # a copy: the batch's output buffer is reused by its next call
        return self._batch(theta, p, self.o)[0].ravel().copy()

    def at(self, theta: float, p) -> tuple[float, float]:
        """(R, dR/dtheta) at one angle [rad]."""
        R, dR = self._one(theta, p, self.o)
        return float(R[0, 0]), float(dR[0, 0])

    def scan(self, lo: float, hi: float, n: int, p) -> tuple:
        """(grid, brackets): R on ``n`` points over [lo, hi] [rad] and, increasing, every
        (a, b, Ra, Rb) holding a root: a sign change of R between neighbours, or a = b at a
        grid point where R is exactly 0."""
        grid = np.linspace(lo, hi, int(n))
        R = self.values(grid, p)
        sign = np.sign(R)
        zero = np.flatnonzero(R == 0.0)
        change = np.flatnonzero(sign[:-1] * sign[1:] < 0)
        out = [(float(grid[i]), float(grid[i]), 0.0, 0.0) for i in zero]
        out += [(float(grid[i]), float(grid[i + 1]), float(R[i]), float(R[i + 1]))
                for i in change]
        return grid, sorted(out)

    def refine_brent(self, a: float, b: float, p) -> float:
        """Root of eq. (22) in [a, b] by Brent's method to :data:`REFINE_TOL`."""
        if a == b:
            return a
        return float(brentq(lambda t: self.at(t, p)[0], a, b, xtol=REFINE_TOL,
                            rtol=REFINE_TOL))

    def refine_newton(self, a: float, b: float, Ra: float, Rb: float, p) -> float:
        """Root of eq. (22) in [a, b] (Ra Rb < 0): Newton with the exact dR/dtheta,
        safeguarded by bisection (the bracket always shrinks), to a step below
        :data:`REFINE_TOL`."""
        if a == b:
            return a
        t = a - Ra * (b - a) / (Rb - Ra)
        for _ in range(100):
            R, dR = self.at(t, p)
            if R == 0.0:
                return t
            if (R > 0) == (Ra > 0):
                a, Ra = t, R
            else:
                b = t
            step = R / dR if dR != 0.0 else math.nan
            if abs(step) <= REFINE_TOL:     # converged (checked before the bracket test:
                return float(t - step)      # at round-off level R's sign is noise)
            tn = t - step
            if not a < tn < b:
                tn = 0.5 * (a + b)
            t = tn
            if b - a <= REFINE_TOL:
                break
        return float(t)

    def roots(self, lo: float, hi: float, n: int, p) -> tuple:
        """Every root of eq. (22) found by :meth:`scan` over [lo, hi], refined by Brent's
        method, increasing [rad]."""
        return tuple(self.refine_brent(a, b, p) for a, b, _, _ in self.scan(lo, hi, n, p)[1])

    def nearest_root(self, lo, hi, n, p, target, window=None) -> tuple | None:
        """(theta, number of brackets searched) of the root nearest ``target`` [rad], by
        Newton refinement of the nearest sign change on :meth:`scan` over [lo, hi] with
        ``n`` samples; None when there is none.

        ``window`` = (half-width [rad], samples): a window target -+ half-width is scanned
        first; its nearest sign change is taken if nearer ``target`` than the half-width less
        one spacing (then it is the nearest of the whole bracket)."""
        found = None
        if window is not None:
            half, samples = window
            a, b = max(lo, target - half), min(hi, target + half)
            if b > a:
                grid, brackets = self.scan(a, b, samples, p)
                if brackets:
                    br = nearest(brackets, target)
                    mid = 0.5 * (br[0] + br[1])
                    if abs(mid - target) < half - (grid[1] - grid[0]) or (a, b) == (lo, hi):
                        found = br, len(brackets)
        if found is None:
            _grid, brackets = self.scan(lo, hi, n, p)
            if not brackets:
                return None
            found = nearest(brackets, target), len(brackets)
        (a, b, Ra, Rb), count = found
        return self.refine_newton(a, b, Ra, Rb, p), count

    def state(self, theta: float, p) -> np.ndarray:
        """The fixed-point state (16,) on the root ``theta`` [rad] (generated static
        solution)."""
        return np.asarray(self.state_fun(theta=theta, p=p, o=self.o)["x"], float).ravel()
