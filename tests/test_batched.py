"""BatchedFunction (aeroflutter.casadi_buffers): a one-point function at many points per
call equals the point-by-point evaluation, on both kernel paths, serial and threaded, with
shared inputs, any input layout, and output buffers that are reused (and say so).

Tolerance: none. The map evaluates the same kernel at each point, in the same order of
operations, so every value is expected bit for bit (compiled with -ffp-contract=off: see
tests/test_kernels.py); a wrong point offset or a stale shared value would be O(1) off.
"""
from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from aeroflutter import kernels
from aeroflutter.casadi_buffers import BatchedFunction, BufferedFunction
from conftest import needs_cc


def _fJ():
    x, p = ca.SX.sym("x", 3), ca.SX.sym("p", 2)
    f = ca.vertcat(ca.sin(x[0]) * p[0] + x[1] ** 2, ca.exp(-x[2]) * p[1], x[0] * x[1] * x[2])
    return ca.Function("batch_fJ", [x, p], [f, ca.densify(ca.jacobian(f, x))], ["x", "p"],
                       ["f", "J"])


def _pointwise(fun, X, P):
    one = BufferedFunction(fun, "vm")
    outs = [one(X[:, j], P[:, j] if P.ndim > 1 else P) for j in range(X.shape[1])]
    return np.hstack([o[0] for o in outs]), np.hstack([o[1] for o in outs])


@pytest.mark.parametrize("kernel", ["vm", pytest.param("compiled", marks=needs_cc)])
@pytest.mark.parametrize("threads", [1, 2])
def test_batched_equals_pointwise(kernel, threads):
    rng = np.random.default_rng(3)
    fun = _fJ()
    b = BatchedFunction(fun, kernel, threads=threads)
    for n in (1, 7, 300):
        X, P = rng.standard_normal((3, n)), rng.standard_normal((2, n))
        F, J = b(X, P)
        F0, J0 = _pointwise(fun, X, P)
        assert F.shape == (3, n) and J.shape == (3, 3 * n)
        np.testing.assert_array_equal(F, F0)
        np.testing.assert_array_equal(J, J0)
        # the same values from a Fortran-ordered input (read in place)
        F1, J1 = (a.copy() for a in b(np.asfortranarray(X), np.asfortranarray(P)))
        np.testing.assert_array_equal(F1, F0)
        np.testing.assert_array_equal(J1, J0)
    if kernel == "compiled":
        assert kernels.is_compiled(b.one.fun)


def test_shared_input_is_repeated_and_refreshed_when_it_changes():
    rng = np.random.default_rng(4)
    fun = _fJ()
    b = BatchedFunction(fun, "vm", shared=[1])
    X = rng.standard_normal((3, 50))
    for p in (np.array([0.5, -2.0]), np.array([0.5, -2.0]), np.array([3.0, 1.0])):
        F, J = b(X, p)
        F0, J0 = _pointwise(fun, X, p)
        np.testing.assert_array_equal(F, F0)
        np.testing.assert_array_equal(J, J0)


def test_outputs_are_reused_buffers_of_each_size():
    rng = np.random.default_rng(5)
    b = BatchedFunction(_fJ(), "vm")
    X, P = rng.standard_normal((3, 20)), rng.standard_normal((2, 20))
    F, _J = b(X, P)
    first = F.copy()
    F2, _J2 = b(2 * X, P)
    assert np.shares_memory(F, F2)                 # overwritten by the next call ...
    assert not np.array_equal(F, first)
    F3, _J3 = b(X[:, :10], P[:, :10])              # ... of the same size only
    assert not np.shares_memory(F3, F2)


def test_bad_inputs_are_value_errors_naming_them():
    b = BatchedFunction(_fJ(), "vm", shared=[1])
    with pytest.raises(ValueError, match="`threads`"):
        BatchedFunction(_fJ(), "vm", threads=0)
    with pytest.raises(ValueError, match="`shared`"):
        BatchedFunction(_fJ(), "vm", shared=[2])
    with pytest.raises(ValueError, match="'p'.*needs 2 values"):
        b(np.zeros((3, 4)), np.zeros(3))
    with pytest.raises(ValueError, match="'x'.*3 values per point"):
        b(np.zeros(10), np.zeros(2))
    with pytest.raises(ValueError, match="takes 2 inputs"):
        b(np.zeros((3, 4)))
