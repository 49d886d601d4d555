"""The sweep engine: one analysis over a grid or sample table, on any executor.

:func:`sweep` splits the rows not yet in ``out`` into chunks (each task is a chunk, so the
scheduling cost is paid once per chunk, not per point), runs them serially or on any
:class:`concurrent.futures.Executor` (a process pool, or Dask's
``distributed.Client(...).get_executor()``), and writes each finished chunk to ``out``
(:mod:`.store`). In a worker the analysis is built once per process (:func:`.protocol.evaluator`).

Failures:

* a point whose evaluation fails is a failure row (its status and message), counted, never
  dropped;
* a chunk whose task fails (a worker killed, a broken pool, a lost connection) is submitted
  again, up to ``retries`` times; a pool the engine owns (``executor=N``) is rebuilt when it
  breaks. The engine writes a row only once (rows carry their index), so a chunk retried
  after it had in fact finished is not duplicated;
* when no chunk finishes for ``timeout`` seconds the engine rebuilds its own pool (or, on a
  caller's executor, stops): never a hang. A stop raises :class:`SweepInterrupted` with the
  rows written so far in ``out``; running the same sweep again resumes it.
"""
from __future__ import annotations

import math
import os
import sys
from concurrent.futures import FIRST_COMPLETED, CancelledError, Executor, wait
from concurrent.futures import TimeoutError as FuturesTimeout
from dataclasses import dataclass

from .inputs import Points, as_points
from .protocol import Analysis, evaluate_row, evaluator
from .store import Store
from .workers import check_spawnable, process_pool

#: largest and smallest default chunk
MAX_CHUNK = 512


class SweepInterrupted(RuntimeError):
    """A sweep stopped before its last row (rows so far are in ``out``; run it again to
    resume)."""


@dataclass(frozen=True)
class SweepResult:
    """The rows of a sweep.

    Attributes
    ----------
    analysis : the analysis name. columns : (name, type) pairs of a row.
    rows : tuple of row dicts sorted by ``index`` (inputs, outputs, status, message).
    computed : rows computed by this call. resumed : rows read back from ``out``.
    failures : rows whose status is not one of the analysis's ``ok`` statuses.
    retries : chunk resubmissions (a worker died, a pool broke, a stall).
    complete : every row of the grid or table is present.
    path : the output file, or None.
    status : "ok" (complete, no failure), "failures" (complete, some failure rows) or
        "partial" (stopped early with ``max_chunks``).
    message : account.
    """

    analysis: str
    columns: tuple
    rows: tuple
    computed: int
    resumed: int
    failures: int
    retries: int
    complete: bool
    path: str | None
    status: str
    message: str

    def column(self, name) -> list:
        """The values of one column, in index order."""
        return [r[name] for r in self.rows]


def _workers(executor) -> int:
    """Parallel slots of an executor (for the default chunk size)."""
    n = getattr(executor, "_max_workers", None)
    if n:
        return int(n)
    client = getattr(executor, "_client", None)        # distributed.ClientExecutor
    if client is not None:
        try:
            return max(1, sum(client.nthreads().values()))
        except (OSError, TimeoutError, AttributeError):
            return 1
    return os.cpu_count() or 1


def run_chunk(analysis: Analysis, rows) -> list:
    """Evaluate one chunk [(index, inputs), ...] in this process (the analysis built once
    per process); the task a worker runs."""
    ev = evaluator(analysis)
    return [{"index": i, **inputs, **evaluate_row(analysis, ev, inputs)} for i, inputs in rows]


class _OwnPool:
    """A process pool the engine owns (spawned single-thread workers,
    :func:`.workers.process_pool`), rebuilt when it breaks or stalls."""

    def __init__(self, n: int):
        if isinstance(n, bool) or int(n) != n or int(n) < 1:
            raise ValueError(f"`executor` as a number of workers must be >= 1, got {n!r}")
        self.n = int(n)
        self.pool = process_pool(self.n)
        self._max_workers = self.n

    def submit(self, *a):
        return self.pool.submit(*a)

    def rebuild(self) -> None:
        procs = list(getattr(self.pool, "_processes", {}).values())
        self.pool.shutdown(wait=False, cancel_futures=True)
        for p in procs:        # only the pool's own worker processes
            if p.is_alive():
                p.kill()
        self.pool = process_pool(self.n)

    def shutdown(self) -> None:
        self.pool.shutdown(wait=True, cancel_futures=True)


def _progress(total, initial, enabled, label):
    if not enabled:
        return None
    stream = sys.stderr
    if not (hasattr(stream, "isatty") and stream.isatty()):
        return None
    try:
        from tqdm import tqdm
    except ImportError:
        return None
    return tqdm(total=total, initial=initial, desc=label, unit="pt", file=stream,
                dynamic_ncols=True)


def sweep(analysis: Analysis, grid_or_samples, executor=None, progress: bool = True,
          out=None, *, chunksize: int | None = None, retries: int = 3,
          timeout: float | None = 900.0, resume: bool = True,
          max_chunks: int | None = None) -> SweepResult:
    """Run ``analysis`` at every row of ``grid_or_samples``.

    Parameters
    ----------
    analysis : an :class:`~aeroflutter.sweeps.protocol.Analysis` (e.g. from
        :func:`~aeroflutter.sweeps.analyses.analysis`).
    grid_or_samples : a :class:`~aeroflutter.sweeps.inputs.Grid`, a
        :class:`~aeroflutter.sweeps.inputs.Samples` table or {name: values}; every name an
        input of the analysis.
    executor : None (serial, in this process), an int N (a process pool of N workers owned
        by the engine) or any :class:`concurrent.futures.Executor` (e.g.
        ``distributed.Client(cluster).get_executor()``).
    progress : a progress bar (tqdm) on stderr when it is a terminal.
    out : output file (CSV, or Parquet for ``.parquet``/``.pq``); None keeps rows in memory.
    chunksize : rows per task (default: about 8 chunks per worker, at most 512).
    retries : resubmissions of one chunk before the sweep stops (SweepInterrupted).
    timeout : seconds without a finished chunk before the engine rebuilds its pool or stops
        (None: wait for ever).
    resume : keep the rows already in ``out`` (default) and compute only the others.
    max_chunks : compute at most this many chunks, then return a "partial" result (a
        time-boxed slice of a long sweep; the next call resumes it).

    Returns
    -------
    SweepResult

    Raises
    ------
    ValueError
        A varied name that is not an input of the analysis, a bad grid or table, bad
        arguments, or an ``out`` that holds another sweep.
    SweepInterrupted
        A chunk failed more than ``retries`` times, or the caller's executor stalled.
    """
    if not isinstance(analysis, Analysis):
        raise ValueError(f"`analysis` must be an Analysis, got {type(analysis).__name__}")
    points: Points = as_points(grid_or_samples)
    analysis.check_inputs(points.names)
    if isinstance(executor, int) and not isinstance(executor, bool):
        check_spawnable(type(analysis))     # before any file or worker exists
    for name, v, least in (("chunksize", chunksize, 1), ("max_chunks", max_chunks, 1)):
        if v is not None and (isinstance(v, bool) or int(v) != v or int(v) < least):
            raise ValueError(f"`{name}` must be an integer >= {least}, got {v!r}")
    if isinstance(retries, bool) or int(retries) != retries or retries < 0:
        raise ValueError(f"`retries` must be an integer >= 0, got {retries!r}")
    if timeout is not None and not (isinstance(timeout, (int, float)) and timeout > 0):
        raise ValueError(f"`timeout` must be > 0 seconds or None, got {timeout!r}")
    clash = [n for n in points.names if n in ("index", "status", "message")
             or n in dict(analysis.outputs)]
    if clash:
        raise ValueError(f"input name(s) {', '.join(f'`{n}`' for n in clash)} clash with "
                         f"output columns")
    columns = (("index", "int"), *((n, "float") for n in points.names),
               *analysis.outputs, ("status", "status"), ("message", "message"))
    ev = evaluator(analysis)     # built here first: a bad analysis fails before any task
    del ev
    store = None
    done: dict = {}
    if out is not None:
        store = Store(out, columns, {"key": analysis.key(), "digest": points.digest,
                                     "analysis": analysis.describe(),
                                     "points": points.describe()}, resume=resume)
        done = store.existing()
        store.write_meta(complete=False, rows=points.size)
    resumed = len(done)
    todo = [i for i in range(points.size) if i not in done]
    own = None
    if isinstance(executor, (int,)) and not isinstance(executor, bool):
        own = executor = _OwnPool(executor)
    elif executor is not None and not isinstance(executor, Executor) and \
            not hasattr(executor, "submit"):
        raise ValueError(f"`executor` must be None, a number of workers or a "
                         f"concurrent.futures.Executor, got {type(executor).__name__}")
    workers = 1 if executor is None else _workers(executor)
    if chunksize is None:
        chunksize = max(1, min(MAX_CHUNK, math.ceil(len(todo) / (8 * workers)) or 1))
    chunks = [todo[k:k + chunksize] for k in range(0, len(todo), chunksize)]
    if max_chunks is not None:
        chunks = chunks[:int(max_chunks)]
    bar = _progress(points.size, resumed, progress, analysis.name)
    computed = 0
    n_retries = 0

    def accept(rows):
        nonlocal computed
        fresh = [r for r in rows if r["index"] not in done]
        for r in fresh:
            done[r["index"]] = r
        if store is not None:
            store.append(fresh)
        computed += len(fresh)
        if bar is not None:
            bar.update(len(fresh))

    try:
        if executor is None:
            for c in chunks:
                accept(run_chunk(analysis, points.rows(c)))
        else:
            n_retries = _run_parallel(executor, own, analysis, points, chunks, accept,
                                      int(retries), timeout, workers, done)
    finally:
        if bar is not None:
            bar.close()
        if own is not None:
            own.shutdown()
    complete = len(done) == points.size
    rows = tuple(done[i] for i in sorted(done))
    ok = set(analysis.ok)
    failures = sum(1 for r in rows if r["status"] not in ok)
    if store is not None and complete:
        store.finish(rows)
    if store is not None:
        store.write_meta(complete=complete, rows=points.size, written=len(rows),
                         failures=failures)
    status = "partial" if not complete else ("failures" if failures else "ok")
    msg = (f"{analysis.name}: {len(rows)} of {points.size} rows ({computed} computed, "
           f"{resumed} resumed), {failures} failure(s)"
           + (f", {n_retries} chunk resubmission(s)" if n_retries else "")
           + ("" if complete else "; partial: run again to resume"))
    return SweepResult(analysis.name, columns, rows, computed, resumed, failures, n_retries,
                       complete, None if store is None else str(store.path), status, msg)


def _run_parallel(executor, own, analysis, points, chunks, accept, retries, timeout,
                  workers, done) -> int:
    """Submit chunks in a window of 2 per worker, accept results as they finish, resubmit
    failed chunks; returns the number of resubmissions."""
    queue = list(range(len(chunks)))[::-1]         # pop() takes the lowest chunk first
    attempts = [0] * len(chunks)
    pending: dict = {}
    window = max(2, 2 * workers)
    n_retries = 0
    retry_count = [0]

    def submit(k):
        rows = [(i, points.row(i)) for i in chunks[k] if i not in done]
        if not rows:
            return
        pending[executor.submit(run_chunk, analysis, rows)] = k

    def retry(k, why):
        nonlocal n_retries
        attempts[k] += 1
        n_retries += 1
        if attempts[k] > retries:
            raise SweepInterrupted(f"chunk {k} (rows {chunks[k][0]}..{chunks[k][-1]}) failed "
                                   f"{attempts[k]} times (last: {why}); the rows finished so "
                                   f"far are kept: run the sweep again to resume")
        queue.append(k)

    while queue or pending:
        while queue and len(pending) < window:
            k = queue.pop()
            try:
                submit(k)
            except RuntimeError as exc:        # a broken pool refuses new work
                if own is None:
                    raise SweepInterrupted(f"the executor refused work ({exc}); the rows "
                                           f"finished so far are kept: run the sweep again "
                                           f"to resume") from None
                queue.append(k)
                for f, j in list(pending.items()):
                    pending.pop(f)
                    queue.append(j)
                own.rebuild()
                retry_count[0] += 1
                if retry_count[0] > retries * max(1, len(chunks)):
                    raise SweepInterrupted("the process pool keeps breaking") from None
        if not pending:
            continue
        finished, _ = wait(list(pending), timeout=timeout, return_when=FIRST_COMPLETED)
        if not finished:                       # a stall: nothing finished for `timeout` s
            lost = list(pending.values())
            for f in pending:
                f.cancel()
            pending.clear()
            if own is None:
                raise SweepInterrupted(f"no chunk finished for {timeout:g} s on the "
                                       f"executor; the rows finished so far are kept: run "
                                       f"the sweep again to resume")
            own.rebuild()
            for k in lost:
                retry(k, f"no result for {timeout:g} s")
            continue
        broken = False
        for f in finished:
            k = pending.pop(f)
            try:
                accept(f.result())
            except (CancelledError, FuturesTimeout, OSError, RuntimeError, EOFError,
                    ConnectionError) as exc:
                broken = broken or own is not None and "Broken" in type(exc).__name__
                retry(k, f"{type(exc).__name__}: {exc}")
            except Exception as exc:  # noqa: BLE001 - e.g. distributed's KilledWorker
                retry(k, f"{type(exc).__name__}: {exc}")
        if broken:     # a dead process breaks the whole pool: every pending chunk is lost
            for f, k in list(pending.items()):
                pending.pop(f)
                retry(k, "the process pool broke")
            own.rebuild()
    return n_retries
