"""Generic result types (frozen dataclasses, documented field by field with units): eigenvalue
sweeps, stability boundaries and time responses."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .frames import branch_columns, dataframe
from .jsonout import json_number
from .resultview import plain, result_type

#: event kinds of the undamped second-order model, in the language of the issue
EVENT_KINDS = ("flutter-onset", "flutter-end", "flutter-to-divergence", "divergence-to-flutter",
               "divergence-onset", "divergence-end")


@result_type
@dataclass(frozen=True)
class EigenSweep:
    """Eigenvalues of the first-order state matrix along a speed grid.

    Attributes
    ----------
    speeds : (N,) airspeeds [m/s].
    eigenvalues : (N, 2n) complex eigenvalues lambda [1/s], columns sorted into continuous
        branches (column j at speed k continues column j at speed k-1).
    dofs : retained degrees of freedom.
    """

    speeds: np.ndarray
    eigenvalues: np.ndarray
    dofs: tuple

    @property
    def max_real(self) -> np.ndarray:
        """(N,) largest real part of the eigenvalues [1/s]."""
        return self.eigenvalues.real.max(axis=1)

    def to_dataframe(self):
        """One row per speed: the speed, max Re(lambda) and every branch (pandas)."""
        return dataframe({"speed [m/s]": self.speeds, "max_real [1/s]": self.max_real,
                          **branch_columns(self.eigenvalues, "1/s")},
                         {"dofs": list(self.dofs)})


@result_type
@dataclass(frozen=True)
class StabilityEvent:
    """One stability boundary along the airspeed.

    Attributes
    ----------
    kind : one of :data:`EVENT_KINDS`.
    speed : airspeed of the event [m/s], refined by root finding on an exact function.
    frequency : at flutter events, the coalescence frequency sqrt(omega^2) [rad/s]; None at
        divergence events (zero frequency) and where the coalescence is at omega^2 < 0.
    omega_squared : the double (flutter) or zero (divergence) root omega^2 of
        det(K(v) - omega^2 M) at the event [rad^2/s^2].
    residual : value of the exact function (discriminant or det K, normalised) at the
        reported speed [1].
    speed_error_bound : certified bound on |speed - exact event speed| for the given
        matrices [m/s]: the exact sign of the discriminant (or det K) differs at
        speed -+ bound.
    """

    kind: str
    speed: float
    frequency: float | None
    omega_squared: float
    residual: float
    speed_error_bound: float


@result_type(rows="events")
@dataclass(frozen=True)
class BoundarySearch:
    """Every stability boundary in a speed range.

    Attributes
    ----------
    v_range : (lo, hi) searched [m/s].
    events : StabilityEvent tuple in increasing speed.
    intervals : ((lo, hi, state), ...) between events; state is "stable" (all eigenvalues
        on the imaginary axis: neutral oscillation), "flutter", "divergence" or
        "flutter+divergence" [m/s].
    dofs : retained degrees of freedom.
    status : 0 success; 1 when something could not be decided exactly (an identically
        zero discriminant with speed-dependent aerodynamics, a simultaneous change no
        event kind names, or an event certified only above 1e-9 of its speed scale);
        ``message`` says which.
    message : human-readable summary.
    """

    v_range: tuple
    events: tuple
    intervals: tuple
    dofs: tuple
    status: int
    message: str

    @property
    def first_instability(self) -> StabilityEvent | None:
        for event in self.events:
            if event.kind in ("flutter-onset", "divergence-onset"):
                return event
        return None

    def to_dataframe(self):
        """One row per event (kind, speed, frequency, omega^2, certified bound, residual);
        status, message and the intervals in ``attrs`` (pandas)."""
        ev = self.events
        return dataframe({"kind": [e.kind for e in ev],
                          "speed [m/s]": [e.speed for e in ev],
                          "frequency [rad/s]": [np.nan if e.frequency is None else e.frequency
                                                for e in ev],
                          "omega_squared [rad^2/s^2]": [e.omega_squared for e in ev],
                          "speed_error_bound [m/s]": [e.speed_error_bound for e in ev],
                          "residual": [e.residual for e in ev]},
                         {"status": self.status, "message": self.message,
                          "intervals": [list(i) for i in self.intervals]})


@result_type
@dataclass(frozen=True)
class Trajectory:
    """A time response of the linear model.

    Attributes
    ----------
    t : (N,) time [s].
    x : (N, 2n) state: retained coordinates (rad, rad, m) then their rates (rad/s, m/s).
    speed : airspeed [m/s].
    dofs : retained degrees of freedom (order of the first n columns).
    growth_rate : measured exponential growth rate of |x| [1/s] (least-squares slope of
        log |x| over the second half of the record); None when not measurable (then
        ``message`` says so).
    max_real_eigenvalue : max Re(lambda) of the state matrix at ``speed`` [1/s].
    status, message : from ``scipy.integrate.solve_ivp`` (0 = reached t_end).
    """

    t: np.ndarray
    x: np.ndarray
    speed: float
    dofs: tuple
    growth_rate: float | None
    max_real_eigenvalue: float
    status: int
    message: str = field(default="")

    def to_dataframe(self):
        """One row per sample: t, then every coordinate and rate, named after the DOFs
        (pandas)."""
        n = len(self.dofs)
        names = list(self.dofs) + [f"{d}_dot" for d in self.dofs]
        return dataframe({"t [s]": self.t, **{names[i]: self.x[:, i] for i in range(2 * n)}},
                         {"speed": self.speed, "status": self.status, "message": self.message})


#: event kinds of the generic stability scan, the same vocabulary for every model
SCAN_EVENT_KINDS = ("hopf", "real", "boundary")


@result_type
@dataclass(frozen=True)
class Equilibrium:
    """A fixed point f(x, p) = 0 found by Newton's method with the exact Jacobian.

    Attributes
    ----------
    x : (n,) state [state units].
    values : {parameter: value} at which it was found.
    residual : max |f(x)| [state units per unit time].
    iterations : Newton iterations.
    status : "converged" or "not-converged".
    message : account of the outcome.
    switches : {switch: bool} live at x (models with switches), else {}.
    """

    x: np.ndarray
    values: dict
    residual: float
    iterations: int
    status: str
    message: str
    switches: dict = field(default_factory=dict)

    @property
    def converged(self) -> bool:
        return self.status == "converged"

    def to_dict(self, state_names=None) -> dict:
        names = state_names or [f"x[{i}]" for i in range(len(self.x))]
        return {"state": {n: json_number(v) for n, v in zip(names, self.x)},
                "residual": json_number(self.residual), "iterations": self.iterations,
                "status": self.status, "message": self.message,
                "switches": dict(self.switches)}


@result_type
@dataclass(frozen=True)
class ParameterSweep:
    """Eigenvalues at the equilibrium along one named parameter.

    Attributes
    ----------
    parameter : the swept parameter's name; ``units`` its units.
    values : (N,) parameter values.
    eigenvalues : (N, n) complex, columns sorted into continuous branches [1/time].
    states : (N, n) the equilibrium at each value.
    converged : (N,) whether the equilibrium Newton converged there.
    time_units : units of the model's time (eigenvalues are per this unit).
    """

    parameter: str
    units: str
    values: np.ndarray
    eigenvalues: np.ndarray
    states: np.ndarray
    converged: np.ndarray
    time_units: str

    @property
    def max_real(self) -> np.ndarray:
        return self.eigenvalues.real.max(axis=1)

    @property
    def status(self) -> str:
        return "ok" if bool(np.all(self.converged)) else "equilibrium-not-converged"

    def to_dataframe(self):
        """One row per parameter value: the value, whether the equilibrium converged,
        max Re(lambda) and every branch (pandas)."""
        return dataframe({f"{self.parameter} [{self.units}]": self.values,
                          "equilibrium_converged": np.asarray(self.converged, bool),
                          f"max_real [1/{self.time_units}]": self.max_real,
                          **branch_columns(self.eigenvalues, f"1/{self.time_units}")},
                         {"status": self.status})

    def to_dict(self) -> dict:
        return {"parameter": self.parameter, "units": self.units,
                "eigenvalue_units": f"1/{self.time_units}",
                "values": [json_number(v) for v in self.values],
                "eigenvalues": plain(self.eigenvalues),        # {"re", "im"} each
                "max_real": [json_number(v) for v in self.max_real],
                "status": self.status,
                "equilibrium_converged": [bool(c) for c in self.converged]}


@result_type
@dataclass(frozen=True)
class ScanEvent:
    """A stability event along one named parameter.

    Attributes
    ----------
    kind : "hopf" (a complex pair crosses the imaginary axis: flutter), "real" (a real
        eigenvalue crosses zero: divergence or fold) or "boundary" (the equilibrium crosses
        a switching surface of the model: the linearisation changes there, not an
        eigenvalue crossing).
    value : the parameter at the event [parameter units].
    frequency : |Im lambda| of the crossing pair [rad per unit time]; None for real and
        boundary events.
    direction : "destabilising" (unstable eigenvalues appear as the parameter grows),
        "stabilising" or "none".
    status : "converged" (located by Newton's method to ``residual``), "bracketed" (no
        Newton system applies: located to the bracket), or "not-converged".
    locator : how the value was located: "hopf-newton" (augmented Hopf system),
        "coalescence-newton" (Jordan chain of a double eigenvalue of an undamped
        second-order system: flutter by frequency coalescence), "real-root" (root of the
        critical real eigenvalue), "bisection" (switching surface).
    residual : residual 2-norm of the locating system at ``value``.
    bracket : (lo, hi) from the detection [parameter units].
    message : account of the outcome.
    x : equilibrium at the event.
    switches : names of the switches that change (boundary events).
    lyapunov : first Lyapunov coefficient (hopf events, when requested), else None.
    """

    kind: str
    value: float
    frequency: float | None
    direction: str
    status: str
    locator: str
    residual: float
    bracket: tuple
    message: str
    x: np.ndarray | None = None
    switches: tuple = ()
    lyapunov: float | None = None

    def to_dict(self) -> dict:
        out = {"kind": self.kind, "value": json_number(self.value),
               "frequency": json_number(self.frequency), "direction": self.direction,
               "status": self.status, "locator": self.locator,
               "residual": json_number(self.residual),
               "bracket": [json_number(self.bracket[0]), json_number(self.bracket[1])],
               "message": self.message}
        if self.switches:
            out["switches"] = list(self.switches)
        if self.lyapunov is not None:
            out["lyapunov"] = json_number(self.lyapunov)
        return out


@result_type(rows="events")
@dataclass(frozen=True)
class StabilityScan:
    """Every stability event of the equilibrium along one named parameter.

    Attributes
    ----------
    parameter, units : the scanned parameter.
    range : (lo, hi) scanned.
    events : ScanEvent tuple in increasing parameter.
    stable_at_start, stable_at_end : stability of the equilibrium at lo and hi.
    evaluations : eigenvalue evaluations of the detection.
    status : "ok", or why the scan is incomplete ("budget-exhausted",
        "equilibrium-not-converged", "not-converged" when an event was not located).
    message : account of the scan.
    time_units : units of the model's time (frequencies in rad per this unit).
    """

    parameter: str
    units: str
    range: tuple
    events: tuple
    stable_at_start: bool
    stable_at_end: bool
    evaluations: int
    status: str
    message: str
    time_units: str

    @property
    def onset(self) -> ScanEvent | None:
        """The first destabilising hopf or real event from a stable start (flutter or
        divergence onset); None when the range starts unstable or nothing destabilises."""
        if not self.stable_at_start:
            return None
        return next((e for e in self.events if e.direction == "destabilising"
                     and e.kind in ("hopf", "real")), None)

    def to_dataframe(self):
        """One row per event (kind, value, frequency, direction, status, locator,
        residual, message); the scan's status and message in ``attrs`` (pandas)."""
        rows = [e.to_dict() for e in self.events]
        keys = ("kind", "value", "frequency", "direction", "status", "locator", "residual",
                "message")
        names = {"value": f"value [{self.units}]", "frequency": f"frequency [rad/{self.time_units}]"}
        return dataframe({names.get(k, k): [r[k] for r in rows] for k in keys},
                         {"parameter": self.parameter, "status": self.status,
                          "message": self.message})

    def to_dict(self) -> dict:
        onset = self.onset
        return {"parameter": self.parameter, "units": self.units,
                "range": [json_number(self.range[0]), json_number(self.range[1])],
                "frequency_units": f"rad/{self.time_units}",
                "events": [e.to_dict() for e in self.events],
                "onset": None if onset is None else onset.to_dict(),
                "stable_at_start": self.stable_at_start, "stable_at_end": self.stable_at_end,
                "evaluations": self.evaluations, "status": self.status,
                "message": self.message}


@result_type
@dataclass(frozen=True)
class SystemTrajectory:
    """A time response of a generated system.

    Attributes
    ----------
    t : (N,) time [model time units]; x : (N, n) state.
    state_names : names of the columns of x.
    status, message : from ``scipy.integrate.solve_ivp`` (0 = reached the end, -1 = failed,
        also when the response left the finite range).
    """

    t: np.ndarray
    x: np.ndarray
    state_names: tuple
    status: int
    message: str
    time_units: str

    def to_dataframe(self):
        """One row per sample: the time and every state (pandas)."""
        return dataframe({f"t [{self.time_units}]": self.t,
                          **{n: self.x[:, i] for i, n in enumerate(self.state_names)}},
                         {"status": self.status, "message": self.message})

    def to_dict(self) -> dict:
        return {"time_units": self.time_units, "t": [json_number(v) for v in self.t],
                "states": {n: [json_number(v) for v in self.x[:, i]]
                           for i, n in enumerate(self.state_names)},
                "status": self.status, "message": self.message}
