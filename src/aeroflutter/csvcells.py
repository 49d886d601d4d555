"""One CSV field, written one way: the tables of the command line (``--csv``,
:mod:`aeroflutter.cli.output`) and the sweep store (:mod:`aeroflutter.sweeps.store`).

A missing value (None, NaN, infinity) is an empty field, never ``nan``; a float is written
with ``repr`` (it reads back exactly); a bool is ``true``/``false``; a list, dict or array is strict
JSON on one line (:func:`aeroflutter.jsonout.to_json_value`: a NaN or infinity inside is
``null``, the cell keeps its type, so a list reads back as a list); anything else its ``str``.
NumPy scalars count as the Python type they hold.
"""
from __future__ import annotations

import json
import math

import numpy as np

from .jsonout import to_json_value

__all__ = ["missing", "encode_cell"]


def missing(value) -> bool:
    """True for None, NaN and infinity: the values a table leaves empty."""
    return value is None or (isinstance(value, (float, np.floating))
                             and not math.isfinite(value))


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
        kind = ("bool" if isinstance(value, (bool, np.bool_))
                else "float" if isinstance(value, (float, np.floating))
                else "json" if isinstance(value, (list, tuple, dict, np.ndarray)) else "str")
    if kind == "float":
        return repr(float(value))
    if kind == "bool":
        return "true" if value else "false"
    if kind == "json":
        return json.dumps(to_json_value(value), sort_keys=sort_keys, allow_nan=False)
    return str(value)
