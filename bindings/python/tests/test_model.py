"""The model and the laws through the binding against independent forms.

- M, C(nu), D(nu) against eqs. (10)-(12) written out with NumPy in the
  example (a sign of C13 or a swapped |v|, |r| shows at a random nu);
- the plant's Jacobian against central differences of plant_rhs;
- a law's output map and state derivative: the sampled controller's tau is
  the law's own output at the state it holds (the binding's state layout
  and argument order), and its state after one step is one RK4 step of the
  law's derivative (what max_substep = dt means);
- Vessel(**params) keeps CyberShip II's values for the parameters not given.
"""

from __future__ import annotations

import numpy as np
import pytest

import asv_fixed_time as asv
import embed_ftuo_ismc as example

rng = np.random.default_rng(20200403)


@pytest.mark.parametrize("trial", range(20))
def test_mass_coriolis_damping_equal_eqs_10_to_12(trial):
    params = asv.Vessel.cybership2().params()
    # A vessel with every coefficient moved, so that no two coincide.
    params = {k: v * rng.uniform(0.8, 1.2) for k, v in params.items()}
    vessel = asv.Vessel(**params)
    numpy = example.NumpyVessel(vessel.params())
    nu = rng.uniform(-2.0, 2.0, 3)
    np.testing.assert_allclose(vessel.mass_matrix(), numpy.M, rtol=1e-15, atol=0)
    np.testing.assert_allclose(vessel.coriolis(nu), numpy.coriolis(nu), rtol=1e-14, atol=1e-14)
    np.testing.assert_allclose(vessel.damping(nu), numpy.damping(nu), rtol=1e-14, atol=1e-14)
    eta, tau, d = rng.uniform(-1, 1, 3), rng.uniform(-50, 50, 3), rng.uniform(-5, 5, 3)
    eta_dot, nu_dot = vessel.plant_rhs(eta, nu, tau, d)
    np.testing.assert_allclose(np.concatenate([eta_dot, nu_dot]),
                               numpy.rhs(np.concatenate([eta, nu]), tau, d), rtol=1e-12, atol=1e-12)


def test_the_plant_jacobian_equals_central_differences():
    vessel = asv.Vessel.cybership2()
    for _ in range(10):
        eta, nu, d = rng.uniform(-1, 1, 3), rng.uniform(0.2, 1.5, 3) * rng.choice([-1, 1], 3), rng.uniform(-5, 5, 3)
        tau = np.zeros(3)
        jac = vessel.plant_jacobian(eta, nu, d)
        x = np.concatenate([eta, nu])
        h = 1e-6
        fd = np.zeros((6, 6))
        for j in range(6):
            e = np.zeros(6)
            e[j] = h
            up = np.concatenate(vessel.plant_rhs((x + e)[:3], (x + e)[3:], tau, d))
            dn = np.concatenate(vessel.plant_rhs((x - e)[:3], (x - e)[3:], tau, d))
            fd[:, j] = (up - dn) / (2 * h)
        np.testing.assert_allclose(jac, fd, rtol=1e-6, atol=1e-7)
    np.testing.assert_allclose(vessel.input_jacobian(), np.linalg.inv(vessel.mass_matrix()), rtol=1e-14)


def test_vessel_keywords_override_only_what_they_name():
    base = asv.Vessel.cybership2().params()
    v = asv.Vessel(m=30.0)
    p = v.params()
    assert p["m"] == 30.0
    assert {k: x for k, x in p.items() if k != "m"} == {k: x for k, x in base.items() if k != "m"}
    assert asv.Vessel() == asv.Vessel.cybership2() and v != asv.Vessel.cybership2()


@pytest.mark.parametrize("which", ["ismc", "ftdo", "ftuo"])
def test_the_sampled_controller_is_the_laws_output_map_and_one_rk4_step(which):
    v = asv.Vessel.cybership2()
    ft = asv.FixedTimeGains(rho=0.4, k1=3.0, k1_prime=4.0, k1_double_prime=5.0,
                            k2=6.0, k2_prime=7.0, k2_double_prime=8.0)
    rg = asv.ReachingGains(xi_1=2.5, xi_2=3.5, alpha=0.3, beta=1.7)
    og = asv.ObserverGains(lambda_1=[5.0, 6.0, 7.0], lambda_2=[8.0, 9.0, 10.0],
                           beta=[9.5, 7.5, 4.5], gamma=[0.4, 0.5, 1.2])
    law = {"ismc": lambda: asv.Ismc(v, ft, rg),
           "ftdo": lambda: asv.FtdoIsmc(v, ft, rg, og),
           "ftuo": lambda: asv.FtuoIsmc(asv.InertiaModel.of(v), ft, rg, og)}[which]()
    eta, nu = np.array([1.3, 2.4, 0.9]), np.array([0.3, -0.2, 0.1])
    yd = asv.Desired.of_model(v, [1.0, 2.0, 0.7], [0.2, 0.1, -0.05], [10.0, 5.0, 1.0])
    c = asv.SampledController(law, max_substep=0.01)
    x0 = law.initial_state(eta, nu, yd)
    assert x0.shape == (law.state_len,)
    # The layout: z(0) = 0 (22); chi(0) or e(0) = sigma_e(0), estimate 0
    # ((29), (37)); sigma_e from eq. (15), (20) in NumPy.
    sigma_e = example.rotation(eta[2]) @ nu - example.rotation(yd.eta[2]) @ yd.nu
    assert np.array_equal(x0[:3], np.zeros(3))
    if which != "ismc":
        np.testing.assert_allclose(x0[3:6], sigma_e, rtol=1e-14, atol=1e-16)
        assert np.array_equal(x0[6:], np.zeros(3))
    tau = c.step(0.01, eta, nu, yd)
    assert np.array_equal(tau, law.output(0.0, x0, eta, nu, yd))
    # One RK4 step of x' = f(t, x, y, y_d, tau) with everything held.
    f = lambda t, x: law.derivative(t, x, eta, nu, yd, tau)  # noqa: E731
    h = 0.01
    k1 = f(0.0, x0)
    k2 = f(h / 2, x0 + h / 2 * k1)
    k3 = f(h / 2, x0 + h / 2 * k2)
    k4 = f(h, x0 + h * k3)
    np.testing.assert_allclose(c.state, x0 + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4), rtol=1e-14, atol=1e-15)
    assert c.time == pytest.approx(0.01)
    # reset forgets the state; setting it back resumes from it.
    saved = c.state.copy()
    c.reset()
    assert c.state is None and c.time == 0.0
    c.state = saved
    assert np.array_equal(c.state, saved)


def test_actuator_limits_clip_tau():
    v = asv.Vessel.cybership2()
    law = asv.Ismc(v, asv.FixedTimeGains.uniform(0.3, 5.0),
                   asv.ReachingGains(xi_1=4.0, xi_2=4.0, alpha=0.5, beta=2.0))
    yd = asv.Desired.of_model(v, [1.0, 2.0, 0.78], [0.0] * 3, [10.0, 0.0, 0.0])
    free = asv.SampledController(law).step(0.02, [2.0, 1.0, 1.57], [0.0] * 3, yd)
    limited = asv.SampledController(law, limits=asv.ActuatorLimits(magnitude=[50.0, 60.0, 5.0]))
    tau = limited.step(0.02, [2.0, 1.0, 1.57], [0.0] * 3, yd)
    assert np.array_equal(tau, np.clip(free, [-50, -60, -5], [50, 60, 5]))
    assert limited.was_limited and np.abs(free).max() > 60


def test_t0_is_lemma_2_applied_to_the_reaching_law():
    """T0 of (27) from Lemma 2 written here: for V = s_i^2/2 the reaching law
    gives V' = -a V^p - b V^q with a = 2^((alpha+1)/2) xi_1, p = (alpha+1)/2,
    b = 2^((beta+1)/2) xi_2, q = (beta+1)/2, and Lemma 2 bounds the time by
    1/(a(1-p)) + 1/(b(q-1)). xi_1 != xi_2 so that swapping them shows."""
    for _ in range(20):
        xi_1, xi_2 = rng.uniform(0.5, 8.0, 2)
        alpha, beta = rng.uniform(0.05, 0.95), rng.uniform(1.05, 4.0)
        a, p = 2 ** ((alpha + 1) / 2) * xi_1, (alpha + 1) / 2
        b, q = 2 ** ((beta + 1) / 2) * xi_2, (beta + 1) / 2
        expected = 1 / (a * (1 - p)) + 1 / (b * (q - 1))
        g = asv.ReachingGains(xi_1=xi_1, xi_2=xi_2, alpha=alpha, beta=beta)
        assert asv.reaching_time_bound(g) == pytest.approx(expected, rel=1e-13)


def test_the_observer_bound_is_undefined_where_errata_e8_says():
    # gamma <= 1 (Section 5) leaves the bound after (30) undefined (errata E8).
    assert asv.observer_time_bound(asv.ObserverGains.section_5_3(), [1.0, 1.0, 1.0]) == [None] * 3
    g = asv.ObserverGains(lambda_1=[6.0] * 3, lambda_2=[6.0] * 3, beta=[9.0, 7.0, 4.0],
                          gamma=[1.5, 1.5, 0.9])
    bounds = asv.observer_time_bound(g, [1.0, 1.0, 1.0])
    assert bounds[2] is None
    # The formula after (30) (errata E9 reading), minimised over eps on a
    # grid here, against the crate's closed-form minimiser.
    for i, (lam1, lam2, beta, gamma) in enumerate([(6.0, 6.0, 9.0, 1.5), (6.0, 6.0, 7.0, 1.5)]):
        big_m, small_m = beta - 1.0, beta + 1.0
        h = 1 / lam1 + (2 * np.e / (small_m * lam1)) ** (1 / 3)
        factor = 1 + 1 / (small_m * (1 / big_m - h / lam1))
        eps = np.geomspace(1e-6, 1e6, 2_000_001)
        t = (1 / (lam2 * (gamma - 1) * eps ** (gamma - 1)) + 2 * np.sqrt(eps) / lam1) * factor
        assert bounds[i] == pytest.approx(t.min(), rel=1e-9)
        assert bounds[i] <= t.min()
    # beta_i <= kappa_i (Assumption 1 violated) leaves it undefined too.
    assert asv.observer_time_bound(g, [9.0, 1.0, 1.0])[0] is None
