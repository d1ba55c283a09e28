"""Outputs no other test read, each against a value computed elsewhere:

- Vessel.mass_matrix_inverse against NumPy's inverse of M (10) written out in
  the example, hydrodynamic_force_jacobian against central differences of
  (C(nu) + D(nu)) nu of (11)-(12) in NumPy, kinetic_energy against nu'M nu/2;
- Trace.s_dot against the reaching law (24) itself: with the plant equal to
  the model and no disturbance, the ISMC makes s' = -xi_1 sig^alpha(s) -
  xi_2 sig^beta(s) exactly (Theorem 1's construction), here with xi_1 != xi_2
  and alpha, beta off the paper's; Trace.z = s - sigma_e (22);
  Trace.disturbance against d(t) of (42) in NumPy and
  Trace.lumped_disturbance against Phi = -R(phi) M^-1 (C + D) nu + d of (36);
- Scenario.run_sampled's limits: tau within them and at them, the limited
  count, anti-windup against none, and the whole run against a Python loop
  of SampledController with the same limits around the NumPy plant;
- lemma1_certificate against SciPy's settling times of Lemma 1
  (verification/lemma1_settling.json, DOP853 and the exact last crossing).
"""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest

import asv_fixed_time as asv
import embed_ftuo_ismc as example
from conftest import REPO

rng = np.random.default_rng(20201223)


def random_vessel():
    params = {k: v * rng.uniform(0.8, 1.2) for k, v in asv.Vessel.cybership2().params().items()}
    # Y_r' = N_v' != 0 keeps M symmetric with its off-diagonal terms in play.
    params["y_r_dot"] = params["n_v_dot"] = -0.3
    return asv.Vessel(**params)


@pytest.mark.parametrize("trial", range(10))
def test_the_vessels_inverse_jacobian_and_energy_against_numpy(trial):
    vessel = random_vessel()
    numpy = example.NumpyVessel(vessel.params())
    np.testing.assert_allclose(vessel.mass_matrix_inverse(), np.linalg.inv(numpy.M), rtol=1e-13, atol=1e-16)
    # Away from the kinks of |u|, |v|, |r| (the damping is not smooth there).
    nu = rng.uniform(0.2, 1.5, 3) * rng.choice([-1.0, 1.0], 3)
    force = lambda n: (numpy.coriolis(n) + numpy.damping(n)) @ n  # noqa: E731
    h = 1e-6
    fd = np.column_stack([(force(nu + h * e) - force(nu - h * e)) / (2 * h) for e in np.eye(3)])
    np.testing.assert_allclose(vessel.hydrodynamic_force_jacobian(nu), fd, rtol=1e-7, atol=1e-7)
    assert vessel.kinetic_energy(nu) == pytest.approx(0.5 * nu @ numpy.M @ nu, rel=1e-14)


def with_gains(name: str, **values: float) -> asv.Scenario:
    text = asv.Scenario.preset(name).to_toml()
    for key, value in values.items():
        text, n = re.subn(rf"^{key} = .*$", f"{key} = {value!r}", text, count=1, flags=re.M)
        assert n == 1, key
    return asv.Scenario.from_toml(text)


def sig(x, p):
    return np.sign(x) * np.abs(x) ** p


def test_s_dot_is_the_reaching_law_and_z_is_s_minus_sigma_e():
    xi_1, xi_2, alpha, beta = 2.5, 3.5, 0.3, 1.7
    trace = with_gains("ismc-case1", xi_1=xi_1, xi_2=xi_2, alpha=alpha, beta=beta).run(horizon=3.0)
    s = trace.s
    expected = -xi_1 * sig(s, alpha) - xi_2 * sig(s, beta)
    # Measured: 4.4e-15 (the identity holds up to the rounding of tau's terms).
    np.testing.assert_allclose(trace.s_dot, expected, rtol=0, atol=1e-9)
    # s(0) = 0; after it the RK4-discretised reaching law keeps |s| near
    # 2e-5, where s' is near 0.097: s' and s are far apart.
    assert np.abs(trace.s_dot - trace.s).max() > 0.05
    np.testing.assert_allclose(trace.z, trace.s - trace.sigma_e, rtol=0, atol=1e-12)
    assert np.abs(trace.z).max() > 1e-3


def test_the_disturbance_columns_are_d_of_42_and_phi_of_36():
    trace = asv.Scenario.preset("ftuo-ismc").run(horizon=2.0)
    d = np.array([example.disturbance(t) for t in trace.t])
    np.testing.assert_allclose(trace.disturbance, d, rtol=0, atol=1e-12)
    numpy = example.NumpyVessel(asv.Vessel.cybership2().params())
    phi = np.array([
        -example.rotation(eta[2]) @ np.linalg.solve(numpy.M, (numpy.coriolis(nu) + numpy.damping(nu)) @ nu) + dk
        for eta, nu, dk in zip(trace.eta, trace.nu, d)
    ])
    np.testing.assert_allclose(trace.lumped_disturbance, phi, rtol=0, atol=1e-10)
    assert np.abs(trace.lumped_disturbance - trace.disturbance).max() > 0.1
    # tau at each 10 ms record is the tau of the RK4 step that starts there
    # (h = 1 ms: every tenth of step_tau), bit for bit.
    assert trace.config()["step"] == 1e-3 and trace.config()["record_interval"] == 0.01
    assert trace.step_tau.shape == (2000, 3)
    assert np.array_equal(trace.step_tau[::10], trace.tau[:-1])
    # z is z of (22), not the estimate.
    np.testing.assert_allclose(trace.z, trace.s - trace.sigma_e, rtol=0, atol=1e-12)


def python_loop(limits: asv.ActuatorLimits, seconds: float):
    """The ISMC of case 1 at 50 Hz under `limits`, around the NumPy plant."""
    vessel = asv.Vessel.cybership2()
    numpy = example.NumpyVessel(vessel.params())
    law = asv.Ismc(vessel, asv.FixedTimeGains.uniform(0.7, 5.0),
                   asv.ReachingGains(xi_1=3.0, xi_2=3.0, alpha=0.5, beta=2.0))
    c = asv.SampledController(law, max_substep=1e-3, limits=limits)
    ref = asv.ReferenceModel(vessel, [1.0, 2.0, math.pi / 4], [0.0] * 3)
    x = np.array([2.0, 1.0, math.pi / 2, 0.0, 0.0, 0.0])
    taus, limited = [], 0
    d = ref.desired()
    for k in range(round(seconds * 50)):
        tau = c.step(0.02, x[:3], x[3:], d)
        taus.append(tau)
        limited += c.was_limited
        for j in range(20):
            x = example.rk4(lambda t, z: numpy.rhs(z, tau, np.zeros(3)), k * 0.02 + j * 1e-3, x, 1e-3)
        d = ref.advance(0.02)
    return np.array(taus), limited


def test_run_sampled_applies_its_limits():
    scenario = asv.Scenario.preset("ismc-case1")
    assert scenario.to_toml().count("alpha = 0.5") == 1 and 'kind = "none"' in scenario.to_toml()
    bound = np.array([100.0, 120.0, 8.0])
    limits = asv.ActuatorLimits(magnitude=list(bound), anti_windup=True)
    run = scenario.run_sampled(50.0, horizon=2.0, limits=limits)
    free = scenario.run_sampled(50.0, horizon=2.0)
    tau = run["tau"]
    assert np.all(np.abs(tau) <= bound)
    at_bound = np.any(np.abs(tau) == bound, axis=1)
    assert run["limited_samples"] == at_bound.sum() >= 5
    assert free["limited_samples"] == 0 and np.abs(free["tau"]).max() > 300
    windup = scenario.run_sampled(50.0, horizon=2.0,
                                  limits=asv.ActuatorLimits(magnitude=list(bound), anti_windup=False))
    assert not np.array_equal(windup["tau"], tau)
    # The same law, limits and plant in a Python loop (the NumPy plant and
    # the crate's agree to rounding while the loop does not chatter).
    ours, limited = python_loop(limits, 2.0)
    assert limited == run["limited_samples"]
    np.testing.assert_allclose(ours, tau, rtol=0, atol=1e-8)


def test_lemma1_certificate_against_scipy():
    scipy = json.loads((REPO / "verification" / "lemma1_settling.json").read_text())
    for law in scipy["laws"]:
        g = law["gains"]
        cert = asv.lemma1_certificate(asv.FixedTimeGains(**g))
        assert cert["gains"] == g
        # The crate samples settling at 1 ms; SciPy finds the exact crossing.
        ours = np.array([t for _, t in cert["decade_times"]])
        theirs = np.array([t for _, t in law["decade_times"]])
        assert [r for r, _ in cert["decade_times"]] == [r for r, _ in law["decade_times"]]
        assert np.all(np.abs(ours - theirs) <= 1e-3 + 1e-9)
        assert abs(cert["grid_supremum"] - law["grid_supremum"]) <= 1e-3
        assert tuple(cert["argmax"]) == tuple(law["argmax"])
        assert cert["tolerance"] == law["tolerance"]
        # t_f = sup + D2 q/(1 - q) + 1 ms with q = D2/D1 of the last three
        # decade times (errata E15), from the certificate's own other outputs.
        t = [x for _, x in cert["decade_times"][-3:]]
        d1, d2 = t[1] - t[0], t[2] - t[1]
        assert cert["tail_ratio"] == d2 / d1
        q = cert["tail_ratio"]
        assert cert["bound"] == pytest.approx(cert["grid_supremum"] + d2 * q / (1 - q) + 1e-3, rel=1e-15)
        # It covers every settling time SciPy found on the grid.
        assert cert["bound"] >= max(max(row) for row in law["settling_times"]) + 1e-3 - 1e-9
