"""The generic runtime :class:`aeroflutter.System` (named parameters, any generated model).

Checked against independent references: the textbook typical section (closed forms derived
here with SymPy from M and K), the exact certified boundary search and the Hopf Newton of
``ThreeDof``, the LB16 model's own fixed point and generated Jacobian, finite differences,
and the eigenvalues of the linear system for the time response.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
import sympy as sp

from aeroflutter import LB16, System, ThreeDof, ThreeDofParameters, load_model

HP = "hodges-pierce"


# -- reference: the textbook typical section, derived here ----------------------------------

def _textbook_MK():
    """Exact (rational) M and K(U) of the Hodges-Pierce section (a = -1/5, x_theta = 1/10,
    r_theta^2 = 6/25, mu = 20, sigma = 2/5), q = (xi, theta)."""
    U = sp.Symbol("U", positive=True)
    a, x_th, r2, mu, sigma = (sp.Rational(-1, 5), sp.Rational(1, 10), sp.Rational(6, 25),
                              sp.Integer(20), sp.Rational(2, 5))
    M = sp.Matrix([[1, x_th], [x_th, r2]])
    K = sp.Matrix([[sigma**2, 2 * U**2 / mu],
                   [0, r2 - (2 / mu) * (sp.Rational(1, 2) + a) * U**2]])
    return U, M, K


@pytest.fixture(scope="module")
def textbook():
    """Flutter speed, flutter frequency and divergence speed, exact.

    det(M s + K) = 0 is a quadratic in s = lambda^2 with coefficients polynomial in W = U^2;
    flutter starts where its discriminant (a quadratic in W) first vanishes for W > 0: the
    two roots s coalesce at s = -c1 / (2 c2) < 0, frequency sqrt(-s). Divergence: det K = 0.
    """
    U, M, K = _textbook_MK()
    s, W = sp.symbols("s W")
    poly = sp.Poly(sp.expand((M * s + K).det().subs(U**2, W)), s)
    c2, c1, c0 = poly.all_coeffs()
    disc = sp.expand(c1**2 - 4 * c2 * c0)
    W_roots = [r for r in sp.solve(sp.Eq(disc, 0), W) if r.is_real and r > 0]
    W_F = min(W_roots, key=lambda r: float(r))
    U_F = sp.sqrt(W_F)
    s_F = sp.simplify((-c1 / (2 * c2)).subs(W, W_F))
    W_D = [r for r in sp.solve(sp.Eq(K.det().subs(U**2, W), 0), W) if r > 0]
    assert len(W_D) == 1
    # the closed form quoted for this section follows from the discriminant (cross-check)
    assert sp.simplify(U_F - sp.sqrt((279 - sp.sqrt(11937)) / 50)) == 0
    assert sp.simplify(sp.sqrt(W_D[0]) - 2 * sp.sqrt(2)) == 0
    return {"U_F": float(sp.N(U_F, 30)), "omega_F": float(sp.N(sp.sqrt(-s_F), 30)),
            "U_D": float(sp.N(sp.sqrt(W_D[0]), 30)),
            "M": np.array(M, dtype=float),
            "K": lambda u: np.array(K.subs(U, u), dtype=float)}


@pytest.fixture(scope="module")
def pp():
    return System("pitchplunge", preset=HP)


# -- pitchplunge: flutter and divergence ----------------------------------------------------

def test_pitchplunge_scan_flutter_and_divergence(pp, textbook):
    scan = pp.scan("U", 0.1, 4)
    assert scan.status == "ok", scan.message
    hopf = [e for e in scan.events if e.kind == "hopf"]
    real = [e for e in scan.events if e.kind == "real"]
    assert len(hopf) == 1 and len(real) == 1, scan.message
    h, r = hopf[0], real[0]
    assert h.status == "converged" and r.status == "converged"
    assert h.locator == "coalescence-newton"  # undamped: a frequency coalescence
    assert h.direction == "destabilising"
    # 1e-12: the Jordan-chain Newton converges quadratically to residual ~1e-15 and the
    # coalescence is a regular root of that system; the preset's r_theta = sqrt(0.24) is a
    # float (1 ulp away from the rational), which moves U_F by ~1e-16 relative
    assert h.value == pytest.approx(textbook["U_F"], rel=1e-12)
    assert h.frequency == pytest.approx(textbook["omega_F"], rel=1e-12)
    # 1e-10: the divergence is the root of lambda^2 (Illinois regula falsi to 1e-3 xtol,
    # xtol = 1e-10 of the range); lambda^2 is smooth and simple there
    assert r.value == pytest.approx(textbook["U_D"], rel=1e-10)
    assert r.frequency is None
    assert scan.stable_at_start and not scan.stable_at_end
    assert scan.onset is h


# -- threedof against the exact boundary search and its own Hopf Newton ----------------------

def test_threedof_scan_matches_exact_boundaries():
    scan = System("threedof", preset="seed-baseline").scan("v", 0, 100)
    assert scan.status == "ok", scan.message
    exact = ThreeDof(ThreeDofParameters.preset("seed-baseline")).boundaries(0, 100)
    onset = next(e for e in exact.events if e.kind == "flutter-onset")
    div_end = next(e for e in exact.events if e.kind == "divergence-end")
    hopf = [e for e in scan.events if e.kind == "hopf"]
    real = [e for e in scan.events if e.kind == "real"]
    assert len(hopf) == 1 and len(real) == 1, scan.message
    # 1e-9: both are roots of exact functions solved to round-off (the certified bound of
    # the exact search is far below 1e-9 m/s at these speeds)
    assert hopf[0].status == "converged"
    assert hopf[0].value == pytest.approx(onset.speed, rel=1e-9)
    assert hopf[0].frequency == pytest.approx(onset.frequency, rel=1e-9)
    assert real[0].status == "converged"
    assert real[0].value == pytest.approx(div_end.speed, rel=1e-9)


DAMPING = {"c_alpha": 0.01, "c_h": 0.5}


def test_threedof_damped_scan_uses_hopf_newton():
    scan = System("threedof", preset="seed-baseline", values=DAMPING).scan("v", 0, 100)
    hopf = [e for e in scan.events if e.kind == "hopf"]
    assert len(hopf) == 1, scan.message
    ev = hopf[0]
    assert ev.locator == "hopf-newton" and ev.status == "converged", ev.message
    ref = ThreeDof(ThreeDofParameters.preset("seed-baseline").with_values(**DAMPING)
                   ).flutter_hopf(v_range=(0, 100))
    assert ref.status == "converged", ref.message
    # 1e-9: both solve the same augmented Hopf system to a residual ~1e-11 1/s; the speed
    # error is residual / crossing rate, ~1e-10 m/s
    assert ev.value == pytest.approx(ref.parameters["v"], rel=1e-9)
    assert ev.frequency == pytest.approx(ref.omega, rel=1e-9)


def test_threedof_damped_hopf_curve_matches_fresh_scans():
    damp = {"c_alpha": 0.01, "c_beta": 0.001, "c_h": 0.5}
    sys_ = System("threedof", preset="seed-baseline", values=damp)
    ev = next(e for e in sys_.scan("v", 0, 100).events if e.kind == "hopf")
    curve = sys_.hopf_curve(ev, "v", "rho", bounds={"rho": (0.8, 1.6)})
    assert curve.status == "bound", curve.message
    rho, v = curve.values("rho"), curve.values("v")
    assert len(rho) >= 5
    assert np.all((rho >= 0.8 - 1e-12) & (rho <= 1.6 + 1e-12))
    assert v[0] == pytest.approx(ev.value, rel=1e-9)
    for i in (1, len(rho) // 2, len(rho) - 1):
        fresh = sys_.with_values(rho=float(rho[i])).scan("v", 0, 100)
        hopf = [e for e in fresh.events if e.kind == "hopf"]
        assert len(hopf) == 1, fresh.message
        # 1e-8: curve points satisfy the augmented system to tol 1e-11 and the fresh scan
        # solves it again by Newton; the speed differs by ~residual / crossing rate
        assert hopf[0].value == pytest.approx(v[i], rel=1e-8), (i, rho[i])


# -- lb16: a nonlinear model with switches ---------------------------------------------------

@pytest.fixture(scope="module")
def lb16():
    """(System, LB16 model, its fixed point, generated model).

    Note: ``LB16.params.vector()`` holds only entries 0-11 of p (group 1); the full 29-entry
    generated p vector is ``LB16.p`` (resolved with the table row and the readings), so that
    is what the System is given.
    """
    model = LB16.from_spec(10, 0.3, 0.6, 20)
    gen = load_model("lb16")
    assert len(model.params.vector()) < len(gen.parameter_names)
    codes = model.options.codes()
    options = {row[0]: row[1][int(c)] for row, c in zip(gen.options, codes)}
    values = dict(zip(gen.parameter_names, model.p))
    system = System("lb16", "simplified", values=values, options=options)
    fp = model.find_fixed_point()
    assert fp.status == "converged", fp.message
    return system, model, fp, gen


def test_lb16_partial_parameter_vector_is_refused(lb16):
    _system, model, _fp, gen = lb16
    with pytest.raises(ValueError, match="needs a value for") as info:
        System("lb16", "simplified", values=dict(zip(gen.parameter_names,
                                                     model.params.vector())))
    assert "`CN_alpha`" in str(info.value)


def test_lb16_equilibrium_reproduces_fixed_point(lb16):
    system, _model, fp, _gen = lb16
    eq = system.equilibrium(fp.state)
    assert eq.status == "converged", eq.message
    # the fixed point of eq. (22) solved by Brent to 1e-15 rad: it is already a root
    np.testing.assert_allclose(eq.x, fp.state, rtol=0, atol=1e-12)
    # from a perturbed start Newton comes back; 1e-9: converged when max|f| <= 1e-10 times
    # (1 + max|J| max|x|), and J is well conditioned enough here that |dx| ~ |f| |J^-1|
    rng = np.random.default_rng(7)
    x0 = fp.state + 1e-6 * (1 + np.abs(fp.state)) * rng.standard_normal(16)
    eq2 = system.equilibrium(x0)
    assert eq2.status == "converged", eq2.message
    np.testing.assert_allclose(eq2.x, fp.state, rtol=0, atol=1e-9)
    assert eq.switches == {row[0]: bool(v) for row, v in
                           zip(system.model.switches, fp.switches)}


def test_lb16_jacobian_equals_generated(lb16):
    """System.jacobian evaluates the switches live (s = -1). At the fixed point that is the
    same as the frozen switches of the LB16 fixed point: every fixed point sits on the x_hat
    tie x10 = x12, and the live test x10 > x12 is false there, exactly as frozen (s[3] = 0);
    so both comparisons are exact (same CasADi graph, same inputs)."""
    system, model, fp, gen = lb16
    fn = gen.function("lb16_rhs_simplified")
    o = model.options.codes()
    live = np.asarray(fn(x=fp.state, p=model.p, o=o, s=-np.ones(4))["jac_f_x"])
    frozen = np.asarray(fn(x=fp.state, p=model.p, o=o, s=fp.switches)["jac_f_x"])
    J = system.jacobian(fp.state)
    assert J.shape == (16, 16)
    np.testing.assert_array_equal(J, live)
    np.testing.assert_array_equal(J, frozen)
    np.testing.assert_array_equal(J, model.jacobians(fp)["J_s"])
    np.testing.assert_array_equal(system.rhs(fp.state),
                                  model.rhs(fp.state, system="simplified"))


def test_lb16_scan_in_mu_finds_the_hopf_point_without_phantom_boundaries(lb16):
    """Along mu (U_star held: u_star="fixed") the simplified system has one Hopf point in
    region 1 and no switching-surface crossing in [18, 30] (find_hopf_points, which leaves
    the x_hat tie out of its boundary test). The equilibrium stays on the x_hat tie
    x10 = x12 identically in mu, so the live switch `xhat_x10` flips on round-off of the
    Newton iterate only: that is not a crossing of a switching surface."""
    from aeroflutter.models.lb16.hopf import find_hopf_points

    system, model, fp, _gen = lb16
    ref = find_hopf_points(model, "simplified", (18.0, 30.0), u_star="fixed")
    ref_hopf = [e for e in ref.events if e.kind == "hopf"]
    assert len(ref_hopf) == 1 and not [e for e in ref.events if e.kind == "boundary"]
    scan = system.scan("mu", 18.0, 30.0, x0=fp.state)
    hopf = [e for e in scan.events if e.kind == "hopf"]
    assert len(hopf) == 1, scan.message[:400]
    # 1e-9: both Newton solutions of the same augmented system (residual ~1e-14)
    assert hopf[0].value == pytest.approx(ref_hopf[0].mu, rel=1e-9)
    boundaries = [e for e in scan.events if e.kind == "boundary"]
    assert boundaries == [], (f"{len(boundaries)} boundary events, switches "
                              f"{sorted({s for e in boundaries for s in e.switches})}")


# -- rhs and Jacobian against the textbook and finite differences ----------------------------

def test_pitchplunge_rhs_and_jacobian_finite_differences(pp, textbook):
    rng = np.random.default_rng(12345)
    x = rng.standard_normal(4)
    U = 1.3
    f = pp.rhs(x, U=U)
    # the textbook first-order form x' = (q', -M^-1 K q); 1e-14: a 2x2 solve of O(1) data
    M, K = textbook["M"], textbook["K"](U)
    expected = np.concatenate([x[2:], -np.linalg.solve(M, K @ x[:2])])
    np.testing.assert_allclose(f, expected, rtol=0, atol=1e-14 * (1 + np.abs(expected).max()))
    J = pp.jacobian(x, U=U)
    h = 1e-6
    J_fd = np.column_stack([(pp.rhs(x + h * e, U=U) - pp.rhs(x - h * e, U=U)) / (2 * h)
                            for e in np.eye(4)])
    # f is linear in x, so the central difference has no truncation error: what is left
    # is round-off, ~eps |f| / h ~ 1e-10 for |f| ~ 1; 1e-8 leaves a factor 100
    np.testing.assert_allclose(J, J_fd, rtol=0, atol=1e-8 * (1 + np.abs(J).max()))
    # and in the parameter U: d f / dU by central differences equals (d J / dU) x, which is
    # 2U dK/d(U^2) terms; O(h^2) truncation with h = 1e-5 and O(1) third derivatives: 1e-8
    hU = 1e-5
    dfdU = (pp.rhs(x, U=U + hU) - pp.rhs(x, U=U - hU)) / (2 * hU)
    Ka = (textbook["K"](1.0) - textbook["K"](0.0))
    np.testing.assert_allclose(dfdU[2:], -np.linalg.solve(M, 2 * U * Ka @ x[:2]), rtol=0,
                               atol=1e-8)


def test_lb16_rhs_jacobian_finite_differences(lb16):
    """Nonlinear check: at a state near the fixed point (away from every switching surface
    except the x_hat tie, which the perturbation moves off deterministically), central
    differences of rhs match the exact Jacobian with the switches live."""
    system, _model, fp, _gen = lb16
    x = fp.state.copy()
    x[9] += 1e-3  # x10 > x12: off the tie, x_hat = x10 on both sides of every difference
    J = system.jacobian(x)
    h = 1e-7 * (1 + np.abs(x))
    J_fd = np.column_stack([(system.rhs(x + h[k] * e) - system.rhs(x - h[k] * e)) / (2 * h[k])
                            for k, e in enumerate(np.eye(16))])
    # truncation O(h^2 f''') ~ 1e-14 and round-off ~eps |f| / h ~ 1e-9 relative to the
    # Jacobian's scale; 1e-6 of max|J| is a loose but meaningful bound
    np.testing.assert_allclose(J, J_fd, rtol=0, atol=1e-6 * np.abs(J).max())


# -- sweep ------------------------------------------------------------------------------------

def test_sweep_sorted_continuous_branches(pp):
    sweep = pp.sweep("U", 0, 4, 201)
    assert sweep.status == "ok"
    assert sweep.eigenvalues.shape == (201, 4)
    assert np.all(np.diff(sweep.values) > 0)
    # every row is the spectrum at that point (the sort only permutes columns)
    for u, row in zip(sweep.values[::20], sweep.eigenvalues[::20]):
        ref = np.linalg.eigvals(pp.jacobian(np.zeros(4), U=u))
        np.testing.assert_allclose(np.sort_complex(row), np.sort_complex(ref), atol=1e-12)
    ev = sweep.eigenvalues
    scale = max(np.ptp(ev.real), np.ptp(ev.imag))
    jump = np.abs(np.diff(ev, axis=0)).max()
    # continuity: the largest step between neighbours is at the square-root branch points
    # (coalescence and divergence), ~sqrt(grid step 0.02) = 0.14 times an O(1) factor;
    # anything that swaps branches jumps by the spacing between eigenvalues, O(range)
    assert jump < 0.1 * scale, (jump, scale)


# -- time response ----------------------------------------------------------------------------

def test_simulate_bounded_below_flutter(pp):
    x0 = np.array([0.01, 0.0, 0.0, 0.0])
    traj = pp.simulate(x0, 200.0, U=1.0)
    assert traj.status == 0, traj.message
    assert traj.x.shape == (2001, 4)
    lam, V = np.linalg.eig(pp.jacobian(x0, U=1.0))
    assert np.abs(lam.real).max() < 1e-12  # neutral: every eigenvalue on the axis
    norm = np.linalg.norm(traj.x, axis=1)
    # x(t) = V exp(Lambda t) V^-1 x0 with |exp(Lambda t)| = 1: |x(t)| <= cond(V) |x0|;
    # 1e-6 for the integrator's error (rtol 1e-9 over ~30 periods)
    assert norm.max() <= np.linalg.cond(V) * np.linalg.norm(x0) * (1 + 1e-6)


def test_simulate_grows_above_flutter_at_max_real_rate(pp):
    x0 = np.array([0.01, 0.0, 0.0, 0.0])
    traj = pp.simulate(x0, 100.0, U=2.0)
    assert traj.status == 0, traj.message
    norm = np.linalg.norm(traj.x, axis=1)
    assert norm[-1] > 1e3 * norm[0]
    half = len(traj.t) // 2
    slope = np.polyfit(traj.t[half:], np.log(norm[half:]), 1)[0]
    sigma = pp.eigenvalues(np.zeros(4), U=2.0).real.max()
    # 2 %: by the second half the unstable pair dominates (the decaying pair is e^-6
    # smaller); what is left is the O(1) oscillation of log|x| over a period, spread over
    # ~9 periods of a rise of sigma * 50 ~ 6.3
    assert slope == pytest.approx(sigma, rel=0.02)


# -- bad input --------------------------------------------------------------------------------

def test_unknown_parameter():
    with pytest.raises(ValueError, match="`bogus`"):
        System("pitchplunge", preset=HP, values={"bogus": 1.0})


def test_missing_parameters_without_preset():
    with pytest.raises(ValueError, match="needs a value for") as info:
        System("pitchplunge")
    for name in ("a", "x_theta", "r_theta", "mu", "sigma"):
        assert f"`{name}`" in str(info.value)
    assert "hodges-pierce" in str(info.value)  # the preset is offered


def test_unknown_preset():
    with pytest.raises(ValueError, match="`nope`"):
        System("pitchplunge", preset="nope")


def test_unknown_option_value():
    with pytest.raises(ValueError, match="`lift_sign`.*`sideways`"):
        System("threedof", preset="seed-baseline", options={"lift_sign": "sideways"})
    with pytest.raises(ValueError, match="`nonsense`"):
        System("threedof", preset="seed-baseline", options={"nonsense": "derived"})


def test_unknown_switch(lb16):
    system = lb16[0]
    with pytest.raises(ValueError, match="`nope`"):
        System("lb16", "simplified", values=system.values, switches={"nope": True})
    with pytest.raises(ValueError, match="`nope`"):
        System("pitchplunge", preset=HP, switches={"nope": True})


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf, "x"])
def test_non_finite_value(bad):
    with pytest.raises(ValueError, match="`mu`"):
        System("pitchplunge", preset=HP, values={"mu": bad})


@pytest.mark.parametrize("bad", [math.nan, math.inf])
def test_non_finite_override(pp, bad):
    """A value given per call (``rhs(x, U=...)``) is a parameter value like any other: it
    must be finite, as at construction."""
    with pytest.raises(ValueError, match="`U`"):
        pp.rhs(np.zeros(4), U=bad)


def test_unknown_override(pp):
    with pytest.raises(ValueError, match="`V`"):
        pp.rhs(np.zeros(4), V=1.0)


def test_wrong_state_length(pp):
    with pytest.raises(ValueError, match="`x` must have 4 entries"):
        pp.rhs(np.zeros(3))
    with pytest.raises(ValueError, match="`x0`"):
        pp.simulate(np.zeros(5), 1.0)
    with pytest.raises(ValueError, match="`x0`"):
        pp.equilibrium(np.zeros(2))


@pytest.mark.parametrize("lo, hi", [(4.0, 0.1), (1.0, 1.0)])
def test_range_must_increase(pp, lo, hi):
    with pytest.raises(ValueError, match="`U` must increase"):
        pp.scan("U", lo, hi)
    with pytest.raises(ValueError, match="`U` must increase"):
        pp.sweep("U", lo, hi)


def test_unknown_scan_parameter(pp):
    with pytest.raises(ValueError, match="`V`"):
        pp.scan("V", 0.1, 4)
    with pytest.raises(ValueError, match="`V`"):
        pp.sweep("V", 0.1, 4)


def test_unknown_system():
    with pytest.raises(ValueError, match="`second-order`"):
        System("pitchplunge", "second-order", preset=HP)


def test_lb16_scan_continues_from_the_far_end_through_stall():
    """No equilibrium is found from the attached-flow guess at mu = 5 (deep stall); the scan
    continues the equilibrium down from mu = 100 and finds the vortex boundary and the Hopf
    point of the model's own search (same value to 1e-9: both solve the augmented system)."""
    from aeroflutter import LB16
    from aeroflutter.models.lb16.hopf import find_hopf_points

    s = System("lb16", preset="reference")
    scan = s.scan("mu", 5.0, 100.0)
    assert scan.status == "ok", scan.message
    kinds = [e.kind for e in scan.events]
    assert kinds == ["boundary", "hopf"], scan.message
    ref = find_hopf_points(LB16.from_spec(10, 0.3, 0.6, 20), "full", (15, 100), u_star="fixed")
    assert abs(scan.events[1].value - ref.mu) <= 1e-9 * ref.mu


def test_located_events_lie_in_their_brackets():
    """Every converged event of a scan along theta0 lies within its detection bracket (the
    equilibria are converged to rounding, so neighbouring brackets are not shifted)."""
    s = System("lb16", preset="reference")
    scan = s.scan("theta0", 0.0, 0.3)
    converged = [e for e in scan.events if e.status == "converged"]
    assert converged
    for e in converged:
        w = 2 * (e.bracket[1] - e.bracket[0]) + 1e-12
        assert e.bracket[0] - w <= e.value <= e.bracket[1] + w, e


def test_lb16_slow_crossing_is_located_beyond_its_tiny_bracket():
    """Reported: `aeroflutter hopf lb16 --system simplified --preset reference --param mu
    --range 21 22.5` ended "not-converged" ("Newton left the bracket"). The pair crosses
    slowly there (d Re(lambda)/d mu = -0.0105 against ||J||_F = 3.2e3): the bisection's
    bracket, 1.1e-10 wide, is decided by real parts whose rounding (about 2e-12) moves it
    by up to 2e-10, and Newton's point (the same from every start to 2e-11) lies 3e-10
    below it. The located point is accepted within the bracket's resolution
    (scan._resolution, 4e-9 here) and equals the model's own search to 1e-12 (both solve
    the augmented system to a residual below 1e-13)."""
    from aeroflutter.models.lb16.hopf import find_hopf_points

    s = System("lb16", "simplified", preset="reference")
    scan = s.scan("mu", 21.0, 22.5)
    assert scan.status == "ok", scan.message
    [hopf] = [e for e in scan.events if e.kind == "hopf"]
    assert (hopf.status, hopf.locator) == ("converged", "hopf-newton"), hopf.message
    ref = find_hopf_points(LB16.from_spec(10, 0.3, 0.6, 20), "simplified", (21.0, 22.5),
                           u_star="fixed")
    assert abs(hopf.value - ref.mu) <= 1e-12 * ref.mu
