"""``System``: the generic runtime object of any generated model, with named parameters.

A generated model declares its first-order systems x' = f(x, p) (``SYSTEMS``), its states,
parameters, options and switches as data; ``System`` binds one system to parameter values
and gives every generic analysis: ``rhs``, ``jacobian``, ``equilibrium``, ``eigenvalues``,
``sweep`` (eigenvalues along any named parameter), ``scan`` (stability events along any
named parameter: detection, classification, Newton location), ``hopf_curve`` (continuation
of a Hopf point in two named parameters), ``lyapunov``, ``lco`` (branches of limit cycles
along a named parameter) and ``simulate``. Every derivative is
the exact CasADi derivative of the generated functions.
"""
from __future__ import annotations

import importlib
import importlib.util
import math
from functools import cached_property

import casadi as ca
import numpy as np
from .solvers.timeint import MAX_EVALS, bounded_solve_ivp, checked_start

from .results import (Equilibrium, ParameterSweep, ScanEvent, StabilityScan,
                               SystemTrajectory)
from .casadi_buffers import BufferedFunction
from .errors import ComputationError, backticked, finite_float  # noqa: F401  (ComputationError re-exported)
from .kernels import check_kernel
from .loader import GeneratedModel, load_model
from .solvers.eigen import sort_branches
from .solvers.bifurcation import HopfProblem, continue_hopf, first_lyapunov, locate_hopf
from .solvers.bifurcation.scan import scan

EPS = np.finfo(float).eps
LIVE = -1.0
#: largest grid of a sweep or scan (the scan's refinement has a budget of 4000 evaluations)
MAX_POINTS = 2000


def presets(gen: GeneratedModel) -> dict:
    """{name: callable -> {parameter: value}}: the model's generated presets and, for an
    installed model, those its runtime package ``aeroflutter.models.<model>`` adds in
    ``SYSTEM_PRESETS`` (presets computed at run time, e.g. from a table)."""
    out = {name: (lambda v=values: dict(v)) for name, values in gen.presets.items()}
    if gen.source == "installed" and \
            importlib.util.find_spec(f"{__package__}.models.{gen.name}") is not None:
        module = importlib.import_module(f"{__package__}.models.{gen.name}")
        out.update(getattr(module, "SYSTEM_PRESETS", {}))
    return out


class System:
    """One first-order system of a generated model, bound to named parameter values.

    Parameters
    ----------
    model : a model id or a :class:`~aeroflutter.loader.GeneratedModel`.
    system : name of one of the model's ``SYSTEMS`` (default: the first).
    preset : name of one of the model's ``PRESETS``, the starting values.
    values : {parameter: value}, on top of the preset; every parameter must end up set.
    options : {option: value} (e.g. ``{"lift_sign": "printed"}``); defaults otherwise.
    switches : {switch: True/False} to freeze a switch of the model; the others are live.
    path : directory of a model derived outside the repository (``aeroflutter derive``).
    kernel : "compiled", "vm" or "auto" (None: ``$AEROFLUTTER_KERNEL``, default auto): the
        path of every CasADi evaluation (:mod:`aeroflutter.kernels`).
    """

    def __init__(self, model, system: str | None = None, *, preset: str | None = None,
                 values: dict | None = None, options: dict | None = None,
                 switches: dict | None = None, path=None, kernel=None):
        self.kernel = check_kernel(kernel)
        gen = model if isinstance(model, GeneratedModel) else load_model(model, path=path)
        if not gen.systems:
            raise ValueError(f"model `{gen.name}` declares no first-order system")
        self.model = gen
        self.options = self._checked_options(options or {})
        system = self._chosen_system(system, options or {})
        self.system = system
        self._row = gen.systems[system]
        self.scalar_names = tuple(self._row["parameters"])
        self.names = tuple(gen.parameter_names) + self.scalar_names
        units = {row[0]: row[1] for row in gen.parameters}
        units.update({row[0]: row[1] for row in gen.scalars})
        self.units = {n: units.get(n, "") for n in self.names}
        start = {}
        if preset is not None:
            named = presets(gen)
            if preset not in named:
                known = backticked(sorted(named)) or "(none)"
                raise ValueError(f"unknown preset `{preset}` of model `{gen.name}`; presets: "
                                 f"{known}")
            start.update(named[preset]())
        start.update(values or {})
        self.preset = preset
        self.values = self._checked_values(start)
        self.switches = self._checked_switches(switches or {})

    # -- construction ----------------------------------------------------------------------
    def _chosen_system(self, system, given: dict) -> str:
        """The named system, or the one the options select (a derivation-time choice such as
        ``aero``: each choice is its own system, with its own states), or the first."""
        gen = self.model
        if system is not None:
            if system not in gen.systems:
                raise ValueError(f"model `{gen.name}` has no system `{system}`; choose one of "
                                 f"{backticked(gen.systems)}")
            clash = {k: v for k, v in gen.systems[system].get("selects", {}).items()
                     if k in given and str(given[k]) != v}
            if clash:
                k, v = next(iter(clash.items()))
                raise ValueError(f"system `{system}` is option `{k}={v}`, not `{given[k]}`")
            for k, v in gen.systems[system].get("selects", {}).items():
                self.options[k] = v
            return system
        selecting = {name: row["selects"] for name, row in gen.systems.items()
                     if row.get("selects")}
        if not selecting:
            return next(iter(gen.systems))
        for name, sel in selecting.items():
            if all(self.options.get(k) == v for k, v in sel.items()):
                return name
        wanted = ", ".join(f"{k}={self.options[k]}" for k in sorted(
            {k for sel in selecting.values() for k in sel}))
        raise ValueError(f"model `{gen.name}` has no system for {wanted}; its systems: "
                         f"{backticked(gen.systems)}")

    def _checked_values(self, values: dict) -> dict:
        unknown = [k for k in values if k not in self.names]
        if unknown:
            raise ValueError(f"unknown parameter(s) {backticked(unknown)} of model "
                             f"`{self.model.name}`; parameters: {backticked(self.names)}")
        out = {k: finite_float(v, f"`{k}`") for k, v in values.items()}
        missing = [n for n in self.model.parameter_names if n not in out]
        if missing:
            named = sorted(presets(self.model))
            hint = f" or a preset ({backticked(named)})" if named else ""
            raise ValueError(f"model `{self.model.name}` needs a value for {backticked(missing)}:"
                             f" give them with --set NAME=VALUE{hint}")
        for n in self.scalar_names:
            out.setdefault(n, 0.0)
        return {n: out[n] for n in self.names}

    def _checked_options(self, options: dict) -> dict:
        rows = {row[0]: row for row in self.model.options}
        unknown = [k for k in options if k not in rows]
        if unknown:
            raise ValueError(f"unknown option(s) {backticked(unknown)} of model "
                             f"`{self.model.name}`; options: {backticked(rows) or '(none)'}")
        out = {}
        for name, (_n, choices, default, _doc) in rows.items():
            value = str(options.get(name, default))
            if value not in choices:
                raise ValueError(f"option `{name}` must be one of {backticked(choices)}, got "
                                 f"`{value}`")
            out[name] = value
        return out

    def _checked_switches(self, switches: dict) -> dict:
        names = [row[0] for row in self.model.switches]
        unknown = [k for k in switches if k not in names]
        if unknown:
            raise ValueError(f"unknown switch(es) {backticked(unknown)} of model "
                             f"`{self.model.name}`; switches: {backticked(names) or '(none)'}")
        return {k: bool(v) for k, v in switches.items()}

    def with_values(self, **changes) -> "System":
        """A copy with some parameter values changed."""
        new = System(self.model, self.system, values={**self.values, **changes},
                     options=self.options, switches=self.switches, kernel=self.kernel)
        new.preset = self.preset
        return new

    # -- vectors ------------------------------------------------------------------------------
    @property
    def states(self) -> tuple:
        """(name, units, description) of every entry of this system's state x."""
        return tuple(self._row.get("states") or self.model.states)

    @property
    def n(self) -> int:
        return len(self.states)

    @property
    def state_names(self) -> tuple:
        return tuple(row[0] for row in self.states)

    @property
    def initial_state(self) -> np.ndarray:
        """The model's first guess of an equilibrium (``INITIAL_STATE``; others 0)."""
        guess = self.model.initial_state or {}
        return np.array([float(guess.get(n, 0.0)) for n in self.state_names])

    def _lam(self, overrides=None) -> np.ndarray:
        if not overrides:
            return np.array([self.values[n] for n in self.names])
        bad = [k for k in overrides if k not in self.names]
        if bad:
            raise ValueError(f"unknown parameter(s) {backticked(bad)}; parameters: "
                             f"{backticked(self.names)}")
        vals = {**self.values, **{k: finite_float(v, f"`{k}`") for k, v in overrides.items()}}
        return np.array([vals[n] for n in self.names])

    @cached_property
    def _data(self) -> np.ndarray:
        codes = [row[1].index(self.options[row[0]]) for row in self.model.options]
        s = [float(self.switches[row[0]]) if row[0] in self.switches else LIVE
             for row in self.model.switches]
        return np.array(codes + s, dtype=float)

    def index(self, name: str) -> int:
        if name not in self.names:
            raise ValueError(f"unknown parameter `{name}` of model `{self.model.name}`; "
                             f"parameters: {backticked(self.names)}")
        return self.names.index(name)

    def _state(self, x, label="x") -> np.ndarray:
        x = np.asarray(x, dtype=float).ravel()
        if x.shape != (self.n,):
            raise ValueError(f"`{label}` must have {self.n} entries ({', '.join(self.state_names)})"
                             f", got {x.size}")
        if not np.all(np.isfinite(x)):
            raise ValueError(f"`{label}` must be finite")
        return x

    # -- symbolic form -------------------------------------------------------------------------
    @property
    def _fname(self) -> str:
        return f"{self.model.name}_{self.system}".replace("-", "_")

    @cached_property
    def _symbolic(self):
        """(x, lam, data, f, J) SX: the system's rate and Jacobian, parameters by name."""
        gen = self.model
        n_p, n_o, n_s = len(gen.parameters), len(gen.options), len(gen.switches)
        x = ca.SX.sym("x", self.n)
        lam = ca.SX.sym("lam", len(self.names))
        data = ca.SX.sym("data", n_o + n_s)
        fn = gen.function(self._row["function"])
        args = {"x": x, "p": lam[:n_p], "o": data[:n_o]}
        if n_s:
            args["s"] = data[n_o:]
        for k, name in enumerate(self.scalar_names):
            args[name] = lam[n_p + k]
        args = {k: v for k, v in args.items() if k in fn.name_in()}
        out = fn(**args)
        return x, lam, data, out[self._row["rate"]], out[self._row["jacobian"]]

    @cached_property
    def _fJ(self) -> BufferedFunction:
        x, lam, data, f, J = self._symbolic
        return BufferedFunction(ca.Function(f"{self._fname}_fJ",
                                            [x, lam, data], [ca.densify(f), ca.densify(J)]),
                                self.kernel)

    @cached_property
    def _live_switches(self):
        name = self.model.switch_function
        if not name:
            return None
        fn = self.model.function(name)
        n_p, n_o = len(self.model.parameters), len(self.model.options)

        def live(x, lam):
            s = fn(x=x, p=lam[:n_p], o=self._data[:n_o])["s"]
            return {row[0]: bool(float(v) > 0.5) for row, v in
                    zip(self.model.switches, np.asarray(s).ravel())}
        return live

    @cached_property
    def hopf_problem(self) -> HopfProblem:
        """The system as a :class:`HopfProblem` in every named parameter (options and switches
        as data)."""
        x, lam, data, f, J = self._symbolic
        syms = [ca.SX.sym(n) for n in self.names]
        sub = ca.vertcat(*syms)
        F = ca.substitute(f, lam, sub)
        A = ca.substitute(J, lam, sub)
        return HopfProblem(x, syms, F, A=A, names=self.names,
                           name=self._fname, data=data,
                           data_values=self._data, kernel=self.kernel)

    # -- evaluation ----------------------------------------------------------------------------
    def rhs(self, x, **values) -> np.ndarray:
        """x' = f(x, p) [state units per unit time]; ``values`` override parameters."""
        f, _J = self._fJ(self._state(x), self._lam(values), self._data)
        return f.ravel()

    def jacobian(self, x, **values) -> np.ndarray:
        """df/dx (exact, from CasADi) [1/time]."""
        _f, J = self._fJ(self._state(x), self._lam(values), self._data)
        return J

    @cached_property
    def _margins(self):
        name = self.model.switch_margins
        if not name:
            return None
        fn = self.model.function(name)
        n_p, n_o = len(self.model.parameters), len(self.model.options)

        def margins(x, lam):
            out = fn(x=x, p=lam[:n_p], o=self._data[:n_o])
            return (np.asarray(out["g"], dtype=float).ravel(),
                    np.asarray(out["tie"], dtype=float).ravel())
        return margins

    def frozen_data(self, x, **values) -> np.ndarray:
        """Option codes and switches frozen at x: each live switch takes its side of its
        surface, or its tie value when x lies on the surface within rounding (the
        frozen-branch linearisation); switches forced by the caller stay forced."""
        if self._margins is None:
            return self._data
        x = self._state(x)
        g, tie = self._margins(x, self._lam(values))
        side = self._side_of(g, x)
        frozen = np.where(side > 0, 1.0, np.where(side < 0, 0.0, tie))
        data = self._data.copy()
        n_o = len(self.model.options)
        live = data[n_o:] < 0
        data[n_o:][live] = frozen[live]
        return data

    def frozen_jacobian(self, x, **values) -> np.ndarray:
        """df/dx at x with the switches frozen there (:meth:`frozen_data`) [1/time].

        Raises :class:`ComputationError` where it is not finite (e.g. a parameter at a
        singular value of the model)."""
        x = self._state(x)
        J = self._fJ(x, self._lam(values), self.frozen_data(x, **values))[1]
        if not np.all(np.isfinite(J)):
            where = ", ".join(f"{k} = {v:g}" for k, v in values.items()) or "these values"
            raise ComputationError(f"the Jacobian of `{self.model.name}` is not finite at "
                                   f"{where}: check the parameter values")
        return J

    def live_switches(self, x, **values) -> dict:
        """{switch: bool} evaluated at x ({} for a model without switches)."""
        if self._live_switches is None:
            return {}
        return self._live_switches(self._state(x), self._lam(values))

    def equilibrium(self, x0=None, *, tol: float = 1e-10, max_iter: int = 50,
                    **values) -> Equilibrium:
        """A fixed point f(x) = 0 by damped Newton from ``x0`` (default :attr:`initial_state`).

        Converged when max |f| is at the rounding level of the linear part, 64 eps (1 + max
        |J| max |x|), or when the Newton step has stagnated (|dx| <= 1e-13 (1 + |x|)) with
        max |f| <= ``tol`` times that scale.
        """
        lam = self._lam(values)
        x = self.initial_state if x0 is None else self._state(x0, "x0")
        f, J = self._fJ(x, lam, self._data)
        f = f.ravel()
        it = 0
        step = math.inf
        status, msg = "not-converged", f"no convergence in {max_iter} iterations"
        for it in range(max_iter + 1):
            if not np.all(np.isfinite(f)) or not np.all(np.isfinite(J)):
                status, msg = "not-converged", "non-finite rate or Jacobian"
                break
            scale = 1.0 + np.abs(J).max() * max(1.0, np.abs(x).max())
            r = np.abs(f).max()
            if r <= 64 * EPS * scale or (step <= 1e-13 * (1 + np.abs(x).max())
                                         and r <= tol * scale):
                status, msg = "converged", f"max |f| = {r:.3g} after {it} Newton steps"
                break
            if it == max_iter:
                break
            try:
                dx = np.linalg.solve(J, -f)
            except np.linalg.LinAlgError:
                status, msg = "not-converged", "singular Jacobian"
                break
            t = 1.0
            for _ in range(30):
                xn = x + t * dx
                fn, Jn = self._fJ(xn, lam, self._data)
                fn = fn.ravel()
                if np.all(np.isfinite(fn)) and np.abs(fn).max() < r * (1 - 1e-4 * t) + 1e-300:
                    break
                t *= 0.5
            step = float(np.abs(xn - x).max())
            x, f, J = xn, fn, Jn
        sw = self.live_switches(x, **values) if np.all(np.isfinite(x)) else {}
        return Equilibrium(x=x, values=dict(zip(self.names, lam)),
                           residual=float(np.abs(f).max()), iterations=it, status=status,
                           message=msg, switches=sw)

    def eigenvalues(self, x=None, **values) -> np.ndarray:
        """Eigenvalues of df/dx at x, switches frozen there (default x: the equilibrium from
        :attr:`initial_state`) [1/time]."""
        if x is None:
            x = self.equilibrium(**values).x
        return np.linalg.eigvals(self.frozen_jacobian(x, **values))

    # -- sweeps and scans -----------------------------------------------------------------------
    def _grid(self, name, lo, hi, points, scale) -> np.ndarray:
        lo = finite_float(lo, f"`{name} lower bound`")
        hi = finite_float(hi, f"`{name} upper bound`")
        if not hi > lo:
            raise ValueError(f"the range of `{name}` must increase, got [{lo:g}, {hi:g}]")
        if not 2 <= int(points) <= MAX_POINTS:
            raise ValueError(f"`points` must be between 2 and {MAX_POINTS}, got {points}")
        if scale == "log":
            if lo <= 0:
                raise ValueError(f"a log grid in `{name}` needs a positive range")
            return np.geomspace(lo, hi, int(points))
        if scale != "linear":
            raise ValueError(f"`scale` must be linear or log, got {scale!r}")
        return np.linspace(lo, hi, int(points))

    def _tracker(self, name, x0=None):
        """value -> Equilibrium, continued from the nearest value already solved."""
        self.index(name)
        cache: dict = {}

        def at(value):
            value = float(value)
            if value in cache:
                return cache[value]
            if cache:
                near = min(cache, key=lambda v: abs(v - value))
                guess = cache[near].x
            else:
                guess = x0
            eq = self.equilibrium(guess, **{name: value})
            if not eq.converged and guess is not None:
                eq = self.equilibrium(x0, **{name: value})
            if eq.converged:  # a failure is retried from the next continued neighbour
                cache[value] = eq
            return eq
        return at

    def sweep(self, name: str, lo: float, hi: float, points: int = 101, *,
              scale: str = "linear", x0=None) -> ParameterSweep:
        """Eigenvalues at the equilibrium (continued from ``x0``) along parameter ``name``."""
        grid = self._grid(name, lo, hi, points, scale)
        at = self._tracker(name, x0)
        eqs = [at(v) for v in grid]
        lam = np.array([np.linalg.eigvals(self.frozen_jacobian(e.x, **{name: v}))
                        for e, v in zip(eqs, grid)])
        return ParameterSweep(parameter=name, units=self.units[name], values=grid,
                              eigenvalues=sort_branches(lam),
                              states=np.array([e.x for e in eqs]),
                              converged=np.array([e.converged for e in eqs]),
                              time_units=self._time_units)

    @property
    def _time_units(self) -> str:
        t_name, t_units = self.model.time[0], self.model.time[1]
        return t_name if t_units == "1" else t_units

    def reversible(self, **values) -> bool:
        """Whether the system is an undamped second-order model at these values (C = 0): its
        spectrum is symmetric about the imaginary axis, so flutter is a frequency
        coalescence, not a generic Hopf point."""
        so = self.model.second_order
        if not so or self._row["function"] != f"{self.model.name}_rhs":
            return False
        if "damping_function" not in so:
            return True
        C = self.model.function(so["damping_function"])(p=self._lam(values)[:len(
            self.model.parameters)])[so["damping"]]
        return bool(np.all(np.asarray(C) == 0))

    def unstable(self, eigenvalues, **values) -> int:
        """Eigenvalues with Re > the rounding margin: 1e-9 max |lambda| for an undamped
        second-order model (its neutral eigenvalues sit on the axis), else 100 eps."""
        lam = np.asarray(eigenvalues)
        scale = max(1.0, float(np.abs(lam).max())) if lam.size else 1.0
        margin = (1e-9 if self.reversible(**values) else 100 * EPS) * scale
        return int((lam.real > margin).sum())

    def scan(self, name: str, lo: float, hi: float, points: int = 201, *,
             scale: str = "linear", x0=None, xtol: float | None = None,
             lyapunov: bool = False) -> StabilityScan:
        """Every stability event of the equilibrium along parameter ``name`` in [lo, hi]
        (:func:`~aeroflutter.solvers.bifurcation.scan.scan`: detection, classification,
        Newton location)."""
        return scan(self, name, lo, hi, points, scale=scale, x0=x0, xtol=xtol,
                    lyapunov=lyapunov)

    def _sides(self, x, values) -> np.ndarray:
        """Side (+1 / -1) of x on every switching surface, 0 within rounding of it (a point
        on a surface, such as a tie the model decides by a reading, is on neither side)."""
        return self._side_of(self._margins(x, self._lam(values))[0], x)

    @staticmethod
    def _side_of(g, x) -> np.ndarray:
        tol = 1e3 * EPS * (1.0 + np.abs(x).max())
        return np.where(np.abs(g) <= tol, 0, np.sign(g))

    # -- continuation, criticality, time response ------------------------------------------------
    def hopf_point(self, event: ScanEvent, name: str):
        """The :class:`HopfPoint` of a ``hopf`` scan event (Newton on the augmented system)."""
        if event.kind != "hopf" or event.locator != "hopf-newton":
            raise ValueError("a Hopf point needs a `hopf` event located by the augmented "
                             "Hopf system (an undamped coalescence is not a generic Hopf point)")
        vals = dict(zip(self.names, self._lam({name: event.value})))
        return locate_hopf(self._frozen_problem(event, name), event.x, vals, name,
                           omega0=event.frequency)

    def _frozen_problem(self, event, name) -> HopfProblem:
        return self.hopf_problem.bind(self.frozen_data(event.x, **{name: event.value}))

    def lyapunov(self, event: ScanEvent, name: str):
        """First Lyapunov coefficient at a ``hopf`` event (Kuznetsov's formula, exact forms;
        for a model with switches, of the system with the switches frozen at the point)."""
        return first_lyapunov(self._frozen_problem(event, name), self.hopf_point(event, name))

    def hopf_curve(self, event: ScanEvent, name: str, other: str, bounds: dict | None = None,
                   **kwargs):
        """Continue the Hopf point of ``event`` (in ``name``) in (``name``, ``other``) by
        pseudo-arclength (:func:`~aeroflutter.solvers.bifurcation.continuation.continue_hopf`)."""
        self.index(other)
        return continue_hopf(self._frozen_problem(event, name), self.hopf_point(event, name),
                             (name, other), bounds, **kwargs)

    def lco(self, name: str, lo: float, hi: float, **kwargs):
        """Limit cycles along parameter ``name`` in [lo, hi]: branches of periodic orbits from
        every Hopf point of the range and from the settled motion of free responses, with
        Floquet stability, events and a time-integration check of every orbit
        (:func:`~aeroflutter.solvers.bifurcation.lco.lco_analysis`; for a model with
        switches, frozen where each branch starts)."""
        from .solvers.bifurcation.lco import lco_analysis
        return lco_analysis(self, name, lo, hi, **kwargs)

    def simulate(self, x0, t_end: float, *, n_out: int = 2001, method: str = "LSODA",
                 rtol: float = 1e-9, atol: float = 1e-12, max_evals: int = MAX_EVALS,
                 **values) -> SystemTrajectory:
        """Integrate x' = f(x) from ``x0`` over [0, t_end] (scipy ``solve_ivp`` with the
        exact Jacobian).

        The work is bounded: at most ``max_evals`` evaluations of f, and the run stops at the
        first non-finite rate; either ends the run with ``status = -1``, a message and the
        initial state as the only sample. ``x0`` is limited to |x0| <=
        :data:`~aeroflutter.solvers.timeint.STATE_LIMIT`:
        the integrator's error norms square the state, and beyond that they overflow (the
        step size then collapses and the run never ends)."""
        x0 = checked_start(self._state(x0, "x0"))
        t_end = finite_float(t_end, "`t_end`")
        if t_end <= 0:
            raise ValueError(f"`t_end` must be > 0, got {t_end}")
        if int(n_out) < 2:
            raise ValueError(f"`n_out` must be >= 2, got {n_out}")
        lam = self._lam(values)

        def rate(_t, x):
            return self._fJ(x, lam, self._data)[0].ravel()

        def jac(_t, x):
            return self._fJ(x, lam, self._data)[1]

        t_eval = np.linspace(0.0, t_end, int(n_out))
        kw = {} if method in ("RK45", "RK23", "DOP853") else {"jac": jac}
        t, x, status, msg = bounded_solve_ivp(rate, t_end, x0, max_evals=max_evals,
                                              method=method, t_eval=t_eval, rtol=rtol,
                                              atol=atol, **kw)
        return SystemTrajectory(t=t, x=x, state_names=self.state_names, status=status,
                                message=msg, time_units=self._time_units)

    def describe(self) -> dict:
        """The model's layout as data (states, parameters, options, switches, functions)."""
        return describe(self.model)


def describe(gen: GeneratedModel) -> dict:
    """States, parameters (units, sources), options, switches, systems and functions."""
    fns = gen.module.FUNCTIONS
    return {
        "model": gen.name, "title": (gen.module.__doc__ or "").strip().splitlines()[0],
        "time": dict(zip(("name", "units", "description"), gen.time)),
        "states": [dict(zip(("name", "units", "description"), r)) for r in gen.states],
        "parameters": [dict(zip(("name", "units", "description", "source"), r))
                       for r in tuple(gen.parameters) + tuple(
                           r for r in gen.scalars
                           if any(r[0] in row["parameters"] for row in gen.systems.values()))],
        "options": [{"name": r[0], "values": list(r[1]), "default": r[2], "description": r[3]}
                    for r in gen.options],
        "switches": [{"name": r[0], "condition": r[1]} for r in gen.switches],
        "systems": {k: {kk: (list(vv) if isinstance(vv, tuple) else vv)
                        for kk, vv in v.items()} for k, v in gen.systems.items()},
        "presets": sorted(presets(gen)),
        "second_order": gen.second_order,
        "outputs": list(gen.outputs),
        "functions": {name: {"inputs": list(fns[name][0]) if name in fns else
                             list(gen.functions[name].name_in()),
                             "outputs": list(gen.functions[name].name_out()),
                             "doc": fns[name][2] if name in fns else ""}
                      for name in sorted(gen.functions)},
        "source": gen.source,
    }
