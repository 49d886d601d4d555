"""Model B (``lb16``) at run time: fixed points, linear stability and free responses.

The equations are the generated CasADi functions of ``derivations/lb16`` (loaded through
:func:`aeroflutter.loader.load_model`); this module only evaluates them and their exact AD
Jacobians. Time is the nondimensional S = V t / b throughout; eigenvalues are in 1/S.

Fixed points (Section 5): the roots of eq. (22) in a bracket around theta0 (all reported; the
default branch is the root nearest theta0, spec item 17), then the remaining states from the
derived static solution; the full and simplified systems share them (f_f(x, 0) = f_s(x)).

Stability: every discrete switch (the branches of f10, f12, x_hat and the vortex time
constants) frozen at the fixed point; J_s = df_s/dx and the generalized problem
df_f/dx v = lambda (I - df_f/dx') v for the full system (no explicit inverse).
"""
from __future__ import annotations

import math
import re

import casadi as ca
import numpy as np
import scipy.linalg

from ...kernels import check_kernel
from ...loader import load_model
from ...solvers.timeint import peak_growth_rate
from .fixed_points import StaticEquilibrium, checked_bracket_deg, margins, region
from .layout import LIVE, N_STATES, PARAMETER, STATE, S_XHAT, SWITCH, X10, X12, X13
from .parameters import LBOptions, LBParameters, resolve
from .results import FixedPoint, LBTrajectory, Stability

#: fixed-point residual tolerance: the rate of each state, relative to max(1, |x*_i|) of
#: that state [1/S]
RESIDUAL_TOL = 1e-10
#: a rightmost real part within this many units of rounding (n eps times the condition number
#: of that eigenvalue: backward error of QR/QZ times conditioning) of zero does not decide
#: stability
ROUNDING_FACTOR = 10.0
SYSTEMS = ("full", "simplified")
STATE_NAMES = tuple(sorted(STATE, key=STATE.get))


def _vec(dm) -> np.ndarray:
    return np.asarray(dm, dtype=float).ravel()


def _sorted(eigs: np.ndarray) -> np.ndarray:
    """Decreasing real part; conjugates (equal real parts to 12 digits) with Im > 0 first."""
    order = np.lexsort((-eigs.imag, -np.round(eigs.real, 12)))
    return eigs[order]


def _fro(a) -> float:
    """Frobenius norm, scaled so that it does not overflow for huge entries."""
    a = np.asarray(a, float)
    big = float(np.max(np.abs(a))) if a.size else 0.0
    return 0.0 if big == 0.0 or not math.isfinite(big) else big * float(
        np.linalg.norm(a / big))


def _ggev(A, B):
    """(lambda, VL, VR) of A v = lambda B v by LAPACK's dggev, the routine (and workspace)
    ``scipy.linalg.eig(A, B, left=True, right=True)`` calls, so the same eigenvalues bit for
    bit; the eigenvectors in LAPACK's packed real form (:func:`_eigvec`), unnormalised:
    scipy's conversion and normalisation of all 2n of them cost three times the QZ itself
    on these 16 x 16 pencils, and the bound needs one pair (and is scale-free in it)."""
    ggev = scipy.linalg.get_lapack_funcs("ggev", (A, B))
    lwork = int(ggev(A, B, lwork=-1)[-2][0].real)
    alphar, alphai, beta, vl, vr, _work, info = ggev(A, B, 1, 1, lwork, 0, 0)
    if info != 0:
        raise np.linalg.LinAlgError(f"generalized eig algorithm (ggev) did not converge "
                                    f"(info {info})")
    alpha = alphar + 1j * alphai
    # as scipy: lambda = alpha / beta; beta = 0 is an infinite eigenvalue (NaN if alpha = 0)
    lam = np.empty_like(alpha)
    nonzero = beta != 0
    lam[nonzero] = alpha[nonzero] / beta[nonzero]
    lam[~nonzero & (alpha != 0)] = np.inf
    lam[~nonzero & (alpha == 0)] = complex(np.nan, np.nan)
    return lam, vl, vr


def _eigvec(V, lam, k) -> np.ndarray:
    """Eigenvector ``k`` from LAPACK's packed real form: of a complex pair j, j + 1 (Im > 0
    first), v_j = V[:, j] + i V[:, j + 1] and v_{j+1} = V[:, j] - i V[:, j + 1]."""
    im = lam[k].imag
    if im > 0:
        return V[:, k] + 1j * V[:, k + 1]
    if im < 0:
        return V[:, k - 1] - 1j * V[:, k]
    return V[:, k].astype(complex)


def _eig_with_bound(A, B):
    """Eigenvalues of A v = lambda B v (B None: the identity) and the rounding bound on the
    real part of the rightmost one [1/S].

    The bound is :data:`ROUNDING_FACTOR` n eps times that eigenvalue's condition number
    (||A|| + |lambda| ||B||) ||x|| ||y|| / |y^H B x| on the diagonally balanced problem: QZ
    is backward stable, so the eigenvalue error is the backward error times the condition
    number (Higham, Accuracy and Stability of Numerical Algorithms, 2nd ed., ch. 24)."""
    Bm = np.eye(A.shape[0]) if B is None else B
    # the diagonal similarity that balances |A| + |B| (the states mix seconds and
    # semichords): eigenvalues unchanged, and the bound is that of the balanced problem
    _, (d, _perm) = scipy.linalg.matrix_balance(np.abs(A) + np.abs(Bm), permute=False,
                                                separate=True)
    A, Bm = A * d[None, :] / d[:, None], Bm * d[None, :] / d[:, None]
    lam, left, right = _ggev(A, Bm)
    finite = np.isfinite(lam)
    if not finite.any():
        return lam, math.inf
    k = int(np.flatnonzero(finite)[np.argmax(lam[finite].real)])
    x, y = _eigvec(right, lam, k), _eigvec(left, lam, k)
    denom = abs(np.vdot(y, Bm @ x))
    scale = _fro(A) + abs(lam[k]) * _fro(Bm)
    cond = (scale * np.linalg.norm(x) * np.linalg.norm(y) / denom if denom > 0
            else math.inf)
    return lam, ROUNDING_FACTOR * A.shape[0] * np.finfo(float).eps * cond


def _critical(eigs: np.ndarray) -> complex:
    """The leading eigenvalue with Im >= 0 among the complex ones (else the leading one)."""
    complex_ = [e for e in eigs if e.imag > 1e-9 * max(1.0, abs(e))]
    return complex(complex_[0] if complex_ else eigs[0])


class LB16:
    """Model B for one set of parameters and readings.

    Parameters
    ----------
    params : :class:`LBParameters`.
    options : :class:`LBOptions` (the spec's readings by default).
    kernel : "compiled", "vm" or "auto" (None: ``$AEROFLUTTER_KERNEL``, default auto): the
        path of the CasADi evaluations of every analysis of this model
        (:mod:`aeroflutter.kernels`).
    table : Table 1 constants replacing the interpolated row at ``params.M``
        (:func:`~aeroflutter.models.lb16.parameters.resolve`); None: Table 1 as printed.

    Examples
    --------
    >>> model = LB16.from_spec(theta0_deg=10, mach=0.3, omega_bar=0.6, mu=20)
    >>> fp = model.find_fixed_point()
    >>> model.stability(fp).critical_full  # doctest: +SKIP
    """

    def __init__(self, params: LBParameters, options: LBOptions | None = None, *,
                 kernel=None, table=None):
        if not isinstance(params, LBParameters):
            raise TypeError(f"`params` must be LBParameters, got {type(params).__name__}")
        if options is not None and not isinstance(options, LBOptions):
            raise TypeError(f"`options` must be LBOptions (or None for the spec's defaults), "
                            f"got {type(options).__name__}; LBOptions.from_strings() takes a "
                            "dict")
        self.params = params
        self.options = LBOptions() if options is None else options
        self.kernel = check_kernel(kernel)
        self.table = table
        self.p, self.o = resolve(params, self.options, table=table)
        gen = load_model("lb16")
        self.generated = gen
        self._rhs_full = gen.function("lb16_rhs_full")
        self._rhs_simplified = gen.function("lb16_rhs_simplified")
        self._rhs_explicit = gen.function("lb16_rhs_full_explicit")
        self.equilibrium = StaticEquilibrium(gen, self.o, self.kernel)
        self._switches = gen.function("lb16_switches")
        self._coef = {"full": gen.function("lb16_coefficients_full"),
                      "simplified": gen.function("lb16_coefficients_simplified")}

    @classmethod
    def from_spec(cls, theta0_deg, mach, omega_bar, mu, *, u_star=None, u_xi=None,
                  options=None, kernel=None, **overrides) -> "LB16":
        """The spec's default structure and U* tie (spec items 1, 15, 16); see
        :meth:`LBParameters.from_spec`."""
        return cls(LBParameters.from_spec(theta0_deg, mach, omega_bar, mu, u_star=u_star,
                                          u_xi=u_xi, **overrides), options, kernel=kernel)

    # ---------------------------------------------------------------- resolved constants
    def _p(self, name: str) -> float:
        return float(self.p[PARAMETER[name]])

    @property
    def alpha_1(self) -> float:
        """Static stall angle used by the model [rad]."""
        return self._p("alpha_1")

    @property
    def C_N1(self) -> float:
        """Critical normal force used by the model [1]."""
        return self._p("C_N1")

    # ---------------------------------------------------------------- evaluations
    @staticmethod
    def _checked(x, name="x"):
        """A finite state in the model's domain (separation points x10, x12 >= 0: the
        model takes their square roots)."""
        x = np.asarray(x, float)
        if x.shape != (N_STATES,) or not np.all(np.isfinite(x)):
            raise ValueError(f"`{name}` must be a finite {N_STATES}-vector, got shape "
                             f"{x.shape}")
        if name == "x" and (x[X10] < 0 or x[X12] < 0):
            raise ValueError(f"`x` has a negative separation point (x10 = {x[X10]:g}, x12 = "
                             f"{x[X12]:g}): the model needs x10, x12 >= 0")
        return x

    def rhs(self, x, xdot=None, *, system="full", switches=None) -> np.ndarray:
        """f_f(x, x') (``system="full"``, xdot defaults to 0) or f_s(x) [1/S]."""
        x = self._checked(x)
        xdot = None if xdot is None else self._checked(xdot, "xdot")
        s = LIVE if switches is None else np.asarray(switches, float)
        if system == "full":
            xd = np.zeros(N_STATES) if xdot is None else xdot
            return _vec(self._rhs_full(x=x, xdot=xd, p=self.p, o=self.o, s=s)["f"])
        if system == "simplified":
            return _vec(self._rhs_simplified(x=x, p=self.p, o=self.o, s=s)["f"])
        raise ValueError(f"`system` must be one of {SYSTEMS}, got {system!r}")

    def coefficients(self, x, xdot=None, *, system="full", switches=None) -> dict:
        """C_L, C_N, C_M at a state (full: with q_f, needs x'; simplified: with q_s)."""
        x = self._checked(x)
        xdot = None if xdot is None else self._checked(xdot, "xdot")
        s = LIVE if switches is None else np.asarray(switches, float)
        if system == "full":
            out = self._coef["full"](x=x, xdot=np.zeros(N_STATES) if xdot is None else xdot,
                                     p=self.p, o=self.o, s=s)
        elif system == "simplified":
            out = self._coef["simplified"](x=x, p=self.p, o=self.o, s=s)
        else:
            raise ValueError(f"`system` must be one of {SYSTEMS}, got {system!r}")
        return {k: float(v) for k, v in out.items()}

    def static_residual(self, theta) -> np.ndarray:
        """LHS - RHS of eq. (22) at equilibrium pitch angles ``theta`` [rad] (vectorised)."""
        theta = np.atleast_1d(np.asarray(theta, float))
        if not np.all(np.isfinite(theta)):
            raise ValueError("`theta` must be finite")
        return self.equilibrium.values(theta, self.p)

    def equilibrium_roots(self, bracket_deg=None, samples=4001) -> tuple:
        """Every root of eq. (22) in ``bracket_deg`` [deg] (sign changes on a grid of
        ``samples`` points, refined by Brent's method to 1e-15 rad), increasing [rad]."""
        lo, hi = self._bracket(bracket_deg)
        if not isinstance(samples, (int, np.integer)) or samples < 3:
            raise ValueError(f"`samples` must be an integer >= 3, got {samples!r}")
        return self.equilibrium.roots(math.radians(lo), math.radians(hi), int(samples), self.p)

    def _bracket(self, bracket_deg):
        return checked_bracket_deg(self.params.theta0_deg, bracket_deg)

    def fixed_point_at(self, theta: float, *, boundary_tol=1e-6, roots=(), bracket=(0, 0),
                       ) -> FixedPoint:
        """The fixed point whose equilibrium pitch is ``theta`` [rad] (a root of eq. 22)."""
        x = self.equilibrium.state(theta, self.p)
        if not np.all(np.isfinite(x)):  # the static solution overflowed (e.g. mu -> 0)
            bad = [STATE_NAMES[i] for i in np.flatnonzero(~np.isfinite(x))]
            return FixedPoint(theta=float(theta), state=np.zeros(N_STATES), region=0,
                              x9_minus_CN1=0.0, x13_minus_alpha1=0.0,
                              roots_theta_deg=tuple(math.degrees(r) for r in roots),
                              bracket_deg=tuple(bracket), residual=math.inf,
                              switches=np.zeros(len(SWITCH)), status="not-converged",
                              message=f"theta = {math.degrees(theta):.10g} deg: the static "
                              f"solution is not finite ({', '.join(bad)} overflow): the "
                              "parameters are beyond double precision (placeholder state)")
        s = _vec(self._switches(x=x, p=self.p, o=self.o)["s"])
        f = self.rhs(x, switches=s)
        residual = float(np.max(np.abs(f)))
        d9, d13 = margins(x, self.C_N1, self.alpha_1)
        reg = region(d9, d13)
        near = min(abs(d9), abs(d13)) < boundary_tol
        status = "near-boundary" if near else "converged"
        # each rate against its own state's scale: a huge state (xi ~ 1/mu for mu -> 0) must
        # not excuse a large rate of an O(1) state (theta'' = 8e4 at mu = 1e-20)
        worst = int(np.argmax(np.abs(f) / np.maximum(1.0, np.abs(x))))
        if not abs(f[worst]) <= RESIDUAL_TOL * max(1.0, abs(x[worst])):
            status = "not-converged"
        msg = (f"theta = {math.degrees(theta):.10g} deg, region {reg}, residual "
               f"{residual:.2e}")
        if status == "not-converged":
            msg += (f"; the rate of {STATE_NAMES[worst]} is {f[worst]:.3e} 1/S, above "
                    f"{RESIDUAL_TOL:g} max(1, |{STATE_NAMES[worst]}|): theta is not a root of "
                    f"eq. (22) in double precision (state scale max|x| = "
                    f"{np.max(np.abs(x)):.3e})")
        elif near:
            msg += (f"; within {boundary_tol:g} of a discontinuity boundary (x9 - C_N1 = "
                    f"{d9:.3e}, x13 - alpha_1 = {d13:.3e} rad): the Jacobian depends on "
                    "the side")
        if not np.all(np.isfinite(x)) or not math.isfinite(residual):
            status, msg = "not-converged", "non-finite fixed-point state"
        return FixedPoint(theta=float(theta), state=x, region=reg, x9_minus_CN1=d9,
                          x13_minus_alpha1=d13,
                          roots_theta_deg=tuple(math.degrees(r) for r in roots),
                          bracket_deg=tuple(bracket), residual=residual, switches=s,
                          status=status, message=msg)

    def find_fixed_point(self, bracket_deg=None, *, branch=None, boundary_tol=1e-6,
                         samples=4001) -> FixedPoint:
        """Solve eq. (22) for theta and build the 16-state fixed point.

        Parameters
        ----------
        bracket_deg : (lo, hi) theta interval [deg]; default theta0 -+ 30 deg within
            (-89.5, 89.5).
        branch : index 0..N-1 into the N roots (increasing theta; no negative indexing);
            default the root nearest theta0.
        boundary_tol : distance (in x9 and in rad of x13) below which the fixed point is
            reported as ``"near-boundary"``.
        """
        if not (isinstance(boundary_tol, (int, float)) and math.isfinite(boundary_tol)
                and boundary_tol >= 0):
            raise ValueError(f"`boundary_tol` must be finite and >= 0, got {boundary_tol!r}")
        bracket = self._bracket(bracket_deg)
        roots = self.equilibrium_roots(bracket, samples)
        if not roots:
            return FixedPoint(theta=0.0, state=np.zeros(N_STATES), region=0,
                              x9_minus_CN1=0.0, x13_minus_alpha1=0.0, roots_theta_deg=(),
                              bracket_deg=bracket, residual=math.inf,
                              switches=np.zeros(len(SWITCH)), status="no-root",
                              message=f"eq. (22) has no root in {bracket} deg")
        if branch is None:
            theta = min(roots, key=lambda r: abs(r - self.params.theta0))
        else:
            if (isinstance(branch, bool) or not isinstance(branch, (int, np.integer))
                    or not 0 <= branch < len(roots)):
                raise ValueError(f"`branch` must be an integer 0..{len(roots) - 1} (the "
                                 f"{len(roots)} roots of eq. (22) in {bracket} deg, increasing "
                                 f"theta), got {branch!r}")
            theta = roots[int(branch)]
        return self.fixed_point_at(theta, boundary_tol=boundary_tol, roots=roots,
                                   bracket=bracket)

    # ---------------------------------------------------------------- linearisation
    def jacobians(self, fp: FixedPoint, switches=None) -> dict:
        """Exact AD Jacobians at a fixed point with its switches frozen.

        Returns ``J_s`` = df_s/dx, ``A_f`` = df_f/dx, ``D_f`` = df_f/dx' (at x' = 0) and
        ``J_f`` = (I - D_f)^-1 A_f from the generated explicit form (for checks and time
        integration; the eigenvalues use the generalized problem). ``switches`` overrides the
        frozen switch values (default: those of ``fp``).
        """
        x = fp.state
        s = fp.switches if switches is None else np.asarray(switches, float)
        full = self._rhs_full(x=x, xdot=np.zeros(N_STATES), p=self.p, o=self.o, s=s)
        simp = self._rhs_simplified(x=x, p=self.p, o=self.o, s=s)
        expl = self._rhs_explicit(x=x, p=self.p, o=self.o, s=s)
        return {"J_s": np.asarray(simp["jac_f_x"]), "A_f": np.asarray(full["jac_f_x"]),
                "D_f": np.asarray(full["jac_f_xdot"]),
                "J_f": np.asarray(expl["jac_xdot_x"])}

    def stability(self, fp: FixedPoint, *, other_branch: bool = True) -> Stability:
        """Eigenvalues of the full and simplified systems at ``fp`` (switches frozen).

        A verdict is "stable" or "unstable" only when max Re(lambda) is farther from 0 than
        the rounding bound of that eigenvalue (:func:`_eig_with_bound`: n eps times its condition
        number); else it is "marginal within rounding" and the status says so.

        ``other_branch``: at the x_hat tie (every fixed point, spec item 11) also the critical
        eigenvalues of the other one-sided Jacobian (``critical_*_other_branch``); False
        leaves them None and halves the cost (a sweep that reports only the frozen side)."""
        if fp.status not in ("converged", "near-boundary"):
            raise ValueError(f"`fp` is not a fixed point (status {fp.status}): {fp.message}")
        lam_f, lam_s, status, msg, tol_f, tol_s = self._eigenvalues(fp, fp.switches)
        if status == "eig-failed":
            empty = np.zeros(0, complex)
            return Stability(eigenvalues_full=empty, eigenvalues_simplified=empty,
                             critical_full=0j, critical_simplified=0j, status=status,
                             message=msg, rounding_full=math.inf,
                             rounding_simplified=math.inf)
        crit_f, crit_s = _critical(lam_f), _critical(lam_s)
        msg += (f"; critical full {crit_f.real:+.6e}{crit_f.imag:+.6e}i, simplified "
                f"{crit_s.real:+.6e}{crit_s.imag:+.6e}i (1/S)")
        marginal = [name for name, lam, tol in (("full", lam_f, tol_f),
                                                ("simplified", lam_s, tol_s))
                    if lam.size and abs(float(lam.real.max())) <= tol]
        if marginal and status == "ok":
            status = "marginal"
            msg += ("; max Re(lambda) of the " + " and ".join(marginal) + " system"
                    + ("s" if len(marginal) > 1 else "") + " is within rounding of 0 "
                    f"(bounds {tol_f:.1e}, {tol_s:.1e} 1/S): stability is not decided")
        other_f = other_s = None
        x = fp.state
        if other_branch and x[X10] == x[X12]:
            # every fixed point sits on the x_hat switching surface x10 = x12 (spec item 11):
            # the frozen Jacobian is one of two one-sided ones; report the other side too
            flipped = fp.switches.copy()
            flipped[S_XHAT] = 1.0 - flipped[S_XHAT]
            lo_f, lo_s, *_rest = self._eigenvalues(fp, flipped)
            other_f, other_s = _critical(lo_f), _critical(lo_s)
            msg += (f"; at the x_hat tie, the other branch (x_hat = "
                    f"{'x12' if flipped[S_XHAT] == 0 else 'x10'}) gives critical full "
                    f"{other_f.real:+.6e}, simplified {other_s.real:+.6e} (real parts)")
        return Stability(eigenvalues_full=lam_f, eigenvalues_simplified=lam_s,
                         critical_full=crit_f, critical_simplified=crit_s, status=status,
                         message=msg, critical_full_other_branch=other_f,
                         critical_simplified_other_branch=other_s, rounding_full=tol_f,
                         rounding_simplified=tol_s)

    def _eigenvalues(self, fp, switches):
        """(lam_f, lam_s, status, message, rounding bound full, rounding bound simplified)."""
        J = self.jacobians(fp, switches)
        B = np.eye(N_STATES) - J["D_f"]
        try:
            if not all(np.all(np.isfinite(m)) for m in (J["J_s"], J["A_f"], B)):
                raise np.linalg.LinAlgError("non-finite Jacobian entries")
            lam_s, tol_s = _eig_with_bound(J["J_s"], None)
            lam_f, tol_f = _eig_with_bound(J["A_f"], B)
        except np.linalg.LinAlgError as exc:   # QR/QZ failed (entries spanning ~1e300)
            return (np.zeros(0, complex), np.zeros(0, complex), "eig-failed",
                    f"the eigenvalues could not be computed ({exc}): the Jacobians at this "
                    "fixed point are beyond double precision; the fields are placeholders",
                    math.inf, math.inf)
        status, msg = "ok", "16 finite eigenvalues for each system"
        if not np.all(np.isfinite(lam_f)):
            status = "infinite-eigenvalue"
            msg = "I - df_f/dx' is singular: the full system has infinite eigenvalues"
            lam_f = lam_f[np.isfinite(lam_f)]
        return _sorted(lam_f), _sorted(lam_s), status, msg, tol_f, tol_s

    # ---------------------------------------------------------------- time integration
    def simulate(self, fp: FixedPoint, *, system="full", S_end=None, amplitude=1e-6,
                 direction="critical", switches="frozen", n_out=4001, rtol=1e-10,
                 atol=None) -> LBTrajectory:
        """Free response from ``fp`` perturbed by ``amplitude`` along ``direction``.

        The full system is integrated as the explicit ODE x' = (I - B)^-1 f_f(x, 0): the
        derivation proves f_f affine in x' (it enters only through theta'' and xi'' in q_f),
        so solving for x' (generated, in CasADi) is exact and no DAE/implicit-ODE solver is
        needed. Both systems then go to CasADi's CVODES (BDF/Adams with the exact AD
        Jacobian, compiled graph: about 100 times faster than scipy's RK45 calling back into
        Python at every stage); a CVODES failure is returned as ``status = -1``.

        Parameters
        ----------
        direction : "critical" (real part of the critical eigenvector of ``system``, scaled
            so that its pitch component is 1), "pitch" (theta only) or a 16-vector.
        amplitude : size of the perturbation of theta [rad] (or of the given vector).
        switches : "frozen" at the fixed point (a smooth ODE: the growth rate is max
            Re(lambda)) or "live" (the branches switch along the motion; the x_hat tie
            makes the live system non-smooth at every fixed point).
        S_end : end time [S]; default 20 periods of the critical mode (at least 200).
        rtol, atol : CVODES tolerances; ``atol`` defaults to 1e-8 |amplitude| so that the
            deviation from x* (not only the O(1) state) is resolved.
        """
        if system not in SYSTEMS:
            raise ValueError(f"`system` must be one of {SYSTEMS}, got {system!r}")
        if switches not in ("frozen", "live"):
            raise ValueError(f"`switches` must be 'frozen' or 'live', got {switches!r}")
        if not (math.isfinite(amplitude) and amplitude != 0):
            raise ValueError(f"`amplitude` must be finite and non-zero, got {amplitude}")
        if not isinstance(n_out, (int, np.integer)) or n_out < 2:
            raise ValueError(f"`n_out` must be an integer >= 2, got {n_out!r}")
        for name, tol in (("rtol", rtol), ("atol", atol)):
            if tol is not None and not (math.isfinite(tol) and tol > 0):
                raise ValueError(f"`{name}` must be finite and > 0, got {tol!r}")
        stab = self.stability(fp)
        lam = stab.eigenvalues_full if system == "full" else stab.eigenvalues_simplified
        crit = stab.critical_full if system == "full" else stab.critical_simplified
        J = self.jacobians(fp)
        if isinstance(direction, str):
            if direction == "critical":
                Jm = J["J_f"] if system == "full" else J["J_s"]
                w, V = np.linalg.eig(Jm)
                v = V[:, int(np.argmin(np.abs(w - crit)))]
                v = v / v[X13] if abs(v[X13]) > 1e-12 * np.abs(v).max() else v / np.abs(v).max()
                d = v.real
            elif direction == "pitch":
                d = np.zeros(N_STATES)
                d[X13] = 1.0
            else:
                raise ValueError("`direction` must be 'critical', 'pitch' or a 16-vector, "
                                 f"got {direction!r}")
        else:
            d = np.asarray(direction, float)
            if d.shape != (N_STATES,) or not np.all(np.isfinite(d)):
                raise ValueError("`direction` must be a finite 16-vector")
        if S_end is None:
            period = 2 * math.pi / crit.imag if crit.imag > 0 else 20.0
            S_end = max(200.0, 20 * period)
        if not (math.isfinite(S_end) and S_end > 0):
            raise ValueError(f"`S_end` must be finite and > 0, got {S_end}")
        s = fp.switches if switches == "frozen" else LIVE
        atol = 1e-8 * abs(amplitude) if atol is None else atol
        xs = ca.SX.sym("x", N_STATES)
        if system == "full":
            ode = self._rhs_explicit(x=xs, p=self.p, o=self.o, s=s)["xdot"]
        else:
            ode = self._rhs_simplified(x=xs, p=self.p, o=self.o, s=s)["f"]
        x0 = fp.state + amplitude * d
        S = np.linspace(0.0, S_end, int(n_out))
        status, msg = 0, "reached S_end"
        try:
            # SUNDIALS' own warnings (one line per output time, hundreds for a long run)
            # are off: a failure is this result's status and message
            integ = ca.integrator("lb16_free", "cvodes", {"x": xs, "ode": ode}, 0.0, S[1:],
                                  {"abstol": atol, "reltol": rtol, "max_num_steps": 100000,
                                   "disable_internal_warnings": True})
            x = np.vstack([x0, np.asarray(integ(x0=x0)["xf"]).T])
            if not np.all(np.isfinite(x)):
                status, msg = -1, "non-finite state"
        except RuntimeError as exc:  # CVODES failure: report, never a silent NaN
            flag = re.search(r'returned "(\w+)"', str(exc))
            why = (f"{flag.group(1)}" + (" (more than 100000 steps between two output "
                                          "times: the run is too long or too stiff)"
                                          if flag.group(1) == "CV_TOO_MUCH_WORK" else "")
                   if flag else str(exc).splitlines()[-1][:200])
            status, msg = -1, f"CVODES failed: {why}"
            x = np.tile(x0, (len(S), 1))
        # growth from the successive maxima of the pitch deviation theta - theta*
        rate = peak_growth_rate(S, x[:, X13] - fp.state[X13]) if status == 0 else None
        if rate is None:
            msg += "; growth rate not measurable"
        return LBTrajectory(S=S, x=x, system=system, switches=switches, growth_rate=rate,
                            max_real_eigenvalue=float(lam.real.max()), status=status,
                            message=msg)
