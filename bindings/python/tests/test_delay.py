"""Scenario.run_sampled's timing and clock, and the delay-cost example.

The Rust behind them is tested in tests/sampled_delay.rs; here, that the
package passes each keyword through (a keyword ignored, or mapped to the
other value, fails) and that the example's claim holds."""

from __future__ import annotations

import pathlib
import sys

import numpy as np
import pytest

import asv_fixed_time as asv

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "examples"))
import delay_cost  # noqa: E402


def test_timing_and_clock_reach_the_loop():
    sc = asv.Scenario.preset("ftuo-ismc")
    now = sc.run_sampled(50.0, horizon=1.0)
    late = sc.run_sampled(50.0, horizon=1.0, timing="one_period_delay")
    assert np.array_equal(late["tau"][0], np.zeros(3)) and not np.array_equal(now["tau"][0], np.zeros(3))
    assert np.array_equal(late["tau"][1], now["tau"][0])
    assert np.array_equal(now["plant"][0], [2.0, 1.0, np.pi / 2, 0.0, 0.0, 0.0])
    ns = sc.run_sampled(50.0, horizon=1.0, clock="nanoseconds")
    assert np.array_equal(ns["t"], [(k * 20_000_000) / 1e9 for k in range(51)])
    assert not np.array_equal(ns["t"], now["t"])
    with pytest.raises(ValueError, match="timing"):
        sc.run_sampled(50.0, horizon=1.0, timing="late")
    with pytest.raises(ValueError, match="clock"):
        sc.run_sampled(50.0, horizon=1.0, clock="ticks")


def test_one_period_of_delay_widens_the_band_at_50_hz():
    """docs/fmu.md: the band of |eta_e| over 15-20 s is 1.9e-3 without the
    delay and 1.4e-2 with it (at every plant step tried)."""
    sc = asv.Scenario.preset("ftuo-ismc")
    bands = {}
    for timing in ("immediate", "one_period_delay"):
        run = sc.run_sampled(50.0, horizon=20.0, timing=timing)
        e, t = delay_cost.eta_error(run), run["t"]
        bands[timing] = e[(t >= 15) & (t <= 20)].max()
    assert bands["immediate"] < 3e-3 < 1e-2 < bands["one_period_delay"] < 3e-2
