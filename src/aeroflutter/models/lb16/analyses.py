"""Model B's analyses for the sweep engine (:mod:`aeroflutter.sweeps`).

* ``fixed-point``: the eq. (22) fixed point (root nearest theta0), its region, distances to
  the discontinuity surfaces and the largest real part of both systems' eigenvalues;
* ``hopf``: the flutter boundaries mu_f, mu_s of both systems along mu
  (:func:`~aeroflutter.models.lb16.hopf.find_hopf_points`), with any Table 1 constant as an
  input (the uncertainty study, :mod:`.uncertainty`);
* ``forced``: the eq. (21) errors of the forced plunge oscillation
  (:func:`~aeroflutter.models.lb16.forced.forced_oscillation`).

Inputs are named as the ``lb`` commands' flags: ``theta0_deg``, ``mach``, ``omega_bar``,
``mu``, ``u_xi`` (U* = omega_bar U_xi; default 3.8 M/0.3, spec item 16), the structure
(``x_theta`` ... ``a_sound``) and the Table 1 constants by field name (``CN_alpha``,
``alpha_10``, ...; default: Table 1 at the Mach number). :func:`build_model` is the one
place where an analysis builds its model (a solver option such as a kernel choice is passed
through there).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

from ...errors import backticked
from ...sweeps.protocol import Analysis
from .hopf import find_hopf_points
from .model import LB16
from .parameters import SPEC_DEFAULTS, LBOptions, LBParameters
from .table import ROW_FIELDS, table_row

#: Table 1 constants that an analysis can vary (D_f is not used by the lb16 equations)
TABLE_INPUTS = tuple(f for f in ROW_FIELDS if f != "D_f")
#: flow and structure inputs
FLOW_INPUTS = ("theta0_deg", "mach", "omega_bar", "mu", "u_xi", *SPEC_DEFAULTS)


def build_model(row: dict, options: LBOptions) -> LB16:
    """The model B instance at one row: flow, structure and (possibly perturbed) Table 1
    constants. The one place where the analyses build their model."""
    structure = {k: row[k] for k in SPEC_DEFAULTS if k in row}
    params = LBParameters.from_spec(row["theta0_deg"], row["mach"], row["omega_bar"],
                                    row.get("mu", 1.0), u_xi=row.get("u_xi"), **structure)
    changed = {k: float(row[k]) for k in TABLE_INPUTS if k in row}
    table = replace(table_row(params.M), **changed) if changed else None
    return LB16(params, options, table=table)


@dataclass(frozen=True)
class _LBAnalysis(Analysis):
    """Common part: fixed values (sorted pairs) and readings (:class:`LBOptions` fields)."""

    values: tuple
    options: tuple

    required = ("theta0_deg", "mach", "omega_bar", "mu")

    def check_inputs(self, names) -> None:
        super().check_inputs(names)
        missing = [n for n in self.required if n not in names and n not in dict(self.values)]
        if missing:
            raise ValueError(f"the `{self.name}` analysis of lb16 needs {backticked(missing)}: "
                             f"vary it or fix it (--set NAME=VALUE)")

    def row(self, row: dict) -> dict:
        return {**dict(self.values), **row}

    @property
    def lb_options(self) -> LBOptions:
        return LBOptions(**dict(self.options))


@dataclass(frozen=True)
class FixedPointAnalysis(_LBAnalysis):
    """The fixed point, its region and both systems' stability (:meth:`LB16.stability`)."""

    name = "fixed-point"
    inputs = FLOW_INPUTS + TABLE_INPUTS
    outputs = (("theta_deg", "float"), ("region", "int"), ("x9_minus_CN1", "float"),
               ("x13_minus_alpha1", "float"), ("max_real_full", "float"),
               ("max_real_simplified", "float"), ("residual", "float"))
    ok = ("converged", "near-boundary")

    def build(self):
        options = self.lb_options

        def evaluate(row):
            model = build_model(self.row(row), options)
            fp = model.find_fixed_point()
            out = {"status": fp.status, "message": fp.message}
            if fp.status == "no-root":
                return out
            st = model.stability(fp, other_branch=False)   # its outputs: the frozen side
            return {**out, "theta_deg": fp.theta_deg, "region": fp.region,
                    "x9_minus_CN1": fp.x9_minus_CN1, "x13_minus_alpha1": fp.x13_minus_alpha1,
                    "max_real_full": st.eigenvalues_full.real.max(),
                    "max_real_simplified": st.eigenvalues_simplified.real.max(),
                    "residual": fp.residual}
        return evaluate


@dataclass(frozen=True)
class HopfAnalysis(_LBAnalysis):
    """The flutter boundary mu of each system in ``mu_range`` (find_hopf_points, no l1).

    Attributes
    ----------
    systems : ("full", "simplified") or one of them.
    mu_range : (lo, hi) searched [1]. fast : the fast route of find_hopf_points.
    """

    systems: tuple = ("full", "simplified")
    mu_range: tuple = (1.0, 5000.0)
    fast: bool = True

    name = "hopf"
    inputs = tuple(n for n in FLOW_INPUTS if n != "mu") + TABLE_INPUTS
    required = ("theta0_deg", "mach", "omega_bar")
    outputs = (("mu_f", "float"), ("mu_s", "float"), ("delta_mu", "float"),
               ("omega_f", "float"), ("omega_s", "float"), ("region_f", "int"),
               ("region_s", "int"), ("kind_f", "str"), ("kind_s", "str"),
               ("status_f", "str"), ("status_s", "str"))

    def build(self):
        options = self.lb_options

        def evaluate(row):
            model = build_model(self.row(row), options)
            out, bad, msgs = {}, [], []
            for system in self.systems:
                tag = system[0]
                res = find_hopf_points(model, system, self.mu_range, lyapunov=False,
                                       fast=self.fast)
                fl = res.flutter if res.status == "ok" else None
                out[f"status_{tag}"] = res.status
                if fl is not None:
                    out.update({f"mu_{tag}": fl.mu, f"omega_{tag}": fl.omega,
                                f"region_{tag}": fl.region, f"kind_{tag}": fl.kind})
                else:
                    bad.append(res.status)
                msgs.append(res.message)
            if out.get("mu_f") is not None and out.get("mu_s") is not None:
                out["delta_mu"] = out["mu_f"] - out["mu_s"]
            return {**out, "status": bad[0] if bad else "ok", "message": "; ".join(msgs)}
        return evaluate


@dataclass(frozen=True)
class ForcedAnalysis(_LBAnalysis):
    """eq. (21) errors of the forced plunge xi = sin(kS) at fixed incidence theta."""

    name = "forced"
    inputs = ("theta_deg", "k", "mach")
    required = ("theta_deg", "k", "mach")
    outputs = (("delta_CL", "float"), ("delta_CM", "float"), ("lag_S_CL", "float"),
               ("lag_S_CM", "float"), ("cycles", "int"))
    ok = ("converged",)

    def build(self):
        from .forced import forced_oscillation
        options = self.lb_options

        def evaluate(row):
            r = self.row(row)
            c = forced_oscillation(r["theta_deg"], r["k"], r["mach"], options)
            return {"delta_CL": c.delta_CL, "delta_CM": c.delta_CM, "lag_S_CL": c.lag_S_CL,
                    "lag_S_CM": c.lag_S_CM, "cycles": c.cycles, "status": c.status,
                    "message": c.message}
        return evaluate


_SETTINGS = {"hopf": {"system": "both", "mu_lo": 1.0, "mu_hi": 5000.0, "fast": "true"}}
_CLASSES = {"fixed-point": FixedPointAnalysis, "hopf": HopfAnalysis, "forced": ForcedAnalysis}


def _factory(name):
    cls = _CLASSES[name]

    def make(values, options, settings):
        allowed = _SETTINGS.get(name, {})
        bad = [k for k in settings if k not in allowed]
        if bad:
            raise ValueError(f"unknown setting(s) {backticked(bad)} of the `{name}` analysis of "
                             f"lb16" + (f"; settings: {backticked(allowed)}" if allowed else
                                        " (it takes none)"))
        unknown = [k for k in values if k not in cls.inputs]
        if unknown:
            raise ValueError(f"{backticked(unknown)} is not an input of the `{name}` analysis of "
                             f"lb16; its inputs are {backticked(cls.inputs)}")
        opts = LBOptions.from_strings(dict(options)) if options else LBOptions()
        given = tuple(sorted((f, getattr(opts, f)) for f in opts.__dataclass_fields__))
        vals = tuple(sorted((k, float(v)) for k, v in values.items()))
        if name != "hopf":
            return cls(vals, given)
        s = {**allowed, **settings}
        if s["system"] not in ("both", "full", "simplified"):
            raise ValueError(f"setting `system` must be both, full or simplified, got "
                             f"{s['system']!r}")
        lo, hi = float(s["mu_lo"]), float(s["mu_hi"])
        if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo < hi):
            raise ValueError(f"settings `mu_lo`, `mu_hi` must satisfy 0 < mu_lo < mu_hi, got "
                             f"{lo}, {hi}")
        fast = str(s["fast"]).lower()
        if fast not in ("true", "false"):
            raise ValueError(f"setting `fast` must be true or false, got {s['fast']!r}")
        systems = ("full", "simplified") if s["system"] == "both" else (s["system"],)
        return HopfAnalysis(vals, given, systems, (lo, hi), fast == "true")
    return make


SWEEP_ANALYSES = {name: _factory(name) for name in _CLASSES}
