"""Model A's analyses for the sweep engine (:mod:`aeroflutter.sweeps`): the exact flutter
and divergence boundaries of :meth:`ThreeDof.boundaries` at every row."""
from __future__ import annotations

import math
from dataclasses import dataclass, fields

from ...errors import backticked
from ...sweeps.protocol import Analysis
from .model import ThreeDof, ThreeDofOptions, ThreeDofParameters

#: settings of the ``boundaries`` analysis and their defaults
SETTINGS = {"preset": "seed-baseline", "v_min": 0.0, "v_max": 100.0, "lock": ""}


@dataclass(frozen=True)
class Boundaries(Analysis):
    """The first flutter onset and divergence onset of model A in [v_min, v_max] (the exact,
    certified search of :meth:`ThreeDof.boundaries`).

    Attributes
    ----------
    preset : the starting parameters (:meth:`ThreeDofParameters.preset`).
    values : sorted (name, value) pairs on top of the preset.
    options : sorted (reading, value) pairs (:class:`ThreeDofOptions`).
    v_min, v_max : the speed range [m/s]. lock : DOFs held at zero.
    """

    preset: str
    values: tuple
    options: tuple
    v_min: float
    v_max: float
    lock: tuple

    name = "boundaries"
    inputs = tuple(f.name for f in fields(ThreeDofParameters))
    outputs = (("flutter_speed", "float"), ("flutter_frequency", "float"),
               ("divergence_speed", "float"), ("first_kind", "str"), ("first_speed", "float"),
               ("events", "int"), ("speed_error_bound", "float"))

    def build(self):
        base = ThreeDofParameters.preset(self.preset).with_values(**dict(self.values))
        options = ThreeDofOptions.from_pairs(dict(self.options))

        def evaluate(row):
            model = ThreeDof(base.with_values(**row), options, lock=self.lock)
            res = model.boundaries(self.v_min, self.v_max)
            first = {}
            for e in res.events:
                first.setdefault(e.kind, e)
            fl, dv = first.get("flutter-onset"), first.get("divergence-onset")
            onset = res.first_instability
            bound = max((e.speed_error_bound for e in res.events), default=None)
            return {"flutter_speed": None if fl is None else fl.speed,
                    "flutter_frequency": None if fl is None else fl.frequency,
                    "divergence_speed": None if dv is None else dv.speed,
                    "first_kind": None if onset is None else onset.kind,
                    "first_speed": None if onset is None else onset.speed,
                    "events": len(res.events), "speed_error_bound": bound,
                    "status": "ok" if res.status == 0 else "undecided",
                    "message": res.message}
        return evaluate


def boundaries(values, options, settings) -> Boundaries:
    """The ``boundaries`` analysis (settings :data:`SETTINGS`); names checked here."""
    bad = [k for k in settings if k not in SETTINGS]
    if bad:
        raise ValueError(f"unknown setting(s) {backticked(bad)} of the "
                         f"`boundaries` analysis; settings: "
                         f"{backticked(SETTINGS)}")
    s = {**SETTINGS, **settings}
    v_min, v_max = float(s["v_min"]), float(s["v_max"])
    if not (math.isfinite(v_min) and math.isfinite(v_max) and 0 <= v_min < v_max):
        raise ValueError(f"settings `v_min`, `v_max` must satisfy 0 <= v_min < v_max, got "
                         f"{v_min}, {v_max}")
    lock = tuple(x for x in str(s["lock"]).split(",") if x)
    # validate now (names, values, readings, locked DOFs), not in the workers
    params = ThreeDofParameters.preset(str(s["preset"])).with_values(
        **{k: float(v) for k, v in values.items()})
    ThreeDof(params, ThreeDofOptions.from_pairs(dict(options)), lock=lock)
    return Boundaries(str(s["preset"]), tuple(sorted((k, float(v)) for k, v in values.items())),
                      tuple(sorted(options.items())), v_min, v_max, lock)


SWEEP_ANALYSES = {"boundaries": boundaries}
