"""Model A runtime: parameters, presets, readings and the generated matrices of ``threedof``.

The equations are those of ``generated/threedof`` (derived in ``derivations/threedof``):
M q'' + C q' + (K_s + v^2 K_a) q = 0 with q = (alpha, beta, h), alpha nose-up, beta flap
trailing-edge down, h plunge down [rad, rad, m]. C = diag(c_alpha, c_beta, c_h) is the
optional structural viscous damping (not in seed 000: every preset sets it to zero).

Flutter with and without damping
--------------------------------
Undamped (C = 0, the seed), flutter onset is a coalescence of two frequencies: found exactly
by :meth:`ThreeDof.boundaries`. Damped, it is a generic Hopf point of x' = A(v) x in the
airspeed: located by :meth:`ThreeDof.flutter_hopf`. The two do not in general meet as the
damping goes to zero: steady aerodynamics make K(v) non-symmetric (circulatory), and a
small damping of a circulatory system has a finite destabilizing effect near the
coalescence (Ziegler's destabilization paradox). The limit depends on the damping
distribution; it is the coalescence speed only for distributions with y^T C x = 0 at the
coalescence (x, y the right and left eigenvectors of K - omega^2 M there); see
``tests/test_threedof_damping.py``.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields, replace
from functools import cached_property

import casadi as ca
import numpy as np

from ...casadi_buffers import BatchedFunction
from ...errors import backticked, finite_float
from ...kernels import check_kernel
from ...loader import load_model
from ...results import BoundarySearch, EigenSweep, Trajectory
from ...solvers.boundaries import find_boundaries
from ...solvers.eigen import eigenvalue_sweep
from ...solvers.bifurcation import HopfPoint, HopfProblem, locate_hopf
from ...solvers.bifurcation.scan import first_onset, scan_crossings, unresolved
from ...solvers.timeint import simulate_linear

MODEL_ID = "threedof"

_POSITIVE = ("b", "m", "I_alpha", "I_beta", "k_alpha", "k_beta", "k_h", "rho")
#: damping parameter of each DOF, and the stiffness and mass-matrix diagonal of that DOF
#: (critical damping of the DOF alone, the others locked: 2 sqrt(k M_ii))
DAMPING = {"alpha": ("c_alpha", "k_alpha", "I_alpha"), "beta": ("c_beta", "k_beta", "I_beta"),
           "h": ("c_h", "k_h", "m")}
_NONNEGATIVE = tuple(row[0] for row in DAMPING.values())
#: the polynomial stiffness coefficients (issue 11; derivations/threedof/quantities.py)
POLYNOMIAL = ("k_alpha3", "k_alpha5", "k_beta3", "k_beta5", "k_h3", "k_h5")


@dataclass(frozen=True)
class ThreeDofParameters:
    """Physical parameters of model A (per unit span), SI units, angles in radians.

    Field order equals the generated parameter vector ``p`` (tested). No field has a default:
    use a preset (:meth:`preset`) or give every value.

    Attributes
    ----------
    b : semichord [m].
    m : mass of airfoil and flap [kg/m].
    I_alpha : inertia of airfoil and flap about the elastic axis [kg m].
    I_beta : inertia of the flap about the hinge [kg m].
    S_alpha : static moment about the elastic axis, centre of mass aft positive [kg].
    S_beta : static moment of the flap about the hinge, aft positive [kg].
    k_alpha : pitch stiffness [N m/rad per m].
    k_beta : flap hinge stiffness [N m/rad per m].
    k_h : plunge stiffness [N/m per m].
    rho : air density [kg/m^3].
    a : elastic axis from mid-chord in semichords, aft positive [1], -1 < a < 1.
    c : flap hinge from mid-chord in semichords, aft positive [1], -1 < c < 1.
    c_alpha : viscous damping in pitch [N m s/rad per m], >= 0 (not in seed 000).
    c_beta : viscous damping of the flap hinge (on beta) [N m s/rad per m], >= 0.
    c_h : viscous damping in plunge [N s/m per m], >= 0.
    k_alpha3, k_alpha5 : coefficients of the polynomial restoring moment in pitch,
        k_alpha (alpha + k_alpha3 alpha^3 + k_alpha5 alpha^5) [1/rad^2, 1/rad^4] (not in seed
        000: 0 in every preset, the linear spring; > 0 hardening, < 0 softening).
    k_beta3, k_beta5 : the same for the flap hinge spring on beta [1/rad^2, 1/rad^4].
    k_h3, k_h5 : the same for the plunge spring on h [1/m^2, 1/m^4].

    The polynomial terms vanish with their Jacobian at the zero equilibrium, so
    :class:`ThreeDof` (the linear analyses at q = 0) does not depend on them; the nonlinear
    motion is that of ``System("threedof", ...)`` (e.g. ``simulate``).
    """

    b: float
    m: float
    I_alpha: float
    I_beta: float
    S_alpha: float
    S_beta: float
    k_alpha: float
    k_beta: float
    k_h: float
    rho: float
    a: float
    c: float
    c_alpha: float
    c_beta: float
    c_h: float
    k_alpha3: float
    k_alpha5: float
    k_beta3: float
    k_beta5: float
    k_h3: float
    k_h5: float

    def __post_init__(self):
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, bool) or not isinstance(value, (int, float, np.floating,
                                                                  np.integer)):
                raise ValueError(f"`{f.name}` must be a real number, got {value!r}")
            if not math.isfinite(float(value)):
                raise ValueError(f"`{f.name}` must be finite, got {value!r}")
            object.__setattr__(self, f.name, float(value))
        for name in _POSITIVE:
            if getattr(self, name) <= 0:
                raise ValueError(f"`{name}` must be > 0, got {getattr(self, name)!r}")
        for name in _NONNEGATIVE:
            if getattr(self, name) < 0:
                raise ValueError(f"`{name}` (viscous damping) must be >= 0, got "
                                 f"{getattr(self, name)!r}")
        for name, what in (("a", "elastic axis"), ("c", "flap hinge")):
            if not -1.0 < getattr(self, name) < 1.0:
                raise ValueError(f"`{name}` ({what} position in semichords) must lie on the "
                                 f"chord, -1 < {name} < 1, got {getattr(self, name)!r}")
        M = mass_matrix(self)
        try:
            np.linalg.cholesky(M)
        except np.linalg.LinAlgError:
            raise ValueError(
                "the mass matrix is not positive definite for these inertias: need "
                "`I_alpha`, `I_beta`, `m` large enough against `S_alpha`, `S_beta` "
                f"(eigenvalues {np.linalg.eigvalsh(M)})") from None

    # -- presets (seed 000, Table 3 and Section 4) ------------------------------------------
    @classmethod
    def _generated_preset(cls, name: str) -> "ThreeDofParameters":
        """A preset of the derivation (``derivations/threedof``, generated ``PRESETS``)."""
        return cls(**load_model(MODEL_ID).presets[name])

    @classmethod
    def seed_baseline(cls) -> "ThreeDofParameters":
        """Seed 000, Table 3 as printed (stiffness units read as N m/rad and N/m, spec); no
        structural damping (Table 3 lists none: c_alpha = c_beta = c_h = 0)."""
        return cls._generated_preset("seed-baseline")

    @classmethod
    def seed_cg_forward(cls) -> "ThreeDofParameters":
        """Seed 000, Section 4, Fig. 7: Table 3 with S_alpha at 10 % (0.008587 kg m)."""
        return cls._generated_preset("seed-cg-forward")

    @classmethod
    def seed_stiff_cg_forward(cls) -> "ThreeDofParameters":
        """Seed 000, Section 4, Figs. 8-10: S_alpha at 10 %, k_alpha and k_beta x 2.5."""
        return cls._generated_preset("seed-stiff-cg-forward")

    @classmethod
    def preset(cls, name: str) -> "ThreeDofParameters":
        try:
            return PRESETS[name]()
        except KeyError:
            raise ValueError(f"unknown preset `{name}`; choose one of "
                             f"{', '.join(sorted(PRESETS))}") from None

    def with_values(self, **changes) -> "ThreeDofParameters":
        """A copy with some fields changed (validated); unknown names raise ValueError."""
        names = {f.name for f in fields(self)}
        for key in changes:
            if key not in names:
                raise ValueError(f"unknown parameter `{key}`; parameters are "
                                 f"{', '.join(f.name for f in fields(self))}")
        return replace(self, **changes)

    def vector(self) -> np.ndarray:
        """The generated parameter vector ``p``, by name in the generated order."""
        return np.array([getattr(self, n) for n in load_model(MODEL_ID).parameter_names],
                        dtype=float)

    @property
    def polynomial(self) -> bool:
        """True when any polynomial stiffness coefficient (k_alpha3 ... k_h5) is non-zero."""
        return any(getattr(self, name) != 0 for name in POLYNOMIAL)

    # -- damping ------------------------------------------------------------------------------
    @property
    def damped(self) -> bool:
        """True when any damper (c_alpha, c_beta, c_h) is non-zero."""
        return any(getattr(self, name) != 0 for name in _NONNEGATIVE)

    def critical_damping(self) -> dict:
        """{parameter: 2 sqrt(k M_ii)}: the critical damping of each DOF alone (the other two
        locked), e.g. c_alpha_crit = 2 sqrt(k_alpha I_alpha) [N m s/rad per m, N s/m per m]."""
        return {c: 2.0 * math.sqrt(getattr(self, k) * getattr(self, mii))
                for c, k, mii in DAMPING.values()}

    def damping_ratios(self) -> dict:
        """{dof: c / c_crit} of each DOF alone (see :meth:`critical_damping`) [1]."""
        crit = self.critical_damping()
        return {dof: getattr(self, c) / crit[c] for dof, (c, _k, _m) in DAMPING.items()}

    def with_damping_ratios(self, **zetas) -> "ThreeDofParameters":
        """A copy with dampers set from damping ratios of each DOF alone, by DOF name.

        ``with_damping_ratios(alpha=0.01, h=0.02)`` sets c_alpha = 0.01 * 2 sqrt(k_alpha
        I_alpha) and c_h = 0.02 * 2 sqrt(k_h m); DOFs not named keep their damper. With the
        other two DOFs locked, a DOF so damped has the eigenvalues -zeta omega +- i omega
        sqrt(1 - zeta^2) at v = 0, omega = sqrt(k / M_ii).
        """
        crit = self.critical_damping()
        changes = {}
        for dof, zeta in zetas.items():
            if dof not in DAMPING:
                raise ValueError(f"unknown DOF `{dof}` for a damping ratio; DOFs are "
                                 f"{', '.join(DAMPING)}")
            if isinstance(zeta, bool) or not isinstance(zeta, (int, float, np.floating,
                                                               np.integer)) \
                    or not math.isfinite(float(zeta)) or zeta < 0:
                raise ValueError(f"damping ratio of `{dof}` must be finite and >= 0, got "
                                 f"{zeta!r}")
            name = DAMPING[dof][0]
            changes[name] = float(zeta) * crit[name]
        return self.with_values(**changes)

    def as_dict(self) -> dict:
        return asdict(self)


PRESETS = {
    "seed-baseline": ThreeDofParameters.seed_baseline,
    "seed-cg-forward": ThreeDofParameters.seed_cg_forward,
    "seed-stiff-cg-forward": ThreeDofParameters.seed_stiff_cg_forward,
}


@dataclass(frozen=True)
class ThreeDofOptions:
    """Readings of seed 000 where the extraction is ambiguous (defaults = derived).

    Attributes
    ----------
    lift_sign : "derived" (Q_h = -L from virtual work with h down) or "printed" (Q_h = +L,
        as the extracted eqs. 11-12 read).
    flap_beta_constant : "rho8" (derived, eq. 37) or "rho7" (eq. 38 as extracted).
    hinge_moment_sign : "derived" (eq. 37) or "flipped" (the aerodynamic hinge moment
        negated, a reading of the signs lost from Table 2's rho7, rho8 and eq. 36).

    The readings are the first entries of the generated options; the options after them
    (``aero``, ``inflow_states``, ``wagner_fit``) choose the aerodynamic model, i.e. the
    system of :class:`~aeroflutter.System` (``System("threedof", options={"aero":
    "wagner"})``), and are not fields here: :class:`ThreeDof` is the steady section, whose
    functions do not read them (:meth:`codes` gives them their defaults).
    """

    lift_sign: str = "derived"
    flap_beta_constant: str = "rho8"
    hinge_moment_sign: str = "derived"

    def __post_init__(self):
        table = {row[0]: row for row in load_model(MODEL_ID).options}
        for f in fields(self):
            values = table[f.name][1]
            if getattr(self, f.name) not in values:
                raise ValueError(f"option `{f.name}` must be one of {', '.join(values)}, got "
                                 f"{getattr(self, f.name)!r}")

    @classmethod
    def from_pairs(cls, pairs: dict) -> "ThreeDofOptions":
        names = {f.name for f in fields(cls)}
        aero = {row[0] for row in load_model(MODEL_ID).options} - names
        for key in pairs:
            if key in aero:
                raise ValueError(f"option `{key}` chooses the aerodynamic system of the generic "
                                 f"commands (`aeroflutter flutter {MODEL_ID} --option "
                                 f"{key}=...`); the readings here are "
                                 f"{', '.join(sorted(names))}")
            if key not in names:
                raise ValueError(f"unknown option `{key}`; options are {', '.join(sorted(names))}")
        return cls(**pairs)

    def codes(self) -> np.ndarray:
        """The generated option vector ``o`` (index of each value in its table row): the
        readings, then the defaults of the aerodynamic-model options."""
        return np.array([values.index(getattr(self, name, default)) for name, values, default,
                         _doc in load_model(MODEL_ID).options], dtype=float)

    def as_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def all_readings(cls):
        """Every combination of readings, derived first: [(label, options), ...]."""
        names = {f.name for f in fields(cls)}
        table = [row for row in load_model(MODEL_ID).options if row[0] in names]
        combos = [{}]
        for name, values, _default, _doc in table:
            combos = [dict(c, **{name: v}) for c in combos for v in values]
        out = []
        for combo in combos:
            opts = cls(**combo)
            changed = [f"{k}={v}" for k, v in combo.items() if v != getattr(cls(), k)]
            out.append(("derived" if not changed else ", ".join(changed), opts))
        return out


def _speed(v) -> float:
    """The airspeed as a finite float; a NaN or infinite speed is a ValueError naming it."""
    return finite_float(v, "the speed `v`")


def _finite_at(matrix: np.ndarray, v, what: str) -> np.ndarray:
    """``matrix`` if finite; else a ValueError naming the speed `v` (v^2 times the
    parameters overflowed the float range)."""
    if not np.all(np.isfinite(matrix)):
        raise ValueError(f"{what} is not finite at the speed `v` = {float(v):g} m/s: v^2 times "
                         "the aerodynamic terms overflows the float range (check `v` and the "
                         "parameters)")
    return matrix


def mass_matrix(params: ThreeDofParameters) -> np.ndarray:
    """M (3x3) from the generated ``threedof_mass``."""
    fn = load_model(MODEL_ID).function(f"{MODEL_ID}_mass")
    return np.asarray(fn(p=params.vector())["M"], dtype=float)


class ThreeDof:
    """Model A with fixed parameters, readings and locked DOFs, evaluated numerically.

    Parameters
    ----------
    params : ThreeDofParameters
    options : ThreeDofOptions, default derived readings
    lock : names of DOFs held at zero, e.g. ``("beta",)`` for the pitch/plunge section.
    kernel : "compiled", "vm" or "auto" (None: ``$AEROFLUTTER_KERNEL``, default auto): the
        path of the batched state matrices and of the Hopf problem's evaluations
        (:mod:`aeroflutter.kernels`).
    """

    def __init__(self, params: ThreeDofParameters, options: ThreeDofOptions | None = None,
                 lock=(), *, kernel=None):
        self.kernel = check_kernel(kernel)
        self.generated = load_model(MODEL_ID)
        self.params = params
        self.options = options if options is not None else ThreeDofOptions()
        lock = tuple(lock)
        for name in lock:
            if name not in self.generated.dofs:
                raise ValueError(f"cannot lock `{name}`: DOFs are "
                                 f"{', '.join(self.generated.dofs)}")
        self.keep = tuple(i for i, d in enumerate(self.generated.dofs) if d not in lock)
        if not self.keep:
            raise ValueError("cannot lock every DOF")
        self.lock = lock
        self.dofs = tuple(self.generated.dofs[i] for i in self.keep)
        self._p = params.vector()
        self._o = self.options.codes()

    @cached_property
    def _first_order(self):
        return self.generated.module.first_order_functions(list(self.keep))

    @property
    def state_matrix_function(self):
        """CasADi function A(v, p, o) of the retained DOFs (eq. 39 form)."""
        return self._first_order[f"{MODEL_ID}_state_matrix"]

    @property
    def jac_A_v_function(self):
        return self._first_order[f"{MODEL_ID}_jac_A_v"]

    def _sub(self, mat):
        mat = np.asarray(mat, dtype=float)
        idx = np.array(self.keep)
        return mat[np.ix_(idx, idx)]

    def mass(self) -> np.ndarray:
        """M of the retained DOFs [kg m^2/m ...]."""
        return self._sub(mass_matrix(self.params))

    def damping(self) -> np.ndarray:
        """C of the retained DOFs [N m s/rad per m, N s/m per m] (generated
        ``threedof_damping``; zero for the seed presets)."""
        fn = self.generated.function(f"{MODEL_ID}_damping")
        return self._sub(fn(p=self._p)["C"])

    @property
    def damping_parameters(self) -> tuple:
        """Names of the non-zero dampers acting on retained DOFs (locked DOFs' dampers do
        nothing)."""
        names = (DAMPING[d][0] for d in self.dofs)
        return tuple(n for n in names if getattr(self.params, n) != 0)

    def stiffness_parts(self):
        """(K_s, K_a) of the retained DOFs: K(v) = K_s + v^2 K_a."""
        fn = self.generated.function(f"{MODEL_ID}_stiffness_parts")
        out = fn(p=self._p, o=self._o)
        return self._sub(out["K_s"]), self._sub(out["K_a"])

    def stiffness(self, v: float) -> np.ndarray:
        fn = self.generated.function(f"{MODEL_ID}_stiffness")
        return _finite_at(self._sub(fn(v=_speed(v), p=self._p, o=self._o)["K"]), v, "K(v)")

    def state_matrix(self, v: float) -> np.ndarray:
        return _finite_at(np.asarray(self.state_matrix_function(v=_speed(v), p=self._p,
                                                                o=self._o)["A"], dtype=float),
                          v, "A(v)")

    def jac_A_v(self, v: float) -> np.ndarray:
        return _finite_at(np.asarray(self.jac_A_v_function(v=_speed(v), p=self._p, o=self._o)[
            "jac_A_v"], dtype=float), v, "dA/dv")

    def state_matrices(self, speeds) -> np.ndarray:
        """A at every speed (N, 2n, 2n), one batched CasADi call (``Function.map``)."""
        speeds = np.atleast_1d(np.asarray(speeds, dtype=float))
        if not np.all(np.isfinite(speeds)):
            raise ValueError("the speeds `v` must be finite")
        n2 = 2 * len(self.keep)
        (flat,) = self._state_matrix_batch(speeds, self._p, self._o)  # (n2, n2 N), side by side
        # a copy: the batch's output buffer is reused by its next call
        return np.ascontiguousarray(flat.reshape(n2, len(speeds), n2).transpose(1, 0, 2))

    @cached_property
    def _state_matrix_batch(self) -> BatchedFunction:
        """A(v) at many speeds per call (p and o shared), dense."""
        f = self.state_matrix_function
        ins = f.sx_in()
        dense = ca.Function(f"{f.name()}_dense", ins, [ca.densify(f.call(ins)[0])],
                            list(f.name_in()), list(f.name_out()))
        return BatchedFunction(dense, self.kernel, shared=[1, 2])

    # -- analyses -----------------------------------------------------------------------------
    def eigenvalues(self, speeds) -> EigenSweep:
        """Eigenvalues of A(v) along ``speeds`` [m/s], sorted into continuous branches."""
        return eigenvalue_sweep(self, speeds)

    def boundaries(self, v_min: float = 0.0, v_max: float = 100.0) -> BoundarySearch:
        """Every flutter and divergence boundary in [v_min, v_max] m/s (exact, see
        :mod:`aeroflutter.solvers.boundaries`) of the *undamped* system.

        The exact search works on M, K_s and K_a only (flutter onset = a coalescence of two
        frequencies). A model with a non-zero damper on a retained DOF is refused with a
        ``ValueError`` naming the damping parameters: damped flutter onset is a Hopf point,
        located by :meth:`flutter_hopf` (and it does not tend to the coalescence speed as the
        damping goes to zero, in general: see the module docstring).
        """
        damped = self.damping_parameters
        if damped:
            values = ", ".join(f"`{n}` = {getattr(self.params, n):g}" for n in damped)
            raise ValueError(
                f"boundaries() is the exact search of the undamped system (M, K_s, K_a) and "
                f"refuses a damped model ({values}): with damping, flutter onset is a Hopf "
                f"point, located by `flutter_hopf()` (command line: `aeroflutter threedof "
                f"hopf`); or set `c_alpha`, `c_beta`, `c_h` to 0 for the undamped boundaries")
        K_s, K_a = self.stiffness_parts()
        return find_boundaries(self.mass(), K_s, K_a, v_min=v_min, v_max=v_max, dofs=self.dofs)

    @cached_property
    def hopf_problem(self) -> HopfProblem:
        """Model A as a :class:`~aeroflutter.solvers.bifurcation.HopfProblem` in the airspeed.

        x' = F(x, v) = A(v) x with A the generated state matrix (damping included), state x
        = (retained coordinates, their rates), one parameter ``v`` [m/s]. The system is
        linear: x = 0 is the fixed point at every speed, and A is passed as the exact
        linearisation (its v-derivatives come from CasADi's AD of the generated graph).
        """
        x = ca.SX.sym("x", 2 * len(self.keep))
        v = ca.SX.sym("v")
        A = self.state_matrix_function(v, self._p, self._o)
        return HopfProblem(x, [v], ca.mtimes(A, x), A=A, name=f"{MODEL_ID}_hopf",
                           kernel=self.kernel)

    def flutter_hopf(self, v_guess: float | None = None, omega_guess: float | None = None,
                     v_range=(0.0, 100.0), tol: float | None = None,
                     max_iter: int = 30) -> HopfPoint:
        """Flutter onset of the damped model as a Hopf point in the airspeed (exact Newton).

        Parameters
        ----------
        v_guess : initial airspeed [m/s]. Default: the first destabilising complex-pair
            crossing bracketed (to 1e-9 of the range) by
            :func:`~aeroflutter.solvers.bifurcation.scan.scan_crossings` on the eigenvalues of
            A(v) over ``v_range`` on a 201-point initial grid (cheap detection, then Newton).
        omega_guess : initial frequency [rad/s]; default from the detection, or (with
            ``v_guess``) the complex eigenvalue of A(v_guess) closest to the imaginary axis.
        v_range : (v_min, v_max) searched when ``v_guess`` is None [m/s].
        tol : tolerance on the augmented residual 2-norm [1/s]; default 16 eps (|A(v0)|_F /
            omega0 + omega0), a small multiple of the round-off floor of the rows
            A v -+ i omega v with |v| = 1 (whose coordinate part is ~1/omega of its rate
            part); ~1e-11 1/s for the seed presets. The speed error is about the residual
            divided by ``crossing_rate["v"]``.
        max_iter : Newton iteration limit.

        Returns
        -------
        HopfPoint
            ``parameters["v"]`` the flutter speed [m/s], ``omega`` the flutter frequency
            [rad/s], ``eigenvector`` the flutter mode (coordinates then rates), ``x`` = 0,
            ``crossing_rate["v"]`` = d Re(lambda)/dv [1/(s m/s)], > 0 at an onset; ``status``
            "converged", "not-converged" (also when no crossing lies in ``v_range``: then
            the message says so) or "singular".

        Raises
        ------
        ValueError
            if no retained DOF is damped: undamped flutter onset is a coalescence (a double,
            defective eigenvalue), not a generic Hopf point; :meth:`boundaries` finds it
            exactly.
        """
        if not self.damping_parameters:
            raise ValueError("the model is undamped (`c_alpha`, `c_beta`, `c_h` are 0 on the "
                             "retained DOFs): its flutter onset is a coalescence, not a generic "
                             "Hopf point; use `boundaries()`, or set a damper (e.g. "
                             "`with_damping_ratios`)")
        problem = self.hopf_problem
        n2 = 2 * len(self.keep)
        if v_guess is None:
            lo, hi = (float(t) for t in v_range)
            if not (math.isfinite(lo) and math.isfinite(hi) and 0 <= lo < hi):
                raise ValueError(f"`v_range` must be finite with 0 <= v_min < v_max m/s, got "
                                 f"{v_range!r}")
            # cheap detection to a loose bracket (the pairs kept as brackets); Newton below
            search, pairs = scan_crossings(lambda v: np.linalg.eigvals(self.state_matrix(v)),
                                           np.linspace(lo, hi, 201), lambda cr: cr,
                                           xtol=1e-9 * (hi - lo))
            unstable0 = bool(search.counts.size and search.counts[0] > 0)
            onset = first_onset(pairs, not unstable0)
            why = unresolved(search, None if onset is None else onset.lo)
            if why is not None and not unstable0:
                return HopfPoint(parameters={"v": math.nan}, free=("v",), omega=math.nan,
                                 eigenvector=np.zeros(n2, complex), x=np.zeros(n2),
                                 residual=math.inf, residual_history=(), iterations=0,
                                 status="unresolved",
                                 message=f"v_range [{lo:g}, {hi:g}] m/s: {why} (`v_range`, "
                                 "--v-max on the command line; v is NaN: no onset located)")
            if onset is None:
                status = "unstable-at-start" if unstable0 else "no-crossing"
                why = (f"unstable already at v = {lo:g} m/s: the first crossing in the range "
                       "is not the onset" if unstable0 else
                       f"no destabilising complex-pair crossing in [{lo:g}, {hi:g}] m/s "
                       f"({search.message})")
                return HopfPoint(parameters={"v": math.nan}, free=("v",), omega=math.nan,
                                 eigenvector=np.zeros(n2, complex), x=np.zeros(n2),
                                 residual=math.inf, residual_history=(), iterations=0,
                                 status=status, message=why + " (v is NaN: no onset located)")
            v_guess = onset.value
            if omega_guess is None:
                omega_guess = onset.omega
        v_guess = float(v_guess)
        if not (math.isfinite(v_guess) and v_guess >= 0):
            raise ValueError(f"`v_guess` must be finite and >= 0 m/s, got {v_guess}")
        if tol is None:
            A0 = self.state_matrix(v_guess)
            if omega_guess is None:
                lam = np.linalg.eigvals(A0)
                lam = lam[lam.imag > 0]
                w0 = float(lam[np.argmin(np.abs(lam.real))].imag) if lam.size else 1.0
            else:
                w0 = abs(float(omega_guess))
            w0 = max(w0, 1.0)
            # round-off floor of the rows A v - i omega v with |v| = 1: the coordinate part of
            # v is ~1/omega of its rate part, so |A| enters divided by omega
            tol = 16 * np.finfo(float).eps * (float(np.linalg.norm(A0)) / w0 + w0)
        return locate_hopf(problem, np.zeros(n2), {"v": v_guess}, "v", omega0=omega_guess,
                           tol=tol, max_iter=max_iter)

    def simulate(self, speed: float, t_end: float, x0=None, **kwargs) -> Trajectory:
        """Time response from ``x0`` at ``speed`` [m/s].

        ``x0`` = retained coordinates then their rates; default 0.1 in the first retained
        coordinate (0.1 rad pitch, or 0.1 rad flap / 0.1 m plunge when alpha is locked).
        """
        if not (math.isfinite(speed) and speed >= 0):
            raise ValueError(f"`speed` must be finite and >= 0 m/s, got {speed}")
        if self.params.polynomial:
            raise ValueError("`ThreeDof.simulate` integrates the linear section; with polynomial "
                             "stiffness (" + backticked(POLYNOMIAL) + " not all "
                             "0) use `aeroflutter simulate threedof` or System(\"threedof\", "
                             "values=...).simulate")
        n = len(self.keep)
        if x0 is None:
            x0 = np.zeros(2 * n)
            x0[0] = 0.1
        return simulate_linear(self.state_matrix(speed), x0, t_end, speed, self.dofs, **kwargs)
