"""The compiled Newton driver (aeroflutter.newton_driver): its LU against LAPACK, the whole
Newton loop against the Python one of ``location._newton``, its statuses, its fallback.

The compiled path needs a C compiler: under CI (``.ci/run`` installs gcc) its absence fails
these tests instead of skipping them.

Tolerances. The driver evaluates the same compiled residual and Jacobian as the Python loop;
what differs is the rounding of the LU (unblocked, in C, against LAPACK's dgetrf, blocked and
reordered) and of the residual norms (a sequential sum against BLAS's ddot). Each Newton step
therefore differs by about cond(J) eps |step|, and Newton's map has a zero derivative at the
root (quadratic convergence), so a difference in one iterate is contracted by the next step,
not amplified: the located points differ by a few ulps of |y| plus cond(J) eps times the last
step. Model B's augmented Jacobian has cond(J) about 3.5e8 and its last step is below 1e-7, so
that term is below 1e-14 (measured: mu and omega equal to 1.6e-16 to 3.5e-16 relative, x to
9e-16, on both systems), far below the 1e-12 relative (absolute below 1) asserted. A wrong
driver (another stopping test, a lost pivot, a step not taken) would differ by the size of a
Newton step, 1e-8 or more. The residual histories are compared the same way: each entry is a
norm of a residual of size |J| |error|, and the iterates agree to rounding.
"""
from __future__ import annotations

import os

import casadi as ca
import numpy as np
import pytest

from aeroflutter import kernels, newton_driver
from aeroflutter.solvers.bifurcation import HopfProblem, locate_hopf
from aeroflutter.solvers.bifurcation._linalg import EPS, _RCOND_MIN, _lu_solve
from conftest import needs_cc, refusing_compiler

REL = 1e-12


def _close(a, b, rel=REL):
    """Equal to ``rel`` relative (absolute below 1); non-finite entries equal."""
    a, b = np.asarray(a, dtype=complex), np.asarray(b, dtype=complex)
    assert a.shape == b.shape
    fin = np.isfinite(b)
    assert np.array_equal(a[~fin], b[~fin]), (a, b)
    assert np.all(np.abs(a[fin] - b[fin]) <= rel * np.maximum(np.abs(b[fin]), 1.0)), (a, b)


# -- problems ---------------------------------------------------------------------------------
def brusselator(kernel="compiled"):
    """x' = a - (b + 1) x + x^2 y, y' = b x - x^2 y; Hopf at b = 1 + a^2, omega = a."""
    x = ca.SX.sym("x", 2)
    a, b = ca.SX.sym("a"), ca.SX.sym("b")
    F = ca.vertcat(a - (b + 1) * x[0] + x[0] ** 2 * x[1], b * x[0] - x[0] ** 2 * x[1])
    return HopfProblem(x, [a, b], F, name="cn_bruss", kernel=kernel)


def planar(kernel="compiled"):
    """The planar normal form (tests/test_hopf_core.py); its cubic coefficient ``a`` does not
    move the eigenvalues, so the augmented Jacobian in ``a`` is singular."""
    x = ca.SX.sym("x", 2)
    syms = [ca.SX.sym(n) for n in ("mu", "w", "a", "b")]
    mu, w, a, b = syms
    r2 = x[0] ** 2 + x[1] ** 2
    F = ca.vertcat(mu * x[0] - w * x[1] + r2 * (a * x[0] - b * x[1]),
                   w * x[0] + mu * x[1] + r2 * (b * x[0] + a * x[1]))
    return HopfProblem(x, syms, F, name="cn_planar", kernel=kernel)


def embedded_mass(kernel="compiled"):
    """3 states with a mass matrix (the generalized problem A v = lambda M v)."""
    x = ca.SX.sym("x", 3)
    syms = [ca.SX.sym(n) for n in ("mu", "w", "a", "k", "c")]
    mu, w, a, k, c = syms
    z = x - ca.vertcat(1.0 + mu, -2.0 + mu ** 2, 0.5)
    r2 = z[0] ** 2 + z[1] ** 2
    g = ca.vertcat(mu * z[0] - w * z[1] + a * z[0] * r2 + z[0] * z[2],
                   w * z[0] + mu * z[1] + a * z[1] * r2 + z[1] * z[2], -c * z[2] + k * r2)
    M = ca.DM([[2.0, 0.3, 0.0], [0.1, 1.0, 0.2], [0.0, 0.4, 1.5]])
    return HopfProblem(x, syms, ca.mtimes(M, g), B=M, G=g, name="cn_mass", kernel=kernel)


def walls(kernel="compiled"):
    """The planar form in z = exp(x0) - 1 (Hopf at mu = 0, x = 0) with a wall: the residual is
    NaN where x0 < ``wall``. Newton from x0 = -10 takes a step of about e^10 (overflow, then
    halvings down to a finite but huge residual: divergence); from below the wall the
    initial residual is NaN; from x0 = wall every step (the iterate moves to lower x0) and
    every halving of it lands behind the wall."""
    x = ca.SX.sym("x", 2)
    mu, w, wall = ca.SX.sym("mu"), ca.SX.sym("w"), ca.SX.sym("wall")
    z = ca.exp(x[0]) - 1
    r2 = z ** 2 + x[1] ** 2
    F = ca.vertcat(mu * z - w * x[1] - z * r2 + ca.if_else(x[0] < wall, np.nan, 0),
                   w * z + mu * x[1] - x[1] * r2)
    return HopfProblem(x, [mu, w, wall], F, name="cn_walls", kernel=kernel)


V_PLANAR = np.array([1.0, -1.0j]) / np.sqrt(2.0)


def _both(problem, monkeypatch, *args, **kw):
    """locate_hopf through the compiled driver and through the Python loop (the same
    compiled kernel: only the loop differs)."""
    free = args[2]
    key = ((problem.index(free),), "newton")
    driver = problem._aug_newton(key[0])
    assert isinstance(driver, newton_driver.NewtonDriver)
    got = locate_hopf(problem, *args, **kw)
    with monkeypatch.context() as m:
        m.setitem(problem._aug_cache, key, None)        # the Python loop
        ref = locate_hopf(problem, *args, **kw)
    assert problem._aug_newton(key[0]) is driver
    return got, ref


def _same(got, ref, free):
    assert got.status == ref.status, (got.message, ref.message)
    assert got.iterations == ref.iterations
    assert len(got.residual_history) == len(ref.residual_history)
    _close(got.residual_history, ref.residual_history)
    if got.status == "converged":
        _close(got[free], ref[free])
        _close(got.omega, ref.omega)
        _close(got.x, ref.x)
        _close(got.eigenvector, ref.eigenvector)
        # "converged in N iterations" (the residual after it is at rounding level)
        assert got.message.split(",")[0] == ref.message.split(",")[0]
    else:
        assert got.message == ref.message


# -- the LU -----------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def driver():
    pr = brusselator()
    return pr._aug_newton((pr.index("b"),))


@needs_cc
@pytest.mark.parametrize("n", [1, 7, 50])
def test_lu_against_numpy_on_random_matrices(driver, n):
    rng = np.random.default_rng(n)
    for _ in range(10):
        A, b = rng.standard_normal((n, n)), rng.standard_normal(n)
        x, ratio = driver.lu_solve(A, b, _RCOND_MIN)
        ref = np.linalg.solve(A, b)
        # both backward stable: forward error <= (small multiple of n) cond(A) eps
        bound = 10 * n * np.linalg.cond(A) * EPS
        assert np.linalg.norm(x - ref) <= bound * np.linalg.norm(ref)
        assert np.linalg.norm(A @ x - b) <= 10 * n * EPS * np.linalg.norm(A, 2) \
            * np.linalg.norm(x)
        _ref_x, ref_ratio = _lu_solve(A, b)
        assert ratio == pytest.approx(ref_ratio, rel=1e-10)


@needs_cc
def test_lu_pivots_and_ill_conditioned_matrices(driver):
    # a zero on the diagonal: needs the row exchange
    x, _r = driver.lu_solve([[0.0, 1.0], [1.0, 0.0]], [2.0, 3.0], _RCOND_MIN)
    assert np.array_equal(x, [3.0, 2.0])
    rng = np.random.default_rng(1)
    n = 30
    U, _ = np.linalg.qr(rng.standard_normal((n, n)))
    V, _ = np.linalg.qr(rng.standard_normal((n, n)))
    for decades in (6, 10, 13):
        A = U @ np.diag(np.logspace(0, -decades, n)) @ V.T
        b = rng.standard_normal(n)
        x, ratio = driver.lu_solve(A, b, _RCOND_MIN)
        ref = np.linalg.solve(A, b)
        cond = np.linalg.cond(A)
        assert x is not None and ratio > _RCOND_MIN
        assert np.linalg.norm(x - ref) <= 10 * n * cond * EPS * np.linalg.norm(ref)
        assert np.linalg.norm(A @ x - b) <= 10 * n * EPS * np.linalg.norm(A, 2) \
            * np.linalg.norm(x)


@needs_cc
def test_lu_singular_matrices_give_the_exit_code_not_nan(driver):
    rng = np.random.default_rng(2)
    B = rng.standard_normal((50, 49))
    cases = {
        "exact zero pivot": np.array([[1.0, 2.0], [2.0, 4.0]]),
        "zero column": np.column_stack([rng.standard_normal((4, 2)), np.zeros(4),
                                        rng.standard_normal(4)]),
        "zero matrix": np.zeros((3, 3)),
        "rank 49 of 50": B @ rng.standard_normal((49, 50)),
        "NaN entry": np.where(np.eye(5) > 0, np.nan, 1.0),
    }
    for label, A in cases.items():
        b = np.ones(A.shape[0])
        x, ratio = driver.lu_solve(A, b, _RCOND_MIN)
        ref, ref_ratio = _lu_solve(A, b)
        assert x is None and ref is None, label
        assert not (ratio > _RCOND_MIN), label
        if label != "NaN entry":
            assert ratio <= 1e-14 and np.isfinite(ratio), label


# -- the whole loop against the Python one ----------------------------------------------------
@needs_cc
@pytest.mark.parametrize("a", [0.7, 1.3, 2.0])
def test_driver_equals_python_newton_on_the_brusselator(a, monkeypatch):
    pr = brusselator()
    b = 1 + a * a + 0.4
    got, ref = _both(pr, monkeypatch, [a, b / a], {"a": a, "b": b}, "b")
    _same(got, ref, "b")
    assert got.converged and got.iterations >= 3
    assert got["b"] == pytest.approx(1 + a * a, rel=1e-12)
    assert got.omega == pytest.approx(a, rel=1e-12)


@needs_cc
def test_driver_equals_python_newton_with_a_mass_matrix(monkeypatch):
    pr = embedded_mass()
    vals = {"mu": 0.3, "w": 1.7, "a": -0.6, "k": 0.5, "c": 2.0}
    got, ref = _both(pr, monkeypatch, [1.3, -1.9, 0.5], vals, "mu", omega0=1.7)
    _same(got, ref, "mu")
    assert got.converged and abs(got["mu"]) < 1e-12


@needs_cc
@pytest.mark.filterwarnings("ignore:overflow encountered:RuntimeWarning")   # the diverging norm
def test_statuses_reproduce_the_python_loop(monkeypatch):
    start = dict(omega0=1.0, v0=V_PLANAR, eigenvalues=False, rates=False)
    wl = walls()
    cases = [
        (wl, [-10.0, 0.0], {"mu": 0.2, "w": 1.0, "wall": -1e3}, "mu", {}, "Newton diverged"),
        (wl, [-10.0, 0.0], {"mu": 0.2, "w": 1.0, "wall": 0.0}, "mu", {},
         "non-finite residual at the initial guess"),
        (wl, [0.3, 0.1], {"mu": 0.2, "w": 1.0, "wall": 0.3}, "mu", {},
         "non-finite residual along the Newton step at iteration 0"),
        (wl, [0.1, 0.0], {"mu": 0.2, "w": 1.0, "wall": -1e3}, "mu", {"max_iter": 2},
         "no convergence in 2 iterations"),
        (wl, [0.1, 0.0], {"mu": 0.2, "w": 1.0, "wall": -1e3}, "mu", {}, "converged in 4"),
        (planar(), [0.0, 0.0], {"mu": 0.1, "w": 1.7, "a": -0.6, "b": 0.4}, "a", {},
         "augmented Jacobian singular at iteration 0"),
        # at the Hopf point already (omega0 = w, v0 its eigenvector): converged at
        # iteration 0, then the singularity test of the Jacobian at the solution
        (planar(), [0.0, 0.0], {"mu": 0.0, "w": 1.7, "a": -0.6, "b": 0.4}, "a",
         {"omega0": 1.7}, "not isolated in `a`"),
    ]
    statuses = set()
    for pr, x0, vals, free, kw, text in cases:
        got, ref = _both(pr, monkeypatch, x0, vals, free, **{**start, **kw})
        _same(got, ref, free)
        assert text in got.message, got.message
        statuses.add(got.status)
    assert statuses == {"converged", "not-converged", "singular"}


@needs_cc
@pytest.mark.parametrize("a", [0.7, 1.3, 2.0])
def test_stagnation_at_the_round_off_floor(a, monkeypatch):
    """tol below the round-off floor: both loops stop by the stagnation test (a step below
    4 eps (1 + |y|) with |r| > tol). That test fires at rounding level, where the two loops'
    roundings differ, so the iteration count may differ by one and the residual in the
    message is round-off; the point is the same to 1e-12."""
    pr = brusselator()
    b = 1 + a * a + 0.4
    got, ref = _both(pr, monkeypatch, [a, b / a], {"a": a, "b": b}, "b", tol=1e-300,
                     eigenvalues=False, rates=False)
    for hp in (got, ref):
        assert hp.status == "not-converged" and "Newton stagnated at residual" in hp.message
        assert hp.residual < 1e-14
    assert abs(got.iterations - ref.iterations) <= 1
    _close(got["b"], ref["b"])
    _close(got.omega, ref.omega)
    _close(got.x, ref.x)


# -- model B --------------------------------------------------------------------------------
@needs_cc
@pytest.mark.parametrize("system", ["simplified", "full"])
def test_driver_equals_python_newton_on_model_b(system, monkeypatch):
    from aeroflutter import LB16
    from aeroflutter.models.lb16.branch import LB16Hopf
    from aeroflutter.models.lb16.hopf import find_hopf_points

    model = LB16.from_spec(10, 0.3, 0.6, 20, kernel="compiled")
    fl = find_hopf_points(model, system, (1.0, 5000.0), lyapunov=False, fast=True).flutter
    assert fl.kind == "hopf" and fl.point.converged
    setup = LB16Hopf(model, system)
    problem = setup.problem(fl.switches)
    for end in fl.mu_bracket:              # Newton from each end of the detector's bracket
        vals = setup.merged(mu=end)
        bp = setup.fixed_point(vals)
        got, ref = _both(problem, monkeypatch, bp.x, vals, "mu", omega0=fl.omega,
                         eigenvalues=False, rates=False)
        _same(got, ref, "mu")
        assert got.converged and got.iterations >= 2
        _close(got["mu"], fl.point["mu"], 1e-10)
    # the default (eigenvalues and crossing rates) from the compiled loop: the same point
    full = locate_hopf(problem, bp.x, vals, "mu", omega0=fl.omega)
    assert full.converged and full.eigenvalues is not None and full.crossing_rate is not None
    _close(full["mu"], got["mu"])


@needs_cc
@pytest.mark.parametrize("lock", [(), ("beta",)])
def test_driver_equals_python_newton_on_model_a(lock, monkeypatch):
    """Model A's damped flutter onset (ThreeDof.flutter_hopf: Newton in the airspeed)."""
    from aeroflutter import ThreeDof, ThreeDofParameters

    params = ThreeDofParameters.preset("seed-baseline").with_damping_ratios(alpha=0.01, h=0.01)
    model = ThreeDof(params, lock=lock, kernel="compiled")
    problem = model.hopf_problem
    key = ((problem.index("v"),), "newton")
    onset = model.flutter_hopf()          # from the detector's bracket: converged at once
    assert problem._aug_newton(key[0]) is not None
    start = dict(v_guess=0.95 * onset["v"], omega_guess=onset.omega)   # some Newton steps
    got = model.flutter_hopf(**start)
    with monkeypatch.context() as m:
        m.setitem(problem._aug_cache, key, None)        # the Python loop
        ref = model.flutter_hopf(**start)
    _same(got, ref, "v")
    assert got.converged and got.iterations >= 3
    _close(got["v"], onset["v"], 1e-10)
    # the crossing rate, from the point: its rounding and the eigenvector's (1e-10 allowed)
    _close(got.crossing_rate["v"], ref.crossing_rate["v"], 1e-10)


@needs_cc
def test_driver_refuses_inputs_of_the_wrong_size(driver):
    """No broadcasting into C: a scalar start or data of the wrong length is a ValueError."""
    n, d = driver.n, driver.data_size
    args = (1e-10, 20, 1e6, 1e-3, _RCOND_MIN, 0)
    for y0, data in ((np.ones(1), np.ones(d)), (np.ones(n), np.ones(1)),
                     (np.ones(n + 1), np.ones(d))):
        with pytest.raises(ValueError, match="unknowns"):
            driver(y0, data, *args)


# -- the paths and the fallback --------------------------------------------------------------
def test_vm_path_runs_newton_in_python():
    pr = brusselator("vm")
    assert pr._aug_newton((pr.index("b"),)) is None
    a = 1.3
    hp = locate_hopf(pr, [a, (2.69 + 0.4) / a], {"a": a, "b": 2.69 + 0.4}, "b")
    assert hp.converged and hp["b"] == pytest.approx(1 + a * a, rel=1e-12)


def test_no_compiler_runs_newton_in_python_after_one_notice(kernel_cache, monkeypatch, capsys):
    monkeypatch.setenv("CC", "/nonexistent/cc")
    pr = brusselator("auto")
    a, b = 1.3, 2.69 + 0.4
    hp = locate_hopf(pr, [a, b / a], {"a": a, "b": b}, "b")
    assert hp.converged and hp["b"] == pytest.approx(1 + a * a, rel=1e-12)
    assert pr._aug_newton((pr.index("b"),)) is None
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("aeroflutter: no C compiler (`/nonexistent/cc`)")
    with pytest.raises(kernels.KernelError, match="no C compiler"):
        locate_hopf(brusselator("compiled"), [a, b / a], {"a": a, "b": b}, "b")


@needs_cc
def test_driver_build_failure_falls_back_with_one_notice(tmp_path, kernel_cache, monkeypatch, capsys):
    """A compiler that builds the CasADi kernels but fails on the driver's source: kernel=auto
    runs Newton in Python around the compiled kernel, after one notice; kernel=compiled
    raises KernelError naming the failure."""
    cc = refusing_compiler(tmp_path, 'aeroflutter_newton', 'picky-cc: no drivers')
    monkeypatch.setenv("CC", str(cc))
    pr = brusselator("auto")
    a, b = 1.3, 2.69 + 0.4
    hp = locate_hopf(pr, [a, b / a], {"a": a, "b": b}, "b")
    assert hp.converged and hp["b"] == pytest.approx(1 + a * a, rel=1e-12)
    assert kernels.is_compiled(pr._aug((pr.index("b"),)).fun)
    assert pr._aug_newton((pr.index("b"),)) is None
    err = [e for e in capsys.readouterr().err.strip().splitlines()
           if not e.startswith("aeroflutter: compiling CasADi kernels")]
    assert len(err) == 1, err
    assert err[0] == ("aeroflutter: compiling `cn_bruss_aug_newton` failed (picky-cc exit 3: "
                      "picky-cc: no drivers): Newton's method runs in Python around the "
                      "compiled kernel")
    locate_hopf(brusselator("auto"), [a, b / a], {"a": a, "b": b}, "b")    # no second notice
    assert capsys.readouterr().err == ""
    with pytest.raises(kernels.KernelError, match="compiling `cn_bruss_aug_newton` failed"):
        locate_hopf(brusselator("compiled"), [a, b / a], {"a": a, "b": b}, "b")
    assert not list(kernel_cache.glob("*newton*.so")) and list(kernel_cache.glob("cn_bruss_aug-*.so"))


@needs_cc
def test_driver_library_goes_through_the_kernel_cache(kernel_cache, capsys):
    pr = brusselator()
    d = pr._aug_newton((pr.index("b"),))
    libs = list(kernel_cache.glob("cn_bruss_aug_newton-*.so"))
    assert len(libs) == 1 and kernels._valid(libs[0], libs[0].with_suffix(".sha256"))
    # one compilation serves both: the kernel of the Python calls is the function in the
    # driver's library (no library of the function alone)
    assert sorted(p.name for p in kernel_cache.glob("*.so")) == [libs[0].name]
    fun = pr._aug((pr.index("b"),)).fun
    assert kernels.is_compiled(fun) and d.path == libs[0]
    # a second problem with the same function: the library loaded in this process
    pr2 = brusselator()
    assert pr2._aug_newton((pr2.index("b"),)) is d
    # a corrupt entry (a new file in its place: the loaded one stays mapped) is rebuilt
    bad = libs[0].with_name("bad.so")
    bad.write_bytes(b"corrupt")
    os.replace(bad, libs[0])
    kernels._LOADED.clear()
    capsys.readouterr()
    pr3 = brusselator()
    assert isinstance(pr3._aug_newton((pr3.index("b"),)), newton_driver.NewtonDriver)
    assert kernels._valid(libs[0], libs[0].with_suffix(".sha256"))
    err = capsys.readouterr().err
    assert f"corrupt kernel cache entry {libs[0].name} removed and rebuilt" in err
