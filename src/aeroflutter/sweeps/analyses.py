"""The analyses a sweep can run, by model and name.

Generic analyses of any generated model (on :class:`~aeroflutter.System`):

* ``eigenvalues``: the equilibrium (Newton from the model's initial state) and the largest
  real part of the eigenvalues of the Jacobian there (switches frozen), with the number of
  unstable eigenvalues;
* ``equilibrium``: the equilibrium state, by state name, with its residual;
* ``hopf``: the stability scan along one more parameter (setting ``along=NAME:LO:HI:N``):
  the first Hopf (flutter) point, its frequency, and the number of events.

A model's runtime package adds its own in ``SWEEP_ANALYSES`` ({name: factory}), found the
way :func:`~aeroflutter.system.presets` finds ``SYSTEM_PRESETS``: model A's exact flutter
boundaries, model B's fixed points, Hopf boundaries and forced-oscillation errors.

LCO amplitudes (periodic orbits) register here: add the analysis class to
:data:`GENERIC` (``"lco": SystemLCO``, the amplitude along a branch of periodic orbits)
once ``System`` has its periodic-orbit continuation.
"""
from __future__ import annotations

import importlib
import importlib.util
import math
from dataclasses import dataclass

import numpy as np

from ..errors import backticked
from .protocol import Analysis


def _pairs(d) -> tuple:
    return tuple(sorted((str(k), v) for k, v in (d or {}).items()))


@dataclass(frozen=True)
class SystemAnalysis(Analysis):
    """Common part of the generic analyses: one :class:`~aeroflutter.System` set-up.

    Attributes
    ----------
    model, system, preset, path : as :class:`~aeroflutter.System`.
    values, options, switches : sorted (name, value) pairs (the fixed values, readings and
        frozen switches).
    inputs : every parameter name of the system (any can be varied).
    """

    model: str
    system: str | None
    preset: str | None
    values: tuple
    options: tuple
    switches: tuple
    path: str | None
    inputs: tuple

    def make_system(self):
        from ..system import System
        return System(self.model, self.system, preset=self.preset, values=dict(self.values),
                      options=dict(self.options), switches=dict(self.switches),
                      path=self.path)


@dataclass(frozen=True)
class SystemEigenvalues(SystemAnalysis):
    """Largest real part of the eigenvalues at the equilibrium (``System.equilibrium``,
    ``System.frozen_jacobian``)."""

    name = "eigenvalues"
    outputs = (("max_real", "float"), ("frequency", "float"), ("unstable", "int"),
               ("residual", "float"))

    def build(self):
        system = self.make_system()

        def evaluate(row):
            eq = system.equilibrium(**row)
            if not eq.converged:
                return {"residual": eq.residual, "status": "not-converged",
                        "message": f"equilibrium: {eq.message}"}
            lam = np.linalg.eigvals(system.frozen_jacobian(eq.x, **row))
            k = int(np.argmax(lam.real))
            return {"max_real": lam[k].real, "frequency": abs(lam[k].imag),
                    "unstable": system.unstable(lam, **row), "residual": eq.residual,
                    "status": "ok", "message": eq.message}
        return evaluate


@dataclass(frozen=True)
class SystemEquilibrium(SystemAnalysis):
    """The equilibrium state by name (``System.equilibrium``, damped Newton)."""

    name = "equilibrium"
    states: tuple = ()

    @property
    def outputs(self):
        return (*((s, "float") for s in self.states), ("residual", "float"),
                ("iterations", "int"))

    def build(self):
        system = self.make_system()

        def evaluate(row):
            eq = system.equilibrium(**row)
            out = {"residual": eq.residual, "iterations": eq.iterations,
                   "status": "ok" if eq.converged else "not-converged", "message": eq.message}
            if eq.converged:
                out.update(zip(self.states, (float(v) for v in eq.x)))
            return out
        return evaluate


@dataclass(frozen=True)
class SystemHopf(SystemAnalysis):
    """The first Hopf point of the stability scan along ``along`` (``System.scan``)."""

    name = "hopf"
    along: str = ""
    lo: float = math.nan
    hi: float = math.nan
    points: int = 201
    outputs = (("value", "float"), ("frequency", "float"), ("direction", "str"),
               ("events", "int"), ("stable_at_start", "bool"), ("residual", "float"))

    def build(self):
        system = self.make_system()

        def evaluate(row):
            s = system.with_values(**row) if row else system
            scan = s.scan(self.along, self.lo, self.hi, self.points)
            hopf = [e for e in scan.events if e.kind == "hopf"]
            out = {"events": len(scan.events), "stable_at_start": scan.stable_at_start}
            if scan.status != "ok":
                return {**out, "status": scan.status, "message": scan.message}
            if not hopf:
                return {**out, "status": "no-hopf", "message": scan.message}
            e = hopf[0]
            status = "ok" if e.status == "converged" else e.status
            return {**out, "value": e.value, "frequency": e.frequency,
                    "direction": e.direction, "residual": e.residual, "status": status,
                    "message": e.message}
        return evaluate


#: the generic analyses (any model); LCO amplitudes register here (module docstring)
GENERIC = {"eigenvalues": SystemEigenvalues, "equilibrium": SystemEquilibrium,
           "hopf": SystemHopf}


def model_analyses(model: str) -> dict:
    """{name: factory} that the runtime package of ``model`` adds (``SWEEP_ANALYSES``)."""
    spec = importlib.util.find_spec(f"{__package__.rsplit('.', 1)[0]}.models.{model}")
    if spec is None:
        return {}
    module = importlib.import_module(f"{__package__.rsplit('.', 1)[0]}.models.{model}")
    return dict(getattr(module, "SWEEP_ANALYSES", {}))


def names(model: str, path=None) -> tuple:
    """Every analysis available for ``model``."""
    own = model_analyses(model) if path is None else {}
    return tuple(sorted(set(GENERIC) | set(own)))


def _along(text) -> tuple:
    if not isinstance(text, str) or text.count(":") != 3:
        raise ValueError(f"setting `along` must be NAME:LO:HI:N (the scanned parameter), got "
                         f"{text!r}")
    name, lo, hi, n = text.split(":")
    try:
        lo_f, hi_f, n_i = float(lo), float(hi), int(n)
    except ValueError:
        raise ValueError(f"setting `along` must be NAME:LO:HI:N, got {text!r}") from None
    if not (math.isfinite(lo_f) and math.isfinite(hi_f) and hi_f > lo_f):
        raise ValueError(f"setting `along`: the range of `{name}` must be finite and "
                         f"increasing, got {lo} {hi}")
    if n_i < 2:
        raise ValueError(f"setting `along`: N must be >= 2, got {n_i}")
    return name, lo_f, hi_f, n_i


def analysis(model: str, name: str, *, values=None, options=None, settings=None,
             system=None, preset=None, switches=None, path=None) -> Analysis:
    """The analysis ``name`` of ``model`` with fixed ``values``, ``options`` (readings) and
    analysis ``settings`` (e.g. ``{"along": "v:0:100:201"}`` for ``hopf``).

    A model's own analysis (``SWEEP_ANALYSES``) takes precedence over a generic one of the
    same name. Raises ValueError naming an unknown model, analysis, parameter, option or
    setting.
    """
    from ..loader import available_models
    known = available_models(path)
    if model not in known:
        raise ValueError(f"unknown model `{model}`; models: {backticked(known)}")
    settings = dict(settings or {})
    own = model_analyses(model) if path is None else {}
    if name in own:
        if system is not None or preset is not None or switches:
            raise ValueError(f"the `{name}` analysis of `{model}` takes no --system, "
                             f"--preset or --switch (its own parameters and readings)")
        return own[name](values=dict(values or {}), options=dict(options or {}),
                         settings=settings)
    if name not in GENERIC:
        raise ValueError(f"unknown analysis `{name}` of model `{model}`; analyses: "
                         f"{backticked(names(model, path))}")
    from ..system import System
    s = System(model, system, preset=preset, values=dict(values or {}),
               options=dict(options or {}), switches=dict(switches or {}), path=path)
    common = dict(model=model, system=s.system, preset=preset, values=_pairs(s.values),
                  options=_pairs(s.options), switches=_pairs(s.switches),
                  path=None if path is None else str(path), inputs=tuple(s.names))
    allowed = {"hopf": ("along",)}.get(name, ())
    bad = [k for k in settings if k not in allowed]
    if bad:
        raise ValueError(f"unknown setting(s) {backticked(bad)} of the `{name}` analysis"
                         + (f"; settings: {backticked(allowed)}" if allowed else
                            " (it takes none)"))
    if name == "hopf":
        if "along" not in settings:
            raise ValueError("the `hopf` analysis needs the setting `along=NAME:LO:HI:N` "
                             "(the parameter the stability scan runs along)")
        p, lo, hi, n = _along(settings["along"])
        s.index(p)
        inputs = tuple(k for k in s.names if k != p)
        return SystemHopf(**{**common, "inputs": inputs}, along=p, lo=lo, hi=hi, points=n)
    if name == "equilibrium":
        return SystemEquilibrium(**common, states=tuple(s.state_names))
    return SystemEigenvalues(**common)
