"""Model B (``lb16``) fixed-point branch in named parameters and its Hopf problem.

Posed for the generic Hopf core :mod:`aeroflutter.solvers.bifurcation` (spec
``docs/readings/lb16.md``, section "Regions, Jacobians and Hopf points").

:class:`LB16Hopf` builds a :class:`~aeroflutter.solvers.bifurcation.HopfProblem` whose parameter
vector ``lam`` holds **named** structural and flow parameters (:data:`NAMED_PARAMETERS`);
the generated parameter vector ``p`` (29 entries) is assembled from them symbolically, so
every derivative the Newton solver and the first Lyapunov coefficient use is exact
(CasADi AD through the generated functions). The model's other numbers (Table 1 row,
numeric readings) enter the compiled functions as data inputs, so the functions depend
on the readings only and are built once per process (:class:`_Structure`).

- Under the default U* tie of spec item 16 (``u_star="tied"``) the named parameter is the
  plunge reduced speed ``U_xi`` and U* = omega_bar U_xi follows omega_bar symbolically
  (the plunge frequency is held fixed when omega_bar moves). With ``u_star="fixed"`` the
  named parameter is ``U_star`` itself and does not follow omega_bar.
- The calculation point r follows ``a_h`` symbolically (r = 2 x_ac - 1 - a_h under
  ``calc_point="derived"``, its negative under "printed"; the same function as the
  runtime, :func:`~aeroflutter.models.lb16.parameters.calculation_point`).
- The Mach number M is **not** a continuation parameter: the Table 1 row is a piecewise
  linear interpolation in M (not differentiable at the columns), and alpha_1, C_N1 and the
  default U_xi = 3.8 M/0.3 follow from it at run time. The row and the numeric readings
  (alpha_1, C_N1, eta, tau_v, Tf_factor, Tv_factor) enter as numbers fixed at the model's
  M. To move M, build a new model.
- Every discrete switch (the f10 and f12 branches, the vortex time constants and the x_hat
  rule) is frozen at a fixed point's values, so the problem is smooth. The full system
  x' = f_f(x, x') is posed with :meth:`HopfProblem.from_implicit` (f_f is affine in x', so
  the explicit field G used for l1 is exact); the simplified one as x' = f_s(x).

The x_hat tie (spec item 11): x10 = x12 exactly at every fixed point, so the live model is
not smooth there; the frozen x_hat switch selects one one-sided Jacobian (x_hat = x12 under
the default reading). Eigenvalues, Hopf points and l1 describe that frozen-branch system,
and the tie switch (``xhat_x10``) is excluded when the live switch state is compared with the frozen
one (it is at its tie at every fixed point).

Time is the nondimensional S = V t / b; eigenvalues and omega are in 1/S.
"""
from __future__ import annotations

import bisect
import math
import threading
from dataclasses import dataclass, field
from types import SimpleNamespace

import casadi as ca
import numpy as np
import scipy.linalg

from ...casadi_buffers import BatchedFunction, BufferedFunction
from ...errors import backticked
from ...kernels import check_kernel, kernel_function
from ...solvers.bifurcation import HopfProblem
from .fixed_points import (default_bracket_deg, margins, nearest, newton_converged, newton_expr,
                           region)
from .layout import N_STATES, PARAMETER, S_F10, S_F12, S_VORTEX, S_XHAT, SWITCH, X9, X13
from .model import LB16
from .parameters import LBParameters, calculation_point

SYSTEMS = ("full", "simplified")
#: how U* is treated: "tied" (U* = omega_bar U_xi, spec item 16) or "fixed"
U_STAR_MODES = ("tied", "fixed")
#: the named parameters of the Hopf problem, in ``lam`` order, under each U* mode
NAMED_PARAMETERS = {
    "tied": ("theta0", "omega_bar", "mu", "U_xi", "x_theta", "r_theta", "a_h", "zeta_xi",
             "zeta_theta", "c", "a_sound"),
    "fixed": ("theta0", "omega_bar", "mu", "U_star", "x_theta", "r_theta", "a_h", "zeta_xi",
              "zeta_theta", "c", "a_sound"),
}
#: units of the named parameters
PARAMETER_UNITS = {"theta0": "rad", "omega_bar": "1", "mu": "1", "U_xi": "1", "U_star": "1",
                   "x_theta": "semichords", "r_theta": "semichords", "a_h": "semichords",
                   "zeta_xi": "1", "zeta_theta": "1", "c": "m", "a_sound": "m/s", "ln_mu": "1"}
#: the switches compared with the frozen state (all but the x_hat rule ``xhat_x10``, which
#: sits at its tie x10 = x12 at every fixed point: spec item 11), positions in s
REGION_SWITCHES = tuple(i for i in sorted(SWITCH.values()) if i != S_XHAT)
#: name of the discontinuity surface of each switch (position in s -> name)
BOUNDARY_NAMES = {
    S_F10: "separation branch |x9| = CN_alpha alpha_1 (f10)",
    S_F12: "stall |x13| = alpha_1",
    S_VORTEX: "vortex |x9| = C_N1",
}
#: order in which changed switches are named and located (stall, vortex, separation)
_BOUNDARY_ORDER = (S_F12, S_VORTEX, S_F10)
#: samples of eq. (22) over the theta bracket (0.05 deg spacing over 60 deg)
_ROOT_SAMPLES = 1201
#: half-width [deg] and samples (0.05 deg spacing) of the local window used when tracking
_WINDOW_DEG = 1.0
_WINDOW_SAMPLES = 41
_NOT_CONTINUATION = {
    "M": "the Mach number sets the Table 1 row (linear interpolation in M, not "
         "differentiable at the columns), alpha_1, C_N1 and the default U_xi = 3.8 M/0.3; it "
         "is numeric here: build a model at another M instead",
}


def _check_system(system) -> str:
    if system not in SYSTEMS:
        raise ValueError(f"`system` must be one of {', '.join(SYSTEMS)}, got {system!r}")
    return system


def _as_model(model_or_params, options=None, kernel=None) -> LB16:
    """The LB16 model; ``kernel`` (when given) replaces the model's kernel path."""
    if isinstance(model_or_params, LB16):
        if options is not None and options != model_or_params.options:
            raise ValueError("give `options` only with LBParameters (the model has its own)")
        if kernel is not None and check_kernel(kernel) != model_or_params.kernel:
            return LB16(model_or_params.params, model_or_params.options, kernel=kernel)
        return model_or_params
    if isinstance(model_or_params, LBParameters):
        return LB16(model_or_params, options, kernel=kernel)
    raise ValueError(f"expected an LB16 model or LBParameters, got "
                     f"{type(model_or_params).__name__}")


def _range(name, rng, *, positive=True, why="") -> tuple[float, float]:
    """(lo, hi) from ``rng``: finite, lo < hi, and lo > 0 when ``positive``; ValueError
    naming ``name`` otherwise (shared by the Hopf searches and the studies)."""
    try:
        lo, hi = (float(v) for v in rng)
    except (TypeError, ValueError):
        raise ValueError(f"`{name}` must be two numbers (lo, hi), got {rng!r}") from None
    if not (math.isfinite(lo) and math.isfinite(hi)):
        raise ValueError(f"`{name}` must be finite, got ({lo}, {hi})")
    if positive and lo <= 0:
        raise ValueError(f"`{name}` must have lo > 0{why}, got lo = {lo}")
    if not lo < hi:
        raise ValueError(f"`{name}` is empty or reversed: ({lo}, {hi}); need lo < hi")
    return lo, hi


def _mu_range(mu_range) -> tuple[float, float]:
    return _range("mu_range", mu_range, why=" (mu is a mass ratio)")


# ---------------------------------------------------------------------------------------------
# fixed points along a parameter
# ---------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class BranchPoint:
    """The tracked fixed point at one set of named parameter values.

    Attributes
    ----------
    values : {name: value} of the named parameters [see :data:`PARAMETER_UNITS`].
    theta : equilibrium pitch (root of eq. 22) [rad].
    x : fixed-point state [state units].
    switches : live switch values at x (1 true, 0 false; generated ``SWITCHES``).
    region : 1, 2, 3 (seed 001, Fig. 11) or 4 (|x9| < C_N1 with |x13| > alpha_1).
    x9_minus_CN1 : |x9| - C_N1 [1]; x13_minus_alpha1 : |x13| - alpha_1 [rad].
    roots : number of roots of eq. (22) found in the window searched (the local tracking
        window or the whole bracket; see :meth:`LB16Hopf.fixed_point`).
    p : the generated parameter vector at ``values``.
    """

    values: dict
    theta: float
    x: np.ndarray
    switches: np.ndarray
    region: int
    x9_minus_CN1: float
    x13_minus_alpha1: float
    roots: int
    p: np.ndarray = field(repr=False, default=None)

    @property
    def state(self) -> tuple:
        """The switch state compared across brackets (:data:`REGION_SWITCHES`)."""
        return tuple(int(self.switches[i]) for i in REGION_SWITCHES)


#: samples of the fast route's coarse scan of eq. (22) over the bracket (0.5 deg spacing)
_FAST_ROOT_SAMPLES = 121


class _Structure:
    """What :class:`LB16Hopf` compiles, once per (system, U* mode, mu variable, readings).

    The generated parameter vector p is an SX function of the named parameters ``lam`` and
    of the model's numeric entries ``data`` (every entry of p; the named ones and r are
    overridden), so every CasADi function built here serves any model with the same
    readings: a new parameter set costs no rebuild. Holds the symbolic p(lam, data), the
    Hopf problems per frozen switch state (bound to a model's data by :meth:`LB16Hopf.problem`)
    and the compiled fast fixed-point step of the ``fast`` route.
    """

    def __init__(self, model: LB16, system: str, u_star: str, mu_variable: str):
        self.system = system
        self.kernel = kernel = model.kernel
        self.names = tuple(mu_variable if n == "mu" else n for n in NAMED_PARAMETERS[u_star])
        self.o = ca.DM(np.asarray(model.o, float))
        self.fns = SimpleNamespace(rhs_full=model._rhs_full, rhs_simplified=model._rhs_simplified,
                                   rhs_explicit=model._rhs_explicit,
                                   residual=model.equilibrium.residual,
                                   state=model.equilibrium.state_fun, switches=model._switches)
        syms = [ca.SX.sym(n) for n in self.names]
        by = dict(zip(self.names, syms))
        data = ca.SX.sym("p_model", len(PARAMETER))
        entries = [data[i] for i in range(len(PARAMETER))]
        for n in self.names:
            if n in PARAMETER:
                entries[PARAMETER[n]] = by[n]
        if u_star == "tied":
            entries[PARAMETER["U_star"]] = by["omega_bar"] * by["U_xi"]
        if mu_variable == "ln_mu":
            entries[PARAMETER["mu"]] = ca.exp(by["ln_mu"])
        # r follows a_h through the runtime's own formula (spec item 2, calc_point reading)
        entries[PARAMETER["r"]] = calculation_point(SimpleNamespace(a_h=by["a_h"]),
                                                          model.options)
        self.lam_syms = syms
        self.lam = ca.vertcat(*syms)
        self.data = data
        self.p_expr = ca.vertcat(*entries)
        self.p_fun = BufferedFunction(ca.Function(
            "lb16_p_of_lam", [self.lam, data], [ca.densify(self.p_expr)], ["lam", "p_model"],
            ["p"]), kernel)
        self.switches_fun = BufferedFunction(model._switches, kernel)
        self._problems: dict = {}
        self._fast: dict = {}
        self._data0 = np.asarray(model.p, float)

    def problem(self, s: tuple) -> HopfProblem:
        """The unbound :class:`HopfProblem` with every switch frozen at ``s``."""
        if s not in self._problems:
            f = self.fns
            x = ca.SX.sym("x", N_STATES)
            tag = "".join(str(int(v)) for v in s)
            if self.system == "full":
                xd = ca.SX.sym("xdot", N_STATES)
                rhs = f.rhs_full(x=x, xdot=xd, p=self.p_expr, o=self.o, s=ca.DM(s))["f"]
                pr = HopfProblem.from_implicit(x, xd, list(self.lam_syms), rhs,
                                               names=self.names, name=f"lb16_full_{tag}",
                                               data=self.data, data_values=self._data0,
                                               kernel=self.kernel)
            else:
                rhs = f.rhs_simplified(x=x, p=self.p_expr, o=self.o, s=ca.DM(s))["f"]
                pr = HopfProblem(x, list(self.lam_syms), rhs, names=self.names,
                                 name=f"lb16_simplified_{tag}", data=self.data,
                                 data_values=self._data0, kernel=self.kernel)
            self._problems[s] = pr
        return self._problems[s]

    def fast_step(self, n: int | None = None) -> ca.Function:
        """The compiled fast fixed-point step, or its ``n``-point sweep (``mapaccum``), as
        a :class:`~aeroflutter.casadi_buffers.BufferedFunction` (NumPy in and out; the
        sweep takes ``lam`` and ``p_model`` with one column per point).

        (theta_guess, lam, p_model) -> (theta, R, last_step, p, x, s, J): Newton on eq. (22)
        from theta_guess (:func:`.fixed_points.newton_expr`); then the state, its live
        switches and the frozen Jacobian J (n x n, column-major in one column): of the
        generated explicit form for the full system (at a fixed point d/dx of
        (I - df/dx')^-1 f(x, 0) is exactly (I - df/dx')^-1 df/dx, the pencil's matrix), of
        f_s for the simplified one. The sweep chains the steps: each starts from the
        previous root (the accumulated theta), with lam given per column.
        """
        key = 1 if n is None else int(n)
        if key not in self._fast:
            if 1 not in self._fast:
                f = self.fns
                guess = ca.SX.sym("theta_guess")
                p = self.p_expr
                t, step = newton_expr(f.residual, guess, p, self.o)
                R, _dR = f.residual(t, p, self.o)
                x = f.state(t, p, self.o)
                self._root_fun = BufferedFunction(ca.Function(
                    "lb16_fast_root", [guess, self.lam, self.data],
                    [ca.densify(e) for e in (t, step, x)], ["theta_guess", "lam", "p_model"],
                    ["theta", "last_step", "x"], {"cse": True}), self.kernel)
                sw = f.switches(x, p, self.o)
                if self.system == "full":
                    J = f.rhs_explicit(x, p, self.o, sw)[1]
                else:
                    J = f.rhs_simplified(x, p, self.o, sw)[1]
                outs = [t, R, step, p, x, sw, ca.reshape(J, N_STATES ** 2, 1)]
                # compiled once; the sweeps and maps loop over the compiled step
                self._fast_fun = kernel_function(ca.Function(
                    "lb16_fast_fixed_point", [guess, self.lam, self.data],
                    [ca.densify(e) for e in outs], ["theta_guess", "lam", "p_model"],
                    ["theta", "R", "last_step", "p", "x", "s", "J"], {"cse": True}), self.kernel)
                self._fast[1] = BufferedFunction(self._fast_fun, self.kernel)
            if key != 1:
                self._fast[key] = BufferedFunction(self._fast_fun.mapaccum("lb16_fast_sweep",
                                                                           key), self.kernel)
        return self._fast[key]

    def state_maps(self) -> tuple[BatchedFunction, BatchedFunction]:
        """``p_fun`` (its data shared) and ``switches_fun`` (o shared) at many columns per
        call (each column evaluated as one call of the function: :meth:`LB16Hopf.at_states`)."""
        if "state" not in self._fast:
            self._fast["state"] = (
                BatchedFunction(self.p_fun.source, self.kernel, shared=[1]),
                BatchedFunction(self.switches_fun.source, self.kernel, shared=[2]))
        return self._fast["state"]

    def fast_root(self) -> BufferedFunction:
        """The fast step's root alone: (theta_guess, lam, p_model) -> (theta, last_step, x)
        (no switches, no Jacobian; for locating boundary events)."""
        self.fast_step()
        return self._root_fun

    def fast_map(self) -> BatchedFunction:
        """The compiled fast step at many independent points per call (one guess and one
        ``lam`` column each, ``p_model`` shared); its outputs are reused buffers (copy what
        is kept)."""
        if "map" not in self._fast:
            self.fast_step()
            self._fast["map"] = BatchedFunction(self._fast_fun, self.kernel, shared=[2])
        return self._fast["map"]


#: the structures of each reading, per thread: they hold buffered evaluators (state), so
#: threads never share one
_THREAD = threading.local()


def _structure(model: LB16, system: str, u_star: str, mu_variable: str) -> _Structure:
    """The cached :class:`_Structure` for ``model``'s readings (built on first use)."""
    key = (system, u_star, mu_variable, model.options, tuple(np.asarray(model.o, float)),
           model.kernel)
    structures = _THREAD.__dict__.setdefault("structures", {})
    if key not in structures:
        structures[key] = _Structure(model, system, u_star, mu_variable)
    return structures[key]


class LB16Hopf:
    """Model B posed for the Hopf core in named parameters.

    Parameters
    ----------
    model : :class:`LB16` (its parameters give the values of the named parameters, its
        options the readings; its mu is only a starting value).
    system : "full" (x' = f_f(x, x'), generalized eigenproblem) or "simplified"
        (x' = f_s(x)).
    u_star : "tied" (default, spec item 16: the named parameter is ``U_xi`` =
        U*/omega_bar of the model, and U* = omega_bar U_xi follows omega_bar) or "fixed" (the
        named parameter is ``U_star``, independent of omega_bar).
    mu_variable : "mu" (default) or "ln_mu": the named parameter replacing mu by its
        logarithm (mu = exp(ln_mu) in ``p``), which :func:`hopf_curve` continues so that
        the arclength is balanced between omega_bar and a mass ratio spanning decades.
    kernel : "compiled", "vm" or "auto" (None: the model's, see :class:`LB16`): the path of
        the CasADi evaluations (:mod:`aeroflutter.kernels`).

    Attributes
    ----------
    names : the named parameters, in ``lam`` order (:data:`NAMED_PARAMETERS`).
    values : {name: value} of the model.
    """

    def __init__(self, model: LB16, system: str = "full", *, u_star: str = "tied",
                 mu_variable: str = "mu", kernel=None):
        if not isinstance(model, LB16):
            raise ValueError(f"`model` must be an LB16 model, got {type(model).__name__}")
        model = _as_model(model, kernel=kernel)
        self.kernel = model.kernel
        self.system = _check_system(system)
        if u_star not in U_STAR_MODES:
            raise ValueError(f"`u_star` must be one of {', '.join(U_STAR_MODES)}, got "
                             f"{u_star!r}")
        if mu_variable not in ("mu", "ln_mu"):
            raise ValueError(f"`mu_variable` must be 'mu' or 'ln_mu', got {mu_variable!r}")
        self.model = model
        self.u_star = u_star
        self.mu_variable = mu_variable
        st = _structure(model, self.system, u_star, mu_variable)
        self._st = st
        self.names = st.names
        prm = model.params
        self.values = {n: float(getattr(prm, n)) for n in self.names if hasattr(prm, n)}
        if u_star == "tied":
            self.values["U_xi"] = prm.U_star / prm.omega_bar
        if mu_variable == "ln_mu":
            self.values["ln_mu"] = math.log(prm.mu)
        self.values = {n: self.values[n] for n in self.names}
        self._data = np.array(model.p, dtype=float)     # the numeric entries of p (data)
        self._problems: dict = {}
        self._i_theta0 = self.names.index("theta0")
        self._CN_alpha = model._p("CN_alpha")
        self._C_N1, self._alpha_1 = model.C_N1, model.alpha_1

    # -- parameters ------------------------------------------------------------------------
    def check_name(self, name: str, what: str = "parameter") -> str:
        """``name`` if it is a named parameter, else a ValueError listing the names."""
        if name in self.names:
            return name
        hint = ""
        if name in _NOT_CONTINUATION:
            hint = f" ({_NOT_CONTINUATION[name]})"
        elif name in ("mu", "ln_mu"):
            hint = f" (this set-up uses `{self.mu_variable}`)"
        elif name in ("U_star", "U_xi"):
            other = "fixed" if name == "U_star" else "tied"
            hint = f" (`{name}` is a parameter under u_star={other!r})"
        elif name in PARAMETER:
            hint = " (a Table 1 entry or a reading: numeric at the model's M and options)"
        raise ValueError(f"unknown {what} `{name}` of the model B Hopf problem{hint}; the "
                         f"named parameters are {backticked(self.names)}")

    def merged(self, **changes) -> dict:
        """The model's values with some named parameters changed (names checked)."""
        for k in changes:
            self.check_name(k)
        out = dict(self.values)
        out.update({k: float(v) for k, v in changes.items()})
        return out

    def p(self, values) -> np.ndarray:
        """The generated parameter vector at named values (mapping or ``lam`` vector)."""
        lam = self._lam_vector(values)
        return self._st.p_fun(lam, self._data)[0].ravel()

    def symbolic(self) -> tuple[list, ca.SX, ca.SX]:
        """(scalar symbols, their column ``lam``, p(lam)): the generated parameter vector as
        an SX expression of the named parameters at this model's numeric entries."""
        st = self._st
        return (list(st.lam_syms), st.lam,
                ca.substitute(st.p_expr, st.data, ca.DM(self._data)))

    def _lam_vector(self, values) -> np.ndarray:
        if isinstance(values, np.ndarray):
            return values
        return np.array([float(values[n]) for n in self.names])

    # -- the Hopf problem ------------------------------------------------------------------
    def problem(self, switches) -> HopfProblem:
        """The :class:`HopfProblem` with every switch frozen at ``switches`` (values 0/1).

        Cached per switch state. F(x, lam) = f(x, 0) (full) or f_s(x) (simplified); for the
        full system A = df_f/dx, B = I - df_f/dx' and G = B^-1 F (exact: f_f is affine in x').
        """
        s = tuple(float(v) for v in np.asarray(switches, float).ravel())
        if len(s) != len(SWITCH) or any(v not in (0.0, 1.0) for v in s):
            raise ValueError(f"`switches` must be {len(SWITCH)} values in {{0, 1}}, got {s}")
        if s not in self._problems:
            self._problems[s] = self._st.problem(s).bind(self._data)
        return self._problems[s]

    # -- fixed points ----------------------------------------------------------------------
    def bracket(self, theta0: float) -> tuple[float, float]:
        """The eq. (22) bracket around ``theta0`` [rad], as :meth:`LB16.find_fixed_point`."""
        lo, hi = default_bracket_deg(math.degrees(theta0))
        return math.radians(lo), math.radians(hi)

    def fixed_point(self, values, near: float | None = None) -> BranchPoint | None:
        """The root of eq. (22) nearest ``near`` [rad] (default theta0), and its state.

        :meth:`.fixed_points.StaticEquilibrium.nearest_root` over theta0 -+ 30 deg (within
        -+89.5 deg) at 0.05 deg spacing (two roots closer than that are missed), Newton
        refined to 1e-15 rad; with ``near``, the window near -+ 1 deg is tried first. None
        when eq. (22) has no root in the bracket.
        """
        lam = self._lam_vector(values)
        vals = dict(zip(self.names, (float(v) for v in lam)))
        p = self.p(lam)
        theta0 = float(lam[self._i_theta0])
        lo, hi = self.bracket(theta0)
        window = None if near is None else (math.radians(_WINDOW_DEG), _WINDOW_SAMPLES)
        got = self.model.equilibrium.nearest_root(lo, hi, _ROOT_SAMPLES, p,
                                                  theta0 if near is None else float(near),
                                                  window)
        if got is None:
            return None
        theta, count = got
        return self.branch_point(vals, theta, roots=count, p=p)

    def branch_point(self, values, theta: float, *, roots: int = 1, p=None) -> BranchPoint:
        """The fixed point with equilibrium pitch ``theta`` [rad] at named ``values``."""
        vals = dict(zip(self.names, (float(v) for v in self._lam_vector(values))))
        p = self.p(vals) if p is None else p
        x = self.model.equilibrium.state(theta, p)
        return self._classify(vals, x, p, theta=theta, roots=roots)

    def at_state(self, values, x) -> BranchPoint:
        """Region and live switches of a given state ``x`` (e.g. a Newton-located point)."""
        vals = dict(zip(self.names, (float(v) for v in self._lam_vector(values))))
        x = np.asarray(x, float).ravel()
        return self._classify(vals, x, self.p(vals), theta=float(x[X13]), roots=0)

    def at_states(self, values, xs) -> list:
        """:meth:`at_state` at k pairs (``values[j]``, ``xs[j]``): the parameter vectors and
        live switches of all k in one mapped call each (:meth:`_Structure.state_maps`; the
        same generated functions column by column, so the same BranchPoints)."""
        xs = [np.asarray(x, float).ravel() for x in xs]
        k = len(xs)
        if k == 0:
            return []
        vals = [dict(zip(self.names, (float(v) for v in self._lam_vector(vv))))
                for vv in values]
        lam = np.array([[vv[n] for n in self.names] for vv in vals]).T
        p_map, s_map = self._st.state_maps()
        # (the outputs are the evaluators' buffers: the columns kept are copied below)
        P = p_map(lam, self._data)[0]
        S = s_map(np.array(xs).T, P, np.asarray(self.model.o, float).ravel())[0]
        return [self._classify(vals[j], xs[j], P[:, j].copy(), theta=float(xs[j][X13]),
                               roots=0, switches=S[:, j].copy()) for j in range(k)]

    def _classify(self, vals, x, p, *, theta, roots, switches=None) -> BranchPoint:
        m = self.model
        s = (self._st.switches_fun(x, p, m.o)[0].ravel() if switches is None
             else switches)
        d9, d13 = margins(x, self._C_N1, self._alpha_1)
        return BranchPoint(values=vals, theta=float(theta), x=x, switches=s,
                           region=region(d9, d13), x9_minus_CN1=d9, x13_minus_alpha1=d13,
                           roots=int(roots), p=p)

    def boundary_function(self, k: int, bp: BranchPoint) -> float:
        """Signed distance of ``bp`` to the discontinuity surface of switch ``k``."""
        return self.boundary_value_of_state(k, bp.x)

    def boundary_value_of_state(self, k: int, x) -> float:
        """Signed distance of a fixed-point state ``x`` to the surface of switch ``k``:
        |x9|/CN_alpha - alpha_1 (f10 branch), |x13| - alpha_1 (stall), |x9| - C_N1
        (vortex)."""
        d9, d13 = margins(x, self._C_N1, self._alpha_1)
        if k == S_F10:
            return float(abs(x[X9]) / self._CN_alpha - self._alpha_1)
        if k == S_F12:
            return d13
        if k == S_VORTEX:
            return d9
        raise ValueError(f"no boundary function for switch {k}")

    # -- linearisation ---------------------------------------------------------------------
    def eigenvalues(self, bp: BranchPoint, switches=None) -> np.ndarray:
        """Finite eigenvalues [1/S] at a branch point, every switch frozen (default: its
        own live values, the x_hat rule included), from the generated functions."""
        m = self.model
        s = bp.switches if switches is None else np.asarray(switches, float)
        p = self.p(bp.values) if bp.p is None else bp.p
        if self.system == "full":
            out = m._rhs_full(x=bp.x, xdot=np.zeros(N_STATES), p=p, o=m.o, s=s)
            A = np.asarray(out["jac_f_x"])
            B = np.eye(N_STATES) - np.asarray(out["jac_f_xdot"])
            lam = scipy.linalg.eig(A, B, right=False)
        else:
            out = m._rhs_simplified(x=bp.x, p=p, o=m.o, s=s)
            lam = np.linalg.eigvals(np.asarray(out["jac_f_x"]))
        return lam[np.isfinite(lam)]


def hopf_problem(model, system: str = "full", *, switches=None, u_star: str = "tied",
                 options=None, kernel=None) -> tuple[HopfProblem, LB16Hopf, BranchPoint]:
    """The HopfProblem of model B at its own fixed point, switches frozen there.

    Parameters
    ----------
    model : :class:`LB16` or :class:`LBParameters` (then ``options`` apply).
    system : "full" or "simplified".
    switches : frozen switch values (default: those of the model's default fixed point,
        the root of eq. (22) nearest theta0).
    u_star : "tied" or "fixed" (see :class:`LB16Hopf`).
    kernel : "compiled", "vm" or "auto" (None: the model's, see :class:`LB16`): the path of
        the CasADi evaluations (:mod:`aeroflutter.kernels`).

    Returns
    -------
    (problem, setup, fixed point) : the problem, the :class:`LB16Hopf` it came from and the
    :class:`BranchPoint` whose switches froze it.
    """
    setup = LB16Hopf(_as_model(model, options, kernel), system, u_star=u_star)
    bp = setup.fixed_point(setup.values)
    if bp is None:
        raise ValueError("eq. (22) has no root within theta0 -+ 30 deg: no fixed point")
    return setup.problem(bp.switches if switches is None else switches), setup, bp


# ---------------------------------------------------------------------------------------------
# search along mu
# ---------------------------------------------------------------------------------------------
class _Tracker:
    """Fixed point along ln(mu), continued from the nearest evaluated neighbour."""

    def __init__(self, setup: LB16Hopf, fixed: dict):
        self.setup = setup
        self.fixed = fixed
        self.us: list = []          # sorted ln(mu) evaluated
        self.points: dict = {}      # u -> BranchPoint | None
        self._theta: dict = {}      # u -> its theta | None
        self.evals = 0

    def _near(self, u: float) -> float | None:
        """theta of the evaluated neighbour nearest ``u`` (None if there is none)."""
        if not self.us:
            return None
        k = bisect.bisect_left(self.us, u)
        cands = [self.us[j] for j in (k - 1, k) if 0 <= j < len(self.us)
                 and self._theta[self.us[j]] is not None]
        if not cands:
            return None
        return self._theta[min(cands, key=lambda v: abs(v - u))]

    def _store(self, u, bp):
        """Record the point at ``u``: a BranchPoint, None, or (fast route) a raw root tuple
        (u, theta, p, x, s) turned into a BranchPoint when asked for."""
        self.evals += 1
        bisect.insort(self.us, u)
        self.points[u] = bp
        self._theta[u] = None if bp is None else (bp[1] if isinstance(bp, tuple) else bp.theta)

    def __call__(self, u: float) -> BranchPoint | None:
        u = float(u)
        if u not in self.points:
            vals = dict(self.fixed, mu=math.exp(u))
            self._store(u, self.setup.fixed_point(vals, near=self._near(u)))
        return self.points[u]

    def eigs(self, u: float) -> np.ndarray:
        bp = self(u)
        if bp is None:
            return np.array([np.nan + 0j])
        return self.setup.eigenvalues(bp)

    def solve(self, vals: dict, near: float) -> BranchPoint | None:
        """The fixed point at ``vals`` nearest ``near`` (used to locate boundary events)."""
        return self.setup.fixed_point(vals, near=near)

    def boundary_value(self, k: int, vals: dict, near: float) -> float:
        """Signed distance to switch ``k``'s surface of the fixed point at ``vals`` nearest
        ``near`` (NaN when there is none)."""
        bp = self.solve(vals, near)
        return math.nan if bp is None else self.setup.boundary_function(k, bp)


class _FastTracker(_Tracker):
    """The ``fast`` route's fixed points: compiled Newton sweeps along the grid.

    The detection grid is evaluated by the compiled sweep (:meth:`_Structure.fast_step`):
    each grid point's root of eq. (22) is reached by Newton from the previous one, and its
    state, switches and frozen Jacobian come out of the same call; the eigenvalues of the
    swept points are one batched ``numpy.linalg.eigvals``. A root is accepted when
    :func:`.fixed_points.newton_converged` and it lies within 1 deg of its starting root
    (``_WINDOW_DEG``, the robust tracker's window). Where that fails (the first point,
    started from theta0, or a jump of the branch) the root nearest the reference is found
    on a coarse scan of the whole bracket (:data:`_FAST_ROOT_SAMPLES` samples, 0.5 deg
    apart) refined by Newton (a converged jump of the sweep is kept when it lies in that
    nearest sign change), and the sweep restarts after it; only when that also fails does
    the robust :meth:`LB16Hopf.fixed_point` run (counted in ``fallbacks``). Refinement
    points are solved together, each by Newton from its nearest evaluated neighbour.

    Unlike the robust tracker, a second root of eq. (22) nearer the starting root than the
    one Newton reached is not looked for (``roots`` is 1), and the coarse scan misses pairs
    of roots closer than its spacing.
    """

    def __init__(self, setup: LB16Hopf, fixed: dict):
        super().__init__(setup, fixed)
        self._lam0 = setup._lam_vector(dict(fixed, mu=1.0))
        self._i_mu = setup.names.index("mu")
        self._eig: dict = {}
        self.fallbacks = 0

    def _lam(self, us) -> np.ndarray:
        lam = np.repeat(self._lam0[:, None], len(us), axis=1)
        lam[self._i_mu] = np.exp(us)
        return lam

    def _point(self, u, theta, p, x, sw) -> tuple:
        """A found root, kept raw: the BranchPoint is built only when asked for."""
        return (u, theta, p, x, sw)

    def _branch_point(self, raw) -> BranchPoint:
        u, theta, p, x, sw = raw
        vals = dict(self.fixed, mu=math.exp(u))
        vals = {n: vals[n] for n in self.setup.names}
        return self.setup._classify(vals, np.array(x), np.array(p), theta=theta, roots=1,
                                    switches=np.array(sw))

    def _store(self, u, bp, lam=None):
        super()._store(u, bp)
        if lam is not None:
            self._eig[u] = lam

    def _newton(self, u, guess):
        """(theta, last step, p, x, s, J) of the compiled Newton step from ``guess``."""
        st = self.setup._st
        t, _R, step, p, x, sw, J = st.fast_step()(guess, self._lam([u]), self.setup._data)
        return (float(t[0, 0]), float(step[0, 0]), p.ravel(), x.ravel(), sw.ravel(),
                J.reshape(N_STATES, N_STATES, order="F"))

    def _accept(self, u, got, ref, lo=None, hi=None):
        t, step, p, x, sw, J = got
        if not newton_converged(t, step):
            return None
        if lo is None and abs(t - ref) > math.radians(_WINDOW_DEG):
            return None
        if lo is not None and not lo - 1e-12 <= t <= hi + 1e-12:
            return None
        return self._point(u, t, p, x, sw), J

    def _coarse_bracket(self, ref, p):
        """The interval of the coarse scan of eq. (22) (at parameter vector ``p``) holding
        the sign change nearest ``ref``, or None."""
        lo, hi = self.setup.bracket(float(self._lam0[self.setup._i_theta0]))
        _grid, brackets = self.setup.model.equilibrium.scan(lo, hi, _FAST_ROOT_SAMPLES, p)
        if not brackets:
            return None
        a, b, _Ra, _Rb = nearest(brackets, ref)
        return a, b

    def _nearest(self, u, ref):
        """The root nearest ``ref`` by Newton from it, else from the coarse scan."""
        got = self._newton(u, ref)
        ok = self._accept(u, got, ref)
        if ok is not None:
            return ok
        br = self._coarse_bracket(ref, got[2])
        if br is None:
            return None
        return self._accept(u, self._newton(u, 0.5 * (br[0] + br[1])), ref, *br)

    def _one(self, u, ref) -> float | None:
        """Evaluate and store the point at ``u`` from reference root ``ref``; its theta."""
        got = None if ref is None else self._nearest(u, ref)
        if got is None:
            self.fallbacks += 1
            bp = self.setup.fixed_point(dict(self.fixed, mu=math.exp(u)), near=ref)
            self._store(u, bp)
        else:
            self._store(u, got[0], np.linalg.eigvals(got[1]))
        return self._theta[u]

    def sweep(self, us) -> None:
        """Evaluate the grid ``us`` (increasing ln(mu)) by compiled Newton sweeps."""
        us = [float(u) for u in us]
        n = len(us)
        st, data = self.setup._st, self.setup._data
        theta0 = float(self._lam0[self.setup._i_theta0])
        t = self._one(us[0], theta0)
        k = 0
        while k < n - 1:
            if t is None:           # no root here: the next point starts from theta0
                k += 1
                t = self._one(us[k], theta0)
                continue
            rest = us[k + 1:]
            cols = rest + [rest[-1]] * (n - 1 - len(rest))      # one compiled size
            th, _R, step, P, X, SW, J = st.fast_step(n - 1)(
                t, self._lam(cols), np.repeat(data[:, None], n - 1, axis=1))
            th, step = th.ravel(), step.ravel()
            m = len(rest)
            J = J[:, :m].T.reshape(m, N_STATES, N_STATES).transpose(0, 2, 1)
            conv = newton_converged(th[:m], step[:m])
            prev = np.concatenate([[t], th[:m - 1]])
            good = conv & (np.abs(th[:m] - prev) <= math.radians(_WINDOW_DEG))
            j = 0
            while j < m:
                if not good[j]:
                    # a converged jump of the branch stays if it is the nearest root
                    br = self._coarse_bracket(float(prev[j]), P[:, j]) if conv[j] else None
                    if br is None or not br[0] - 1e-12 <= th[j] <= br[1] + 1e-12:
                        break
                j += 1
            lam = np.linalg.eigvals(J[:j]) if j else ()
            for i in range(j):
                self._store(rest[i], self._point(rest[i], float(th[i]), P[:, i], X[:, i],
                                                 SW[:, i]), lam[i])
            if j == m:
                return
            k += j + 1
            t = self._one(us[k], float(th[j - 1]) if j else t)

    def __call__(self, u: float) -> BranchPoint | None:
        u = float(u)
        if u not in self.points:
            self._one(u, self._near(u))
        bp = self.points[u]
        if isinstance(bp, tuple):
            bp = self.points[u] = self._branch_point(bp)
        return bp

    def eigs(self, u: float) -> np.ndarray:
        u = float(u)
        lam = self._eig.get(u)
        if lam is not None:
            return lam
        bp = self(u)
        if bp is None:
            return np.array([np.nan + 0j])
        lam = self._eig.get(u)
        return self.setup.eigenvalues(bp) if lam is None else lam

    def batch(self, values) -> list:
        """Eigenvalues at several ln(mu) values at once (``detect_crossings``'s ``batch``):
        the first call sweeps them as a grid; later calls solve every new point in one
        mapped Newton call, each from its nearest evaluated neighbour's root."""
        values = [float(v) for v in values]
        if not self.us:
            self.sweep(values)
        else:
            self._mapped([v for v in values if v not in self.points])
        return [self.eigs(v) for v in values]

    def _mapped(self, values) -> None:
        refs = [self._near(v) for v in values]
        todo = [(v, r) for v, r in zip(values, refs) if r is not None]
        for v, r in zip(values, refs):
            if r is None:
                self._one(v, None)
        if not todo:
            return
        n = 1 << max(2, (len(todo) - 1).bit_length())        # a few compiled sizes
        cols = todo + [todo[-1]] * (n - len(todo))
        us = [v for v, _ in cols]
        th, _R, step, P, X, SW, J = self.setup._st.fast_map()(
            np.array([r for _, r in cols]), self._lam(us), self.setup._data)
        th, step = th.ravel(), step.ravel()
        m = len(todo)
        J = J[:, :m].T.reshape(m, N_STATES, N_STATES).transpose(0, 2, 1)
        good = [k for k, (v, r) in enumerate(todo)
                if newton_converged(th[k], step[k])
                and abs(th[k] - r) <= math.radians(_WINDOW_DEG)]
        lam = np.linalg.eigvals(J[good]) if good else ()
        for i, k in enumerate(good):
            v = todo[k][0]
            # copies: the map's output buffers are reused by its next call
            self._store(v, self._point(v, float(th[k]), P[:, k].copy(), X[:, k].copy(),
                                       SW[:, k].copy()), lam[i])
        for v, r in todo:
            if v not in self.points:
                self._one(v, r)

    def solve(self, vals: dict, near: float) -> BranchPoint | None:
        u = math.log(vals["mu"])
        got = self._accept(u, self._newton(u, near), near)
        if got is None:
            self.fallbacks += 1
            return self.setup.fixed_point(vals, near=near)
        return self._branch_point(got[0])

    def boundary_value(self, k: int, vals: dict, near: float) -> float:
        t, step, x = self.setup._st.fast_root()(near, self._lam([math.log(vals["mu"])]),
                                                self.setup._data)
        t, step = float(t[0, 0]), float(step[0, 0])
        if not (newton_converged(t, step) and abs(t - near) <= math.radians(_WINDOW_DEG)):
            return super().boundary_value(k, vals, near)
        return self.setup.boundary_value_of_state(k, x.ravel())
