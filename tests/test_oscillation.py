"""The settled oscillation of a time response (aeroflutter.solvers.oscillation) on signals with
known amplitude, mean and period."""
from __future__ import annotations

import numpy as np
import pytest

from aeroflutter.results import SystemTrajectory
from aeroflutter.solvers.oscillation import settled_oscillation


def _trajectory(t, x):
    return SystemTrajectory(t=t, x=np.column_stack([x, np.zeros_like(x)]),
                            state_names=("theta", "other"), status=0, message="",
                            time_units="tau")


def test_sine_amplitude_mean_period():
    """0.3 + 0.2 sin(2 pi t / 7.3) sampled 20 times a period (off the peaks): the parabola
    refinement of the extrema recovers the amplitude to O(h^3) (measured ~1e-4 relative at
    20 samples a period, asserted 5e-4; the raw samples would be off by (omega h)^2/8 =
    1.2e-2), the period to rounding of the linear interpolation of the crossings (1e-6)."""
    T = 7.3
    t = np.linspace(0.0, 60 * T, 60 * 20 + 1) + 0.123
    so = settled_oscillation(_trajectory(t, 0.3 + 0.2 * np.sin(2 * np.pi * t / T)), "theta")
    assert so.settled and so.drift < 1e-6
    assert so.amplitude == pytest.approx(0.2, rel=5e-4)
    assert so.mean == pytest.approx(0.3, abs=1e-4)
    assert so.period == pytest.approx(T, rel=1e-6)
    assert so.to_dict()["status"] == "settled"


def test_growing_motion_is_drifting_and_decay_is_decayed():
    t = np.linspace(0.0, 200.0, 8001)
    grow = settled_oscillation(_trajectory(t, np.exp(0.01 * t) * np.sin(t)), "theta")
    assert grow.status == "drifting" and grow.drift > 1e-3
    decay = settled_oscillation(_trajectory(t, np.exp(-0.5 * t) * np.sin(t)), "theta")
    assert decay.status == "decayed" and not decay.settled


def test_too_few_periods_and_bad_input():
    t = np.linspace(0.0, 20.0, 2001)
    few = settled_oscillation(_trajectory(t, np.sin(t)), "theta", cycles=5)
    assert few.status == "not-oscillating" and np.isnan(few.amplitude)
    assert few.to_dict()["amplitude"] is None
    with pytest.raises(ValueError, match="`omega`"):
        settled_oscillation(_trajectory(t, np.sin(t)), "omega")
    with pytest.raises(ValueError, match="`cycles`"):
        settled_oscillation(_trajectory(t, np.sin(t)), "theta", cycles=0)


def test_section_returns_multiple_states_and_too_few():
    """The one period detector (:func:`section_returns`) on sin t + 0.3 sin(t/2 + 0.4), which
    repeats every second upward crossing of 0 (period 4 pi): with one crossing a period the
    spacings alternate (not periodic, the closest multiple reported), with up to two it is
    periodic with multiple 2 (period to 1e-4 relative: the crossings are linear
    interpolations at 100 samples a radian, error (h^2/8) |y''| / |y'| ~ 1e-5 of a step). The
    interpolated state lies on the section (to rounding), and a second state that is linear in
    the first is interpolated exactly (2 level + 1). Too few crossings: "too-few", NaN period.
    Without ``cycles`` every crossing is a return (the period of the whole record)."""
    from aeroflutter.solvers.oscillation import section_returns
    t = np.linspace(0.0, 400.0, 40001)
    y = np.sin(t) + 0.3 * np.sin(0.5 * t + 0.4)
    x = np.column_stack([y, 2 * y + 1])
    one = section_returns(t, x, 0, 0.0, cycles=6, tol=1e-3)
    assert one.status == "not-periodic" and one.multiple == 1 and one.spread > 1e-2
    two = section_returns(t, x, 0, 0.0, cycles=6, tol=1e-3, max_multiple=2)
    assert two.periodic and two.multiple == 2 and two.spread < 1e-6
    assert two.period == pytest.approx(4 * np.pi, rel=1e-4)
    assert np.array_equal(two.returns, two.times[::-2][:7][::-1])
    assert np.abs(two.states[:, 0]).max() < 1e-15
    assert np.abs(two.states[:, 1] - 1.0).max() < 1e-14
    few = section_returns(t[:300], x[:300], 0, 0.0, cycles=6)
    assert few.status == "too-few" and np.isnan(few.period) and few.returns.size == 0
    every = section_returns(t, x, 0, 0.0)
    assert np.array_equal(every.returns, every.times) and every.multiple == 1
    assert every.period == (every.times[-1] - every.times[0]) / (every.times.size - 1)
