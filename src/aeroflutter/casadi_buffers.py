"""Calling CasADi functions with NumPy arrays through their zero-copy buffer interface.

A plain ``Function.__call__`` converts every argument to a ``DM`` and every result back
element by element, which costs more than evaluating a small function; ``Function.buffer``
evaluates straight from and into NumPy memory. Used on the hot paths (Newton steps, the
compiled fixed-point sweeps of model B), on the kernel path chosen by ``kernel``
(:mod:`aeroflutter.kernels`: compiled C, or CasADi's virtual machine).
"""
from __future__ import annotations

import ctypes
from concurrent.futures import ThreadPoolExecutor

import casadi as ca
import numpy as np

from .kernels import check_kernel, kernel_function, source_function
from .lanes import STREAM_BYTES, Unsupported, lanes_kernel


#: total size (inputs and outputs, in values) up to which a buffer is bound once
_BOUND_ONCE = 4096


class BufferedFunction:
    """A CasADi function evaluated through ``Function.buffer`` with NumPy arrays.

    Parameters
    ----------
    fun : ca.Function whose outputs are all dense (the buffer holds nonzeros only; a sparse
        output would come back scattered, so it is refused: wrap it in ``ca.densify``).
    kernel : "compiled", "vm" or "auto" (None: ``$AEROFLUTTER_KERNEL``, default auto): the
        path it runs on (:func:`aeroflutter.kernels.kernel_function`), chosen on the first
        call or the first access of :attr:`fun` (so a function never evaluated is never
        compiled); :attr:`source` is the function as built, :attr:`fun` the one evaluated.

    Calling it with one array-like per input (any shape with the input's number of
    elements, column-major for matrices, scalars allowed) returns a tuple of fresh NumPy
    arrays, each of the output's shape (n, m).
    """

    def __init__(self, fun: ca.Function, kernel=None):
        self.source = fun
        self.kernel = kernel
        self.in_sizes = [fun.size1_in(i) * fun.size2_in(i) for i in range(fun.n_in())]
        self.out_shapes = [(fun.size1_out(i), fun.size2_out(i)) for i in range(fun.n_out())]
        for i, (r, c) in enumerate(self.out_shapes):
            if fun.nnz_out(i) != r * c:
                raise ValueError(f"output {fun.name_out(i)!r} of {fun.name()!r} is sparse; "
                                 f"densify it to call it through a buffer")
        for i, k in enumerate(self.in_sizes):
            if fun.nnz_in(i) != k:
                raise ValueError(f"input {fun.name_in(i)!r} of {fun.name()!r} is sparse")
        self._out_sizes = [r * c for r, c in self.out_shapes]
        self._fun = None

    @property
    def fun(self) -> ca.Function:
        """The function evaluated: :attr:`source` on the kernel path (built on first use)."""
        if self._fun is None:
            fun = self._kernel()
            # a small function's buffer is bound once to arrays of its own: a call copies the
            # arguments in and the results out (small copies cost less than rebinding the
            # buffer); a large one (a map over many points) is bound to the caller's arrays
            # and fresh outputs at each call, never copied
            self.buf, self._eval = fun.buffer()
            self._set_arg, self._set_res = self.buf.set_arg, self.buf.set_res
            self._small = sum(self.in_sizes) + sum(self._out_sizes) <= _BOUND_ONCE
            if self._small:
                self._in = [np.zeros(k) for k in self.in_sizes]
                self._out = [np.zeros(k) for k in self._out_sizes]
                for i, a in enumerate(self._in):
                    self._set_arg(i, memoryview(a))
                for i, a in enumerate(self._out):
                    self._set_res(i, memoryview(a))
            self._fun = fun
        return self._fun

    def _kernel(self) -> ca.Function:
        """:attr:`source` on the kernel path (a subclass may have it from elsewhere)."""
        return kernel_function(self.source, self.kernel)

    def __call__(self, *args):
        if self._fun is None:
            self.fun
        if len(args) != len(self.in_sizes):
            raise ValueError(f"{self.source.name()} takes {len(self.in_sizes)} inputs, "
                             f"got {len(args)}")
        if not self._small:
            return self._call_bound(args)
        for i, (a, k, dest) in enumerate(zip(args, self.in_sizes, self._in)):
            arr = np.asarray(a, dtype=float)
            if arr.size != k:
                raise ValueError(f"input {self.source.name_in(i)!r} of {self.source.name()!r} "
                                 f"needs {k} values, got {arr.size}")
            dest[:] = arr if arr.ndim == 1 else arr.ravel(order="F")    # column-major
        self._eval()
        return tuple(o.copy().reshape(c, r).T if c > 1 else o.copy().reshape(r, 1)
                     for o, (r, c) in zip(self._out, self.out_shapes))

    def _call_bound(self, args):
        keep = []
        for i, (a, k) in enumerate(zip(args, self.in_sizes)):
            arr = np.asarray(a, dtype=float)
            if arr.ndim != 1:
                arr = arr.ravel(order="F")          # a copy unless already column-major
            elif not arr.flags.c_contiguous:
                arr = np.ascontiguousarray(arr)
            if arr.size != k:
                raise ValueError(f"input {self.source.name_in(i)!r} of {self.source.name()!r} "
                                 f"needs {k} values, got {arr.size}")
            keep.append(arr)
            self._set_arg(i, memoryview(arr))
        outs = [np.empty(k) for k in self._out_sizes]
        for i, o in enumerate(outs):
            self._set_res(i, memoryview(o))
        self._eval()
        return tuple(o.reshape(c, r).T if c > 1 else o.reshape(r, 1)
                     for o, (r, c) in zip(outs, self.out_shapes))


#: mapped sizes a :class:`BatchedFunction` keeps (its map and buffers) at once
_BATCH_SIZES_KEPT = 4
#: batches of fewer points go through CasADi's map even where a lanes kernel can be had: the
#: lanes library costs seconds to build once (1 s for model B's eq. (22) residual, 7 s for
#: its fast fixed-point step), repaid only by many points (measured per call, lanes against
#: map: 16 against 18 us at 8 points, 21 against 41 us at 64, 87 against 331 us at 1000 for
#: the residual; 26 against 34, 90 against 146 and 1160 against 1904 us for the fast step)
LANES_MIN_POINTS = 64


class BatchedFunction:
    """A one-point CasADi function evaluated at many points per call, into output arrays that
    are reused: its lanes kernel where it has one, else CasADi's ``map`` (see :attr:`route`).

    Parameters
    ----------
    fun : the one-point ca.Function (dense inputs and outputs), or its compiled kernel.
    kernel : its kernel path (:func:`aeroflutter.kernels.kernel_function`; compiled on the
        first call, once for every number of points).
    shared : indices of the inputs that are the same at every point (e.g. a parameter
        vector): given once with their one-point size (read in place by the lanes kernel;
        repeated into the map's input buffer when the value differs from the last call's;
        the caller builds no N-column copy).
    threads : 1 (default): the points are evaluated in this thread; k > 1: in k OS threads of
        chunks of points (lanes: k ctypes calls, which release the GIL; map: CasADi's
        ``map(..., "thread")``). Each point is independent: the same results bit for bit; the
        machine must have the cores free.

    The route of a batch of at least :data:`LANES_MIN_POINTS` points (:attr:`route`, decided
    on the first such call or the first access; smaller batches take the map): ``"lanes"``
    when the kernel is compiled and the function can be emitted by :mod:`aeroflutter.lanes`
    (an SX function of supported ops: W points per vector instruction, bit for bit the
    compiled kernel's results, so the route never shows in a result; the one-point kernel is
    compiled only for the map route); else
    ``"map"``, CasADi's map over the kernel (the ``vm`` path, MX functions, unsupported ops,
    a compiled kernel not built by :func:`~aeroflutter.kernels.kernel_function`:
    :attr:`route_reason` says which, and, after a one-line notice, a lanes library that
    ``kernel="auto"`` cannot build).

    ``batch(*inputs)`` takes each varying input as an array (size, N) (column j: point j;
    any array whose column-major layout is that, e.g. a matrix input flattened; read in
    place when it is Fortran-ordered, else copied into a buffer of the evaluator), each
    shared one with its one-point size, and returns one array per output of CasADi's map shape
    (rows, cols * N), the points side by side. **The arrays returned are the evaluator's own
    and are overwritten by its next call with the same N**: copy what you keep. Reusing them
    is the point: fresh output memory costs its first touch (page faults and zeroing), which
    at 10^4 points of model B's f + J (22 MB) was about a quarter of the whole call. The
    buffers of the last few N are kept (:data:`_BATCH_SIZES_KEPT`). As a
    :class:`BufferedFunction`, an evaluator is state (its buffers): one per thread.
    """

    def __init__(self, fun: ca.Function, kernel=None, *, shared=(), threads: int = 1):
        if isinstance(threads, bool) or int(threads) != threads or threads < 1:
            raise ValueError(f"`threads` must be an integer >= 1, got {threads!r}")
        shared = tuple(sorted({int(i) for i in shared}))
        if any(not 0 <= i < fun.n_in() for i in shared):
            raise ValueError(f"`shared` must index the {fun.n_in()} inputs of "
                             f"{fun.name()!r}, got {shared}")
        self.one = BufferedFunction(fun, kernel)      # checks dense inputs and outputs
        self.shared, self.threads = shared, int(threads)
        self._sizes: dict = {}
        self._lanes = self._route = self._pool = None
        self.route_reason = ""

    @property
    def route(self) -> str:
        """``"lanes"`` or ``"map"``: the route of a batch of at least
        :data:`LANES_MIN_POINTS` points (see the class docstring)."""
        if self._route is None:
            # the lanes library is built from the function's algorithm (the one a compiled
            # kernel given here was built from)
            if check_kernel(self.one.kernel) == "vm":
                self.route_reason = "the kernel path is CasADi's virtual machine"
            else:
                try:
                    self._lanes = lanes_kernel(source_function(self.one.source),
                                               self.one.kernel)
                except Unsupported as exc:
                    self.route_reason = str(exc)
                else:
                    if self._lanes is None:
                        self.route_reason = "the lanes library could not be built"
            self._route = "map" if self._lanes is None else "lanes"
        return self._route

    def _kept(self, n: int, make):
        """The buffers of ``n`` points (made by ``make(n)``), most recently used last."""
        got = self._sizes.pop(n, None)
        if got is None:
            got = make(n)
            while len(self._sizes) >= _BATCH_SIZES_KEPT:
                self._sizes.pop(next(iter(self._sizes)))
        self._sizes[n] = got
        return got

    def _mapped(self, n: int):
        fun = self.one.fun
        # the plain Map / ThreadMap node (the forms with non-repeated inputs wrap it in an
        # MX function that copies every output once more: 2.5x slower here), so a shared
        # input is repeated into the input buffer, only when its value changes
        m = fun.map(n, "serial") if self.threads == 1 else fun.map(n, "thread", self.threads)
        buf, ev = m.buffer()
        ins = [np.zeros(k * n) for k in self.one.in_sizes]
        outs = [np.zeros(r * c * n) for r, c in self.one.out_shapes]
        for i, a in enumerate(ins):
            buf.set_arg(i, memoryview(a))
        for i, a in enumerate(outs):
            buf.set_res(i, memoryview(a))
        return m, buf, ev, ins, self._views(outs, n), {}

    def _laned(self, n: int):
        """Buffers of n points for the lanes kernel and its calls: one per thread, each a
        chunk of whole blocks of points (the last takes the rest), with its ctypes arrays of
        addresses (the inputs' set at each call) and steps."""
        one, width = self.one, self._lanes.width
        ins = [None if i in self.shared else np.zeros(k * n)
               for i, k in enumerate(one.in_sizes)]
        outs = [np.zeros(r * c * n) for r, c in one.out_shapes]
        steps = [0 if d is None else k for d, k in zip(ins, one.in_sizes)]
        sizes = [r * c for r, c in one.out_shapes]
        k = min(self.threads, -(-n // width))
        per = -(-n // k // width) * width
        calls = []
        for lo in range(0, n, per):
            hi = min(lo + per, n)
            res = (ctypes.c_void_p * len(outs))(*(o.ctypes.data + 8 * lo * m
                                                  for o, m in zip(outs, sizes)))
            calls.append([hi - lo, (ctypes.c_void_p * len(ins))(),
                          (ctypes.c_longlong * len(steps))(*steps), res,
                          int(8 * (hi - lo) * sum(sizes) >= STREAM_BYTES), lo])
        return ins, outs, self._views(outs, n), steps, calls

    def _views(self, outs, n):
        return tuple(o.reshape(c * n, r).T for o, (r, c) in zip(outs, self.one.out_shapes))

    def __call__(self, *args):
        one = self.one
        if len(args) != len(one.in_sizes):
            raise ValueError(f"{one.source.name()} takes {len(one.in_sizes)} inputs, "
                             f"got {len(args)}")
        arrays = [np.asarray(a, dtype=float) for a in args]
        n = None
        for i, (a, k) in enumerate(zip(arrays, one.in_sizes)):
            if i in self.shared:
                if a.size != k:
                    raise ValueError(f"shared input {one.source.name_in(i)!r} of "
                                     f"{one.source.name()!r} needs {k} values, got {a.size}")
                continue
            if a.size % k or a.size == 0 or (n is not None and a.size != k * n):
                raise ValueError(f"input {one.source.name_in(i)!r} of {one.source.name()!r} "
                                 f"needs {k} values per point"
                                 + ("" if n is None else f" at {n} points") +
                                 f", got {a.size}")
            n = a.size // k
        if n is None:
            raise ValueError(f"{one.source.name()}: every input is shared; give at least one "
                             f"per point")
        if n >= LANES_MIN_POINTS and self.route == "lanes":
            return self._call_lanes(arrays, n)
        _m, buf, ev, ins, views, last = self._kept(n, self._mapped)
        keep = []
        for i, (a, dest, k) in enumerate(zip(arrays, ins, one.in_sizes)):
            if i in self.shared:
                a = a.reshape(-1, order="F")
                if i not in last or not np.array_equal(last[i], a):
                    np.copyto(dest.reshape(k, n, order="F"), a[:, None])
                    last[i] = a.copy()
                continue
            if a.flags.f_contiguous:
                # already column-major (point j's values contiguous): read in place
                flat = a.reshape(-1, order="F")
                keep.append(flat)
                buf.set_arg(i, memoryview(flat))
                continue
            np.copyto(dest.reshape(a.shape, order="F") if a.ndim > 1 else dest, a)
            buf.set_arg(i, memoryview(dest))
        ev()
        return views

    def _call_lanes(self, arrays, n: int):
        ins, _outs, views, steps, calls = self._kept(n, self._laned)
        flat = []                   # each input's values, point j's at j * step (kept alive)
        for a, dest in zip(arrays, ins):
            if dest is None:                            # shared: read in place, step 0
                a = a.reshape(-1, order="F")
                flat.append(a if a.flags.c_contiguous else np.ascontiguousarray(a))
            elif a.flags.f_contiguous:                  # column-major: read in place
                flat.append(a.reshape(-1, order="F"))
            else:
                np.copyto(dest.reshape(a.shape, order="F") if a.ndim > 1 else dest, a)
                flat.append(dest)
        addresses = [a.ctypes.data for a in flat]
        for c in calls:
            arg, lo = c[1], c[5]
            for i, (address, step) in enumerate(zip(addresses, steps)):
                arg[i] = address + 8 * lo * step
        run = self._lanes.run
        if len(calls) == 1:
            run(*calls[0][:5])
        else:
            if self._pool is None:
                self._pool = ThreadPoolExecutor(self.threads - 1,
                                                thread_name_prefix="aeroflutter-lanes")
            done = [self._pool.submit(run, *c[:5]) for c in calls[1:]]
            run(*calls[0][:5])
            for d in done:
                d.result()
        return views
