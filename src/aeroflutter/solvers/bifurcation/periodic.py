"""Periodic orbits of x' = f(x, lam) by orthogonal collocation (:class:`Collocation`).

Generic, with no model-specific code: the vector field is the explicit field ``G`` of a
:class:`~aeroflutter.solvers.bifurcation.problem.HopfProblem`, one of its named parameters is
the continuation parameter mu, the others and the data are fixed.

Discretisation (as AUTO and MatCont; Ascher, Mattheij & Russell 1995, ch. 5; Doedel,
Keller & Kernevez 1991). Time is scaled to tau = t / T in [0, 1], so that an orbit of period
T solves

    dx/dtau = T f(x(tau), mu),   x(0) = x(1)                                     (1)

On a mesh 0 = tau_0 < ... < tau_N = 1 the orbit is a continuous piecewise polynomial of
degree m, on interval j the Lagrange interpolant of its values at the m + 1 equally spaced
nodes tau_j + h_j i/m (i = 0..m; the last node of an interval is the first of the next, and
node N m is node 0: periodicity is built in). The residual of (1) vanishes at the m
Gauss-Legendre points of every interval (N m n equations: superconvergence O(h^2m) at the
mesh points). The phase is fixed by the integral phase condition

    int_0^1 <x(tau), x_ref'(tau)> dtau = 0                                        (2)

with x_ref the previous orbit of a branch (Doedel 1981), integrated by the same Gauss rule
(exact here: <x, x'> of a degree-m interpolant has degree 2m - 1). The unknowns
u = (x at the N m nodes, T) and the N m n + 1 equations (1)-(2) make a square system at
fixed mu. One CasADi function gives the residual and, at every collocation point, the exact
(AD) derivatives of the field, called through ``map``; the sparse Jacobian with respect to
(u, mu) is their chain-rule assembly into a fixed CSC layout (:meth:`Collocation._build`).
The mesh is equidistributed along a branch (:meth:`Collocation.remesh`).

Floquet multipliers are the eigenvalues of the monodromy matrix, condensed from the
collocation Jacobian: on interval j the collocation equations D_j [v_0; v_1..m] = 0 of the
variational equation dv/dtau = T A(x) v give the end node from the start node,
v_m = Phi_j v_0 with Phi_j = -(B_j^-1 A_j)[last block], and M = Phi_{N-1} ... Phi_0. One
multiplier is 1 (the direction x' of the orbit); its distance from 1 is returned as a
quality measure.

:class:`PeriodicDiscretisation` is the interface every discretisation implements (the
continuation in :mod:`.periodic_continuation` takes any of them).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Mapping, Protocol

import casadi as ca
import numpy as np
import scipy.sparse as sps
from numpy.polynomial.legendre import leggauss

from .problem import HopfProblem
from ..oscillation import section_returns
from ...resultview import result_type


class PeriodicDiscretisation(Protocol):
    """A discretisation of the periodic orbits of x' = f(x, mu) at fixed phase.

    ``u`` is the vector of unknowns, the period T its last entry; ``mu`` the continuation
    parameter.
    """

    size: int                          # length of u (includes the period T as its last entry)
    n: int                             # state dimension

    def residual(self, u, mu) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """r (size,), dr/du (size, size) dense or scipy.sparse, dr/dmu (size,): square at
        fixed mu, phase condition included."""

    def period(self, u) -> float:
        """The period T of ``u`` [model time]."""

    def profile(self, u, mu) -> tuple[np.ndarray, np.ndarray]:
        """t (k,), X (k, n) over one period, t[0] = 0, t[-1] = T."""

    def multipliers(self, u, mu) -> np.ndarray:
        """Floquet multipliers (n,), complex, trivial one included."""

    def accept(self, u, mu) -> None:
        """Called after each converged point (e.g. update the phase reference)."""


def _lagrange(nodes: np.ndarray, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Values L_i(s_k) and derivatives L_i'(s_k) (shape (len(nodes), len(points))) of the
    Lagrange basis on ``nodes`` at ``points``."""
    q = len(nodes)
    val = np.ones((q, len(points)))
    der = np.zeros((q, len(points)))
    for i in range(q):
        others = [nodes[j] for j in range(q) if j != i]
        denom = np.prod([nodes[i] - o for o in others])
        for k, s in enumerate(points):
            val[i, k] = np.prod([s - o for o in others]) / denom
            der[i, k] = sum(np.prod([s - o for jj, o in enumerate(others) if jj != ll])
                            for ll in range(len(others))) / denom
    return val, der


@result_type
@dataclass(frozen=True)
class SettledOrbit:
    """One period of the settled motion of a time response (:func:`orbit_from_trajectory`).

    Attributes
    ----------
    t : (k,) time from 0 to ``period`` [model time].
    x : (k, n) state over that period.
    period : the measured period [model time]; NaN unless status is "periodic".
    amplitude : half peak-to-peak of the tracked state over the last periods [its units].
    state : index of the tracked state (the one of largest variation in the tail).
    spread : relative spread max |T_i - T| / T of the last measured periods [1].
    status : "periodic" (the last periods agree to ``rtol``), "not-settled" (they do not,
        or too few of them), "equilibrium" (the motion decayed below ``floor``) or
        "diverged" (non-finite values).
    message : account of the outcome.
    """

    t: np.ndarray
    x: np.ndarray
    period: float
    amplitude: float
    state: int
    spread: float
    status: str
    message: str


def orbit_from_trajectory(t, x, *, periods: int = 4, rtol: float = 1e-3,
                          floor: float = 1e-8, state: int | None = None) -> SettledOrbit:
    """The last period of a settled oscillation ``x(t)`` (a starting orbit).

    The tracked state (``state``, default the one of largest peak-to-peak in the last third)
    is cut at its mid-level there (:func:`~aeroflutter.solvers.oscillation.section_returns`:
    linear interpolation between samples); the up-crossing times give the periods. The motion is periodic when the last ``periods`` periods agree to
    ``rtol`` (relative) and their peak-to-peak amplitudes too; the returned period is the
    mean of those periods, and the samples of the last one (shifted to start at 0).
    """
    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float)
    if x.ndim != 2 or x.shape[0] != t.size or t.size < 8:
        raise ValueError("`t` (k,) and `x` (k, n) must describe a trajectory of >= 8 samples")
    nan = float("nan")
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(t))):
        return SettledOrbit(t, x, nan, nan, -1, nan, "diverged", "the trajectory is not finite")
    tail = x[2 * t.size // 3:]
    ptp = tail.max(axis=0) - tail.min(axis=0)
    i = int(np.argmax(ptp)) if state is None else int(state)
    scale = 1.0 + float(np.abs(tail).max())
    if ptp[i] <= floor * scale:
        return SettledOrbit(t, x, nan, 0.5 * float(ptp[i]), i, nan, "equilibrium",
                            f"the motion decayed to a fixed point (peak-to-peak {ptp[i]:.3g})")
    y = x[:, i]
    sec = section_returns(t, x, i, 0.5 * (tail[:, i].max() + tail[:, i].min()),
                          cycles=periods)
    tc = sec.times
    if sec.status == "too-few":
        return SettledOrbit(t, x, nan, 0.5 * float(ptp[i]), i, nan, "not-settled",
                            f"only {max(tc.size - 1, 0)} full oscillations of state {i}; need "
                            f"{periods}")
    T, spread, ret = sec.period, sec.spread, sec.returns
    amps = [np.ptp(y[(t >= a) & (t <= b)]) for a, b in zip(ret[:-1], ret[1:])]
    amp_spread = float((max(amps) - min(amps)) / max(amps))
    if spread > rtol or amp_spread > rtol:
        return SettledOrbit(t, x, nan, 0.5 * float(ptp[i]), i, spread, "not-settled",
                            f"the last {periods} periods differ by {spread:.2g} (period) and "
                            f"{amp_spread:.2g} (amplitude), more than rtol {rtol:g}")
    a = tc[-2]
    sel = (t >= a - 1e-12 * T) & (t <= a + T + 1e-12 * T)
    ts = np.concatenate([[a], t[sel], [a + T]])
    xs = np.vstack([[np.interp(a, t, x[:, j]) for j in range(x.shape[1])], x[sel],
                    [[np.interp(a + T, t, x[:, j]) for j in range(x.shape[1])]]])
    keep = np.concatenate([[True], np.diff(ts) > 1e-12 * T])
    return SettledOrbit(ts[keep] - a, xs[keep], T, 0.5 * float(np.mean(amps)), i, spread,
                        "periodic", f"period {T:.10g} (last {periods} periods agree to "
                                    f"{spread:.2g}), amplitude {0.5 * np.mean(amps):.6g} of "
                                    f"state {i}")


class Collocation:
    """Orthogonal collocation of the periodic orbits of a problem's field (eqs. (1)-(2)).

    Implements :class:`PeriodicDiscretisation`.

    Parameters
    ----------
    problem : the problem; its explicit field ``G`` (F when B is the identity) is f.
    name : the continuation parameter (one of ``problem.names``).
    values : {name: value} of every parameter (the value of ``name`` is only a default).
    intervals : mesh intervals N (>= 2).
    degree : polynomial degree m on each interval (1..7); m Gauss points each.
    mesh : optional increasing (N + 1,) mesh from 0 to 1 (default uniform).
    """

    def __init__(self, problem: HopfProblem, name: str, values: Mapping, *,
                 intervals: int = 40, degree: int = 4, mesh=None):
        if problem.G is None:
            raise ValueError("periodic orbits need the explicit vector field `G` of the "
                             "problem")
        N, m = int(intervals), int(degree)
        if N < 2:
            raise ValueError(f"`intervals` must be >= 2, got {intervals}")
        if not 1 <= m <= 7:
            raise ValueError(f"`degree` must be between 1 and 7, got {degree}")
        if mesh is None:
            mesh = np.linspace(0.0, 1.0, N + 1)
        mesh = np.asarray(mesh, dtype=float)
        if mesh.shape != (N + 1,) or mesh[0] != 0 or mesh[-1] != 1 or np.any(np.diff(mesh) <= 0):
            raise ValueError(f"`mesh` must increase from 0 to 1 in {N + 1} points")
        self.problem, self.name = problem, name
        self.idx = problem.index(name)
        self.p = problem.parameter_vector(values)
        self.N, self.m = N, m
        self.n = n = problem.n
        self.nodes = N * m                      # distinct nodes (node N m is node 0)
        self.size = n * self.nodes + 1
        gx, gw = leggauss(m)
        self.gauss, self.weights = 0.5 * (gx + 1), 0.5 * gw
        self.s = np.linspace(0.0, 1.0, m + 1)   # interpolation nodes on an interval
        val, der = _lagrange(self.s, self.gauss)
        self._val, self._der = val, der
        self._set_mesh(mesh)

        self._Pval = self._spread(val)
        self._Pder = self._spread(der)
        # defect points: halfway between the interpolation nodes (not collocated)
        dval, dder = _lagrange(self.s, self.s[:-1] + 0.5 / m)
        self._build(self._Pval, self._Pder, self._spread(dval), self._spread(dder))
        self._dref = np.zeros(n * N * m)

    def _set_mesh(self, mesh):
        self.mesh = np.asarray(mesh, float)
        self.h = np.diff(self.mesh)
        self.tau = np.concatenate([self.mesh[j] + self.h[j] * self.s[:-1]
                                   for j in range(self.N)])

    def _spread(self, mat):
        """Sparse (nodes, N k) matrix applying ``mat`` ((m + 1, k): basis at k points) on
        every interval (node N m wraps to node 0)."""
        N, m = self.N, self.m
        rows, cols, data = [], [], []
        for j in range(N):
            for i in range(m + 1):
                node = (j * m + i) % self.nodes
                for k in range(mat.shape[1]):
                    rows.append(node)
                    cols.append(j * mat.shape[1] + k)
                    data.append(mat[i, k])
        return sps.csc_matrix((data, (rows, cols)), shape=(self.nodes, N * mat.shape[1]))

    # -- CasADi functions ---------------------------------------------------------------------
    def _build(self, Pval, Pder, Dval, Dder):
        """One CasADi function (u, mu, p, dref, h) -> (r, A, F, F_mu): the residual of
        (1)-(2) and, at every collocation point c, the exact derivatives A_c = df/dx and
        df/dmu of the field (``map`` over the points). The Jacobian is assembled from them
        by the chain rule, d r_c / d x_i = (L_i'(z_c) / h_c) I - T L_i(z_c) A_c,
        d r_c / dT = -f_c, d r_c / dmu = -T df/dmu (:meth:`residual`): the same numbers as
        the AD Jacobian of r, at the cost of one Jacobian of f per point (the AD Jacobian of
        the mapped residual costs one field evaluation per point and colour of the banded
        pattern, some 140 for model B). The mesh widths h are an input: remeshing needs no
        rebuild."""
        pr = self.problem
        kind = ca.MX
        n, N, m = self.n, self.N, self.m
        K = N * m
        xs = pr.x
        fx = ca.Function("f", [xs, pr._lam_ext], [pr.G])
        jx = ca.Function("jf", [xs, pr._lam_ext],
                         [pr.G, ca.densify(ca.jacobian(pr.G, xs)),
                          ca.densify(ca.jacobian(pr.G, pr._lam_ext[self.idx]))])
        fmap, jmap = fx.map(K), jx.map(K)
        u = kind.sym("u", self.size)
        mu = kind.sym("mu")
        p = kind.sym("p", pr._lam_ext.size1())
        dref = kind.sym("dref", n * K)
        h = kind.sym("h", N)
        hc = ca.reshape(ca.repmat(ca.reshape(h, 1, N), m, 1), 1, K)   # h_j per column
        X = ca.reshape(u[:-1], n, self.nodes)
        T = u[-1]
        pe = ca.vertcat(*[mu if i == self.idx else p[i] for i in range(p.size1())])

        def dm(S):
            S = S.tocsc()
            sp = ca.Sparsity(S.shape[0], S.shape[1], S.indptr.tolist(), S.indices.tolist())
            return ca.DM(sp, S.data.tolist())

        Xc = ca.mtimes(X, dm(Pval))
        Xd = ca.mtimes(X, dm(Pder)) / ca.repmat(hc, n, 1)
        Fc, Ac, Fmu = jmap(Xc, pe)
        R = ca.reshape(Xd - T * Fc, n * K, 1)
        wq = ca.DM(np.tile(self.weights, N)).T * hc
        phase = ca.dot(wq.T, ca.sum1(Xc * ca.reshape(dref, n, K)).T)
        res = ca.vertcat(R, phase)
        self._fun = ca.Function(f"{pr.name}_{self.name}_coll", [u, mu, p, dref, h],
                                [res, Ac, Fc, Fmu], ["u", "mu", "p", "dref", "h"],
                                ["r", "A", "f", "f_mu"])
        self._deriv = ca.Function("deriv", [u, h], [ca.reshape(Xd, n * K, 1)])
        Xe = ca.mtimes(X, dm(Dval))
        Xde = ca.mtimes(X, dm(Dder)) / ca.repmat(hc, n, 1)
        defect = Xde - T * fmap(Xe, pe)
        self._defect = ca.Function("defect", [u, mu, p, h],
                                   [ca.mmax(ca.fabs(defect)), ca.mmax(ca.fabs(T * Fc))])
        # scatter pattern of the blocks: rows c n + a, columns node_i(c) n + b
        c = np.arange(K)
        i = np.arange(m + 1)
        node = ((c // m)[:, None] * m + i[None, :]) % self.nodes           # (K, m + 1)
        a_, b_ = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
        self._rows = (c[:, None, None, None] * n + a_[None, None]).repeat(m + 1, 1).ravel()
        self._cols = (node[:, :, None, None] * n + b_[None, None]).ravel()
        self._lval = self._val[:, c % m].T                                 # (K, m + 1)
        self._lder = self._der[:, c % m].T
        self._pnode = node
        # the CSC layout of the assembled Jacobian, once: data in assembly order -> CSC order
        size = self.size
        prow = (node[:, :, None] * n + np.arange(n)[None, None]).ravel()
        rows = np.concatenate([self._rows, np.arange(n * K), np.full(prow.size, size - 1)])
        cols = np.concatenate([self._cols, np.full(n * K, size - 1), prow])
        # (the phase row sums the contributions of every collocation point of a node)
        key = cols.astype(np.int64) * size + rows
        uniq, self._slot = np.unique(key, return_inverse=True)
        self._indices = (uniq % size).astype(np.int32)
        self._indptr = np.searchsorted(uniq // size, np.arange(size + 1)).astype(np.int32)
        self._nnz = uniq.size
        self._last = None
        self._undo = None

    # -- protocol -----------------------------------------------------------------------------
    def residual(self, u, mu):
        """(r, dr/du sparse CSC, dr/dmu) at (u, mu) with the current phase reference."""
        n, K, size = self.n, self.N * self.m, self.size
        u = np.asarray(u, float)
        r, A, F, Fmu = self._fun(u, float(mu), self.p, self._dref, self.h)
        r = np.array(r).ravel()
        A = np.array(A).reshape(n, K, n).transpose(1, 0, 2)               # (K, n, n)
        T = u[-1]
        hc = np.repeat(self.h, self.m)
        eye = np.eye(n)
        blocks = (self._lder / hc[:, None])[:, :, None, None] * eye - \
            T * self._lval[:, :, None, None] * A[:, None]
        F = np.array(F).T.ravel()                                           # (K n,) c-major
        wq = np.tile(self.weights, self.N) * hc
        dref = self._dref.reshape(K, n)
        phase = (wq[:, None, None] * self._lval[:, :, None] * dref[:, None, :]).ravel()
        data = np.concatenate([blocks.ravel(), -F, phase])
        Ju = sps.csc_matrix((np.bincount(self._slot, weights=data, minlength=self._nnz),
                             self._indices, self._indptr), shape=(size, size))
        Jmu = np.concatenate([-T * np.array(Fmu).T.ravel(), [0.0]])
        self._last = (u.copy(), float(mu), Ju)
        return r, Ju, Jmu

    def period(self, u) -> float:
        return float(u[-1])

    def states(self, u) -> np.ndarray:
        """(N m, n) state at the distinct nodes (tau = :attr:`tau`)."""
        return np.asarray(u[:-1], float).reshape(self.nodes, self.n)

    def profile(self, u, mu=None, per_interval: int | None = None):
        """The orbit sampled through its polynomials (``per_interval`` points per interval,
        default 2 m) from t = 0 to T, both ends included."""
        q = 2 * self.m if per_interval is None else int(per_interval)
        X = self.states(u)
        s = np.arange(q) / q
        val, _der = _lagrange(self.s, s)
        ts, xs = [], []
        for j in range(self.N):
            idx = [(j * self.m + i) % self.nodes for i in range(self.m + 1)]
            xs.append(val.T @ X[idx])
            ts.append(self.mesh[j] + self.h[j] * s)
        ts.append([1.0])
        xs.append(X[:1])
        T = self.period(u)
        return np.concatenate(ts) * T, np.vstack(xs)

    def multipliers(self, u, mu) -> np.ndarray:
        """Floquet multipliers by condensation of the collocation Jacobian (module docstring)."""
        last = self._last
        u = np.asarray(u, float)
        if last is not None and last[1] == float(mu) and np.array_equal(last[0], u):
            Ju = last[2]            # the Jacobian of the last residual call (its phase row
        else:                       # is not used here)
            Ju = self.residual(u, mu)[1]
        Ju = Ju.tocsr()
        n, m = self.n, self.m
        M = np.eye(n)
        for j in range(self.N):
            rows = slice(j * m * n, (j + 1) * m * n)
            start = j * m
            block = Ju[rows][:, :n * self.nodes]
            A0 = block[:, start * n:(start + 1) * n].toarray()
            cols = np.concatenate([np.arange(((start + i) % self.nodes) * n,
                                             ((start + i) % self.nodes + 1) * n)
                                   for i in range(1, m + 1)])
            B = block[:, cols].toarray()
            Phi = -np.linalg.solve(B, A0)[-n:]
            M = Phi @ M
        return np.linalg.eigvals(M)

    def accept(self, u, mu) -> None:
        """The phase reference of eq. (2) becomes the orbit ``u``."""
        self._dref = np.array(self._deriv(np.asarray(u, float), self.h)).ravel()

    # -- more ---------------------------------------------------------------------------------
    def error_estimate(self, u, mu) -> float:
        """Relative defect max |x_tau - T f(x)| / max |T f(x)| of the piecewise polynomial
        halfway between its interpolation nodes (not collocated: O(h^m)); a coarse mesh
        shows as a large value."""
        d, s = self._defect(np.asarray(u, float), float(mu), self.p, self.h)
        return float(d) / max(float(s), 1e-300)

    def initial_guess(self, t, x) -> np.ndarray:
        """u from one period ``t`` (k,) from 0 to T, ``x`` (k, n) of an orbit (linear
        interpolation onto the nodes); the phase reference is set to it."""
        t = np.asarray(t, float)
        x = np.asarray(x, float)
        T = float(t[-1] - t[0])
        if not T > 0 or x.shape != (t.size, self.n):
            raise ValueError(f"`t` must increase over one period and `x` be ({t.size}, "
                             f"{self.n})")
        tau = (t - t[0]) / T
        X = np.column_stack([np.interp(self.tau, tau, x[:, i]) for i in range(self.n)])
        u = np.concatenate([X.ravel(), [T]])
        self.accept(u, self.p[self.idx])
        return u

    def evaluate(self, u, tau) -> np.ndarray:
        """(k, n) the piecewise polynomial of ``u`` at ``tau`` (k,) in [0, 1]."""
        tau = np.mod(np.asarray(tau, float), 1.0)
        X = self.states(u)
        j = np.clip(np.searchsorted(self.mesh, tau, side="right") - 1, 0, self.N - 1)
        sv = (tau - self.mesh[j]) / self.h[j]
        out = np.zeros((tau.size, self.n))
        for i in range(self.m + 1):
            others = [self.s[k] for k in range(self.m + 1) if k != i]
            li = np.prod([(sv - o) / (self.s[i] - o) for o in others], axis=0)
            out += li[:, None] * X[(j * self.m + i) % self.nodes]
        return out

    def remesh(self, u, *others):
        """Equidistribute the mesh for the orbit ``u`` (de Boor's criterion, as AUTO): the new
        mesh gives every interval the same share of int |x^(m)|^(1/m) dtau, with x^(m) the
        constant m-th derivative of each interval's polynomial (averaged over neighbours,
        floored at 1 % of its mean so that flat parts keep intervals). ``u`` and each of
        ``others`` (vectors of the same layout, e.g. a tangent's state part) are
        interpolated onto the new mesh; the phase reference too. Returns the new vectors."""
        X = self.states(u)
        Xe = np.vstack([X, X[:1]])
        m = self.m
        coef = np.array([(-1) ** (m - i) * math.comb(m, i) for i in range(m + 1)])
        dm = np.array([np.linalg.norm(coef @ Xe[j * m:j * m + m + 1]) / self.h[j] ** m
                       for j in range(self.N)]) * m ** m   # Delta^m = (h/m)^m x^(m)
        dens = dm ** (1.0 / m)
        dens = 0.5 * (dens + np.roll(dens, 1))
        dens = np.maximum(dens, 0.01 * dens.mean() + 1e-300)
        cum = np.concatenate([[0.0], np.cumsum(dens * self.h)])
        new = np.interp(np.linspace(0.0, cum[-1], self.N + 1), cum, self.mesh)
        new[0], new[-1] = 0.0, 1.0
        old = (self.mesh.copy(), self.h.copy(), self.tau.copy())
        outs = []
        for v in (u,) + others:
            vals = self.evaluate(v, np.concatenate([new[j] + (new[j + 1] - new[j]) *
                                                    self.s[:-1] for j in range(self.N)]))
            outs.append(np.concatenate([vals.ravel(), [v[-1]]]))
        self.mesh, self.h, self.tau = old
        self._undo = (self.mesh.copy(), self._dref.copy())
        self._set_mesh(new)
        self.accept(outs[0], self.p[self.idx])
        return tuple(outs)

    def restore_mesh(self) -> None:
        """Undo the last :meth:`remesh` (mesh and phase reference)."""
        if self._undo is not None:
            mesh, dref = self._undo
            self._set_mesh(mesh)
            self._dref = dref
            self._undo = None
