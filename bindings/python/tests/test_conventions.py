"""The package behaves as NumPy and SciPy users expect; each test fails
without its convention:

- any real array-like where a vector is (int64, float32, lists, tuples),
  converted as numpy.asarray would, the result bit for bit the float64 one;
  and mypy accepts an int array where the stubs say it may;
- batch evaluation along a leading axis, checked against n single calls bit
  for bit, unbatched arguments used for every row;
- pickling and copy.deepcopy for the value classes, the laws, Desired,
  ReferenceModel and SampledController (a branched rollout goes on bit for
  bit), Scenario and Trace; a multiprocessing pool over a law;
- constructors whose parameters inspect.signature names (not **kwargs);
- a repr that evaluates back to an equal object; __hash__ matching __eq__;
- Trace.to_dict / to_pandas, and metrics() typed in the stubs.
"""

from __future__ import annotations

import copy
import inspect
import math
import multiprocessing
import pickle
import subprocess
import sys

import numpy as np
import pytest

import asv_fixed_time as asv

rng = np.random.default_rng(20201224)
V = asv.Vessel.cybership2()
FIXED = asv.FixedTimeGains(rho=0.4, k1=3.0, k1_prime=4.0, k1_double_prime=5.0, k2=6.0, k2_prime=7.0,
                           k2_double_prime=8.0)
REACH = asv.ReachingGains(xi_1=2.5, xi_2=3.5, alpha=0.3, beta=1.7)
OBS = asv.ObserverGains(lambda_1=[5.0, 6.0, 7.0], lambda_2=[8.0, 9.0, 10.0], beta=[9.5, 7.5, 4.5],
                        gamma=[0.4, 0.5, 1.2])
LAWS = {
    "ismc": asv.Ismc(V, FIXED, REACH),
    "ftdo": asv.FtdoIsmc(V, FIXED, REACH, OBS),
    "ftuo": asv.FtuoIsmc(asv.InertiaModel.of(V), FIXED, REACH,
                         asv.UniformObserverGains(k_1=[5.5, 6.5, 7.5], k_2=[19.0, 15.0, 9.0],
                                                  mu_1=[1.1, 1.3, 0.8], mu_2=[0.9, 1.2, 1.4])),
}
DESIRED = asv.Desired.of_model(V, [1.0, 2.0, 0.7], [0.2, 0.1, -0.05], [10.0, 5.0, 1.0])


def same(a, b) -> bool:
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return a.shape == b.shape and np.array_equal(a.view(np.uint64), b.view(np.uint64))


def test_any_real_array_like_is_a_vector():
    want = V.plant_rhs(np.array([1.0, 2.0, 3.0]), np.array([0.5, -1.0, 2.0]), np.array([4.0, 5.0, 6.0]))
    for eta, nu, tau in (
        (np.array([1, 2, 3]), np.array([0.5, -1.0, 2.0], dtype=np.float32), (4, 5, 6)),
        ([1, 2, 3], (0.5, -1, 2), np.array([4, 5, 6], dtype=np.int32)),
        (np.array([1, 2, 3], dtype=np.uint8), [0.5, -1.0, 2.0], [4.0, 5.0, 6.0]),
    ):
        got = V.plant_rhs(eta, nu, tau)
        assert same(got[0], want[0]) and same(got[1], want[1])
    # float32 is cast as NumPy casts it (its nearest double, not the decimal).
    x32 = np.array([0.1, 0.2, 0.3], dtype=np.float32)
    assert same(V.coriolis(x32), V.coriolis(x32.astype(np.float64)))
    assert not same(V.coriolis(x32), V.coriolis([0.1, 0.2, 0.3]))
    # Non-contiguous and Fortran-ordered arrays read their logical values.
    big = np.arange(9.0).reshape(3, 3)
    assert same(V.coriolis(big[:, 1]), V.coriolis([1.0, 4.0, 7.0]))
    m = np.asfortranarray(V.mass_matrix() * 2)
    assert same(asv.InertiaModel(m).mass(), V.mass_matrix() * 2)


def test_mypy_accepts_what_the_stubs_say_is_accepted(tmp_path):
    snippet = tmp_path / "use.py"
    snippet.write_text(
        "import numpy as np\nimport asv_fixed_time as asv\n"
        "v = asv.Vessel.cybership2()\n"
        "c = v.coriolis(np.array([1, 2, 3]))\n"
        "e = v.kinetic_energy(np.array([1.0, 2.0, 3.0], dtype=np.float32))\n"
        "m = asv.Scenario.preset('ismc-case1').run().metrics()\n"
        "x: float = m['final_error']['eta'] + 1.0\n"
    )
    done = subprocess.run([sys.executable, "-m", "mypy", "--strict", str(snippet)], capture_output=True, text=True)
    assert done.returncode == 0, done.stdout
    # The metrics' keys are typed: a misspelt one is an error.
    snippet.write_text(snippet.read_text() + "y = m['final_errors']\n")
    done = subprocess.run([sys.executable, "-m", "mypy", "--strict", str(snippet)], capture_output=True, text=True)
    assert done.returncode == 1 and "final_errors" in done.stdout


def test_the_models_maps_take_a_batch_equal_to_single_calls():
    n = 7
    eta, nu, tau, d = (rng.uniform(-2, 2, (n, 3)) for _ in range(4))
    a, b = V.plant_rhs(eta, nu, tau, d)
    assert a.shape == b.shape == (n, 3)
    for k in range(n):
        one = V.plant_rhs(eta[k], nu[k], tau[k], d[k])
        assert same(a[k], one[0]) and same(b[k], one[1])
    # An argument without the batch axis is used for every row.
    a, b = V.plant_rhs(eta, nu[0], tau, [0.0, 0.0, 0.0])
    assert all(same(b[k], V.plant_rhs(eta[k], nu[0], tau[k])[1]) for k in range(n))
    for name, shape in (("coriolis", (3, 3)), ("damping", (3, 3)), ("hydrodynamic_force_jacobian", (3, 3))):
        many = getattr(V, name)(nu)
        assert many.shape == (n, *shape)
        assert all(same(many[k], getattr(V, name)(nu[k])) for k in range(n))
    jac = V.plant_jacobian(eta, nu, d)
    assert jac.shape == (n, 6, 6) and all(same(jac[k], V.plant_jacobian(eta[k], nu[k], d[k])) for k in range(n))
    energy = V.kinetic_energy(nu)
    assert energy.shape == (n,) and all(energy[k] == V.kinetic_energy(nu[k]) for k in range(n))
    assert isinstance(V.kinetic_energy(nu[0]), float)
    assert V.coriolis(np.zeros((0, 3))).shape == (0, 3, 3)


@pytest.mark.parametrize("which", list(LAWS))
def test_a_laws_maps_take_a_batch_equal_to_single_calls(which):
    law, n = LAWS[which], 5
    t = rng.uniform(0, 10, n)
    state = rng.uniform(-1, 1, (n, law.state_len))
    eta, nu, tau = (rng.uniform(-2, 2, (n, 3)) for _ in range(3))
    desired = [asv.Desired.of_model(V, rng.uniform(-2, 2, 3), rng.uniform(-1, 1, 3), rng.uniform(-5, 5, 3))
               for _ in range(n)]
    out = law.output(t, state, eta, nu, desired)
    dx = law.derivative(t, state, eta, nu, desired, tau)
    assert out.shape == (n, 3) and dx.shape == (n, law.state_len)
    for k in range(n):
        assert same(out[k], law.output(t[k], state[k], eta[k], nu[k], desired[k]))
        assert same(dx[k], law.derivative(t[k], state[k], eta[k], nu[k], desired[k], tau[k]))
    # One Desired and one time for the whole batch.
    shared = law.output(1.5, state, eta, nu, DESIRED)
    assert all(same(shared[k], law.output(1.5, state[k], eta[k], nu[k], DESIRED)) for k in range(n))
    with pytest.raises(ValueError, match="desired: a batch of 4 rows, but t has 5"):
        law.output(t, state, eta, nu, desired[:4])
    with pytest.raises(TypeError, match="desired: expected a Desired or a sequence of them"):
        law.output(0.0, state[0], eta[0], nu[0], [DESIRED, "no"])


VALUES = [
    V, asv.Vessel(m=30.0, y_r_dot=-0.3, n_v_dot=-0.3), FIXED, REACH, OBS,
    asv.UniformObserverGains.matching(asv.ObserverGains.section_5_3()),
    asv.ActuatorLimits(magnitude=[100.0, 120.0, 8.0], anti_windup=False),
    asv.ActuatorLimits(rate=[1e3, 2e3, 1e2]), asv.PeriodicThrust(surge=6.0, angular_frequency=0.5),
    asv.InertiaModel.of(V), asv.InertiaModel(V.mass_matrix()), DESIRED,
]


@pytest.mark.parametrize("value", VALUES, ids=lambda v: type(v).__name__)
def test_a_value_pickles_copies_and_reprs_to_an_equal_object(value):
    for twin in (pickle.loads(pickle.dumps(value)), copy.deepcopy(value), copy.copy(value),
                 eval(repr(value), {"math": math, **vars(asv)})):
        assert type(twin) is type(value) and twin == value and hash(twin) == hash(value)
    assert "{" not in repr(value) and "Some(" not in repr(value)  # not Rust's Debug
    assert len({value, copy.deepcopy(value)}) == 1


def test_equal_values_built_apart_hash_alike():
    a = asv.Desired([1.0, 0.0, 0.5], [0.0, -0.0, 0.0], [5.0, 2.0, 0.0], [0.0, 0.0, 0.0])
    b = asv.Desired([1.0, -0.0, 0.5], [0.0, 0.0, 0.0], [5.0, 2.0, -0.0], [0.0, 0.0, 0.0])
    assert a == b and hash(a) == hash(b)
    assert asv.FixedTimeGains(rho=0.3, k1=5, k1_prime=5, k1_double_prime=5, k2=5, k2_prime=5,
                              k2_double_prime=5) == asv.FixedTimeGains.uniform(0.3, 5.0)
    assert hash(asv.Vessel(m=23.8)) == hash(V)
    # A value holding a NaN hashes the same each time (Python hashes a NaN by identity).
    nan = asv.Desired([math.nan, 0.0, 0.0], [0.0] * 3, [0.0] * 3, [0.0] * 3)
    assert hash(nan) == hash(nan) and nan != nan


def test_a_bool_is_not_a_number():
    with pytest.raises(TypeError, match="Vessel: `m`: expected a number, got bool"):
        asv.Vessel(m=True)
    with pytest.raises(TypeError, match="`lambda_1`: expected real numbers"):
        asv.ObserverGains(lambda_1=np.array([True] * 3), lambda_2=[6.0] * 3, beta=[9.0] * 3, gamma=[0.3] * 3)
    assert asv.ActuatorLimits(anti_windup=False).as_dict()["anti_windup"] is False


def test_unequal_values_are_unequal():
    assert asv.Vessel(m=30.0) != V and hash(asv.Vessel(m=30.0)) != hash(V)
    assert FIXED != asv.FixedTimeGains.uniform(0.4, 5.0)
    assert asv.ActuatorLimits() != asv.ActuatorLimits(anti_windup=False)
    # Classes without a value equality compare by identity and stay hashable.
    law = LAWS["ismc"]
    assert law == law and law != asv.Ismc(V, FIXED, REACH) and hash(law) == hash(law)


@pytest.mark.parametrize("which", list(LAWS))
def test_a_law_pickles_to_the_same_maps(which):
    law = LAWS[which]
    twin = pickle.loads(pickle.dumps(law))
    x = np.linspace(-0.5, 0.5, law.state_len)
    assert same(twin.output(0.3, x, [1.1, 2.1, 0.6], [0.1, 0.2, 0.0], DESIRED),
                law.output(0.3, x, [1.1, 2.1, 0.6], [0.1, 0.2, 0.0], DESIRED))
    assert repr(twin) == repr(law)
    assert repr(asv.SampledController(law)).startswith("<SampledController(")
    again = eval(repr(law), vars(asv))
    assert same(again.output(0.3, x, [1.1, 2.1, 0.6], [0.1, 0.2, 0.0], DESIRED),
                law.output(0.3, x, [1.1, 2.1, 0.6], [0.1, 0.2, 0.0], DESIRED))


def rollout(controller, reference, steps, start):
    taus = []
    for k in range(steps):
        eta = [2.0 - 0.01 * (start + k), 1.0 + 0.02 * math.sin(start + k), 1.5]
        taus.append(controller.step(0.02, eta, [0.1, 0.0, 0.01], reference.advance(0.02)))
    return np.array(taus)


@pytest.mark.parametrize("how", ["pickle", "deepcopy"])
def test_a_sampled_rollout_branches_bit_for_bit(how):
    """State, clock, last tau and the rate limiter's base all travel: a rate
    limit makes the next tau depend on the held one."""
    limits = asv.ActuatorLimits(rate=[2e3, 3e3, 2e2])
    c = asv.SampledController(LAWS["ftdo"], max_substep=1e-3, limits=limits)
    r = asv.ReferenceModel(V, [1.0, 2.0, 0.78], [0.0] * 3, thrust=asv.PeriodicThrust(surge=6.0), t0=1.0)
    rollout(c, r, 10, 0)
    fork = (lambda x: pickle.loads(pickle.dumps(x))) if how == "pickle" else copy.deepcopy
    c2, r2 = fork(c), fork(r)
    assert c2.time == c.time and same(c2.state, c.state) and same(c2.held_thrust(), c.held_thrust())
    assert c.was_limited and c2.was_limited
    assert r2.time == r.time
    # What the fork carries matters: a controller with the same state and
    # clock but no held tau is not rate-limited on its next step.
    fresh = asv.SampledController(LAWS["ftdo"], max_substep=1e-3, limits=limits)
    fresh.reset(c2.time)
    fresh.state = c2.state
    probe = copy.deepcopy(c2)
    far = ([3.0, -1.0, 0.5], [0.1, 0.0, 0.01], r2.desired())
    assert not same(fresh.step(0.02, *far), probe.step(0.02, *far)) and probe.was_limited
    a, b = rollout(c, r, 10, 10), rollout(c2, r2, 10, 10)
    assert same(a, b)


@pytest.mark.parametrize("how", ["pickle", "deepcopy"])
def test_a_delayed_rollout_branches_with_its_pending_tau(how):
    """With one period of delay the next step returns the tau computed at the
    last one: the fork must carry it (and the timing), or its next tau is zero
    or another."""
    c = asv.SampledController(LAWS["ftuo"], timing="one_period_delay")
    r = asv.ReferenceModel(V, [1.0, 2.0, 0.78], [0.0] * 3)
    first = rollout(c, r, 5, 0)
    assert same(first[0], np.zeros(3)) and not same(first[1], np.zeros(3))
    fork = (lambda x: pickle.loads(pickle.dumps(x))) if how == "pickle" else copy.deepcopy
    c2, r2 = fork(c), fork(r)
    assert c2.timing == "one_period_delay" and "one_period_delay" in repr(c2)
    a, b = rollout(c, r, 10, 5), rollout(c2, r2, 10, 5)
    assert same(a, b)
    with pytest.raises(ValueError, match="timing"):
        asv.SampledController(LAWS["ftuo"], timing="delayed")
    # A pickle's state from before timing existed (no pending tau) still loads.
    old_state = c2.__getstate__()
    del old_state["pending"], old_state["pending_limited"]
    c3 = asv.SampledController(LAWS["ftuo"], timing="one_period_delay")
    c3.__setstate__(old_state)
    assert c3.time == c2.time and same(c3.state, c2.state)


@pytest.mark.parametrize("name", asv.Scenario.presets())
def test_a_scenario_and_its_trace_pickle(name):
    sc = asv.Scenario.preset(name)
    twin = pickle.loads(pickle.dumps(sc))
    assert twin == sc and twin.to_toml() == sc.to_toml() and hash(twin) == hash(sc)
    trace = sc.run(horizon=0.3)
    back = pickle.loads(pickle.dumps(trace))
    assert len(back) == len(trace) and back.controller == trace.controller
    for name, column in trace.to_dict().items():
        assert same(getattr(back, name), column), name
    assert same(back.step_tau, trace.step_tau)
    assert back.metrics() == trace.metrics() and back.config() == trace.config()


def test_a_malformed_trace_state_is_an_error_not_a_panic():
    state = asv.Scenario.preset("ismc-case1").run(horizon=0.1).__reduce__()[1][0]
    bad = dict(state, step_tau=np.zeros((2, 2)))
    with pytest.raises(ValueError, match="step_tau of the wrong width"):
        asv.Trace._from_state(bad)
    with pytest.raises(ValueError, match="unknown law"):
        asv.Trace._from_state(dict(state, controller="pid"))


def square_tau(args):
    law, eta = args
    return law.output(0.0, np.zeros(law.state_len), eta, [0.0] * 3, DESIRED)


def test_a_multiprocessing_pool_runs_a_law():
    law = LAWS["ftuo"]
    etas = [[1.0 + 0.1 * k, 2.0, 0.7] for k in range(6)]
    with multiprocessing.get_context("spawn").Pool(2) as pool:
        got = pool.map(square_tau, [(law, e) for e in etas])
    assert all(same(g, square_tau((law, e))) for g, e in zip(got, etas))


@pytest.mark.parametrize("cls, names", [
    (asv.FixedTimeGains, ["rho", "k1", "k1_prime", "k1_double_prime", "k2", "k2_prime", "k2_double_prime"]),
    (asv.ReachingGains, ["xi_1", "xi_2", "alpha", "beta"]),
    (asv.ObserverGains, ["lambda_1", "lambda_2", "beta", "gamma"]),
    (asv.UniformObserverGains, ["k_1", "k_2", "mu_1", "mu_2"]),
    (asv.ActuatorLimits, ["magnitude", "rate", "anti_windup"]),
    (asv.PeriodicThrust, ["surge", "sway", "yaw", "angular_frequency"]),
    (asv.Vessel, list(V.params())),
    (asv.SampledController, ["law", "max_substep", "limits", "timing"]),
    (asv.ReferenceModel, ["model", "eta_d", "nu_d", "thrust", "t0", "max_step"]),
])
def test_constructors_name_their_parameters(cls, names):
    params = inspect.signature(cls).parameters
    assert list(params) == names
    # The names the value classes read back are the constructor's.
    made = {asv.FixedTimeGains: FIXED, asv.ReachingGains: REACH, asv.ObserverGains: OBS,
            asv.UniformObserverGains: VALUES[5], asv.ActuatorLimits: VALUES[6],
            asv.PeriodicThrust: VALUES[8]}.get(cls)
    if made is not None:
        assert list(made.as_dict()) == names
    assert all(p.kind is not inspect.Parameter.VAR_KEYWORD for p in params.values())
    if cls is asv.Vessel:
        assert params["m"].default == 23.8 and params["n_abs_r_r"].default == -0.75


def test_trace_to_dict_and_to_pandas(monkeypatch):
    trace = asv.Scenario.preset("ftuo-ismc").run(horizon=0.5)
    d = trace.to_dict()
    assert list(d)[:3] == ["t", "eta", "nu"] and "estimate" in d and same(d["tau"], trace.tau)
    assert "estimate" not in asv.Scenario.preset("ismc-case1").run(horizon=0.1).to_dict()
    try:
        import pandas  # noqa: F401
    except ImportError:
        pandas = None
    if pandas is not None:
        frame = trace.to_pandas()
        assert list(frame.columns[:4]) == ["t", "eta_1", "eta_2", "eta_3"]
        assert same(frame["tau_2"].to_numpy(), trace.tau[:, 1]) and len(frame) == len(trace)
    monkeypatch.setitem(sys.modules, "pandas", None)
    with pytest.raises(ImportError, match="Trace.to_pandas needs pandas"):
        trace.to_pandas()
