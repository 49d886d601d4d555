"""The analysis protocol of the sweep engine.

An analysis is a small, picklable description (a frozen dataclass of plain values): its
``name``, the ``inputs`` a grid or sample table may vary, its typed ``outputs`` and the
``ok`` statuses. :meth:`Analysis.build` turns it into an evaluator, ``{input: value} ->
{output: value, "status": ..., "message": ...}``; building loads generated functions and may
take a while, so the engine builds each analysis once per process (:func:`evaluator`, keyed
by :meth:`Analysis.key`) and ships only the description to workers.

Output types: ``float``, ``int``, ``str``, ``bool``, ``json`` (a list or dict, stored as JSON
text) and ``object`` (any picklable value, kept in memory only: such a sweep cannot be
written to a file).
"""
from __future__ import annotations

import hashlib
import threading
from dataclasses import dataclass

from ..errors import backticked
from ..jsonout import json_number

OUTPUT_TYPES = ("float", "int", "str", "bool", "json", "object")
#: status of a row whose evaluation raised (the message names the exception)
ERROR = "error"

#: built evaluators, per thread: an evaluator holds buffered CasADi evaluators (state), so a
#: thread executor's threads never share one
_THREAD = threading.local()


@dataclass(frozen=True)
class Analysis:
    """Base of every analysis: subclasses are frozen dataclasses of plain values and define
    ``name``, ``inputs``, ``outputs`` and :meth:`build`.

    Attributes (of every subclass)
    ------------------------------
    name : the analysis id (e.g. ``"eigenvalues"``).
    inputs : tuple of the names a grid or sample table may vary.
    outputs : tuple of (column, type) pairs (:data:`OUTPUT_TYPES`).
    ok : the statuses that are not failures.
    """

    ok = ("ok",)

    def build(self):  # pragma: no cover - abstract
        """The evaluator: a callable {input: value} -> {output: value, status, message}."""
        raise NotImplementedError

    def key(self) -> str:
        """Identity of the analysis (its class and field values): the per-process cache key
        and the check that a resumed file was written by the same analysis."""
        text = f"{type(self).__module__}.{type(self).__qualname__}{self!r}"
        return hashlib.sha256(text.encode()).hexdigest()[:16]

    def check_inputs(self, names) -> None:
        """ValueError naming every varied name the analysis does not have."""
        unknown = [n for n in names if n not in self.inputs]
        if unknown:
            raise ValueError(f"{backticked(unknown)} is not an input of the `{self.name}` "
                             f"analysis; its inputs are {backticked(self.inputs)}")

    def describe(self) -> dict:
        return {"analysis": self.name, "class": f"{type(self).__module__}."
                f"{type(self).__qualname__}", "spec": repr(self), "key": self.key()}


def evaluator(analysis: Analysis):
    """The built evaluator of ``analysis``, once per process and thread (cached by its key;
    threads never share one: it holds buffers)."""
    k = analysis.key()
    cache = _THREAD.__dict__.setdefault("evaluators", {})
    ev = cache.get(k)
    if ev is None:
        ev = cache[k] = analysis.build()
    return ev


def evaluate_row(analysis: Analysis, ev, inputs: dict) -> dict:
    """One row: the evaluator's outputs (missing ones None, NaN as None) with ``status`` and
    ``message``; an exception becomes a failure row (status :data:`ERROR`), never a lost
    point."""
    try:
        out = ev(dict(inputs))
        status = str(out.get("status", ""))
        message = str(out.get("message", ""))
    except Exception as exc:  # noqa: BLE001 - one bad point is a counted failure row
        out = {}
        status, message = ERROR, f"{type(exc).__name__}: {exc}"
    row = {}
    for name, kind in analysis.outputs:
        v = out.get(name)
        if v is not None:
            if kind == "float":
                v = json_number(v)       # NaN as None (the status says why)
            elif kind == "int":
                v = int(v)
            elif kind == "bool":
                v = bool(v)
            elif kind == "str":
                v = " ".join(str(v).splitlines())      # one CSV line per row
        row[name] = v
    row["status"] = status or ERROR
    row["message"] = " ".join(message.split()) if message else (
        "" if status else "the analysis gave no status")
    return row
