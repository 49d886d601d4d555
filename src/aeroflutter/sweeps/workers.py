"""The engine's own worker processes: spawned, with one BLAS/OpenMP thread each.

:func:`process_pool` is the ``concurrent.futures.ProcessPoolExecutor`` behind
``sweep(..., executor=N)``. Its workers are *spawned* (a fresh interpreter, not a fork of the
caller) with ``OMP_NUM_THREADS``, ``OPENBLAS_NUM_THREADS`` and ``MKL_NUM_THREADS`` set to 1 in
their environment from the start, as Dask's workers have them: the BLAS libraries read these
variables once, when NumPy loads, so they must be there before the worker imports anything. A
fork would inherit the caller's NumPy with its threads already started (and forking a process
that runs threads, such as a Dask client or a progress bar, is unsafe). A variable the caller
has set explicitly is passed on unchanged (``OPENBLAS_NUM_THREADS=4 aeroflutter sweep ...``
gives each worker 4 threads).

Why one thread: the analyses solve many small dense problems (16 x 16 eigenproblems for model
B), which BLAS threads do not speed up, and N workers with a thread per core each contend for
the cores (``docs/sweeps.md``, "Threads").

As with any spawned process (the default on macOS and Windows, and from Python 3.14 on Linux),
a script that calls ``sweep(..., executor=N)`` at top level must guard it with
``if __name__ == "__main__":``: each worker imports the caller's main module; what the
workers could not import is refused up front (:func:`check_spawnable`).
"""
from __future__ import annotations

import os
import sys
import threading
from concurrent.futures import ProcessPoolExecutor
from multiprocessing.context import SpawnContext, SpawnProcess

#: the environment of a worker (set unless the caller has set the variable)
SINGLE_THREAD = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}

_ENV_LOCK = threading.Lock()


class _SingleThreadProcess(SpawnProcess):
    """A spawned process started with :data:`SINGLE_THREAD` in its environment."""

    @staticmethod
    def _Popen(process_obj):
        # the child inherits the C environment at the moment it is spawned: the variables
        # are added for the duration of the spawn only (the caller's own BLAS is loaded
        # already and is not affected), under a lock against a concurrent spawn
        with _ENV_LOCK:
            added = {k: v for k, v in SINGLE_THREAD.items() if k not in os.environ}
            os.environ.update(added)
            try:
                return SpawnProcess._Popen(process_obj)
            finally:
                for k in added:
                    os.environ.pop(k, None)


class _SingleThreadContext(SpawnContext):
    Process = _SingleThreadProcess


def check_spawnable(task_type: type) -> None:
    """ValueError, before any worker starts, where spawned workers could not run the task:
    a caller whose main module is not a file they can import (a script read from stdin), or
    a task class defined in a main module they cannot import (an interactive session or
    notebook: no file). A Dask executor pickles such classes by value and runs them."""
    main = sys.modules.get("__main__")
    path = getattr(main, "__file__", None)
    if path is not None and not os.path.isfile(path):
        raise ValueError(f"`executor` as a number of workers spawns processes that import "
                         f"the main module, and `{path}` is not a file: run the script from "
                         f"a file, or use executor=None or a Dask executor")
    if task_type.__module__ == "__main__" and path is None:
        raise ValueError(f"the analysis class `{task_type.__name__}` is defined in an "
                         f"interactive session, which the spawned workers of `executor` as a "
                         f"number cannot import: define it in a module, or use executor=None "
                         f"or a Dask executor")


def process_pool(n: int) -> ProcessPoolExecutor:
    """A process pool of ``n`` spawned single-thread workers (module docstring)."""
    return ProcessPoolExecutor(int(n), mp_context=_SingleThreadContext())
