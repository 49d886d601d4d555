"""The points of a sweep: a cartesian :class:`Grid` of named axes or a :class:`Samples` table.

Both give rows ``(index, {name: value})`` with a deterministic ``index`` (row-major position
in the grid, row number in the table): the index is what makes a sweep resumable (a row
already in the output file is never recomputed) and its output order independent of the
executor. ``digest`` identifies the points, so that a sweep resumed into a file written by
another grid or table is refused.
"""
from __future__ import annotations

import hashlib
from dataclasses import dataclass

import numpy as np

from ..errors import backticked, finite_float

#: largest number of rows of one sweep (a guard against a mistyped N)
MAX_ROWS = 10_000_000


def _digest(names, columns) -> str:
    h = hashlib.sha256()
    for name, col in zip(names, columns):
        h.update(name.encode() + b"\0")
        h.update(np.ascontiguousarray(col, dtype="<f8").tobytes())
    return h.hexdigest()[:16]


class Points:
    """Common interface of :class:`Grid` and :class:`Samples`.

    Attributes
    ----------
    names : the varied input names, in column order.
    size : number of rows.
    """

    names: tuple
    size: int

    def row(self, index: int) -> dict:  # pragma: no cover - abstract
        raise NotImplementedError

    def rows(self, indices) -> list:
        """[(index, {name: value}), ...] for ``indices``."""
        return [(int(i), self.row(int(i))) for i in indices]

    @property
    def digest(self) -> str:  # pragma: no cover - abstract
        raise NotImplementedError

    def describe(self) -> dict:  # pragma: no cover - abstract
        raise NotImplementedError


@dataclass(frozen=True)
class Axis:
    """One axis of a grid: ``n`` values from ``lo`` to ``hi`` (linear or log spacing)."""

    name: str
    lo: float
    hi: float
    n: int
    scale: str = "linear"

    @property
    def values(self) -> np.ndarray:
        if self.n == 1:
            return np.array([self.lo])
        if self.scale == "log":
            return np.geomspace(self.lo, self.hi, self.n)
        return np.linspace(self.lo, self.hi, self.n)


def parse_axis(text: str) -> Axis:
    """``NAME=LO:HI:N`` (or ``NAME=LO:HI:N:log``) -> :class:`Axis`; ValueError naming it."""
    if "=" not in text:
        raise ValueError(f"malformed grid axis `{text}`: expected NAME=LO:HI:N")
    name, spec = (s.strip() for s in text.split("=", 1))
    parts = spec.split(":")
    if not name or len(parts) not in (3, 4):
        raise ValueError(f"malformed grid axis `{text}`: expected NAME=LO:HI:N[:log]")
    scale = parts[3] if len(parts) == 4 else "linear"
    try:
        n = int(parts[2])
    except ValueError:
        raise ValueError(f"grid axis `{name}`: N must be an integer, got {parts[2]!r}") from None
    return Axis(name, parts[0], parts[1], n, scale)   # checked by Grid


class Grid(Points):
    """The cartesian product of named axes, row-major (the last axis varies fastest).

    Parameters
    ----------
    axes : :class:`Axis` objects, ``NAME=LO:HI:N[:log]`` strings, or a mapping
        {name: (lo, hi, n)} or {name: explicit values}.

    Raises
    ------
    ValueError
        No axis, a repeated name, a non-finite bound, N < 1, lo = hi with N > 1, a log axis
        with lo <= 0, an empty or non-finite explicit list: each naming the axis.
    """

    def __init__(self, axes):
        if isinstance(axes, dict):
            items = []
            for name, spec in axes.items():
                if isinstance(spec, tuple) and len(spec) in (3, 4) and \
                        isinstance(spec[2], (int, np.integer)):
                    items.append(Axis(name, *spec))
                else:
                    items.append((name, spec))
        else:
            items = [parse_axis(a) if isinstance(a, str) else a for a in axes]
        if not items:
            raise ValueError("the grid is empty: give at least one axis NAME=LO:HI:N")
        names, cols, desc = [], [], []
        for item in items:
            if isinstance(item, Axis):
                name, col, d = self._axis(item)
            else:
                name, values = item
                try:
                    col = np.asarray(values, dtype=float).ravel()
                except (TypeError, ValueError):
                    raise ValueError(f"grid axis `{name}`: values must be numbers") from None
                if col.size == 0:
                    raise ValueError(f"grid axis `{name}` is empty")
                if not np.all(np.isfinite(col)):
                    raise ValueError(f"grid axis `{name}` has a NaN or infinite value")
                d = {"name": name, "values": col.tolist()}
            if name in names:
                raise ValueError(f"grid axis `{name}` is given twice")
            names.append(name)
            cols.append(col)
            desc.append(d)
        self.names = tuple(names)
        self.axes = tuple(cols)
        self.shape = tuple(c.size for c in cols)
        self.size = int(np.prod(self.shape))
        if self.size > MAX_ROWS:
            raise ValueError(f"the grid has {self.size} points, more than {MAX_ROWS}")
        self._desc = desc

    @staticmethod
    def _axis(a: Axis):
        name = a.name
        lo = finite_float(a.lo, f"grid axis `{name}`: LO")
        hi = finite_float(a.hi, f"grid axis `{name}`: HI")
        if isinstance(a.n, bool) or int(a.n) != a.n:
            raise ValueError(f"grid axis `{name}`: N must be an integer, got {a.n!r}")
        n = int(a.n)
        if n < 1:
            raise ValueError(f"grid axis `{name}`: N must be >= 1, got {n}")
        if n > 1 and lo == hi:
            raise ValueError(f"grid axis `{name}` is empty: LO = HI = {lo:g} with N = {n}")
        if a.scale not in ("linear", "log"):
            raise ValueError(f"grid axis `{name}`: spacing must be linear or log, got "
                             f"{a.scale!r}")
        if a.scale == "log" and (lo <= 0 or hi <= 0):
            raise ValueError(f"grid axis `{name}`: a log axis needs LO, HI > 0")
        ax = Axis(name, lo, hi, n, a.scale)
        return name, ax.values, {"name": name, "lo": lo, "hi": hi, "n": n, "scale": a.scale}

    def row(self, index: int) -> dict:
        pos = np.unravel_index(index, self.shape)
        return {n: float(c[i]) for n, c, i in zip(self.names, self.axes, pos)}

    @property
    def digest(self) -> str:
        return _digest(self.names, self.axes)

    def describe(self) -> dict:
        return {"kind": "grid", "axes": self._desc, "size": self.size}


@dataclass(frozen=True)
class Distribution:
    """A named input's distribution: ``normal`` (a = mean, b = standard deviation) or
    ``uniform`` (a = lower, b = upper bound)."""

    name: str
    kind: str
    a: float
    b: float

    def __post_init__(self):
        for field_name in ("a", "b"):
            object.__setattr__(self, field_name,
                               finite_float(getattr(self, field_name),
                                       f"distribution of `{self.name}`: {field_name}"))
        if self.kind == "normal":
            if self.b < 0:
                raise ValueError(f"distribution of `{self.name}`: the standard deviation "
                                 f"must be >= 0, got {self.b:g}")
        elif self.kind == "uniform":
            if not self.b > self.a:
                raise ValueError(f"distribution of `{self.name}`: uniform needs LO < HI, got "
                                 f"{self.a:g}, {self.b:g}")
        else:
            raise ValueError(f"distribution of `{self.name}`: unknown kind {self.kind!r} "
                             f"(normal or uniform)")

    def draw(self, rng: np.random.Generator, n: int) -> np.ndarray:
        if self.kind == "normal":
            return rng.normal(self.a, self.b, n)
        return rng.uniform(self.a, self.b, n)

    def describe(self) -> dict:
        keys = ("mean", "sd") if self.kind == "normal" else ("lo", "hi")
        return {"name": self.name, "kind": self.kind, keys[0]: self.a, keys[1]: self.b}


def parse_distribution(text: str) -> Distribution:
    """``NAME=normal:MEAN:SD`` or ``NAME=uniform:LO:HI`` -> :class:`Distribution`."""
    if "=" not in text:
        raise ValueError(f"malformed distribution `{text}`: expected NAME=normal:MEAN:SD")
    name, spec = (s.strip() for s in text.split("=", 1))
    parts = spec.split(":")
    if not name or len(parts) != 3:
        raise ValueError(f"malformed distribution `{text}`: expected NAME=normal:MEAN:SD or "
                         f"NAME=uniform:LO:HI")
    return Distribution(name, parts[0].strip(), parts[1], parts[2])


class Samples(Points):
    """A table of input rows (every column the same length).

    Parameters
    ----------
    table : {name: (N,) values}; every value finite.
    origin : how the table was made (recorded in the sweep's metadata).
    """

    def __init__(self, table: dict, origin: dict | None = None):
        if not table:
            raise ValueError("the sample table is empty: give at least one column")
        cols, size = {}, None
        for name, values in table.items():
            try:
                col = np.asarray(values, dtype=float).ravel()
            except (TypeError, ValueError):
                raise ValueError(f"sample column `{name}`: values must be numbers") from None
            if size is None:
                size = col.size
            if col.size != size:
                raise ValueError(f"sample column `{name}` has {col.size} rows, not {size}")
            bad = np.flatnonzero(~np.isfinite(col))
            if bad.size:
                raise ValueError(f"sample column `{name}` has a NaN or infinite value (row "
                                 f"{int(bad[0])})")
            cols[str(name)] = col
        if size == 0:
            raise ValueError("the sample table has no rows")
        if size > MAX_ROWS:
            raise ValueError(f"the sample table has {size} rows, more than {MAX_ROWS}")
        self.names = tuple(cols)
        self.columns = cols
        self.size = int(size)
        self.origin = origin or {"kind": "table"}

    @classmethod
    def draw(cls, distributions, n: int, seed: int | None = 0) -> "Samples":
        """``n`` independent draws of every distribution (NumPy's PCG64 from ``seed``; the
        columns drawn in the order given, so the same seed gives the same table)."""
        dists = [parse_distribution(d) if isinstance(d, str) else d for d in distributions]
        if not dists:
            raise ValueError("no distribution given: at least one NAME=normal:MEAN:SD")
        if isinstance(n, bool) or int(n) != n or int(n) < 1:
            raise ValueError(f"the number of samples must be an integer >= 1, got {n!r}")
        names = [d.name for d in dists]
        dup = sorted({x for x in names if names.count(x) > 1})
        if dup:
            raise ValueError(f"distribution(s) of {backticked(dup)} given twice")
        rng = np.random.default_rng(seed)
        table = {d.name: d.draw(rng, int(n)) for d in dists}
        return cls(table, {"kind": "samples", "seed": seed,
                           "distributions": [d.describe() for d in dists]})

    def row(self, index: int) -> dict:
        return {n: float(c[index]) for n, c in self.columns.items()}

    @property
    def digest(self) -> str:
        return _digest(self.names, [self.columns[n] for n in self.names])

    def describe(self) -> dict:
        return {**self.origin, "size": self.size, "names": list(self.names)}


def as_points(obj) -> Points:
    """A :class:`Grid` or :class:`Samples` from either, or from a mapping of columns."""
    if isinstance(obj, Points):
        return obj
    if isinstance(obj, dict):
        return Samples(obj)
    raise ValueError(f"`grid_or_samples` must be a Grid, Samples or a {{name: values}} table, "
                     f"got {type(obj).__name__}")
