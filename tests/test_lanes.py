"""The lanes kernel (aeroflutter.lanes) behind BatchedFunction: bit for bit the scalar compiled
kernel's CasADi map, on model B's simplified f + J, model A's state matrices and a synthetic
function of every op emitted, at block-boundary sizes, with shared and per-point inputs and
special values; the routes it does not take; its build through the kernel cache.

Tolerance: none, bits compared (``view(int64)``: signed zeros and NaN payloads included).
Each lane performs the scalar kernel's operations in its order with the same libm and
``-ffp-contract=off`` (module docstring of aeroflutter.lanes), so any difference (a lost
rounding, an FMA, a comparison that gives -1, a -0 constant read as +0, a wrong lane or
point offset) is a failure.
"""
from __future__ import annotations

import subprocess
import sys
import textwrap

import casadi as ca
import numpy as np
import pytest

from aeroflutter import casadi_buffers, kernels, lanes
from aeroflutter.casadi_buffers import BatchedFunction
from conftest import needs_cc

pytestmark = needs_cc
SIZES = (1, lanes.W - 1, lanes.W, lanes.W + 1, 1003)


@pytest.fixture(autouse=True)
def every_batch_on_the_lanes_route(monkeypatch):
    """The lanes kernel at every size here (small batches take the map by default)."""
    monkeypatch.setattr(casadi_buffers, "LANES_MIN_POINTS", 1)


def _bits(a):
    return np.ascontiguousarray(a, dtype=float).view(np.int64)


def _map_reference(fun, args, shared, n):
    """The scalar compiled kernel's CasADi map at n points (shared inputs repeated)."""
    m = kernels.kernel_function(fun, "compiled").map(n, "serial")
    ins = [np.repeat(np.reshape(a, (-1, 1)), n, axis=1) if i in shared else a
           for i, a in enumerate(args)]
    return [np.asarray(o) for o in m.call([ca.DM(np.reshape(a, (a.shape[0], -1), order="F"))
                                           if a.ndim > 1 else ca.DM(a) for a in ins])]


def _check(fun, make_args, shared=(), sizes=SIZES, threads=1):
    b = BatchedFunction(fun, "compiled", shared=shared, threads=threads)
    assert b.route == "lanes", b.route_reason
    for n in sizes:
        args = make_args(n)
        got = [o.copy() for o in b(*args)]
        ref = _map_reference(fun, args, shared, n)
        for g, r in zip(got, ref):
            assert g.shape == r.shape
            assert np.array_equal(_bits(g), _bits(r)), (n, np.flatnonzero(_bits(g) != _bits(r)))
    return b


# -- model B: the simplified system's f and dense J ---------------------------------------------
@pytest.fixture(scope="module")
def lb16_fj():
    from aeroflutter import LB16
    from aeroflutter.models.lb16.branch import LB16Hopf
    model = LB16.from_spec(10, 0.3, 0.6, 20, kernel="compiled")
    x, p = ca.SX.sym("x", 16), ca.SX.sym("p", 29)
    out = model._rhs_simplified(x=x, p=p, o=model.o, s=ca.DM([1, 1, 0, 0]))
    fun = ca.Function("test_lanes_lb16s_fJ", [x, p], [out["f"], ca.densify(out["jac_f_x"])])
    setup = LB16Hopf(model, "simplified")
    return fun, setup.p(setup.merged(mu=20.0))


def _lb16_states(n, seed=0):
    rng = np.random.default_rng(seed)
    X = 0.05 * rng.standard_normal((16, n))
    X[[9, 11]] = np.abs(X[[9, 11]])
    return X


def test_model_b_f_and_J_per_point_and_shared_p(lb16_fj):
    fun, p = lb16_fj
    rng = np.random.default_rng(1)
    # per-point p: the bench row's layout (each point its own copy, slightly moved)
    _check(fun, lambda n: (_lb16_states(n), p[:, None] * (1 + 1e-3 * rng.standard_normal(
        (29, n)))))
    _check(fun, lambda n: (np.asfortranarray(_lb16_states(n)), p), shared=(1,))


def test_threads_give_the_same_bits(lb16_fj):
    fun, p = lb16_fj
    one = BatchedFunction(fun, "compiled", shared=[1])
    two = BatchedFunction(fun, "compiled", shared=[1], threads=2)
    for n in (1, lanes.W + 1, 1003, 4000):
        X = _lb16_states(n, n)
        a, b = [o.copy() for o in one(X, p)], [o.copy() for o in two(X, p)]
        assert two.route == "lanes"
        for u, v in zip(a, b):
            assert np.array_equal(_bits(u), _bits(v))


# -- model A: the state matrices ----------------------------------------------------------------
def test_model_a_state_matrices():
    from aeroflutter import ThreeDof, ThreeDofParameters
    m = ThreeDof(ThreeDofParameters.preset("seed-cg-forward"), lock=("beta",),
                 kernel="compiled")
    speeds = np.array([0.0, 12.5, 77.0, 150.0, -3.0])
    batch = m.state_matrices(speeds)
    assert m._state_matrix_batch.route == "lanes", m._state_matrix_batch.route_reason
    fun = m._state_matrix_batch.one.source
    ref = _map_reference(fun, [speeds[None, :], m._p, m._o], (1, 2), len(speeds))[0]
    n2 = batch.shape[1]
    assert np.array_equal(_bits(batch), _bits(ref.reshape(n2, len(speeds), n2)
                                              .transpose(1, 0, 2)))
    _check(fun, lambda n: (np.linspace(-5.0, 200.0, n)[None, :], m._p, m._o), shared=(1, 2))


# -- every op emitted ---------------------------------------------------------------------------
SPECIAL = np.array([0.0, -0.0, 1.0, -1.0, 0.5, -2.5, 3.0, 1e-310, -1e300, np.inf, -np.inf,
                    np.nan])


def _every_op():
    x, y, p = ca.SX.sym("x"), ca.SX.sym("y"), ca.SX.sym("p", 2)
    xy = x * y
    e = [x + y, x - y, x * y, x / y, -x, 2 * x, 1 / x, x ** 2, ca.sqrt(x), ca.sin(x),
         ca.cos(x), ca.tan(x), ca.asin(x), ca.acos(x), ca.atan(x), ca.sinh(x), ca.cosh(x),
         ca.tanh(x), ca.asinh(x), ca.acosh(x), ca.atanh(x), ca.exp(x), ca.log(x),
         ca.log1p(x), ca.expm1(x), ca.erf(x), ca.floor(x), ca.ceil(x), ca.fabs(x),
         ca.sign(x), ca.atan2(x, y), x ** y, ca.constpow(x, 3.5), ca.fmod(x, y),
         ca.copysign(x, y), ca.hypot(x, y), ca.fmin(x, y), ca.fmax(x, y), x < y, x <= y,
         x == y, x != y, ca.logic_not(x), ca.logic_and(x, y), ca.logic_or(x, y),
         ca.if_else(x < y, x * p[0], y - p[1]), ca.if_else(x, y, 0),
         # constants with their exact bits (-0 included) and sin/cos pairs of one value
         x * 0.1 - 1e-300, ca.copysign(x, -0.0), ca.fmin(x, -0.0),
         ca.sin(xy) * ca.cos(xy) + ca.sin(p[0]), ca.cos(p[0]) + ca.sin(xy)]
    fun = ca.Function("test_lanes_every_op", [ca.vertcat(x, y), p], [ca.vertcat(*e)])
    ops = {fun.instruction_id(k) for k in range(fun.n_instructions())}
    return fun, ops


def test_the_synthetic_function_uses_every_op_emitted():
    fun, ops = _every_op()
    emitted = set(lanes.OPS) | {ca.OP_INPUT, ca.OP_OUTPUT, ca.OP_CONST}
    assert ops == emitted, {n for n in dir(ca) if n.startswith("OP_")
                            and getattr(ca, n) in ops ^ emitted}


def _special_pairs(n, seed=0):
    """n (x, y) pairs: every pair of SPECIAL first, then random values of both signs."""
    sx, sy = np.meshgrid(SPECIAL, SPECIAL)
    rng = np.random.default_rng(seed)
    rand = rng.standard_normal((2, max(n, 0))) * 10.0 ** rng.integers(-3, 3, (2, max(n, 0)))
    return np.vstack([np.concatenate([sx.ravel(), rand[0]]),
                      np.concatenate([sy.ravel(), rand[1]])])[:, :n]


def test_every_op_bit_for_bit_with_special_values():
    fun, _ops = _every_op()
    p = np.array([0.75, -2.0])
    _check(fun, lambda n: (_special_pairs(n), p), shared=(1,),
           sizes=SIZES + (len(SPECIAL) ** 2,))
    _check(fun, lambda n: (_special_pairs(n, 1), np.vstack([np.full(n, -0.0),
                                                              np.linspace(-3, 3, n)])))


def test_every_isa_clone_gives_the_same_bits(monkeypatch):
    """The clones a CPU without AVX-512 (avx2) or without AVX2 (baseline) would run, built
    here on their own (this CPU runs each of them)."""
    fun, _ops = _every_op()
    p = np.array([0.75, -2.0])
    X = _special_pairs(300, 2)
    ref = [o.copy() for o in BatchedFunction(fun, "compiled", shared=[1])(X, p)]
    for targets in (("avx2", "default"), ()):
        monkeypatch.setattr(lanes, "TARGETS", targets)
        b = BatchedFunction(fun, "compiled", shared=[1])
        got = b(X, p)
        assert b.route == "lanes"
        for g, r in zip(got, ref):
            assert np.array_equal(_bits(g), _bits(r))


def test_a_compiled_kernel_given_takes_the_lanes_route_of_its_source(kernel_cache):
    """Callers that hold the compiled kernel (model B's eq. (22) scan) get its source's lanes
    kernel; an external loaded otherwise has no algorithm at hand and keeps the map."""
    fun, _ops = _every_op()
    X, p = _special_pairs(50), np.array([0.75, -2.0])
    ext = kernels.kernel_function(fun, "compiled")
    assert kernels.is_compiled(ext) and kernels.source_function(ext) is fun
    b = BatchedFunction(ext, "compiled", shared=[1])
    got = [o.copy() for o in b(X, p)]
    assert b.route == "lanes"
    (so,) = kernel_cache.glob(f"{fun.name()}-*.so")      # the scalar kernel's library
    other = BatchedFunction(ca.external(fun.name(), str(so)), "compiled", shared=[1])
    out = other(X, p)
    assert other.route == "map" and "External" in other.route_reason
    for g, o, r in zip(got, out, _map_reference(fun, [X, p], (1,), 50)):
        assert np.array_equal(_bits(g), _bits(r)) and np.array_equal(_bits(o), _bits(r))


# -- the routes not taken -----------------------------------------------------------------------
def test_unsupported_functions_keep_the_map_with_the_same_results():
    x, p = ca.SX.sym("x", 2), ca.SX.sym("p")
    f = ca.Function("test_lanes_remainder", [x, p], [ca.vertcat(ca.remainder(x[0], p), x[1])])
    mx = ca.MX.sym("x", 2)
    g = ca.Function("test_lanes_mx", [mx, ca.MX.sym("p")], [ca.sin(mx)])
    X = np.vstack([np.linspace(-2, 2, 11), np.linspace(0, 1, 11)])
    for fun, why in ((f, "OP_REMAINDER"), (g, "MXFunction")):
        b = BatchedFunction(fun, "compiled", shared=[1])
        out = b(X, 0.5)[0]
        assert b.route == "map" and why in b.route_reason
        ref = _map_reference(fun, [X, np.array([0.5])], (1,), 11)[0]
        assert np.array_equal(_bits(out), _bits(ref))
    big = ca.SX.sym("x", 300)
    huge = ca.Function("test_lanes_huge", [big, p], [ca.densify(ca.jacobian(ca.sin(big) * p,
                                                                              big))])
    b = BatchedFunction(huge, "compiled", shared=[1])
    assert b.route == "map" and "MiB of stack" in b.route_reason
    vm = BatchedFunction(_every_op()[0], "vm", shared=[1])
    vm(_special_pairs(5), [0.0, 1.0])
    assert vm.route == "map" and "virtual machine" in vm.route_reason


def test_build_failure_auto_notice_and_map_compiled_error(kernel_cache, monkeypatch, capsys):
    fun, _ops = _every_op()
    X, p = _special_pairs(20), np.array([0.75, -2.0])
    kernels.kernel_function(fun, "compiled")          # the scalar kernel builds as usual
    capsys.readouterr()
    monkeypatch.setattr(lanes, "CFLAGS", lanes.CFLAGS + ("-fno-such-flag",))
    b = BatchedFunction(fun, "auto", shared=[1])
    out = [o.copy() for o in b(X, p)]
    assert b.route == "map" and "could not be built" in b.route_reason
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err      # the "compiling" notice went with the scalar kernel's
    assert err[0].startswith("aeroflutter: compiling `test_lanes_every_op_lanes` failed (cc")
    assert err[0].endswith("CasADi's map evaluates it point by point")
    for g, r in zip(out, _map_reference(fun, [X, p], (1,), 20)):
        assert np.array_equal(_bits(g), _bits(r))
    with pytest.raises(kernels.KernelError, match="compiling `test_lanes_every_op_lanes` "
                                                  "failed"):
        BatchedFunction(fun, "compiled", shared=[1])(X, p)


def test_small_batches_take_the_map_and_build_no_lanes_library(kernel_cache, monkeypatch):
    monkeypatch.setattr(casadi_buffers, "LANES_MIN_POINTS", 64)
    fun, _ops = _every_op()
    p = np.array([0.75, -2.0])
    b = BatchedFunction(fun, "compiled", shared=[1])
    small = [o.copy() for o in b(_special_pairs(63), p)]
    assert not list(kernel_cache.glob("*_lanes-*.so"))
    big = [o.copy() for o in b(_special_pairs(64), p)]
    assert b.route == "lanes" and len(list(kernel_cache.glob("*_lanes-*.so"))) == 1
    for got, n in ((small, 63), (big, 64)):
        for g, r in zip(got, _map_reference(fun, [_special_pairs(n), p], (1,), n)):
            assert np.array_equal(_bits(g), _bits(r))


def test_a_second_process_reuses_the_cache_entry(kernel_cache, tmp_path):
    code = textwrap.dedent("""
        import numpy as np, casadi as ca
        from aeroflutter.casadi_buffers import BatchedFunction
        x, p = ca.SX.sym("x", 2), ca.SX.sym("p")
        f = ca.Function("test_lanes_reuse", [x, p], [ca.sin(x) * p, ca.sqrt(x[0]) + x[1]])
        b = BatchedFunction(f, "compiled", shared=[1])
        out = b(np.arange(200.0).reshape(2, 100), 0.5)
        print(b.route, float(out[0].sum() + out[1].sum()).hex())
    """)
    env = {"AEROFLUTTER_CACHE": str(kernel_cache), "PATH": "/usr/bin:/bin"}
    runs = [subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                           env=env, cwd=tmp_path, timeout=300) for _ in range(2)]
    assert all(r.returncode == 0 for r in runs), runs[0].stderr + runs[1].stderr
    assert runs[0].stdout == runs[1].stdout and runs[0].stdout.startswith("lanes ")
    assert "compiling" in runs[0].stderr and runs[1].stderr == ""
    assert len(list(kernel_cache.glob("test_lanes_reuse_lanes-*.so"))) == 1
