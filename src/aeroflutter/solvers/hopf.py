"""Hopf points of parameter-dependent equilibria: detection, location, continuation, criticality.

Generic core, with no model-specific code. A problem is a set of CasADi expressions
(:class:`HopfProblem`) in a state symbol ``x`` (n) and a vector ``lam`` of named scalar
parameters:

* ``F(x, lam)`` (n): the fixed-point residual, F = 0 at an equilibrium;
* ``A(x, lam) = dF/dx`` (n x n): the linearisation (by ``ca.jacobian`` unless given);
* ``B(x, lam)`` (n x n): the mass-like matrix of the generalized eigenproblem
  A v = lambda B v (the identity unless given). For an implicit system x' = f(x, x') at a
  fixed point, F = f(x, 0), A = df/dx and B = I - df/dx' (:meth:`HopfProblem.from_implicit`);
* ``G(x, lam)`` (n): the explicit vector field x' = G(x) whose Taylor expansion gives the
  first Lyapunov coefficient (F itself when B is the identity).

Every derivative is exact: the augmented Hopf system is differentiated by CasADi's AD
(second derivatives of F enter its Jacobian through the products A v), and the multilinear
forms of the normal form are nested Jacobian-vector products (``ca.jtimes``) of G.

Augmented Hopf system
---------------------
Unknowns y = (x, v_re, v_im, omega, free parameters); with a fixed complex vector c
(c = v0 / |v0|^2 from the initial eigenvector v0, so that the normalisation is well
conditioned)::

    F(x, lam)                          = 0      (n)
    A v_re + omega B v_im              = 0      (n)    real and imaginary parts of
    A v_im - omega B v_re              = 0      (n)    A v = i omega B v
    Re(c^H v) = c_re.v_re + c_im.v_im  = 1
    Im(c^H v) = c_re.v_im - c_im.v_re  = 0

3n + 2 equations; with one free parameter the system is square and its Jacobian is
nonsingular at a generic Hopf point (simple pair +-i omega, no zero eigenvalue, nonzero
transversality; Griewank & Reddien 1983, Roose & Hlavacek 1985), so Newton's method
converges quadratically. With two free parameters its solutions form a curve, continued by
pseudo-arclength (:func:`continue_hopf`).

First Lyapunov coefficient
--------------------------
Kuznetsov, *Elements of Applied Bifurcation Theory* (3rd ed., 2004), ch. 3, sec. 5::

    l1 = 1/(2 omega) Re[ <p, C(q, q, qbar)> - 2 <p, B(q, A^-1 B(q, qbar))>
                         + <p, B(qbar, (2 i omega I - A)^-1 B(q, q))> ]

with A the Jacobian of G, A q = i omega q, A^T p = -i omega p, <p, q> = conj(p).q = 1, and
B, C the second and third derivatives of G at the fixed point. The value scales with
|q|^2, which the formula leaves free; it is computed here with <q, q> = ``q_norm``
(default 1). In the coordinate z of x = x0 + z q + conj(z q) the
normal form is z' = i omega z + c1 z |z|^2 + ... with l1 = Re(c1) / omega. Example: the
planar form w' = (mu + i omega) w + (a + i b) w |w|^2 in w = x1 + i x2 corresponds to
q = (1, -i)/2, <q, q> = 1/2, so l1 = a / omega with ``q_norm=0.5`` and 2 a / omega with
the default. The sign (l1 < 0 supercritical, l1 > 0 subcritical) does not depend on the
normalisation.
"""
from __future__ import annotations

import copy
import functools
import math
from dataclasses import dataclass
from typing import Callable, Mapping, NamedTuple, Sequence

import casadi as ca
import numpy as np
import scipy.linalg as sla

from ..casadi_buffers import BufferedFunction

EPS = np.finfo(float).eps
#: status values of a :class:`HopfPoint`
POINT_STATUSES = ("converged", "not-converged", "singular", "no-crossing", "unstable-at-start")
#: status values of a :class:`HopfCurve`
CURVE_STATUSES = ("bound", "stopped", "closed", "max-steps", "step-too-small", "singular")
_RCOND_MIN = 10 * EPS      # LU pivot ratio below which a Jacobian is treated as singular
_IMAG_TOL = 1e-9           # relative |Im lambda| above which an eigenvalue is complex


# ---------------------------------------------------------------------------------------------
# small helpers
# ---------------------------------------------------------------------------------------------
def _ticks(names) -> str:
    return ", ".join(f"`{n}`" for n in names)


def _np(dm) -> np.ndarray:
    return np.asarray(dm.full() if hasattr(dm, "full") else dm, dtype=float)


def _vec(dm) -> np.ndarray:
    return _np(dm).ravel()


def _canonical(v: np.ndarray) -> np.ndarray:
    """Unit 2-norm, the component of largest modulus real and positive."""
    v = np.asarray(v, dtype=complex)
    nrm = np.linalg.norm(v)
    if nrm == 0 or not np.isfinite(nrm):
        return v
    v = v / nrm
    k = int(np.argmax(np.abs(v)))
    return v * (abs(v[k]) / v[k])


def _lu_solve(J: np.ndarray, r: np.ndarray):
    """Solve J d = r by LU (LAPACK dgetrf/dgetrs); returns (d, pivot ratio), d None if singular.

    The pivot ratio min|U_ii| / max|U_ii| of the partially pivoted LU is a cheap singularity
    test (a structurally singular Jacobian gives a pivot at round-off level); below
    ``_RCOND_MIN`` the matrix is treated as singular. Non-finite entries give d None.
    """
    lu, piv, info = _getrf(J)
    if info > 0:
        return None, 0.0
    u = np.abs(np.diagonal(lu))
    ratio = float(u.min() / u.max()) if u.max() > 0 else 0.0
    if not (ratio > _RCOND_MIN):
        return None, ratio
    d, _info = _getrs(lu, piv, r)
    if not np.all(np.isfinite(d)):
        return None, ratio
    return d, ratio


_getrf, _getrs = sla.lapack.dgetrf, sla.lapack.dgetrs


#: LU pivot ratio of B above which the pencil (A, B) is solved as the standard problem B^-1 A
_B_RATIO_MIN = 1e-8


def _pencil_eig(A: np.ndarray, B: np.ndarray | None, vectors: bool = False):
    """Eigenvalues (and right eigenvectors) of the pencil (A, B); B None means identity.

    A well-conditioned B (LU pivot ratio above :data:`_B_RATIO_MIN`) is factorised and the
    standard problem B^-1 A solved (same eigenpairs, A v = lambda B v, and several times
    cheaper than the QZ algorithm); otherwise QZ (``scipy.linalg.eig(A, B)``), whose infinite
    eigenvalues the callers drop.
    """
    if B is not None:
        lu, piv, info = _getrf(B)
        u = np.abs(np.diagonal(lu))
        if info == 0 and u.max() > 0 and u.min() / u.max() > _B_RATIO_MIN:
            A = _getrs(lu, piv, A)[0]
        else:
            return sla.eig(A, B) if vectors else sla.eig(A, B, right=False)
    return np.linalg.eig(A) if vectors else np.linalg.eigvals(A)


def _null_vector(M: np.ndarray) -> tuple[np.ndarray, float]:
    """Right singular vector of the smallest singular value, and that value / largest."""
    _u, s, vh = np.linalg.svd(M)
    return vh[-1].conj(), float(s[-1] / max(s[0], np.finfo(float).tiny))


def _check_range(name: str, lo, hi) -> tuple[float, float]:
    try:
        lo, hi = float(lo), float(hi)
    except (TypeError, ValueError):
        raise ValueError(f"range of `{name}` must be two numbers (lo, hi), got {lo!r}, {hi!r}")
    if math.isnan(lo) or math.isnan(hi):
        raise ValueError(f"range of `{name}` contains NaN: ({lo}, {hi})")
    if not lo < hi:
        raise ValueError(f"range of `{name}` is empty or reversed: ({lo}, {hi}); need lo < hi")
    return lo, hi


class _Evaluator(BufferedFunction):
    """(y, p, c) -> (r, J) of the augmented system as NumPy arrays (buffer interface)."""

    def __call__(self, y, p, c):
        r, J = BufferedFunction.__call__(self, y, p, c)
        return r.ravel(), J


# ---------------------------------------------------------------------------------------------
# problem
# ---------------------------------------------------------------------------------------------
class HopfProblem:
    """A parameter-dependent equilibrium problem given by CasADi expressions.

    Parameters
    ----------
    x : SX or MX column symbol (n,)
        State.
    lam : SX or MX column symbol (m,), or a sequence of m scalar symbols
        Parameters, each with a name in ``names``.
    F : expression (n,)
        Fixed-point residual F(x, lam).
    A : expression (n, n), optional
        Linearisation dF/dx (``ca.jacobian(F, x)`` when omitted). When omitted, the products
        A v of the augmented system are formed as ``ca.jtimes(F, x, v)``.
    B : expression (n, n), optional
        Mass-like matrix of A v = lambda B v (identity when omitted).
    G : expression (n,), optional
        Explicit vector field x' = G(x, lam) used by :func:`first_lyapunov`; defaults to F
        when B is omitted, and is required for l1 otherwise.
    names : sequence of str, optional
        Parameter names in the order of ``lam``; taken from the symbols' names when ``lam``
        is a sequence of named scalar symbols or an SX vector of them.
    name : str
        Prefix of the CasADi functions built here.
    function_options : mapping, optional
        Options for the CasADi function of the augmented system (the one evaluated at every
        Newton step), e.g. ``{"jit": True, ...}`` for a compiled runtime cache; ``cse`` is on
        by default.
    data : SX or MX column symbol (k,), optional
        Fixed numeric inputs that are never free parameters (e.g. a model's whole parameter
        vector). Every compiled function takes them as inputs, so one problem serves any
        data values: :meth:`bind` gives a problem with other values that shares the compiled
        functions (no rebuild).
    data_values : (k,) array, required with ``data``
        The values of ``data`` in this problem.
    """

    def __init__(self, x, lam, F, A=None, B=None, G=None, *, names=None, name="hopf",
                 function_options: Mapping | None = None, data=None, data_values=None):
        if isinstance(lam, (list, tuple)):
            if names is None:
                names = [self._symbol_name(s) for s in lam]
            lam = ca.vertcat(*lam)
        if not isinstance(x, (ca.SX, ca.MX)):
            raise ValueError("`x` must be a CasADi SX or MX symbol")
        kind = type(x)
        if not isinstance(lam, kind):
            raise ValueError("`x` and `lam` must be of the same CasADi type (SX or MX)")
        if data is None:
            if data_values is not None:
                raise ValueError("`data_values` given without `data`")
            data = kind(0, 1)
        elif not isinstance(data, kind):
            raise ValueError("`data` must be of the same CasADi type as `x` (SX or MX)")
        for label, s in (("x", x), ("lam", lam), ("data", data)):
            if data.numel() == 0 and label == "data":
                continue
            if s.size2() != 1 or not s.is_valid_input():
                raise ValueError(f"`{label}` must be a column of purely symbolic CasADi variables")
        n, m = x.size1(), lam.size1()
        self._data_values = self._check_data(data_values, data.numel())
        if names is None:
            if kind is ca.SX:
                names = [self._symbol_name(lam[i]) for i in range(m)]
            else:
                raise ValueError("`names` is required when `lam` is an MX vector")
        names = tuple(str(nm) for nm in names)
        if len(names) != m:
            raise ValueError(f"`names` has {len(names)} entries but `lam` has {m}")
        bad = [nm for nm in names if not nm.isidentifier()]
        if bad:
            raise ValueError(f"parameter names must be identifiers: {_ticks(bad)}")
        dup = sorted({nm for nm in names if names.count(nm) > 1})
        if dup:
            raise ValueError(f"duplicate parameter names: {_ticks(dup)}")

        F = kind(F)
        if F.shape != (n, 1):
            raise ValueError(f"`F` must be ({n}, 1), got {F.shape}")
        A_expr = ca.jacobian(F, x) if A is None else kind(A)
        B_expr = kind.eye(n) if B is None else kind(B)
        for label, M in (("A", A_expr), ("B", B_expr)):
            if M.shape != (n, n):
                raise ValueError(f"`{label}` must be ({n}, {n}), got {M.shape}")
        if G is None and B is None:
            G = F
        if G is not None:
            G = kind(G)
            if G.shape != (n, 1):
                raise ValueError(f"`G` must be ({n}, 1), got {G.shape}")

        self.x, self.lam, self.F = x, lam, F
        self.A, self.B, self.G = A_expr, B_expr, G
        self.n, self.m = n, m
        self.names = names
        self.name = name
        self.has_mass = B is not None
        self._kind = kind
        self._index = {nm: i for i, nm in enumerate(names)}
        # every compiled function takes the named parameters followed by the data as one
        # vector ``p`` (lam_ext); the caches are shared by the problems bind() makes
        self._lam_ext = ca.vertcat(lam, data)
        self._data = data
        self._aug_cache: dict = {}
        self._shared: dict = {"forms": None}
        self._options = dict(function_options or {})
        lam = self._lam_ext

        exprs = {"F": F, "A": A_expr, "B": B_expr}
        if G is not None:
            exprs["G"] = G
        self._check_free_symbols(exprs)

        ur, ui = kind.sym("ur", n), kind.sym("ui", n)
        if A is None:
            Aur, Aui = ca.jtimes(F, x, ur), ca.jtimes(F, x, ui)
        else:
            Aur, Aui = ca.mtimes(A_expr, ur), ca.mtimes(A_expr, ui)
        if B is None:
            Bur, Bui = ur, ui
        else:
            Bur, Bui = ca.mtimes(B_expr, ur), ca.mtimes(B_expr, ui)
        self._lin = BufferedFunction(ca.Function(
            f"{name}_lin", [x, lam], [ca.densify(e) for e in (F, A_expr, B_expr)],
            ["x", "p"], ["F", "A", "B"]))
        self._prod = ca.Function(f"{name}_prod", [x, lam, ur, ui], [F, Aur, Aui, Bur, Bui],
                                 ["x", "p", "ur", "ui"], ["F", "Aur", "Aui", "Bur", "Bui"])
        # directional derivatives in x and the named parameters only (never the data)
        named = self.lam
        dx, dp = kind.sym("dx", n), kind.sym("dp", m)

        def ddir(e):
            return ca.jtimes(e, x, dx) + ca.jtimes(e, named, dp)

        self._dir = BufferedFunction(ca.Function(
            f"{name}_dir", [x, lam, ur, ui, dx, dp],
            [ca.densify(e) for e in (ddir(Aur), ddir(Aui), ddir(Bur), ddir(Bui))],
            ["x", "p", "ur", "ui", "dx", "dp"], ["dAur", "dAui", "dBur", "dBui"]))
        self._jac_F_p = BufferedFunction(ca.Function(
            f"{name}_jac_F_p", [x, lam], [ca.densify(ca.jacobian(F, named))], ["x", "p"],
            ["jac_F_p"]))

    # -- construction helpers ------------------------------------------------------------------
    def _function(self, name, ins, outs, in_names, out_names):
        """ca.Function with common-subexpression elimination and the user's options."""
        opts = dict(self._options)
        opts.setdefault("cse", True)
        return ca.Function(name, ins, outs, in_names, out_names, opts)

    @staticmethod
    def _symbol_name(s) -> str:
        if not (hasattr(s, "is_symbolic") and s.is_symbolic() and s.numel() == 1):
            raise ValueError("`names` is required unless `lam` consists of named scalar symbols")
        return s.name()

    @staticmethod
    def _check_data(values, k: int) -> np.ndarray:
        if k == 0:
            return np.zeros(0)
        if values is None:
            raise ValueError("`data_values` is required with `data`")
        v = np.asarray(values, dtype=float).ravel()
        if v.shape != (k,):
            raise ValueError(f"`data_values` must have {k} entries, got {v.size}")
        if not np.all(np.isfinite(v)):
            raise ValueError("`data_values` must be finite")
        return v

    def bind(self, data_values) -> "HopfProblem":
        """This problem with other ``data`` values, sharing every compiled function."""
        other = copy.copy(self)
        other._data_values = self._check_data(data_values, self._data.numel())
        return other

    @property
    def data_values(self) -> np.ndarray:
        """The values of the ``data`` inputs (empty without data)."""
        return self._data_values.copy()

    def _check_free_symbols(self, exprs: dict):
        allowed = ca.vertcat(self.x, self._lam_ext)
        for label, e in exprs.items():
            try:
                ca.Function("check", [self.x, self._lam_ext], [e])
            except RuntimeError:
                extra = [str(s) for s in ca.symvar(e) if not ca.depends_on(allowed, s)] \
                    if self._kind is ca.SX else []
                raise ValueError(f"`{label}` depends on symbols other than `x`, `lam` and "
                                 f"`data`"
                                 + (f": {_ticks(extra)}" if extra else "")) from None

    @classmethod
    def from_implicit(cls, x, xdot, lam, f, *, G=None, names=None, name="hopf", data=None,
                      data_values=None):
        """Problem of the implicit system x' = f(x, x', lam) at its fixed points.

        F = f(x, 0), A = df/dx (x, 0), B = I - df/dx' (x, 0). When f is affine in x'
        (df/dx' independent of x'), the explicit field G = (I - df/dx')^-1 f(x, 0) is exact
        and built here with ``ca.solve``; otherwise pass ``G`` for :func:`first_lyapunov`.
        """
        kind = type(x)
        if isinstance(lam, (list, tuple)):
            if names is None:
                names = [cls._symbol_name(s) for s in lam]
            lam = ca.vertcat(*lam)
        if not isinstance(xdot, kind) or xdot.shape != x.shape or not xdot.is_valid_input():
            raise ValueError("`xdot` must be a symbol of the same type and shape as `x`")
        f = kind(f)
        n = x.size1()
        zero = kind.zeros(n, 1)
        N = ca.jacobian(f, xdot)
        F = ca.substitute(f, xdot, zero)
        A = ca.substitute(ca.jacobian(f, x), xdot, zero)
        N0 = ca.substitute(N, xdot, zero)
        B = kind.eye(n) - N0
        if G is None and not ca.depends_on(N, xdot):
            G = ca.solve(B, F)
        return cls(x, lam, F, A=A, B=B, G=G, names=names, name=name, data=data,
                   data_values=data_values)

    # -- numeric access ------------------------------------------------------------------------
    def parameter_vector(self, values: Mapping) -> np.ndarray:
        """(m + k,) input vector of the compiled functions: the m named parameters in
        ``names`` order from a complete {name: value} mapping, then the k data values."""
        if not isinstance(values, Mapping):
            raise ValueError("parameter values must be a mapping {name: value}")
        unknown = [k for k in values if k not in self._index]
        if unknown:
            raise ValueError(f"unknown parameter(s) {_ticks(unknown)}; "
                             f"the problem has {_ticks(self.names)}")
        missing = [k for k in self.names if k not in values]
        if missing:
            raise ValueError(f"missing value(s) for {_ticks(missing)} (no defaults)")
        p = np.array([float(values[k]) for k in self.names])
        bad = [k for k, v in zip(self.names, p) if not np.isfinite(v)]
        if bad:
            raise ValueError(f"parameter(s) {_ticks(bad)} must be finite")
        return np.concatenate([p, self._data_values]) if self._data_values.size else p

    def index(self, name: str) -> int:
        """Position of parameter ``name`` in ``lam``."""
        if name not in self._index:
            raise ValueError(f"unknown parameter `{name}`; the problem has {_ticks(self.names)}")
        return self._index[name]

    def _state(self, x0, label="x0") -> np.ndarray:
        x0 = np.asarray(x0, dtype=float).ravel()
        if x0.shape != (self.n,):
            raise ValueError(f"`{label}` must have {self.n} entries, got {x0.size}")
        if not np.all(np.isfinite(x0)):
            raise ValueError(f"`{label}` must be finite")
        return x0

    def linearisation(self, x, values) -> tuple:
        """(F, A, B) as NumPy arrays at ``x`` and parameters ``values`` (a mapping, or the
        vector of :meth:`parameter_vector`)."""
        p = values if isinstance(values, np.ndarray) else self.parameter_vector(values)
        F, A, B = self._lin(self._state(x, "x"), p)
        return F.ravel(), A, B

    def eigenvalues(self, x, values) -> np.ndarray:
        """Finite eigenvalues of the pencil (A, B) at ``x`` and ``values`` [1/time]."""
        _F, A, B = self.linearisation(x, values)
        return self._finite_eigenvalues(A, B)

    def _finite_eigenvalues(self, A, B) -> np.ndarray:
        lam = _pencil_eig(A, B if self.has_mass else None)
        return lam[np.isfinite(lam)]

    # -- compiled pieces -----------------------------------------------------------------------
    def _aug(self, free_idx: tuple):
        """Augmented residual and exact Jacobian for free parameter positions ``free_idx``."""
        if free_idx in self._aug_cache:
            return self._aug_cache[free_idx]
        kind, n, m, k = self._kind, self.n, self._lam_ext.size1(), len(free_idx)
        y, pf, c = kind.sym("y", 3 * n + 1 + k), kind.sym("p", m), kind.sym("c", 2 * n)
        xs, vr, vi, om = y[:n], y[n:2 * n], y[2 * n:3 * n], y[3 * n]
        pe = [pf[i] for i in range(m)]
        for j, i in enumerate(free_idx):
            pe[i] = y[3 * n + 1 + j]
        pe = ca.vertcat(*pe)
        F, Avr, Avi, Bvr, Bvi = self._prod(xs, pe, vr, vi)
        cr, ci = c[:n], c[n:]
        R = ca.vertcat(F, Avr + om * Bvi, Avi - om * Bvr,
                       ca.dot(cr, vr) + ca.dot(ci, vi) - 1, ca.dot(cr, vi) - ca.dot(ci, vr))
        fun = self._function(f"{self.name}_aug", [y, pf, c], [R, ca.densify(ca.jacobian(R, y))],
                             ["y", "p", "c"], ["r", "jac_r_y"])
        resjac = _Evaluator(fun)
        # the residual alone, for the chord corrector of continue_hopf (built on first use)
        resjac.residual_function = functools.cache(lambda: self._function(
            f"{self.name}_aug_r", [y, pf, c], [R], ["y", "p", "c"], ["r"]))
        self._aug_cache[free_idx] = resjac
        return resjac

    def _forms(self):
        """(jac_G, B(u, v), C(u, v, w)) functions of the explicit field G."""
        if self._shared["forms"] is None:
            if self.G is None:
                raise ValueError("the first Lyapunov coefficient needs the explicit vector field "
                                 "`G` when `B` is given (pass G to HopfProblem, or use "
                                 "HopfProblem.from_implicit with f affine in x')")
            kind, n, x, lam = self._kind, self.n, self.x, self._lam_ext
            u, v, w = kind.sym("u", n), kind.sym("v", n), kind.sym("w", n)
            Bf = ca.jtimes(ca.jtimes(self.G, x, u), x, v)
            Cf = ca.jtimes(Bf, x, w)
            self._shared["forms"] = (
                ca.Function(f"{self.name}_jac_G", [x, lam], [ca.jacobian(self.G, x)]),
                ca.Function(f"{self.name}_B", [x, lam, u, v], [Bf]),
                ca.Function(f"{self.name}_C", [x, lam, u, v, w], [Cf]),
            )
        return self._shared["forms"]


# ---------------------------------------------------------------------------------------------
# results
# ---------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class HopfPoint:
    """A Hopf point (or the last iterate of a failed search for one).

    Attributes
    ----------
    parameters : {name: value} of every parameter of the problem [each parameter's units].
    free : names of the parameters solved for (one for :func:`locate_hopf`, two on a curve).
    omega : angular frequency of the critical pair lambda = +-i omega [rad per unit of the
        model's time].
    eigenvector : (n,) complex v with A v = i omega B v, unit 2-norm, its largest component
        real and positive [state units, normalised].
    x : (n,) fixed point [state units].
    residual : 2-norm of the augmented residual at the returned point [residual units of F].
    residual_history : augmented residual norm at every Newton iterate, initial guess first.
    iterations : Newton iterations taken.
    status : "converged", "not-converged" or "singular" (augmented Jacobian singular: a
        degenerate Hopf point, a free parameter that does not move the eigenvalues, ...).
    message : human-readable account of the outcome.
    eigenvalues : finite eigenvalues of the pencil (A, B) at the point [1/time], or None when
        not computed (continuation points unless requested).
    crossing_rate : {free name: d Re(lambda) / d name} of the critical eigenvalue along the
        branch of fixed points [1/(time * parameter unit)]; > 0 means the pair moves into the
        right half-plane as the parameter increases. None when not computed.
    """

    parameters: dict
    free: tuple
    omega: float
    eigenvector: np.ndarray
    x: np.ndarray
    residual: float
    residual_history: tuple
    iterations: int
    status: str
    message: str
    eigenvalues: np.ndarray | None = None
    crossing_rate: dict | None = None

    @property
    def converged(self) -> bool:
        return self.status == "converged"

    def __getitem__(self, name: str) -> float:
        """Value of parameter ``name``."""
        if name not in self.parameters:
            raise KeyError(f"unknown parameter `{name}`")
        return self.parameters[name]


@dataclass(frozen=True)
class LyapunovCoefficient:
    """First Lyapunov coefficient at a Hopf point.

    Attributes
    ----------
    l1 : Kuznetsov's first Lyapunov coefficient (ch. 3, sec. 5) with <q, q> = ``q_norm``
        [1/(time * state^2)]. NaN only together with status != "ok".
    criticality : "supercritical" (l1 < 0: a stable cycle is born, soft flutter onset),
        "subcritical" (l1 > 0: hard onset), "degenerate" (|l1| below 1e-10 of its terms: a
        Bautin point, l2 needed) or "undetermined" (status != "ok").
    omega : frequency of the Hopf point [rad/time].
    q, p : (n,) complex eigenvector and adjoint eigenvector used (A q = i omega q,
        A^T p = -i omega p, <p, q> = 1, <q, q> = q_norm), A the Jacobian of G.
    q_norm : <q, q> used.
    terms : the three contributions Re[...]/(2 omega) of the formula: cubic, quadratic via
        A^-1, quadratic via (2 i omega I - A)^-1.
    residual : max(|A q - i omega q|, |A^T p + i omega p|) / (1 + |A|) [1].
    status : "ok", "inconsistent" (the Jacobian of G does not have the eigenpair of the
        Hopf point: G is not the explicit field of (F, B)) or "singular" (A or
        2 i omega I - A singular: a zero or 2 i omega eigenvalue, a degenerate point).
    message : human-readable account.
    """

    l1: float
    criticality: str
    omega: float
    q: np.ndarray
    p: np.ndarray
    q_norm: float
    terms: tuple
    residual: float
    status: str
    message: str

    @property
    def supercritical(self) -> bool:
        return self.criticality == "supercritical"


@dataclass(frozen=True)
class HopfCurveEvent:
    """A special point met while continuing a Hopf curve.

    Attributes
    ----------
    kind : "fold" (the tangent's component in the first free parameter changes sign),
        "bound" (an end of a requested parameter range), "stop" (the user predicate fired).
    index : position of ``point`` in :attr:`HopfCurve.points`.
    point : the curve point at the event (located to the continuation tolerance).
    parameter : the parameter concerned (fold: the first free parameter; bound: the bounded
        one), None for "stop".
    message : human-readable account (for "stop", the predicate's string).
    outside : for "stop", the first located point where the predicate fired (beyond
        ``point``), else None.
    """

    kind: str
    index: int
    point: HopfPoint
    parameter: str | None
    message: str
    outside: HopfPoint | None = None


@dataclass(frozen=True)
class HopfCurve:
    """A continued curve of Hopf points in two parameters.

    Attributes
    ----------
    free : the two free parameter names.
    points : HopfPoint tuple in arclength order (start first; fold points included).
    events : HopfCurveEvent tuple in arclength order.
    status : how it ended: "bound", "stopped", "closed" (returned to the start),
        "max-steps", "step-too-small" (the corrector failed at the minimum step) or
        "singular" (no unique tangent: a branch point).
    message : human-readable account.
    """

    free: tuple
    points: tuple
    events: tuple
    status: str
    message: str

    def values(self, name: str) -> np.ndarray:
        """(N,) values of parameter ``name`` along the curve."""
        if not self.points or name not in self.points[0].parameters:
            raise ValueError(f"unknown parameter `{name}`")
        return np.array([pt.parameters[name] for pt in self.points])

    @property
    def omegas(self) -> np.ndarray:
        """(N,) Hopf frequencies along the curve [rad/time]."""
        return np.array([pt.omega for pt in self.points])

    @property
    def states(self) -> np.ndarray:
        """(N, n) fixed points along the curve [state units]."""
        return np.array([pt.x for pt in self.points])


# ---------------------------------------------------------------------------------------------
# Newton
# ---------------------------------------------------------------------------------------------
def _newton(resjac, y0, tol, max_iter, diverge=1e6):
    """Newton's method with exact Jacobian; halves a step only when it gives non-finite values.

    Returns (y, history, iterations, status, message, J at y).
    """
    y = np.array(y0, dtype=float)
    r, J = resjac(y)
    if not np.all(np.isfinite(r)):
        return y, (float("inf"),), 0, "not-converged", "non-finite residual at the initial guess", J
    res = float(np.linalg.norm(r))
    hist = [res]
    for it in range(max_iter + 1):
        if res <= tol:
            return y, tuple(hist), it, "converged", \
                f"converged in {it} iterations, residual {res:.3g} <= tol {tol:.3g}", J
        if it == max_iter:
            break
        dy, rcond = _lu_solve(J, -r)
        if dy is None:
            return y, tuple(hist), it, "singular", \
                f"augmented Jacobian singular at iteration {it} (LU pivot ratio {rcond:.2g})", J
        step = 1.0
        for _ in range(12):
            y_try = y + step * dy
            r_try, J_try = resjac(y_try)
            if np.all(np.isfinite(r_try)) and np.all(np.isfinite(J_try)):
                break
            step *= 0.5
        else:
            return y, tuple(hist), it, "not-converged", \
                f"non-finite residual along the Newton step at iteration {it}", J
        y, r, J = y_try, r_try, J_try
        res = float(np.linalg.norm(r))
        hist.append(res)
        if res > diverge * max(hist[0], tol):
            return y, tuple(hist), it + 1, "not-converged", \
                f"Newton diverged (residual {res:.3g} at iteration {it + 1})", J
        if np.linalg.norm(step * dy) <= 4 * EPS * (1 + np.linalg.norm(y)) and res > tol:
            return y, tuple(hist), it + 1, "not-converged", \
                f"Newton stagnated at residual {res:.3g} > tol {tol:.3g} (round-off floor?)", J
    return y, tuple(hist), max_iter, "not-converged", \
        f"no convergence in {max_iter} iterations (residual {res:.3g} > tol {tol:.3g})", J


def _split(problem, y):
    n = problem.n
    return y[:n], y[n:2 * n] + 1j * y[2 * n:3 * n], float(y[3 * n])


def _free_indices(problem, free, count):
    if isinstance(free, str):
        free = (free,)
    free = tuple(free)
    if len(free) != count:
        raise ValueError(f"`free` must name {count} parameter(s), got {len(free)}")
    unknown = [f for f in free if f not in problem._index]
    if unknown:
        raise ValueError(f"unknown free parameter(s) {_ticks(unknown)}; "
                         f"the problem has {_ticks(problem.names)}")
    if len(set(free)) != len(free):
        raise ValueError(f"free parameters must be distinct, got {_ticks(free)}")
    return free, tuple(problem._index[f] for f in free)


def _full_params(p_fixed, free_idx, y, n):
    p = np.array(p_fixed, dtype=float)
    for j, i in enumerate(free_idx):
        p[i] = y[3 * n + 1 + j]
    return p


def _crossing_rate(problem, x, p, v, omega, free, A, B) -> dict | None:
    """d Re(lambda)/d(parameter) of the critical eigenvalue, along the fixed-point branch
    (A, B: the linearisation at x, p)."""
    m = problem.m
    lam = 1j * omega
    # left eigenvector: w^H (A - lam B) = 0  <=>  (A - lam B)^H w = 0
    w, _s = _null_vector((A - lam * B).conj().T)
    denom = np.vdot(w, B @ v)
    if abs(denom) < 1e-14 * np.linalg.norm(w) * np.linalg.norm(B @ v):
        return None
    out = {}
    Fp = problem._jac_F_p(x, p)[0]
    for name in free:
        i = problem._index[name]
        dp = np.zeros(m)
        dp[i] = 1.0
        xa, _r = _lu_solve(A, -Fp[:, i])
        if xa is None:
            return None
        dAr, dAi, dBr, dBi = problem._dir(x, p, v.real, v.imag, xa, dp)
        dAv = dAr.ravel() + 1j * dAi.ravel()
        dBv = dBr.ravel() + 1j * dBi.ravel()
        out[name] = float((np.vdot(w, dAv - lam * dBv) / denom).real)
    return out


def _make_point(problem, y, p_fixed, free, free_idx, hist, iters, status, message,
                eigenvalues=False, rates=False) -> HopfPoint:
    n = problem.n
    x, v, omega = _split(problem, y)
    p = _full_params(p_fixed, free_idx, y, n)
    eigs = None
    rate = None
    if status == "converged" and (eigenvalues or rates):
        _F, A, B = problem.linearisation(x, p)
        if eigenvalues:
            eigs = problem._finite_eigenvalues(A, B)
        if rates:
            rate = _crossing_rate(problem, x, p, v, omega, free, A, B)
    return HopfPoint(parameters=dict(zip(problem.names, (float(t) for t in p))), free=tuple(free),
                     omega=omega, eigenvector=_canonical(v), x=np.array(x, dtype=float),
                     residual=float(hist[-1]), residual_history=tuple(hist), iterations=iters,
                     status=status, message=message, eigenvalues=eigs, crossing_rate=rate)


# ---------------------------------------------------------------------------------------------
# location
# ---------------------------------------------------------------------------------------------
def locate_hopf(problem: HopfProblem, x0, lam_values: Mapping, free: str, omega0=None, v0=None,
                tol: float = 1e-12, max_iter: int = 30) -> HopfPoint:
    """Locate a Hopf point by Newton's method on the augmented system (exact Jacobian).

    Parameters
    ----------
    problem : the problem.
    x0 : (n,) initial guess of the fixed point [state units].
    lam_values : {name: value} of every parameter; the value of ``free`` is its initial guess.
    free : name of the parameter solved for.
    omega0 : initial guess of the Hopf frequency [rad/time]. When given (and ``v0`` is not),
        the eigenvalue of the pencil (A, B) at (x0, lam_values) closest to i omega0 is used;
        otherwise the complex eigenvalue (Im > 0) closest to the imaginary axis.
    v0 : (n,) complex initial eigenvector; with ``omega0`` omitted, omega0 is the imaginary
        part of its Rayleigh quotient.
    tol : tolerance on the 2-norm of the augmented residual.
    max_iter : Newton iteration limit.

    Returns
    -------
    HopfPoint : with ``status`` "converged", "not-converged" or "singular" and a message;
        a failed search returns its last iterate, never raises for non-convergence.
    """
    (free,), free_idx = _free_indices(problem, free, 1)
    x0 = problem._state(x0)
    p = problem.parameter_vector(lam_values)
    if not (tol > 0) or int(max_iter) < 1:
        raise ValueError("`tol` must be > 0 and `max_iter` >= 1")
    n = problem.n

    def fail(msg, omega=float("nan"), v=None):
        return HopfPoint(parameters=dict(zip(problem.names, map(float, p))), free=(free,),
                         omega=omega, eigenvector=np.zeros(n, complex) if v is None else v,
                         x=x0.copy(), residual=float("inf"), residual_history=(), iterations=0,
                         status="not-converged", message=msg)

    _F, A, B = problem.linearisation(x0, p)
    if v0 is not None:
        v = np.asarray(v0, dtype=complex).ravel()
        if v.shape != (n,) or not np.all(np.isfinite(v)) or np.linalg.norm(v) == 0:
            raise ValueError(f"`v0` must be a finite nonzero vector of {n} entries")
        if omega0 is None:
            omega0 = float((np.vdot(v, A @ v) / np.vdot(v, B @ v)).imag)
    else:
        lam, V = _pencil_eig(A, B if problem.has_mass else None, vectors=True)
        ok = np.isfinite(lam) & (lam.imag > _IMAG_TOL * np.maximum(1.0, np.abs(lam)))
        if not np.any(ok):
            return fail("no complex eigenvalue pair of (A, B) at the initial guess "
                        f"({free} = {p[free_idx[0]]:.6g})")
        cand = np.flatnonzero(ok)
        if omega0 is not None:
            k = cand[np.argmin(np.abs(lam[cand] - 1j * abs(float(omega0))))]
        else:
            k = cand[np.argmin(np.abs(lam[cand].real))]
        v = V[:, k]
        omega0 = float(lam[k].imag)
    if not np.isfinite(omega0):
        raise ValueError("`omega0` must be finite")
    v = v / np.linalg.norm(v)
    c = np.concatenate([v.real, v.imag])  # c^H v = 1 for c = v, |v| = 1
    y0 = np.concatenate([x0, v.real, v.imag, [omega0], [p[free_idx[0]]]])
    resjac = problem._aug(free_idx)
    y, hist, it, status, msg, J = _newton(lambda yy: resjac(yy, p, c), y0, tol, int(max_iter))
    if status == "converged":
        _d, rcond = _lu_solve(J, np.zeros(J.shape[0]))
        if _d is None:
            status = "singular"
            msg = (f"the residual vanishes but the augmented Jacobian is singular (LU pivot "
                   f"ratio {rcond:.2g}): the Hopf point is not isolated in `{free}` (a free "
                   f"parameter that does not move the critical pair, or a degenerate point)")
        else:
            msg = msg + f"; {free} = {y[-1]:.12g}, omega = {y[3 * n]:.12g}"
    return _make_point(problem, y, p, (free,), free_idx, hist, it, status, msg,
                       eigenvalues=True, rates=True)


# ---------------------------------------------------------------------------------------------
# first Lyapunov coefficient
# ---------------------------------------------------------------------------------------------
def first_lyapunov(problem: HopfProblem, hopf_point: HopfPoint, *,
                   q_norm: float = 1.0) -> LyapunovCoefficient:
    """First Lyapunov coefficient l1 (Kuznetsov 2004, ch. 3, sec. 5) from exact derivatives of G.

    Parameters
    ----------
    problem : the problem (its ``G`` is the explicit vector field; F when B is the identity).
    hopf_point : a converged :class:`HopfPoint` of this problem.
    q_norm : <q, q> of the eigenvector (default 1; 0.5 makes l1 = Re(c1)/omega for the
        planar normal form written in w = x1 + i x2, see the module docstring).

    Returns
    -------
    LyapunovCoefficient
    """
    if not isinstance(hopf_point, HopfPoint):
        raise ValueError("`hopf_point` must be a HopfPoint")
    if hopf_point.status != "converged":
        raise ValueError(f"`hopf_point` is not converged (status {hopf_point.status!r}: "
                         f"{hopf_point.message})")
    if not (q_norm > 0 and np.isfinite(q_norm)):
        raise ValueError("`q_norm` must be finite and > 0")
    jac_G, Bf, Cf = problem._forms()
    x = problem._state(hopf_point.x, "hopf_point.x")
    p = problem.parameter_vector(hopf_point.parameters)
    omega = float(hopf_point.omega)
    A = _np(jac_G(x, p))
    n = problem.n
    I = np.eye(n)
    scale = 1.0 + np.linalg.norm(A, 1)

    q = np.asarray(hopf_point.eigenvector, dtype=complex)
    q = q * math.sqrt(q_norm) / np.linalg.norm(q)
    res_q = np.linalg.norm(A @ q - 1j * omega * q) / np.linalg.norm(q)
    pv, _s = _null_vector(A.T + 1j * omega * I)
    pq = np.vdot(pv, q)

    def bad(status, msg, res=float("nan")):
        return LyapunovCoefficient(l1=float("nan"), criticality="undetermined", omega=omega,
                                   q=q, p=pv, q_norm=float(q_norm), terms=(), residual=res,
                                   status=status, message=msg)

    if abs(pq) < 1e-12 * np.linalg.norm(q):
        return bad("singular", "adjoint eigenvector orthogonal to q (<p, q> = 0): not a simple "
                               "eigenvalue")
    pv = pv / np.conj(pq)                     # conj(p).q = 1
    res_p = np.linalg.norm(A.T @ pv + 1j * omega * pv) / np.linalg.norm(pv)
    residual = float(max(res_q, res_p) / scale)
    if residual > 1e-6:
        return bad("inconsistent", f"the Jacobian of G does not have the Hopf eigenpair "
                                   f"(relative residual {residual:.2g}); G must be the explicit "
                                   f"vector field of (F, B)", residual)

    def bform(a, b):
        f = lambda u, w: _vec(Bf(x, p, u, w))
        return f(a.real, b.real) - f(a.imag, b.imag) + 1j * (f(a.real, b.imag) + f(a.imag, b.real))

    def cform(a, b, c):
        f = lambda u, v, w: _vec(Cf(x, p, u, v, w))
        out = np.zeros(n, complex)
        for ua, sa in ((a.real, 1), (a.imag, 1j)):
            for ub, sb in ((b.real, 1), (b.imag, 1j)):
                for uc, sc in ((c.real, 1), (c.imag, 1j)):
                    out += sa * sb * sc * f(ua, ub, uc)
        return out

    qb = q.conj()
    h11, r1 = _lu_solve(A, bform(q, qb).real)          # B(q, qbar) is real
    M2 = 2j * omega * I - A
    Mr = np.block([[M2.real, -M2.imag], [M2.imag, M2.real]])
    b20 = bform(q, q)
    h20r, r2 = _lu_solve(Mr, np.concatenate([b20.real, b20.imag]))
    if h11 is None or h20r is None:
        return bad("singular", "A or 2 i omega I - A is singular (zero or 2 i omega eigenvalue): "
                               "a degenerate Hopf point", residual)
    h20 = h20r[:n] + 1j * h20r[n:]
    z1 = np.vdot(pv, cform(q, q, qb)) / (2 * omega)
    z2 = -2 * np.vdot(pv, bform(q, h11.astype(complex))) / (2 * omega)
    z3 = np.vdot(pv, bform(qb, h20)) / (2 * omega)
    t1, t2, t3 = z1.real, z2.real, z3.real
    l1 = float(t1 + t2 + t3)
    # size of the complex contributions (their imaginary parts only shift the frequency)
    size = abs(z1) + abs(z2) + abs(z3)
    if abs(l1) <= 1e-10 * size or size == 0:
        crit = "degenerate"
    else:
        crit = "supercritical" if l1 < 0 else "subcritical"
    return LyapunovCoefficient(
        l1=l1, criticality=crit, omega=omega, q=q, p=pv, q_norm=float(q_norm),
        terms=(float(t1), float(t2), float(t3)), residual=residual, status="ok",
        message=f"l1 = {l1:.12g} ({crit}) with <q, q> = {q_norm:g}")


# ---------------------------------------------------------------------------------------------
# detection along one parameter
# ---------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Crossing:
    """An eigenvalue crossing of the imaginary axis, bracketed along one parameter.

    Attributes
    ----------
    kind : "complex-pair" (a complex pair crosses: the count changes by 2; a Hopf
        candidate), "real" (a real eigenvalue crosses zero: the count changes by 1; fold or
        divergence) or "unclassified" (the two detectors do not tell one story; see message).
    lo, hi : bracket [parameter units], hi - lo <= xtol.
    value : estimate of the crossing (zero of the linear interpolant of the crossing test
        function, else the midpoint) [parameter units].
    count_lo, count_hi : eigenvalues with Re > re_tol at lo and hi.
    detected_by : which detectors see it: "count" (count changes), "test" (a test function,
        the real part of a complex pair or of a real eigenvalue, changes sign continuously).
    agree : both detectors see it and agree on the change (2 x pairs + reals = count change).
    omega : |Im| of the crossing pair at the bracket [rad/time]; None for a real crossing.
    direction : "destabilising" (count grows with the parameter), "stabilising" or "none".
    message : human-readable account.
    """

    kind: str
    lo: float
    hi: float
    value: float
    count_lo: int
    count_hi: int
    detected_by: tuple
    agree: bool
    omega: float | None
    direction: str
    message: str


@dataclass(frozen=True)
class CrossingSearch:
    """Every crossing found along one parameter (iterable like a list of :class:`Crossing`).

    Attributes
    ----------
    crossings : Crossing tuple in increasing parameter.
    values : (N,) every parameter value evaluated, increasing [parameter units].
    counts : (N,) eigenvalues with Re > re_tol at each value.
    test_values : (N,) test function: largest real part of a complex pair [1/time], -inf
        where there is no complex pair.
    real_test_values : (N,) largest real eigenvalue [1/time], -inf where there is none.
    evaluations : calls of the eigenvalue function.
    status : "ok", or "budget-exhausted" when ``max_evals`` stopped the refinement (the
        brackets may then be wider than xtol and narrow features may be missed).
    message : human-readable account.
    """

    crossings: tuple
    values: np.ndarray
    counts: np.ndarray
    test_values: np.ndarray
    real_test_values: np.ndarray
    evaluations: int
    status: str
    message: str

    def __iter__(self):
        return iter(self.crossings)

    def __len__(self):
        return len(self.crossings)

    def __getitem__(self, i):
        return self.crossings[i]


@dataclass
class _Sample:
    count: int
    pair_re: np.ndarray      # real parts of the complex pairs (Im > 0 member), descending
    pair_im: np.ndarray      # their imaginary parts, same order
    real_re: np.ndarray      # real eigenvalues, descending
    dropped: int
    psi: float = -math.inf   # the critical pair's real part (-inf: no pair)
    psi_r: float = -math.inf  # the largest real eigenvalue (-inf: none)
    pair_pos: tuple = ()     # pair_re > re_tol, as Python booleans (cheap comparisons)
    real_pos: tuple = ()     # real_re > re_tol


def _sample(fn_eigs, value, re_tol, imag_tol) -> _Sample:
    lam = np.asarray(fn_eigs(value), dtype=complex).ravel()
    fin = np.isfinite(lam)
    dropped = int(lam.size - fin.sum())
    lam = lam[fin]
    cplx = np.abs(lam.imag) > imag_tol * np.maximum(1.0, np.abs(lam))
    up = lam[cplx & (lam.imag > 0)]
    order = np.argsort(-up.real, kind="stable")
    reals = np.sort(lam[~cplx].real)[::-1]
    count = int(np.sum(lam.real > re_tol))
    pair_re = up.real[order]
    return _Sample(count, pair_re, up.imag[order], reals, dropped,
                   float(pair_re[0]) if pair_re.size else -math.inf,
                   float(reals[0]) if reals.size else -math.inf,
                   tuple((pair_re > re_tol).tolist()), tuple((reals > re_tol).tolist()))


def _samples(lams, re_tol, imag_tol) -> list:
    """:func:`_sample` of several eigenvalue sets at once (vectorised when they have the same
    size and are all finite, as from a batched evaluation; the same results)."""
    try:
        L = np.asarray(lams, dtype=complex)
    except ValueError:          # ragged
        L = None
    if L is None or L.ndim != 2 or not L.size or not np.all(np.isfinite(L)):
        return [_sample(lambda _v, lam=lam: lam, None, re_tol, imag_tol) for lam in lams]
    cplx = np.abs(L.imag) > imag_tol * np.maximum(1.0, np.abs(L))
    up = cplx & (L.imag > 0)
    count = np.sum(L.real > re_tol, axis=1)
    pr = np.where(up, L.real, -np.inf)
    order = np.argsort(-pr, axis=1, kind="stable")
    pr = np.take_along_axis(pr, order, 1)
    pi = np.take_along_axis(L.imag, order, 1)
    rr = -np.sort(-np.where(cplx, -np.inf, L.real), axis=1)
    npair, nreal = up.sum(axis=1).tolist(), (~cplx).sum(axis=1).tolist()
    ppos, rpos = (pr > re_tol).tolist(), (rr > re_tol).tolist()
    out = []
    for i, (a, b) in enumerate(zip(npair, nreal)):
        out.append(_Sample(int(count[i]), pr[i, :a], pi[i, :a], rr[i, :b], 0,
                           float(pr[i, 0]) if a else -math.inf,
                           float(rr[i, 0]) if b else -math.inf,
                           tuple(ppos[i][:a]), tuple(rpos[i][:b])))
    return out


def _fast_changes(samples: dict, min_width: float, re_tol: float) -> np.ndarray:
    """Midpoints of the intervals between sorted samples where a critical test function
    (psi, psi_r) changes fast compared with its distance from re_tol: L h / 2 >= min |f - re_tol|
    with L twice the largest secant slope of the interval and its neighbours (intervals no
    wider than ``min_width``, or with both ends within re_tol of zero, are left alone)."""
    ps = np.array(sorted(samples))
    h = np.diff(ps)
    flag = np.zeros(h.size, dtype=bool)
    with np.errstate(invalid="ignore"):
        for key in ("psi", "psi_r"):
            f = np.array([getattr(samples[v], key) for v in ps])
            fa, fb = f[:-1], f[1:]
            fin = np.isfinite(fa) & np.isfinite(fb)
            slope = np.where(fin, np.abs(fb - fa) / h, np.nan)
            left = np.concatenate([[np.nan], slope[:-1]])
            right = np.concatenate([slope[1:], [np.nan]])
            L = 2.0 * np.fmax(np.fmax(slope, left), right)
            near = np.minimum(np.abs(fa - re_tol), np.abs(fb - re_tol))
            zero = (np.abs(fa) <= re_tol) & (np.abs(fb) <= re_tol)
            flag |= fin & (h > min_width) & ~zero & (L * h / 2 >= near)
    return (0.5 * (ps[:-1] + ps[1:]))[flag]


def detect_crossings(fn_eigs: Callable, grid_values: Sequence, refine: bool = True, *,
                     xtol: float | None = None, re_tol: float = 0.0, imag_tol: float = _IMAG_TOL,
                     min_width: float | None = None, max_evals: int = 4000,
                     batch: Callable | None = None) -> CrossingSearch:
    """Bracket every crossing of the imaginary axis along one parameter.

    Two detectors run on the same samples: the count of eigenvalues with Re > ``re_tol``,
    and test functions, the ordered real parts of the complex pairs (the first is the real
    part of the critical pair) and of the real eigenvalues. With ``refine``:

    1. intervals where a critical test function changes fast compared with its distance from
       zero (local Lipschitz bound L (b - a)/2 >= min |psi|, L twice the largest secant
       slope of the interval and its neighbours) are bisected down to ``min_width``, so a
       pair that dips into the right half-plane between two grid points is not missed;
    2. every interval where the count changes or a test function changes sign is bisected
       down to ``xtol``, keeping every half that still shows a change.

    Each final bracket is classified by both detectors (see :class:`Crossing`); a test
    function's sign change counts only if it is continuous (its jump over the final
    bracket is consistent with its slope on the coarse interval), which separates crossings
    from a pair becoming two real eigenvalues.

    Parameters
    ----------
    fn_eigs : callable value -> eigenvalues (complex array); built by the caller (e.g. track a
        fixed point along the parameter and return :meth:`HopfProblem.eigenvalues`).
        Non-finite eigenvalues (infinite eigenvalues of a singular pencil) are dropped.
    grid_values : strictly increasing finite initial grid, at least 2 values.
    refine : run the adaptive refinement (else brackets are the grid intervals).
    xtol : final bracket width (default 1e-10 (max - min)) [parameter units].
    re_tol : real parts <= re_tol count as stable (noise margin for undamped systems).
    imag_tol : relative |Im| above which an eigenvalue is complex.
    min_width : smallest interval the fast-change refinement bisects (default 1e-4 of the
        range).
    max_evals : budget of eigenvalue evaluations.
    batch : optional callable values -> sequence of eigenvalue arrays (one per value), used
        for the initial grid and for each round of the fast-change refinement (the points of
        a round are independent), e.g. one vectorised evaluation; ``fn_eigs`` still serves
        the bisection. It must return what ``fn_eigs`` would at each value.
    """
    g = np.asarray(grid_values, dtype=float).ravel()
    if g.size < 2:
        raise ValueError("`grid_values` must have at least 2 values")
    if not np.all(np.isfinite(g)):
        raise ValueError("`grid_values` must be finite")
    if not np.all(np.diff(g) > 0):
        raise ValueError(f"`grid_values` must be strictly increasing (empty or reversed range "
                         f"[{g[0]}, {g[-1]}])")
    span = float(g[-1] - g[0])
    xtol = 1e-10 * span if xtol is None else float(xtol)
    min_width = 1e-4 * span if min_width is None else float(min_width)
    if not (xtol > 0 and min_width > 0):
        raise ValueError("`xtol` and `min_width` must be > 0")
    samples: dict[float, _Sample] = {}
    budget = {"left": int(max_evals), "hit": False}

    def get(v):
        v = float(v)
        if v not in samples:
            if budget["left"] <= 0:
                budget["hit"] = True
                return None
            budget["left"] -= 1
            samples[v] = _sample(fn_eigs, v, re_tol, imag_tol)
        return samples[v]

    def get_many(values):
        """Evaluate ``values`` (those not yet sampled, within the budget) at once."""
        new = []
        for v in values:
            v = float(v)
            if v in samples or v in new:
                continue
            if budget["left"] <= len(new):
                budget["hit"] = True
                break
            new.append(v)
        if not new:
            return
        if batch is None:
            for v in new:
                get(v)
            return
        lams = batch(new)
        if len(lams) != len(new):
            raise ValueError(f"`batch` returned {len(lams)} results for {len(new)} values")
        budget["left"] -= len(new)
        samples.update(zip(new, _samples(lams, re_tol, imag_tol)))

    get_many(g)

    # 1. fast-change refinement of the critical test functions
    if refine:
        while not budget["hit"]:
            flagged = _fast_changes(samples, min_width, re_tol)
            if not flagged.size:
                break
            get_many(flagged)

    def changes(sa: _Sample, sb: _Sample):
        """(count change, [changed pair order k], [changed real order k])."""
        pk, rk = [], []
        if len(sa.pair_pos) == len(sb.pair_pos) and sa.pair_pos != sb.pair_pos:
            pk = [k for k, (u, v) in enumerate(zip(sa.pair_pos, sb.pair_pos)) if u != v]
        if len(sa.real_pos) == len(sb.real_pos) and sa.real_pos != sb.real_pos:
            rk = [k for k, (u, v) in enumerate(zip(sa.real_pos, sb.real_pos)) if u != v]
        return sb.count - sa.count, pk, rk

    # 2. bracket every change
    finals = []     # (a, b, reference slopes {("p"|"r", k): slope})
    ps = sorted(samples)
    for i in range(len(ps) - 1):
        a, b = ps[i], ps[i + 1]
        dn, pk, rk = changes(samples[a], samples[b])
        if dn == 0 and not pk and not rk:
            continue
        h = b - a
        ref = {("p", k): abs(samples[b].pair_re[k] - samples[a].pair_re[k]) / h for k in pk}
        ref.update({("r", k): abs(samples[b].real_re[k] - samples[a].real_re[k]) / h for k in rk})
        stack = [(a, b)]
        while stack:
            lo, hi = stack.pop()
            if not refine or hi - lo <= xtol:
                finals.append((lo, hi, ref))
                continue
            mid = 0.5 * (lo + hi)
            sm = get(mid)
            if sm is None:
                finals.append((lo, hi, ref))
                continue
            kids = []
            for s0, s1 in ((lo, mid), (mid, hi)):
                d, p_, r_ = changes(samples[s0], samples[s1])
                if d != 0 or p_ or r_:
                    kids.append((s0, s1))
            if not kids:     # the change vanished on halving (a coalescence at the midpoint)
                finals.append((lo, hi, ref))
            stack.extend(reversed(kids))

    crossings = []
    for lo, hi, ref in sorted(finals):
        sa, sb = samples[lo], samples[hi]
        dn, pk, rk = changes(sa, sb)
        width = hi - lo

        def continuous(arr_a, arr_b, k, key):
            jump = abs(arr_b[k] - arr_a[k])
            slope = max(ref.get(key, 0.0), EPS)
            return jump <= 1e3 * slope * width + 1e-12 * (1 + abs(arr_a[k]))

        pk_c = [k for k in pk if continuous(sa.pair_re, sb.pair_re, k, ("p", k))]
        rk_c = [k for k in rk if continuous(sa.real_re, sb.real_re, k, ("r", k))]
        dP = sum(1 if sb.pair_re[k] > re_tol else -1 for k in pk_c)
        dR = sum(1 if sb.real_re[k] > re_tol else -1 for k in rk_c)
        by = tuple(d for d, seen in (("count", dn != 0), ("test", bool(pk_c or rk_c))) if seen)
        if not by:
            continue          # a coalescence (pair <-> two reals) without a crossing
        agree = dn != 0 and bool(pk_c or rk_c) and dn == 2 * dP + dR
        omega = None
        value = 0.5 * (lo + hi)
        if pk_c and not rk_c and abs(dn) == 2 and len(pk_c) == 1:
            kind = "complex-pair"
            k = pk_c[0]
            fa, fb = sa.pair_re[k] - re_tol, sb.pair_re[k] - re_tol
            value = lo + width * fa / (fa - fb) if fa != fb else value
            omega = float(0.5 * (sa.pair_im[k] + sb.pair_im[k]))
        elif rk_c and not pk_c and abs(dn) == 1 and len(rk_c) == 1:
            kind = "real"
            k = rk_c[0]
            fa, fb = sa.real_re[k] - re_tol, sb.real_re[k] - re_tol
            value = lo + width * fa / (fa - fb) if fa != fb else value
        elif abs(dn) == 2 and not rk_c and not pk_c:
            kind = "complex-pair"       # count only: report, flagged as disagreement
        elif abs(dn) == 1 and not pk_c and not rk_c:
            kind = "real"
        else:
            kind = "unclassified"
        direction = "destabilising" if dn > 0 else ("stabilising" if dn < 0 else "none")
        if agree:
            msg = f"{kind} crossing near {value:.12g} ({direction}); both detectors agree"
        else:
            msg = (f"{kind} crossing near {value:.12g}: count change {dn:+d}, test functions "
                   f"show {dP:+d} pair(s) and {dR:+d} real eigenvalue(s)"
                   + ("" if pk_c or rk_c else " (no continuous zero of a test function: an "
                      "eigenvalue set change such as a coalescence at the axis, or "
                      "simultaneous crossings)"))
        crossings.append(Crossing(kind=kind, lo=float(lo), hi=float(hi), value=float(value),
                                  count_lo=sa.count, count_hi=sb.count, detected_by=by,
                                  agree=bool(agree), omega=omega, direction=direction,
                                  message=msg))

    ps = sorted(samples)
    dropped = sum(samples[v].dropped for v in ps)
    status = "budget-exhausted" if budget["hit"] else "ok"
    msg = (f"{len(crossings)} crossing(s) in [{g[0]:.6g}, {g[-1]:.6g}] from {len(ps)} evaluations"
           + ("; evaluation budget exhausted: brackets may be wide and narrow features missed"
              if budget["hit"] else "")
           + (f"; {dropped} non-finite eigenvalue(s) dropped" if dropped else ""))
    return CrossingSearch(
        crossings=tuple(crossings), values=np.array(ps),
        counts=np.array([samples[v].count for v in ps]),
        test_values=np.array([samples[v].psi for v in ps]),
        real_test_values=np.array([samples[v].psi_r for v in ps]),
        evaluations=int(max_evals) - budget["left"], status=status, message=msg)


# ---------------------------------------------------------------------------------------------
# continuation in two parameters
# ---------------------------------------------------------------------------------------------
_CHORD_RATIO = 0.25    # residual contraction above which the chord corrector refreshes J
_FOLD_SAFETY = 10.0    # margin on the chord tangent's error in the fold test


class _Bordered:
    """The augmented system of a curve at fixed (p, c), with its arclength-bordered Jacobian.

    ``M`` is the (N, N) Fortran-ordered bordered matrix [J(y); w^T]: :meth:`jacobian` writes
    J(y) into its first N - 1 rows, the caller writes the border row w. Both CasADi functions
    (residual and Jacobian, residual alone) are bound once, through CasADi's buffer
    interface, to preallocated arrays, so an evaluation costs the CasADi call and one copy
    of y. The residual returned is an internal array, overwritten by the next call of the
    same method: use it before calling again.
    """

    def __init__(self, resjac: _Evaluator, p, c):
        self._fun_rj, self._fun_r = resjac.fun, resjac.residual_function()
        N = self._fun_rj.size1_in(0)
        self.N = N
        self.M = np.zeros((N, N), order="F")
        self._y = np.zeros(N)
        self._p = np.array(p, dtype=float)
        self._c = np.array(c, dtype=float)
        self._r_jac = np.empty(N - 1)       # residual output of the Jacobian evaluation
        self._r_only = np.empty(N - 1)      # output of the residual-only evaluation
        self._jt = np.empty((N, N - 1))     # J^T in C order = J in CasADi's column-major order
        self._keep = []                     # the FunctionBuffer objects must stay alive
        self._call_rj = self._bind(self._fun_rj, (self._r_jac, self._jt))
        self._call_r = self._bind(self._fun_r, (self._r_only,))

    def _bind(self, fun, outs):
        buf, call = fun.buffer()
        for i, a in enumerate((self._y, self._p, self._c)):
            buf.set_arg(i, memoryview(a))
        for i, a in enumerate(outs):
            buf.set_res(i, memoryview(a))
        self._keep.append(buf)
        return call

    def set_c(self, c):
        """New normalisation vector c (2n,)."""
        self._c[:] = c

    def residual(self, y) -> np.ndarray:
        """(N - 1,) augmented residual at y (without the arclength row)."""
        self._y[:] = y
        self._call_r()
        return self._r_only

    def jacobian(self, y) -> np.ndarray:
        """Residual at y, as :meth:`residual`; J(y) goes into ``M[:-1]``."""
        self._y[:] = y
        self._call_rj()
        self.M[:-1] = self._jt.T
        return self._r_jac


def _factor(M: np.ndarray):
    """LU of M (LAPACK dgetrf) as (lu, piv, pivot ratio); lu None if singular or non-finite.

    Same singularity test as :func:`_lu_solve` (pivot ratio <= ``_RCOND_MIN``; NaN fails it).
    """
    lu, piv, info = _getrf(M)
    if info > 0:
        return None, None, 0.0
    u = np.abs(lu.diagonal())
    umax = u.max()
    ratio = float(u.min() / umax) if umax > 0 else 0.0
    if not ratio > _RCOND_MIN:
        return None, None, ratio
    return lu, piv, ratio


class _Corrected(NamedTuple):
    """Outcome of :func:`_chord_correct`."""

    y: np.ndarray                # last iterate
    hist: tuple                  # residual 2-norm at every iterate, the predictor first
    iters: int                   # corrections taken
    status: str                  # as HopfPoint.status
    message: str
    lu: np.ndarray | None        # LU factors of [J(y_lu); wt^T] last used (None: singular)
    piv: np.ndarray | None
    y_lu: np.ndarray             # where that Jacobian was evaluated
    refreshes: int               # Jacobian evaluations after the predictor's


def _chord_correct(bs: _Bordered, y_pred, y_base, wt, h, tol, max_iter,
                   diverge=1e3) -> _Corrected:
    """Chord (Shamanskii) corrector of a pseudo-arclength step.

    Solves R(y) = 0, wt.(y - y_base) = h from the predictor ``y_pred``. The bordered
    matrix [J; wt^T] is evaluated and factorised at the predictor and reused: an iteration
    costs one residual-only evaluation and one back-substitution (dgetrs). The Jacobian and
    its LU are refreshed at the current iterate when the residual does not contract by
    ``_CHORD_RATIO``, or when at the observed rate the remaining iterations cannot reach
    ``tol``; after a refresh the iteration is a Newton step. Convergence is tested on the
    true residual 2-norm of the full bordered system (R and the arclength row), never on the
    update size, with :func:`_newton`'s guards: halving a step only when it gives
    non-finite values, divergence by ``diverge``, stagnation at round-off, "singular" for a
    singular (or non-finite) bordered Jacobian at the predictor or a refresh.
    ``iters`` counts the corrections (back-substitutions), bounded by ``max_iter``.
    """
    M = bs.M
    y = y_lu = y_pred
    r = bs.jacobian(y)
    M[-1] = wt
    target = float(wt @ y_base) + h          # the arclength row is wt.y - target
    g = float(wt @ y) - target
    res = math.sqrt(float(r @ r) + g * g)
    if not math.isfinite(res):
        return _Corrected(y, (float("inf"),), 0, "not-converged",
                          "non-finite residual at the predictor", None, None, y_lu, 0)
    hist = [res]
    lu, piv, rcond = _factor(M)
    if lu is None:
        return _Corrected(y, tuple(hist), 0, "singular", f"augmented Jacobian singular at "
                          f"iteration 0 (LU pivot ratio {rcond:.2g})", None, None, y_lu, 0)
    rhs = np.empty(bs.N)
    refreshes = 0
    it = 0
    while True:
        if res <= tol:
            return _Corrected(y, tuple(hist), it, "converged",
                              f"converged in {it} iterations ({refreshes} Jacobian refreshes), "
                              f"residual {res:.3g} <= tol {tol:.3g}", lu, piv, y_lu, refreshes)
        if it == max_iter:
            break
        rhs[:-1] = r
        rhs[-1] = g
        d, _info = _getrs(lu, piv, rhs)
        dd = float(d @ d)
        if not math.isfinite(dd):
            return _Corrected(y, tuple(hist), it, "singular", f"non-finite correction at "
                              f"iteration {it}", lu, piv, y_lu, refreshes)
        step = 1.0
        for _ in range(12):
            y_try = y - d if step == 1.0 else y - step * d
            r = bs.residual(y_try)
            g = float(wt @ y_try) - target
            res_try = math.sqrt(float(r @ r) + g * g)
            if math.isfinite(res_try):
                break
            step *= 0.5
        else:
            return _Corrected(y, tuple(hist), it, "not-converged", f"non-finite residual "
                              f"along the corrector step at iteration {it}", lu, piv, y_lu,
                              refreshes)
        y = y_try
        it += 1
        hist.append(res_try)
        if res_try > diverge * max(hist[0], tol):
            return _Corrected(y, tuple(hist), it, "not-converged", f"corrector diverged "
                              f"(residual {res_try:.3g} at iteration {it})", lu, piv, y_lu,
                              refreshes)
        if res_try > tol and step * math.sqrt(dd) <= 4 * EPS * (1 + math.sqrt(float(y @ y))):
            return _Corrected(y, tuple(hist), it, "not-converged", f"corrector stagnated at "
                              f"residual {res_try:.3g} > tol {tol:.3g} (round-off floor?)",
                              lu, piv, y_lu, refreshes)
        rate, res = res_try / res, res_try
        if res > tol and it < max_iter and (
                rate > _CHORD_RATIO
                or math.log(tol / res) / math.log(rate) > max_iter - it):
            r = bs.jacobian(y)
            M[-1] = wt
            g = float(wt @ y) - target
            lu, piv, rcond = _factor(M)
            if lu is None:
                return _Corrected(y, tuple(hist), it, "singular", f"augmented Jacobian "
                                  f"singular at iteration {it} (LU pivot ratio {rcond:.2g})",
                                  None, None, y, refreshes)
            y_lu = y
            refreshes += 1
    return _Corrected(y, tuple(hist), max_iter, "not-converged",
                      f"no convergence in {max_iter} iterations (residual {res:.3g} > tol "
                      f"{tol:.3g})", lu, piv, y_lu, refreshes)


def _bordered_tangent(lu, piv, wnorm, N):
    """Unit (W-norm) solution of [J; w^T] t = e_N from LU factors, or None (non-finite/zero)."""
    e = np.zeros(N)
    e[-1] = 1.0
    t, info = _getrs(lu, piv, e)
    nt = wnorm(t) if info == 0 else float("nan")
    if not (nt > 0 and math.isfinite(nt)):
        return None
    return t / nt


def continue_hopf(problem: HopfProblem, start: HopfPoint, free: Sequence[str],
                  bounds: Mapping | None = None, *, step: float = 0.05,
                  max_step: float | None = None, min_step: float | None = None,
                  max_steps: int = 500, stop: Callable | None = None, direction: int = 1,
                  tol: float = 1e-11, max_corrector: int = 8, stop_tol: float = 1e-9,
                  eigenvalues: bool = False) -> HopfCurve:
    """Continue a curve of Hopf points in two named parameters by pseudo-arclength.

    The unknowns are y = (x, v_re, v_im, omega, p1, p2); the 3n + 2 augmented equations
    define a curve. Arclength is measured on (x, omega, p1, p2) (the eigenvector, whose scale
    is fixed by the normalisation, is left out). A step from y_k with unit tangent t:

    * predictor y_k + h t + (h^2 / 2) kappa, kappa = (t - t_prev) / h_prev the tangent's
      turning rate over the last step (none on the first step and after a change of the
      normalisation vector c). It only sets the corrector's starting point: the point is
      defined by the augmented system and the hyperplane (W t).(y - y_k) = h.
    * chord (Shamanskii) corrector on that bordered system (:func:`_chord_correct`): the
      bordered Jacobian [J; (W t)^T] is evaluated and factorised once, at the predictor;
      an iteration costs a residual-only evaluation and a back-substitution; J is
      re-evaluated and refactorised at the current iterate only when the residual contracts
      by less than 4 per iteration, or too slowly to reach ``tol`` within ``max_corrector``.
      Convergence is tested on the true residual 2-norm of the full bordered system: every
      accepted point satisfies it to ``tol``.
    * tangent at the new point from the corrector's last factorisation,
      [J(y_lu); (W t)^T] t_new = e_N, y_lu the predictor or the last refresh point (the
      chord tangent: no extra evaluation; its error, O(|y_new - y_lu|), only steers the
      next predictor and the turn test). Where the sign of its p1 component is in doubt (a
      sign change, or a component within ``_FOLD_SAFETY`` times an error estimate, turning
      rate times |y_new - y_lu|) the exact tangent at y_new replaces it, so the fold test
      compares exact signs.

    Exact tangents (J evaluated at the point) are used at the start (a null vector of J by
    the bordered system with border e_p1, else e_p2, else by SVD, then refined with the
    border W t), after a change of c, on a bound, and in the fold location. Folds are
    located by the Illinois method on the exact tangent's p1 component, with Newton's
    corrector (:func:`_newton`) at each trial arclength; bound points by Newton's method
    in the other free parameter with the bounded one fixed on the bound, from the quadratic
    arc through the step's end points; both to ``tol``.

    The step is halved when the corrector fails or the tangent turns by more than ~37
    degrees, and grown by 1.5 (up to ``max_step``) after a corrector that converged in <= 4
    iterations without a Jacobian refresh (a predictor well inside the chord method's fast
    contraction range, where Newton's method needs <= 3 iterations).

    Parameters
    ----------
    problem : the problem.
    start : a converged HopfPoint of ``problem`` (e.g. from :func:`locate_hopf`).
    free : the two parameter names (p1, p2); folds are reported in p1.
    bounds : {name: (lo, hi)} for either free parameter; the curve stops on the first bound
        it meets, with the end point located exactly on it ("bound" event).
    step, max_step, min_step : initial, largest (default 4 step) and smallest (default
        step / 1024) arclength step.
    max_steps : limit on accepted steps.
    stop : optional predicate point -> str | None, called on every new point; a string
        stops the curve at the (bisected, to ``stop_tol`` in arclength) last point where it
        returns None, reported as a "stop" event with that string.
    direction : +1 or -1: the sign of the initial tangent component in p1 (in p2 if the
        start is a fold in p1).
    tol : corrector tolerance on the residual 2-norm.
    max_corrector : corrector iteration limit (corrections per step, chord or Newton).
    stop_tol : arclength resolution of a "stop" event.
    eigenvalues : compute the pencil's eigenvalues at every point (one eigensolve each).
    """
    (f1, f2), free_idx = _free_indices(problem, free, 2)
    if not isinstance(start, HopfPoint):
        raise ValueError("`start` must be a HopfPoint")
    if start.status != "converged":
        raise ValueError(f"`start` is not converged (status {start.status!r})")
    if direction not in (1, -1):
        raise ValueError("`direction` must be +1 or -1")
    if not (step > 0 and np.isfinite(step)):
        raise ValueError("`step` must be finite and > 0")
    max_step = 4 * step if max_step is None else float(max_step)
    min_step = step / 1024 if min_step is None else float(min_step)
    if not (0 < min_step <= step <= max_step):
        raise ValueError("need 0 < `min_step` <= `step` <= `max_step`")
    if int(max_steps) < 1:
        raise ValueError("`max_steps` must be >= 1")
    p_fixed = problem.parameter_vector(start.parameters)
    box = {}
    for name, rng in (bounds or {}).items():
        if name not in problem._index:
            raise ValueError(f"unknown parameter `{name}` in `bounds`; "
                             f"the problem has {_ticks(problem.names)}")
        if name not in (f1, f2):
            raise ValueError(f"`bounds` names `{name}`, which is not free ({_ticks((f1, f2))})")
        try:
            lo, hi = rng
        except (TypeError, ValueError):
            raise ValueError(f"bounds of `{name}` must be a pair (lo, hi)") from None
        box[name] = _check_range(name, lo, hi)
        val = start.parameters[name]
        if not box[name][0] <= val <= box[name][1]:
            raise ValueError(f"start value {name} = {val} is outside its bounds {box[name]}")

    n = problem.n
    N = 3 * n + 3
    ip = {f1: 3 * n + 1, f2: 3 * n + 2}
    i1 = ip[f1]
    box_idx = [(ip[nm], lo, hi) for nm, (lo, hi) in box.items()]
    W = np.ones(N)
    W[n:3 * n] = 0.0
    resjac = problem._aug(free_idx)

    def wdot(a, b):
        return float((W * a) @ b)

    def wnorm(a):
        return math.sqrt(max(wdot(a, a), 0.0))

    def norm_c(y):
        v = y[n:2 * n] + 1j * y[2 * n:3 * n]
        v = v / np.linalg.norm(v)
        y = y.copy()
        y[n:2 * n], y[2 * n:3 * n] = v.real, v.imag
        return y, np.concatenate([v.real, v.imag])

    def tangent(y, t_prev, fresh=True):
        """Exact unit (W-norm) tangent at y oriented like t_prev.

        With t_prev None (the start): a null vector of J, from the bordered system with the
        border e_p1 (nonsingular when the tangent has a p1 component, e.g. at a point located
        in p2), else e_p2, else by SVD; its orientation is arbitrary. ``fresh=False`` reuses
        the Jacobian in ``bs.M`` (already evaluated at y).
        """
        if fresh:
            bs.jacobian(y)
        if t_prev is not None:
            bs.M[-1] = W * t_prev
            lu, piv, _rc = _factor(bs.M)
            return None if lu is None else _bordered_tangent(lu, piv, wnorm, N)
        for k in (ip[f1], ip[f2]):
            bs.M[-1] = 0.0
            bs.M[-1, k] = 1.0
            lu, piv, _rc = _factor(bs.M)
            t = None if lu is None else _bordered_tangent(lu, piv, wnorm, N)
            if t is not None:
                return t
        t, _s = _null_vector(bs.M[:-1])
        t = t.real
        nt = wnorm(t)
        return None if nt == 0 else t / nt

    def newton_correct(y_base, t, h):
        """Newton's corrector (exact Jacobian at every iterate), for the fold location."""
        y_pred = y_base + h * t
        wt = W * t

        def rj(yy):
            r, J = resjac(yy, p_fixed, c)
            return np.append(r, np.dot(wt, yy - y_base) - h), np.vstack([J, wt])

        return _newton(rj, y_pred, tol, max_corrector, diverge=1e3)

    def exact_tangent_from(J_ext):
        """Unit tangent from the bordered Jacobian [J(y); (W t_prev)^T] at a Newton point."""
        rhs = np.zeros(N)
        rhs[-1] = 1.0
        t, _rc = _lu_solve(J_ext, rhs)
        nt = 0.0 if t is None else wnorm(t)
        return None if nt == 0 else t / nt

    base_params = dict(zip(problem.names, (float(v) for v in p_fixed)))

    def point(y, hist, iters, msg=""):
        params = dict(base_params)
        params[f1], params[f2] = float(y[ip[f1]]), float(y[ip[f2]])
        x = y[:n].copy()
        eigs = None
        if eigenvalues:
            eigs = problem.eigenvalues(x, _full_params(p_fixed, free_idx, y, n))
        return HopfPoint(parameters=params, free=(f1, f2), omega=float(y[3 * n]),
                         eigenvector=_canonical(y[n:2 * n] + 1j * y[2 * n:3 * n]), x=x,
                         residual=float(hist[-1]), residual_history=tuple(hist),
                         iterations=iters, status="converged", message=msg,
                         eigenvalues=eigs, crossing_rate=None)

    def outcome(status, message):
        return HopfCurve(free=(f1, f2), points=tuple(points), events=tuple(events),
                         status=status, message=message)

    v0 = start.eigenvector
    y = np.concatenate([start.x, v0.real, v0.imag, [start.omega],
                        [start.parameters[f1]], [start.parameters[f2]]])
    y, c = norm_c(y)
    bs = _Bordered(resjac, p_fixed, c)
    points = [point(y, (start.residual,), 0, "start")]
    events: list = []
    t = tangent(y, None)
    if t is None or not np.all(np.isfinite(t)):
        return outcome("singular", "no tangent at the start point")
    # the start must be a regular point: the bordered system must be nonsingular
    t = tangent(y, t, fresh=False)
    if t is None:
        return outcome("singular", "singular augmented Jacobian at the start (a branch point "
                                   "or a degenerate Hopf point)")
    lead = ip[f1] if abs(t[ip[f1]]) > 1e-8 else ip[f2]
    if np.sign(t[lead]) != direction:
        t = -t
    if stop is not None:
        why = stop(points[0])
        if why:
            events.append(HopfCurveEvent("stop", 0, points[0], None, str(why)))
            return outcome("stopped", f"stop predicate fired at the start: {why}")

    y_start, t_start = y.copy(), t.copy()
    wt_start = W * t_start
    h = float(step)
    accepted = 0
    cos_max = 0.8

    def locate_bound(y_in, y_out, t_in, t_out, h_io):
        """Point on the first bound crossed between y_in (inside) and y_out (outside).

        Newton's method in the other free parameter (the bounded one fixed on the bound),
        from the quadratic arc through y_in with tangents t_in, t_out at arclength 0, h_io.
        """
        best = None
        for name, (lo, hi) in box.items():
            a, b = y_in[ip[name]], y_out[ip[name]]
            for edge in (lo, hi):
                if (a - edge) * (b - edge) <= 0 and b != a and (b < lo or b > hi):
                    s = (edge - a) / (b - a)
                    if best is None or s < best[0]:
                        best = (s, name, edge)
        s, name, edge = best
        other = f2 if name == f1 else f1
        k = ip[name]
        kappa = (t_out - t_in) / h_io
        s *= h_io                     # arclength of the chord's crossing; one Newton step on
        a_s = t_in[k] + s * kappa[k]  # the arc's k-component for the arc's own crossing
        if a_s != 0:
            s_arc = s - (y_in[k] + s * t_in[k] + 0.5 * s * s * kappa[k] - edge) / a_s
            if 0 <= s_arc <= 2 * h_io:
                s = s_arc
        yg = y_in + s * t_in + (0.5 * s * s) * kappa
        p_b = p_fixed.copy()
        p_b[problem._index[name]] = edge
        one = problem._aug((problem._index[other],))
        keep = [i for i in range(N) if i != ip[name]]
        y1, hist, it, st, msg, _J = _newton(lambda yy: one(yy, p_b, c), yg[keep], tol, 30)
        yb = np.empty(N)
        yb[keep] = y1
        yb[ip[name]] = edge
        return yb, hist, it, st, msg, name, edge

    def locate_fold(y0, t0, h0, g0, g1, fallback):
        """Zero of the tangent's p1 component in arclength s in (0, h0): Illinois method."""
        a_s, b_s, ga, gb = 0.0, h0, g0, g1
        yf, fh, fit, tf = fallback
        side = 0
        for _ in range(60):
            s = (a_s * gb - b_s * ga) / (gb - ga)
            ys, sh, sit, sst, _m, Jx = newton_correct(y0, t0, s)
            ts = exact_tangent_from(Jx) if sst == "converged" else None
            if ts is None:
                break
            yf, fh, fit, tf = ys, sh, sit, ts
            gs = ts[i1]
            if abs(gs) <= 1e-13 or (b_s - a_s) <= 1e-15 * max(1.0, h0):
                break
            if np.sign(gs) == np.sign(ga):
                a_s, ga = s, gs
                if side == -1:
                    gb *= 0.5
                side = -1
            else:
                b_s, gb = s, gs
                if side == 1:
                    ga *= 0.5
                side = 1
        return point(yf, fh, fit, f"fold in {f1} (tangent component {tf[i1]:.2g})")

    kappa = None          # (t_k - t_{k-1}) / h_{k-1}: curvature of the last step
    while accepted < int(max_steps):
        wt = W * t
        y_pred = y + h * t if kappa is None else y + h * t + (0.5 * h * h) * kappa
        cr = _chord_correct(bs, y_pred, y, wt, h, tol, max_corrector)
        y_new, hist, it, st, msg = cr.y, cr.hist, cr.iters, cr.status, cr.message
        ok = st == "converged" and wnorm(y_new - (y + h * t)) <= 2 * h
        t_new = _bordered_tangent(cr.lu, cr.piv, wnorm, N) if ok else None
        if t_new is not None:
            # exact tangent where the chord tangent's p1 sign is in doubt (fold test)
            g0, g1 = t[i1], t_new[i1]
            err = _FOLD_SAFETY * wnorm(t_new - t) / h * wnorm(y_new - cr.y_lu)
            if (g0 > 0) != (g1 > 0) or abs(g1) <= err:
                t_new = tangent(y_new, t)
        if ok and (t_new is None or wdot(t, t_new) < cos_max):
            ok = False
        if not ok:
            h *= 0.5
            if h < min_step:
                return outcome("step-too-small",
                               f"corrector failed at the minimum step {min_step:.3g} after "
                               f"{accepted} steps ({msg})")
            continue
        accepted += 1
        h_eff = h

        # ends of the requested ranges: replace the step's end by the point on the bound
        hit = None
        if any(not lo <= y_new[k] <= hi for k, lo, hi in box_idx):
            yb, bh, bit, bst, bmsg, name, edge = locate_bound(y, y_new, t, t_new, h)
            side = "upper" if edge == box[name][1] else "lower"
            tb = tangent(yb, t) if bst == "converged" else None
            if tb is None:
                events.append(HopfCurveEvent("bound", len(points) - 1, points[-1], name,
                                             f"{side} bound {name} = {edge:g} crossed, but "
                                             f"the point on it was not located ({bmsg}); "
                                             f"the last point inside is reported"))
                return outcome("bound", f"crossed the {side} bound of `{name}` after "
                                        f"{accepted} steps")
            y_new, hist, it, t_new = yb, bh, bit, tb
            h_eff = wdot(t, yb - y)
            hit = (name, edge, side)

        kappa_step = (t_new - t) / h_eff if h_eff > 0 else np.zeros(N)
        pt = point(y_new, hist, it, "" if hit is None else
                   f"on the {hit[2]} bound {hit[0]} = {hit[1]:g}")
        if stop is not None:
            why = stop(pt)
            if why:
                s_lo, s_hi, inside, outside, why_last = 0.0, h_eff, None, pt, str(why)
                while s_hi - s_lo > stop_tol:
                    s = 0.5 * (s_lo + s_hi)
                    cs = _chord_correct(bs, y + s * t + (0.5 * s * s) * kappa_step, y, wt, s,
                                        tol, max_corrector)
                    if cs.status != "converged":
                        break
                    ps_ = point(cs.y, cs.hist, cs.iters)
                    w_ = stop(ps_)
                    if w_:
                        s_hi, outside, why_last = s, ps_, str(w_)
                    else:
                        s_lo, inside = s, ps_
                if inside is not None:
                    points.append(inside)
                events.append(HopfCurveEvent("stop", len(points) - 1, points[-1], None,
                                             why_last, outside=outside))
                return outcome("stopped", f"stop predicate fired after {accepted} steps: "
                                          f"{why_last}")

        # fold in p1: sign change of the tangent's p1 component
        g0, g1 = t[i1], t_new[i1]
        if g0 != 0 and g1 != 0 and np.sign(g0) != np.sign(g1):
            fp = locate_fold(y, t, h_eff, g0, g1, (y_new, hist, it, t_new))
            points.append(fp)
            events.append(HopfCurveEvent(
                "fold", len(points) - 1, fp, f1,
                f"fold of the Hopf curve in `{f1}` at {f1} = {fp.parameters[f1]:.12g}, "
                f"{f2} = {fp.parameters[f2]:.12g}"))

        if hit is not None:
            name, edge, side = hit
            points.append(pt)
            events.append(HopfCurveEvent("bound", len(points) - 1, pt, name,
                                         f"{side} bound {name} = {edge:g} reached"))
            return outcome("bound", f"reached the {side} bound of `{name}` ({edge:g}) after "
                                    f"{accepted} steps")
        points.append(pt)
        # closed curve: back at the start, having passed its normal plane
        if accepted >= 3 and wnorm(y_new - y_start) <= h \
                and float(wt_start @ (y_start - y)) > 0 >= float(wt_start @ (y_start - y_new)):
            return outcome("closed", f"the curve closed on its start after {accepted} steps")

        y, t, kappa = y_new, t_new, kappa_step
        vr, vi = y[n:2 * n], y[2 * n:3 * n]
        if float(vr @ vr + vi @ vi) > 4.0:
            y, c = norm_c(y)
            bs.set_c(c)
            t2 = tangent(y, t)
            if t2 is None:
                return outcome("singular", f"singular augmented Jacobian after {accepted} steps")
            t, kappa = t2, None       # the eigenvector's scale changed: a linear predictor
        if it <= 4 and cr.refreshes == 0:
            h = min(1.5 * h, max_step)
    return outcome("max-steps", f"stopped after max_steps = {max_steps} steps")
