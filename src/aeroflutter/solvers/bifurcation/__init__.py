"""Hopf bifurcations of parameter-dependent equilibria, generic over the models: the problem
(:class:`HopfProblem`), detection along one parameter, location by Newton on the augmented
system, the first Lyapunov coefficient, continuation of Hopf curves in two parameters, and the
periodic orbits born there (collocation, continuation with Floquet multipliers and events)."""
from .continuation import CURVE_STATUSES, HopfCurve, HopfCurveEvent, continue_hopf
from .detection import Crossing, CrossingSearch, detect_crossings
from .location import POINT_STATUSES, HopfPoint, locate_hopf, locate_hopf_many
from .lyapunov import LyapunovCoefficient, first_lyapunov
from .periodic import Collocation, PeriodicDiscretisation, SettledOrbit, orbit_from_trajectory
from .periodic_continuation import (BRANCH_STATUSES, ORBIT_EVENT_KINDS, OrbitBranch, OrbitEvent,
                                    Correction, PeriodicOrbit, continue_orbits, correct_orbit,
                                    orbit_at)
from .periodic_start import HopfStart, start_from_hopf
from .problem import HopfProblem

__all__ = [
    "HopfProblem", "HopfPoint", "locate_hopf", "locate_hopf_many", "first_lyapunov", "LyapunovCoefficient",
    "detect_crossings", "Crossing", "CrossingSearch", "continue_hopf", "HopfCurve",
    "HopfCurveEvent", "POINT_STATUSES", "CURVE_STATUSES", "PeriodicDiscretisation",
    "Collocation", "SettledOrbit", "orbit_from_trajectory", "continue_orbits", "correct_orbit",
    "Correction", "orbit_at",
    "PeriodicOrbit", "OrbitEvent", "OrbitBranch", "BRANCH_STATUSES", "ORBIT_EVENT_KINDS",
    "HopfStart", "start_from_hopf",
]
