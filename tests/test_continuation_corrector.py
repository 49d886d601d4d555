"""The chord corrector of ``continue_hopf`` (``corrector._chord_correct``) on both kernel
paths: the residual-only evaluation against the residual of F + J, the compiled chord driver
(:func:`aeroflutter.newton_driver.chord_driver`) against the Python loop exit by exit, and
model B's branch and synthetic branches against the counts of the code before the corrector's
rework (the bound points by Newton's method in the other parameter, every step in Python).

The compiled path needs a C compiler: under CI (``.ci/run`` installs gcc) its absence fails
these tests instead of skipping them.

Tolerances. The driver evaluates the same compiled residual and Jacobian as the Python loop;
what differs is the rounding of the LU (unblocked, in C, against LAPACK's dgetrf) and of the
residual norms (a sequential sum against BLAS's ddot). A chord iteration is a contraction
(rate 1e-3 to 0.1 on these branches), so a rounding difference in one iterate, about
cond(M) eps |d| with cond(M) about 1e8 and |d| below 1e-3 after the first correction, is
contracted, not amplified: the iterates agree to about 1e-11 absolute, and the residual
norms, each |M| |error|, to about 1e-12. 1e-9 is asserted on the iterates (a wrong driver,
another stopping test or a step not taken, differs by a correction, 1e-6 or more on these
cases) and the same iteration counts and statuses. Two points that both meet the corrector's
test (|R| <= tol on the same hyperplane) differ by at most |M^-1| 2 tol; along model B's
branch |M^-1| is below 1e3 (measured: the points of the old and new code differ by at most
3.5e-11 in ln mu, at a bound point, 2e-12 elsewhere), so 1e3 tol = 1e-8 bounds the
difference between the driver's and the Python loop's branches.
"""
from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest

from aeroflutter import kernels
from aeroflutter.models.lb16.branch import LB16Hopf
from aeroflutter.models.lb16.hopf import find_hopf_points
from aeroflutter.models.lb16.model import LB16
from aeroflutter.solvers.bifurcation import HopfProblem, continue_hopf, locate_hopf
from aeroflutter.solvers.bifurcation import continuation as cont
from aeroflutter.solvers.bifurcation import corrector as corr
from conftest import needs_cc, refusing_compiler

KERNELS = ["vm", pytest.param("compiled", marks=needs_cc)]
TOL = 1e-11
FREE = ("omega_bar", "ln_mu")


def brusselator(kernel):
    """x' = a - (b + 1) x + x^2 y, y' = b x - x^2 y; the Hopf curve b = 1 + a^2, omega = a."""
    x = ca.SX.sym("x", 2)
    a, b = ca.SX.sym("a"), ca.SX.sym("b")
    F = ca.vertcat(a - (b + 1) * x[0] + x[0] ** 2 * x[1], b * x[0] - x[0] ** 2 * x[1])
    return HopfProblem(x, [a, b], F, name="cc_bruss", kernel=kernel)


_MODEL_B: dict = {}


def model_b(kernel):
    """Model B's full system at the bench's case: the problem in (omega_bar, ln mu) and the
    flutter point at omega_bar = 0.6 located in ln mu (``bench/run.py``'s ``_bench_hopf``)."""
    if kernel not in _MODEL_B:
        model = LB16.from_spec(10, 0.3, 0.6, 20, kernel=kernel)
        fl = find_hopf_points(model, "full", (1.0, 5000.0), omega_bar=0.6, lyapunov=False,
                              fast=True).flutter
        setup = LB16Hopf(model, "full", mu_variable="ln_mu")
        problem = setup.problem(fl.switches)
        vals = dict(fl.point.parameters)
        vals["ln_mu"] = math.log(vals.pop("mu"))
        seed = locate_hopf(problem, fl.point.x, {k: vals[k] for k in setup.names}, "ln_mu",
                           omega0=fl.point.omega, v0=fl.point.eigenvector)
        assert seed.status == "converged"
        _MODEL_B[kernel] = problem, seed
    return _MODEL_B[kernel]


def _run(problem, start, free, bounds=None, **kw):
    """A _Continuation set up at ``start`` (its first tangent computed)."""
    free, free_idx = tuple(free), tuple(problem._index[f] for f in free)
    p = problem.parameter_vector(start.parameters)
    run = cont._Continuation(problem, start, free, free_idx, p, bounds or {}, step=0.05,
                             max_step=0.2, min_step=0.05 / 1024, stop=None,
                             direction=kw.get("direction", 1), tol=TOL, max_corrector=8,
                             stop_tol=1e-9, eigenvalues=False)
    assert run.begin() is None
    return run


@pytest.mark.parametrize("kernel", KERNELS)
@pytest.mark.parametrize("case", ["bruss", "model_b"])
def test_residual_only_equals_the_residual_of_f_and_j_bit_for_bit(kernel, case):
    """The chord iterations use the residual-only function; a refresh the residual of the
    F + J function: the two must be the same numbers, not merely close. So must the J of
    the F + J function with J sparse (the virtual machine's) and of the dense one, with M
    overwritten before (as an LU in place leaves it)."""
    if case == "bruss":
        pr = brusselator(kernel)
        start = locate_hopf(pr, [1.0, 2.0], {"a": 1.0, "b": 1.9}, "b")
        run = _run(pr, start, ("a", "b"))
    else:
        pr, start = model_b(kernel)
        run = _run(pr, start, FREE)
    rng = np.random.default_rng(3)
    dense = corr._Bordered(run.resjac, run.p_fixed, run.c, run.bs.driver)
    dense._nz, dense._jt = None, np.empty((run.N, run.N - 1))     # the dense F + J
    dense._call_rj = dense._bind(dense._fun_rj, (dense.r, dense._jt))
    assert (run.bs._nz is not None) == (kernel == "vm")
    for _ in range(20):
        y = run.y + 1e-2 * rng.standard_normal(run.N)
        r_only = run.bs.residual(y).copy()
        run.bs.M[:] = np.nan                # (as an LU in place would have left it)
        r_fj = run.bs.jacobian(y).copy()
        assert np.all(np.isfinite(r_only))
        assert np.array_equal(r_only, r_fj)
        # J sparse (the virtual machine) and J dense: the same numbers
        dense.jacobian(y)
        assert np.array_equal(run.bs.M[:-1], dense.M[:-1])


def _chord_pair(pr, run, y_pred, wt, target, **kw):
    """The same chord correction by the compiled driver and by the Python loop."""
    driven = run.bs
    assert driven.driver is not None
    plain = corr._Bordered(run.resjac, run.p_fixed, run.c)      # no driver: the Python loop
    assert plain.driver is None
    args = dict(tol=kw.pop("tol", TOL), max_iter=kw.pop("max_iter", 8), **kw)
    return (corr._chord_correct(driven, y_pred.copy(), wt, target, **args),
            corr._chord_correct(plain, y_pred.copy(), wt, target, **args))


def _same(a, b):
    assert (a.status, a.iters, a.refreshes) == (b.status, b.iters, b.refreshes), (a, b)
    assert len(a.hist) == len(b.hist)
    for x, z in zip(a.hist, b.hist):
        assert x == z or abs(x - z) <= 1e-9 * max(abs(z), 1e-3), (a.hist, b.hist)
    assert np.max(np.abs(a.y - b.y)) <= 1e-9
    assert np.max(np.abs(a.y_lu - b.y_lu)) <= 1e-9
    assert (a.lu is None) == (b.lu is None)
    if a.lu is not None:    # the driver's LU solves with SciPy's dgetrs as LAPACK's does
        e = np.zeros(len(a.y))
        e[-1] = 1.0
        ta = corr._getrs(a.lu, a.piv, e)[0]
        tb = corr._getrs(b.lu, b.piv, e)[0]
        assert np.max(np.abs(ta - tb)) <= 1e-9 * np.max(np.abs(tb))


@needs_cc
@pytest.mark.parametrize("case", ["bruss", "model_b"])
def test_compiled_chord_driver_equals_the_python_loop_exit_by_exit(case):
    if case == "bruss":
        pr = brusselator("compiled")
        start = locate_hopf(pr, [1.0, 2.0], {"a": 1.0, "b": 1.9}, "b")
        run = _run(pr, start, ("a", "b"))
    else:
        pr, start = model_b("compiled")
        run = _run(pr, start, FREE)
    y, t = run.y, run.t
    wt = run.W * t
    for h in (0.05, 0.2, 0.4):              # converged, in 2 to 6 corrections
        a, b = _chord_pair(pr, run, y + h * t, wt, float(wt.dot(y)) + h)
        assert a.status == "converged" and a.hist[-1] <= TOL
        _same(a, b)
        assert a.message == b.message.replace(f"{b.hist[-1]:.3g}", f"{a.hist[-1]:.3g}")
    cases = {
        "max-iter": dict(max_iter=1),
        "stagnated (an unreachable tol)": dict(tol=1e-30, max_iter=40),
        "diverged": dict(diverge=1e-12),
    }
    for what, kw in cases.items():
        a, b = _chord_pair(pr, run, y + 0.4 * t, wt, float(wt.dot(y)) + 0.4, **kw)
        assert a.status == "not-converged", (what, a)
        if what.startswith("stagnated"):
            # at the round-off floor the residual norms are rounding noise: the two loops
            # stop there within one iteration of each other (as the Newton drivers do)
            assert "stagnated" in a.message and "stagnated" in b.message
            assert abs(a.iters - b.iters) <= 1 and np.max(np.abs(a.y - b.y)) <= 1e-9
            continue
        _same(a, b)
    # non-finite predictor, singular border (a zero row)
    bad = y + 0.1 * t
    bad[0] = np.nan
    a, b = _chord_pair(pr, run, bad, wt, 1.0)
    assert a.status == "not-converged" and a.message == b.message and a.hist == (math.inf,)
    a, b = _chord_pair(pr, run, y + 0.1 * t, np.zeros(run.N), 0.0)
    assert a.status == "singular" and "iteration 0" in a.message and a.lu is None
    _same(a, b)
    # a point on a bound: the unknown held there exactly
    k = run.i1
    e_k = np.zeros(run.N)
    e_k[k] = 1.0
    edge = float(y[k] + 0.1 * t[k])
    a, b = _chord_pair(pr, run, y + 0.1 * t, e_k, edge, fix=k, max_iter=30, diverge=1e6)
    assert a.status == "converged" and a.y[k] == edge and b.y[k] == edge
    _same(a, b)


#: (points, [(kind, index)], status) of each direction of model B's branch from the bench's
#: seed, and of the synthetic branches, as the code before the corrector's rework gave them
MODEL_B_BRANCH = {-1: (12, [("bound", 11)], "bound"), 1: (12, [("bound", 11)], "bound")}


@pytest.mark.parametrize("kernel", KERNELS)
def test_model_b_branch_points_events_and_convergence(kernel):
    pr, seed = model_b(kernel)
    bounds = {"omega_bar": (0.4, 1.2), "ln_mu": (0.0, math.log(5000.0))}
    for d, (n_pts, events, status) in MODEL_B_BRANCH.items():
        curve = continue_hopf(pr, seed, FREE, bounds, step=0.05, max_step=0.2,
                              max_steps=2000, direction=d)
        assert (len(curve.points), [(e.kind, e.index) for e in curve.events],
                curve.status) == (n_pts, events, status), curve.message
        for pt in curve.points[1:]:
            assert pt.status == "converged" and pt.residual <= TOL
            assert pt.residual == pt.residual_history[-1]
            F, A, B = pr.linearisation(pt.x, pt.parameters)
            v = pt.eigenvector
            assert np.linalg.norm(F) <= 10 * TOL
            assert np.linalg.norm(A @ v - 1j * pt.omega * (B @ v)) <= 1e3 * TOL
        end = curve.events[-1].point
        assert end["omega_bar"] == (0.4 if d < 0 else 1.2)       # exactly on the bound


@needs_cc
def test_model_b_branch_driver_and_python_loop_agree(monkeypatch):
    pr, seed = model_b("compiled")
    bounds = {"omega_bar": (0.4, 1.2), "ln_mu": (0.0, math.log(5000.0))}

    def both():
        return [continue_hopf(pr, seed, FREE, bounds, step=0.05, max_step=0.2, direction=d)
                for d in (-1, 1)]

    driven = both()
    monkeypatch.setattr(HopfProblem, "_aug_chord", lambda self, free_idx: None)
    plain = both()
    for a, b in zip(driven, plain):
        assert len(a.points) == len(b.points) and a.status == b.status
        assert [(e.kind, e.index) for e in a.events] == [(e.kind, e.index) for e in b.events]
        for p, q in zip(a.points, b.points):
            assert p.iterations == q.iterations
            assert max(abs(p[k] - q[k]) for k in FREE) <= 1e3 * TOL
            assert np.max(np.abs(p.x - q.x)) <= 1e3 * TOL


#: the synthetic branches' (points, [(kind, index)], status) as the code before gave them
SYNTHETIC = {"bruss+": (12, [("bound", 11)], "bound"), "bruss-": (7, [("bound", 6)], "bound"),
             "fold": (14, [("fold", 7), ("bound", 13)], "bound"),
             "circle": (18, [("fold", 6), ("fold", 13)], "closed")}


@pytest.mark.parametrize("kernel", KERNELS)
@pytest.mark.parametrize("case", sorted(SYNTHETIC))
def test_synthetic_branches_keep_their_points_and_events(kernel, case):
    x = ca.SX.sym("x", 2)
    p1, p2 = ca.SX.sym("p1"), ca.SX.sym("p2")
    if case.startswith("bruss"):
        pr = brusselator(kernel)
        hp = locate_hopf(pr, [1.0, 2.0], {"a": 1.0, "b": 1.9}, "b")
        curve = continue_hopf(pr, hp, ("a", "b"), {"a": (0.5, 2.0), "b": (0.0, 10.0)},
                              step=0.1, direction=1 if case.endswith("+") else -1)
        exact = np.abs(curve.values("b") - 1 - curve.values("a") ** 2)
    elif case == "fold":        # the Hopf curve p1 = p2^2, the fixed point moving with it
        z = x - ca.vertcat(p2, 0.5 * p1)
        r2 = z[0] ** 2 + z[1] ** 2
        mu = p1 - p2 ** 2
        F = ca.vertcat(mu * z[0] - 1.3 * z[1] - z[0] * r2, 1.3 * z[0] + mu * z[1] - z[1] * r2)
        pr = HopfProblem(x, [p1, p2], F, name="cc_fold", kernel=kernel)
        hp = locate_hopf(pr, [-1.0, 0.4], {"p1": 0.8, "p2": -1.0}, "p1")
        curve = continue_hopf(pr, hp, ("p1", "p2"), {"p2": (-1.5, 1.0)}, step=0.1,
                              direction=-1)
        exact = np.abs(curve.values("p1") - curve.values("p2") ** 2)
    else:                       # the unit circle, with folds in p1 at (+-1, 0)
        mu = 1 - p1 ** 2 - p2 ** 2
        F = ca.vertcat(mu * x[0] - 2 * x[1] - x[0] ** 3, 2 * x[0] + mu * x[1] - x[1] ** 3)
        pr = HopfProblem(x, [p1, p2], F, name="cc_circle", kernel=kernel)
        hp = locate_hopf(pr, [0, 0], {"p1": 0.0, "p2": 0.8}, "p2")
        curve = continue_hopf(pr, hp, ("p1", "p2"), step=0.2)
        exact = np.abs(np.hypot(curve.values("p1"), curve.values("p2")) - 1)
    assert (len(curve.points), [(e.kind, e.index) for e in curve.events],
            curve.status) == SYNTHETIC[case], curve.message
    assert all(pt.residual <= TOL for pt in curve.points)
    assert np.max(exact) <= 1e3 * TOL


def _bruss_curve(kernel):
    pr = brusselator(kernel)
    hp = locate_hopf(pr, [1.0, 2.0], {"a": 1.0, "b": 1.9}, "b")
    return pr, continue_hopf(pr, hp, ("a", "b"), {"a": (0.5, 2.0), "b": (0.0, 10.0)},
                             step=0.1)


def test_no_compiler_runs_the_chord_in_python_after_one_notice(kernel_cache, monkeypatch,
                                                              capsys):
    monkeypatch.setenv("CC", "/nonexistent/cc")
    pr, curve = _bruss_curve("auto")
    assert (len(curve.points), curve.status) == SYNTHETIC["bruss+"][::2]
    assert pr._aug_chord((pr.index("a"), pr.index("b"))) is None
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("aeroflutter: no C compiler (`/nonexistent/cc`)")
    with pytest.raises(kernels.KernelError, match="no C compiler"):
        _bruss_curve("compiled")


@needs_cc
def test_chord_driver_build_failure_falls_back_with_one_notice(tmp_path, kernel_cache,
                                                               monkeypatch, capsys):
    """A compiler that builds the CasADi kernels and the Newton driver but fails on the chord
    driver's source: kernel=auto runs the chord loop in Python around the compiled kernels,
    after one notice; kernel=compiled raises KernelError naming the failure."""
    cc = refusing_compiler(tmp_path, 'define AF_CHORD', 'picky-cc: no chords')
    monkeypatch.setenv("CC", str(cc))
    pr, curve = _bruss_curve("auto")
    assert (len(curve.points), curve.status) == SYNTHETIC["bruss+"][::2]
    free_idx = (pr.index("a"), pr.index("b"))
    assert pr._aug_chord(free_idx) is None and kernels.is_compiled(pr._aug(free_idx).fun)
    err = [e for e in capsys.readouterr().err.strip().splitlines()
           if not e.startswith("aeroflutter: compiling CasADi kernels")]
    assert err == ["aeroflutter: compiling `cc_bruss_aug_chord` failed (picky-cc exit 3: "
                   "picky-cc: no chords): the chord corrector runs in Python around the "
                   "compiled kernels"]
    _bruss_curve("auto")                                    # no second notice
    assert capsys.readouterr().err == ""
    with pytest.raises(kernels.KernelError, match="compiling `cc_bruss_aug_chord` failed"):
        _bruss_curve("compiled")


BOUNDS_B = {"omega_bar": (0.4, 1.2), "ln_mu": (0.0, math.log(5000.0))}


def _curve_b(pr, seed, d):
    return continue_hopf(pr, seed, FREE, BOUNDS_B, step=0.05, max_step=0.2, direction=d)


def _identical(a, b):
    """Two curves the same bit for bit: every point's every number, events, status."""
    assert (len(a.points), a.status, [(e.kind, e.index) for e in a.events]) == \
        (len(b.points), b.status, [(e.kind, e.index) for e in b.events])
    for p, q in zip(a.points, b.points):
        assert np.array_equal(p.x, q.x) and np.array_equal(p.eigenvector, q.eigenvector)
        assert (p.omega, p.parameters, p.residual_history, p.iterations) == \
            (q.omega, q.parameters, q.residual_history, q.iterations)


@pytest.mark.parametrize("kernel", KERNELS)
def test_the_other_direction_uses_the_start_tangent_once(kernel, monkeypatch):
    """The start's tangent is left with the pooled evaluator for the next run from the
    same start (the other direction), used once: a third run computes it again, and the
    curve from the kept tangent is the curve from a fresh one, bit for bit."""
    pr, seed = model_b(kernel)
    starts = []
    tangent = cont._Continuation.tangent

    def counted(self, y, t_prev, fresh=True):
        starts.append(t_prev is None)
        return tangent(self, y, t_prev, fresh)

    monkeypatch.setattr(cont._Continuation, "tangent", counted)
    runs = []
    for d in (-1, 1, 1):
        starts.clear()
        runs.append(_curve_b(pr, seed, d))
        runs[-1] = (runs[-1], sum(starts))
    assert [n for _c, n in runs] == [1, 0, 1]
    _identical(runs[1][0], runs[2][0])


@pytest.mark.parametrize("kernel", KERNELS)
def test_runs_at_once_get_their_own_evaluator_and_give_it_back_once(kernel):
    pr, seed = model_b(kernel)
    resjac = pr._aug(tuple(pr._index[f] for f in FREE))
    resjac.__dict__.pop("_bordered_pool", None)
    a, b = _run(pr, seed, FREE), _run(pr, seed, FREE)     # both begun, neither ended
    assert a.bs is not b.bs
    a.outcome("stopped", "")
    a.outcome("stopped", "")            # a second end gives nothing back again
    b.outcome("stopped", "")
    pool = resjac._bordered_pool[pr._aug_chord(tuple(pr._index[f] for f in FREE))]
    assert len(pool) == 2 and pool[0] is not pool[1]
    curve = _curve_b(pr, seed, 1)       # takes one, gives it back
    assert curve.status == "bound" and len(pool) == 2 and pool[0] is not pool[1]


@pytest.mark.parametrize("kernel", KERNELS)
def test_the_step_length_bounds_decide_as_the_norms_do(kernel, monkeypatch):
    """The step's distance test and the fold-doubt estimate, decided by the corrector's
    step lengths where they can: with a slack so large that no bound decides (every norm
    computed) the curves are the same bit for bit (model B's branch both ways; the
    synthetic circle with its two folds). On these curves the estimate never asks for the
    exact tangent (at the folds the sign change does), so what this shows is that the
    bounds decide where the norms would have passed; that the bounds hold is the next
    test."""
    pr, seed = model_b(kernel)
    x = ca.SX.sym("x", 2)
    p1, p2 = ca.SX.sym("p1"), ca.SX.sym("p2")
    mu = 1 - p1 ** 2 - p2 ** 2
    F = ca.vertcat(mu * x[0] - 2 * x[1] - x[0] ** 3, 2 * x[0] + mu * x[1] - x[1] ** 3)
    circ = HopfProblem(x, [p1, p2], F, name="cc_circle_slack", kernel=kernel)
    hp = locate_hopf(circ, [0, 0], {"p1": 0.0, "p2": 0.8}, "p2")

    def curves():
        return [_curve_b(pr, seed, -1), _curve_b(pr, seed, 1),
                continue_hopf(circ, hp, ("p1", "p2"), step=0.2)]

    decided = curves()
    monkeypatch.setattr(cont, "_SLACK", 1e300)
    computed = curves()
    for a, b in zip(decided, computed):
        _identical(a, b)


def test_the_correctors_step_lengths_bound_its_distances(monkeypatch):
    """What those decisions rest on, on every corrector call of model B's branch both ways
    and of the circle (the Python loop, the virtual machine): |y - y_pred| <= moved,
    |y - y_lu| <= moved_lu (the sum restarted at each refresh), |y| <= reach, up to the
    slack; and the bounds are tight enough to decide (within 2x of the distances)."""
    pr, seed = model_b("vm")
    seen = []
    chord = cont._chord_correct

    def recorded(bs, y_pred, wt, target, tol, max_iter, diverge=1e3, fix=None):
        cr = chord(bs, y_pred, wt, target, tol, max_iter, diverge, fix)
        yp = y_pred.copy()
        if fix is not None:
            yp[fix] = target
        seen.append((yp, cr))
        return cr

    monkeypatch.setattr(cont, "_chord_correct", recorded)
    [_curve_b(pr, seed, d) for d in (-1, 1)]
    assert len(seen) >= 20 and any(cr.refreshes for _y, cr in seen)
    S = cont._SLACK
    for yp, cr in seen:
        if cr.status != "converged":
            continue
        for dist, bound in ((np.linalg.norm(cr.y - yp), cr.moved),
                            (np.linalg.norm(cr.y - cr.y_lu), cr.moved_lu),
                            (np.linalg.norm(cr.y), cr.reach)):
            assert dist <= bound * (1 + S) + S * (1 + cr.reach)
            assert bound <= 2 * dist + 1e-12 * (1 + cr.reach) or cr.iters > 3
