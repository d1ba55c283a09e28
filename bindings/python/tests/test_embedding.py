"""FTUO-ISMC at 50 Hz in a Python loop around a NumPy plant
(examples/embed_ftuo_ismc.py: eqs. (6)-(7), (10)-(12), (42) and RK4
written there, sharing no code with the crate).

Three comparisons, each with another implementation:
- the NumPy plant against the crate's sampled loop (`Scenario.run_sampled`,
  the crate's plant and RK4): while the closed loop is not yet chattering
  (t <= 3 s) the two agree to rounding, which a wrong sign or coefficient in
  either plant, or a measurement handed over as (nu, eta), would break;
- tau against a separate Rust process (examples/replay_sampled.rs) fed the
  measurements the Python loop recorded: equal, for the paper's gains and for
  gains whose every pair differs (xi_1 != xi_2, lambda_1 != lambda_2, ...),
  so a gain passed to the wrong slot shows;
- tracking: |eta_e|inf below 1e-3 by 4 s, where the Rust example (a) is
  below it (its printed 5.5e-4 at 4.0 s).
"""

from __future__ import annotations

import numpy as np

import asv_fixed_time as asv
import embed_ftuo_ismc as example
from conftest import cargo


# The numbers of each gain set, in the replay's order, written once here;
# the Python objects are built from the same literals by keyword.
PAPER = [0.3] + [5.0] * 6 + [4.0, 4.0, 0.1, 2.0] + [6.0] * 6 + [9.0, 7.0, 4.0, 0.3, 0.3, 0.6]
DISTINCT = ([0.4, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0] + [2.5, 3.5, 0.3, 1.7]
            + [5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 9.5, 7.5, 4.5, 0.4, 0.5, 1.2])


def gains_of(n):
    return (
        asv.FixedTimeGains(rho=n[0], k1=n[1], k1_prime=n[2], k1_double_prime=n[3],
                           k2=n[4], k2_prime=n[5], k2_double_prime=n[6]),
        asv.ReachingGains(xi_1=n[7], xi_2=n[8], alpha=n[9], beta=n[10]),
        asv.ObserverGains(lambda_1=n[11:14], lambda_2=n[14:17], beta=n[17:20], gamma=n[20:23]),
    )


def replay(run, numbers) -> np.ndarray:
    lines = [" ".join(repr(float(v)) for v in [example.PERIOD, *numbers])]
    lines += [" ".join(repr(float(v)) for v in y) for y in run["y"]]
    out = cargo("run", "-q", "--example", "replay_sampled", stdin="\n".join(lines) + "\n")
    return np.array([[float(v) for v in line.split()] for line in out.splitlines()])


def test_the_numpy_plant_follows_the_crates_sampled_loop_until_it_chatters():
    run = example.simulate(seconds=3.0)
    rust = asv.Scenario.preset("ftuo-ismc").run_sampled(50.0, horizon=3.0)
    assert run["t"].shape == rust["t"].shape == (151,)
    rel = np.abs(run["error"] - rust["error"]) / rust["error"]
    # Measured: 1.1e-13 over the 3 s; two RK4s summing in another order.
    assert rel.max() < 1e-11
    assert np.abs(run["tau"] - rust["tau"]).max() < 1e-8


def test_tau_equals_the_rust_sampled_loop_fed_the_same_measurements():
    assert gains_of(PAPER) == example.section_5_3_gains()
    run = example.simulate(seconds=6.0)
    tau = replay(run, PAPER)
    assert tau.shape == run["tau"].shape == (300, 3)
    assert np.array_equal(tau, run["tau"])


def test_tau_equals_the_rust_loop_with_every_gain_pair_distinct():
    run = example.simulate(seconds=2.0, gains=gains_of(DISTINCT))
    tau = replay(run, DISTINCT)
    assert np.array_equal(tau, run["tau"])
    # And the gains matter: the paper's gains fed the same measurements differ.
    paper = replay(run, PAPER)
    assert not np.allclose(paper[1:], run["tau"][1:])


def test_the_python_loop_tracks_section_5_3_to_1e_3_by_4_s():
    run = example.simulate(seconds=5.0)
    first = np.argmax(run["eta_error"] < 1e-3)
    assert run["eta_error"][first] < 1e-3
    assert run["t"][first] <= 4.0
    assert run["eta_error"][0] == 1.0  # |x(0) - x_d(0)| of Section 5.3
