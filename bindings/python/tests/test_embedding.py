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


def replay(run, gains) -> np.ndarray:
    fixed_time, reaching, observer = (g.as_dict() for g in gains)
    settings = [example.PERIOD]
    settings += [fixed_time[k] for k in
                 ("rho", "k1", "k1_prime", "k1_double_prime", "k2", "k2_prime", "k2_double_prime")]
    settings += [reaching[k] for k in ("xi_1", "xi_2", "alpha", "beta")]
    for k in ("lambda_1", "lambda_2", "beta", "gamma"):
        settings += list(observer[k])
    lines = [" ".join(repr(float(v)) for v in settings)]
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
    run = example.simulate(seconds=6.0)
    tau = replay(run, example.section_5_3_gains())
    assert tau.shape == run["tau"].shape == (300, 3)
    assert np.array_equal(tau, run["tau"])


def test_tau_equals_the_rust_loop_with_every_gain_pair_distinct():
    gains = (
        asv.FixedTimeGains(rho=0.4, k1=3.0, k1_prime=4.0, k1_double_prime=5.0,
                           k2=6.0, k2_prime=7.0, k2_double_prime=8.0),
        asv.ReachingGains(xi_1=2.5, xi_2=3.5, alpha=0.3, beta=1.7),
        asv.ObserverGains(lambda_1=[5.0, 6.0, 7.0], lambda_2=[8.0, 9.0, 10.0],
                          beta=[9.5, 7.5, 4.5], gamma=[0.4, 0.5, 1.2]),
    )
    run = example.simulate(seconds=2.0, gains=gains)
    tau = replay(run, gains)
    assert np.array_equal(tau, run["tau"])
    # And the gains matter: the paper's gains fed the same measurements differ.
    paper = replay(run, example.section_5_3_gains())
    assert not np.allclose(paper[1:], run["tau"][1:])


def test_the_python_loop_tracks_section_5_3_to_1e_3_by_4_s():
    run = example.simulate(seconds=5.0)
    first = np.argmax(run["eta_error"] < 1e-3)
    assert run["eta_error"][first] < 1e-3
    assert run["t"][first] <= 4.0
    assert run["eta_error"][0] == 1.0  # |x(0) - x_d(0)| of Section 5.3
