"""How a result object shows itself in Python: a short ``repr`` (scalars, status and message;
arrays and long sequences summarised by shape and length, never printed whole), ``to_dict()``
(plain JSON-safe data) and ``to_dataframe()`` (pandas, optional; :mod:`aeroflutter.frames`).

:func:`result_type` gives a frozen result dataclass all three: its own ``to_dict`` and
``to_dataframe`` are kept where it has them; otherwise ``to_dict`` converts every field
(arrays to lists, complex numbers to ``{"re", "im"}``, nested results through their own
``to_dict``) and ``to_dataframe`` has one row per element of the field named by ``rows``
(events, points, orbits...) or, without one, a single row of the scalar fields.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from .jsonout import flatten, to_json_value

__all__ = ["result_type", "short_repr", "plain"]

_TEXT = 60      # longest string shown whole in a repr


def _brief(v) -> str:
    if isinstance(v, np.ndarray):
        if v.size <= 4 and v.ndim <= 1:
            return np.array2string(v, precision=6, separator=", ")
        return f"<array {v.shape} {v.dtype}>"
    if isinstance(v, (bool, np.bool_)) or v is None:
        return repr(v)
    if isinstance(v, (float, np.floating)):
        return f"{float(v):.6g}"
    if isinstance(v, (complex, np.complexfloating)):
        return f"{complex(v):.6g}"
    if isinstance(v, str):
        return repr(v) if len(v) <= _TEXT else repr(v[:_TEXT - 3] + "...")
    if dataclasses.is_dataclass(v) and not isinstance(v, type):
        status = getattr(v, "status", None)
        return f"<{type(v).__name__}{'' if status is None else f' {status}'}>"
    if isinstance(v, (list, tuple)):
        if len(v) <= 4 and all(isinstance(e, (int, float, str, bool, np.number)) or e is None
                               for e in v):
            return "(" + ", ".join(_brief(e) for e in v) + ("," if len(v) == 1 else "") + ")"
        kinds = sorted({type(e).__name__ for e in v})
        return f"<{len(v)} x {'/'.join(kinds) or 'item'}>"
    if isinstance(v, dict):
        if len(v) <= 4 and all(not isinstance(e, (list, tuple, dict, np.ndarray))
                               for e in v.values()):
            return "{" + ", ".join(f"{k!r}: {_brief(e)}" for k, e in v.items()) + "}"
        return f"<dict of {len(v)}>"
    return repr(v) if len(repr(v)) <= _TEXT else f"<{type(v).__name__}>"


def short_repr(obj) -> str:
    """``Name(field=value, ...)`` with every array, long sequence or long text summarised."""
    parts = [f"{f.name}={_brief(getattr(obj, f.name))}" for f in dataclasses.fields(obj)
             if f.repr]
    return f"{type(obj).__name__}({', '.join(parts)})"


def plain(v):
    """``v`` as plain JSON-safe data (:func:`aeroflutter.jsonout.to_json_value`): results
    through their own ``to_dict``, arrays as lists, complex numbers as ``{"re", "im"}``,
    non-finite floats as None, any other object as its ``repr`` (named, not dropped)."""
    return to_json_value(v, complex_as="dict", other=repr)


def _scalar(v) -> bool:
    return v is None or isinstance(v, (bool, int, float, str))


def _frame(self, rows: str | None):
    from .frames import dataframe
    whole = {f.name: plain(getattr(self, f.name)) for f in dataclasses.fields(self)}
    attrs = {k: v for k, v in whole.items() if _scalar(v)}
    if rows is None:
        records = [{k: v for k, v in flatten(whole).items() if _scalar(v)}]
    else:
        records = []
        for e in getattr(self, rows):
            d = plain(e)
            records.append(flatten(d) if isinstance(d, dict) else {"value": d})
    names = []
    for r in records:
        names += [k for k in r if k not in names]
    return dataframe({n: [r.get(n) for r in records] for n in names}, attrs)


def result_type(cls=None, *, rows: str | None = None):
    """Class decorator (after ``@dataclass``): the short repr, and ``to_dict`` /
    ``to_dataframe`` where the class has none of its own; ``rows`` names the field whose
    elements are the frame's rows."""
    def wrap(c):
        c.__repr__ = short_repr
        if "to_dict" not in vars(c):
            c.to_dict = lambda self: {f.name: plain(getattr(self, f.name))
                                      for f in dataclasses.fields(self)}
            c.to_dict.__doc__ = "Every field as plain JSON-safe data (resultview.plain)."
        if "to_dataframe" not in vars(c):
            c.to_dataframe = lambda self: _frame(self, rows)
            c.to_dataframe.__doc__ = (f"One row per element of ``{rows}``" if rows else
                                      "One row of the scalar fields") + \
                " (pandas); the scalar fields (status, message) in ``attrs``."
        return c
    return wrap if cls is None else wrap(cls)
