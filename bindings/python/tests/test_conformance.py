"""The Python package replays the conformance corpus (golden/conformance, made
by the Rust crate: `cargo run --example conformance_corpus`), every case.

For each case the package builds the vessel, the gains, the law, the limits
and the reference model from the case's numbers, and at each sample compares
bit for bit with what the Rust SampledController gave:
- the reference model's desired state (eta_d, nu_d, tau_d, theta_d), which
  ReferenceModel's `thrust`, `t0`, `max_step` and vessel decide, and the
  theta of Desired.of_model on the reference vessel;
- tau, the state x_c, the clock and `was_limited` of SampledController, fed
  a Desired(...) built from the corpus's four vectors;
- tau again from the law's own output map at the state before the step, and
  the state after it from the law's derivative under this file's own RK4
  (to rounding: the sum's order is this file's);
- s against sigma_e + z computed here in NumPy (to rounding).
"""

from __future__ import annotations

import math
import pathlib
import sys

import numpy as np
import pytest

import asv_fixed_time as asv

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2]))
import corpus  # noqa: E402
from embed_ftuo_ismc import rk4  # noqa: E402  (the example's own RK4, not the crate's)

CASES = corpus.cases()


def law_of(case: corpus.Case):
    h = case.header
    f = h["fixed_time"]
    fixed = asv.FixedTimeGains(rho=f[0], k1=f[1], k1_prime=f[2], k1_double_prime=f[3],
                               k2=f[4], k2_prime=f[5], k2_double_prime=f[6])
    r = h["reaching"]
    reaching = asv.ReachingGains(xi_1=r[0], xi_2=r[1], alpha=r[2], beta=r[3])
    p, u = h["paper_observer"], h["uniform_observer"]
    observer = (
        asv.ObserverGains(lambda_1=p[0:3], lambda_2=p[3:6], beta=p[6:9], gamma=p[9:12])
        if case.observer == 0
        else asv.UniformObserverGains(k_1=u[0:3], k_2=u[3:6], mu_1=u[6:9], mu_2=u[9:12])
    )
    model = asv.Vessel(**case.vessel_params("model"))
    if case.law == 0:
        return asv.Ismc(model, fixed, reaching)
    if case.law == 1:
        return asv.FtdoIsmc(model, fixed, reaching, observer)
    return asv.FtuoIsmc(asv.InertiaModel.of(model), fixed, reaching, observer)


def sampled_of(case: corpus.Case, law):
    limits = case.limits
    return asv.SampledController(
        law,
        max_substep=case.one("max_substep"),
        limits=None if limits is None else asv.ActuatorLimits(**limits),
        timing=TIMINGS[int(case.one("timing"))],
    )


TIMINGS = ("immediate", "one_period_delay")


def reference_of(case: corpus.Case):
    t = case.header["reference_thrust"]
    ref = case.header["reference"]
    return asv.ReferenceModel(
        asv.Vessel(**case.vessel_params("reference_model")),
        ref[1:4],
        ref[4:7],
        thrust=asv.PeriodicThrust(surge=t[0], sway=t[1], yaw=t[2], angular_frequency=t[3]),
        t0=ref[0],
        max_step=ref[7],
    )


def rotation(phi):
    c, s = math.cos(phi), math.sin(phi)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def within_one_ulp(got, want):
    """Each entry within one unit in the last place of Python's: the crate's
    sin and cos are the libm crate's, Python's the C library's, and each is
    within an ulp of the exact value (a sign or a transposition is not)."""
    got, want = np.asarray(got), np.asarray(want)
    return bool(np.all(np.abs(got - want) <= np.spacing(np.abs(want))))


def test_the_corpus_covers_what_the_bindings_must_replay():
    """The corpus's own coverage, so a regenerated corpus cannot drop a path."""
    h = [c.header for c in CASES]
    assert {c.law for c in CASES} == {0, 1, 2}
    assert {c.observer for c in CASES if c.law != 0} == {0, 1}
    assert {x["period"][0] for x in h} >= {0.02, 0.05, 0.013}
    # A max_substep that does not divide T (0.02/3e-3 = 6.67: 7 sub-steps of T/7).
    ratios = [x["period"][0] / x["max_substep"][0] for x in h]
    assert any(abs(r - round(r)) > 1e-9 for r in ratios)
    assert any(x["start"][0] != 0 for x in h)
    limited = [c for c in CASES if c.limits]
    assert {c.limits["anti_windup"] for c in limited if c.limits["magnitude"][0] < math.inf} == {True, False}
    assert any(c.limits["rate"][0] < math.inf for c in limited)
    assert all(any(s.limited for s in c.samples()) for c in limited)
    cs2 = asv.Vessel.cybership2().params()
    assert any(c.vessel_params("model") != cs2 for c in CASES)
    assert any(c.vessel_params("reference_model") != cs2 for c in CASES)
    assert any(x["reference_thrust"] != list(asv.PeriodicThrust().as_dict().values()) for x in h)
    assert any(e[0] == "reset" for c in CASES for e in c.events)
    # One period of delay: alone, under limits (the rate limit's base is the
    # delayed tau), across a reset (which forgets the pending tau).
    delayed = [c for c in CASES if c.one("timing") == 1]
    assert {c.law for c in delayed} == {0, 1, 2}
    assert any(c.limits and c.limits["rate"][0] < math.inf for c in delayed)
    assert any(e[0] == "reset" for c in delayed for e in c.events)
    # Gains whose every pair differs (a swap of two shows).
    for x in h:
        if x["fixed_time"][1] != 5.0:
            assert len(set(x["fixed_time"][1:])) == 6 and x["reaching"][0] != x["reaching"][1]
            assert len(set(x["paper_observer"])) == 12 and len(set(x["uniform_observer"])) == 12


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_the_package_replays_the_case_bit_for_bit(case):
    law = law_of(case)
    controller = sampled_of(case, law)
    reference = reference_of(case)
    ref_vessel = asv.Vessel(**case.vessel_params("reference_model"))
    controller.reset(case.one("start"))
    assert controller.time == case.one("start") and controller.state is None
    assert controller.max_substep == case.one("max_substep")
    delayed = controller.timing == "one_period_delay"
    assert delayed == (case.one("timing") == 1)
    count = 0
    # With one period of delay, tau is the law's output at the previous sample
    # (zero at the first and after a reset).
    computed = np.zeros(3)
    for kind, event in case.events:
        if kind == "reset":
            controller.reset(event)
            assert controller.state is None and controller.time == event
            assert np.array_equal(controller.held_thrust(), np.zeros(3))
            computed = np.zeros(3)
            continue
        s = event
        d = reference.desired()
        for got, want in ((d.eta, s.eta_d), (d.nu, s.nu_d), (d.thrust, s.tau_d), (d.theta, s.theta_d)):
            assert corpus.same_bits(got, want), f"sample {count}: the reference model's desired state"
        of_model = asv.Desired.of_model(ref_vessel, s.eta_d, s.nu_d, s.tau_d)
        assert corpus.same_bits(of_model.theta, s.theta_d)
        desired = asv.Desired(s.eta_d, s.nu_d, s.tau_d, s.theta_d)
        assert within_one_ulp(desired.rotation, rotation(s.eta_d[2]))
        before = controller.state
        x0 = law.initial_state(s.eta, s.nu, desired) if before is None else before
        t = controller.time
        tau = controller.step(s.dt, s.eta, s.nu, desired)
        assert corpus.same_bits(tau, s.tau), f"sample {count}: tau {tau} against {s.tau}"
        assert corpus.same_bits(controller.held_thrust(), s.tau)
        assert controller.was_limited == s.limited, f"sample {count}"
        state = controller.state
        assert corpus.same_bits(state, s.state[: law.state_len]), f"sample {count}: the state"
        assert np.array_equal(s.state[law.state_len:], np.zeros(9 - law.state_len))
        assert controller.time == s.time
        # The law's own maps: tau where no limit acted, the state after one
        # period from the derivative, and s = sigma_e + z of (22).
        if case.limits is None:
            output = law.output(t, x0, s.eta, s.nu, desired)
            assert corpus.same_bits(computed if delayed else output, s.tau), f"sample {count}"
            computed = output
            n = math.ceil(s.dt / case.one("max_substep"))
            x = np.array(x0)
            for k in range(n):
                x = rk4(lambda tk, xk: law.derivative(tk, xk, s.eta, s.nu, desired, s.tau),
                        t + k * (s.dt / n), x, s.dt / n)
            assert np.allclose(x, state, rtol=1e-12, atol=1e-12), f"sample {count}"
        sigma_e = rotation(s.eta[2]) @ s.nu - rotation(s.eta_d[2]) @ s.nu_d
        assert np.allclose(s.s, sigma_e + x0[:3], rtol=1e-13, atol=1e-14), f"sample {count}: s"
        reference.advance(s.dt)
        count += 1
    assert count == int(case.one("samples"))


def test_a_replay_differs_when_a_gain_pair_is_swapped():
    """The corpus's distinct gains make a swap visible: xi_1 and xi_2 swapped
    (and k1, k1' swapped) give another tau from the second sample on."""
    case = next(c for c in CASES if c.name == "ftuo-reset")
    f, r = case.header["fixed_time"], case.header["reaching"]
    p = case.header["paper_observer"]
    for fixed, reaching in (
        (dict(k1=f[2], k1_prime=f[1]), dict(xi_1=r[0], xi_2=r[1])),
        (dict(k1=f[1], k1_prime=f[2]), dict(xi_1=r[1], xi_2=r[0])),
    ):
        law = asv.FtuoIsmc(
            asv.InertiaModel.of(asv.Vessel(**case.vessel_params())),
            asv.FixedTimeGains(rho=f[0], k1_double_prime=f[3], k2=f[4], k2_prime=f[5],
                               k2_double_prime=f[6], **fixed),
            asv.ReachingGains(alpha=r[2], beta=r[3], **reaching),
            asv.ObserverGains(lambda_1=p[0:3], lambda_2=p[3:6], beta=p[6:9], gamma=p[9:12]),
        )
        c = asv.SampledController(law, max_substep=case.one("max_substep"))
        samples = case.samples()[:5]
        taus = [c.step(s.dt, s.eta, s.nu, asv.Desired(s.eta_d, s.nu_d, s.tau_d, s.theta_d))
                for s in samples]
        assert not np.array_equal(taus[1], samples[1].tau)
