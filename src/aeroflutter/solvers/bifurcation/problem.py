"""Hopf problems: parameter-dependent equilibria given by CasADi expressions.

Generic, with no model-specific code. A problem is a set of CasADi expressions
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
"""
from __future__ import annotations

import copy
import functools
from typing import Mapping

import casadi as ca
import numpy as np

from ...casadi_buffers import BatchedFunction, BufferedFunction
from ...errors import backticked as _ticks  # (the name location and continuation import)
from ...kernels import check_kernel, is_compiled, kernel_function
from ...newton_driver import chord_driver, newton_driver
from ._linalg import _pencil_eig


class _Evaluator(BufferedFunction):
    """(y, p, c) -> (r, J) of the augmented system as NumPy arrays (buffer interface).

    Off the ``vm`` path a square system's kernel (one free parameter: as many equations as
    unknowns) is the CasADi function inside the library of its compiled Newton driver
    (:mod:`aeroflutter.newton_driver`, :attr:`driver`; the library holds the whole generated
    code of the function): one compilation serves both. Where the driver cannot be had
    (``kernel="auto"``, after its notice) and for the curve's system (two free parameters,
    continued by :func:`~.continuation.continue_hopf`, no Newton driver) the kernel is compiled on its own, or
    the virtual machine runs it (:func:`~aeroflutter.kernels.kernel_function`).
    """

    driver = None

    def _kernel(self) -> ca.Function:
        # a square system not compiled already (an external has no C of its own to drive)
        if self.kernel != "vm" and self.source.nnz_out(0) == self.source.nnz_in(0) \
                and not is_compiled(self.source):
            self.driver = newton_driver(self.source, self.kernel)
            fun = self.driver.function() if self.driver is not None else None
            if fun is not None:
                return fun
            self.driver = None
        return kernel_function(self.source, self.kernel)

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
    kernel : "compiled", "vm" or "auto" (None: ``$AEROFLUTTER_KERNEL``, default auto)
        The path of every function evaluated numerically (:mod:`aeroflutter.kernels`).
    """

    def __init__(self, x, lam, F, A=None, B=None, G=None, *, names=None, name="hopf",
                 function_options: Mapping | None = None, data=None, data_values=None,
                 kernel=None):
        self.kernel = check_kernel(kernel)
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
            ["x", "p"], ["F", "A", "B"]), self.kernel)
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
            ["x", "p", "ur", "ui", "dx", "dp"], ["dAur", "dAui", "dBur", "dBui"]), self.kernel)
        self._jac_F_p = BufferedFunction(ca.Function(
            f"{name}_jac_F_p", [x, lam], [ca.densify(ca.jacobian(F, named))], ["x", "p"],
            ["jac_F_p"]), self.kernel)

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
                      data_values=None, kernel=None):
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
                   data_values=data_values, kernel=kernel)

    # -- numeric access ------------------------------------------------------------------------
    def parameter_vector(self, values: Mapping) -> np.ndarray:
        """(m + k,) input vector of the compiled functions: the m named parameters in
        ``names`` order from a complete {name: value} mapping, then the k data values."""
        if not isinstance(values, Mapping):
            raise ValueError("parameter values must be a mapping {name: value}")
        try:
            # as many keys as names and every name found: no other key
            p = np.array([float(values[k]) for k in self.names]) \
                if len(values) == len(self.names) else None
        except KeyError:
            p = None
        if p is None:
            unknown = [k for k in values if k not in self._index]
            if unknown:
                raise ValueError(f"unknown parameter(s) {_ticks(unknown)}; "
                                 f"the problem has {_ticks(self.names)}")
            missing = [k for k in self.names if k not in values]
            raise ValueError(f"missing value(s) for {_ticks(missing)} (no defaults)")
        if not np.isfinite(p).all():
            bad = [k for k, v in zip(self.names, p) if not np.isfinite(v)]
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
        if not np.isfinite(x0).all():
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
        resjac = _Evaluator(fun, self.kernel)
        # the residual alone, for the chord corrector of continue_hopf (built on first use):
        # the function as built, and on the kernel path
        resjac.residual_source = functools.cache(lambda: self._function(
            f"{self.name}_aug_r", [y, pf, c], [R], ["y", "p", "c"], ["r"]))
        resjac.residual_function = functools.cache(
            lambda: kernel_function(resjac.residual_source(), self.kernel))
        # the same with J sparse, for the chord corrector on CasADi's virtual machine (its
        # structural zeros cost virtual-machine instructions when dense)
        resjac.sparse_function = functools.cache(lambda: self._function(
            f"{self.name}_aug_sj", [y, pf, c], [R, ca.jacobian(R, y)], ["y", "p", "c"],
            ["r", "jac_r_y"]))
        self._aug_cache[free_idx] = resjac
        return resjac

    def _aug_newton(self, free_idx: tuple):
        """The compiled Newton driver of :meth:`_aug` (:mod:`aeroflutter.newton_driver`), or
        None where :meth:`_aug` runs on CasADi's virtual machine or (``kernel="auto"``, after
        a notice) the driver cannot be built; built on first use, shared with :meth:`bind`."""
        key = (free_idx, "newton")
        if key not in self._aug_cache:
            resjac = self._aug(free_idx)
            resjac.fun                          # the kernel and its driver, built together
            self._aug_cache[key] = resjac.driver
        return self._aug_cache[key]

    def _aug_chord(self, free_idx: tuple):
        """The compiled chord driver (:func:`aeroflutter.newton_driver.chord_driver`) of the
        curve's system :meth:`_aug` (two free parameters) and its residual, for
        :func:`~.continuation.continue_hopf`; None on CasADi's virtual machine or where
        (``kernel="auto"``, after a notice) it cannot be built; built on first use."""
        key = (free_idx, "chord")
        if key not in self._aug_cache:
            resjac = self._aug(free_idx)
            self._aug_cache[key] = chord_driver(resjac.source, resjac.residual_source(),
                                                self.kernel)
        return self._aug_cache[key]

    def _aug_map(self, free_idx: tuple) -> BatchedFunction:
        """:meth:`_aug` at many columns of (y, p, c) per call (:class:`BatchedFunction`: the
        map loops over the compiled function; its outputs are reused by its next call)."""
        key = (free_idx, "map")
        if key not in self._aug_cache:
            self._aug_cache[key] = BatchedFunction(self._aug(free_idx).fun, self.kernel)
        return self._aug_cache[key]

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
