"""One encoder each: JSON values (:mod:`aeroflutter.jsonout`), CSV cells
(:mod:`aeroflutter.csvcells`), file digests and output modes (:mod:`aeroflutter.outfiles`),
names in error messages (:func:`aeroflutter.errors.backticked`), and the sweep record
(``<out>.sweep.json``) through the strict JSON helper."""
from __future__ import annotations

import hashlib
import json
import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

import aeroflutter
from aeroflutter import csvcells, jsonout, outfiles, resultview, results
from aeroflutter.cli.output import read_csv, write_csv
from aeroflutter.errors import backticked
from aeroflutter.resultview import plain, result_type
from aeroflutter.sweeps import Samples, sweep
from aeroflutter.sweeps.protocol import Analysis, evaluate_row
from aeroflutter.sweeps.store import Store

NAN, INF = float("nan"), float("inf")
SRC = Path(aeroflutter.__file__).parent


def _strict(text):
    def refuse(name):
        raise AssertionError(f"non-standard JSON literal {name}")
    return json.loads(text, parse_constant=refuse)


# -- 1, 2: one JSON walker, one non-finite rule ---------------------------------------------------

def test_plain_and_jsonout_share_one_walker_and_differ_only_in_complex_form():
    obj = {"z": np.complex128(1 + 2j), "w": complex(NAN, 3.0), "n": np.float64(NAN),
           "a": np.array([1.0, INF]), "t": (np.int64(2), np.bool_(False)), "s": "x", "0": None}
    replaced: list = []
    as_json = jsonout.to_json_value(obj, replaced)
    assert as_json == {"z": [1.0, 2.0], "w": [None, 3.0], "n": None, "a": [1.0, None],
                       "t": [2, False], "s": "x", "0": None}
    assert replaced == ["w[0]", "n", "a[1]"]
    assert plain(obj) == {**as_json, "z": {"re": 1.0, "im": 2.0},
                          "w": {"re": None, "im": 3.0}}
    # an object of no JSON type: named by repr in a result, refused by json in --json
    assert plain({"o": Path("p")}) == {"o": repr(Path("p"))}
    with pytest.raises(TypeError, match="PosixPath|WindowsPath"):
        jsonout.dumps({"o": Path("p")})
    with pytest.raises(ValueError, match="`complex_as`"):
        jsonout.to_json_value(1j, complex_as="pair")
    # the encoding lives in jsonout only
    text = Path(resultview.__file__).read_text()
    assert "isfinite" not in text and ".imag" not in text


def test_a_result_is_encoded_through_its_to_dict_in_both():
    sweep_ = results.EigenSweep(np.array([0.0, 1.0]), np.array([[1 + 2j], [NAN + 1j]]), ("a",))
    expected = {"speeds": [0.0, 1.0], "eigenvalues": [[{"re": 1.0, "im": 2.0}],
                                                      [{"re": None, "im": 1.0}]],
                "dofs": ["a"]}
    assert sweep_.to_dict() == expected and plain([sweep_]) == [expected]
    assert _strict(jsonout.dumps({"r": sweep_})) == {"r": expected}


def test_json_number_is_the_one_non_finite_rule():
    from aeroflutter.sweeps import protocol
    assert results.json_number is jsonout.json_number
    assert not hasattr(protocol, "finite_or_none")
    assert [jsonout.json_number(v) for v in (None, NAN, -INF, np.float32(2.5), 3, True)] == \
        [None, None, None, 2.5, 3.0, 1.0]

    @dataclass(frozen=True)
    class Half(Analysis):
        name = "half"
        inputs = ("x",)
        outputs = (("y", "float"), ("n", "int"))

        def build(self):
            return lambda r: {"y": NAN if r["x"] < 0 else r["x"] / 2, "n": 1.0,
                              "status": "ok"}

    from aeroflutter.models.lb16.uncertainty import _spearman
    assert _spearman(np.array([1.0, 2.0, NAN, 4.0]), np.arange(4.0)) is None
    assert _spearman(np.arange(4.0), -np.arange(4.0)) == -1.0
    a = Half()
    assert evaluate_row(a, a.build(), {"x": -1.0})["y"] is None      # NaN never stored
    assert evaluate_row(a, a.build(), {"x": 3.0}) == {"y": 1.5, "n": 1, "status": "ok",
                                                      "message": ""}


# -- 3: one CSV cell ------------------------------------------------------------------------------

@pytest.mark.parametrize("value, kind, text", [
    (None, None, ""), (NAN, None, ""), (-INF, "float", ""), (True, None, "true"),
    (False, "bool", "false"), (0.1 + 0.2, None, "0.30000000000000004"), (1, "float", "1.0"),
    (1, None, "1"), (7, "int", "7"), ("a b", "str", "a b"), ([1.0, 2], None, "[1.0, 2]"),
    ({"re": 1.0, "im": 0.5}, None, '{"re": 1.0, "im": 0.5}'),
    ({"re": 1.0, "im": 0.5}, "json", '{"re": 1.0, "im": 0.5}'),
])
def test_encode_cell(value, kind, text):
    assert csvcells.encode_cell(value, kind) == text


def test_cells_of_the_cli_table_and_the_sweep_store_are_the_same(tmp_path):
    """The same row through the sweep store and the CLI table: the same fields, except that
    the store's JSON keys are sorted (one text per value)."""
    info = [{"b": 1, "a": [2.5, None]}]
    row = {"index": 0, "x": 0.1 + 0.2, "ok": True, "info": info, "status": "ok",
           "message": "fine"}
    columns = (("index", "int"), ("x", "float"), ("ok", "bool"), ("info", "json"),
               ("status", "status"), ("message", "message"))
    store = Store(tmp_path / "s.csv", columns, {"key": "k", "digest": "d"})
    store.append([row])
    stored = store.path.read_text().splitlines()[1]
    assert stored == '0,0.30000000000000004,true,"[{""a"": [2.5, null], ""b"": 1}]",ok,fine'
    write_csv(tmp_path / "t.csv", {}, [row], columns=["index", "x", "ok", "info", "message"])
    _, table = read_csv(tmp_path / "t.csv")
    assert [table[0][c] for c in ("index", "x", "ok", "info", "status", "message")] == \
        ["0", "0.30000000000000004", "true", '[{"b": 1, "a": [2.5, null]}]', "ok", "fine"]
    assert store.existing()[0]["info"] == [{"a": [2.5, None], "b": 1}]
    # a NaN inside a JSON output is null, not a crash of the sweep, and the cell keeps its
    # type: a list reads back as the same list (resume compares it with the rows in memory)
    store.append([{**row, "index": 1, "info": {"v": NAN}},
                  {**row, "index": 2, "info": [1.0, NAN]}])
    assert store.existing()[1]["info"] == {"v": None}
    assert store.existing()[2]["info"] == [1.0, None]


@pytest.mark.parametrize("value, text", [
    (np.float64(NAN), ""), (np.float32(INF), ""), (np.float64(0.5), "0.5"),
    (np.bool_(True), "true"), (np.array([1.0, NAN]), "[1.0, null]"), (np.int64(3), "3"),
])
def test_encode_cell_of_numpy_values(value, text):
    """NumPy scalars and arrays are written as the Python values they hold (no ``nan``, no
    ``True`` or array repr in a field)."""
    assert csvcells.encode_cell(value) == text


# -- 4: one flattening ----------------------------------------------------------------------------

def test_flatten_is_shared_by_tables_and_frames():
    assert jsonout.flatten({"a": {"b": {"c": 1.0}}, "n": NAN, "k": np.int64(2),
                            "l": [np.float64(1.5), INF]}) == \
        {"a.b.c": 1.0, "n": pytest.approx(NAN, nan_ok=True), "k": 2, "l": [1.5, None]}
    import pandas  # noqa: F401  (a test dependency: a missing one must fail, not skip)

    @result_type
    @dataclass(frozen=True)
    class Point:
        z: complex
        where: dict
        status: str

    frame = Point(1 - 2j, {"mu": {"lo": 1.0}}, "ok").to_dataframe()
    assert list(frame.columns) == ["z.re", "z.im", "where.mu.lo", "status"]
    assert frame.iloc[0].tolist() == [1.0, -2.0, 1.0, "ok"]
    assert not hasattr(resultview, "_flat")


# -- 5: one file digest ---------------------------------------------------------------------------

def test_file_sha256_over_several_blocks_and_the_kernel_cache_uses_it(tmp_path):
    from aeroflutter import kernels
    data = np.random.default_rng(1).bytes((5 << 19) + 3)      # 2.5 MiB: three 1 MiB blocks
    f = tmp_path / "lib.so"
    f.write_bytes(data)
    assert outfiles.file_sha256(f) == hashlib.sha256(data).hexdigest()
    meta = tmp_path / "lib.sha256"
    meta.write_text(hashlib.sha256(data).hexdigest() + "\n")
    assert kernels._valid(f, meta)
    f.write_bytes(data[:-1] + b"\0")
    assert not kernels._valid(f, meta) and not hasattr(kernels, "_digest")


# -- 6: one way to name things in an error --------------------------------------------------------

def test_backticked_is_the_one_helper():
    assert backticked(["a", "b"]) == "`a`, `b`" and backticked([]) == ""
    defs = [p.relative_to(SRC) for p in SRC.rglob("*.py") if "def _ticks(" in p.read_text()]
    assert defs == []
    with pytest.raises(ValueError, match=r"unknown model `nope`; models: `"):
        aeroflutter.analysis("nope", "hopf")


# -- 7: file modes without touching the umask -----------------------------------------------------

@pytest.mark.skipif(os.name != "posix", reason="POSIX file modes")
@pytest.mark.parametrize("mask", [0o022, 0o027, 0o077, 0o002])
def test_written_files_have_the_mode_of_the_umask(tmp_path, monkeypatch, mask):
    old = os.umask(mask)
    try:
        def refuse(_):
            raise AssertionError("os.umask called while writing")
        monkeypatch.setattr(os, "umask", refuse)
        a = outfiles.write_text(tmp_path / "a.csv", "x\n")
        outfiles.replace_bytes(tmp_path / "b.json", b"{}\n")
        monkeypatch.undo()
    finally:
        os.umask(old)
    for name in ("a.csv", "b.json", outfiles.RECORD):
        assert (tmp_path / name).stat().st_mode & 0o777 == 0o666 & ~mask, name
    assert a.read_text() == "x\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == [outfiles.RECORD, "a.csv", "b.json"]


# -- 8: the sweep record is strict JSON; resuming still works -------------------------------------

@dataclass(frozen=True)
class _Square(Analysis):
    """y = x^2 (the sweep engine's own path, with no model to build)."""

    name = "square"
    inputs = ("x",)
    outputs = (("y", "float"),)

    def build(self):
        return lambda r: {"y": r["x"] ** 2, "status": "ok", "message": ""}


def _points(origin=None):
    return Samples({"x": np.linspace(0.0, 1.0, 6)}, origin)


def test_a_nan_in_the_sweep_metadata_is_a_named_null_and_the_sweep_resumes(tmp_path):
    whole = tmp_path / "whole.csv"
    sweep(_Square(), _points(), progress=False, out=whole)
    origin = {"kind": "table", "tolerance": NAN}
    part = tmp_path / "part.csv"
    first = sweep(_Square(), _points(origin), progress=False, out=part, chunksize=2,
                  max_chunks=1)
    assert first.status == "partial" and first.computed == 2
    record = _strict((tmp_path / "part.csv.sweep.json").read_text())
    assert record["points"]["tolerance"] is None and record["non_finite"] == ["points.tolerance"]
    assert record["complete"] is False
    second = sweep(_Square(), _points(origin), progress=False, out=part, chunksize=2)
    assert second.complete and second.resumed == 2 and second.computed == 4
    assert part.read_bytes() == whole.read_bytes()
    assert _strict((tmp_path / "part.csv.sweep.json").read_text())["complete"] is True


def test_a_record_written_before_the_strict_helper_still_resumes(tmp_path):
    whole = tmp_path / "whole.csv"
    sweep(_Square(), _points(), progress=False, out=whole)
    part = tmp_path / "part.csv"
    sweep(_Square(), _points(), progress=False, out=part, chunksize=2, max_chunks=2)
    meta = tmp_path / "part.csv.sweep.json"
    record = json.loads(meta.read_text())
    old = json.dumps(record, indent=2, sort_keys=True, allow_nan=False) + "\n"
    assert meta.read_text() == old          # without a NaN: the bytes the old writer wrote
    meta.write_text(old)
    res = sweep(_Square(), _points(), progress=False, out=part, chunksize=2)
    assert res.complete and res.resumed == 4 and res.computed == 2
    assert part.read_bytes() == whole.read_bytes()
    with pytest.raises(ValueError, match="other grid points"):
        sweep(_Square(), Samples({"x": [0.0, 2.0]}), progress=False, out=part)


def test_cli_write_csv_header_of_a_non_finite_value(tmp_path):
    """The header block names a non-finite float; a row leaves it empty and says so."""
    write_csv(tmp_path / "h.csv", {"tol": NAN, "n": {"a": 1.5}}, [{"v": INF, "w": 2.0}])
    text = (tmp_path / "h.csv").read_text()
    assert text == "# tol: (not finite)\n# n.a: 1.5\nv,w,status,missing\n,2.0,ok,v\n"
    assert math.isfinite(float(read_csv(tmp_path / "h.csv")[1][0]["w"]))
