"""The computation error shared by the solvers and the command line, and the one way an error
message names things (a leaf module: the solvers import it without importing
:mod:`aeroflutter.system`)."""
import math


class ComputationError(RuntimeError):
    """A generic analysis could not be computed at the given values (not bad usage). A
    subclass may carry a ``status`` (e.g. the shooting's ``SwitchingError``: "grazing")."""


def backticked(names) -> str:
    """Names as an error message quotes them: ``["a", "b"]`` -> ``"`a`, `b`"`` (the house
    style: a ``ValueError`` names parameters, inputs and options in backticks)."""
    return ", ".join(f"`{n}`" for n in names)


def finite_float(value, what: str) -> float:
    """``value`` as a float, else a ``ValueError`` "<what> must be a number" (not convertible)
    or "<what> must be finite" (NaN or infinite); ``what`` names it, e.g. ```mu``` or
    ``the speed `v```."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{what} must be a number, got {value!r}") from None
    if not math.isfinite(v):
        raise ValueError(f"{what} must be finite, got {value!r}")
    return v
