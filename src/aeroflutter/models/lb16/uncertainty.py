"""How uncertain model B's flutter boundary is when the Leishman-Beddoes constants are.

Monte Carlo over the Table 1 constants of seed 001 (:data:`~.analyses.TABLE_INPUTS`: every
row of Table 1 that enters the lb16 equations; D_f does not): each constant is an
independent normal variable around its Table 1 value at the Mach number, with a relative
standard deviation ``spread`` (or the distributions of a user file, :func:`read_distributions`),
drawn from one seed (:meth:`~aeroflutter.sweeps.Samples.draw`). Every sample's flutter
boundaries mu_f (full system) and mu_s (simplified) come from the ``hopf`` analysis of the
sweep engine (:class:`~.analyses.HopfAnalysis`: :func:`~.hopf.find_hopf_points` along mu,
its fast route, no Lyapunov coefficients), on any executor.

The result gives, over the samples where both boundaries were found, the quantiles of mu_f,
mu_s and delta mu = mu_f - mu_s (signed), and Spearman's rank correlation of each constant
with each of them (which constants the spread comes from; with independent inputs and a
monotone response rho^2 ranks the constants' shares of the variance). Sobol indices are not
computed: a Saltelli design costs N (2 d + 2) = 26 N Hopf searches for d = 12 constants, and
the rank correlations already rank the constants from the same N samples. A sample whose
search fails (no crossing, not converged, an unphysical constant) is a counted failure row
with its status, never dropped.

The perturbed constants reach the model through :func:`~.analyses.build_model`
(``LB16(..., table=row)``), the one place a solver option such as a kernel is passed through.
"""
from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ...errors import backticked
from ...jsonout import json_number
from ...sweeps import Samples, sweep
from ...sweeps.inputs import Distribution
from .analyses import TABLE_INPUTS, HopfAnalysis
from .parameters import LBOptions, LBParameters
from .table import table_row

#: the quantities summarised
QUANTITIES = ("mu_f", "mu_s", "delta_mu")
#: quantiles reported (name, level)
QUANTILES = (("q05", 0.05), ("q25", 0.25), ("median", 0.5), ("q75", 0.75), ("q95", 0.95))


def spread_distributions(mach: float, spread: float, names=TABLE_INPUTS) -> tuple:
    """Normal(v, spread |v|) for every constant v of Table 1 at ``mach``."""
    if not (isinstance(spread, (int, float)) and math.isfinite(spread) and 0 <= spread < 1):
        raise ValueError(f"`spread` must be a relative standard deviation in [0, 1), got "
                         f"{spread!r}")
    row = table_row(mach)
    return tuple(Distribution(n, "normal", getattr(row, n), spread * abs(getattr(row, n)))
                 for n in names)


def _entry(name, spec: dict, row, where) -> Distribution:
    if name not in TABLE_INPUTS:
        raise ValueError(f"{where}: `{name}` is not a Table 1 constant of the lb16 equations; "
                         f"constants: {backticked(TABLE_INPUTS)}")
    kind = str(spec.get("distribution", "normal"))
    if kind == "normal":
        mean = float(spec.get("mean", getattr(row, name)))
        if "sd" in spec and "relative_sd" in spec:
            raise ValueError(f"{where}: `{name}` gives both `sd` and `relative_sd`")
        if "sd" in spec:
            sd = float(spec["sd"])
        elif "relative_sd" in spec:
            sd = float(spec["relative_sd"]) * abs(mean)
        else:
            raise ValueError(f"{where}: the normal distribution of `{name}` needs `sd` or "
                             f"`relative_sd`")
        return Distribution(name, "normal", mean, sd)
    if kind == "uniform":
        if "lo" not in spec or "hi" not in spec:
            raise ValueError(f"{where}: the uniform distribution of `{name}` needs `lo` and "
                             f"`hi`")
        return Distribution(name, "uniform", float(spec["lo"]), float(spec["hi"]))
    raise ValueError(f"{where}: `{name}`: distribution must be normal or uniform, got {kind!r}")


def read_distributions(path, mach: float) -> tuple:
    """Distributions of some Table 1 constants from a file (the others stay at Table 1).

    TOML: one table per constant, e.g. ``[CN_alpha]`` with ``distribution = "normal"``,
    ``sd = 0.3`` or ``relative_sd = 0.05`` and an optional ``mean`` (default: Table 1 at
    ``mach``); or ``distribution = "uniform"`` with ``lo`` and ``hi``. CSV: the header
    ``name,distribution,a,b`` (a, b = mean, sd or lo, hi; an empty mean is Table 1's).
    """
    path = Path(path).expanduser()
    row = table_row(mach)
    where = f"`{path}`"
    try:
        text = path.read_text()
    except OSError as exc:
        raise ValueError(f"cannot read the distributions file {where}: "
                         f"{exc.strerror or exc}") from None
    out = []
    if path.suffix.lower() == ".toml":
        try:
            import tomllib
        except ImportError:      # Python 3.10
            raise ValueError("a TOML distributions file needs Python >= 3.11 (tomllib); "
                             "use the CSV form") from None
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise ValueError(f"{where} is not valid TOML: {exc}") from None
        for name, spec in data.items():
            if not isinstance(spec, dict):
                raise ValueError(f"{where}: `{name}` must be a table ([{name}])")
            out.append(_entry(name, spec, row, where))
    elif path.suffix.lower() == ".csv":
        rows = list(csv.DictReader(text.splitlines()))
        if not rows or set(rows[0]) != {"name", "distribution", "a", "b"}:
            raise ValueError(f"{where}: the CSV form needs the header name,distribution,a,b")
        for r in rows:
            kind = r["distribution"].strip()
            keys = ("mean", "sd") if kind == "normal" else ("lo", "hi")
            spec = {"distribution": kind}
            for k, v in zip(keys, (r["a"].strip(), r["b"].strip())):
                if v:
                    try:
                        spec[k] = float(v)
                    except ValueError:
                        raise ValueError(f"{where}: `{r['name']}`: {k} {v!r} is not a "
                                         f"number") from None
            out.append(_entry(r["name"].strip(), spec, row, where))
    else:
        raise ValueError(f"{where}: a distributions file is .toml or .csv")
    if not out:
        raise ValueError(f"{where} gives no distribution")
    names = [d.name for d in out]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise ValueError(f"{where}: {backticked(dup)} given twice")
    return tuple(out)


@dataclass(frozen=True)
class UncertaintyStudy:
    """The Monte Carlo study of one case.

    Attributes
    ----------
    case : {"theta0_deg", "mach", "omega_bar", "mu_range", "systems"}.
    seed : the random seed. distributions : the inputs' distributions (dicts).
    samples : row dicts (index, every perturbed constant, mu_f, mu_s, delta_mu [1], status,
        status_f, status_s, message), index order.
    summary : {quantity: {"n", "mean", "sd", "q05", ..., "q95"}} over the ok samples
        (None entries when there are none).
    rank_correlations : {constant: {quantity: Spearman rho or None}}.
    failures : {"count": n, "by_status": {status: n}}.
    """

    case: dict
    seed: int
    distributions: tuple
    samples: tuple
    summary: dict
    rank_correlations: dict
    failures: dict

    def to_dict(self) -> dict:
        """Strict-JSON form (no NaN: missing values are None, with the sample's status)."""
        return {"case": self.case, "seed": self.seed, "distributions": list(self.distributions),
                "samples": list(self.samples), "summary": self.summary,
                "rank_correlations": self.rank_correlations, "failures": self.failures,
                "method": ("independent draws of the Table 1 constants; find_hopf_points "
                           "along mu (fast route) per sample; Spearman rank correlations")}


def _summary(values: np.ndarray) -> dict:
    if values.size == 0:
        return {"n": 0, "mean": None, "sd": None, **{k: None for k, _ in QUANTILES}}
    return {"n": int(values.size), "mean": float(values.mean()),
            "sd": float(values.std(ddof=1)) if values.size > 1 else None,
            **{k: float(np.quantile(values, q)) for k, q in QUANTILES}}


def _spearman(x: np.ndarray, y: np.ndarray):
    from scipy.stats import spearmanr
    if x.size < 3 or np.ptp(x) == 0 or np.ptp(y) == 0:
        return None
    rho = spearmanr(x, y).statistic
    return json_number(rho)          # None where rho is undefined (NaN)


def uncertainty_study(theta0_deg: float, mach: float, omega_bar: float, samples: int, *,
                      spread: float = 0.05, seed: int = 0, distributions=None,
                      system: str = "both", mu_range=(1.0, 5000.0), options=None,
                      executor=None, out=None, progress: bool = False) -> UncertaintyStudy:
    """Monte Carlo of the flutter boundaries over the Table 1 constants (module docstring).

    Parameters
    ----------
    theta0_deg, mach, omega_bar : the case [deg], [1], [1] (U* tied, spec item 16).
    samples : number of draws, >= 1.
    spread : relative standard deviation of every constant (ignored with ``distributions``).
    seed : the random seed (same seed, same samples, same result).
    distributions : Distribution objects replacing the spread (e.g. :func:`read_distributions`).
    system : "both", "full" or "simplified".
    mu_range : (lo, hi) of the mu searches.
    options : :class:`LBOptions` readings (default the spec's).
    executor, out, progress : as :func:`aeroflutter.sweeps.sweep` (``out``: the resumable
        CSV/Parquet file of the samples).
    """
    LBParameters.from_spec(theta0_deg, mach, omega_bar, mu_range[0])   # bad case: ValueError
    dists = tuple(distributions) if distributions else spread_distributions(mach, spread)
    points = Samples.draw(dists, samples, seed=seed)
    opts = options or LBOptions()
    systems = ("full", "simplified") if system == "both" else (system,)
    if system not in ("both", "full", "simplified"):
        raise ValueError(f"`system` must be both, full or simplified, got {system!r}")
    lo, hi = (float(v) for v in mu_range)
    if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo < hi):
        raise ValueError(f"`mu_range` must satisfy 0 < lo < hi, got {mu_range}")
    analysis = HopfAnalysis(
        tuple(sorted({"theta0_deg": float(theta0_deg), "mach": float(mach),
                      "omega_bar": float(omega_bar)}.items())),
        tuple(sorted((f, getattr(opts, f)) for f in opts.__dataclass_fields__)),
        systems, (lo, hi), True)
    res = sweep(analysis, points, executor=executor, progress=progress, out=out)
    names = points.names
    keep = ("index", *names, "mu_f", "mu_s", "delta_mu", "status", "status_f", "status_s",
            "message")
    rows = tuple({k: r[k] for k in keep} for r in res.rows)
    ok = [r for r in rows if r["status"] == "ok"]
    cols = {q: np.array([r[q] for r in ok if r[q] is not None], float) for q in QUANTITIES}
    summary = {q: _summary(cols[q]) for q in QUANTITIES}
    corr = {}
    for n in names:
        x = np.array([r[n] for r in ok], float)
        corr[n] = {}
        for q in QUANTITIES:
            sel = [i for i, r in enumerate(ok) if r[q] is not None]
            corr[n][q] = _spearman(x[sel], np.array([ok[i][q] for i in sel], float))
    by: dict = {}
    for r in rows:
        if r["status"] != "ok":
            by[r["status"]] = by.get(r["status"], 0) + 1
    case = {"theta0_deg": float(theta0_deg), "mach": float(mach), "omega_bar": float(omega_bar),
            "mu_range": [lo, hi], "systems": list(systems), "samples": int(samples)}
    return UncertaintyStudy(case, seed, tuple(d.describe() for d in dists), rows, summary,
                            corr, {"count": sum(by.values()), "by_status": dict(sorted(by.items()))})
