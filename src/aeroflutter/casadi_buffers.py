"""Calling CasADi functions with NumPy arrays through their zero-copy buffer interface.

A plain ``Function.__call__`` converts every argument to a ``DM`` and every result back
element by element, which costs more than evaluating a small function; ``Function.buffer``
evaluates straight from and into NumPy memory. Used on the hot paths (Newton steps, the
compiled fixed-point sweeps of model B), on the kernel path chosen by ``kernel``
(:mod:`aeroflutter.kernels`: compiled C, or CasADi's virtual machine).
"""
from __future__ import annotations

import casadi as ca
import numpy as np

from .kernels import kernel_function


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
