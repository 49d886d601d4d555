"""Model B (``lb16``) runtime parameters, readings and the resolved ``p`` and ``o`` vectors.

Model B is the pitch/plunge typical section of seed 001 (Peiro, Galvanetto &
Chantharasenawong) with the 16-state Leishman-Beddoes dynamic-stall model. This module holds
the plain-data side of it: the structure-and-flow parameters (:class:`LBParameters`), the
interpretation readings of ``docs/readings/lb16.md`` (:class:`LBOptions`) and :func:`resolve`,
which turns both, plus Table 1 at the Mach number (:func:`.table.table_row`), into the
generated parameter vector ``p`` and option vector ``o`` (integer codes) in the binding order
of the generated module (:mod:`.layout`). The runtime's grouping of ``p`` (LBParameters
fields, Table 1 ``P_FIELDS``, :data:`READING_NAMES`) and the LBOptions-to-option map are
checked at import to cover exactly the generated names.

Angles are radians inside; degrees only at the edges, with a ``_deg`` suffix. Lengths are
nondimensional in semichords unless stated otherwise; time constants are in semichords
(units of S = 2Vt/c).
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields, replace

import numpy as np

from ...errors import backticked
from .layout import OPTION_NAMES, OPTION_VALUES, PARAMETER_NAMES
from .table import MACH_RANGE, P_FIELDS, LBTableRow, table_row

#: Group 3 of ``p``: the numeric readings resolved from LBOptions by :func:`resolve`.
READING_NAMES = ("r", "alpha_1", "C_N1", "eta", "tau_v", "Tf_factor", "Tv_factor")

#: Spec item 16 calibration: U_xi = 2V/(c omega_xi) = 3.8 at M = 0.3, proportional to M.
U_XI_REFERENCE = 3.8
MACH_REFERENCE = 0.3

#: Spec items 1 and 15: the default structure, chord and speed of sound of ``from_spec``.
SPEC_DEFAULTS = {
    "x_theta": 0.25,
    "r_theta": 0.5,
    "a_h": -0.5,
    "zeta_xi": 0.0,
    "zeta_theta": 0.0,
    "c": 1.0,
    "a_sound": 340.3,
}

#: Kirchhoff factor ((1 + sqrt(f))/2)^2 at f = 0.7 (spec item 5).
KIRCHHOFF_FACTOR_AT_F07 = ((1.0 + math.sqrt(0.7)) / 2.0) ** 2


def _real(name: str, value, what: str = "parameter") -> float:
    """``value`` as a finite float, else a ValueError naming ``name``."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(
            value, (int, float, np.integer, np.floating)):
        raise ValueError(f"{what} `{name}` must be a real number, got {value!r}")
    out = float(value)
    if not math.isfinite(out):
        raise ValueError(f"{what} `{name}` must be finite, got {value!r}")
    return out


@dataclass(frozen=True)
class LBParameters:
    """Structure and flow parameters of model B (group 1 of ``p``), angles in radians.

    Field order equals the leading entries of the generated parameter vector ``p`` (checked
    at import against the generated ``PARAMETERS``). No field has a default: use
    :meth:`from_spec` for the spec's defaults or give every value. Nondimensionalisation of
    seed 001, Section 2: S = 2Vt/c, xi = h/b, U* = 2V/(c omega_theta),
    omega_bar = omega_xi/omega_theta, mu = m/(rho pi b^2).

    Attributes
    ----------
    theta0 : spring offset angle, zero spring moment at theta = theta0 [rad],
        -pi/2 < theta0 < pi/2.
    omega_bar : plunge-to-pitch natural frequency ratio omega_xi/omega_theta [1], > 0.
    mu : mass ratio m/(rho pi b^2) [1], > 0.
    U_star : reduced speed 2V/(c omega_theta) [1], > 0.
    x_theta : centre of mass aft of the elastic axis [semichords], |x_theta| < r_theta.
    r_theta : radius of gyration about the elastic axis [semichords], > 0.
    a_h : elastic axis aft of mid-chord [semichords], -1 < a_h < 1.
    zeta_xi : plunge viscous damping ratio [1], >= 0.
    zeta_theta : pitch viscous damping ratio [1], >= 0.
    M : free-stream Mach number [1], 0.3 <= M <= 0.8 (the range of Table 1).
    c : chord [m], > 0.
    a_sound : speed of sound [m/s], > 0; V = M a_sound and T_I = c/a_sound (spec item 1).

    Raises
    ------
    ValueError
        Any value non-finite or out of its range, naming the field in backticks. In particular
        |x_theta| >= r_theta makes the structural mass matrix singular or indefinite
        (b0 = (x_theta/r_theta)^2 - 1 = 0 at equality, Appendix A).
    """

    theta0: float
    omega_bar: float
    mu: float
    U_star: float
    x_theta: float
    r_theta: float
    a_h: float
    zeta_xi: float
    zeta_theta: float
    M: float
    c: float
    a_sound: float

    def __post_init__(self):
        for f in fields(self):
            object.__setattr__(self, f.name, _real(f.name, getattr(self, f.name)))
        if not -math.pi / 2 < self.theta0 < math.pi / 2:
            raise ValueError(f"parameter `theta0` (spring offset angle) must lie in (-90, 90) "
                             f"degrees, got {math.degrees(self.theta0)!r} degrees "
                             f"({self.theta0!r} rad)")
        for name, what in (("omega_bar", "frequency ratio omega_xi/omega_theta"),
                           ("mu", "mass ratio"), ("U_star", "reduced speed"),
                           ("r_theta", "radius of gyration"), ("c", "chord [m]"),
                           ("a_sound", "speed of sound [m/s]")):
            if getattr(self, name) <= 0:
                raise ValueError(f"parameter `{name}` ({what}) must be > 0, got "
                                 f"{getattr(self, name)!r}")
        if abs(self.x_theta) >= self.r_theta:
            b0 = (self.x_theta / self.r_theta) ** 2 - 1.0
            raise ValueError(
                f"parameter `x_theta` must satisfy |x_theta| < r_theta = {self.r_theta!r} "
                f"(otherwise the structural mass matrix is singular or indefinite: "
                f"b0 = (x_theta/r_theta)^2 - 1 = {b0!r} must be < 0), got {self.x_theta!r}")
        if not -1.0 < self.a_h < 1.0:
            raise ValueError(f"parameter `a_h` (elastic axis aft of mid-chord, semichords) "
                             f"must lie on the chord, -1 < a_h < 1, got {self.a_h!r}")
        for name in ("zeta_xi", "zeta_theta"):
            if getattr(self, name) < 0:
                raise ValueError(f"parameter `{name}` (damping ratio) must be >= 0, got "
                                 f"{getattr(self, name)!r}")
        lo, hi = MACH_RANGE
        if not lo <= self.M <= hi:
            raise ValueError(f"parameter `M` (Mach number) must lie in [{lo}, {hi}] (the Mach "
                             f"range of seed 001, Table 1), got {self.M!r}")

    @classmethod
    def from_spec(cls, theta0_deg: float, mach: float, omega_bar: float, mu: float,
                  u_star: float | None = None, u_xi: float | None = None,
                  **overrides) -> "LBParameters":
        """Parameters with the defaults of ``docs/readings/lb16.md`` and the U* tie of item 16.

        Structure (item 15, the Lee, Price & Wong 1999 set): a_h = -0.5, x_theta = 0.25,
        r_theta = 0.5, zeta_xi = zeta_theta = 0; chord c = 1 m and a_sound = 340.3 m/s
        (item 1). U* follows from exactly one of:

        - neither ``u_star`` nor ``u_xi`` (default): the plunge frequency is held fixed,
          U_xi = 2V/(c omega_xi) = 3.8 M/0.3 and U* = omega_bar U_xi;
        - ``u_xi``: U* = omega_bar * u_xi;
        - ``u_star``: U* = u_star, independent of omega_bar.

        The default tie is a **calibration** (spec item 16): the paper never says how U*
        follows omega_bar and mu. Holding omega_xi fixed with U_xi = 3.8 at M = 0.3 places the
        theta0 = 10 deg Hopf curve in region 1 with its largest relative difference at
        omega_bar = 0.40, as Section 5.3.1 of seed 001 describes. Results that use it should
        say so.

        Parameters
        ----------
        theta0_deg : spring offset angle [deg], -90 < theta0_deg < 90.
        mach : Mach number, 0.3 <= mach <= 0.8.
        omega_bar : frequency ratio omega_xi/omega_theta, > 0.
        mu : mass ratio, > 0.
        u_star : a fixed reduced speed U* = 2V/(c omega_theta), > 0; excludes ``u_xi``.
        u_xi : plunge reduced speed U_xi = 2V/(c omega_xi), > 0; excludes ``u_star``.
        **overrides : any of ``x_theta``, ``r_theta``, ``a_h``, ``zeta_xi``, ``zeta_theta``,
            ``c``, ``a_sound`` by name.

        Raises
        ------
        ValueError
            Both ``u_star`` and ``u_xi`` given; an unknown or argument-duplicating override;
            any value out of range (see :class:`LBParameters`).
        """
        if u_star is not None and u_xi is not None:
            raise ValueError("give at most one of `u_star` (a fixed U*) and `u_xi` "
                             "(U* = omega_bar*u_xi), not both")
        settable = tuple(SPEC_DEFAULTS)
        for key in overrides:
            if key not in settable:
                hint = ""
                if key in ("theta0", "M", "omega_bar", "mu", "U_star"):
                    hint = " (set it through the arguments theta0_deg, mach, omega_bar, mu, " \
                           "u_star or u_xi)"
                raise ValueError(f"unknown override `{key}`{hint}; overrides are "
                                 f"{', '.join(settable)}")
        omega_bar = _real("omega_bar", omega_bar)
        mach = _real("mach", mach)
        if u_star is None:
            if u_xi is None:
                u_xi = U_XI_REFERENCE * (mach / MACH_REFERENCE)
            else:
                u_xi = _real("u_xi", u_xi)
                if u_xi <= 0:
                    raise ValueError(f"parameter `u_xi` (plunge reduced speed 2V/(c omega_xi))"
                                     f" must be > 0, got {u_xi!r}")
            u_star = omega_bar * u_xi
        values = dict(SPEC_DEFAULTS, **overrides)
        return cls(theta0=math.radians(_real("theta0_deg", theta0_deg)), omega_bar=omega_bar,
                   mu=mu, U_star=u_star, x_theta=values["x_theta"], r_theta=values["r_theta"],
                   a_h=values["a_h"], zeta_xi=values["zeta_xi"],
                   zeta_theta=values["zeta_theta"], M=mach, c=values["c"],
                   a_sound=values["a_sound"])

    def with_changes(self, **changes) -> "LBParameters":
        """A copy with some fields changed (validated); unknown names raise ValueError.

        Note that changing ``M`` or ``omega_bar`` here does not re-apply the U* tie of
        :meth:`from_spec`; ``U_star`` keeps its value unless changed too.
        """
        names = tuple(f.name for f in fields(self))
        for key in changes:
            if key not in names:
                raise ValueError(f"unknown parameter `{key}`; parameters are "
                                 f"{', '.join(names)}")
        return replace(self, **changes)

    @property
    def theta0_deg(self) -> float:
        """Spring offset angle [deg]."""
        return math.degrees(self.theta0)

    @property
    def b0(self) -> float:
        """b0 = (x_theta/r_theta)^2 - 1 of Appendix A [1], < 0 for a valid section."""
        return (self.x_theta / self.r_theta) ** 2 - 1.0

    @property
    def V(self) -> float:
        """Free-stream speed V = M a_sound [m/s] (spec item 1)."""
        return self.M * self.a_sound

    def vector(self) -> np.ndarray:
        """The fields as an array, in field order (their entries of ``p``)."""
        return np.array([getattr(self, f.name) for f in fields(self)], dtype=float)

    def as_dict(self) -> dict:
        return asdict(self)


# -- readings ---------------------------------------------------------------------------------

#: String-valued readings of LBOptions and their allowed values (the first is the default).
_CHOICES = {
    "calc_point": ("derived", "printed"),
    "alpha_1": ("alpha10", "alpha10-dalpha1"),
    "K_q": ("beta2", "beta1"),
    "c27": ("omitted", "included"),
    "chord_force": ("printed", "standard", "derived"),
    "x_hat_tie": ("printed", "x10"),
    "f16": ("derived", "printed"),
    "vortex": ("appendix", "lb89"),
    "tf_rule": ("item12", "lb89"),
}

#: Numeric readings: (lower bound, lower inclusive, upper bound, upper inclusive, text).
_NUMERIC = {
    "x_ac": (0.0, True, 1.0, True, "in [0, 1] (chord fraction from the leading edge)"),
    "eta": (0.0, True, 1.0, True, "in [0, 1]"),
    "Tf_factor": (0.0, False, math.inf, False, "> 0"),
    "Tv_factor": (0.0, False, math.inf, False, "> 0"),
    "tau_v": (0.0, True, math.inf, False, ">= 0 (semichords)"),
}

#: LBOptions field -> (generated option name); f12_switched maps False/True to "no"/"yes".
_TO_GENERATED = {
    "x_hat_tie": "x_hat_tie",
    "c27": "c27_term",
    "chord_force": "chord_force",
    "K_q": "K_q_beta",
    "f16": "f16",
    "f12_switched": "f12_switched",
    "vortex": "vortex",
    "tf_rule": "tf_rule",
}

_TRUE = ("true", "yes", "1", "on")
_FALSE = ("false", "no", "0", "off")


@dataclass(frozen=True)
class LBOptions:
    """Interpretation readings of model B (defaults = ``docs/readings/lb16.md``).

    Each field is a reading the paper leaves open; the defaults are what every test, preset
    and reproduction uses unless it says otherwise. Numeric readings go to the
    :data:`READING_NAMES` entries of ``p`` (through :func:`resolve`), string and boolean
    readings to the option codes ``o``.

    Attributes
    ----------
    x_ac : aerodynamic centre, chord fraction from the leading edge [1], in [0, 1]
        (spec item 2); sets the calculation point r.
    calc_point : "derived" (r = 2 x_ac - 1 - a_h, the distance of the aerodynamic centre aft
        of the elastic axis in semichords, eq. 8 sign convention) or "printed" (r = a_h + 0.5,
        as the text of Section 4 says). Both give r = 0 at a_h = -0.5, x_ac = 0.25.
    alpha_1 : "alpha10" (alpha_1 = alpha_10 of Table 1, held constant) or "alpha10-dalpha1"
        (alpha_1 = alpha_10 - delta_alpha_1) (spec item 4).
    C_N1 : "kirchhoff" (C_N1 = CN_alpha alpha_1 ((1 + sqrt(0.7))/2)^2, the static Kirchhoff
        value at alpha_1) or a positive number (Leishman & Beddoes 1989 use 1.45 at M = 0.3)
        (spec item 5).
    eta : chord-force recovery factor [1], in [0, 1] (spec item 6).
    K_q : "beta2" (K_q as printed in Appendix A, with beta^2) or "beta1" (spec item 8).
    c27 : "omitted" (the c27 x7 term of C_M left out, as printed) or "included" (item 9).
    chord_force : "printed" (C_L = C_N cos x13 - C_C sin x13) or "standard"
        (C_L = C_N cos alpha + C_C sin alpha) (spec item 10).
    x_hat_tie : "printed" (x_hat = x12 when x10 <= x12) or "x10" (x_hat = x10 when
        x10 >= x12) (spec item 11).
    Tf_factor : T_f = Tf_factor T_f0 in f10 in regions 2-3 (|x9| > C_N1) [1], > 0 (item 12).
    Tv_factor : T_v = Tv_factor T_v0 in f11 in regions 2-3 [1], > 0 (spec item 12).
    f12_switched : whether f12 also uses Tf_factor in regions 2-3 (spec item 12).
    tau_v : vortex time in the C_M vortex term tau_v/T_vl [semichords], >= 0 (spec item 13).
    f16 : "derived" (with theta0) or "printed" (Appendix A, without theta0) (spec item 14).
    vortex : "appendix" (x11 only decays, as printed in Appendix A) or "lb89" (the vortex lift
        of Leishman & Beddoes 1989: x11 fed by dC_v/dS, C_v = CN_alpha alpha_E (1 - ((1 +
        sqrt x10)/2)^2), while |x9| > C_N1 and tau_v < T_vl, decaying with T_v/2 once
        tau_v >= T_vl; ``docs/readings/lb16.md``, "Vortex lift"). Steady states are
        unaffected (the source vanishes there); in a linearisation and a free response
        (:meth:`.model.LB16.simulate`) tau_v is the ``tau_v`` reading, in a prescribed motion
        (:mod:`.prescribed`) the vortex timer.
    tf_rule : time constants in the vortex region |x9| > C_N1: "item12" (``Tf_factor``,
        ``Tv_factor`` and ``f12_switched`` act, spec item 12) or "lb89" (Leishman & Beddoes
        1989: T_f = T_f0/2 while the vortex is on the chord, 0 < tau_v <= T_vl, 4 T_f0 while
        T_vl < tau_v <= 2 T_vl, T_f0 otherwise; T_v = T_v0; the three item-12 readings then
        cannot act; ``docs/readings/lb16.md``, "Vortex lift").

    Raises
    ------
    ValueError
        An unknown value of a string option (naming the option and its values), a numeric
        option non-finite or out of range, a non-boolean ``f12_switched``.
    """

    x_ac: float = 0.25
    calc_point: str = "derived"
    alpha_1: str = "alpha10"
    C_N1: str | float = "kirchhoff"
    eta: float = 0.95
    K_q: str = "beta2"
    c27: str = "omitted"
    chord_force: str = "printed"
    x_hat_tie: str = "printed"
    Tf_factor: float = 4.0
    Tv_factor: float = 0.9
    f12_switched: bool = False
    tau_v: float = 0.0
    f16: str = "derived"
    vortex: str = "appendix"
    tf_rule: str = "item12"

    def __post_init__(self):
        for name, values in _CHOICES.items():
            value = getattr(self, name)
            if not isinstance(value, str) or value not in values:
                raise ValueError(f"option `{name}` must be one of {', '.join(values)}, got "
                                 f"{value!r}")
        for name, (lo, lo_in, hi, hi_in, text) in _NUMERIC.items():
            value = _real(name, getattr(self, name), "option")
            ok = (lo <= value if lo_in else lo < value) and (value <= hi if hi_in else
                                                               value < hi)
            if not ok:
                raise ValueError(f"option `{name}` must be {text}, got {value!r}")
            object.__setattr__(self, name, value)
        if isinstance(self.C_N1, str):
            if self.C_N1 != "kirchhoff":
                raise ValueError(f"option `C_N1` must be kirchhoff or a positive number, got "
                                 f"{self.C_N1!r}")
        else:
            value = _real("C_N1", self.C_N1, "option")
            if value <= 0:
                raise ValueError(f"option `C_N1` must be kirchhoff or a positive number, got "
                                 f"{value!r}")
            object.__setattr__(self, "C_N1", value)
        if not isinstance(self.f12_switched, (bool, np.bool_)):
            raise ValueError(f"option `f12_switched` must be True or False, got "
                             f"{self.f12_switched!r}")
        object.__setattr__(self, "f12_switched", bool(self.f12_switched))
        if self.tf_rule == "lb89":
            idle = [n for n in ("Tf_factor", "Tv_factor", "f12_switched")
                    if getattr(self, n) != _FIELD_DEFAULTS[n]]
            if idle:
                raise ValueError("option(s) " + backticked(idle) + " cannot "
                                 "act under tf_rule=lb89 (the time constants of Leishman & "
                                 "Beddoes 1989 replace the item-12 factors)")

    @classmethod
    def names(cls) -> tuple:
        """The option names, in field order."""
        return tuple(f.name for f in fields(cls))

    @classmethod
    def from_strings(cls, pairs: dict) -> "LBOptions":
        """Options from ``NAME=VALUE`` strings (the CLI's ``--option``), parsed by name.

        Numeric options (``x_ac``, ``eta``, ``Tf_factor``, ``Tv_factor``, ``tau_v``) are parsed
        as floats; ``C_N1`` is ``kirchhoff`` or a float; ``f12_switched`` accepts true/false,
        yes/no, 1/0, on/off (any case); every other option keeps its string. Values that are
        not strings are passed through unchanged.

        Raises
        ------
        ValueError
            An unknown name (listing the names), an unparsable value, or any value the
            constructor rejects.
        """
        names = cls.names()
        kwargs = {}
        for key, raw in pairs.items():
            if key not in names:
                raise ValueError(f"unknown option `{key}`; options are {', '.join(names)}")
            if not isinstance(raw, str):
                kwargs[key] = raw
                continue
            text = raw.strip()
            if key in _NUMERIC or (key == "C_N1" and text != "kirchhoff"):
                try:
                    kwargs[key] = float(text)
                except ValueError:
                    allowed = "kirchhoff or a positive number" if key == "C_N1" else "a number"
                    raise ValueError(f"option `{key}` must be {allowed}, got {raw!r}") from None
            elif key == "f12_switched":
                low = text.lower()
                if low in _TRUE:
                    kwargs[key] = True
                elif low in _FALSE:
                    kwargs[key] = False
                else:
                    raise ValueError(f"option `f12_switched` must be one of "
                                     f"{', '.join(_TRUE + _FALSE)}, got {raw!r}")
            else:
                kwargs[key] = text
        return cls(**kwargs)

    def describe(self) -> dict:
        """The readings as a plain, JSON-serialisable dict (field order)."""
        return asdict(self)

    def codes(self) -> np.ndarray:
        """The generated option vector ``o``: the index of each reading in
        :data:`OPTION_VALUES`, in the order of :data:`OPTION_NAMES` (float array of integer
        values, as CasADi takes it)."""
        by_generated = {gen: name for name, gen in _TO_GENERATED.items()}
        out = []
        for gen_name, values in zip(OPTION_NAMES, OPTION_VALUES):
            value = getattr(self, by_generated[gen_name])
            if gen_name == "f12_switched":
                value = "yes" if value else "no"
            out.append(values.index(value))
        return np.array(out, dtype=float)


#: the default of every LBOptions field
_FIELD_DEFAULTS = {f.name: f.default for f in fields(LBOptions)}


def calculation_point(params: LBParameters, options: LBOptions) -> float:
    """The calculation point r [semichords aft of the elastic axis] under ``calc_point``.

    "derived": r = 2 x_ac - 1 - a_h (eq. 8 sign convention: aerodynamic centre at
    2 x_ac - 1 semichords aft of mid-chord, elastic axis at a_h); "printed": the opposite
    sign, r = a_h + 1 - 2 x_ac, which is Section 4's r = a_h + 0.5 at x_ac = 0.25. Both
    vanish at a_h = -0.5 with x_ac = 0.25.
    """
    derived = 2.0 * options.x_ac - 1.0 - params.a_h
    return derived if options.calc_point == "derived" else -derived


def resolve(params: LBParameters, options: LBOptions | None = None, *,
            forced: bool = False, table: LBTableRow | None = None
            ) -> tuple[np.ndarray, np.ndarray]:
    """The generated vectors ``p`` and ``o`` for ``params`` under ``options``.

    Parameters
    ----------
    params : structure and flow parameters (group 1 of ``p``).
    options : readings; default :class:`LBOptions` ().
    forced : the forced-oscillation setting of Section 4 (spec, "Forced oscillation"):
        T_f = T_f0 and T_v = T_v0 throughout and alpha_1 = alpha_10, whatever ``options`` say
        (Tf_factor = Tv_factor = 1; a Kirchhoff C_N1 is then evaluated at alpha_10).
    table : the Table 1 constants to use instead of :func:`.table.table_row` at
        ``params.M`` (e.g. a perturbed row of the uncertainty study); alpha_1 and a
        Kirchhoff C_N1 are resolved from it as from the printed row.

    Returns
    -------
    p : float array in the generated order (:data:`.layout.PARAMETER_NAMES`), each entry by
        name: the fields of ``params``, the :data:`.table.P_FIELDS` of
        :func:`.table.table_row` at ``params.M`` and the :data:`READING_NAMES`.
    o : float array of integer codes in the generated order (:data:`.layout.OPTION_NAMES`).
    """
    if options is None:
        options = LBOptions()
    if table is not None and not isinstance(table, LBTableRow):
        raise ValueError(f"`table` must be an LBTableRow, got {type(table).__name__}")
    row: LBTableRow = table_row(params.M) if table is None else table
    if forced or options.alpha_1 == "alpha10":
        alpha_1 = row.alpha_10
    else:
        alpha_1 = row.alpha_10 - row.delta_alpha_1
    if options.C_N1 == "kirchhoff":
        C_N1 = row.CN_alpha * alpha_1 * KIRCHHOFF_FACTOR_AT_F07
    else:
        C_N1 = float(options.C_N1)
    Tf_factor, Tv_factor = (1.0, 1.0) if forced else (options.Tf_factor, options.Tv_factor)
    readings = (calculation_point(params, options), alpha_1, C_N1, options.eta, options.tau_v,
                Tf_factor, Tv_factor)
    values = {**params.as_dict(), **{name: getattr(row, name) for name in P_FIELDS},
              **dict(zip(READING_NAMES, readings))}
    p = np.array([values[name] for name in PARAMETER_NAMES], dtype=float)
    return p, options.codes()


class UnknownFieldError(ValueError, TypeError):
    """An unknown keyword for LBParameters/LBOptions: a ValueError naming it (and a TypeError,
    as Python reports unknown keywords)."""


def _named_init(cls):
    """Wrap the dataclass ``__init__`` so that an unknown keyword is named in backticks."""
    init = cls.__init__
    names = tuple(f.name for f in fields(cls))

    def __init__(self, *args, **kwargs):
        unknown = sorted(set(kwargs) - set(names))
        if unknown:
            raise UnknownFieldError(
                f"unknown {cls.__name__} field " + backticked(unknown)
                + f"; valid: {', '.join(names)}")
        init(self, *args, **kwargs)

    __init__.__doc__ = init.__doc__
    cls.__init__ = __init__
    return cls


_named_init(LBParameters)
_named_init(LBOptions)


def _check_layout() -> None:
    """The runtime's grouping covers exactly the generated names (a changed derivation fails
    at import, naming the difference)."""
    groups = (*(f.name for f in fields(LBParameters)), *P_FIELDS, *READING_NAMES)
    if len(set(groups)) != len(groups) or set(groups) != set(PARAMETER_NAMES):
        raise ImportError(f"model B's runtime parameter groups do not match the generated p: "
                          f"missing {sorted(set(PARAMETER_NAMES) - set(groups))}, extra "
                          f"{sorted(set(groups) - set(PARAMETER_NAMES))}, repeated "
                          f"{sorted(n for n in set(groups) if groups.count(n) > 1)}")
    if set(_TO_GENERATED.values()) != set(OPTION_NAMES) or len(_TO_GENERATED) != len(
            OPTION_NAMES):
        raise ImportError(f"model B's LBOptions do not map onto the generated o: generated "
                          f"{OPTION_NAMES}, mapped {tuple(_TO_GENERATED.values())}")


_check_layout()
