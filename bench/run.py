"""``make bench``: timings measured in one run, printed as ratios, written to build/bench.json.

Keys (flat object, later issues add theirs): derive_seconds, load_seconds, eig_sweep_seconds,
eig_sweep_numpy_seconds, eig_sweep_ratio_vs_numpy (numpy loop time / generated time: > 1 means
the generated path is faster), boundaries_seconds, boundaries_grid_bisection_seconds,
boundaries_ratio_vs_grid_bisection (grid+bisection time / exact search time); model B:
lb16_fixed_point_stability_seconds, lb16_jacobian_ad_seconds, lb16_jacobian_fd_seconds,
lb16_jacobian_ratio_fd_vs_ad, lb16_jacobian_fd_max_rel_error, lb16_free_cvodes_seconds,
lb16_free_rk45_seconds, lb16_free_ratio_rk45_vs_cvodes, lb16_forced_case_seconds; flutter
(issue 10): pk_flutter_seconds, pk_determinant_search_seconds, pk_ratio_determinant_vs_ours,
pk_flutter_speed, pk_determinant_flutter_speed, eig_peters8_flutter_seconds,
eig_peters8_flutter_speed; limit cycles (issue 11): lco_collocation_seconds,
lco_collocation_orbits, lco_seconds_per_orbit, lco_brute_force_seconds_per_orbit,
lco_ratio_brute_force_vs_collocation (time per stable orbit), lco_max_amplitude_rel_difference,
lco_brute_force_missed; live switches (shooting, ``--only lco-live``): lco_live_shooting_seconds,
lco_live_shooting_orbits, lco_live_seconds_per_orbit, lco_live_brute_force_seconds_per_orbit,
lco_live_ratio_brute_force_vs_shooting, lco_live_max_amplitude_rel_difference,
lco_live_brute_force_missed, lco_live_folds_mu; Hopf (model B): hopf_point_*, hopf_continuation_*, hopf_floor_*,
hopf_curve_81_* on the compiled kernels and the same keys with the suffix _vm on CasADi's
virtual machine; against JAX (issue 13, ``--only jax``, skipped with a notice without the
``bench`` extra): vs_jax_f_call, vs_jax_j_call, vs_jax_fj_batch_1e4, vs_jax_fj_batch_1e5,
vs_jax_hopf_point_warm, vs_jax_cold_hopf (each JAX's time over ours), the times behind them
(jax_*_seconds, ours_*_seconds), fj_batch_points_per_second, vs_jax_cold_hopf_empty_kernel_cache,
vs_jax_hopf_newton_compiled (the warm point's Newton loop ran in the compiled driver);
bench_openblas_threads. docs/performance.md has the table.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

# small dense LAPACK calls (16 x 16 eigenproblems, 50 x 50 solves) run slower on OpenBLAS's
# threads than on one, the more so on a shared machine: the bench runs them on one thread
# unless the caller sets OPENBLAS_NUM_THREADS (docs/performance.md); set before numpy loads
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from aeroflutter import jsonout, outfiles

ROOT = Path(__file__).resolve().parent.parent


def _best(fn, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), out


def bench_derive():
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-m", "derivations", "--out", tmp], cwd=ROOT, check=True,
                       capture_output=True)
        return time.perf_counter() - t0


def bench_load():
    code = ("import time; t0 = time.perf_counter(); import aeroflutter; "
            "m = aeroflutter.ThreeDof(aeroflutter.ThreeDofParameters.preset('seed-baseline')); "
            "m.state_matrix_function; print(time.perf_counter() - t0)")
    runs = [float(subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                                 check=True).stdout) for _ in range(3)]
    return min(runs)


def numpy_state_matrix(p, v):
    """The usual hand-typed workflow: Table 2 closed forms and eq. (38) typed into numpy."""
    b, m, Ia, Ib, Sa, Sb, ka, kb, kh, rho, a, c = p[:12]  # the damping entries p[12:] are zero in the presets
    s, C = np.sqrt(1 - c * c), np.arccos(c)
    r1, r2 = 2 * np.pi, 2 * (C + s)
    r5, r6 = np.pi * (a + 0.5), (a + 0.5) * C + (a - c / 2) * s
    T4, T10 = -C + c * s, s + C
    T12, T5 = s * (2 + c) - C * (2 * c + 1), -(1 - c * c) - C * C + 2 * c * s * C
    r7 = -2 / (1 - c) ** 2 * T12
    r8 = -2 / (1 - c) ** 2 * ((T5 - T4 * T10) / np.pi + T12 * T10 / np.pi)
    M = np.array([[Ia, Ib + b * (c - a) * Sb, Sa], [Ib + b * (c - a) * Sb, Ib, Sb], [Sa, Sb, m]])
    q = rho * v * v
    K = np.array([[ka - 2 * b * b * q * r5, -2 * b * b * q * r6, 0.0],
                  [-0.5 * b * b * (1 - c) ** 2 * q * r7, kb - 0.5 * b * b * (1 - c) ** 2 * q * r8,
                   0.0],
                  [b * q * r1, b * q * r2, kh]])
    A = np.zeros((6, 6))
    A[:3, 3:] = np.eye(3)
    A[3:, :3] = -np.linalg.solve(M, K)
    return A


def grid_bisection_first_instability(model, v_max=100.0, points=1001, tol=1e-8):
    """The usual workflow: scan max Re(lambda) on a grid, bisect the first sign change."""
    def unstable(v):
        lam = np.linalg.eigvals(model.state_matrix(v))
        return lam.real.max() > 1e-7 * np.abs(lam).max()

    grid = np.linspace(0.0, v_max, points)
    prev = grid[0]
    for v in grid[1:]:
        if unstable(v):
            lo, hi = prev, v
            while hi - lo > tol:
                mid = 0.5 * (lo + hi)
                lo, hi = (lo, mid) if unstable(mid) else (mid, hi)
            return 0.5 * (lo + hi)
        prev = v
    return None


def bench_lb16(results):
    """Model B: fixed point + eigenvalues, AD vs finite-difference Jacobians, CVODES vs RK45."""
    from scipy.integrate import solve_ivp

    from aeroflutter import LB16
    from aeroflutter.models.lb16.forced import forced_oscillation

    print("benchmark: model B ...", flush=True)
    model = LB16.from_spec(10, 0.3, 0.6, 20)
    fp = model.find_fixed_point()

    def fixed_point_and_stability():
        f = model.find_fixed_point()
        return model.stability(f)

    results["lb16_fixed_point_stability_seconds"] = _best(fixed_point_and_stability, 5)[0]
    fn = model._rhs_simplified
    x, s = fp.state, fp.switches

    def ad():
        return np.asarray(fn(x=x, p=model.p, o=model.o, s=s)["jac_f_x"])

    def fd():
        J = np.zeros((16, 16))
        for j in range(16):
            h = 1e-6 * max(abs(x[j]), 1e-3)
            e = np.zeros(16)
            e[j] = h
            J[:, j] = (model.rhs(x + e, system="simplified", switches=s)
                       - model.rhs(x - e, system="simplified", switches=s)) / (2 * h)
        return J

    t_ad, J_ad = _best(ad, 20)
    t_fd, J_fd = _best(fd, 5)
    results["lb16_jacobian_ad_seconds"] = t_ad
    results["lb16_jacobian_fd_seconds"] = t_fd
    results["lb16_jacobian_ratio_fd_vs_ad"] = t_fd / t_ad
    results["lb16_jacobian_fd_max_rel_error"] = float(
        np.max(np.abs(J_fd - J_ad)) / np.max(np.abs(J_ad)))
    t_cv, _ = _best(lambda: model.simulate(fp, system="simplified", S_end=200.0), 3)

    def rk45():
        rhs = lambda _t, y: model.rhs(y, system="simplified", switches=s)  # noqa: E731
        x0 = fp.state.copy()
        x0[12] += 1e-6
        return solve_ivp(rhs, (0.0, 200.0), x0, method="RK45", rtol=1e-10, atol=1e-14)

    t_rk, _ = _best(rk45, 1)
    results["lb16_free_cvodes_seconds"] = t_cv
    results["lb16_free_rk45_seconds"] = t_rk
    results["lb16_free_ratio_rk45_vs_cvodes"] = t_rk / t_cv
    forced_oscillation(10.0, 0.1)  # build once
    results["lb16_forced_case_seconds"] = _best(lambda: forced_oscillation(10.0, 0.1), 2)[0]


HOPF_MU_RTOL = 1e-10
"""Bracket width of the bisection baseline, relative in mu (ours: Newton on the augmented
system to a residual 1e-12 from the detector's bracket)."""


def _lb16_lambdified(model):
    """The usual workflow's right-hand side: sympy.lambdify of the derivation's outputs."""
    import sympy as sp

    if str(ROOT) not in sys.path:
        sys.path.insert(0, str(ROOT))
    from derivations.common.emitter import switch_symbol
    from derivations.lb16 import model as derivation

    spec = derivation.build()
    fns = {f.name: f for f in spec.functions}
    vec = {name: list(syms) for name, syms, _ in spec.vector_inputs}
    by_name = {q.name: q.symbol for q in spec.params}
    psyms = [by_name[n] for n in model.generated.parameter_names]
    osyms = [o.symbol for o in spec.options]
    ssyms = [switch_symbol(n) for n, _ in spec.switches]
    f = sp.lambdify((vec["x"], vec["xdot"], psyms, osyms, ssyms),
                    fns["lb16_rhs_full"].outputs["f"], modules="numpy", cse=True)
    sw = sp.lambdify((vec["x"], psyms, osyms), fns["lb16_switches"].outputs["s"],
                     modules="numpy", cse=True)
    theta = spec.scalar_inputs[0][0]
    x_of = sp.lambdify((theta, psyms, osyms), fns["lb16_fixed_point_state"].outputs["x"],
                       modules="numpy", cse=True)
    return (lambda x, xd, p, o, s: np.asarray(f(x, xd, p, o, s), float).ravel(),
            lambda x, p, o: np.asarray(sw(x, p, o), float).ravel(),
            lambda th, p, o: np.asarray(x_of(th, p, o), float).ravel())


def fd_bisection_flutter(f, sw, x_of, p0, o, i_mu, mu_range=(1.0, 5000.0), grid=121,
                         rtol=HOPF_MU_RTOL):
    """The usual workflow: fsolve fixed points (own FD Jacobian) continued from the previous
    one, J_f = (I - D)^-1 A by central differences, max Re(eig), a log grid in mu to bracket
    the last unstable->stable change, then bisection to ``rtol`` relative in mu."""
    import warnings

    from scipy.optimize import fsolve

    zero, live, eye = np.zeros(16), -np.ones(4), np.eye(16)
    count = [0]

    def max_real(mu, x0):
        p = p0.copy()
        p[i_mu] = mu
        with warnings.catch_warnings():    # slow-progress / sqrt warnings far from the point
            warnings.simplefilter("ignore")
            x = fsolve(lambda y: f(y, zero, p, o, live), x0, xtol=1e-13)
        s = sw(x, p, o)                       # switches frozen at the fixed point
        # x10 = x12 exactly at every fixed point (spec item 11): evaluated live on fsolve's
        # x, the comparison is decided by rounding and flips between bisection steps (that
        # moved this baseline's mu by 3.5e-6); freeze it on the printed tie's x12 branch
        s[3] = 0.0
        A, D = np.empty((16, 16)), np.empty((16, 16))
        for j in range(16):
            h = 6e-6 * max(abs(x[j]), 1.0)    # ~eps^(1/3): the most accurate step here
            e = np.zeros(16)
            e[j] = h
            A[:, j] = (f(x + e, zero, p, o, s) - f(x - e, zero, p, o, s)) / (2 * h)
            D[:, j] = (f(x, e, p, o, s) - f(x, -e, p, o, s)) / (2 * h)
        count[0] += 1
        return np.linalg.eigvals(np.linalg.solve(eye - D, A)).real.max(), x

    mus = np.geomspace(mu_range[0], mu_range[1], grid)
    x = x_of(p0[0], p0, o)                     # static guess at theta0 for the first point
    vals, xs = [], []
    for mu in mus:
        g, x = max_real(mu, x)
        vals.append(g)
        xs.append(x)
    k = max(i for i in range(grid - 1) if vals[i] > 0 >= vals[i + 1])
    lo, hi, x_lo, x_hi = mus[k], mus[k + 1], xs[k], xs[k + 1]
    while hi - lo > rtol * hi:
        mid = 0.5 * (lo + hi)
        g, xm = max_real(mid, x_lo if mid - lo < hi - mid else x_hi)
        if g > 0:
            lo, x_lo = mid, xm
        else:
            hi, x_hi = mid, xm
    return 0.5 * (lo + hi), count[0]


def bench_hopf(results):
    """:func:`_bench_hopf` on both kernel paths: the compiled keys as they stand, the
    virtual machine's with the suffix ``_vm``."""
    for kernel, suffix in (("compiled", ""), ("vm", "_vm")):
        part = {}
        _bench_hopf(part, kernel)
        results.update({k + suffix: v for k, v in part.items()})


def _bench_hopf(results, kernel):
    """Hopf points and curves of model B: ours against FD + bisection, and the floor."""
    import math

    import scipy.linalg

    from aeroflutter import LB16
    from aeroflutter.models.lb16 import branch as lb16_branch
    from aeroflutter.models.lb16.branch import LB16Hopf
    from aeroflutter.models.lb16.curves import _continue_one, hopf_curve
    from aeroflutter.models.lb16.hopf import find_hopf_points
    from aeroflutter.solvers.bifurcation import continue_hopf, locate_hopf

    print(f"benchmark: Hopf points and curves (model B), kernel={kernel} ...", flush=True)
    model = LB16.from_spec(10, 0.3, 0.6, 20, kernel=kernel)

    # from scratch: a new model and set-up each call, no earlier solution or bracket. The
    # CasADi functions depend on the readings only (numbers enter as data), so they are
    # built once per process, like the baseline's lambdified functions, whose build is also
    # outside its timing; the first call's cost with the build is reported separately
    theta0 = iter(10.0 + 1e-3 * np.arange(1, 100))

    def ours(fast=True, t0=None):
        return find_hopf_points(LB16.from_spec(next(theta0) if t0 is None else t0, 0.3, 0.6,
                                               20, kernel=kernel), "full", (1.0, 5000.0),
                                omega_bar=0.6, lyapunov=False, fast=fast)

    ours(t0=10.0)           # fills the kernel cache (a first run compiles: docs/performance.md)
    lb16_branch._THREAD.__dict__.pop("structures", None)
    t_cold, _r = _best(lambda: ours(t0=10.0), 1)     # includes building every function
    t_ours, _r = _best(ours, 7)           # the fast route, each at another theta0
    res = ours(t0=10.0)
    t_robust, res_robust = _best(lambda: ours(False, 10.0), 3)   # the default robust search
    mu_ours = res.flutter.mu
    f, sw, x_of = _lb16_lambdified(model)
    i_mu = model.generated.parameter_names.index("mu")
    # the machine's speed drifts over seconds: both sides are the best of several runs,
    # ours both before and after the baseline's two
    t_fd, (mu_fd, n_fd) = _best(lambda: fd_bisection_flutter(f, sw, x_of, model.p.copy(),
                                                             model.o, i_mu), 2)
    t_ours = min(t_ours, _best(ours, 7)[0])
    results["hopf_point_seconds"] = t_ours
    results["hopf_point_cold_seconds"] = t_cold
    results["hopf_point_route"] = "fast"
    results["hopf_point_robust_seconds"] = t_robust
    results["hopf_point_robust_evaluations"] = res_robust.evaluations
    results["hopf_point_robust_speedup_vs_fd_bisection"] = t_fd / t_robust
    results["hopf_point_fast_vs_robust_mu_rel_difference"] = (
        abs(res_robust.flutter.mu - mu_ours) / mu_ours)
    results["hopf_point_fd_bisection_seconds"] = t_fd
    results["hopf_point_speedup_vs_fd_bisection"] = t_fd / t_ours
    results["hopf_point_mu"] = mu_ours
    results["hopf_point_fd_bisection_mu"] = mu_fd
    results["hopf_point_mu_rel_difference"] = abs(mu_fd - mu_ours) / mu_ours
    results["hopf_point_evaluations"] = res.evaluations
    results["hopf_point_fd_bisection_evaluations"] = n_fd

    # continuation: cost per accepted point against one eigensolve + one augmented solve
    setup_ln = LB16Hopf(model, "full", mu_variable="ln_mu")
    fl = res.flutter
    problem = setup_ln.problem(fl.switches)
    vals = dict(fl.point.parameters)
    vals["ln_mu"] = math.log(vals.pop("mu"))
    vals = {k: vals[k] for k in setup_ln.names}
    seed = locate_hopf(problem, fl.point.x, vals, "ln_mu", omega0=fl.point.omega,
                       v0=fl.point.eigenvector)
    bounds = {"omega_bar": (0.4, 1.2), "ln_mu": (0.0, math.log(5000.0))}

    def both_ways():
        return [continue_hopf(problem, seed, ("omega_bar", "ln_mu"), bounds, step=0.05,
                              max_step=0.2, max_steps=2000, direction=d) for d in (-1, 1)]

    curves = both_ways()
    n_pts = sum(len(c.points) - 1 for c in curves)      # accepted points (seed excluded)
    live = lambda: _continue_one(setup_ln, fl, (0.4, 1.2), (1.0, 5000.0), 0.05,  # noqa: E731
                                 2000)
    n_live = len(live()[0]) - 1
    out = model._rhs_full(x=seed.x, xdot=np.zeros(16), p=setup_ln.p(seed.parameters),
                          o=model.o, s=fl.switches)
    A = np.asarray(out["jac_f_x"])
    B = np.eye(16) - np.asarray(out["jac_f_xdot"])
    N = 3 * 16 + 2
    rng = np.random.default_rng(0)
    M_aug, r_aug = rng.standard_normal((N, N)) + N * np.eye(N), rng.standard_normal(N)

    def per(fn, k=100):
        return _best(lambda: [fn() for _ in range(k)], 1)[0] / k

    # the machine's speed drifts on a ~0.1 s scale: the curves and the floor's pieces are
    # timed in turns, 30 rounds, and each cost is its best round. Within a round each is the
    # mean of back-to-back calls, so both sides start equally warm: the floor's pieces over
    # 100 calls, the curves over 3 (a curve's run is 22 points, ~30 floors)
    t_cont = t_stop = t_eig = t_eig_np = t_solve = math.inf
    for _ in range(30):
        t_cont = min(t_cont, per(both_ways, 3))
        t_stop = min(t_stop, per(live, 3))
        t_eig = min(t_eig, per(lambda: scipy.linalg.eig(A, B, right=False)))
        t_eig_np = min(t_eig_np, per(lambda: np.linalg.eigvals(np.linalg.solve(B, A))))
        t_solve = min(t_solve, per(lambda: np.linalg.solve(M_aug, r_aug)))
    stop_cost = (t_stop,)
    floor = t_eig + t_solve
    results["hopf_continuation_seconds_per_point"] = t_cont / n_pts
    # the corrector ran in the compiled chord driver (newton_driver.chord_driver), not Python
    results["hopf_continuation_chord_compiled"] = problem._aug_chord(
        tuple(problem._index[k] for k in ("omega_bar", "ln_mu"))) is not None
    results["hopf_continuation_points"] = n_pts
    results["hopf_continuation_live_stop_seconds_per_point"] = stop_cost[0] / n_live
    results["hopf_floor_eig_pencil_seconds"] = t_eig
    results["hopf_floor_eig_numpy_seconds"] = t_eig_np
    results["hopf_floor_aug_solve_seconds"] = t_solve
    results["hopf_continuation_cost_over_floor"] = t_cont / n_pts / floor
    # the same with the cheaper standard eigensolve of B^-1 A (how the code now solves the
    # full system's pencil when B is well conditioned) as the floor's eigenvalue part
    results["hopf_continuation_cost_over_floor_standard_eig"] = (
        t_cont / n_pts / (t_eig_np + t_solve))

    # whole 81-point curves (table) for both systems
    def curve81():
        return hopf_curve(LB16.from_spec(10, 0.3, 0.6, 20, kernel=kernel), "both", (0.4, 1.2),
                          step=0.01, lyapunov=False, fast=True)

    t_curve, hc = _best(curve81, 5)     # mu table only: no l1, fast start searches
    t_curve_l1, _hc = _best(lambda: hopf_curve(LB16.from_spec(10, 0.3, 0.6, 20, kernel=kernel),
                                               "both", (0.4, 1.2), step=0.01), 1)
    results["hopf_curve_81_both_seconds"] = t_curve
    results["hopf_curve_81_options"] = "lyapunov=False, fast=True"
    results["hopf_curve_81_with_l1_robust_seconds"] = t_curve_l1
    results["hopf_curve_81_rows"] = len(hc.table)
    results["hopf_curve_81_status_ok"] = hc.status == "ok"

    print(f"hopf point, full, from scratch ours (fast route) {t_ours * 1e3:.1f} ms "
          f"({res.evaluations} evals; first call with the CasADi builds {t_cold * 1e3:.0f} ms; "
          f"robust default {t_robust * 1e3:.0f} ms, "
          f"{res_robust.evaluations} evals, {t_fd / t_robust:.0f}x),"
          f" FD+bisection {t_fd:.2f} s ({n_fd} evals): ratio {t_fd / t_ours:.0f}x "
          f"(target >= 1000x: {t_fd / t_ours >= 1000}); mu {mu_ours:.11f} vs {mu_fd:.11f} "
          f"(rel diff {results['hopf_point_mu_rel_difference']:.1e}, bisection tol "
          f"{HOPF_MU_RTOL:g} rel)")
    print(f"hopf continuation per point    {t_cont / n_pts * 1e6:.0f} us ({n_pts} points; with "
          f"live-switch stop {stop_cost[0] / n_live * 1e6:.0f} us), floor eig(A, B) "
          f"{t_eig * 1e6:.0f} us + solve {N}x{N} {t_solve * 1e6:.0f} us: ratio "
          f"{t_cont / n_pts / floor:.1f}x (target <= 2x: {t_cont / n_pts / floor <= 2}); "
          f"with eig(B^-1 A) {t_eig_np * 1e6:.0f} us as the eigenvalue part: "
          f"{results['hopf_continuation_cost_over_floor_standard_eig']:.1f}x")
    print(f"hopf curve 81 points, both     {t_curve:.2f} s (mu table only: lyapunov=False, "
          f"fast=True; with l1 and robust searches {t_curve_l1:.2f} s) ({hc.status}; "
          f"target <= 0.1 s: {t_curve <= 0.1}) [kernel={kernel}]")


JAX_CHECK_RTOL = 1e-10
"""Agreement required of the JAX transcription with ours (f and J, relative to max(1, |.|))
before any JAX row is timed."""

_COLD_OURS = """
import json, sys, time
import numpy as np
from aeroflutter import LB16
from aeroflutter.models.lb16.branch import LB16Hopf
from aeroflutter.solvers.bifurcation import locate_hopf
d = json.loads(sys.argv[1])
setup = LB16Hopf(LB16.from_spec(10, 0.3, 0.6, 20), "simplified")
hp = locate_hopf(setup.problem(d["s"]), d["x"], d["vals"], "mu", omega0=d["omega"],
                 v0=np.array(d["vr"]) + 1j * np.array(d["vi"]), eigenvalues=False, rates=False)
print(json.dumps({"mu": hp["mu"], "status": hp.status}))
"""

_COLD_JAX = """
import json, sys
import numpy as np
sys.path.insert(0, sys.argv[2])
import jax_lb16
d = json.loads(sys.argv[1])
solve = jax_lb16.hopf_newton(tuple(d["s"]))
y, r, it = solve(np.array(d["y0"]), np.array(d["p"]), np.array(d["c"]))
print(json.dumps({"mu": float(y[-1]), "residual": float(r)}))
"""


def _wall(code, args, env=None):
    """Wall time [s] of a fresh interpreter running ``code`` (start-up included), its JSON."""
    import os

    t0 = time.perf_counter()
    out = subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True,
                         check=True, env={**os.environ, **(env or {})})
    return time.perf_counter() - t0, json.loads(out.stdout.strip().splitlines()[-1])


def bench_jax(results):
    """Model B's simplified system against the same equations in JAX (``bench/jax_lb16.py``):
    one f call, one Jacobian call, f + J batched over 1e4 and 1e5 points, a warm Hopf point
    from the detector's bracket and a cold one (a fresh process: start-up and compilation).
    Ours: compiled kernels (``kernel="compiled"``); each ``vs_jax_*`` key is JAX's time over
    ours (> 1: ours faster)."""
    import math

    import casadi as ca

    try:
        sys.path.insert(0, str(ROOT / "bench"))
        import jax
        import jax_lb16
    except ImportError as exc:
        print(f"benchmark: JAX rows skipped ({exc}; pip install -e '.[bench]')", flush=True)
        return
    from aeroflutter import LB16, kernels
    from aeroflutter.casadi_buffers import BatchedFunction, BufferedFunction
    from aeroflutter.models.lb16.branch import LB16Hopf
    from aeroflutter.models.lb16.hopf import find_hopf_points
    from aeroflutter.solvers.bifurcation import locate_hopf

    print(f"benchmark: model B simplified, ours (compiled) against JAX {jax.__version__} ...",
          flush=True)
    model = LB16.from_spec(10, 0.3, 0.6, 20, kernel="compiled")
    jax_lb16.check_options(model.o)
    res = find_hopf_points(model, "simplified", (1.0, 5000.0), lyapunov=False, fast=True)
    fl = res.flutter
    s = tuple(int(v) for v in fl.switches)
    setup = LB16Hopf(model, "simplified")
    p_hopf = setup.p(fl.point.parameters)
    x_hopf = np.asarray(fl.point.x, float)

    # ours: the generated f_s with o and the switches as numbers, one kernel per output set
    xs, ps = ca.SX.sym("x", 16), ca.SX.sym("p", 29)
    out = model._rhs_simplified(x=xs, p=ps, o=model.o, s=ca.DM(s))
    f_s, J_s = out["f"], ca.densify(out["jac_f_x"])
    our_f = BufferedFunction(ca.Function("bench_lb16s_f", [xs, ps], [f_s]), "compiled")
    our_J = BufferedFunction(ca.Function("bench_lb16s_J", [xs, ps], [J_s]), "compiled")
    fj = kernels.kernel_function(ca.Function("bench_lb16s_fJ", [xs, ps], [f_s, J_s]), "compiled")
    compiled = all(kernels.is_compiled(f.fun) for f in (our_f, our_J)) and \
        kernels.is_compiled(fj)
    jf, jJ, jbatch = jax_lb16.functions(s)

    # agreement first (random states about the Hopf point, the switches frozen)
    rng = np.random.default_rng(0)
    worst = 0.0
    for _ in range(20):
        x = x_hopf + 0.01 * rng.standard_normal(16)
        x[[9, 11]] = np.abs(x[[9, 11]])
        for a, b in ((our_f(x, p_hopf)[0].ravel(), np.asarray(jf(x, p_hopf))),
                     (our_J(x, p_hopf)[0], np.asarray(jJ(x, p_hopf)))):
            worst = max(worst, float(np.abs(a - b).max() / max(1.0, np.abs(a).max())))
    results["vs_jax_check_max_rel_difference"] = worst
    if not worst <= JAX_CHECK_RTOL:
        raise RuntimeError(f"the JAX transcription differs from ours by {worst:.2e} > "
                           f"{JAX_CHECK_RTOL:g}: no JAX row timed")

    def turns(ours, theirs, k, rounds):
        """Best time per call of each side over ``rounds`` rounds of ``k`` calls, the two
        sides timed in turns (the machine's speed drifts: both see the same drift)."""
        best = [math.inf, math.inf]
        for _ in range(rounds):
            for j, fn in enumerate((ours, theirs)):
                best[j] = min(best[j], _best(lambda: [fn() for _ in range(k)], 1)[0] / k)
        return tuple(best)

    xj, pj = jax.device_put(x_hopf), jax.device_put(p_hopf)
    t = {"f": turns(lambda: our_f(x_hopf, p_hopf), lambda: jf(xj, pj).block_until_ready(),
                    2000, 10),
         "J": turns(lambda: our_J(x_hopf, p_hopf), lambda: jJ(xj, pj).block_until_ready(),
                    2000, 10)}
    # batched: ours through BatchedFunction (its route: the lanes kernel, aeroflutter.lanes,
    # W points per vector instruction into reused output buffers), one thread as JAX's CPU
    # vmap (XLA runs it in one thread); the same in 2 threads for the record, not in the JAX
    # ratios; and, for the record, CasADi's serial map over the compiled one-point kernel
    # (the route before the lanes kernel) and a plain fill of the output buffers (the floor
    # of writing 22 MB at 1e4 points). Each side gets its inputs in its own layout before the
    # timing (JAX: device_put; ours: Fortran order, each point's values contiguous)
    batch_rate, batch_rate_2 = 0.0, 0.0
    ours_1 = BatchedFunction(fj, "compiled")
    ours_2 = BatchedFunction(fj, "compiled", threads=2)
    results["fj_batch_route"] = ours_1.route
    for n, key in ((10_000, "1e4"), (100_000, "1e5")):
        X = x_hopf[:, None] + 0.01 * rng.standard_normal((16, n))
        X[[9, 11]] = np.abs(X[[9, 11]])
        P = np.repeat(p_hopf[:, None], n, axis=1)
        Xf, Pf = np.asfortranarray(X), np.asfortranarray(P)
        Xj, Pj = jax.device_put(X), jax.device_put(P)
        Fj, Jj = (np.asarray(a) for a in jbatch(Xj, Pj))
        k = n // 2
        for ours_map in (ours_1, ours_2):
            Fo, Jo = ours_map(Xf, Pf)
            dF = np.abs(Fo[:, k] - Fj[k]).max() / max(1.0, np.abs(Fo[:, k]).max())
            dJ = np.abs(Jo[:, 16 * k:16 * k + 16] - Jj[k]).max() / max(1.0,
                                                                        np.abs(Jj[k]).max())
            if not max(dF, dJ) <= JAX_CHECK_RTOL:
                raise RuntimeError(f"batched f + J differ from JAX by {max(dF, dJ):.2e}")
        casadi_map = _casadi_map(fj, n, Xf, Pf)
        if not all(np.array_equal(a, b) for a, b in zip(casadi_map(), ours_1(Xf, Pf))):
            raise RuntimeError("the lanes kernel differs from CasADi's map")
        Fo, Jo = ours_1(Xf, Pf)
        rounds = 20 if n <= 10_000 else 6
        t_o, t_j = turns(lambda: ours_1(Xf, Pf),
                         lambda: [a.block_until_ready() for a in jbatch(Xj, Pj)], 1, rounds)
        t_o2 = min(_best(lambda: ours_2(Xf, Pf), 1)[0] for _ in range(rounds))
        t_map = min(_best(casadi_map, 1)[0] for _ in range(rounds))
        t_fill = min(_best(lambda: (Fo.fill(0.0), Jo.fill(0.0)), 1)[0] for _ in range(rounds))
        t[f"batch_{key}"] = (t_o, t_j)
        results[f"ours_fj_batch_{key}_threads2_seconds"] = t_o2
        results[f"ours_fj_batch_{key}_casadi_map_seconds"] = t_map
        results[f"fj_batch_{key}_output_fill_seconds"] = t_fill
        batch_rate = max(batch_rate, n / t_o)
        batch_rate_2 = max(batch_rate_2, n / t_o2)

    # warm Hopf point from the detector's bracket: Newton from its lower end
    lo = fl.mu_bracket[0]
    vals = setup.merged(mu=lo)
    bp = setup.fixed_point(vals)
    problem = setup.problem(fl.switches)
    _F, A, _B = problem.linearisation(bp.x, vals)
    lam, V = np.linalg.eig(A)
    i = int(np.argmin(np.abs(lam - 1j * fl.omega)))
    v0, om0 = V[:, i] / np.linalg.norm(V[:, i]), float(lam[i].imag)
    c = np.concatenate([v0.real, v0.imag])
    y0 = np.concatenate([bp.x, v0.real, v0.imag, [om0], [lo]])
    p_lo = setup.p(vals)
    ours_hp = lambda: locate_hopf(problem, bp.x, vals, "mu", omega0=om0, v0=v0,  # noqa: E731
                                  eigenvalues=False, rates=False)
    solve = jax_lb16.hopf_newton(s)
    y0j, plj, cj = (jax.device_put(a) for a in (y0, p_lo, c))
    jax_hp = lambda: [a.block_until_ready() for a in solve(y0j, plj, cj)]  # noqa: E731
    hp, (yj, rj, itj) = ours_hp(), jax_hp()
    mu_rel = abs(float(yj[-1]) - hp["mu"]) / hp["mu"]
    if hp.status != "converged" or not float(rj) <= 1e-12 or not mu_rel <= 1e-10:
        raise RuntimeError(f"warm Hopf points disagree: ours {hp.status} mu {hp['mu']!r}, "
                           f"JAX residual {float(rj):.2e} mu {float(yj[-1])!r}")
    t_hp_o, t_hp_j = turns(ours_hp, jax_hp, 20, 10)
    t_hp_default = min(_best(lambda: locate_hopf(problem, bp.x, vals, "mu", omega0=om0, v0=v0),
                             20)[0] for _ in range(3))
    t["hopf_warm"] = (t_hp_o, t_hp_j)

    # cold: a fresh process each, start-up and every build included; ours with the kernel
    # cache as a user has it after the first run, and with an empty one (C compilation)
    data = {"s": list(s), "x": list(bp.x), "vals": vals, "omega": om0, "vr": list(v0.real),
            "vi": list(v0.imag), "y0": list(y0), "p": list(p_lo), "c": list(c)}
    arg = json.dumps(data)
    _wall(_COLD_OURS, [arg])            # the kernel cache holds what this needs
    cold_o = min(_wall(_COLD_OURS, [arg])[0] for _ in range(3))
    cold_j, got_j = min((_wall(_COLD_JAX, [arg, str(ROOT / "bench")]) for _ in range(3)),
                        key=lambda r: r[0])
    with tempfile.TemporaryDirectory() as tmp:
        cold_o_cc, got_o = _wall(_COLD_OURS, [arg], {kernels.ENV_CACHE: tmp})
    cold_o_vm, _g = _wall(_COLD_OURS, [arg], {kernels.ENV_KERNEL: "vm"})
    if abs(got_j["mu"] - got_o["mu"]) > 1e-10 * got_o["mu"]:
        raise RuntimeError("the cold Hopf points disagree")
    t["hopf_cold"] = (cold_o, cold_j)

    keys = {"f": "vs_jax_f_call", "J": "vs_jax_j_call", "batch_1e4": "vs_jax_fj_batch_1e4",
            "batch_1e5": "vs_jax_fj_batch_1e5", "hopf_warm": "vs_jax_hopf_point_warm",
            "hopf_cold": "vs_jax_cold_hopf"}
    for name, key in keys.items():
        ours, theirs = t[name]
        results[key] = theirs / ours
        results[key.replace("vs_jax_", "jax_") + "_seconds"] = theirs
        results[key.replace("vs_jax_", "ours_") + "_seconds"] = ours
    results["fj_batch_points_per_second"] = batch_rate
    results["fj_batch_points_per_second_threads2"] = batch_rate_2
    results["ours_hopf_point_warm_default_seconds"] = t_hp_default
    results["ours_cold_hopf_empty_kernel_cache_seconds"] = cold_o_cc
    results["ours_cold_hopf_vm_seconds"] = cold_o_vm
    results["vs_jax_cold_hopf_empty_kernel_cache"] = cold_j / cold_o_cc
    results["vs_jax_kernels_compiled"] = compiled
    # the warm Hopf point's Newton loop ran in the compiled driver (aeroflutter.newton_driver)
    results["vs_jax_hopf_newton_compiled"] = problem._aug_newton((problem.index("mu"),)) \
        is not None
    results["vs_jax_version"] = jax.__version__
    results["vs_jax_hopf_mu"] = hp["mu"]
    results["vs_jax_hopf_iterations"] = [hp.iterations, int(itj)]
    labels = {"f": "one f call", "J": "one Jacobian call", "batch_1e4": "f + J, 1e4 points",
              "batch_1e5": "f + J, 1e5 points", "hopf_warm": "Hopf point, warm",
              "hopf_cold": "Hopf point, cold process"}
    for name, label in labels.items():
        ours, theirs = t[name]
        unit, scale = ("us", 1e6) if ours < 1e-3 else ("ms", 1e3)
        print(f"vs JAX: {label:26s} ours {ours * scale:9.2f} {unit}, JAX {theirs * scale:9.2f} "
              f"{unit}: JAX/ours {theirs / ours:6.2f}x (target >= 2x: {theirs / ours >= 2})")
    print(f"vs JAX: f + J batched ({results['fj_batch_route']} route) {batch_rate:.3g} "
          f"points/s in one thread (target >= 1e6: {batch_rate >= 1e6}), {batch_rate_2:.3g} "
          f"in 2 threads; CasADi's map at 1e4 "
          f"{results['ours_fj_batch_1e4_casadi_map_seconds'] * 1e3:.2f} ms, a fill of the "
          f"outputs {results['fj_batch_1e4_output_fill_seconds'] * 1e3:.2f} ms; "
          f"agreement {worst:.1e}; "
          f"Hopf mu {hp['mu']:.12f} "
          f"({hp.iterations} vs {int(itj)} Newton steps, mu rel diff {mu_rel:.1e}; Newton "
          f"{'compiled' if results['vs_jax_hopf_newton_compiled'] else 'in Python'}); "
          f"cold with an empty kernel cache {cold_o_cc:.2f} s "
          f"(JAX/ours {cold_j / cold_o_cc:.2f}x), on the VM {cold_o_vm:.2f} s; "
          f"warm Hopf through locate_hopf's defaults (eigenvalues, rates) "
          f"{t_hp_default * 1e3:.2f} ms")


def _casadi_map(fun, n, *inputs):
    """``fun``'s serial CasADi map at n points through its buffer, reading the Fortran-ordered
    ``inputs`` in place into outputs of its own (the map shape, points side by side):
    BatchedFunction's "map" route, for the record."""
    m = fun.map(n, "serial")
    buf, ev = m.buffer()
    outs = [np.zeros((m.size1_out(i), m.size2_out(i)), order="F") for i in range(m.n_out())]
    for i, a in enumerate(inputs):
        buf.set_arg(i, memoryview(a.reshape(-1, order="F")))
    for i, o in enumerate(outs):
        buf.set_res(i, memoryview(o.reshape(-1, order="F")))

    def call():
        ev()            # the buffer `buf` (and the map) must outlive its evaluator
        return outs if buf is not None and m is not None else None
    return call


def _typed_pitchplunge(a, x, r2, mu, sigma):
    """The usual workflow: Theodorsen's lift and moment typed into numpy in the nondimensional
    variables (xi, theta), as D(p; U, C) = p^2 M + p C1 + K0 + (1 - C) terms."""
    M = np.array([[1 + 1 / mu, x - a / mu], [x - a / mu, r2 + (1 / 8 + a * a) / mu]])

    def D(p, U, C):
        Q = np.array([p, U + (0.5 - a) * p])            # Q = xi' + U theta + (1/2 - a) theta'
        lift = np.array([0.0, U * p / mu]) + 2 * U * C * Q / mu      # L/(m b omega^2)
        mom = (np.array([0.0, -U * (0.5 - a) * p / mu]) + 2 * U * (a + 0.5) * C * Q / mu)
        K = np.array([[sigma**2, 0.0], [0.0, r2]])
        return p * p * M + K + np.vstack([lift, -mom])
    return D


def determinant_pk(D, speeds, starts, tol=1e-11):
    """p-k by determinant iteration: for each mode and speed, the secant method on det D(p)
    with C(k) frozen, repeated until k = Im p/U is stationary."""
    from aeroflutter.solvers.flutter import theodorsen

    out = np.zeros((len(speeds), len(starts)), complex)
    guess = np.array(starts, complex)
    for i, U in enumerate(speeds):
        for j in range(len(starts)):
            p = guess[j]
            for _ in range(100):
                k = abs(p.imag) / U
                C = theodorsen(k)
                p0, p1 = p, p * (1 + 1e-6) + 1e-8
                f0, f1 = np.linalg.det(D(p0, U, C)), np.linalg.det(D(p1, U, C))
                for _ in range(60):
                    p2 = p1 - f1 * (p1 - p0) / (f1 - f0)
                    p0, f0, p1 = p1, f1, p2
                    f1 = np.linalg.det(D(p1, U, C))
                    if abs(p1 - p0) <= 1e-14 * (1 + abs(p1)):
                        break
                p = p1
                if abs(abs(p.imag) / U - k) <= tol * (1 + k):
                    break
            out[i, j] = p
        guess = out[i]
    return out


def bench_flutter(results):
    """p-k flutter of pitchplunge (Hodges-Pierce section) by the generated frequency-domain
    form against a hand-typed numpy determinant search on the same grid; the eigen route
    (Peters, 8 inflow states, the generic Hopf scan)."""
    from aeroflutter import System
    from aeroflutter.flutter import FlutterAnalysis

    print("benchmark: p-k flutter ...", flush=True)
    s = System("pitchplunge", preset="hodges-pierce")
    fa = FlutterAnalysis(s)
    fa.pk(0.5, 1.0, 3)  # build once
    t_ours, res = _best(lambda: fa.pk(0.05, 4.0, 161), 3)
    v = s.values
    D = _typed_pitchplunge(v["a"], v["x_theta"], v["r_theta"] ** 2, v["mu"], v["sigma"])
    speeds = np.linspace(0.05, 4.0, 161)
    w = np.sqrt(np.sort(np.linalg.eigvals(np.linalg.solve(
        np.array([[1, v["x_theta"]], [v["x_theta"], v["r_theta"] ** 2]]),
        np.diag([v["sigma"] ** 2, v["r_theta"] ** 2]))).real))
    t_det, P = _best(lambda: determinant_pk(D, speeds, 1j * w), 1)
    damp = -P.real
    j, i = next((j, i) for j in range(2) for i in range(len(speeds) - 1)
                if damp[i, j] > 0 >= damp[i + 1, j])
    U_det = speeds[i] + (speeds[i + 1] - speeds[i]) * damp[i, j] / (damp[i, j] - damp[i + 1, j])
    results["pk_flutter_seconds"] = t_ours
    results["pk_determinant_search_seconds"] = t_det
    results["pk_ratio_determinant_vs_ours"] = t_det / t_ours
    results["pk_flutter_speed"] = res.flutter[0].speed
    results["pk_determinant_flutter_speed"] = float(U_det)
    peters = System("pitchplunge", preset="hodges-pierce", options={"aero": "peters"})
    peters.scan("U", 0.5, 1.0, 5)
    t_eig, scan = _best(lambda: peters.scan("U", 0.05, 4.0, 161), 3)
    results["eig_peters8_flutter_seconds"] = t_eig
    results["eig_peters8_flutter_speed"] = next(e.value for e in scan.events if e.kind == "hopf")
    print(f"p-k flutter, 161 speeds        generated {t_ours * 1e3:.0f} ms, typed determinant "
          f"search {t_det * 1e3:.0f} ms: ratio {t_det / t_ours:.1f}x; U_F {res.flutter[0].speed:.9f}"
          f" vs {U_det:.6f} (grid interpolation)")
    print(f"eig route, Peters N = 8        Hopf scan {t_eig * 1e3:.0f} ms, U_F "
          f"{results['eig_peters8_flutter_speed']:.9f}")


def bench_lco(results):
    """Model B (simplified, switches frozen at the Hopf point, mu in [20.6, 22.1]): one branch
    of periodic orbits by collocation and pseudo-arclength (Floquet multipliers of every
    orbit), against brute-force time integration of the stable ones (free responses from
    the equilibrium kicked by the cycle's amplitude in theta, run in chunks of 20
    periods until the amplitude is settled to 1e-5).
    The ratio is per stable orbit: brute force finds no unstable ones, and misses stable ones
    whose basin the kick does not reach (counted in lco_brute_force_missed; near the fold of
    cycles the basin between the unstable and the stable cycle is thin)."""
    from aeroflutter import System
    from aeroflutter.solvers.bifurcation import (Collocation, continue_orbits, first_lyapunov,
                                                 orbit_from_trajectory, start_from_hopf)

    s = System("lb16", "simplified", preset="reference")
    ev = next(e for e in s.scan("mu", 20.6, 22.1, 41).events if e.kind == "hopf")
    problem = s._frozen_problem(ev, "mu")
    hp = s.hopf_point(ev, "mu")
    l1 = first_lyapunov(problem, hp)
    print("benchmark: limit cycles of model B by collocation ...", flush=True)
    t0 = time.perf_counter()
    disc = Collocation(problem, "mu", hp.parameters, intervals=40, degree=4)
    st = start_from_hopf(disc, problem, hp, l1, "mu")
    branch = continue_orbits(disc, st.u, st.mu, parameter="mu", bounds=(20.6, 22.1),
                             tangent=st.tangent, step=0.016, max_step=0.08, max_steps=200)
    t_coll = time.perf_counter() - t0
    n_o = len(s.model.options)
    frozen = System("lb16", "simplified", preset="reference", switches={
        row[0]: bool(v > 0.5) for row, v in zip(s.model.switches,
                                                s.frozen_data(ev.x, mu=ev.value)[n_o:])})
    stable = [o for o in branch.orbits if o.stable][::4]
    print(f"benchmark: {len(stable)} stable orbits by brute-force integration ...", flush=True)
    t0 = time.perf_counter()
    worst, found = 0.0, 0
    for o in stable:
        eq = frozen.equilibrium(mu=o.value)
        x = eq.x.copy()
        x[12] += o.amplitude[12]      # into the cycle's basin (the fixed point is stable too
        # between the Hopf point and the upper fold, an unstable cycle lies outside it near
        # the lower fold)
        amp_prev, amp = np.inf, np.nan
        for _ in range(40):          # chunks of 20 periods until the amplitude settles
            tr = frozen.simulate(x, 20 * o.period, n_out=4001, rtol=1e-10, atol=1e-12,
                                 mu=o.value)
            so = orbit_from_trajectory(tr.t, tr.x, state=12, rtol=1e-2)
            x = tr.x[-1]
            amp = so.amplitude
            if abs(amp - amp_prev) <= 1e-5 * amp:
                break
            amp_prev = amp
        diff = abs(amp - o.amplitude[12]) / o.amplitude[12]
        if diff <= 1e-2:
            worst = max(worst, diff)
            found += 1
    t_brute = time.perf_counter() - t0
    results["lco_collocation_seconds"] = t_coll
    results["lco_collocation_orbits"] = len(branch.orbits)
    results["lco_seconds_per_orbit"] = t_coll / len(branch.orbits)
    results["lco_brute_force_seconds_per_orbit"] = t_brute / len(stable)
    results["lco_ratio_brute_force_vs_collocation"] = (t_brute / len(stable)) / (
        t_coll / len(branch.orbits))
    results["lco_max_amplitude_rel_difference"] = worst
    results["lco_brute_force_missed"] = len(stable) - found
    print(f"  {len(branch.orbits)} orbits in {t_coll:.2f} s ({branch.status}); brute force "
          f"{t_brute / len(stable):.2f} s per stable orbit, amplitudes agree to {worst:.2g}; "
          f"{len(stable) - found} of {len(stable)} stable cycles missed by brute force (the "
          f"response settled elsewhere)")


def bench_lco_live(results, max_steps=46):
    """Model B (full system, live switches, reference case theta0 = 10 deg, M = 0.3,
    omega_bar = 0.6): one branch of about 50 periodic orbits by shooting (switch crossings
    as events, saltation-corrected Jacobians) and pseudo-arclength, from the settled motion
    of a free response at mu = 18.5 down through the two folds of cycles of the S to
    mu = 14 (the shooting time includes that start), against brute-force time integration of every
    fourth stable orbit (System.simulate, LSODA with the switches inside f, rtol 1e-10, from
    the fixed point kicked by the cycle's amplitude in theta, in chunks of 20 periods until
    the amplitude is settled to 1e-5; the shooting orbits are solved to 1e-9, so the ratio
    understates the gain at equal accuracy). The ratio is per stable orbit; brute force
    finds no unstable ones and misses stable ones whose basin the kick does not reach
    (lco_live_brute_force_missed)."""
    from aeroflutter.models.lb16.lco import (PARAMETER, discretisation, lb16_system,
                                             orbit_from_free_response)
    from aeroflutter.models.lb16.layout import X13
    from aeroflutter.models.lb16.model import LB16
    from aeroflutter.solvers.bifurcation import continue_orbits, orbit_from_trajectory

    print("benchmark: live limit cycles of model B by shooting (about 10 min) ...",
          flush=True)
    t0 = time.perf_counter()
    model = LB16.from_spec(10, 0.3, 0.6, 18.5)
    first = orbit_from_free_response(model, system="full", switches="live", check=False)
    sys_ = lb16_system(model, "full", "live")
    disc = discretisation(sys_, first.orbit.x0, first.period_S)
    u0 = np.concatenate([first.orbit.x0, [first.period_S]])
    branch = continue_orbits(disc, u0, 18.5, parameter=PARAMETER, bounds=(14.0, 20.5),
                             direction=-1.0, step=0.05, min_step=1e-3, max_step=0.25,
                             max_steps=max_steps)
    t_shoot = time.perf_counter() - t0
    stable = [o for o in branch.orbits if o.stable][::4]
    print(f"benchmark: {len(stable)} stable live orbits by brute-force integration ...",
          flush=True)
    t0 = time.perf_counter()
    worst, found = 0.0, 0
    for o in stable:
        s_mu = sys_.with_values(**{PARAMETER: o.value})
        x = np.array(LB16.from_spec(10, 0.3, 0.6, o.value).find_fixed_point().state, float)
        x[X13] += o.amplitude[X13]
        amp_prev, amp = np.inf, np.nan
        for _ in range(40):
            tr = s_mu.simulate(x, 20 * o.period, n_out=4001, rtol=1e-10, atol=1e-12)
            if tr.status != 0:
                break
            so = orbit_from_trajectory(tr.t, tr.x, state=X13, rtol=1e-2)
            x = tr.x[-1]
            amp = so.amplitude
            if abs(amp - amp_prev) <= 1e-5 * amp:
                break
            amp_prev = amp
        diff = abs(amp - o.amplitude[X13]) / o.amplitude[X13]
        if diff <= 1e-2:
            worst = max(worst, diff)
            found += 1
    t_brute = time.perf_counter() - t0
    n = len(branch.orbits)
    folds = [e.orbit.value for e in branch.events if e.kind == "fold"]
    results["lco_live_shooting_seconds"] = t_shoot
    results["lco_live_shooting_orbits"] = n
    results["lco_live_seconds_per_orbit"] = t_shoot / n
    results["lco_live_brute_force_seconds_per_orbit"] = t_brute / max(len(stable), 1)
    results["lco_live_ratio_brute_force_vs_shooting"] = (t_brute / max(len(stable), 1)) / (
        t_shoot / n)
    results["lco_live_max_amplitude_rel_difference"] = worst
    results["lco_live_brute_force_missed"] = len(stable) - found
    results["lco_live_folds_mu"] = folds
    print(f"  {n} live orbits in {t_shoot:.1f} s ({branch.status}; folds at mu = "
          f"{', '.join(f'{v:.6f}' for v in folds)}); brute force "
          f"{t_brute / max(len(stable), 1):.1f} s per stable orbit, amplitudes agree to "
          f"{worst:.2g}; {len(stable) - found} of {len(stable)} missed by brute force")


def main(argv=None):
    from scale import run_isolated    # bench/ is the script's directory
    parser = argparse.ArgumentParser()
    parser.add_argument("--out", type=Path, default=ROOT / "build" / "bench.json")
    parser.add_argument("--only", choices=("hopf", "flutter", "lco", "lco-live", "jax",
                                           "scale"),
                        default=None,
                        help="run one group only (merged into --out as usual)")
    parser.add_argument("--scale-size", choices=("small", "medium", "full"), default="small",
                        help="size of the scale group: small (a 40 x 40 region map, 120 "
                             "uncertainty samples), medium (100 x 100, 10^3) or full "
                             "(200 x 200, 10^4, one round: 12 to 30 min on 2 cores)")
    args = parser.parse_args(argv)
    blas = {"bench_openblas_threads": os.environ["OPENBLAS_NUM_THREADS"]}
    if args.only:
        results = {}
        {"hopf": bench_hopf, "flutter": bench_flutter, "lco": bench_lco,
         "lco-live": bench_lco_live, "jax": bench_jax,
         "scale": lambda r: run_isolated(r, args.scale_size)}[args.only](results)
        args.out.parent.mkdir(parents=True, exist_ok=True)
        existing = json.loads(args.out.read_text()) if args.out.exists() else {}
        existing.update(results, **blas)
        outfiles.write_text(args.out, jsonout.dumps(existing, sort_keys=True) + "\n")
        print(f"written to {args.out}")
        return 0
    from aeroflutter import ThreeDof, ThreeDofParameters

    results = {}
    print("benchmark: make derive ...", flush=True)
    results["derive_seconds"] = bench_derive()
    print("benchmark: import and load ...", flush=True)
    results["load_seconds"] = bench_load()
    params = ThreeDofParameters.preset("seed-baseline")
    model = ThreeDof(params)
    speeds = np.linspace(0.0, 100.0, 10001)
    model.state_matrices(speeds[:2])  # build the mapped function once

    def generated():
        return np.linalg.eigvals(model.state_matrices(speeds))

    def plain():
        p = params.vector()
        return np.array([np.linalg.eigvals(numpy_state_matrix(p, v)) for v in speeds])

    print("benchmark: eigenvalue sweep of 10001 speeds ...", flush=True)
    t_gen, lam_gen = _best(generated, 5)
    t_np, lam_np = _best(plain, 3)
    from scipy.optimize import linear_sum_assignment

    worst = 0.0
    for a, b in zip(lam_gen, lam_np):  # match eigenvalue sets speed by speed
        cost = np.abs(a[:, None] - b[None, :])
        rows, cols = linear_sum_assignment(cost)
        worst = max(worst, cost[rows, cols].max())
    # near a coalescence eigenvalues are sensitive like sqrt(eps), hence 1e-6 relative
    same = worst <= 1e-6 * np.abs(lam_np).max()
    results["eig_sweep_seconds"] = t_gen
    results["eig_sweep_numpy_seconds"] = t_np
    results["eig_sweep_ratio_vs_numpy"] = t_np / t_gen
    results["eig_sweep_max_abs_difference"] = worst
    print("benchmark: boundary search ...", flush=True)
    t_bnd, res = _best(lambda: model.boundaries(0.0, 100.0), 20)
    t_grid, v_grid = _best(lambda: grid_bisection_first_instability(model), 2)
    results["boundaries_seconds"] = t_bnd
    results["boundaries_grid_bisection_seconds"] = t_grid
    results["boundaries_ratio_vs_grid_bisection"] = t_grid / t_bnd
    bench_lb16(results)
    bench_hopf(results)
    bench_flutter(results)
    bench_lco(results)
    bench_lco_live(results)
    bench_jax(results)
    same = run_isolated(results, args.scale_size) and same
    args.out.parent.mkdir(parents=True, exist_ok=True)
    existing = json.loads(args.out.read_text()) if args.out.exists() else {}
    existing.update(results, **blas)
    outfiles.write_text(args.out, jsonout.dumps(existing, sort_keys=True) + "\n")
    print(f"make derive                    {results['derive_seconds']:.2f} s")
    print(f"import + load generated        {results['load_seconds']:.3f} s "
          f"(derive/load = {results['derive_seconds'] / results['load_seconds']:.0f}x)")
    print(f"eigen sweep, 10001 speeds      generated {t_gen * 1e3:.1f} ms, numpy loop "
          f"{t_np * 1e3:.1f} ms: ratio numpy/generated = {t_np / t_gen:.1f}x "
          f"(eigenvalues agree to {worst:.1e} 1/s: {same})")
    first = res.first_instability.speed
    print(f"boundaries 0..100 m/s          exact {t_bnd * 1e3:.2f} ms ({len(res.events)} events), "
          f"grid+bisection {t_grid * 1e3:.1f} ms (first only): ratio {t_grid / t_bnd:.0f}x; "
          f"first instability {first:.9f} vs {v_grid:.9f} m/s")
    print(f"lb16 fixed point + stability   {results['lb16_fixed_point_stability_seconds'] * 1e3:.1f}"
          " ms")
    print(f"lb16 Jacobian 16x16            AD {results['lb16_jacobian_ad_seconds'] * 1e6:.0f} us, "
          f"central differences {results['lb16_jacobian_fd_seconds'] * 1e6:.0f} us: ratio "
          f"{results['lb16_jacobian_ratio_fd_vs_ad']:.1f}x; FD max relative error "
          f"{results['lb16_jacobian_fd_max_rel_error']:.1e}")
    print(f"lb16 free response, 200 S      CVODES {results['lb16_free_cvodes_seconds'] * 1e3:.1f}"
          f" ms, scipy RK45 {results['lb16_free_rk45_seconds'] * 1e3:.0f} ms: ratio "
          f"{results['lb16_free_ratio_rk45_vs_cvodes']:.0f}x")
    print(f"lb16 forced cycle (k = 0.1)    {results['lb16_forced_case_seconds']:.2f} s per case")
    print(f"written to {args.out}")
    if not same:
        print("benchmark FAILED: the generated and hand-typed sweeps disagree", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
