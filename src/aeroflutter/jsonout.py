"""Plain JSON data, the one encoder: strict JSON for every ``--json`` output, a result's
``to_dict`` (:func:`aeroflutter.resultview.plain`) and the flattened rows of a table.

No ``NaN`` or ``Infinity`` literals (RFC 8259 has none, and most parsers outside Python
reject them): a non-finite float becomes ``null`` (:func:`json_number`), and :func:`dumps`
records where: a top-level key ``"non_finite"`` lists the JSON paths
(``eigenvalues.full[3][0]``) whose values were NaN or infinite, so a null is never silent.
NumPy scalars and arrays become plain numbers and lists, results their ``to_dict``, and
complex numbers ``[re, im]`` pairs (``--json``) or ``{"re", "im"}`` (a result's ``to_dict``).
"""
from __future__ import annotations

import dataclasses
import json
import math

import numpy as np

__all__ = ["json_number", "to_json_value", "dumps", "flatten"]

#: how :func:`to_json_value` writes a complex number z: [re, im] or {"re": re, "im": im}
COMPLEX_FORMS = ("list", "dict")


def json_number(value):
    """JSON-safe float: ``float(value)``, None for None, NaN or infinity."""
    if value is None:
        return None
    value = float(value)
    return value if math.isfinite(value) else None


def _path(parent: str, key) -> str:
    if isinstance(key, int):
        return f"{parent}[{key}]"
    return f"{parent}.{key}" if parent else str(key)


def to_json_value(obj, replaced: list | None = None, where: str = "", *,
                  complex_as: str = "list", other=None):
    """``obj`` as plain JSON data; every NaN or infinite float -> None, its path appended to
    ``replaced``.

    Parameters
    ----------
    obj : numbers (Python or NumPy), arrays, dicts, lists, tuples, strings, None, and
        dataclass instances (a result through its own ``to_dict``, otherwise its fields).
    replaced : list receiving the path (``where`` then ``.key``/``[i]``) of every value
        replaced by None.
    complex_as : ``"list"``: z -> [re, im]; ``"dict"``: z -> {"re": re, "im": im}.
    other : what to make of a value of no JSON type (e.g. ``repr``); None leaves it, for
        ``json.dumps`` to refuse by name.
    """
    if complex_as not in COMPLEX_FORMS:
        raise ValueError(f"`complex_as` must be one of {COMPLEX_FORMS}, got {complex_as!r}")

    def walk(v, at):
        if dataclasses.is_dataclass(v) and not isinstance(v, type):
            v = v.to_dict() if hasattr(v, "to_dict") else \
                {f.name: getattr(v, f.name) for f in dataclasses.fields(v)}
        if isinstance(v, (bool, np.bool_)):
            return bool(v)
        if isinstance(v, (int, np.integer)):
            return int(v)
        if isinstance(v, (float, np.floating)):
            value = json_number(v)
            if value is None and replaced is not None:
                replaced.append(at or "(top level)")
            return value
        if isinstance(v, (complex, np.complexfloating)):
            if complex_as == "dict":
                return {"re": walk(v.real, _path(at, "re")), "im": walk(v.imag, _path(at, "im"))}
            return [walk(v.real, _path(at, 0)), walk(v.imag, _path(at, 1))]
        if isinstance(v, np.ndarray):
            v = v.tolist()
        if isinstance(v, dict):
            return {str(k): walk(e, _path(at, str(k))) for k, e in v.items()}
        if isinstance(v, (list, tuple)):
            return [walk(e, _path(at, i)) for i, e in enumerate(v)]
        if v is None or isinstance(v, str) or other is None:
            return v          # (anything else is json's own TypeError)
        return other(v)

    return walk(obj, where)


def dumps(obj, indent: int | None = 2, sort_keys: bool = False) -> str:
    """Strict JSON text of ``obj`` (``allow_nan=False``); a dict whose values held NaN or
    infinity gains ``"non_finite": [paths]`` (its own ``"non_finite"`` key, if any, is kept
    and extended)."""
    replaced: list = []
    data = to_json_value(obj, replaced)
    if replaced:
        if isinstance(data, dict):
            data["non_finite"] = list(data.get("non_finite") or []) + replaced
        else:
            data = {"result": data, "non_finite": replaced}
    return json.dumps(data, indent=indent, sort_keys=sort_keys, allow_nan=False)


def flatten(obj: dict, prefix: str = "") -> dict:
    """Nested dicts -> one level, keys joined by ``.`` (``full.mu``): the columns of a table
    row. A float is kept as it is (NaN too: the table names it missing); any other value
    becomes plain JSON data (:func:`to_json_value`: NumPy scalars numbers, lists stay
    lists)."""
    out = {}
    for k, v in obj.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            out.update(flatten(v, key + "."))
        else:
            out[key] = v if isinstance(v, float) else to_json_value(v)
    return out
