"""What every command writes with ``--json`` and ``--csv``: one header (tool and version, the
command and every flag it was given, the model, its preset and what changed in it, every
parameter with its units, the options and locked DOFs) and the result.

- :func:`header` builds the header (the one builder of the three command modules);
- :func:`print_json` prints ``{**header, **result}`` as strict JSON (:mod:`aeroflutter.jsonout`);
- :func:`write_csv` writes a table after a commented block (``# key: value``) with the same
  header; a missing value (None, NaN, infinity) is an empty field, never ``nan``, and every
  row has a ``status`` (the row's own, or ``ok``) and, when a field is empty, ``missing``
  names it.

The command line being run is recorded by :func:`invocation` (``cli.app`` enters it around
each command), so the header carries the flags without every command passing them on.
"""
from __future__ import annotations

import contextlib
import csv
import io

from .. import __version__, jsonout
from ..csvcells import encode_cell, missing
from ..jsonout import flatten
from ..outfiles import write_text

__all__ = ["invocation", "header", "preset_label", "print_json", "write_csv", "read_csv"]

#: namespace attributes that are plumbing, not inputs of the computation
_NOT_INPUTS = {"func", "group", "command", "json", "csv", "plot", "portrait", "force",
               "no_budget"}

_current: dict = {}


@contextlib.contextmanager
def invocation(args):
    """Record the command being run (``lb hopf``) and the flags it was given (those left
    unset omitted) for :func:`header`."""
    names = [getattr(args, "group", None), getattr(args, "command", None)]
    flags = {k: (list(v) if isinstance(v, tuple) else v) for k, v in sorted(vars(args).items())
             if k not in _NOT_INPUTS and v is not None}
    _current.update(command=" ".join(n for n in names if n), inputs=flags)
    try:
        yield
    finally:
        _current.clear()


def preset_label(preset, modified: dict | None) -> str | None:
    """``seed-baseline`` or, after ``--set``/``--zeta`` changed values, ``seed-baseline,
    modified: k_alpha=25, c_alpha=0.1``; None without a preset and without changes."""
    if not modified:
        return preset
    changes = ", ".join(f"{k}={v:.6g}" if isinstance(v, float) else f"{k}={v}"
                        for k, v in modified.items())
    return f"{preset or 'no preset'}, modified: {changes}"


def modified_values(values: dict, reference: dict | None) -> dict:
    """{name: value} of ``values`` that the preset's ``reference`` sets to something else
    ({} without a preset; names the preset does not set are not modifications of it)."""
    if reference is None:
        return {}
    return {k: v for k, v in values.items() if k in reference and reference[k] != v}


def header(*, model: str, parameters: dict, units: dict | None = None, preset=None,
           preset_values: dict | None = None, options: dict | None = None, **extra) -> dict:
    """The shared header of a ``--json`` document and a ``--csv`` file.

    ``parameters`` are the values the computation used, ``units`` their units by name,
    ``preset_values`` the preset's own values (to name what ``--set`` changed). ``extra``
    (system, lock, time units, switches, ...) follows in the given order.
    """
    modified = modified_values(parameters, preset_values)
    out = {"tool": "aeroflutter", "version": __version__,
           "command": _current.get("command"), "model": model, "preset": preset,
           "preset_label": preset_label(preset, modified), "modified": modified,
           "parameters": dict(parameters), "parameter_units": dict(units or {}),
           "options": dict(options or {})}
    out.update(extra)
    out["inputs"] = dict(_current.get("inputs", {}))
    return out


def print_json(head: dict, result: dict) -> None:
    """``{**head, **result}`` as strict JSON on stdout (the result's keys win)."""
    print(jsonout.dumps({**head, **result}))


# -- CSV ---------------------------------------------------------------------------------------
def _header_lines(head: dict) -> list:
    lines = []
    for key, value in flatten(head).items():
        text = encode_cell(value)
        if isinstance(value, float) and missing(value):
            text = "(not finite)"
        lines.append(f"# {key}: {text}".rstrip() + "\n")
    return lines


def write_csv(path, head: dict, rows, columns=None):
    """Write ``rows`` (dicts, nested ones flattened with :func:`aeroflutter.jsonout.flatten`)
    to ``path`` as CSV, after the commented header block of ``head``; ``columns`` fixes the
    order (default: the keys in order of appearance). Adds ``status`` (``ok`` when a row has
    none) and, when any field is empty, ``missing`` (the names of the row's empty fields).
    Cells through :func:`aeroflutter.csvcells.encode_cell`. Atomic
    (:mod:`aeroflutter.outfiles`); returns the path."""
    flat = [flatten(r) for r in rows]
    if columns is None:
        columns = []
        for r in flat:
            columns += [k for k in r if k not in columns]
    columns = [c for c in columns if c not in ("status", "missing")]
    table, any_missing = [], False
    for r in flat:
        empty = [c for c in columns if missing(r.get(c))]
        any_missing |= bool(empty)
        table.append((r, empty))
    names = list(columns) + ["status"] + (["missing"] if any_missing else [])
    buf = io.StringIO()
    buf.writelines(_header_lines(head))
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(names)
    for r, empty in table:
        status = r.get("status")
        row = [encode_cell(r.get(c)) for c in columns] + \
            ["ok" if missing(status) else encode_cell(status)]
        if any_missing:
            row.append(" ".join(empty))
        w.writerow(row)
    return write_text(path, buf.getvalue())


def read_csv(path) -> tuple:
    """(header, rows) of a file :func:`write_csv` wrote: ``header`` the ``# key: value``
    block as {key: text}, ``rows`` the table as a list of {column: text} (empty text for a
    missing value)."""
    head, lines = {}, []
    with open(path, newline="") as fh:
        for line in fh:
            if line.startswith("# ") and not lines:
                key, _, value = line[2:].rstrip("\n").partition(":")
                head[key] = value.strip()
            else:
                lines.append(line)
    return head, list(csv.DictReader(lines))
