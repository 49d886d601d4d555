"""Newton's method in one compiled call: a C driver around a compiled CasADi function.

``newton_driver(fun, kernel)`` compiles, in one translation unit, CasADi's generated C of
``fun`` (inputs ``y`` and data inputs, outputs the residual ``r(y, data)`` and its dense
Jacobian ``J = dr/dy``, the augmented Hopf system of :meth:`HopfProblem._aug
<aeroflutter.solvers.bifurcation.problem.HopfProblem._aug>`) and the hand-written driver
``newton_driver.c``: a dense LU with partial pivoting (LAPACK's ``dgetf2`` algorithm: the
first entry of largest modulus in the column as the pivot), forward and back substitution, and
the Newton loop of :func:`~aeroflutter.solvers.bifurcation.location._newton`, test for test:
convergence |r| <= tol, the iteration limit, the LU pivot-ratio singularity test, halving a step
only when it gives non-finite values, divergence, stagnation. It returns the residual-norm
history, the iterations, an exit code (:data:`EXIT_CODES`) and the pivot ratio; the status and
the message are decided in Python from those, by the same code as the Python loop
(``location._outcome``). One Newton solve is then one call, with no Python per iteration and
no LAPACK call (no LAPACK library is there to link against, and CasADi's own generated linear
solvers are several times slower on these matrices: docs/performance.md).

The library goes through the kernel cache of :mod:`aeroflutter.kernels`
(:func:`~aeroflutter.kernels.compiled_library`: same key, lock, atomic replacement, digest and
fallback), and is loaded with ctypes. Where it cannot be built, ``kernel="auto"`` gives None
after a one-line notice (the caller runs Newton in Python around the compiled kernel) and
``kernel="compiled"`` raises :class:`~aeroflutter.kernels.KernelError`.

The results agree with the Python loop to rounding: the residual and Jacobian are the same
compiled code, and only the LU (unblocked here, LAPACK's blocked one there) and the norms'
summation order round differently.
"""
from __future__ import annotations

import ctypes
import hashlib
from pathlib import Path

import casadi as ca
import numpy as np

from . import kernels

#: exit codes of a Newton loop, the compiled one here and the Python one of
#: ``location._newton`` (written into the C source's configuration block)
CONVERGED, MAX_ITER, SINGULAR, NONFINITE_START, NONFINITE_STEP, DIVERGED, STAGNATED = range(7)
#: exit codes of the compiled driver only (no result: an error is raised)
NO_MEMORY, EVAL_FAILED = 7, 8
#: exit code of the chord corrector only: a non-finite correction (its LU stays valid)
NONFINITE_CORRECTION = 9
EXIT_CODES = {"CONVERGED": CONVERGED, "MAX_ITER": MAX_ITER, "SINGULAR": SINGULAR,
              "NONFINITE_START": NONFINITE_START, "NONFINITE_STEP": NONFINITE_STEP,
              "DIVERGED": DIVERGED, "STAGNATED": STAGNATED, "NO_MEMORY": NO_MEMORY,
              "EVAL_FAILED": EVAL_FAILED, "NONFINITE_CORRECTION": NONFINITE_CORRECTION}

_DRIVER_C = Path(__file__).with_name("newton_driver.c")
_D, _I = ctypes.c_double, ctypes.c_int
_P = ctypes.c_void_p


class NewtonDriver:
    """The compiled Newton loop of one CasADi function (built by :func:`newton_driver`).

    ``driver(y0, data, tol, max_iter, diverge, stagnation, rcond_min, halvings)`` with
    ``data`` the data inputs of the function concatenated (in input order) returns
    (y, history, iterations, exit code, pivot ratio): the last accepted iterate, the
    residual 2-norm of every iterate (initial guess first), the iterations taken, the
    :data:`EXIT_CODES` value and the LU pivot ratio (of the singular Jacobian for
    ``SINGULAR``, of the Jacobian at the solution for ``CONVERGED``, else NaN).
    """

    def __init__(self, lib: ctypes.CDLL, fun: ca.Function, path: Path):
        self.lib = lib
        self.path = path
        self.source = fun
        self.name = fun.name()
        self.n = fun.nnz_in(0)
        self.data_size = sum(fun.nnz_in(i) for i in range(1, fun.n_in()))
        self._newton = lib.aeroflutter_newton
        self._newton.restype = _I
        self._newton.argtypes = [_P, _P, _P, _D, _I, _D, _D, _D, _I]
        self._lu = lib.aeroflutter_lu_solve
        self._lu.restype = _I
        self._lu.argtypes = [_I, _P, _P, _D, _P]

    def __call__(self, y0, data, tol: float, max_iter: int, diverge: float, stagnation: float,
                 rcond_min: float, halvings: int):
        n, d, k = self.n, self.data_size, int(max_iter)
        y0, data = np.asarray(y0, dtype=float).ravel(), np.asarray(data, dtype=float).ravel()
        if y0.size != n or data.size != d:      # (no broadcasting into C)
            raise ValueError(f"the Newton driver of `{self.name}` takes {n} unknowns and {d} "
                             f"data values, got {y0.size} and {data.size}")
        buf = np.empty(n + d + k + 3)       # y | data | history, iterations, ratio
        buf[:n] = y0
        buf[n:n + d] = data
        base = buf.ctypes.data
        code = self._newton(base, base + 8 * n, base + 8 * (n + d), tol, k, diverge,
                            stagnation, rcond_min, halvings)
        if code >= NO_MEMORY:
            what = "out of memory" if code == NO_MEMORY else "the CasADi function failed"
            raise RuntimeError(f"the compiled Newton driver of `{self.name}` stopped: {what}")
        out = buf[n + d:]
        it = int(out[k + 1])
        # NONFINITE_START: iterations 0, history (inf,) as the Python loop gives it
        return buf[:n].copy(), tuple(out[:it + 1].tolist()), it, code, float(out[k + 2])

    def function(self) -> ca.Function | None:
        """The CasADi function itself, compiled: loaded (``ca.external``) from the driver's
        library, which holds its whole generated code; None if it does not load with the
        function's signature."""
        return kernels._load(self.source, self.path)

    def lu_solve(self, A, b, rcond_min: float):
        """Solve A x = b with the driver's LU: (x or None when singular, pivot ratio); the
        singularity test is that of :func:`~aeroflutter.solvers.bifurcation._linalg._lu_solve`
        (pivot ratio not above ``rcond_min``, or a non-finite x)."""
        A = np.array(A, dtype=float, order="F")
        x = np.array(b, dtype=float).ravel()
        n = x.size
        if A.shape != (n, n):
            raise ValueError(f"`A` must be ({n}, {n}), got {A.shape}")
        ratio = np.zeros(1)
        code = self._lu(n, A.ctypes.data, x.ctypes.data, rcond_min, ratio.ctypes.data)
        if code == NO_MEMORY:
            raise MemoryError("the compiled LU ran out of memory")
        return (None if code == SINGULAR else x), float(ratio[0])


class ChordDriver:
    """The compiled chord corrector of one bordered system (built by :func:`chord_driver`):
    the loop of :func:`~aeroflutter.solvers.bifurcation.corrector._chord_correct` in C.

    ``driver(y_pred, data, wt, target, tol, max_iter, diverge, fix, rcond_min, halvings,
    stagnation, chord_ratio)`` (``fix`` None or the unknown held at ``target``) returns
    (y, history, iterations, exit code, refreshes, pivot ratio, lu, piv, y_lu): the last
    iterate, the bordered residual 2-norm of every iterate (predictor first), the
    corrections taken, the :data:`EXIT_CODES` value, the Jacobian refreshes, and the LU of
    the last bordered Jacobian [J(y_lu); wt^T] as SciPy's ``dgetrf`` gives it (Fortran
    order, 0-based pivots: ``dgetrs`` solves with it), valid unless the code is
    ``SINGULAR``. :meth:`function` and :meth:`residual_function` are the two CasADi
    functions of the library, compiled.
    """

    def __init__(self, lib: ctypes.CDLL, fun: ca.Function, rfun: ca.Function, path: Path):
        self.lib, self.path, self.source, self.residual_source = lib, path, fun, rfun
        self.name = fun.name()
        self.n = fun.nnz_in(0)
        self.data_size = sum(fun.nnz_in(i) for i in range(1, fun.n_in()))
        self._chord = lib.aeroflutter_chord
        self._chord.restype = _I
        self._chord.argtypes = [_P, _P, _P, _D, _D, _I, _D, _I, _D, _I, _D, _D, _P, _P, _P, _P]

    def __call__(self, y_pred, data, wt, target: float, tol: float, max_iter: int,
                 diverge: float, fix, rcond_min: float, halvings: int, stagnation: float,
                 chord_ratio: float):
        n, k = self.n, int(max_iter)
        y = np.array(y_pred, dtype=float)           # (a copy: the driver writes into it)
        data = np.ascontiguousarray(data, dtype=float)
        wt = np.ascontiguousarray(wt, dtype=float)
        if y.shape != (n,) or data.shape != (self.data_size,) or wt.shape != (n,):
            raise ValueError(f"the chord driver of `{self.name}` takes {n} unknowns, "
                             f"{self.data_size} data values and a border of {n}")
        out = np.empty(k + 4)
        lu = np.empty((n, n), order="F")
        piv = np.empty(n, dtype=np.int32)
        y_lu = np.empty(n)
        code = self._chord(y.ctypes.data, data.ctypes.data, wt.ctypes.data, float(target),
                           tol, k, diverge, -1 if fix is None else int(fix), rcond_min,
                           halvings, stagnation, chord_ratio, out.ctypes.data, lu.ctypes.data,
                           piv.ctypes.data, y_lu.ctypes.data)
        if code in (NO_MEMORY, EVAL_FAILED):
            what = "out of memory" if code == NO_MEMORY else "the CasADi function failed"
            raise RuntimeError(f"the compiled chord driver of `{self.name}` stopped: {what}")
        it = int(out[k + 1])
        return (y, tuple(out[:it + 1].tolist()), it, code, int(out[k + 2]), float(out[k + 3]),
                lu, piv, y_lu)

    def function(self) -> ca.Function | None:
        """The (y, data...) -> (r, J) function, compiled, from the driver's library (loaded
        on first use)."""
        if not hasattr(self, "_fun"):
            self._fun = kernels._load(self.source, self.path)
        return self._fun

    def residual_function(self) -> ca.Function | None:
        """The (y, data...) -> r function, compiled, from the driver's library (loaded on
        first use)."""
        if not hasattr(self, "_rfun"):
            self._rfun = kernels._load(self.residual_source, self.path)
        return self._rfun


def _config(fun: ca.Function, sizes_of) -> list:
    """The configuration lines common to both drivers: the data inputs' offsets, CasADi's
    work sizes (``sizes_of("ARG")``...) and the exit codes."""
    sizes = [fun.nnz_in(i) for i in range(1, fun.n_in())]
    offsets = [0, *np.cumsum([0, *sizes[:-1]]).tolist()] if sizes else [0]
    return [
        f"#define AF_N_IN {fun.n_in()}",
        f"static const long af_in_offset[{len(offsets)}] = "
        f"{{{', '.join(str(int(o)) for o in offsets)}}};",
        *(f"#define AF_SZ_{what} {sizes_of(what)}" for what in ("ARG", "RES", "IW", "W")),
        *(f"#define AF_{name} {code}" for name, code in EXIT_CODES.items()),
    ]


def chord_source(fun: ca.Function, rfun: ca.Function) -> str:
    """The C source of the chord driver of (``fun``, ``rfun``): CasADi's code of both, the
    configuration block, ``newton_driver.c`` in its ``AF_CHORD`` part. RuntimeError when they
    cannot be driven (no C, compiled kernels inside, or not (y, data...) -> (R, dense dR/dy)
    with m = n - 1 equations and (y, data...) -> R on the same inputs)."""
    n = fun.nnz_in(0)
    m = n - 1
    if not (fun.n_out() == 2 and rfun.n_out() == 1 and fun.n_in() >= 1
            and fun.n_in() == rfun.n_in() and fun.nnz_out(0) == m and rfun.nnz_out(0) == m
            and fun.sparsity_out(1).is_dense() and fun.size_out(1) == (m, n)
            and all(fun.sparsity_in(i).is_dense() and rfun.nnz_in(i) == fun.nnz_in(i)
                    for i in range(fun.n_in()))):
        raise RuntimeError(f"`{fun.name()}`, `{rfun.name()}` are not a bordered system's "
                           f"(y, data...) -> (R, dense dR/dy) and -> R")
    gen = ca.CodeGenerator(f"{fun.name()}_chord.c", {"with_header": False})
    gen.add(fun)
    gen.add(rfun)
    source = gen.dump()
    if kernels._EXTERNAL_MARK in source:
        raise RuntimeError(f"`{fun.name()}` calls compiled kernels")

    def size(what):
        return max(getattr(f, f"sz_{what.lower()}")() for f in (fun, rfun))

    config = ["/* aeroflutter.newton_driver: configuration of the chord driver below */",
              "#define AF_CHORD 1", f"#define AF_FUN {fun.name()}",
              f"#define AF_RFUN {rfun.name()}", f"#define AF_N {n}", f"#define AF_M {m}",
              *_config(fun, size)]
    return "\n".join([source, *config, _DRIVER_C.read_text()])


def chord_driver(fun: ca.Function, rfun: ca.Function, kernel=None) -> ChordDriver | None:
    """The compiled chord driver of the bordered system (``fun``: R and J, ``rfun``: R), or
    None on the ``vm`` path and, after a one-line notice, where ``kernel="auto"`` cannot
    have it; ``kernel="compiled"``: the driver or :class:`~aeroflutter.kernels.KernelError`.
    Built and cached as :func:`newton_driver`'s library."""
    return _driver(fun, "chord", lambda: chord_source(fun, rfun),
                   lambda lib, so: ChordDriver(lib, fun, rfun, so), kernel,
                   "the chord corrector runs in Python around the compiled kernels")


def driver_source(fun: ca.Function) -> str:
    """The C source of ``fun``'s driver: CasADi's code of ``fun``, the configuration block,
    ``newton_driver.c``. RuntimeError when ``fun`` cannot be driven (CasADi cannot generate C
    for it, it calls other compiled code, or its signature is not (y, data...) -> (r, J))."""
    n = fun.nnz_in(0)
    if not (fun.n_out() == 2 and fun.n_in() >= 1 and fun.nnz_out(0) == n
            and fun.sparsity_out(1).is_dense() and fun.size_out(1) == (n, n)
            and all(fun.sparsity_in(i).is_dense() for i in range(fun.n_in()))):
        raise RuntimeError(f"`{fun.name()}` is not (y, data...) -> (r, dense dr/dy)")
    source = kernels._source(fun)
    if kernels._EXTERNAL_MARK in source:
        raise RuntimeError(f"`{fun.name()}` calls compiled kernels")
    config = ["/* aeroflutter.newton_driver: configuration of the driver below */",
              f"#define AF_FUN {fun.name()}", f"#define AF_N {n}",
              *_config(fun, lambda what: getattr(fun, f"sz_{what.lower()}")())]
    return "\n".join([source, *config, _DRIVER_C.read_text()])


def newton_driver(fun: ca.Function, kernel=None) -> NewtonDriver | None:
    """The compiled Newton driver of ``fun`` (see the module docstring), or None on the
    ``vm`` path and, after a one-line notice, where ``kernel="auto"`` cannot have it;
    ``kernel="compiled"``: the driver or :class:`~aeroflutter.kernels.KernelError`."""
    return _driver(fun, "newton", lambda: driver_source(fun),
                   lambda lib, so: NewtonDriver(lib, fun, so), kernel,
                   "Newton's method runs in Python around the compiled kernel")


def _driver(fun: ca.Function, kind: str, source_of, make, kernel, then: str):
    """The ``kind`` ("newton" or "chord") driver of ``fun``: its C from ``source_of()``
    (RuntimeError: cannot be driven), built and cached by
    :func:`aeroflutter.kernels.compiled_library`, loaded with ctypes and wrapped by
    ``make(lib, path)`` when the library's ``aeroflutter_<kind>_size()`` is ``fun``'s
    number of unknowns; None on the ``vm`` path or (``auto``, after a notice ending with
    ``then``) where it cannot be had."""
    kernel = kernels.check_kernel(kernel)
    if kernel == "vm":
        return None
    name = f"{fun.name()}_{kind}"
    what = "Newton" if kind == "newton" else kind
    try:
        source = source_of()
    except RuntimeError as exc:
        return kernels._fallback(kernel, None, f"codegen-{name}", f"no {what} driver for "
                                 f"`{fun.name()}` ({str(exc).strip().splitlines()[-1][:120]})",
                                 then)
    digest = hashlib.sha256(source.encode()).hexdigest()

    def load(so: Path):
        try:
            lib = ctypes.CDLL(str(so))
            size = getattr(lib, f"aeroflutter_{kind}_size")
        except (OSError, AttributeError):
            return None
        size.restype = _I
        return make(lib, so) if size() == fun.nnz_in(0) else None

    return kernels.compiled_library(name, digest, lambda: source, load, kernel, None, then)
