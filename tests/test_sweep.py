"""The sweep engine: serial, process pool and a real Dask LocalCluster give the same rows;
killed workers lose and duplicate nothing; interrupted sweeps resume to the same file; bad
grids are ValueErrors naming the axis; failing points are counted failure rows."""
from __future__ import annotations

import json
import multiprocessing
import os
import signal
import threading
import time

import distributed
import numpy as np
import pytest

import aeroflutter as af
from aeroflutter.sweeps import Grid, Samples, SweepInterrupted, sweep

GRID = ["omega_bar=0.4:1.2:6", "mu=2:80:5:log"]      # 30 points of model B
LONG_GRID = ["omega_bar=0.4:1.2:30", "mu=2:80:20:log"]    # 600 points: a kill lands mid-run


@pytest.fixture(scope="module")
def fixed_point():
    return af.analysis("lb16", "fixed-point", values={"theta0_deg": 10.0, "mach": 0.3})


@pytest.fixture(scope="module")
def serial(fixed_point):
    return sweep(fixed_point, Grid(GRID), progress=False)


@pytest.fixture(scope="module")
def long_serial(fixed_point):
    return sweep(fixed_point, Grid(LONG_GRID), progress=False)


@pytest.fixture(scope="module")
def cluster():
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       dashboard_address=None)
    client = distributed.Client(cluster)
    yield client
    client.close()
    cluster.close()


def test_serial_rows_are_complete_and_indexed(serial):
    assert serial.complete and serial.status == "ok" and serial.failures == 0
    assert [r["index"] for r in serial.rows] == list(range(30))
    # row-major: the last axis (mu) varies fastest
    assert serial.rows[1]["omega_bar"] == 0.4 and serial.rows[1]["mu"] > serial.rows[0]["mu"]
    assert all(r["region"] in (1, 2, 3, 4) for r in serial.rows)


def test_process_pool_equals_serial(fixed_point, serial, tmp_path):
    res = sweep(fixed_point, Grid(GRID), executor=2, progress=False, chunksize=4,
                out=tmp_path / "pool.csv")
    assert res.rows == serial.rows


def test_thread_pool_equals_serial(fixed_point, serial):
    """Any Executor, threads included: 4 threads over 30 rows in chunks of 2 give the serial
    rows exactly."""
    from concurrent.futures import ThreadPoolExecutor

    with ThreadPoolExecutor(4) as pool:
        res = sweep(fixed_point, Grid(GRID), executor=pool, progress=False, chunksize=2)
    assert res.rows == serial.rows


def test_threads_never_share_an_evaluator(tmp_path):
    """An evaluator holds buffered CasADi evaluators (state): each thread of a thread executor
    builds its own, and no evaluator is ever called from two threads (a shared one would
    interleave one thread's inputs with another's outputs)."""
    from concurrent.futures import ThreadPoolExecutor
    from dataclasses import dataclass

    from aeroflutter.sweeps.protocol import Analysis

    calls: list = []              # one set of calling threads per built evaluator

    @dataclass(frozen=True)
    class Slow(Analysis):
        tag: str
        name = "slow"
        inputs = ("x",)
        outputs = (("y", "float"),)

        def build(self):
            mine: set = set()
            calls.append(mine)            # (list.append is atomic)

            def ev(row):
                mine.add(threading.get_ident())
                time.sleep(0.01)              # the threads' chunks overlap in time
                return {"y": row["x"], "status": "ok", "message": ""}
            return ev

    with ThreadPoolExecutor(3) as pool:
        res = sweep(Slow(str(tmp_path)), Grid(["x=0:11:12"]), executor=pool, progress=False,
                    chunksize=1)
    assert [r["y"] for r in res.rows] == [float(i) for i in range(12)]
    assert len(calls) > 1 and all(len(threads) <= 1 for threads in calls)


def test_dask_equals_serial_row_for_row(fixed_point, serial, cluster, tmp_path):
    res = sweep(fixed_point, Grid(GRID), executor=cluster.get_executor(), progress=False,
                chunksize=3, out=tmp_path / "dask.parquet")
    assert res.rows == serial.rows
    # and the file reads back to the same rows
    again = sweep(fixed_point, Grid(GRID), progress=False, out=tmp_path / "dask.parquet")
    assert again.computed == 0 and again.resumed == 30 and again.rows == serial.rows


def _kill_when_started(path, pids, done):
    """Kill the first pid once ``path`` holds a finished chunk (mid-sweep)."""
    t0 = time.time()
    while time.time() - t0 < 60 and not done.is_set():
        if path.exists() and path.read_text().count("\n") >= 2:
            os.kill(pids[0], signal.SIGKILL)
            return True
        time.sleep(0.005)
    return False


def test_dask_worker_killed_mid_sweep_loses_and_duplicates_nothing(fixed_point, long_serial,
                                                                   cluster, tmp_path):
    pids = list(cluster.run(os.getpid).values())
    out = tmp_path / "killed.csv"
    done = threading.Event()
    result = {}

    def run():
        result["res"] = sweep(fixed_point, Grid(LONG_GRID), executor=cluster.get_executor(),
                              progress=False, chunksize=1, out=out, timeout=120)
        done.set()

    th = threading.Thread(target=run)
    th.start()
    killed = _kill_when_started(out, pids, done)
    th.join(180)
    assert killed, "the sweep finished before a worker could be killed"
    res = result["res"]
    assert res.rows == long_serial.rows
    lines = out.read_text().splitlines()
    assert len(lines) == 601 and len({ln.split(",")[0] for ln in lines[1:]}) == 600
    cluster.wait_for_workers(2, timeout=60)      # the nanny restarted the killed worker


def test_own_pool_worker_killed_is_resubmitted(fixed_point, long_serial, tmp_path):
    """A pool process killed while the sweep runs: nothing lost or duplicated, the broken
    pool rebuilt. The kill can only count if it lands before the last chunk is back, so the
    grid is long (600 rows, one per chunk) and the attempt is repeated (at most 3 times)
    until a kill landed while rows were still missing."""
    reference = long_serial
    for attempt in range(3):
        out = tmp_path / f"pool-killed-{attempt}.csv"
        before = set(multiprocessing.active_children())
        result = {}

        def run():
            result["res"] = sweep(fixed_point, Grid(LONG_GRID), executor=2, progress=False,
                                  chunksize=1, out=out, timeout=120)

        th = threading.Thread(target=run)
        th.start()
        t0 = time.time()
        kids = []
        while time.time() - t0 < 30:
            kids = [p for p in multiprocessing.active_children() if p not in before]
            if kids and out.exists() and out.read_text().count("\n") >= 2:
                break
            time.sleep(0.002)
        mid_run = out.exists() and out.read_text().count("\n") < 1 + len(reference.rows)
        os.kill(kids[0].pid, signal.SIGKILL)
        th.join(180)
        res = result["res"]
        assert res.rows == reference.rows
        if mid_run and res.retries >= 1:   # the broken pool was rebuilt, chunks resubmitted
            return
    pytest.fail("no kill landed while the sweep was running in 3 attempts")


def test_resume_after_interruption_gives_the_same_file(fixed_point, tmp_path):
    whole = tmp_path / "whole.csv"
    sweep(fixed_point, Grid(GRID), progress=False, out=whole, chunksize=4)
    part = tmp_path / "part.csv"
    first = sweep(fixed_point, Grid(GRID), progress=False, out=part, chunksize=4, max_chunks=2)
    assert first.status == "partial" and first.computed == 8 and not first.complete
    # a kill mid-write leaves a cut line: it is dropped, never counted
    with open(part, "a") as fh:
        fh.write("8,0.5599999,12.3")
    second = sweep(fixed_point, Grid(GRID), progress=False, out=part, chunksize=4)
    assert second.complete and second.resumed == 8 and second.computed == 22
    assert part.read_bytes() == whole.read_bytes()


def test_parquet_resume_gives_the_same_rows(fixed_point, serial, tmp_path):
    out = tmp_path / "p.parquet"
    sweep(fixed_point, Grid(GRID), progress=False, out=out, chunksize=5, max_chunks=3)
    assert (tmp_path / "p.parquet.parts").is_dir() and not out.exists()
    res = sweep(fixed_point, Grid(GRID), progress=False, out=out, chunksize=5)
    assert res.resumed == 15 and res.rows == serial.rows
    assert not (tmp_path / "p.parquet.parts").exists()


def test_resume_refuses_another_sweep(fixed_point, tmp_path):
    out = tmp_path / "a.csv"
    sweep(fixed_point, Grid(["omega_bar=0.5:0.6:2", "mu=5:6:2"]), progress=False, out=out)
    with pytest.raises(ValueError, match="other grid points"):
        sweep(fixed_point, Grid(["omega_bar=0.5:0.7:2", "mu=5:6:2"]), progress=False, out=out)
    other = tmp_path / "b.csv"
    other.write_text("x,y\n1,2\n")
    with pytest.raises(ValueError, match="not written by a sweep"):
        sweep(fixed_point, Grid(["omega_bar=0.5:0.6:2", "mu=5:6:2"]), progress=False,
              out=other)


@pytest.mark.parametrize("axes, name", [
    ([], "empty"),
    (["mu=nan:10:3"], "`mu`"),
    (["mu=1:10:0"], "`mu`: N must be >= 1"),
    (["mu=5:5:3"], "`mu` is empty"),
    (["mu=1:10:x"], "`mu`: N must be an integer"),
    (["mu=-1:10:3:log"], "`mu`: a log axis"),
])
def test_invalid_grid_is_a_value_error_naming_it(axes, name):
    with pytest.raises(ValueError, match=name):
        Grid(axes)


def test_a_name_the_model_does_not_have(fixed_point):
    with pytest.raises(ValueError, match="`omega` is not an input of the `fixed-point`"):
        sweep(fixed_point, Grid(["omega=0.4:1.2:3"]), progress=False)
    with pytest.raises(ValueError, match="needs `omega_bar`"):
        sweep(fixed_point, Grid(["mu=2:5:2"]), progress=False)
    eig = af.analysis("pitchplunge", "eigenvalues", preset="hodges-pierce")
    with pytest.raises(ValueError, match="`speed` is not an input"):
        sweep(eig, Grid(["speed=1:2:2"]), progress=False)


def test_a_failing_point_is_a_counted_failure_row(fixed_point, tmp_path):
    # M = 0.2 is outside Table 1: that row fails with a ValueError; the others are computed
    res = sweep(fixed_point, Samples({"omega_bar": [0.6, 0.6, 0.6], "mu": [20, 20, 20],
                                      "mach": [0.3, 0.2, 0.4]}), progress=False,
                out=tmp_path / "fail.csv")
    assert res.complete and res.failures == 1 and res.status == "failures"
    bad = res.rows[1]
    assert bad["status"] == "error" and "Mach number" in bad["message"] and bad["region"] is None
    assert [r["status"] for r in res.rows] == ["converged", "error", "converged"]
    assert (tmp_path / "fail.csv").read_text().count("\n") == 4


def test_retries_exhausted_is_a_resumable_stop(fixed_point, tmp_path):
    from concurrent.futures import Future, ThreadPoolExecutor

    class Failing(ThreadPoolExecutor):
        """Every task fails as if its worker died."""

        def submit(self, fn, *a, **k):
            f = Future()
            f.set_exception(OSError("worker lost"))
            return f

    with Failing(1) as ex, pytest.raises(SweepInterrupted, match="run the sweep again"):
        sweep(fixed_point, Grid(["omega_bar=0.5:0.6:2", "mu=5:6:2"]), executor=ex,
              progress=False, retries=2, out=tmp_path / "r.csv")


def test_samples_are_reproducible():
    a = Samples.draw(["mu=normal:20:2", "omega_bar=uniform:0.4:0.8"], 50, seed=3)
    b = Samples.draw(["mu=normal:20:2", "omega_bar=uniform:0.4:0.8"], 50, seed=3)
    c = Samples.draw(["mu=normal:20:2", "omega_bar=uniform:0.4:0.8"], 50, seed=4)
    assert a.digest == b.digest != c.digest
    assert np.all((a.columns["omega_bar"] >= 0.4) & (a.columns["omega_bar"] <= 0.8))
    with pytest.raises(ValueError, match="`mu`.*standard deviation"):
        Samples.draw(["mu=normal:20:-1"], 5)


def test_generic_and_model_a_analyses_match_their_direct_calls():
    eig = af.analysis("pitchplunge", "eigenvalues", preset="hodges-pierce")
    speed = next(n for n in eig.inputs if n in ("U", "v", "V", "U_bar"))
    grid = Grid({speed: (0.5, 2.0, 4)})
    res = sweep(eig, grid, progress=False)
    system = af.System("pitchplunge", preset="hodges-pierce")
    for r in res.rows:
        lam = system.eigenvalues(**{speed: r[speed]})
        assert r["max_real"] == pytest.approx(lam.real.max(), rel=1e-12, abs=1e-14)
    bnd = af.analysis("threedof", "boundaries", settings={"v_max": 100})
    res = sweep(bnd, Grid(["k_alpha=400:600:3"]), progress=False)
    direct = af.ThreeDof(af.ThreeDofParameters.preset("seed-baseline").with_values(
        k_alpha=400.0)).boundaries(0, 100)
    assert res.rows[0]["first_speed"] == direct.first_instability.speed


# -- command line -------------------------------------------------------------------------------
def _cli(argv, capsys):
    from aeroflutter.cli import main
    rc = main(argv)
    cap = capsys.readouterr()
    return rc, cap.out, cap.err


def test_cli_sweep_writes_the_engine_rows(tmp_path, capsys):
    out = tmp_path / "b.csv"
    rc, text, _ = _cli(["sweep", "threedof", "boundaries", "--grid", "k_alpha=400:600:3",
                        "--setting", "v_max=100", "--out", str(out), "--no-progress"], capsys)
    assert rc == 0 and "3 of 3 rows" in text
    sweep(af.analysis("threedof", "boundaries", settings={"v_max": 100}),
          Grid(["k_alpha=400:600:3"]), progress=False, out=tmp_path / "d.csv")
    assert out.read_text() == (tmp_path / "d.csv").read_text()


@pytest.mark.parametrize("argv, needle", [
    (["--grid", "omega_bar=0.4:1.2:0"], "`omega_bar`: N must be >= 1"),
    (["--grid", "omega_bar=nan:1.2:3"], "`omega_bar`: LO must be finite"),
    (["--grid", "omega=0.4:1.2:3"], "`omega` is not an input"),
    ([], "give the points"),
    (["--samples", "4"], "needs at least one `--distribution"),
    (["--samples", "4", "--distribution", "omega_bar=normal:0.6"], "malformed distribution"),
    (["--grid", "omega_bar=0.4:1.2:3", "--setting", "sytem=full"], "unknown setting"),
    (["--grid", "omega_bar=0.4:1.2:3", "--workers", "0"], "`--workers` must be >= 1"),
])
def test_cli_sweep_bad_input_is_one_line_exit_2(argv, needle, tmp_path, capsys):
    rc, _out, err = _cli(["sweep", "lb16", "hopf", "--set", "theta0_deg=10", "mach=0.3",
                          "--out", str(tmp_path / "x.csv"), *argv], capsys)
    assert rc == 2 and needle in err and len(err.strip().splitlines()) == 1


# -- model B studies on the engine ------------------------------------------------------------
def _same(a, b):
    """Equal, element for element (NumPy arrays compared exactly)."""
    import dataclasses
    if dataclasses.is_dataclass(a):
        return type(a) is type(b) and all(_same(getattr(a, f.name), getattr(b, f.name))
                                          for f in dataclasses.fields(a))
    if isinstance(a, np.ndarray):
        return np.array_equal(a, b, equal_nan=a.dtype.kind in "fc")
    if isinstance(a, (tuple, list)):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    return a == b or (a != a and b != b)


def test_region_study_on_processes_equals_serial():
    from aeroflutter.models.lb16.studies import region_study
    kw = dict(theta0_deg=10.0, mach=0.3, n=4, grid=3)
    assert _same(region_study("omega_bar-mu", **kw, executor=2),
                 region_study("omega_bar-mu", **kw))
    kw = dict(omega_bar=0.6, mu=100.0, n=3, grid=3, samples=5)
    assert _same(region_study("theta0-mach", **kw, executor=2),
                 region_study("theta0-mach", **kw))


def test_flutter_vs_theta0_on_dask_equals_serial(cluster):
    from aeroflutter.models.lb16.studies import flutter_vs_theta0
    kw = dict(theta0s_deg=(16.0, 18.0), system="full", grid=21)
    par = flutter_vs_theta0(0.3, 100.0, **kw, executor=cluster.get_executor())
    ser = flutter_vs_theta0(0.3, 100.0, **kw)
    assert _same(par, ser) and [r.theta0_deg for r in par] == [16.0, 18.0]


def test_an_analysis_is_built_once_per_process(tmp_path):
    from dataclasses import dataclass

    from aeroflutter.sweeps.engine import run_chunk
    from aeroflutter.sweeps.protocol import Analysis

    builds = []

    @dataclass(frozen=True)
    class Square(Analysis):
        tag: str
        name = "square"
        inputs = ("x",)
        outputs = (("y", "float"),)

        def build(self):
            builds.append(self.tag)
            return lambda row: {"y": row["x"] ** 2, "status": "ok", "message": ""}

    a = Square(str(tmp_path))          # a key of its own
    res = sweep(a, Grid(["x=0:3:4"]), progress=False, chunksize=1)
    assert [r["y"] for r in res.rows] == [0.0, 1.0, 4.0, 9.0]
    run_chunk(a, [(9, {"x": 5.0})])
    assert builds == [str(tmp_path)]


def test_parquet_without_pyarrow_is_a_clear_import_error(monkeypatch, fixed_point, tmp_path):
    import sys
    monkeypatch.setitem(sys.modules, "pyarrow", None)
    monkeypatch.setitem(sys.modules, "pyarrow.parquet", None)
    with pytest.raises(ImportError, match=r"pip install 'aeroflutter\[sweep\]'"):
        sweep(fixed_point, Grid(["omega_bar=0.5:0.6:2", "mu=5:6:2"]), progress=False,
              out=tmp_path / "x.parquet")


def test_cli_lb_study_with_workers_prints_the_serial_json(capsys):
    argv = ["lb", "region-map", "--plane", "omega_bar-mu", "--theta0-deg", "10", "--mach",
            "0.3", "--points", "3", "--grid", "3", "--json"]
    rc, serial, _ = _cli(argv, capsys)
    rc2, parallel, _ = _cli(argv + ["--workers", "2"], capsys)
    serial, parallel = json.loads(serial), json.loads(parallel)
    for d in (serial, parallel):        # the header's inputs name the flags given
        d.pop("inputs")
    assert rc == rc2 == 0 and parallel == serial
    rc, _out, err = _cli(argv + ["--workers", "0"], capsys)
    assert rc == 2 and "`--workers` must be >= 1" in err


def _openblas_threads():
    """The thread count of the OpenBLAS this process has loaded (NumPy's), or None."""
    import ctypes
    with open("/proc/self/maps") as fh:
        libs = sorted({ln.split()[-1] for ln in fh if "openblas" in ln and ".so" in ln})
    for path in libs:
        lib = ctypes.CDLL(path)
        for name in ("scipy_openblas_get_num_threads64_", "openblas_get_num_threads64_",
                     "openblas_get_num_threads"):
            if hasattr(lib, name):
                return int(getattr(lib, name)())
    return None


def _thread_report():
    """What a worker sees: its thread variables, OpenBLAS's threads, how it was started."""
    from aeroflutter.sweeps.workers import SINGLE_THREAD
    return ({k: os.environ.get(k) for k in SINGLE_THREAD}, _openblas_threads(),
            multiprocessing.current_process()._start_method if hasattr(
                multiprocessing.current_process(), "_start_method") else None)


def test_own_pool_workers_run_one_blas_thread(monkeypatch):
    """The engine's pool spawns its workers with OMP/OPENBLAS/MKL_NUM_THREADS = 1 set before
    NumPy loads: OpenBLAS in the worker runs one thread, whatever the caller's NumPy runs
    (the caller here without the variables); an explicit setting of the caller is kept."""
    from aeroflutter.sweeps.engine import _OwnPool
    from aeroflutter.sweeps.workers import SINGLE_THREAD
    for k in SINGLE_THREAD:
        monkeypatch.delenv(k, raising=False)
    pool = _OwnPool(1)
    try:
        env, blas, method = pool.submit(_thread_report).result(timeout=120)
    finally:
        pool.shutdown()
    assert env == SINGLE_THREAD and method == "spawn"
    assert blas == 1, f"the worker's OpenBLAS runs {blas} threads"
    assert all(k not in os.environ for k in SINGLE_THREAD)     # the caller's env untouched
    monkeypatch.setenv("OPENBLAS_NUM_THREADS", "2")
    pool = _OwnPool(1)
    try:
        env, blas, _m = pool.submit(_thread_report).result(timeout=120)
    finally:
        pool.shutdown()
    assert env["OPENBLAS_NUM_THREADS"] == "2" and env["OMP_NUM_THREADS"] == "1"
    assert blas == min(2, os.cpu_count() or 1)      # OpenBLAS caps it at the cores


_MAIN_ANALYSIS = """
from dataclasses import dataclass
from aeroflutter.sweeps import Analysis, Grid, sweep

@dataclass(frozen=True)
class Square(Analysis):
    name = "square"
    inputs = ("x",)
    outputs = (("y", "float"),)
    def build(self):
        return lambda row: {"y": row["x"] ** 2, "status": "ok", "message": ""}

try:
    sweep(Square(), Grid(["x=0:3:4"]), executor=2, progress=False)
except ValueError as exc:
    print("ValueError:", exc)
"""


@pytest.mark.parametrize("how", ["-c", "-"])
def test_own_pool_refuses_what_spawned_workers_cannot_import(how):
    """An analysis class of an interactive session (``python -c``: no main file) or a
    script read from stdin: a ValueError naming why, before any worker starts (not a
    broken pool and retries)."""
    import subprocess
    import sys
    argv = [sys.executable, "-c", _MAIN_ANALYSIS] if how == "-c" else [sys.executable, "-"]
    out = subprocess.run(argv, input=None if how == "-c" else _MAIN_ANALYSIS,
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    line = out.stdout.strip()
    if how == "-c":
        assert "ValueError: the analysis class `Square` is defined in an interactive" in line
    else:
        assert "ValueError: `executor` as a number of workers" in line and "<stdin>" in line
    assert "Traceback" not in out.stderr
