"""Model B (lb16) at run time: fixed points, linear stability, free responses, input errors.

Default case: theta0 = 10 deg, M = 0.3, omega_bar = 0.6, mu = 20 with the spec's readings
(``docs/readings/lb16.md``); U* follows the calibration of spec item 16 (U_xi = 3.8 at M = 0.3,
U* = omega_bar U_xi), a tie the paper does not state. Eigenvalues are in 1/S (S = Vt/b).
"""
from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.linalg
from scipy.optimize import brentq, linear_sum_assignment

import lb16_reference as ref
from aeroflutter.models.lb16.layout import PARAMETER_NAMES
from aeroflutter.models.lb16.model import LB16
from aeroflutter.models.lb16.parameters import LBOptions, LBParameters

DEFAULT = dict(theta0_deg=10.0, mach=0.3, omega_bar=0.6, mu=20.0)
#: the oracle's root of eq. (22) at the default case [deg] (tests/lb16_reference.py __main__)
THETA_ORACLE_DEG = 10.7409084349
SYSTEMS = ("full", "simplified")


def _model(**kw):
    args = dict(DEFAULT)
    args.update(kw)
    return LB16.from_spec(**args)


def _param(m, name):
    """Entry ``name`` of the resolved parameter vector p of model ``m``."""
    return float(m.p[PARAMETER_NAMES.index(name)])


def _match(a, b):
    """Max over the pairs of an optimal one-to-one matching of |a_i - b_j| / |a_i|."""
    a, b = np.asarray(a), np.asarray(b)
    assert a.shape == b.shape
    i, j = linear_sum_assignment(np.abs(a[:, None] - b[None, :]))
    return float(np.max(np.abs(a[i] - b[j]) / np.abs(a[i])))


@pytest.fixture(scope="module")
def default():
    m = _model()
    fp = m.find_fixed_point()
    return m, fp, m.stability(fp), m.jacobians(fp)


# -- fixed points ------------------------------------------------------------------------------
def test_default_fixed_point(default):
    """Spec defaults: one root of eq. (22) in theta0 -+ 30 deg, theta = 10.7409084349 deg (the
    oracle's value; 1e-9 deg is 1e-10 relative, far above brentq's 1e-15 rad and far below
    any transcription error), region 1, residual max |f(x*, 0)| < 1e-12, the state equal to
    the oracle's static state (1e-12 of the largest entry of each group), x10 = x12 exactly
    (the tie) and the switches frozen on the x12 branch of x_hat (s[3] = 0) under the
    printed tie reading, on the x10 branch under the other."""
    m, fp, _, _ = default
    assert fp.status == "converged" and fp.region == 1
    assert fp.residual < 1e-12
    assert fp.theta_deg == pytest.approx(THETA_ORACLE_DEG, abs=1e-9)
    theta_o, roots_o = ref.fixed_point_nearest(m.p, m.o)
    assert len(fp.roots_theta_deg) == len(roots_o) == 1
    assert fp.theta == pytest.approx(theta_o, abs=1e-13)
    want = ref.static_states(theta_o, m.p, m.o)
    for g in (slice(0, 8), slice(8, 12), slice(12, 16)):
        np.testing.assert_allclose(fp.state[g], want[g], rtol=0,
                                   atol=1e-12 * np.abs(want[g]).max())
    assert fp.state[9] == fp.state[11]
    assert fp.x9_minus_CN1 < 0 and fp.x13_minus_alpha1 < 0
    np.testing.assert_array_equal(fp.switches, [1, 1, 0, 0])
    fp10 = _model(options=LBOptions(x_hat_tie="x10")).find_fixed_point()
    np.testing.assert_array_equal(fp10.switches, [1, 1, 0, 1])
    np.testing.assert_array_equal(fp10.state, fp.state)


def test_every_root_is_reported():
    """theta0 = 10 deg, omega_bar = 1, mu = 2 (soft spring): eq. (22) has three roots in the
    default bracket; all are reported (equal to the oracle's scan-and-refine roots to 1e-12
    rad), the default branch is the one nearest theta0 (spec item 17), and every branch is a
    fixed point (residual < 1e-12)."""
    m = _model(omega_bar=1.0, mu=2.0)
    fp = m.find_fixed_point()
    _, roots_o = ref.fixed_point_nearest(m.p, m.o)
    roots = np.radians(fp.roots_theta_deg)
    assert len(roots) == 3
    np.testing.assert_allclose(roots, np.sort(roots_o), rtol=0, atol=1e-12)
    assert fp.theta == roots[np.argmin(np.abs(roots - m.params.theta0))]
    for k in range(3):
        other = m.find_fixed_point(branch=k)
        assert other.theta == pytest.approx(roots[k], abs=1e-15)
        assert other.residual < 1e-12
    with pytest.raises(ValueError, match="`branch`"):
        m.find_fixed_point(branch=3)


@pytest.mark.parametrize("boundary", ["alpha_1", "C_N1"])
def test_fixed_point_near_a_boundary(boundary):
    """theta0 solved (eq. 22 is affine in theta0) so that theta* sits 5e-8 below the stall
    boundary x13 = alpha_1, or x9 = CN_alpha theta* sits 5e-8 below C_N1: the fixed point is
    reported "near-boundary" (default tolerance 1e-6) with the signed distances, in region 2
    resp. 1; at 1e-5 from the boundary it is "converged"."""
    m0 = _model(theta0_deg=0.0)
    P = m0.params
    k_spring = P.mu * math.pi * P.r_theta**2 / (2 * P.U_star**2)
    cna = _param(m0, "CN_alpha")
    for gap, status in ((5e-8, "near-boundary"), (1e-5, "converged")):
        if boundary == "alpha_1":
            target = m0.alpha_1 - gap
        else:
            target = (m0.C_N1 - gap) / cna
        theta0 = m0.static_residual(target)[0] / k_spring
        m = _model(theta0_deg=math.degrees(theta0))
        fp = m.find_fixed_point()
        assert fp.theta == pytest.approx(target, abs=1e-12)
        assert fp.status == status
        if boundary == "alpha_1":
            assert abs(fp.theta - m.alpha_1) < 2 * gap
            assert fp.x13_minus_alpha1 == pytest.approx(-gap, rel=1e-6)
            assert fp.region == 2
        else:
            assert fp.x9_minus_CN1 == pytest.approx(-gap, rel=1e-6)
            assert fp.region == 1
        if status == "near-boundary":
            assert "discontinuity boundary" in fp.message


def test_fixed_point_near_the_negative_stall_boundary():
    """The model is symmetric in the sign of x9 and x13 (the switches test |x9/CN_alpha|,
    |x13| and |x9|), so theta* = -(alpha_1 - 5e-8) is as close to the f12 switch as the
    positive case above: it should be "near-boundary" in region 2 with |x13| - alpha_1 =
    -5e-8."""
    m0 = _model(theta0_deg=0.0)
    P = m0.params
    k_spring = P.mu * math.pi * P.r_theta**2 / (2 * P.U_star**2)
    target = -(m0.alpha_1 - 5e-8)
    m = _model(theta0_deg=math.degrees(m0.static_residual(target)[0] / k_spring))
    fp = m.find_fixed_point()
    assert fp.theta == pytest.approx(target, abs=1e-12)
    np.testing.assert_array_equal(fp.switches[:3], [1, 1, 1])  # attached, attached, vortex
    assert fp.status == "near-boundary"
    assert fp.region == 2
    assert fp.x13_minus_alpha1 == pytest.approx(-5e-8, rel=1e-6)


def test_no_root_in_a_narrow_bracket(default):
    """A 1-degree bracket 30 degrees away from the only root: status "no-root", no roots,
    placeholders free of NaN, and stability() refuses it with a ValueError naming `fp`."""
    m, _, _, _ = default
    fp = m.find_fixed_point(bracket_deg=(40.0, 41.0))
    assert fp.status == "no-root" and not fp.ok
    assert fp.roots_theta_deg == () and fp.region == 0
    assert fp.bracket_deg == (40.0, 41.0)
    assert np.all(np.isfinite(fp.state)) and "no root" in fp.message
    with pytest.raises(ValueError, match="`fp`"):
        m.stability(fp)


# -- linear stability --------------------------------------------------------------------------
def test_eigenvalues_independent_of_the_chord(default):
    """Spec item 1: no eigenvalue may depend on the chord. With c = 0.5 and 3 m (all else equal)
    the eigenvalues of both systems equal those at c = 1 m to 1e-9 relative (each eigenvalue,
    optimal matching); the fixed-point states x1..x8 (in seconds: c/(2V) times an angle) scale
    exactly with c and x9..x16 are unchanged (1e-14 relative: only the rounding of c/(2V));
    and the Jacobians are the similarity D J D^-1 with D = diag(c I_8, I_8) (1e-14 of the
    largest entry), which is why the eigenvalues cannot change."""
    _, fp1, st1, J1 = default
    for c in (0.5, 3.0):
        m = _model(c=c)
        fp = m.find_fixed_point()
        st = m.stability(fp)
        assert _match(st.eigenvalues_full, st1.eigenvalues_full) < 1e-9
        assert _match(st.eigenvalues_simplified, st1.eigenvalues_simplified) < 1e-9
        np.testing.assert_allclose(fp.state[:8], c * fp1.state[:8], rtol=1e-14, atol=0)
        np.testing.assert_allclose(fp.state[8:], fp1.state[8:], rtol=1e-14, atol=0)
        d = np.r_[np.full(8, c), np.ones(8)]
        J = m.jacobians(fp)
        for key in ("J_s", "A_f", "D_f", "J_f"):
            want = d[:, None] * J1[key] / d[None, :]
            np.testing.assert_allclose(J[key], want, rtol=0,
                                       atol=1e-14 * np.abs(want).max(), err_msg=key)


@pytest.mark.parametrize("seed", range(3))
def test_eigenvalues_invariant_under_rescaling_of_x1_to_x8(default, seed):
    """Rescaling x1..x8 (any units of time) by D = diag(d_1..d_8, 1..1), d in [1e-2, 1e2], is a
    similarity: eig(D J_s D^-1) = eig(J_s) and the pencil (D A_f D^-1, I - D D_f D^-1) has the
    eigenvalues of (A_f, I - D_f). Tolerance 1e-8 relative per eigenvalue: both eigensolvers
    are backward stable for the *scaled* matrices, whose norms grow by up to 1e4 (observed
    <= 5e-10 for the QZ pencil, 1e-13 for J_s)."""
    _, _, st, J = default
    rng = np.random.default_rng(seed)
    d = np.r_[10 ** rng.uniform(-2, 2, 8), np.ones(8)]
    sim = lambda A: d[:, None] * A / d[None, :]  # noqa: E731
    assert _match(np.linalg.eigvals(sim(J["J_s"])), st.eigenvalues_simplified) < 1e-8
    lam = scipy.linalg.eig(sim(J["A_f"]), np.eye(16) - sim(J["D_f"]), right=False)
    assert _match(lam, st.eigenvalues_full) < 1e-8


def test_full_eigenvalues_three_ways(default):
    """J_f eigenvalues from the generalized problem A_f v = lambda (I - D_f) v (what
    Stability reports) equal eig of the generated explicit J_f = jac_xdot_x and eig of
    solve(I - D_f, A_f) (1e-10 relative; observed 2e-13), and those two matrices agree to
    1e-12 of their largest entry. The full and simplified spectra differ (added mass)."""
    _, _, st, J = default
    assert st.status == "ok" and st.eigenvalues_full.size == 16
    explicit = np.linalg.solve(np.eye(16) - J["D_f"], J["A_f"])
    np.testing.assert_allclose(J["J_f"], explicit, rtol=0, atol=1e-12 * np.abs(explicit).max())
    assert _match(np.linalg.eigvals(J["J_f"]), st.eigenvalues_full) < 1e-10
    assert _match(np.linalg.eigvals(explicit), st.eigenvalues_full) < 1e-10
    assert _match(np.linalg.eigvals(J["J_s"]), st.eigenvalues_simplified) < 1e-10
    assert abs(st.critical_full - st.critical_simplified) > 1e-3
    # D_f holds the added-mass terms: theta'' enters q_f only as theta'' r (eq. 13), and the
    # default calculation point is r = 0 (a_h = -1/2, x_ac = 1/4), so only xi'' is left
    assert set(np.flatnonzero(np.abs(J["D_f"]).sum(axis=0))) == {15}
    m_r = _model(a_h=-0.3)
    assert _param(m_r, "r") != 0
    J_r = m_r.jacobians(m_r.find_fixed_point())
    assert set(np.flatnonzero(np.abs(J_r["D_f"]).sum(axis=0))) == {13, 15}


def _critical_real(mu, system):
    m = _model(mu=mu)
    st = m.stability(m.find_fixed_point())
    return (st.critical_full if system == "full" else st.critical_simplified).real


@pytest.fixture(scope="module")
def mu_crit():
    """mu at the stability change of each system (theta0 = 10 deg, M = 0.3, omega_bar = 0.6):
    the one sign change of Re(critical eigenvalue) on a geometric scan of [5, 200], refined by
    Brent's method (xtol 1e-10)."""
    grid = np.geomspace(5.0, 200.0, 12)
    out = {}
    for system in SYSTEMS:
        vals = np.array([_critical_real(mu, system) for mu in grid])
        idx = np.flatnonzero(vals[:-1] * vals[1:] < 0)
        assert idx.size == 1, (system, vals)
        out[system] = brentq(_critical_real, grid[idx[0]], grid[idx[0] + 1], args=(system,),
                             xtol=1e-10)
    return out


def test_stability_change_in_mu(mu_crit):
    """Both systems lose stability with decreasing mu through a complex pair crossing the
    imaginary axis inside region 1 (a Hopf point, not a boundary event); the simplified
    system's boundary lies above the full one (mu_s > mu_f). Values at the default case:
    mu_f = 20.5592, mu_s = 21.8677 (regression, 1e-4)."""
    for system in SYSTEMS:
        mu_c = mu_crit[system]
        for f in (0.95, 1.05):
            m = _model(mu=mu_c * f)
            fp = m.find_fixed_point()
            assert fp.region == 1 and fp.status == "converged"
        m = _model(mu=mu_c)
        st = m.stability(m.find_fixed_point())
        crit = st.critical_full if system == "full" else st.critical_simplified
        assert abs(crit.real) < 1e-9 and crit.imag > 0.1
    assert mu_crit["simplified"] > mu_crit["full"]
    assert mu_crit["full"] == pytest.approx(20.5592, abs=1e-4)
    assert mu_crit["simplified"] == pytest.approx(21.8677, abs=1e-4)


@pytest.mark.parametrize("system", SYSTEMS)
@pytest.mark.parametrize("factor", (0.95, 1.05))
def test_growth_rate_matches_eigenvalue_across_the_stability_change(mu_crit, system, factor):
    """At mu_c (1 -+ 0.05) the free response (switches frozen, critical direction, amplitude
    1e-6, CVODES rtol 1e-10) grows/decays at max Re(lambda): same sign and within 5e-4.

    Why 5e-4: the perturbation is the critical mode itself, so the pitch response is
    c e^{sigma S} cos(omega S + phi) up to (i) the next mode, excited only by nonlinearity
    (amplitude^2 ~ 1e-12) and decaying 0.09/S faster, (ii) CVODES error (rtol 1e-10, atol
    1e-14 on states of 1e-6..1e-8) and (iii) the parabolic peak refinement, whose time shift is
    the same at every peak and cancels in the fitted slope. All of these are far below 5e-4
    (observed <= 1e-5), while |max Re| ~ 1e-2 at 5 % from mu_c, so both sign and size are
    tested."""
    m = _model(mu=mu_crit[system] * factor)
    fp = m.find_fixed_point()
    tr = m.simulate(fp, system=system)
    st = m.stability(fp)
    lam_max = st.max_real_full if system == "full" else st.max_real_simplified
    assert tr.status == 0 and tr.growth_rate is not None
    assert tr.max_real_eigenvalue == lam_max
    assert abs(lam_max) > 5e-3
    assert np.sign(tr.growth_rate) == np.sign(lam_max) == (1 if factor < 1 else -1)
    assert abs(tr.growth_rate - lam_max) < 5e-4


@pytest.mark.parametrize("system", SYSTEMS)
def test_live_switch_simulation(default, system):
    """Live switches (status 0): the fixed point sits on the x_hat tie x10 = x12, and the
    perturbed motion crosses it (x10 - x12 changes sign within S = 20), so the live system
    switches between the x10 and x12 branches. Both branches give the same x_hat at the tie,
    so the vector fields differ only by dC_M/dx_hat (x10 - x12), which is of the size of the
    perturbation: over S <= 2 (a tenth of a period) the live trajectory stays within 10 % of
    the frozen one's deviation (observed 1.8 %), and the gap scales with the amplitude (the
    local dynamics on each side of the tie is linear: gap/amplitude equal to 1e-3 at 1e-6 and
    1e-8, observed 1e-5; atol is scaled with the amplitude because CVODES' rtol acts on the
    O(1) state, not on the deviation: with the default atol the 1e-9 case is off by 2 %).
    The live motion does not depend on the x_hat_tie reading (x_hat = max(x10, x12) under
    both), although the frozen Jacobians of the two readings do."""
    m, fp, _, _ = default
    gaps = []
    for amp in (1e-6, 1e-8):
        kw = dict(system=system, S_end=2.0, amplitude=amp, n_out=201, atol=1e-9 * amp)
        fr = m.simulate(fp, **kw)
        lv = m.simulate(fp, switches="live", **kw)
        assert fr.status == 0 and lv.status == 0
        dev = np.abs(fr.x - fp.state).max()
        gap = np.abs(lv.x - fr.x).max()
        assert 0 < gap <= 0.1 * dev
        gaps.append(gap / amp)
    assert gaps[0] == pytest.approx(gaps[1], rel=1e-3)
    amp = 1e-6
    kw = dict(system=system, S_end=20.0, amplitude=amp, n_out=401, switches="live",
              direction="pitch", atol=1e-9 * amp)
    lv = m.simulate(fp, **kw)
    tie = lv.x[:, 9] - lv.x[:, 11]
    assert lv.status == 0 and tie.min() < 0 < tie.max()
    m10 = _model(options=LBOptions(x_hat_tie="x10"))
    fp10 = m10.find_fixed_point()
    lv10 = m10.simulate(fp10, **kw)
    # same motion to 1e-5 of the amplitude (CVODES' step sequence differs: at S = 0 the
    # state is on the tie, where the two readings pick different branches' Jacobians)
    np.testing.assert_allclose(lv10.x, lv.x, rtol=0, atol=1e-5 * amp)


# -- input errors (ValueError with the name in backticks and the allowed range) ---------------
SPEC_FIELDS = dict(theta0=0.1, omega_bar=0.6, mu=20.0, U_star=2.28, x_theta=0.25,
                   r_theta=0.5, a_h=-0.5, zeta_xi=0.0, zeta_theta=0.0, M=0.3, c=1.0,
                   a_sound=340.3)


def _fields(**changes):
    out = dict(SPEC_FIELDS)
    out.update(changes)
    return out


ERRORS = [
    ("mach-low", lambda: _model(mach=0.29), r"`M`.*\[0\.3, 0\.8\]"),
    ("mach-high", lambda: _model(mach=0.81), r"`M`.*\[0\.3, 0\.8\]"),
    ("mach-field", lambda: LBParameters(**_fields(M=0.1)), r"`M`.*\[0\.3, 0\.8\]"),
    ("mach-with-changes", lambda: LBParameters(**_fields()).with_changes(M=0.9), r"`M`"),
    ("mu-zero", lambda: _model(mu=0.0), r"`mu`.*> 0"),
    ("mu-negative", lambda: _model(mu=-3.0), r"`mu`.*> 0"),
    ("mu-nan", lambda: _model(mu=float("nan")), r"`mu`.*finite"),
    ("u_star-zero", lambda: _model(u_star=0.0), r"`U_star`.*> 0"),
    ("u_star-negative", lambda: LBParameters(**_fields(U_star=-1.0)), r"`U_star`.*> 0"),
    ("u_xi-zero", lambda: _model(u_xi=0.0), r"`u_xi`.*> 0"),
    ("omega_bar-zero", lambda: _model(omega_bar=0.0), r"`omega_bar`.*> 0"),
    ("x_theta-equal", lambda: _model(x_theta=0.5), r"`x_theta`.*r_theta"),
    ("x_theta-minus-equal", lambda: _model(x_theta=-0.5), r"`x_theta`.*r_theta"),
    ("x_theta-above", lambda: LBParameters(**_fields(x_theta=0.7)), r"`x_theta`.*r_theta"),
    ("theta0-90", lambda: _model(theta0_deg=90.0), r"`theta0`.*\(-90, 90\)"),
    ("theta0--90", lambda: _model(theta0_deg=-90.0), r"`theta0`.*\(-90, 90\)"),
    ("theta0-field", lambda: LBParameters(**_fields(theta0=2.0)), r"`theta0`.*\(-90, 90\)"),
    ("option-name", lambda: LBOptions.from_strings({"bogus": "1"}), r"`bogus`.*x_hat_tie"),
    ("option-value", lambda: LBOptions(x_hat_tie="x11"), r"`x_hat_tie`.*printed, x10"),
    ("option-value-case", lambda: LBOptions(f16="Printed"), r"`f16`.*derived, printed"),
    ("option-value-strings", lambda: LBOptions.from_strings({"K_q": "beta3"}),
     r"`K_q`.*beta2, beta1"),
    ("option-number", lambda: LBOptions(eta=1.5), r"`eta`.*\[0, 1\]"),
    ("option-bool", lambda: LBOptions(f12_switched="yes"), r"`f12_switched`"),
    ("option-C_N1", lambda: LBOptions(C_N1=-1.0), r"`C_N1`.*positive"),
    ("option-via-model", lambda: _model(options=LBOptions.from_strings({"f16": "paper"})),
     r"`f16`"),
    ("override-name", lambda: _model(M=0.4), r"`M`"),
]


@pytest.mark.parametrize("build,pattern", [e[1:] for e in ERRORS], ids=[e[0] for e in ERRORS])
def test_invalid_input_raises_value_error_naming_it(build, pattern):
    with pytest.raises(ValueError, match=pattern):
        build()


def test_limits_themselves_are_valid():
    """The ends of the allowed ranges construct (so the errors above are about the range, not
    a blanket refusal): M = 0.3 and 0.8, theta0 = -+89.9 deg, |x_theta| just below r_theta."""
    for kw in (dict(mach=0.3), dict(mach=0.8), dict(theta0_deg=89.9),
               dict(theta0_deg=-89.9), dict(x_theta=0.4999), dict(x_theta=-0.4999)):
        _model(**kw)


def test_unknown_option_keyword_raises_value_error():
    with pytest.raises(ValueError, match="`bogus`"):
        LBOptions(bogus=1)


def test_options_of_the_wrong_type_are_rejected_by_name():
    with pytest.raises((TypeError, ValueError), match="`options`"):
        LB16(LBParameters(**_fields()), {"x_hat_tie": "x10"})


def test_review_fixes_statuses_and_other_branch():
    """A theta that is not a root is "not-converged" (not silently "converged"); stability()
    refuses it; at the x_hat tie the other branch's critical eigenvalues are reported and,
    at the reference case, differ in sign for the full system (+4.87e-3 vs -6.86e-3 1/S:
    the frozen linearisation is one-sided); simulate validates n_out and tolerances."""
    m = LB16.from_spec(theta0_deg=10, mach=0.3, omega_bar=0.6, mu=20)
    bad = m.fixed_point_at(0.1)
    assert bad.status == "not-converged" and "not a root" in bad.message
    with pytest.raises(ValueError, match="`fp`"):
        m.stability(bad)
    fp = m.find_fixed_point()
    st = m.stability(fp)
    assert st.critical_full.real > 0 > st.critical_full_other_branch.real
    assert st.critical_simplified_other_branch is not None
    for kw, name in ((dict(n_out=1), "n_out"), (dict(rtol=-1.0), "rtol"),
                     (dict(atol=float("nan")), "atol")):
        with pytest.raises(ValueError, match=f"`{name}`"):
            m.simulate(fp, **kw)
    with pytest.raises(ValueError, match="`boundary_tol`"):
        m.find_fixed_point(boundary_tol=float("nan"))


@pytest.mark.parametrize("mu", [2.0, 20.0, 90.0])
def test_direct_ggev_gives_scipys_eigenvalues_and_the_rightmost_eigenvectors(mu):
    """The rounding bound's QZ (``_ggev``, dggev called directly) returns exactly the
    eigenvalues of ``scipy.linalg.eig(A, B)``, and the unpacked vectors of the rightmost one
    are its right and left eigenvectors (residuals at rounding level)."""
    from aeroflutter.models.lb16.model import _eigvec, _ggev
    m = _model(mu=mu)
    J = m.jacobians(m.find_fixed_point())
    for A, B in ((J["J_s"], np.eye(16)), (J["A_f"], np.eye(16) - J["D_f"])):
        lam, vl, vr = _ggev(A, B)
        np.testing.assert_array_equal(lam, scipy.linalg.eig(A, B, right=False))
        k = int(np.argmax(lam.real))
        x, y = _eigvec(vr, lam, k), _eigvec(vl, lam, k)
        scale = np.linalg.norm(A) + abs(lam[k]) * np.linalg.norm(B)
        assert np.linalg.norm(A @ x - lam[k] * B @ x) <= 1e-12 * scale * np.linalg.norm(x)
        assert np.linalg.norm(y.conj() @ A - lam[k] * y.conj() @ B) <= \
            1e-12 * scale * np.linalg.norm(y)


def test_stability_without_the_other_branch_has_the_same_frozen_side(default):
    m, fp, both, _J = default
    one = m.stability(fp, other_branch=False)
    assert both.critical_full_other_branch is not None
    assert one.critical_full_other_branch is None and one.critical_simplified_other_branch is None
    np.testing.assert_array_equal(one.eigenvalues_full, both.eigenvalues_full)
    np.testing.assert_array_equal(one.eigenvalues_simplified, both.eigenvalues_simplified)
    assert one.status == both.status
