"""One CSV field, written one way: the tables of the command line (``--csv``,
:mod:`aeroflutter.cli.output`) and the sweep store (:mod:`aeroflutter.sweeps.store`).

A missing value (None, NaN, infinity) is an empty field, never ``nan``; a float is written
with ``repr`` (it reads back exactly); a bool is ``true``/``false``; a list or dict is strict
JSON (:func:`aeroflutter.jsonout.dumps`, one line); anything else its ``str``.
"""
from __future__ import annotations

import math

from .jsonout import dumps

__all__ = ["missing", "encode_cell"]


def missing(value) -> bool:
    """True for None, NaN and infinity: the values a table leaves empty."""
    return value is None or (isinstance(value, float) and not math.isfinite(value))


def encode_cell(value, kind: str | None = None, *, sort_keys: bool = False) -> str:
    """The text of one CSV field.

    Parameters
    ----------
    value : the value (a missing one gives ``""``).
    kind : the column's type (``"float"``, ``"bool"``, ``"json"``; any other, e.g. ``"int"``
        or ``"str"``, is written with ``str``); None takes it from the value's Python type
        (float, bool, list/tuple/dict as JSON).
    sort_keys : JSON with its keys sorted (the sweep store: one text per value).
    """
    if missing(value):
        return ""
    if kind is None:
        kind = ("bool" if isinstance(value, bool) else "float" if isinstance(value, float)
                else "json" if isinstance(value, (list, tuple, dict)) else "str")
    if kind == "float":
        return repr(float(value))
    if kind == "bool":
        return "true" if value else "false"
    if kind == "json":
        return dumps(value, indent=None, sort_keys=sort_keys)
    return str(value)
