"""Measured dynamic-stall frames (pitch oscillations) and the eq. (21) errors of a model cycle.

A frame is one cycle of measured coefficients of an aerofoil pitching as
alpha = a0 + a1 sin(phase) at Mach number M and reduced frequency k. Seed 001, Section 3
compares the LB model with such frames by eq. (21): the rms over one cycle of model minus
experiment, on the experiment's own sample points, divided by the experiment's max - min.

File formats (read by :func:`read_frame`; several files may form one frame):

- **CSV with columns.** Comment lines ``# mach = 0.301``, ``# k = 0.098``,
  ``# alpha_mean_deg = 12``, ``# amplitude_deg = 9.9`` give the conditions; the first other
  line is a header naming the columns, then one row per point (commas or whitespace):
  ``phase_deg`` or ``alpha_deg`` (or both), and any of ``CL``, ``CD``, ``CM``, ``CN``, ``CC``.
  One file may hold every coefficient, or one file each.
- **JSON sidecar.** ``{"mach": ..., "k": ..., "alpha_mean_deg": ..., "amplitude_deg": ...,
  "coefficients": {"CL": {"file": "cl.txt", "layout": "rows"}, ...}}`` with files relative to
  the sidecar; layout ``"rows"`` is two whitespace-separated rows (alpha [deg], then the
  coefficient), ``"columns"`` a CSV as above without the conditions.

Points given against alpha are in loop order (the order they were traced around the loop);
the phase follows from alpha and the direction of travel: on the up-stroke (from the smallest
to the largest alpha, in loop order) phase = asin(u), on the down-stroke 180 deg - asin(u),
with u = (alpha - a0)/a1, then unwrapped to increase from the first point. Data errors
(missing columns, a phase that does not increase, alpha outside a0 -+ a1 by more than
:data:`RANGE_TOLERANCE` of a1 (e.g. radians given for degrees), coefficients beyond
:data:`COEFFICIENT_LIMIT`, conditions that do not match the requested case) are a
``ValueError`` naming the file and the line.
"""
from __future__ import annotations

import json
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ...errors import backticked
from .prescribed import eq21, read_lines

#: Coefficients a frame may hold (file column names) and the model's names.
COLUMNS = {"CL": "C_L", "CD": "C_D", "CM": "C_M", "CN": "C_N", "CC": "C_C"}
#: Conditions of a frame: key -> (what, tolerance of the match to a requested case).
CONDITIONS = {"mach": ("Mach number", 0.002), "k": ("reduced frequency", 0.001),
              "alpha_mean_deg": ("mean incidence [deg]", 0.05),
              "amplitude_deg": ("pitch amplitude [deg]", 0.05)}
#: alpha may exceed a0 -+ a1 by this fraction of a1 (digitisation) before it is an error.
RANGE_TOLERANCE = 0.05
#: |coefficient| above this is taken for wrong units (e.g. percent) [1].
COEFFICIENT_LIMIT = 10.0


@dataclass(frozen=True)
class FrameSeries:
    """One measured coefficient around the loop.

    Attributes
    ----------
    name : "CL", "CD", "CM", "CN" or "CC".
    phase_deg : (n,) phase of the motion [deg], increasing, spanning less than 360.
    alpha_deg : (n,) incidence [deg].
    values : (n,) the coefficient [1].
    source : "file:line" of the first point, for messages.
    """

    name: str
    phase_deg: np.ndarray = field(repr=False)
    alpha_deg: np.ndarray = field(repr=False)
    values: np.ndarray = field(repr=False)
    source: str = ""


@dataclass(frozen=True)
class MeasuredFrame:
    """A measured frame: its conditions and coefficient series.

    Attributes
    ----------
    mach, k, alpha_mean_deg, amplitude_deg : the conditions (M, k, a0 [deg], a1 [deg]).
    series : {name: FrameSeries}.
    sources : {condition: "file:line"} where each condition was read.
    """

    mach: float
    k: float
    alpha_mean_deg: float
    amplitude_deg: float
    series: dict = field(repr=False)
    sources: dict = field(repr=False, default_factory=dict)

    def check_conditions(self, mach: float, k: float, alpha_mean_deg: float,
                         amplitude_deg: float) -> None:
        """Raise a ValueError naming the file and line of the first condition that differs
        from the requested case by more than its tolerance (:data:`CONDITIONS`)."""
        asked = dict(mach=mach, k=k, alpha_mean_deg=alpha_mean_deg, amplitude_deg=amplitude_deg)
        for key, (what, tol) in CONDITIONS.items():
            have = getattr(self, key)
            if abs(have - asked[key]) > tol:
                raise ValueError(f"{self.sources.get(key, '?')}: the frame's {key} = {have:g} "
                                 f"({what}) does not match the requested {asked[key]:g} "
                                 f"(tolerance {tol:g})")

    def normal_force(self) -> FrameSeries:
        """C_N of the frame: given, or C_N = C_L cos(alpha) + C_D sin(alpha) on the C_L
        points with C_D interpolated (periodically in phase) onto them."""
        if "CN" in self.series:
            return self.series["CN"]
        if "CL" not in self.series or "CD" not in self.series:
            raise ValueError("the frame has neither CN nor both CL and CD")
        cl, cd = self.series["CL"], self.series["CD"]
        drag = np.interp(cl.phase_deg, cd.phase_deg, cd.values, period=360.0)
        a = np.radians(cl.alpha_deg)
        return FrameSeries("CN", cl.phase_deg, cl.alpha_deg,
                           cl.values * np.cos(a) + drag * np.sin(a), cl.source)

    def describe(self) -> dict:
        return {"mach": self.mach, "k": self.k, "alpha_mean_deg": self.alpha_mean_deg,
                "amplitude_deg": self.amplitude_deg,
                "points": {n: int(s.values.size) for n, s in self.series.items()}}


def eq21_errors(frame: MeasuredFrame, phase_deg, model: dict) -> dict:
    """Eq. (21) of each coefficient the frame and the model both have.

    Parameters
    ----------
    frame : the measured frame.
    phase_deg : (N,) phase grid of the model cycle [deg] (one period, increasing).
    model : {"C_N": (N,), "C_M": (N,), "C_L": (N,), ...} the model cycle on that grid.

    Returns
    -------
    dict ``{"delta_CN": ..., "delta_CM": ..., "delta_CL": ..., "delta_CD": ...}`` [fractions]:
    the model interpolated (periodically, linearly) at the frame's phases, rms of model minus
    frame over the frame's points divided by the frame's max - min; None where the frame lacks
    the coefficient (C_N needs CN, or CL and CD).
    """
    out = {}
    for key, name in (("CN", "C_N"), ("CM", "C_M"), ("CL", "C_L"), ("CD", "C_D")):
        try:
            s = frame.normal_force() if key == "CN" else frame.series[key]
        except (KeyError, ValueError):
            out[f"delta_{key}"] = None
            continue
        m = np.interp(s.phase_deg, np.asarray(phase_deg, float), np.asarray(model[name], float),
                      period=360.0)
        out[f"delta_{key}"] = eq21(m, s.values)
    return out


# -- reading ----------------------------------------------------------------------------------

_CONDITION_LINE = re.compile(r"^#\s*([A-Za-z_]+)\s*[=:]\s*(\S+)\s*$")


def _number(text, where):
    try:
        value = float(text)
    except ValueError:
        raise ValueError(f"{where}: not a number: {text!r}") from None
    if not math.isfinite(value):
        raise ValueError(f"{where}: not a finite number: {text!r}")
    return value


def _split(line):
    return [c for c in re.split(r"[,\s;]+", line.strip()) if c]


def _read_columns(path: Path, conditions: dict, sources: dict) -> dict:
    """{name: (phase or None, alpha or None, values, lines)} of a CSV with columns."""
    header, header_line, rows, lines = None, 0, [], []
    for lineno, raw in enumerate(read_lines(path, "data file"), 1):
        line = raw.strip()
        if not line:
            continue
        if line.startswith("#"):
            m = _CONDITION_LINE.match(line)
            if m and m.group(1) in CONDITIONS:
                conditions[m.group(1)] = _number(m.group(2), f"{path}:{lineno}")
                sources[m.group(1)] = f"{path}:{lineno}"
            continue
        cells = _split(line)
        if header is None:
            header, header_line = cells, lineno
            unknown = [c for c in header if c not in COLUMNS and c not in ("phase_deg",
                                                                        "alpha_deg")]
            if unknown:
                raise ValueError(f"{path}:{lineno}: unknown column(s) "
                                 + backticked(unknown) + "; columns are "
                                 "phase_deg, alpha_deg, " + ", ".join(COLUMNS))
            if "phase_deg" not in header and "alpha_deg" not in header:
                raise ValueError(f"{path}:{lineno}: missing column `phase_deg` or `alpha_deg`")
            if not any(c in COLUMNS for c in header):
                raise ValueError(f"{path}:{lineno}: missing coefficient column (one of "
                                 + ", ".join(COLUMNS) + ")")
            continue
        if len(cells) != len(header):
            raise ValueError(f"{path}:{lineno}: {len(cells)} values for the {len(header)} "
                             f"columns of line {header_line}")
        rows.append([_number(c, f"{path}:{lineno}") for c in cells])
        lines.append(lineno)
    if header is None or len(rows) < 4:
        raise ValueError(f"{path}: needs a header row and at least 4 points")
    data = np.array(rows)
    col = {c: data[:, i] for i, c in enumerate(header)}
    return {name: (col.get("phase_deg"), col.get("alpha_deg"), col[name], lines)
            for name in header if name in COLUMNS}


def _read_rows(path: Path) -> tuple:
    """(alpha, values, lines) of the two-row layout (row 1 alpha [deg], row 2 coefficient)."""
    found = [(i, _split(ln)) for i, ln in enumerate(read_lines(path, "data file"), 1)
             if ln.strip() and not ln.strip().startswith("#")]
    if len(found) != 2:
        raise ValueError(f"{path}: expected two rows (alpha [deg], then the coefficient), "
                         f"found {len(found)}")
    (la, ra), (lc, rc) = found
    if len(ra) != len(rc):
        raise ValueError(f"{path}:{lc}: {len(rc)} values for the {len(ra)} incidences of "
                         f"line {la}")
    alpha = np.array([_number(v, f"{path}:{la}") for v in ra])
    values = np.array([_number(v, f"{path}:{lc}") for v in rc])
    return alpha, values, [la] * len(ra), lc


def _phase_from_alpha(alpha, a0, a1, where, lines):
    """Phase [deg] of points in loop order from alpha and the direction of travel."""
    u = (alpha - a0) / a1
    bad = np.flatnonzero(np.abs(u) > 1 + RANGE_TOLERANCE)
    if bad.size:
        i = int(bad[0])
        raise ValueError(f"{where}:{lines[i]}: alpha = {alpha[i]:g} deg (point {i + 1}) is "
                         f"outside a0 -+ a1 = {a0 - a1:g}..{a0 + a1:g} deg (units? alpha is "
                         "read in degrees)")
    base = np.degrees(np.arcsin(np.clip(u, -1.0, 1.0)))
    n = alpha.size
    i_min, i_max = int(np.argmin(alpha)), int(np.argmax(alpha))
    up = np.zeros(n, bool)
    i = i_min
    while True:                       # from the lowest to the highest point, in loop order
        up[i] = True
        if i == i_max:
            break
        i = (i + 1) % n
    phase = np.where(up, base, 180.0 - base)
    return phase


def _unwrapped(phase, where, lines, name):
    """Phase unwrapped to increase from the first point; a decrease is a data error."""
    phase = np.asarray(phase, float)
    out = phase[0] + np.mod(phase - phase[0], 360.0)
    d = np.diff(out)
    if np.any(d <= 0) or out[-1] - out[0] >= 360.0:
        i = int(np.argmax(d <= 0)) + 1 if np.any(d <= 0) else out.size - 1
        raise ValueError(f"{where}:{lines[i]}: the phase of {name} does not increase around "
                         f"the loop at point {i + 1} ({out[i - 1]:.3g} then {out[i]:.3g} deg): "
                         "points must be in loop order (one cycle, no repeats)")
    return out


def _series(name, phase, alpha, values, a0, a1, where, lines) -> FrameSeries:
    if np.any(np.abs(values) > COEFFICIENT_LIMIT):
        i = int(np.argmax(np.abs(values) > COEFFICIENT_LIMIT))
        raise ValueError(f"{where}:{lines[i]}: {name} = {values[i]:g} (point {i + 1}) exceeds "
                         f"{COEFFICIENT_LIMIT:g} in magnitude (units? coefficients are "
                         "fractions, not percent)")
    if phase is None:
        phase = _phase_from_alpha(alpha, a0, a1, where, lines)
    else:
        alpha_from_phase = a0 + a1 * np.sin(np.radians(phase))
        if alpha is not None and np.any(np.abs(alpha - alpha_from_phase) >
                                        RANGE_TOLERANCE * a1 + 0.5):
            i = int(np.argmax(np.abs(alpha - alpha_from_phase)))
            raise ValueError(f"{where}:{lines[i]}: alpha = {alpha[i]:g} deg disagrees with "
                             f"a0 + a1 sin(phase) = {alpha_from_phase[i]:g} deg")
        alpha = alpha_from_phase if alpha is None else alpha
    phase = _unwrapped(phase, where, lines, name)
    return FrameSeries(name, phase, np.asarray(alpha, float), np.asarray(values, float),
                       f"{where}:{lines[0]}")


def _json_line(text: str, key: str) -> int:
    for i, line in enumerate(text.splitlines(), 1):
        if f'"{key}"' in line:
            return i
    return 1


def read_frame(paths) -> MeasuredFrame:
    """Read one measured frame from one or more files (CSV or JSON sidecar, see the module
    docstring).

    Raises
    ------
    ValueError
        Unreadable file, missing column or condition, a coefficient given twice, a
        non-increasing phase, units out of range, conflicting conditions; each naming the
        file and the line.
    """
    if isinstance(paths, (str, Path)):
        paths = [paths]
    paths = [Path(p).expanduser() for p in paths]
    if not paths:
        raise ValueError("no data file given")
    conditions, sources, raw = {}, {}, []
    for path in paths:
        if not path.is_file():
            raise ValueError(f"{path}: no such data file")
        if path.suffix.lower() == ".json":
            text = "\n".join(read_lines(path, "frame sidecar"))
            try:
                meta = json.loads(text)
            except json.JSONDecodeError as exc:
                raise ValueError(f"{path}:{exc.lineno}: not valid JSON ({exc.msg})") from None
            if not isinstance(meta, dict) or not isinstance(meta.get("coefficients"), dict):
                raise ValueError(f"{path}:1: a frame sidecar needs an object with "
                                 "\"coefficients\"")
            for key in CONDITIONS:
                if key in meta:
                    where = f"{path}:{_json_line(text, key)}"
                    value = _number(str(meta[key]), where)
                    if key in conditions and conditions[key] != value:
                        raise ValueError(f"{where}: {key} = {value:g} conflicts with "
                                         f"{sources[key]} ({conditions[key]:g})")
                    conditions[key], sources[key] = value, where
            for name, spec in meta["coefficients"].items():
                where = f"{path}:{_json_line(text, name)}"
                if name not in COLUMNS:
                    raise ValueError(f"{where}: unknown coefficient `{name}`; coefficients are "
                                     + ", ".join(COLUMNS))
                if not isinstance(spec, dict) or "file" not in spec:
                    raise ValueError(f"{where}: coefficient `{name}` needs a \"file\"")
                target = path.parent / spec["file"]
                layout = spec.get("layout", "columns")
                if layout == "rows":
                    if not target.is_file():
                        raise ValueError(f"{where}: no such data file {target}")
                    alpha, values, lines, _ = _read_rows(target)
                    raw.append((name, None, alpha, values, str(target), lines))
                elif layout == "columns":
                    if not target.is_file():
                        raise ValueError(f"{where}: no such data file {target}")
                    cols = _read_columns(target, {}, {})
                    if name not in cols:
                        raise ValueError(f"{target}: missing column `{name}`")
                    ph, al, va, lines = cols[name]
                    raw.append((name, ph, al, va, str(target), lines))
                else:
                    raise ValueError(f"{where}: layout must be \"rows\" or \"columns\", got "
                                     f"{layout!r}")
        else:
            found = {}
            cols = _read_columns(path, found, sources)
            for key, value in found.items():
                if key in conditions and conditions[key] != value:
                    raise ValueError(f"{sources[key]}: {key} = {value:g} conflicts with an "
                                     f"earlier file ({conditions[key]:g})")
                conditions[key] = value
            for name, (ph, al, va, lines) in cols.items():
                raw.append((name, ph, al, va, str(path), lines))
    missing = [k for k in CONDITIONS if k not in conditions]
    if missing:
        raise ValueError(f"{paths[0]}:1: missing condition(s) " + ", ".join(missing)
                         + " (a '# name = value' header line or a sidecar key)")
    a0, a1 = conditions["alpha_mean_deg"], conditions["amplitude_deg"]
    if not a1 > 0:
        raise ValueError(f"{sources['amplitude_deg']}: amplitude_deg must be > 0, got {a1:g}")
    series = {}
    for name, ph, al, va, where, lines in raw:
        if name in series:
            raise ValueError(f"{where}:{lines[0]}: coefficient {name} given twice (also "
                             f"{series[name].source})")
        series[name] = _series(name, ph, al, va, a0, a1, where, lines)
    return MeasuredFrame(mach=conditions["mach"], k=conditions["k"], alpha_mean_deg=a0,
                         amplitude_deg=a1, series=series, sources=sources)


#: The packaged frame: NASA TM-84245 frame 10022 (NACA 0012, 12 + 9.9 sin, k = 0.098,
#: M = 0.301; C_L, C_M, C_D against alpha), see its README for provenance and licence.
FRAME_10022 = Path(__file__).parent / "data" / "naca0012_frame10022" / "frame.json"


def frame_10022() -> MeasuredFrame:
    """The packaged NASA TM-84245 frame 10022 (McAlister, Pucci, McCroskey and Carr, "An
    experimental study of dynamic stall on advanced airfoil sections, Volume 2", 1982)."""
    return read_frame(FRAME_10022)
