"""Generic Hopf core (src/aeroflutter/solvers/bifurcation/) on problems with known answers.

* Hopf normal form (2D, SX and MX), embedded in 3D with a stable direction coupled
  quadratically (l1 from the centre-manifold reduction), in mass-matrix and implicit forms;
* the Brusselator (Hopf at b = 1 + a^2, omega = a), with l1 computed independently in SymPy
  by the planar formula of Guckenheimer & Holmes (1983), eq. (3.4.11), after the linear
  change of coordinates to the real Jordan form;
* detection with known crossings, continuation of known Hopf curves (with a fold in the
  first parameter, bounds, a stop predicate and a closed curve), error handling.
"""
from __future__ import annotations

import casadi as ca
import numpy as np
import pytest
import scipy.linalg
import sympy as sp

from aeroflutter.solvers.bifurcation import (HopfProblem, continue_hopf, detect_crossings,
                                      first_lyapunov, locate_hopf)


# ---------------------------------------------------------------------------------------------
# problems
# ---------------------------------------------------------------------------------------------
def planar_normal_form(kind=ca.SX):
    """x' = mu x - w y + r^2 (a x - b y), y' = w x + mu y + r^2 (b x + a y).

    In w = x + i y: w' = (mu + i w) w + (a + i b) w |w|^2, so Re(c1) = a in the coordinate of
    x = w q + conj(w q) with q = (1, -i)/2 (Kuznetsov 2004, ch. 3, sec. 4): l1 = a / w with
    <q, q> = 1/2 and, since l1 scales with |q|^2, 2 a / w with <q, q> = 1.
    """
    x = kind.sym("x", 2)
    syms = [kind.sym(n) for n in ("mu", "w", "a", "b")]
    mu, w, a, b = syms
    r2 = x[0] ** 2 + x[1] ** 2
    F = ca.vertcat(mu * x[0] - w * x[1] + r2 * (a * x[0] - b * x[1]),
                   w * x[0] + mu * x[1] + r2 * (b * x[0] + a * x[1]))
    if kind is ca.MX:
        return HopfProblem(x, ca.vertcat(*syms), F, names=("mu", "w", "a", "b"))
    return HopfProblem(x, syms, F)


SHIFT = np.array([1.0, -2.0, 0.5])


def embedded_field(x, mu, w, a, k, c):
    """3D: the planar form plus x3' = -c x3 + k r^2 and couplings x1 x3, x2 x3, shifted so
    that the fixed point moves with mu: x* = (1 + mu, -2 + mu^2, 0.5).

    Centre manifold x3 = (k/c) r^2 + O(r^4) (the system is rotation invariant), so the
    reduced normal form has Re(c1) = a + k/c: l1 = (a + k/c)/w with <q, q> = 1/2.
    """
    s = ca.vertcat(SHIFT[0] + mu, SHIFT[1] + mu ** 2, SHIFT[2])
    z = x - s
    r2 = z[0] ** 2 + z[1] ** 2
    return ca.vertcat(mu * z[0] - w * z[1] + a * z[0] * r2 + z[0] * z[2],
                      w * z[0] + mu * z[1] + a * z[1] * r2 + z[1] * z[2],
                      -c * z[2] + k * r2)


M = np.array([[2.0, 0.3, 0.0], [0.1, 1.0, 0.2], [0.0, 0.4, 1.5]])   # invertible, non-symmetric
EMB = {"mu": 0.3, "w": 1.7, "a": -0.6, "k": 0.5, "c": 2.0}
EMB_L1_HALF = (EMB["a"] + EMB["k"] / EMB["c"]) / EMB["w"]


def embedded_problem(form):
    x = ca.SX.sym("x", 3)
    syms = [ca.SX.sym(n) for n in EMB]
    g = embedded_field(x, *syms)
    if form == "explicit":
        return HopfProblem(x, syms, g)
    if form == "mass":        # M x' = M g(x): generalized problem A v = lambda M v
        return HopfProblem(x, syms, ca.mtimes(ca.DM(M), g), B=ca.DM(M), G=g)
    if form == "implicit":    # x' = M g(x) + (I - M) x'  <=>  M x' = M g(x)
        xd = ca.SX.sym("xd", 3)
        f = ca.mtimes(ca.DM(M), g) + ca.mtimes(ca.DM(np.eye(3) - M), xd)
        return HopfProblem.from_implicit(x, xd, syms, f)
    raise AssertionError(form)


def brusselator():
    """x' = a - (b + 1) x + x^2 y, y' = b x - x^2 y; Hopf at b = 1 + a^2, omega = a."""
    x = ca.SX.sym("x", 2)
    a, b = ca.SX.sym("a"), ca.SX.sym("b")
    F = ca.vertcat(a - (b + 1) * x[0] + x[0] ** 2 * x[1], b * x[0] - x[0] ** 2 * x[1])
    return HopfProblem(x, [a, b], F)


def bruss_start(a, db=0.4):
    b = 1 + a * a + db
    return np.array([a, b / a]), {"a": a, "b": b}


# ---------------------------------------------------------------------------------------------
# location and l1 on the normal forms
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("kind", [ca.SX, ca.MX])
def test_planar_normal_form_location_and_l1(kind):
    pr = planar_normal_form(kind)
    vals = {"mu": 0.25, "w": 1.7, "a": -0.6, "b": 0.4}
    hp = locate_hopf(pr, [0.0, 0.0], vals, "mu")
    assert hp.status == "converged", hp.message
    assert abs(hp["mu"]) < 1e-12
    assert hp.omega == pytest.approx(1.7, abs=1e-12)
    assert np.max(np.abs(hp.x)) < 1e-12
    assert hp.free == ("mu",)
    assert hp.crossing_rate["mu"] == pytest.approx(1.0, abs=1e-12)
    assert np.max(np.abs(hp.eigenvalues.real)) < 1e-12
    assert np.linalg.norm(hp.eigenvector) == pytest.approx(1.0)
    one = first_lyapunov(pr, hp)
    half = first_lyapunov(pr, hp, q_norm=0.5)
    assert one.status == half.status == "ok"
    assert half.l1 == pytest.approx(-0.6 / 1.7, rel=1e-12, abs=1e-14)
    assert one.l1 == pytest.approx(2 * -0.6 / 1.7, rel=1e-12, abs=1e-14)
    assert one.supercritical and one.criticality == "supercritical"
    # the sign follows a; a = 0 is degenerate (a Bautin point)
    sub = locate_hopf(pr, [0, 0], dict(vals, a=0.8), "mu")
    assert first_lyapunov(pr, sub).criticality == "subcritical"
    deg = locate_hopf(pr, [0, 0], dict(vals, a=0.0), "mu")
    assert first_lyapunov(pr, deg).criticality == "degenerate"


@pytest.mark.parametrize("form", ["explicit", "mass", "implicit"])
def test_embedded_normal_form_all_forms(form):
    pr = embedded_problem(form)
    x0 = SHIFT + np.array([0.3, 0.09, 0.0]) + 0.05      # fixed point of mu = 0.3, perturbed
    hp = locate_hopf(pr, x0, EMB, "mu")
    assert hp.status == "converged", hp.message
    assert abs(hp["mu"]) < 1e-12
    assert hp.omega == pytest.approx(EMB["w"], abs=1e-12)
    np.testing.assert_allclose(hp.x, SHIFT, atol=1e-12)
    # the generalized eigenvector solves A v = i omega B v
    _F, A, B = pr.linearisation(hp.x, hp.parameters)
    v = hp.eigenvector
    assert np.linalg.norm(A @ v - 1j * hp.omega * (B @ v)) < 1e-12
    assert hp.crossing_rate["mu"] == pytest.approx(1.0, abs=1e-10)
    crit = [e for e in hp.eigenvalues if abs(e.real) < 1e-10]
    assert len(crit) == 2 and min(e.real for e in hp.eigenvalues) == pytest.approx(-EMB["c"])
    ly = first_lyapunov(pr, hp, q_norm=0.5)
    assert ly.status == "ok", ly.message
    assert ly.l1 == pytest.approx(EMB_L1_HALF, rel=1e-12)
    assert first_lyapunov(pr, hp).l1 == pytest.approx(2 * EMB_L1_HALF, rel=1e-12)
    # the quadratic coupling contributes through A^-1 B(q, qbar) (the second term)
    assert ly.terms[1] == pytest.approx(EMB["k"] / EMB["c"] / EMB["w"], rel=1e-12)


def test_l1_needs_explicit_field_with_mass_matrix():
    x = ca.SX.sym("x", 3)
    syms = [ca.SX.sym(n) for n in EMB]
    g = embedded_field(x, *syms)
    Mg = ca.mtimes(ca.DM(M), g)
    pr = HopfProblem(x, syms, Mg, B=ca.DM(M))
    hp = locate_hopf(pr, SHIFT, EMB, "mu")
    assert hp.status == "converged"
    with pytest.raises(ValueError, match="`G`"):
        first_lyapunov(pr, hp)
    wrong = HopfProblem(x, syms, Mg, B=ca.DM(M), G=Mg)       # not the explicit field
    ly = first_lyapunov(wrong, locate_hopf(wrong, SHIFT, EMB, "mu"))
    assert ly.status == "inconsistent" and np.isnan(ly.l1) and "explicit" in ly.message


# ---------------------------------------------------------------------------------------------
# Newton: quadratic convergence
# ---------------------------------------------------------------------------------------------
def _assert_quadratic(hist, floor=1e-13, C=10.0):
    hist = np.asarray(hist)
    assert hist[-1] <= 1e-12
    pairs = [(e0, e1) for e0, e1 in zip(hist[:-1], hist[1:]) if e1 > floor]
    assert len(pairs) >= 2, hist
    for e0, e1 in pairs:
        assert e1 <= C * e0 ** 2, hist
    # observed orders log(e_{k+1}) / log(e_k) on the last steps above the floor
    small = [(e0, e1) for e0, e1 in pairs if e0 < 1e-2]
    assert small, hist
    for e0, e1 in small:
        assert np.log(e1) / np.log(e0) > 1.8, hist


def test_newton_converges_quadratically_brusselator():
    pr = brusselator()
    x0, vals = bruss_start(1.3, db=0.4)
    hp = locate_hopf(pr, x0, vals, "b")
    assert hp.status == "converged"
    assert len(hp.residual_history) == hp.iterations + 1 and hp.iterations >= 4
    _assert_quadratic(hp.residual_history)


def test_newton_converges_quadratically_generalized():
    pr = embedded_problem("mass")
    hp = locate_hopf(pr, SHIFT + 0.2, dict(EMB, mu=0.5), "mu")
    assert hp.status == "converged"
    _assert_quadratic(hp.residual_history)


# ---------------------------------------------------------------------------------------------
# the Brusselator: l1 against an independent SymPy computation
# ---------------------------------------------------------------------------------------------
def _brusselator_l1_sympy(a_val):
    """l1 (with <q, q> = 1) from Guckenheimer & Holmes (1983) eq. (3.4.11).

    Change coordinates x - x0 = P (u, v) with J P = P [[0, -w], [w, 0]]; for u' = -w v + f,
    v' = w u + g, GH's a = (f_uuu + f_uvv + g_uuv + g_vvv)/16 + (f_uv (f_uu + f_vv)
    - g_uv (g_uu + g_vv) - f_uu g_uu + f_vv g_vv)/(16 w) is Re(c1) in z = u + i v, i.e.
    Kuznetsov's l1 = a/w for q = (P1 - i P2)/2; l1 scales with |q|^2.
    """
    A = sp.nsimplify(a_val)
    B = 1 + A ** 2
    x, y, u, v = sp.symbols("x y u v")
    F = sp.Matrix([A - (B + 1) * x + x ** 2 * y, B * x - x ** 2 * y])
    x0 = sp.Matrix([A, B / A])
    J = F.jacobian([x, y]).subs({x: x0[0], y: x0[1]})
    w = A
    qe = sp.Matrix([J[0, 1], sp.I * w - J[0, 0]])          # J qe = i w qe
    assert sp.simplify(J * qe - sp.I * w * qe) == sp.zeros(2, 1)
    P1 = qe.applyfunc(sp.re)
    P2 = -qe.applyfunc(sp.im)
    P = P1.row_join(P2)
    assert sp.simplify(P.inv() * J * P - sp.Matrix([[0, -w], [w, 0]])) == sp.zeros(2, 2)
    X = x0 + P * sp.Matrix([u, v])
    UV = P.inv() * F.subs({x: X[0], y: X[1]}, simultaneous=True)
    f = sp.expand(UV[0] + w * v)
    g = sp.expand(UV[1] - w * u)
    d = lambda e, *s: sp.diff(e, *s).subs({u: 0, v: 0})
    a_gh = (d(f, u, u, u) + d(f, u, v, v) + d(g, u, u, v) + d(g, v, v, v)) / 16 + (
        d(f, u, v) * (d(f, u, u) + d(f, v, v)) - d(g, u, v) * (d(g, u, u) + d(g, v, v))
        - d(f, u, u) * d(g, u, u) + d(f, v, v) * d(g, v, v)) / (16 * w)
    q_norm2 = (P1.dot(P1) + P2.dot(P2)) / 4
    return float(sp.nsimplify(a_gh / w / q_norm2))


@pytest.mark.parametrize("a", [0.7, 1.3, 2.0])
def test_brusselator_hopf_and_l1(a):
    pr = brusselator()
    x0, vals = bruss_start(a)
    hp = locate_hopf(pr, x0, vals, "b")
    assert hp.status == "converged"
    assert hp["b"] == pytest.approx(1 + a * a, abs=1e-12)
    assert hp.omega == pytest.approx(a, abs=1e-12)
    np.testing.assert_allclose(hp.x, [a, (1 + a * a) / a], atol=1e-12)
    assert hp.crossing_rate["b"] == pytest.approx(0.5, abs=1e-12)    # Re lambda = tr J / 2
    ly = first_lyapunov(pr, hp)
    ref = _brusselator_l1_sympy(a)
    assert ly.l1 == pytest.approx(ref, rel=1e-8)
    # and the closed form this gives, -(a^2 + 2) / (2 a (2 a^2 + 1)): supercritical
    assert ly.l1 == pytest.approx(-(a * a + 2) / (2 * a * (2 * a * a + 1)), rel=1e-12)
    assert ly.supercritical
    # the crossing rate in a: d(tr J / 2)/da = -a along the fixed-point branch
    hp_a = locate_hopf(pr, x0, dict(vals, a=a * 0.9), "a")
    assert hp_a.status == "converged" and hp_a.crossing_rate["a"] == pytest.approx(
        -hp_a["a"], abs=1e-10)


# ---------------------------------------------------------------------------------------------
# detection
# ---------------------------------------------------------------------------------------------
def _crossing_system():
    """Eigenvalues along s in [0, 5] of a rotated block-diagonal real matrix:

    pair 1: (s - 1) +- 2i                (Hopf at s = 1, destabilising)
    pair 2: (s - 2)(4 - s) +- 3i         (Hopf at s = 2, destabilising; s = 4, stabilising)
    pair 3: 0.01 - (s - 0.4)^2 +- 5i     (narrow band (0.3, 0.5) inside one grid interval)
    real:   s - 3                        (real crossing at s = 3)
    pair 4: -2 +- sqrt(2.7 - s)          (real below s = 2.7, a pair above: a coalescence
                                         in the left half-plane, not a crossing)
    real:   -4
    """
    rng = np.random.default_rng(7)
    Q, _ = np.linalg.qr(rng.standard_normal((10, 10)))

    def blk(re, im):
        return np.array([[re, -im], [im, re]])

    def eigs(s):
        D = np.zeros((10, 10))
        D[0:2, 0:2] = blk(s - 1, 2)
        D[2:4, 2:4] = blk((s - 2) * (4 - s), 3)
        D[4:6, 4:6] = blk(0.01 - (s - 0.4) ** 2, 5)
        D[6, 6] = s - 3
        D[7:9, 7:9] = [[-2.0, 1.0], [-(s - 2.7), -2.0]]     # -2 +- sqrt(2.7 - s)
        D[9, 9] = -4.0
        return np.linalg.eigvals(Q @ D @ Q.T)

    return eigs


def test_detect_crossings_kinds_and_agreement():
    search = detect_crossings(_crossing_system(), np.linspace(0.0, 5.0, 7))
    assert search.status == "ok", search.message
    got = [(c.kind, c.value, c.direction) for c in search]
    expected = [("complex-pair", 0.3, "destabilising"), ("complex-pair", 0.5, "stabilising"),
                ("complex-pair", 1.0, "destabilising"), ("complex-pair", 2.0, "destabilising"),
                ("real", 3.0, "destabilising"), ("complex-pair", 4.0, "stabilising")]
    assert len(got) == len(expected), [c.message for c in search]
    for c, (kind, value, direction) in zip(search, expected):
        assert c.kind == kind and c.direction == direction
        assert c.lo <= value <= c.hi and c.hi - c.lo <= 1e-9
        assert c.value == pytest.approx(value, abs=1e-9)
        assert c.agree and c.detected_by == ("count", "test"), c.message
        assert abs(c.count_hi - c.count_lo) == (2 if kind == "complex-pair" else 1)
    omegas = [c.omega for c in search]
    assert omegas[:4] == pytest.approx([5, 5, 2, 3], abs=1e-6) and omegas[4] is None
    assert omegas[5] == pytest.approx(3, abs=1e-6)
    assert search.evaluations == len(search.values) < 1000
    # without refinement the narrow band hides between grid points: brackets are the grid
    # intervals and the band (no change at the grid) is not seen
    coarse = detect_crossings(_crossing_system(), np.linspace(0.0, 5.0, 7), refine=False)
    assert [c.kind for c in coarse] == ["complex-pair", "complex-pair", "real", "complex-pair"]


def test_detect_crossings_no_crossing():
    search = detect_crossings(lambda s: np.array([-1 - s + 2j, -1 - s - 2j, -3.0]),
                              [0.0, 1.0, 2.0])
    assert len(search) == 0 and search.status == "ok" and "0 crossing" in search.message


def test_detection_then_location_brusselator():
    """Bracket along b with the eigenvalue detectors, then locate from the bracket; the
    neighbours on each side have the stability the crossing rate predicts."""
    pr = brusselator()
    a = 1.3

    def eigs(b):
        return pr.eigenvalues([a, b / a], {"a": a, "b": b})

    search = detect_crossings(eigs, np.linspace(1.0, 4.0, 5))
    (c,) = search
    assert c.kind == "complex-pair" and c.agree and c.direction == "destabilising"
    assert c.lo <= 1 + a * a <= c.hi and c.omega == pytest.approx(a, abs=1e-6)
    hp = locate_hopf(pr, [a, c.value / a], {"a": a, "b": c.value}, "b", omega0=c.omega)
    assert hp.status == "converged" and hp["b"] == pytest.approx(1 + a * a, abs=1e-12)
    assert hp.crossing_rate["b"] > 0
    assert np.max(eigs(hp["b"] - 1e-3).real) < 0 < np.max(eigs(hp["b"] + 1e-3).real)


def test_detect_crossings_flags_a_discontinuous_jump():
    """A pair that jumps across the axis (as at a region boundary of a piecewise model) changes
    the count but has no continuous zero: reported, but the detectors do not agree."""
    search = detect_crossings(lambda s: np.array([(-1.0 if s < 0.5 else 1.0) + 2j,
                                                  (-1.0 if s < 0.5 else 1.0) - 2j, -3.0]),
                              np.linspace(0.0, 1.0, 4))
    (c,) = search
    assert c.kind == "complex-pair" and c.detected_by == ("count",) and not c.agree
    assert c.lo < 0.5 <= c.hi and "no continuous zero" in c.message


# ---------------------------------------------------------------------------------------------
# continuation
# ---------------------------------------------------------------------------------------------
def test_continuation_brusselator_curve_and_bounds():
    pr = brusselator()
    hp = locate_hopf(pr, *bruss_start(1.0), "b")
    for direction, edge in ((1, 2.0), (-1, 0.5)):
        curve = continue_hopf(pr, hp, ("a", "b"), {"a": (0.5, 2.0), "b": (0.0, 10.0)},
                              step=0.1, direction=direction)
        assert curve.status == "bound", curve.message
        a, b = curve.values("a"), curve.values("b")
        assert len(a) > 5 and np.all(np.diff(a) * direction > 0)
        assert np.max(np.abs(b - (1 + a * a))) < 1e-9
        assert np.max(np.abs(curve.omegas - a)) < 1e-9
        np.testing.assert_allclose(curve.states[:, 0], a, atol=1e-9)
        (ev,) = curve.events
        assert ev.kind == "bound" and ev.parameter == "a" and ev.index == len(curve.points) - 1
        assert ev.point["a"] == edge and ev.point["b"] == pytest.approx(1 + edge ** 2, abs=1e-9)
    # each point agrees with a fresh location at its a
    pt = curve.points[3]
    fresh = locate_hopf(pr, pt.x, dict(pt.parameters, b=pt["b"] + 0.1), "b")
    assert fresh["b"] == pytest.approx(pt["b"], abs=1e-10)


def test_continuation_points_solve_the_augmented_system():
    """The chord corrector's points meet ``tol`` on the true residual and agree with Newton.

    Every point (large steps, so that the corrector iterates several times, and a tight
    tol) must satisfy F = 0 and A v = i omega v, carry its final residual <= tol, lie on
    the exact curve b = 1 + a^2, omega = a, and coincide with a fresh Newton location in b
    at its a (the previous, full-Newton corrector's answer).
    """
    pr = brusselator()
    hp = locate_hopf(pr, *bruss_start(1.0), "b")
    for tol, step in ((1e-11, 0.25), (1e-13, 0.1)):
        curve = continue_hopf(pr, hp, ("a", "b"), {"a": (0.5, 2.5)}, step=step, tol=tol)
        assert curve.status == "bound", curve.message
        assert len(curve.points) > 5
        for pt in curve.points[1:]:
            assert pt.status == "converged"
            assert pt.residual <= tol and pt.residual == pt.residual_history[-1]
            F, A, _B = pr.linearisation(pt.x, pt.parameters)
            v = pt.eigenvector
            assert np.linalg.norm(F) <= tol
            assert np.linalg.norm(A @ v - 1j * pt.omega * v) <= 10 * tol
            assert pt["b"] == pytest.approx(1 + pt["a"] ** 2, abs=1e3 * tol)
            assert pt.omega == pytest.approx(pt["a"], abs=1e3 * tol)
            fresh = locate_hopf(pr, pt.x, dict(pt.parameters, b=pt["b"] + 0.01), "b",
                                tol=1e-14)
            assert fresh.status == "converged"
            assert fresh["b"] == pytest.approx(pt["b"], abs=1e3 * tol)
            assert fresh.omega == pytest.approx(pt.omega, abs=1e3 * tol)


def test_continuation_fold_in_first_parameter():
    """Hopf curve p1 = p2^2 (mu = p1 - p2^2), with the fixed point moving: fold in p1 at 0."""
    x = ca.SX.sym("x", 2)
    p1, p2 = ca.SX.sym("p1"), ca.SX.sym("p2")
    z = x - ca.vertcat(p2, 0.5 * p1)
    r2 = z[0] ** 2 + z[1] ** 2
    mu = p1 - p2 ** 2
    F = ca.vertcat(mu * z[0] - 1.3 * z[1] - z[0] * r2, 1.3 * z[0] + mu * z[1] - z[1] * r2)
    pr = HopfProblem(x, [p1, p2], F)
    hp = locate_hopf(pr, [-1.0, 0.4], {"p1": 0.8, "p2": -1.0}, "p1")
    assert hp.status == "converged" and hp["p1"] == pytest.approx(1.0, abs=1e-12)
    curve = continue_hopf(pr, hp, ("p1", "p2"), {"p2": (-1.5, 1.0)}, step=0.1, direction=-1)
    assert curve.status == "bound", curve.message
    P1, P2 = curve.values("p1"), curve.values("p2")
    assert np.max(np.abs(P1 - P2 ** 2)) < 1e-9
    np.testing.assert_allclose(curve.states, np.column_stack([P2, 0.5 * P1]), atol=1e-9)
    kinds = [e.kind for e in curve.events]
    assert kinds == ["fold", "bound"]
    fold, bound = curve.events
    assert fold.parameter == "p1" and abs(fold.point["p2"]) < 1e-6 and abs(fold.point["p1"]) < 1e-9
    assert curve.points[fold.index] is fold.point
    assert bound.point["p2"] == 1.0 and bound.point["p1"] == pytest.approx(1.0, abs=1e-9)
    # the fold lies between points on either side of it
    assert P2[fold.index - 1] < fold.point["p2"] < P2[fold.index + 1]


def test_continuation_stop_predicate():
    pr = brusselator()
    hp = locate_hopf(pr, *bruss_start(1.0), "b")
    seen = []

    def leave(pt):
        seen.append(pt["a"])
        return "left the region a >= 0.8" if pt["a"] < 0.8 else None

    curve = continue_hopf(pr, hp, ("a", "b"), {"a": (0.1, 3.0)}, step=0.1, direction=-1,
                          stop=leave, stop_tol=1e-10)
    assert curve.status == "stopped" and "left the region" in curve.message
    (ev,) = curve.events
    assert ev.kind == "stop" and ev.message == "left the region a >= 0.8"
    assert 0.8 <= ev.point["a"] < 0.8 + 1e-8
    assert ev.outside is not None and ev.outside["a"] < 0.8
    assert curve.points[-1] is ev.point and min(curve.values("a")) >= 0.8


def test_continuation_closed_curve():
    """mu = 1 - p1^2 - p2^2: the Hopf curve is the unit circle, with folds in p1 at (+-1, 0)."""
    x = ca.SX.sym("x", 2)
    p1, p2 = ca.SX.sym("p1"), ca.SX.sym("p2")
    mu = 1 - p1 ** 2 - p2 ** 2
    F = ca.vertcat(mu * x[0] - 2 * x[1] - x[0] ** 3, 2 * x[0] + mu * x[1] - x[1] ** 3)
    pr = HopfProblem(x, [p1, p2], F)
    hp = locate_hopf(pr, [0, 0], {"p1": 0.0, "p2": 0.8}, "p2")
    curve = continue_hopf(pr, hp, ("p1", "p2"), step=0.2)
    assert curve.status == "closed", curve.message
    r = np.hypot(curve.values("p1"), curve.values("p2"))
    assert np.max(np.abs(r - 1)) < 1e-9
    folds = [e.point["p1"] for e in curve.events if e.kind == "fold"]
    assert sorted(folds) == pytest.approx([-1.0, 1.0], abs=1e-9)


# ---------------------------------------------------------------------------------------------
# status and errors
# ---------------------------------------------------------------------------------------------
def test_non_convergence_and_singularity_are_statuses():
    pr = planar_normal_form()
    vals = {"mu": 0.25, "w": 1.7, "a": -0.6, "b": 0.4}
    short = locate_hopf(brusselator(), *bruss_start(1.3), "b", max_iter=1)
    assert short.status == "not-converged" and "1 iterations" in short.message
    assert np.isfinite(short.omega) and np.isfinite(short.residual)
    # the cubic coefficient does not move the eigenvalues: augmented Jacobian singular
    sing = locate_hopf(pr, [0, 0], dict(vals, mu=0.1), "a")
    assert sing.status == "singular" and "singular" in sing.message
    on = locate_hopf(pr, [0, 0], dict(vals, mu=0.0), "a")      # a Hopf point, not isolated in a
    assert on.status == "singular" and "not isolated in `a`" in on.message
    # no complex pair at the initial guess
    x = ca.SX.sym("x", 2)
    s = ca.SX.sym("s")
    real = HopfProblem(x, [s], ca.vertcat(-x[0] + s, -2 * x[1]))
    nopair = locate_hopf(real, [0, 0], {"s": 1.0}, "s")
    assert nopair.status == "not-converged" and "no complex eigenvalue" in nopair.message
    with pytest.raises(ValueError, match="not converged"):
        first_lyapunov(pr, sing)


def test_bad_input_raises_value_error_naming_things():
    pr = brusselator()
    x0, vals = bruss_start(1.0)
    with pytest.raises(ValueError, match="`c`"):
        locate_hopf(pr, x0, dict(vals, c=1.0), "b")
    with pytest.raises(ValueError, match="`b`"):
        locate_hopf(pr, x0, {"a": 1.0}, "a")                     # missing value, no defaults
    with pytest.raises(ValueError, match="`mach`"):
        locate_hopf(pr, x0, vals, "mach")
    with pytest.raises(ValueError, match="2 entries"):
        locate_hopf(pr, [1.0], vals, "b")
    hp = locate_hopf(pr, x0, vals, "b")
    with pytest.raises(ValueError, match="`a`.*empty or reversed"):
        continue_hopf(pr, hp, ("a", "b"), {"a": (2.0, 0.5)})
    with pytest.raises(ValueError, match="`a`.*empty or reversed"):
        continue_hopf(pr, hp, ("a", "b"), {"a": (1.0, 1.0)})
    with pytest.raises(ValueError, match="`zeta`"):
        continue_hopf(pr, hp, ("a", "zeta"))
    with pytest.raises(ValueError, match="distinct"):
        continue_hopf(pr, hp, ("a", "a"))
    with pytest.raises(ValueError, match="outside its bounds"):
        continue_hopf(pr, hp, ("a", "b"), {"a": (1.5, 2.0)})
    with pytest.raises(ValueError, match="reversed"):
        detect_crossings(lambda s: np.array([-1.0]), [1.0, 0.0])
    with pytest.raises(ValueError, match="at least 2"):
        detect_crossings(lambda s: np.array([-1.0]), [])
    x = ca.SX.sym("x", 2)
    a, z = ca.SX.sym("a"), ca.SX.sym("z")
    with pytest.raises(ValueError, match="`F` depends on symbols other than.*`z`"):
        HopfProblem(x, [a], ca.vertcat(a * x[0], z * x[1]))
    with pytest.raises(ValueError, match="duplicate parameter names: `a`"):
        HopfProblem(x, ca.SX.sym("p", 2), x, names=("a", "a"))


def test_batched_samples_equal_single_samples():
    """The vectorised classification of a batch of eigenvalue sets (_samples) gives exactly
    what the one-at-a-time _sample gives: counts, ordered pair real/imaginary parts, ordered
    real eigenvalues and the test functions (random spectra with real eigenvalues, pairs,
    ties and a pair at re_tol)."""
    from aeroflutter.solvers.bifurcation.detection import _sample, _samples

    rng = np.random.default_rng(3)
    sets = []
    for k in range(40):
        re = rng.standard_normal(3)
        im = np.abs(rng.standard_normal(3)) + 0.1
        reals = rng.standard_normal(4)
        if k % 7 == 0:
            re[1] = re[0]                       # tie between two pairs
        if k % 5 == 0:
            reals[:] = 0.0                      # all on the axis
        lam = np.concatenate([re + 1j * im, re - 1j * im, reals])
        sets.append(rng.permutation(lam))
    sets.append(np.zeros(10, complex))           # no pair at all
    batch = _samples(sets, 0.0, 1e-9)
    for lam, b in zip(sets, batch):
        a = _sample(lambda _v: lam, None, 0.0, 1e-9)
        assert a.count == b.count and a.psi == b.psi and a.psi_r == b.psi_r
        assert a.pair_pos == b.pair_pos and a.real_pos == b.real_pos
        np.testing.assert_array_equal(a.pair_re, b.pair_re)
        np.testing.assert_array_equal(a.pair_im, b.pair_im)
        np.testing.assert_array_equal(a.real_re, b.real_re)


def test_data_inputs_and_bind_share_the_compiled_functions():
    """A problem with ``data`` (fixed numeric inputs, never free): the Brusselator with a as
    data. Its Hopf point is b = 1 + a^2 (exact), located to 1e-10 for the data value bound;
    bind() gives another data value without a rebuild (the same compiled objects) and the
    other exact answer; the named parameters exclude the data, and bad data is refused."""
    x, b, a = ca.SX.sym("x", 2), ca.SX.sym("b"), ca.SX.sym("a")
    F = ca.vertcat(a - (b + 1) * x[0] + x[0] ** 2 * x[1], b * x[0] - x[0] ** 2 * x[1])
    pr = HopfProblem(x, [b], F, data=a, data_values=[1.0])
    assert pr.names == ("b",)
    aug = pr._aug((0,))
    for av in (1.0, 2.0):
        prb = pr.bind([av])
        np.testing.assert_array_equal(prb.data_values, [av])
        hp = locate_hopf(prb, [av, (1 + av ** 2 + 0.3) / av], {"b": 1 + av ** 2 + 0.3}, "b")
        assert hp.status == "converged"
        assert hp["b"] == pytest.approx(1 + av ** 2, abs=1e-10)
        assert hp.omega == pytest.approx(av, abs=1e-10)
        assert prb._aug((0,)) is aug and prb._lin is pr._lin
    with pytest.raises(ValueError, match="data_values"):
        pr.bind([1.0, 2.0])
    with pytest.raises(ValueError, match="data_values"):
        HopfProblem(x, [b], F, data=a)
    with pytest.raises(ValueError, match="`data_values` given without `data`"):
        HopfProblem(x, [b], F, data_values=[1.0])
    with pytest.raises(ValueError, match="other than"):
        HopfProblem(x, [b], F)                     # a is neither a parameter nor data


def test_pencil_eigenvalues_standard_and_qz_paths():
    """_pencil_eig: a well-conditioned B is solved as B^-1 A (eigenvalues equal QZ's to
    1e-12 relative, eigenvectors satisfy A v = lambda B v to 1e-12); a singular B goes to QZ,
    whose infinite eigenvalue the callers drop (HopfProblem.eigenvalues)."""
    from aeroflutter.solvers.bifurcation._linalg import _pencil_eig

    rng = np.random.default_rng(5)
    A = rng.standard_normal((6, 6))
    B = np.eye(6) + 0.2 * rng.standard_normal((6, 6))
    lam, V = _pencil_eig(A, B, vectors=True)
    ref = scipy.linalg.eigvals(A, B)
    d = np.abs(lam[:, None] - ref[None, :])
    assert d.min(axis=1).max() <= 1e-12 * np.abs(ref).max()
    assert np.abs(A @ V - (B @ V) * lam).max() <= 1e-12 * np.abs(lam).max() * 10
    Bs = B.copy()
    Bs[:, -1] = 0.0                                 # singular mass-like matrix
    lam_s = _pencil_eig(A, Bs)
    assert np.sum(~np.isfinite(lam_s)) >= 1
    np.testing.assert_allclose(np.sort_complex(lam_s[np.isfinite(lam_s)]),
                               np.sort_complex(scipy.linalg.eigvals(A, Bs)[np.isfinite(
                                   scipy.linalg.eigvals(A, Bs))]), rtol=1e-10)


def test_buffered_function_shapes_and_errors():
    """BufferedFunction returns column-major matrices in their shape, scalar and vector
    inputs of any array shape with the right size, and refuses a sparse output, a wrong
    input size and a wrong input count, naming the function and input."""
    from aeroflutter.casadi_buffers import BufferedFunction

    a, s = ca.SX.sym("a", 2), ca.SX.sym("s")
    f = ca.Function("f", [a, s], [ca.horzcat(a, s * a, a + 1), s * ca.sum1(a)], ["a", "s"],
                    ["M", "y"])
    M, y = BufferedFunction(f)(np.array([[1.0], [2.0]]), 3.0)
    np.testing.assert_array_equal(M, [[1, 3, 2], [2, 6, 3]])
    assert y.shape == (1, 1) and y[0, 0] == 9.0
    with pytest.raises(ValueError, match="'a' of 'f' needs 2 values"):
        BufferedFunction(f)([1.0, 2.0, 3.0], 1.0)
    with pytest.raises(ValueError, match="takes 2 inputs"):
        BufferedFunction(f)([1.0, 2.0])
    g = ca.Function("g", [a], [ca.diag(a)])          # sparse 2 x 2
    with pytest.raises(ValueError, match="sparse"):
        BufferedFunction(g)


def test_locate_hopf_many_equals_locate_hopf_start_by_start():
    """The batched Newton gives each start's locate_hopf point: the converged ones by the
    same full steps (equal to rounding: 1e-14 relative; on a compiled problem locate_hopf
    runs in the compiled Newton driver, whose LU rounds differently from LAPACK's, so a
    residual norm of the history moves by |J| times an iterate's rounding, about 1e-15
    absolute here: 1e-13 allowed), and the starts off the plain path (here: too few
    iterations, a singular augmented Jacobian) with locate_hopf's own status and message."""
    from aeroflutter.solvers.bifurcation.location import locate_hopf_many

    pr = brusselator()
    starts, values, omegas, vecs = [], [], [], []
    for a, db in ((0.7, 0.3), (1.3, 0.4), (2.0, -0.5), (1.1, 0.05), (1.6, 0.6)):
        x0, vals = bruss_start(a, db)
        _F, A, _B = pr.linearisation(x0, vals)
        lam, V = np.linalg.eig(A)
        i = int(np.argmax(lam.imag))
        starts.append(x0), values.append(vals), omegas.append(lam[i].imag), vecs.append(V[:, i])
    many = locate_hopf_many(pr, starts, values, "b", omegas, vecs)
    one = [locate_hopf(pr, x, v, "b", omega0=w, v0=q, eigenvalues=False, rates=False)
           for x, v, w, q in zip(starts, values, omegas, vecs)]
    assert len(many) == 5
    for m, o, vals in zip(many, one, values):
        assert m.status == o.status == "converged", (m.message, o.message)
        assert m.iterations == o.iterations
        assert m["b"] == pytest.approx(1 + vals["a"] ** 2, rel=1e-12)
        assert m["b"] == pytest.approx(o["b"], rel=1e-14)
        assert m.omega == pytest.approx(o.omega, rel=1e-14)
        np.testing.assert_allclose(m.x, o.x, rtol=1e-14)
        np.testing.assert_allclose(m.residual_history[:-1], o.residual_history[:-1],
                                   rtol=1e-8, atol=1e-13)
        assert m.eigenvalues is None and m.crossing_rate is None
    short = locate_hopf_many(pr, starts[:2], values[:2], "b", omegas[:2], vecs[:2],
                             max_iter=1)
    for m, x, v, w, q in zip(short, starts, values, omegas, vecs):
        ref = locate_hopf(pr, x, v, "b", omega0=w, v0=q, max_iter=1, eigenvalues=False,
                          rates=False)
        assert m.status == ref.status == "not-converged" and m.message == ref.message
    pn = planar_normal_form()
    vals = {"mu": 0.1, "w": 1.7, "a": -0.6, "b": 0.4}
    sing = locate_hopf_many(pn, [[0.0, 0.0]] * 2, [vals, dict(vals, mu=0.2)], "a",
                            [1.7, 1.7], [[1, -1j], [1, -1j]])
    assert [s.status for s in sing] == ["singular", "singular"]
    assert locate_hopf_many(pr, [], [], "b", [], []) == ()
    with pytest.raises(ValueError, match="`omega0s` must have 2 entries"):
        locate_hopf_many(pr, starts[:2], values[:2], "b", omegas[:1], vecs[:2])
