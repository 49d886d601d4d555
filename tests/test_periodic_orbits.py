"""Periodic orbits (collocation, continuation, Floquet multipliers, events) on systems with
known orbits: the Hopf normal form (super- and subcritical, with a quintic term that gives a
fold of cycles in closed form), van der Pol (published and brute-force periods, Liouville's
formula for the multiplier), an isola, a saddle-node on the cycle (period diverging), a
coarse mesh, Rossler's first period doubling (checked by the variational equations), a
linear field (degenerate Hopf start), and a synthetic discretisation with prescribed
multipliers (the engine is generic: period doubling, Neimark-Sacker and a fold located
where they are in closed form)."""
from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest
from scipy.integrate import simpson, solve_ivp

from aeroflutter.solvers.bifurcation import HopfProblem, first_lyapunov, locate_hopf
from aeroflutter.solvers.bifurcation.periodic import (Collocation, PeriodicDiscretisation,
                                                      orbit_from_trajectory)
from aeroflutter.solvers.bifurcation.periodic_continuation import (continue_orbits,
                                                                   correct_orbit)
from aeroflutter.solvers.bifurcation.periodic_start import start_from_hopf

OMEGA = 1.5


def normal_form(a, e):
    """w' = (mu + i omega) w + a w |w|^2 + e w |w|^4 in w = x1 + i x2: circles of radius r
    with mu + a r^2 + e r^4 = 0, period 2 pi / omega, non-trivial multiplier
    exp(T r d/dr(a r^2 + e r^4)) = exp(T (2 a r^2 + 4 e r^4))."""
    x, mu = ca.SX.sym("x", 2), ca.SX.sym("mu")
    r2 = x[0] ** 2 + x[1] ** 2
    g = a * r2 + e * r2 ** 2
    F = ca.vertcat(mu * x[0] - OMEGA * x[1] + g * x[0], OMEGA * x[0] + mu * x[1] + g * x[1])
    return HopfProblem(x, [mu], F)


def hopf_branch(problem, bounds=(-1.0, 1.0), intervals=20):
    hp = locate_hopf(problem, [0.0, 0.0], {"mu": 0.1}, "mu")
    l1 = first_lyapunov(problem, hp)
    disc = Collocation(problem, "mu", {"mu": 0.0}, intervals=intervals, degree=4)
    start = start_from_hopf(disc, problem, hp, l1, "mu")
    assert start.status == "converged", start.message
    branch = continue_orbits(disc, start.u, start.mu, parameter="mu", bounds=bounds,
                             tangent=start.tangent, step=0.05, max_step=0.2)
    return disc, start, branch


@pytest.mark.parametrize("a", [-1.0, 1.0])
def test_normal_form_branch_radius_period_multiplier(a):
    """Super- (a = -1: orbits for mu > 0, stable) and subcritical (a = 1: mu < 0, unstable)
    branches from the Hopf point at mu = 0 end on the bound. Radius sqrt(-mu/a) to 1e-6
    relative at every node (degree-4 interpolation of a circle on 20 intervals: the
    measured error is 5.5e-8, O(h^5)); period 2 pi/omega to 1e-10 (measured 4e-12: the
    angular speed is exactly omega); multiplier exp(2 a r^2 T) to 1e-7 (measured 1.4e-8)."""
    disc, start, branch = hopf_branch(normal_form(a, 0.0))
    assert start.side == (1 if a < 0 else -1)
    assert branch.status == "bound"
    assert branch.orbits[-1].value == pytest.approx(-a, abs=1e-12)
    assert len(branch.orbits) >= 5
    for o in branch.orbits:
        assert o.value * a < 0
        r = np.sqrt((disc_states(o) ** 2).sum(axis=1))
        np.testing.assert_allclose(r, math.sqrt(-o.value / a), rtol=1e-6)
        assert o.period == pytest.approx(2 * math.pi / OMEGA, rel=1e-10)
        assert o.trivial_error < 1e-8
        assert abs(o.nontrivial[0] - math.exp(2 * a * r[0] ** 2 * o.period)) < 1e-7 * max(
            1.0, math.exp(2 * a * r[0] ** 2 * o.period))
        assert o.stable == (a < 0)
        assert o.residual <= 1e-9
    assert [e.kind for e in branch.events] == ["bound"]


def disc_states(orbit):
    """The orbit's values at the collocation nodes (u without T)."""
    return orbit.u[:-1].reshape(-1, 2)


def test_normal_form_fold_of_cycles():
    """a = 1, e = -1: the unstable small orbits from mu = 0 (r^2 = (1 - sqrt(1 + 4 mu))/2)
    turn at the fold of cycles mu = -1/4, r^2 = 1/2, into the stable large ones
    (r^2 = (1 + sqrt(1 + 4 mu))/2), continued to mu = 1. The fold is located to 1e-9 in mu
    (the Illinois iteration stops at |t_mu| <= 1e-8, and mu - mu_fold is quadratic in the
    arclength there: measured 5e-12) and to 1e-6 in r^2."""
    disc, _start, branch = hopf_branch(normal_form(1.0, -1.0))
    assert branch.status == "bound"
    folds = [e for e in branch.events if e.kind == "fold"]
    assert len(folds) == 1 and folds[0].status == "located"
    fold = folds[0].orbit
    assert fold.value == pytest.approx(-0.25, abs=1e-9)
    r2 = (disc_states(fold) ** 2).sum(axis=1)
    np.testing.assert_allclose(r2, 0.5, rtol=1e-6)
    k = folds[0].index
    for i, o in enumerate(branch.orbits):
        r2 = float((disc_states(o)[0] ** 2).sum())
        s = math.sqrt(max(1 + 4 * o.value, 0.0))
        expected = (1 - s) / 2 if i < k else (1 + s) / 2
        if i != k:
            assert r2 == pytest.approx(expected, rel=1e-6)
            expo = o.period * (2 * r2 - 4 * r2 ** 2)
            assert o.stable == (i > k)
            assert abs(o.nontrivial[0] - math.exp(expo)) < 1e-7 * max(1.0, math.exp(expo))


def vdp():
    x, mu = ca.SX.sym("x", 2), ca.SX.sym("mu")
    return HopfProblem(x, [mu], ca.vertcat(x[1], mu * (1 - x[0] ** 2) * x[1] - x[0]))


def vdp_period(mu):
    """Brute force: the time between successive maxima of x1 (x2 = 0 downwards), DOP853 at
    rtol 1e-12 after 200 time units of settling."""
    ev = lambda t, y: y[1]
    ev.direction = -1
    sol = solve_ivp(lambda t, y: [y[1], mu * (1 - y[0] ** 2) * y[1] - y[0]], (0, 200),
                    [2.0, 0.0], rtol=1e-12, atol=1e-12, events=ev, method="DOP853")
    return float(np.diff(sol.t_events[0])[-3:].mean())


def test_van_der_pol_from_a_simulation():
    """The settled motion of a free response at mu = 1 becomes the starting orbit; continued
    to mu = 3 with mesh equidistribution. Period at mu = 1: 6.6633 (the classical value,
    e.g. Strogatz, Nonlinear Dynamics and Chaos, sec. 7.5) and, at mu = 1, 2, 3 (located on
    the bound or by a fixed-mu correction), the brute-force period to 1e-8 relative (the
    collocation error at 40 intervals of degree 4 is about 1e-10 here). The non-trivial
    multiplier is exp(int div f dt) = exp(int mu (1 - x1^2) dt) (Liouville, with the trivial
    one = 1) to 1e-6 relative (Simpson's rule on the sampled profile, 8 points per interval)."""
    problem = vdp()
    sol = solve_ivp(lambda t, y: [y[1], (1 - y[0] ** 2) * y[1] - y[0]], (0, 60), [0.1, 0.0],
                    rtol=1e-10, atol=1e-12, max_step=0.05)
    settled = orbit_from_trajectory(sol.t, sol.y.T)
    assert settled.status == "periodic", settled.message
    assert settled.period == pytest.approx(6.6633, abs=1e-4)
    disc = Collocation(problem, "mu", {"mu": 1.0}, intervals=40, degree=4)
    c = correct_orbit(disc, disc.initial_guess(settled.t, settled.x), 1.0)
    u, status, msg = c.u, c.status, c.message
    assert status == "converged", msg
    assert disc.period(u) == pytest.approx(6.6633, abs=5e-5)
    assert disc.period(u) == pytest.approx(vdp_period(1.0), rel=1e-8)
    branch = continue_orbits(disc, u, 1.0, parameter="mu", bounds=(0.5, 3.0), step=0.1,
                             max_step=0.5)
    assert branch.status == "bound"
    end = branch.orbits[-1]
    assert end.value == pytest.approx(3.0, abs=1e-12)
    assert end.period == pytest.approx(vdp_period(3.0), rel=1e-8)
    for o in branch.orbits:
        assert o.stable and o.trivial_error < 1e-5
        liouville = math.exp(simpson(o.value * (1 - o.x[:, 0] ** 2), x=o.t))
        assert o.nontrivial[0] == pytest.approx(liouville, rel=1e-6, abs=1e-12)
    # an orbit in the middle, corrected at mu = 2 from its neighbour
    near = min(branch.orbits, key=lambda o: abs(o.value - 2.0))
    c = correct_orbit(disc, disc.initial_guess(near.t, near.x), 2.0)
    u2, status, msg = c.u, c.status, c.message
    assert status == "converged", msg
    assert disc.period(u2) == pytest.approx(vdp_period(2.0), rel=1e-8)


def test_settled_motion_statuses():
    t = np.linspace(0, 10, 500)
    assert orbit_from_trajectory(t, np.exp(-t)[:, None] * 1e-12).status == "equilibrium"
    grow = np.column_stack([np.exp(0.3 * t) * np.sin(5 * t)])
    assert orbit_from_trajectory(t, grow).status == "not-settled"


def test_linear_field_is_a_degenerate_hopf_start():
    """x' = mu x - y, y' = x + mu y: a Hopf point at mu = 0 with l1 = 0, whose orbits (every
    circle at mu = 0) are no isolated branch: the start says so, with no orbit."""
    x, mu = ca.SX.sym("x", 2), ca.SX.sym("mu")
    problem = HopfProblem(x, [mu], ca.vertcat(mu * x[0] - x[1], x[0] + mu * x[1]))
    hp = locate_hopf(problem, [0.0, 0.0], {"mu": 0.1}, "mu")
    l1 = first_lyapunov(problem, hp)
    disc = Collocation(problem, "mu", {"mu": 0.0}, intervals=10, degree=3)
    start = start_from_hopf(disc, problem, hp, l1, "mu")
    assert start.status == "degenerate-hopf" and start.u is None
    assert "linear" in start.message


class Prescribed:
    """A synthetic discretisation (dense Jacobian) with closed-form branch and multipliers:
    u = (s, T), r = (s^2 + mu - 1, T - 2 - s), so the branch s = +-sqrt(1 - mu) has a fold at
    mu = 1 (s = 0); multipliers (1, -0.5 + s, (0.4 + 0.5 (s + 1)) exp(+-i), 1.3 - s): a
    period doubling where -0.5 + s = -1 (s = -0.5, mu = 0.75), a Neimark-Sacker where
    0.4 + 0.5 (s + 1) = 1 (s = 0.2, mu = 0.96) and a real multiplier through +1 away from the
    fold (s = 0.3, mu = 0.91: a branch point of cycles, bracketed)."""

    size, n = 2, 5

    def residual(self, u, mu):
        s, T = u
        return (np.array([s * s + mu - 1, T - 2 - s]), np.array([[2 * s, 0.0], [-1.0, 1.0]]),
                np.array([1.0, 0.0]))

    def period(self, u):
        return float(u[1])

    def profile(self, u, mu):
        t = np.linspace(0, u[1], 9)
        return t, np.column_stack([u[0] * np.cos(t), np.sin(t)] + [np.zeros_like(t)] * 3)

    def multipliers(self, u, mu):
        s = u[0]
        rad = 0.4 + 0.5 * (s + 1)
        return np.array([1.0, -0.5 + s, rad * np.exp(1j), rad * np.exp(-1j), 1.3 - s])

    def accept(self, u, mu):
        pass


def test_engine_is_generic_and_locates_fold_pd_ns():
    """From s = -0.9 (mu = 0.19) upwards: period doubling at mu = 0.75, the fold at mu = 1,
    then Neimark-Sacker at mu = 0.96 on the upper half, located to 1e-7 in mu (test
    functions zero to 1e-8; mu is smooth in the arclength with slope <= 1)."""
    d = Prescribed()
    assert all(hasattr(d, k) for k in PeriodicDiscretisation.__annotations__)
    s0 = -0.9
    branch = continue_orbits(d, np.array([s0, 2 + s0]), 1 - s0 * s0, bounds=(0.0, 2.0),
                             direction=1.0, step=0.05, max_step=0.1, max_steps=100)
    kinds = [(e.kind, e.status) for e in branch.events]
    assert kinds[:4] == [("period-doubling", "located"), ("fold", "located"),
                         ("neimark-sacker", "located"), ("branch-point", "bracketed")], kinds
    pd, fold, ns, bp = branch.events[:4]
    assert pd.orbit.value == pytest.approx(0.75, abs=1e-7)
    assert fold.orbit.value == pytest.approx(1.0, abs=1e-7)
    assert ns.orbit.value == pytest.approx(0.96, abs=1e-7)
    before = branch.orbits[bp.index - 1]
    assert before.value > 0.91 > bp.orbit.value       # the bracket holds mu = 0.91
    assert branch.status == "bound"


def test_collocation_jacobian_equals_central_differences():
    """The assembled Jacobian (chain rule on the CasADi derivatives of f at the collocation
    points) against central differences of the residual, on a remeshed (non-uniform) mesh
    at a perturbed orbit: agreement to 1e-7 of the largest entry (the step 1e-6 gives an
    O(h^2) truncation of ~1e-12 and a rounding error of ~1e-10 relative)."""
    problem = vdp()
    disc = Collocation(problem, "mu", {"mu": 1.5}, intervals=8, degree=3)
    tau = np.linspace(0, 1, 200)
    u = disc.initial_guess(7 * tau, np.column_stack([2 * np.cos(2 * math.pi * tau),
                                                     -np.sin(2 * math.pi * tau)]))
    (u,) = disc.remesh(u)
    assert np.ptp(np.diff(disc.mesh)) > 0.01          # non-uniform
    rng = np.random.default_rng(1)
    u = u + 0.01 * rng.standard_normal(u.size)
    r, Ju, Jmu = disc.residual(u, 1.5)
    J = np.column_stack([Ju.toarray(), Jmu])
    y = np.concatenate([u, [1.5]])
    fd = np.zeros_like(J)
    for k in range(y.size):
        e = np.zeros(y.size)
        e[k] = 1e-6
        rp, _a, _b = disc.residual((y + e)[:-1], (y + e)[-1])
        rm, _a, _b = disc.residual((y - e)[:-1], (y - e)[-1])
        fd[:, k] = (rp - rm) / 2e-6
    assert np.abs(J - fd).max() <= 1e-7 * np.abs(J).max()


def test_isola_closes():
    """r' = r (0.04 - mu^2 - (r^2 - 1)^2) (with rotation omega): orbits r^2 = 1 +- sqrt(0.04
    - mu^2) for |mu| < 0.2, an isola not connected to any Hopf point, with folds of cycles at
    mu = +-0.2 (r^2 = 1). From the outer orbit at mu = 0 (r^2 = 1.2) the branch passes both
    folds (located to 1e-9) and closes on its start."""
    x, mu = ca.SX.sym("x", 2), ca.SX.sym("mu")
    r2 = x[0] ** 2 + x[1] ** 2
    g = 0.04 - mu ** 2 - (r2 - 1) ** 2
    problem = HopfProblem(x, [mu], ca.vertcat(g * x[0] - OMEGA * x[1], OMEGA * x[0] + g * x[1]))
    disc = Collocation(problem, "mu", {"mu": 0.0}, intervals=20, degree=4)
    t = np.linspace(0, 2 * math.pi / OMEGA, 100)
    R = math.sqrt(1.2)
    u = disc.initial_guess(t, np.column_stack([R * np.cos(OMEGA * t), R * np.sin(OMEGA * t)]))
    c = correct_orbit(disc, u, 0.0)
    u, status, msg = c.u, c.status, c.message
    assert status == "converged", msg
    branch = continue_orbits(disc, u, 0.0, bounds=(-1, 1), step=0.02, max_step=0.05,
                             max_steps=200)
    assert branch.status == "closed", branch.message
    folds = sorted(e.orbit.value for e in branch.events if e.kind == "fold")
    assert len(folds) == 2
    assert folds[0] == pytest.approx(-0.2, abs=1e-9) and folds[1] == pytest.approx(0.2, abs=1e-9)
    for o in branch.orbits:
        rr = float((disc_states(o)[0] ** 2).sum())
        assert (rr - 1) ** 2 + o.value ** 2 == pytest.approx(0.04, abs=1e-7)
        assert o.stable == (rr > 1) or abs(rr - 1) < 1e-3


def snic():
    """x' = x (1 - r^2) - y (mu - y), y' = y (1 - r^2) + x (mu - y): on the attracting unit
    circle theta' = mu - sin(theta), so for mu > 1 the orbit has period 2 pi / sqrt(mu^2 - 1)
    and transverse multiplier exp(-2 T) (d(r^2)/dt = 2 r^2 (1 - r^2)); at mu = 1 a
    saddle-node on the circle: the period diverges."""
    x, mu = ca.SX.sym("x", 2), ca.SX.sym("mu")
    r2 = x[0] ** 2 + x[1] ** 2
    return HopfProblem(x, [mu], ca.vertcat(x[0] * (1 - r2) - x[1] * (mu - x[1]),
                                           x[1] * (1 - r2) + x[0] * (mu - x[1])))


def test_period_diverging_at_a_saddle_node_on_the_cycle():
    """From mu = 2 downwards the period follows 2 pi / sqrt(mu^2 - 1) to 1e-8 relative (the
    remeshed collocation resolves the bottleneck: measured 5e-9 at T = 72) until it passes
    20 T0 near mu = 1.0037: status "period-diverging"."""
    problem = snic()
    disc = Collocation(problem, "mu", {"mu": 2.0}, intervals=40, degree=4)
    T = 2 * math.pi / math.sqrt(3)
    t = np.linspace(0, T, 400)
    th = solve_ivp(lambda _t, y: [2 - math.sin(y[0])], (0, T), [0.0], t_eval=t,
                   rtol=1e-12, atol=1e-12).y[0]
    c = correct_orbit(disc, disc.initial_guess(t, np.column_stack(
        [np.cos(th), np.sin(th)])), 2.0)
    u, status, msg = c.u, c.status, c.message
    assert status == "converged", msg
    branch = continue_orbits(disc, u, 2.0, bounds=(0.5, 3.0), direction=-1.0, step=0.05,
                             max_step=0.2, max_steps=300)
    assert branch.status == "period-diverging", branch.message
    assert branch.orbits[-1].period > 20 * T and 1.0 < branch.orbits[-1].value < 1.005
    for o in branch.orbits:
        assert o.period == pytest.approx(2 * math.pi / math.sqrt(o.value ** 2 - 1), rel=1e-8)
        assert o.stable
        assert abs(o.nontrivial[0] - math.exp(-2 * o.period)) < 1e-8


def test_mesh_too_coarse():
    """Van der Pol at mu = 1 on 4 intervals of degree 2: Newton converges, but the
    collocation error estimate (0.12 measured; 1.3e-4 on 40 intervals of degree 4) is far
    above 1e-3 even after remeshing, and the branch ends with that status and a message that
    asks for more intervals."""
    problem = vdp()
    sol = solve_ivp(lambda t, y: [y[1], (1 - y[0] ** 2) * y[1] - y[0]], (0, 80),
                    [0.1, 0.0], rtol=1e-10, atol=1e-12, max_step=0.05)
    settled = orbit_from_trajectory(sol.t, sol.y.T)
    disc = Collocation(problem, "mu", {"mu": 1.0}, intervals=4, degree=2)
    c = correct_orbit(disc, disc.initial_guess(settled.t, settled.x), 1.0)
    u, status, msg = c.u, c.status, c.message
    assert status == "converged", msg
    assert disc.error_estimate(u, 1.0) > 1e-2
    branch = continue_orbits(disc, u, 1.0, bounds=(0.5, 2.0), step=0.05)
    assert branch.status == "mesh-too-coarse" and "mesh intervals" in branch.message


def test_period_doubling_of_the_rossler_orbit():
    """Rossler (a = b = 0.2): the period-1 orbit of c = 2.5 (from a settled simulation),
    continued in c, has its first period doubling near c = 2.83 (the start of the classical
    cascade). Located by the collocation multipliers, then checked independently: the
    monodromy matrix of the variational equations integrated by DOP853 at rtol 1e-12 along
    the located orbit has a multiplier -1 to 1e-6 (measured 3e-9; the location stops at
    |1 + mu_r| <= 1e-8), and the orbit closes to 1e-7 after one period."""
    a = b = 0.2
    x, c = ca.SX.sym("x", 3), ca.SX.sym("c")
    problem = HopfProblem(x, [c], ca.vertcat(-x[1] - x[2], x[0] + a * x[1],
                                             b + x[2] * (x[0] - c)))

    def f(_t, y, cc):
        return [-y[1] - y[2], y[0] + a * y[1], b + y[2] * (y[0] - cc)]

    sol = solve_ivp(f, (0, 400), [1.0, 1.0, 0.0], args=(2.5,), rtol=1e-10, atol=1e-12,
                    max_step=0.05)
    settled = orbit_from_trajectory(sol.t, sol.y.T)
    assert settled.status == "periodic", settled.message
    disc = Collocation(problem, "c", {"c": 2.5}, intervals=40, degree=4)
    c = correct_orbit(disc, disc.initial_guess(settled.t, settled.x), 2.5)
    u, status, msg = c.u, c.status, c.message
    assert status == "converged", msg
    branch = continue_orbits(disc, u, 2.5, parameter="c", bounds=(2.5, 3.2), step=0.05,
                             max_step=0.1)
    pds = [e for e in branch.events if e.kind == "period-doubling"]
    assert len(pds) == 1 and pds[0].status == "located"
    pd = pds[0].orbit
    assert 2.82 < pd.value < 2.84
    k = pds[0].index
    assert all(o.stable for o in branch.orbits[:k]) and not branch.orbits[-1].stable
    cc = pd.value

    def var(t, z):
        y, Phi = z[:3], z[3:].reshape(3, 3)
        A = np.array([[0.0, -1.0, -1.0], [1.0, a, 0.0], [y[2], 0.0, y[0] - cc]])
        return np.concatenate([f(t, y, cc), (A @ Phi).ravel()])

    z = solve_ivp(var, (0, pd.period), np.concatenate([pd.x[0], np.eye(3).ravel()]),
                  rtol=1e-12, atol=1e-12, method="DOP853").y[:, -1]
    assert np.abs(z[:3] - pd.x[0]).max() < 1e-7
    mult = np.linalg.eigvals(z[3:].reshape(3, 3))
    assert np.min(np.abs(mult + 1)) < 1e-6


class _Scalar:
    """A two-unknown 'discretisation' u = (x, T) with r = (g(x), T - 2), for the corrector's
    edge cases; it records the orbits it accepts."""

    size, n = 2, 1

    def __init__(self, g, dg):
        self.g, self.dg, self.accepted = g, dg, []

    def residual(self, u, mu):
        x, T = u
        return (np.array([self.g(x), T - 2.0]), np.array([[self.dg(x), 0.0], [0.0, 1.0]]),
                np.zeros(2))

    def accept(self, u, mu):
        self.accepted.append(np.array(u))


def test_correct_orbit_backtracks_and_reports_failures():
    """Newton on atan(x) = 0 from x = 3 overshoots (the full step lands at -9.5, where
    |atan| is larger): the corrector halves the step until max |r| decreases, converges
    quadratically from there and makes the orbit the phase reference (``accept``, once).
    A non-finite residual is "not-converged", a singular Jacobian "singular" (the step is
    never taken), and neither is accepted."""
    d = _Scalar(math.atan, lambda x: 1 / (1 + x * x))
    c = correct_orbit(d, [3.0, 2.5], 0.0)
    assert c.converged and abs(c.u[0]) < 1e-10 and c.u[1] == 2.0, c.message
    assert all(b < a for a, b in zip(c.history, c.history[1:]))
    assert abs(3.0 - math.atan(3.0) * 10) > 9      # the undamped step overshoots
    assert len(d.accepted) == 1 and np.array_equal(d.accepted[0], c.u)
    nan = _Scalar(lambda x: math.nan, lambda x: 1.0)
    c = correct_orbit(nan, [0.0, 2.0], 0.0)
    assert c.status == "not-converged" and "non-finite" in c.message and not nan.accepted
    flat = _Scalar(lambda x: 1.0 + 0 * x, lambda x: 1e-17)   # pivot below 1e-14 of the largest
    c = correct_orbit(flat, [0.0, 2.0], 0.0)
    assert c.status == "singular" and c.iterations == 0 and not flat.accepted


def test_tangent_reuses_the_correctors_jacobian():
    """After a converged corrector the tangent at its point uses the Jacobian the corrector
    evaluated there (no further residual call) and equals, bit for bit, the tangent from a
    fresh evaluation (the phase reference is the same in between)."""
    from aeroflutter.solvers.bifurcation.periodic_continuation import _Engine
    problem = vdp()
    sol = solve_ivp(lambda t, y: [y[1], (1 - y[0] ** 2) * y[1] - y[0]], (0, 60), [0.1, 0.0],
                    rtol=1e-10, atol=1e-12, max_step=0.05)
    settled = orbit_from_trajectory(sol.t, sol.y.T)
    disc = Collocation(problem, "mu", {"mu": 1.0}, intervals=20, degree=4)
    eng = _Engine(disc, "mu", (-math.inf, math.inf), 1e-9, 8)
    y0 = np.concatenate([disc.initial_guess(settled.t, settled.x), [1.0]])
    row = np.zeros(disc.size + 1)
    row[-1] = 1.0
    out, msg = eng.correct(y0, row, 1.0)
    assert out is not None, msg
    calls = []
    residual = disc.residual
    disc.residual = lambda u, mu: calls.append(mu) or residual(u, mu)
    t_prev = row.copy()
    t1 = eng.tangent(out[0], t_prev)
    assert calls == []
    eng.jacobian = None
    t2 = eng.tangent(out[0], t_prev)
    assert len(calls) == 1 and np.array_equal(t1, t2)
