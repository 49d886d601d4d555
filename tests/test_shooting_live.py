"""Shooting with event-located switches and saltation matrices
(``aeroflutter.solvers.bifurcation.shooting`` and ``.shooting_orbits``).

(a) A planar piecewise-smooth system with a closed-form orbit and multipliers.
(b) Model B (``lb16``): the shooting orbit against long brute-force integrations of the same
    system (frozen: smooth; live: every switch live), and the saltation-corrected multipliers
    against a finite-difference monodromy of the live flow map.
"""
from __future__ import annotations

import json
import math

import casadi as ca
import numpy as np
import pytest
from scipy.integrate import quad

from aeroflutter.solvers.bifurcation.periodic_continuation import correct_orbit
from aeroflutter.solvers.bifurcation.shooting import (ShootingDiscretisation, SwitchedField,
                                                      SwitchingError, orbit)

# -- (a) the planar switched oscillator ------------------------------------------------------
W_P, W_M, B_P, B_M, A_P, A_M = 1.0, 2.0, 0.5, -0.8, 0.3, 0.7
C = 0.3


def planar_field() -> SwitchedField:
    r"""x' = (w_s + b_s x2) J x + a_s (1 - |x|^2) x, J = [[0, -1], [1, 0]], with s = 1 on the
    right of the line x1 = c (margin g = x1 - c) and s = 0 on its left; the continuation
    parameter is c (it enters only the margin, so dg/dmu = -1 is exercised).

    Closed form. In polar coordinates r' = a_s r (1 - r^2), theta' = w_s + b_s r sin(theta):
    the unit circle is invariant on both sides (r' = 0 at r = 1), so it is a periodic orbit
    for every c in (-1, 1), crossing x1 = c at theta = -+theta_c, theta_c = arccos(c), with
    theta' > 0 (|b_s| < w_s), transversally (n^T f = -(w_s + b_s sin theta) sin theta != 0).
    Its period is T = T+ + T- with

        T+ = int_{-theta_c}^{theta_c} dtheta / (w+ + b+ sin theta),
        T- = int_{theta_c}^{2 pi - theta_c} dtheta / (w- + b- sin theta).

    Multipliers: the Poincare map on a ray is r -> r + (dr) exp(-2 (a+ T+ + a- T-)) to first
    order (d(dr)/dt = -2 a_s dr at r = 1; the crossing angle moves by O(dr), which changes
    the time in each region by O(dr) while r - 1 = O(dr): an O(dr^2) effect), so the
    multipliers are 1 (the trivial one) and exp(-2 (a+ T+ + a- T-)).

    Why the saltation matrices matter here: without them, the product of the smooth flow
    Jacobians maps f(x0) to f(x0) rho, rho = [w-(x1*) w+(x2*)] / [w+(x1*) w-(x2*)] (the rate
    jumps in size at each crossing, x1* = (c, -y*), x2* = (c, y*), y* = sqrt(1 - c^2),
    w_s(x) = w_s + b_s x2), and rho = 6.3 here, not 1.
    """
    x = ca.SX.sym("x", 2)
    c = ca.SX.sym("c")
    s = ca.SX.sym("s", 1)
    right = s[0] > 0.5
    w = ca.if_else(right, W_P + B_P * x[1], W_M + B_M * x[1])
    a = ca.if_else(right, A_P, A_M)
    f = w * ca.vertcat(-x[1], x[0]) + a * (1 - x[0] ** 2 - x[1] ** 2) * x
    return SwitchedField(x, c, s, f, x[0] - c, ("right",), name="planar")


def planar_answer(c=C):
    th = math.acos(c)
    kw = {"epsabs": 1e-13, "epsrel": 1e-13, "limit": 200}
    t_p = quad(lambda t: 1 / (W_P + B_P * math.sin(t)), -th, th, **kw)[0]
    t_m = quad(lambda t: 1 / (W_M + B_M * math.sin(t)), th, 2 * math.pi - th, **kw)[0]
    return t_p + t_m, math.exp(-2 * (A_P * t_p + A_M * t_m))


@pytest.fixture(scope="module")
def planar():
    return planar_field()


@pytest.mark.parametrize("segments", [1, 3])
def test_planar_orbit_period_and_multipliers(planar, segments):
    """Newton from a point off the circle and a 5% wrong period converges to the unit circle,
    with the closed-form period and multipliers; two crossings per period."""
    T, lam = planar_answer()
    x0 = np.array([0.0, -1.1])
    disc = ShootingDiscretisation(planar, x0, C, 1.05 * T, segments=segments, samples=100)
    o = orbit(disc, disc.initial_u(x0, 1.05 * T, C), C, "c")
    assert o.status == "converged", o.message
    # integration tolerance 1e-10 per unit time: the period to 1e-8 relative
    assert o.period == pytest.approx(T, rel=1e-8)
    r = np.hypot(o.x[:, 0], o.x[:, 1])
    assert np.abs(r - 1).max() < 1e-8
    mods = sorted(np.abs(o.multipliers))
    assert mods[1] == pytest.approx(1.0, abs=1e-7)
    assert mods[0] == pytest.approx(lam, rel=1e-6)
    assert o.trivial_error < 1e-7
    assert o.stable
    assert o.switch_crossings == {"right": 2}
    # the two crossings lie on x1 = c at y = -+ sqrt(1 - c^2)
    ys = sorted(cr.x[1] for cr in o.crossings)
    assert ys == pytest.approx([-math.sqrt(1 - C * C), math.sqrt(1 - C * C)], abs=1e-8)


def test_planar_naive_product_is_wrong(planar):
    """The saltation matrices carry the test: without them the trivial multiplier would be
    rho (docstring of :func:`planar_field`), far from 1."""
    y = math.sqrt(1 - C * C)
    rho = (W_M - B_M * y) * (W_P + B_P * y) / ((W_P - B_P * y) * (W_M + B_M * y))
    assert abs(rho - 1) > 1


def test_planar_jacobian_is_the_derivative_of_the_residual(planar):
    """dr/du and dr/dmu (crossing-time shifts and dg/dmu included) against central
    differences of the residual at a point off the orbit, for single and double shooting."""
    T, _ = planar_answer()
    for segments in (1, 2):
        disc = ShootingDiscretisation(planar, np.array([0.0, -1.1]), C, T, segments=segments,
                                      samples=100)
        u = disc.initial_u(np.array([0.05, -1.07]), 0.97 * T, C)
        u[:-1] += 0.01 * np.sin(np.arange(u.size - 1))
        r, J, dmu = disc.residual(u, C)
        h = 1e-6
        Jfd = np.column_stack([(disc.residual(u + h * e, C)[0] - disc.residual(u - h * e, C)[0])
                               / (2 * h) for e in np.eye(u.size)])
        dfd = (disc.residual(u, C + h)[0] - disc.residual(u, C - h)[0]) / (2 * h)
        # differences of a 1e-10 integration over h = 1e-6: errors ~1e-4 at most; the
        # saltation terms are O(1) (a crossing-time shift of the jump f+ - f-)
        assert np.abs(J - Jfd).max() < 1e-5 * (1 + np.abs(J).max())
        assert np.abs(dmu - dfd).max() < 1e-4 * (1 + np.abs(dmu).max())


@pytest.mark.parametrize("c", [1.0 - 1e-9, 1.0 + 1e-9])
def test_planar_grazing_is_reported(planar, c):
    """At c = 1 the circle touches x1 = c. Just below, it crosses at an angle of
    sqrt(2 (1 - c)) = 4.5e-5 < graze_tol = 1e-4 to the surface (saltation ~ 1/angle); just
    above, it passes within 1e-9 of it without crossing (the count of crossings jumps
    there). Both are reported as grazing, never returned as a Jacobian."""
    T, _ = planar_answer(min(c, 1.0))
    disc = ShootingDiscretisation(planar, np.array([0.0, -1.0]), c, T, samples=100)
    with pytest.raises(SwitchingError) as err:
        disc.residual(np.array([0.0, -1.0, T]), c)
    assert err.value.status == "grazing"
    res = correct_orbit(disc, np.array([0.0, -1.0, T]), c)
    assert res.status == "grazing" and "`right`" in res.message


def _planar_start(planar):
    T, _ = planar_answer()
    disc = ShootingDiscretisation(planar, np.array([0.0, -1.0]), C, T, samples=100)
    o = orbit(disc, disc.initial_u(np.array([0.0, -1.0]), T, C), C, "c")
    return disc, np.concatenate([o.x0, [o.period]])


def test_planar_branch_by_continuation_up_to_the_grazing_point(planar):
    """The shared pseudo-arclength engine on the shooting discretisation, in c: the unit
    circle is the orbit for every |c| < 1 (period T(c) of :func:`planar_answer`, closed
    form); at c = 1 it grazes the surface and the branch has a kink (beyond it the circle
    does not cross, T = 2 pi / w-). Continued up from c = 0.3, every orbit has the closed-form
    period (1e-7), and no step passes the kink: the branch ends within 1e-4 of c = 1 (measured
    0.9999964, "step-too-small": the predictor across the kink does not converge)."""
    from aeroflutter.solvers.bifurcation.periodic_continuation import continue_orbits
    disc, u0 = _planar_start(planar)
    br = continue_orbits(disc, u0, C, parameter="c", bounds=(0.0, 2.0), step=0.1,
                         max_step=0.2, min_step=1e-3, max_steps=60)
    assert br.status in ("step-too-small", "grazing"), br.message
    assert 1 - 1e-4 < br.orbits[-1].value < 1.0
    assert len(br.orbits) > 5
    for ob in br.orbits:
        assert ob.period == pytest.approx(planar_answer(ob.value)[0], rel=1e-7)


def test_planar_branch_orbits_carry_crossings_and_multipliers(planar):
    """The orbits of a continued shooting branch are the same kind of result as a single
    orbit (one ``PeriodicOrbit``): each carries its two crossings of x1 = c (on the
    surface, to 1e-8 as in the single-orbit test) and its multipliers, which model B's live
    branch reports without recomputing them. A recomputation after the branch (with a
    later phase reference, hence a different event-detection grid T_ref / samples, so other
    CVODES steps) agrees within the monodromy's own accuracy, the distance of its trivial
    multiplier from 1 (measured: differences 0 to 6.9e-9 against trivial errors of 3.6e-9
    to 1.8e-8); the single orbit at the branch's last c has the branch orbit's period (1e-9) and
    multipliers (the same bound)."""
    from aeroflutter.solvers.bifurcation.periodic_continuation import continue_orbits
    disc, u0 = _planar_start(planar)
    br = continue_orbits(disc, u0, C, parameter="c", bounds=(0.0, 0.6), step=0.1,
                         max_step=0.2, min_step=1e-3, max_steps=10)
    assert br.status == "bound" and len(br.orbits) >= 3
    for ob in br.orbits:
        assert ob.status == "converged" and ob.switch_crossings == {"right": 2}
        assert [abs(cr.x[0] - ob.value) < 1e-8 for cr in ob.crossings] == [True, True]
        fresh = disc.multipliers(ob.u, ob.value)
        assert np.abs(fresh - ob.multipliers).max() <= ob.trivial_error
    last = br.orbits[-1]
    single = orbit(disc, last.u, last.value, "c")
    assert single.switch_crossings == last.switch_crossings
    assert single.period == pytest.approx(last.period, rel=1e-9)
    assert np.abs(single.multipliers - last.multipliers).max() <= last.trivial_error


def test_planar_correction_sets_the_phase_reference_and_failed_orbit(planar):
    """The shared corrector makes a converged shooting orbit the phase reference (x_ref its
    start point, T_ref its period); a start that grazes gives a failed orbit with the
    grazing status, no profile and no multipliers, its start point the guess."""
    T, _ = planar_answer()
    disc = ShootingDiscretisation(planar, np.array([0.0, -1.1]), C, 1.05 * T, samples=100)
    c = correct_orbit(disc, disc.initial_u(np.array([0.0, -1.1]), 1.05 * T, C), C)
    assert c.converged and np.array_equal(disc.x_ref, c.u[:2]) and disc.period_ref == c.u[-1]
    g = ShootingDiscretisation(planar, np.array([0.0, -1.0]), 1 - 1e-9, T, samples=100)
    o = orbit(g, np.array([0.0, -1.0, T]), 1 - 1e-9, "c")
    assert o.status == "grazing" and o.x.shape == (0, 2) and o.multipliers.size == 0
    assert np.array_equal(o.x0, [0.0, -1.0]) and o.period == T and not o.stable


class _SlidingBeyond:
    """The planar shooting discretisation whose residual raises the shooting's
    SwitchingError (status "sliding") for c > ``edge``: the engine's generic handling of a
    discretisation's ComputationError."""

    def __init__(self, disc, edge):
        self.d, self.edge = disc, edge
        self.size, self.n = disc.size, disc.n

    def residual(self, u, mu):
        if mu > self.edge:
            raise SwitchingError("sliding", f"synthetic sliding beyond c = {self.edge}")
        return self.d.residual(u, mu)

    def __getattr__(self, name):
        return getattr(self.d, name)


def test_continuation_ends_with_the_status_of_a_discretisation_error(planar):
    """`continue_orbits` does not raise: the step is halved, and when no step down to the
    minimum avoids the error the branch ends with its status and message, its orbits all
    before the edge (the last within about min_step of it); at the start the branch ends
    with no orbit."""
    from aeroflutter.solvers.bifurcation.periodic_continuation import continue_orbits
    disc, u0 = _planar_start(planar)
    br = continue_orbits(_SlidingBeyond(disc, 0.5), u0, C, parameter="c", bounds=(0.0, 2.0),
                         step=0.05, max_step=0.1, min_step=1e-3, max_steps=40)
    assert br.status == "sliding" and "synthetic sliding beyond c = 0.5" in br.message
    assert all(o.value <= 0.5 for o in br.orbits)
    assert br.orbits[-1].value > 0.5 - 5e-3
    disc, u0 = _planar_start(planar)
    br = continue_orbits(_SlidingBeyond(disc, 0.2), u0, C, parameter="c")
    assert br.status == "sliding" and br.orbits == () and "at the start" in br.message


# -- (b) model B --------------------------------------------------------------------------------
LB_CASES = {
    # (system, switches, mu): crossings per period by switch (None: frozen, no events)
    ("full", "frozen", 20.0): None,
    ("simplified", "live", 20.0): {"f10_attached": 2, "f12_attached": 2, "vortex": 2,
                                   "xhat_x10": 2},
    ("full", "live", 15.0): {"f10_attached": 2, "f12_attached": 4, "vortex": 2,
                             "xhat_x10": 0},
}


def _lb_model(mu):
    from aeroflutter.models.lb16.model import LB16
    return LB16.from_spec(theta0_deg=10, mach=0.3, omega_bar=0.6, mu=mu)


@pytest.fixture(scope="module", params=list(LB_CASES), ids=lambda c: "-".join(map(str, c)))
def lb_orbit(request):
    from aeroflutter.models.lb16.lco import orbit_from_free_response
    system, switches, mu = request.param
    model = _lb_model(mu)
    return request.param, model, orbit_from_free_response(model, system=system,
                                                          switches=switches)


def test_lb16_orbit_equals_long_integration(lb_orbit):
    """Reference case theta0 = 10 deg, M = 0.3, omega_bar = 0.6. The shooting orbit (started
    from a 2000 S free response) against an independent 3000 S CVODES free response from a
    different perturbation (0.05 rad instead of 0.02): half peak-to-peak of theta and x13
    are the same state here; period from upward section crossings. Tolerances: the tail is
    sampled every 0.025 S, so its peaks are low by up to (omega dt)^2/8 = 1.3e-5 relative;
    the period from interpolated crossings to ~1e-7."""
    from aeroflutter.models.lb16.layout import X13
    from aeroflutter.solvers.bifurcation.shooting_orbits import settled_motion
    (system, switches, mu), model, o = lb_orbit
    assert o.status == "converged", o.message
    assert o.check is not None and o.check.passed, o.check
    assert o.residual < 1e-8
    fp = model.find_fixed_point()
    tr = model.simulate(fp, system=system, switches=switches, amplitude=0.05, S_end=3000,
                        n_out=120001, direction="pitch")
    assert tr.status == 0
    sm = settled_motion(tr.S, tr.x, X13)
    assert sm.status == "periodic"
    tail = np.degrees(tr.x[-int(5 * o.period_S / 0.025):, X13])
    assert 0.5 * (tail.max() - tail.min()) == pytest.approx(o.amplitude_deg, rel=1e-4)
    assert sm.period == pytest.approx(o.period_S, rel=1e-6)
    assert o.stable   # the free response settles on it
    expected = LB_CASES[(system, switches, mu)]
    if expected is None:
        assert all(v == 0 for v in o.switch_crossings.values())
    else:
        assert o.switch_crossings == expected


def test_lb16_multipliers_equal_finite_difference_monodromy(lb_orbit):
    """The saltation-corrected multipliers against the eigenvalues of a central-difference
    monodromy of the live flow map x0 -> x(T; x0), integrated by CVODES with the switches
    evaluated inside f (no event location; rtol 1e-12). Step 1e-6 (1 + |x0_k|): truncation
    ~1e-12, integration noise ~1e-12/1e-6; the discontinuities cost CVODES accuracy, hence
    the tolerance 1e-3 on each of the six largest multipliers."""
    from aeroflutter.models.lb16.lco import lb16_system
    (system, switches, mu), model, o = lb_orbit
    fp = model.find_fixed_point()
    S = lb16_system(model, system, switches, fp)
    x, lam, data, f, _J = S._symbolic
    f_num = ca.substitute(f, ca.vertcat(lam, data), ca.vertcat(ca.DM(S._lam()),
                                                              ca.DM(S._data)))
    flow = ca.integrator("fd_flow", "cvodes", {"x": x, "ode": f_num}, 0.0, o.period_S,
                         {"abstol": 1e-13, "reltol": 1e-12, "max_num_steps": 10 ** 6})
    x0 = o.orbit.x0
    M = np.zeros((16, 16))
    for k in range(16):
        h = 1e-6 * (1 + abs(x0[k]))
        e = np.zeros(16)
        e[k] = h
        M[:, k] = (np.asarray(flow(x0=x0 + e)["xf"]).ravel()
                   - np.asarray(flow(x0=x0 - e)["xf"]).ravel()) / (2 * h)
    lam_fd = np.linalg.eigvals(M)
    lam_fd = lam_fd[np.argsort(-np.abs(lam_fd))]
    for z in o.floquet[:6]:
        assert np.abs(lam_fd - z).min() < 1e-3, (z, lam_fd[:6])
    assert o.orbit.trivial_error < 1e-6


def test_system_orbit_from_a_live_free_response():
    """The generic route (any ``System``): a 600 S LSODA free response of the live
    simplified model B at mu = 14 settles; its section returns give the period and a start
    point, and shooting corrects it. The same orbit as from model B's CVODES free response
    (:func:`orbit_from_free_response`): independent integrators, so agreement to 1e-6."""
    from aeroflutter.models.lb16.layout import X13
    from aeroflutter.models.lb16.lco import lb16_system, orbit_from_free_response
    from aeroflutter.solvers.bifurcation.shooting_orbits import orbit_from_simulation
    model = _lb_model(14.0)
    fp = model.find_fixed_point()
    S = lb16_system(model, "simplified", "live")
    x0 = fp.state.copy()
    x0[X13] += 0.02
    o, sm = orbit_from_simulation(S, x0, 600.0, "mu", state=X13)
    assert sm.status == "periodic" and sm.multiple == 1, sm.message
    assert o.status == "converged", o.message
    ref = orbit_from_free_response(model, system="simplified", switches="live", check=False)
    assert o.period == pytest.approx(ref.period_S, rel=1e-6)
    assert math.degrees(o.amplitude[X13]) == pytest.approx(ref.amplitude_deg, rel=1e-6)
    assert o.switch_crossings == ref.switch_crossings == {
        "f10_attached": 2, "f12_attached": 4, "vortex": 2, "xhat_x10": 0}


def test_settled_motion_reports_decay_and_period_multiples():
    """A decaying record is "no-oscillation"; a record that repeats every second upward
    crossing (a period-2 signal) is periodic with ``multiple`` 2 and the full period."""
    from aeroflutter.solvers.bifurcation.shooting_orbits import settled_motion
    t = np.linspace(0, 400, 40001)
    decay = np.exp(-0.1 * t) * np.sin(t)
    assert settled_motion(t, decay[:, None], 0).status == "no-oscillation"
    two = np.sin(t) + 0.3 * np.sin(0.5 * t + 0.4)
    sm = settled_motion(t, two[:, None], 0)
    assert sm.status == "periodic" and sm.multiple == 2
    assert sm.period == pytest.approx(4 * math.pi, rel=1e-4)


def test_cli_lb_lco_bad_range_is_usage_error(capsys):
    from aeroflutter.cli import main
    rc = main(["lb", "lco", "--theta0-deg", "10", "--mach", "0.3", "--omega-bar", "0.6",
               "--mu-range", "20", "15"])
    err = capsys.readouterr().err
    assert rc == 2 and "mu-range" in err and len(err.strip().splitlines()) == 1


def test_cli_lb_lco_frozen_json(capsys):
    """`aeroflutter lb lco --switches frozen --json` (collocation, `System.lco`): the issue's
    JSON layout, labelled frozen; no Hopf point in 20..20.25, so one branch from the free
    response at 20.125, continued both ways to the bounds; its orbit on the bound mu = 20
    equals the frozen shooting orbit of test (b) (3.5773 deg: collocation profile sampled at
    321 points a period, 4.8e-5; asserted 2e-4)."""
    from aeroflutter.cli import main
    rc = main(["lb", "lco", "--theta0-deg", "10", "--mach", "0.3", "--omega-bar", "0.6",
               "--mu-range", "20", "20.25", "--system", "full", "--switches", "frozen",
               "--starts", "1", "--json", "--quiet"])
    out = json.loads(capsys.readouterr().out)
    assert rc == 0 and out["status"] == "ok" and out["switches"] == "frozen"
    assert [b["origin"] for b in out["branches"]] == ["simulation"]
    assert out["branches"][0]["ends"] == ["bound", "bound"]
    for o in out["orbits"]:
        assert set(o) >= {"branch", "mu", "amplitude_deg", "mean_deg", "period_S", "stable",
                          "floquet", "switch_crossings"}
        assert o["switches"] == "frozen" and o["check"]["passed"] and o["stable"]
        assert set(o["switch_crossings"]) == {"f10_attached", "f12_attached", "vortex",
                                              "xhat_x10"}
    (at20,) = [o for o in out["orbits"] if o["mu"] == 20.0]
    assert at20["amplitude_deg"] == pytest.approx(3.5773, rel=2e-4)


def test_cli_lb_lco_live_ends_on_the_fixed_point(capsys):
    """`aeroflutter lb lco --switches live --json` near the simplified system's live boundary:
    the small live LCO from the free response at mu = 21.25 (0.2107 deg, crossing only the
    x_hat surface, twice) continued up by pseudo-arclength on the shooting discretisation
    shrinks onto the fixed point (below 0.1 deg at mu = 21.2748: end "fixed-point", amplitude
    extrapolated to zero at 21.2897, measured), down to the bound 21.2; every orbit passed
    its residual and brute-force checks; progress lines on stderr."""
    from aeroflutter.cli import main
    rc = main(["lb", "lco", "--theta0-deg", "10", "--mach", "0.3", "--omega-bar", "0.6",
               "--mu-range", "21.2", "21.3", "--system", "simplified", "--switches", "live",
               "--starts", "1", "--json"])
    cap = capsys.readouterr()
    out = json.loads(cap.out)
    assert "[lb lco] branch 1" in cap.err
    assert rc == 0 and out["status"] == "ok" and out["switches"] == "live", out["message"]
    (b,) = out["branches"]
    assert b["origin"] == "simulation" and b["ends"] == ["fixed-point", "bound"]
    mus = [o["mu"] for o in out["orbits"]]
    assert min(mus) == 21.2 and 21.27 < max(mus) < 21.3
    for o in out["orbits"]:
        assert o["check"]["passed"] and o["stable"] and o["switches"] == "live"
        assert o["switch_crossings"] == {"f10_attached": 0, "f12_attached": 0, "vortex": 0,
                                         "xhat_x10": 2}
    (end,) = [e for e in out["events"] if e["kind"] == "end" and e["status"] == "fixed-point"]
    assert 21.27 < end["mu"] < end["mu_extrapolated"] < 21.3


def test_lb16_parameter_derivative_equals_finite_difference(lb_orbit):
    """dr/dmu of the shooting residual (piece sensitivities plus the crossing-time shifts of
    every switch) against a central difference in mu (step 1e-4 mu: integration noise
    1e-10/1e-4 relative)."""
    from aeroflutter.models.lb16.lco import discretisation, lb16_system
    (system, switches, mu), model, o = lb_orbit
    S = lb16_system(model, system, switches, model.find_fixed_point())
    disc = discretisation(S, o.orbit.x0, o.period_S)
    u = np.concatenate([o.orbit.x0, [o.period_S]])
    _r, _J, dmu = disc.residual(u, mu)
    h = 1e-4 * mu
    fd = (disc.residual(u, mu + h)[0] - disc.residual(u, mu - h)[0]) / (2 * h)
    assert np.abs(dmu - fd).max() < 1e-4 * (1 + np.abs(dmu).max())
    assert np.abs(dmu).max() > 1e-3   # mu matters: the comparison is not 0 = 0
