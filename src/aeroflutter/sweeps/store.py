"""Sweep output files: CSV streamed in whole chunks, or Parquet part files; both resumable.

* CSV (any suffix but ``.parquet``/``.pq``): the header, then each finished chunk appended
  with one ``write`` and flushed to disk (``fsync``), so a kill can only cut the last line;
  on resume a last line without its newline is cut off (never counted) and every complete
  row is kept. Cells as in every table (:func:`aeroflutter.csvcells.encode_cell`: floats
  with ``repr``, so they read back exactly; JSON values with sorted keys).
* Parquet (pyarrow): each chunk is written to its own part file in ``<out>.parts/``
  (written under a temporary name, then renamed: a part is whole or absent).

When the sweep completes, the rows are rewritten to ``out`` sorted by their index (a
temporary file renamed over it), so an interrupted and resumed sweep gives the same file as
an uninterrupted one, whatever the executor's order. ``<out>.sweep.json`` records the
analysis, the points and whether the sweep is complete; a resume into a file written by
another analysis or grid is refused.
"""
from __future__ import annotations

import csv
import io
import json
import os
import shutil
from pathlib import Path

from ..csvcells import encode_cell, missing
from ..errors import backticked
from ..jsonout import dumps
from ..outfiles import replace_bytes

PARQUET_SUFFIXES = (".parquet", ".pq")


def _decode(text: str, kind, name):
    if kind in ("status", "message"):
        return text
    if text == "":
        return None
    if kind == "float":
        return float(text)
    if kind == "int":
        return int(text)
    if kind == "bool":
        return text == "true"
    if kind == "json":
        return json.loads(text)
    return text


def pyarrow_modules():
    """(pyarrow, pyarrow.parquet), or an ImportError saying how to install them."""
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        raise ImportError("Parquet output needs pyarrow: pip install 'aeroflutter[sweep]' "
                          "(or pip install pyarrow), or write CSV (out=FILE.csv)") from None
    return pa, pq


class Store:
    """The output file of one sweep.

    Parameters
    ----------
    path : output file (``.parquet``/``.pq``: Parquet; otherwise CSV).
    columns : ((name, type), ...): ``index`` (int), the inputs (float), the outputs, then
        ``status`` and ``message``.
    meta : what identifies the sweep (analysis key, points digest), checked on resume.
    resume : keep the rows already in ``path`` (default); False starts afresh.
    """

    def __init__(self, path, columns, meta: dict, *, resume: bool = True):
        self.path = Path(path).expanduser()
        self.columns = tuple(columns)
        bad = [n for n, k in self.columns if k == "object"]
        if bad:
            raise ValueError(f"output(s) {backticked(bad)} are Python objects: this analysis "
                             f"keeps its rows in memory (out=None)")
        self.names = tuple(n for n, _ in self.columns)
        self.kinds = dict(self.columns)
        self.parquet = self.path.suffix.lower() in PARQUET_SUFFIXES
        if self.parquet:
            self._pa, self._pq = pyarrow_modules()
        self.meta_path = self.path.with_name(self.path.name + ".sweep.json")
        self.parts = self.path.with_name(self.path.name + ".parts")
        self.meta = {**meta, "columns": [list(c) for c in self.columns]}
        self.path.parent.mkdir(parents=True, exist_ok=True)
        present = self.path.exists() or self.parts.exists()
        if present and resume:
            self._check_meta()
        elif present:
            self._remove()
        self._seq = 0

    # -- identity -------------------------------------------------------------------------------
    def _check_meta(self) -> None:
        try:
            old = json.loads(self.meta_path.read_text())
        except (OSError, ValueError):
            raise ValueError(f"`{self.path}` exists but has no readable sweep record "
                             f"`{self.meta_path.name}`: it was not written by a sweep; remove "
                             f"it, choose another `out` or start afresh (resume=False)") from None
        for field in ("key", "digest", "columns"):
            if old.get(field) != self.meta.get(field):
                what = {"key": "another analysis (or other fixed values)",
                        "digest": "other grid points or samples",
                        "columns": "other columns"}[field]
                raise ValueError(f"`{self.path}` holds a sweep of {what}: it cannot be "
                                 f"resumed by this one; remove it, choose another `out` or "
                                 f"start afresh (resume=False)")

    def _remove(self) -> None:
        for p in (self.path, self.meta_path):
            if p.exists():
                p.unlink()
        if self.parts.exists():
            shutil.rmtree(self.parts)

    def write_meta(self, **extra) -> None:
        """Record ``meta`` and ``extra`` in ``<out>.sweep.json`` (strict JSON: a NaN is null,
        its path listed under ``non_finite``; :func:`aeroflutter.jsonout.dumps`)."""
        self.meta.update(extra)
        replace_bytes(self.meta_path, (dumps(self.meta, indent=2, sort_keys=True) + "\n")
                      .encode())

    # -- reading what is there -------------------------------------------------------------------
    def existing(self) -> dict:
        """{index: row} of every complete row already written (a cut last CSV line is
        removed from the file)."""
        rows: dict = {}
        if self.parquet:
            files = ([self.path] if self.path.exists() else []) + \
                (sorted(self.parts.glob("part-*.parquet")) if self.parts.exists() else [])
            for f in files:
                for r in self._pq.read_table(f).to_pylist():
                    rows.setdefault(int(r["index"]), self._typed_parquet(r))
            return rows
        if not self.path.exists():
            return rows
        data = self.path.read_bytes()
        if data and not data.endswith(b"\n"):
            cut = data.rfind(b"\n") + 1     # a kill mid-write: drop the partial line
            with open(self.path, "r+b") as fh:
                fh.truncate(cut)
                fh.flush()
                os.fsync(fh.fileno())
            data = data[:cut]
        lines = data.decode().splitlines()
        if not lines:
            return rows
        header = next(csv.reader([lines[0]]))
        if tuple(header) != self.names:
            raise ValueError(f"`{self.path}` has columns {', '.join(header)}, not those of "
                             f"this sweep: it cannot be resumed")
        for n, fields in enumerate(csv.reader(lines[1:]), start=2):
            if len(fields) != len(self.names):
                raise ValueError(f"`{self.path}` line {n} has {len(fields)} fields, not "
                                 f"{len(self.names)}: the file is damaged")
            r = {name: _decode(v, "status" if name in ("status", "message") else
                               self.kinds[name], name) for name, v in zip(self.names, fields)}
            rows.setdefault(int(r["index"]), r)
        return rows

    def _typed_parquet(self, r: dict) -> dict:
        out = {}
        for name in self.names:
            v = r[name]
            if self.kinds[name] == "json" and v is not None:
                v = json.loads(v)
            out[name] = v
        return out

    # -- writing ----------------------------------------------------------------------------------
    def _csv_text(self, rows, header=False) -> str:
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        if header:
            w.writerow(self.names)
        for r in rows:
            w.writerow([encode_cell(r[n], self.kinds[n], sort_keys=True) for n in self.names])
        return buf.getvalue()

    def _table(self, rows):
        pa = self._pa
        types = {"int": pa.int64(), "float": pa.float64(), "bool": pa.bool_(),
                 "str": pa.string(), "json": pa.string(), "status": pa.string(),
                 "message": pa.string()}
        arrays = {}
        for name in self.names:
            kind = "status" if name in ("status", "message") else self.kinds[name]
            vals = [r[name] for r in rows]
            if kind == "json":
                vals = [None if missing(v) else encode_cell(v, "json", sort_keys=True)
                        for v in vals]
            arrays[name] = pa.array(vals, type=types[kind])
        return pa.table(arrays)

    def append(self, rows) -> None:
        """Write one finished chunk durably (whole, or not at all once the call returns)."""
        if not rows:
            return
        if self.parquet:
            self.parts.mkdir(exist_ok=True)
            self._seq += 1
            first = int(rows[0]["index"])
            part = self.parts / f"part-{first:09d}-{os.getpid()}-{self._seq:06d}.parquet"
            buf = self._pa.BufferOutputStream()
            self._pq.write_table(self._table(rows), buf)
            replace_bytes(part, buf.getvalue().to_pybytes())
            return
        new = not self.path.exists() or self.path.stat().st_size == 0
        text = self._csv_text(rows, header=new)
        with open(self.path, "a", newline="") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())

    def finish(self, rows) -> None:
        """Rewrite ``out`` with every row, sorted by index (then drop the part files)."""
        rows = sorted(rows, key=lambda r: r["index"])
        if self.parquet:
            buf = self._pa.BufferOutputStream()
            self._pq.write_table(self._table(rows), buf)
            replace_bytes(self.path, buf.getvalue().to_pybytes())
            if self.parts.exists():
                shutil.rmtree(self.parts)
        else:
            replace_bytes(self.path, self._csv_text(rows, header=True).encode())
