"""The FMU with direct feedthrough (timing = 0), validated and co-simulated
with FMPy as a Gauss-Seidel master drives it (set, get, step); the default
timing (one period of delay) in test_fmu_conformance.py, test_fmu_paths.py
and test_libcosim.py.

A Python master couples the controller FMU with a NumPy plant (the one of
bindings/python/examples/embed_ftuo_ismc.py: eqs. (6)-(7), (10)-(12), (42)
and RK4 written there) at 50 Hz. Its tau is compared with the Rust sampled
loop fed the same measurements (examples/replay_sampled.rs, a separate Rust
process): a value reference mapped to the wrong variable, a feedthrough
that lags one period, or a state not committed by doStep all show.

    python3 bindings/fmu/build_fmu.py && pytest bindings/fmu
"""

from __future__ import annotations

import math
import pathlib
import subprocess
import sys

import numpy as np
import pytest
from fmpy.validation import validate_fmu

REPO = pathlib.Path(__file__).resolve().parents[3]
FMU = REPO / "target" / "fmu" / "AsvFixedTimeController.fmu"
sys.path.insert(0, str(REPO / "bindings" / "python" / "examples"))
import embed_ftuo_ismc as plant_example  # noqa: E402
from fmu_support import FEEDTHROUGH, description, slave, unzipped, vec, vrs  # noqa: E402,F401  (fixtures too)

PAPER = [0.3] + [5.0] * 6 + [4.0, 4.0, 0.1, 2.0] + [6.0] * 6 + [9.0, 7.0, 4.0, 0.3, 0.3, 0.6]


def replay(measurements, numbers=PAPER):
    lines = [" ".join(repr(float(v)) for v in [0.02, *numbers])]
    lines += [" ".join(repr(float(v)) for v in y) for y in measurements]
    done = subprocess.run(["cargo", "run", "-q", "--example", "replay_sampled"], cwd=REPO,
                          input="\n".join(lines) + "\n", capture_output=True, text=True, check=True)
    return np.array([[float(v) for v in line.split()] for line in done.stdout.splitlines()])


def cosimulate(fmu, description, seconds, own_reference=True, before_step=None):
    """The master: measurements in, tau out, the NumPy plant over the period."""
    vessel = plant_example.NumpyVessel(__import__("asv_fixed_time").Vessel.cybership2().params())
    eta_nu = vrs(description, *vec("eta"), *vec("nu"))
    out = vrs(description, *vec("tau"), *vec("s"), *vec("eta_d_used"))
    x = np.array([2.0, 1.0, math.pi / 2, 0.0, 0.0, 0.0])
    h = 0.02 / 20
    ys, taus, surfaces, errors = [], [], [], []
    for k in range(round(seconds / 0.02)):
        t = k * 0.02
        fmu.setReal(eta_nu, list(x))
        if before_step:
            before_step(fmu, k)
        got = fmu.getReal(out)
        tau, s, eta_d = np.array(got[:3]), np.array(got[3:6]), np.array(got[6:9])
        ys.append(x.copy())
        taus.append(tau)
        surfaces.append(s)
        errors.append(np.abs(x[:3] - eta_d).max())
        fmu.doStep(currentCommunicationPoint=t, communicationStepSize=0.02)
        for j in range(20):
            x = plant_example.rk4(lambda s_, z: vessel.rhs(z, tau, plant_example.disturbance(s_)), t + j * h, x, h)
    return np.array(ys), np.array(taus), np.array(surfaces), np.array(errors)


def test_fmpy_validation_reports_no_problem():
    assert validate_fmu(str(FMU)) == []


def test_the_model_description_has_units_causality_and_variability(description):
    by_name = {v.name: v for v in description.modelVariables}
    assert by_name["eta[3]"].unit == "rad" and by_name["eta[3]"].causality == "input"
    assert by_name["tau[3]"].unit == "N.m" and by_name["tau[3]"].causality == "output"
    assert by_name["tau[1]"].variability == "discrete"
    assert by_name["period"].causality == "parameter" and by_name["period"].variability == "fixed"
    assert by_name["law"].type == "Integer" and by_name["own_reference"].type == "Boolean"
    assert description.coSimulation.canGetAndSetFMUstate
    assert not description.coSimulation.canHandleVariableCommunicationStepSize


def test_the_cosimulation_reproduces_the_rust_sampled_loop(description, unzipped):
    fmu = slave(description, unzipped, timing=FEEDTHROUGH)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    ys, taus, surfaces, errors = cosimulate(fmu, description, 10.0)
    fmu.terminate()
    fmu.freeInstance()
    rust = replay(ys)
    assert rust.shape == taus.shape == (500, 3)
    # Measured: equal bit for bit (the bound the issue sets is 1e-9).
    assert np.abs(rust - taus).max() <= 1e-9
    assert np.array_equal(rust, taus)
    # And it tracks: |eta_e| below 1e-3 by 4 s, as the Rust example (a).
    assert errors[0] == 1.0 and errors[200] < 1e-3
    # s of (22) = sigma_e + z: sigma_e from (15), (20) in NumPy, z from the
    # Python binding's sampled controller fed the same measurements.
    import asv_fixed_time as asv

    vessel = asv.Vessel.cybership2()
    law = asv.FtuoIsmc(asv.InertiaModel.of(vessel), *plant_example.section_5_3_gains())
    c = asv.SampledController(law, max_substep=1e-3)
    reference = asv.ReferenceModel(vessel, eta_d=[1.0, 2.0, math.pi / 4], nu_d=[0.0] * 3)
    d = reference.desired()
    rot = plant_example.rotation
    for k, y in enumerate(ys):
        z = np.zeros(3) if c.state is None else c.state[:3]
        sigma_e = rot(y[2]) @ y[3:] - rot(d.eta[2]) @ d.nu
        np.testing.assert_allclose(surfaces[k], sigma_e + z, rtol=0, atol=1e-12, err_msg=f"sample {k}")
        c.step(0.02, y[:3], y[3:], d)
        d = reference.advance(0.02)
    # At 50 Hz the surface chatters and is not reached: |s| after 5 s, measured 0.084.
    assert 0.01 < np.abs(surfaces[250:]).max() < 0.2


def test_desired_inputs_instead_of_the_own_reference_give_the_same_tau(description, unzipped):
    """own_reference = false: eta_d, nu_d, tau_d from the Python binding's
    reference model as inputs; the same tau as the FMU's own model."""
    import asv_fixed_time as asv

    reference = asv.ReferenceModel(asv.Vessel.cybership2(), eta_d=[1.0, 2.0, math.pi / 4], nu_d=[0.0] * 3)
    desired_vrs = vrs(description, *vec("eta_d"), *vec("nu_d"), *vec("tau_d"))
    current = {"d": reference.desired()}

    def feed(fmu, k):
        if k > 0:
            current["d"] = reference.advance(0.02)
        d = current["d"]
        fmu.setReal(desired_vrs, [*d.eta, *d.nu, *d.thrust])

    fmu = slave(description, unzipped, timing=FEEDTHROUGH)
    fmu.enterInitializationMode()
    fmu.setBoolean(vrs(description, "own_reference"), [False])
    fmu.exitInitializationMode()
    ys, taus, _, _ = cosimulate(fmu, description, 3.0, before_step=feed)
    fmu.freeInstance()
    assert np.array_equal(replay(ys), taus)


def test_distinct_gains_set_as_parameters_reach_the_law(description, unzipped):
    numbers = ([0.4, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0] + [2.5, 3.5, 0.3, 1.7]
               + [5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 9.5, 7.5, 4.5, 0.4, 0.5, 1.2])
    names = (["rho", "k1", "k1_prime", "k1_double_prime", "k2", "k2_prime", "k2_double_prime",
              "xi_1", "xi_2", "alpha", "beta"] + vec("lambda_1") + vec("lambda_2")
             + vec("observer_beta") + vec("gamma"))
    fmu = slave(description, unzipped, timing=FEEDTHROUGH)
    fmu.enterInitializationMode()
    fmu.setReal(vrs(description, *names), numbers)
    fmu.exitInitializationMode()
    ys, taus, _, _ = cosimulate(fmu, description, 2.0)
    fmu.freeInstance()
    assert np.array_equal(replay(ys, numbers), taus)
    assert not np.allclose(replay(ys, PAPER)[1:], taus[1:])


def test_a_saved_fmu_state_restores_the_same_future(description, unzipped):
    fmu = slave(description, unzipped, timing=FEEDTHROUGH)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    cosimulate(fmu, description, 1.0)
    saved = fmu.getFMUstate()
    probe = vrs(description, *vec("tau"))
    y = [2.1, 1.0, 1.4, 0.2, 0.1, 0.0]
    fmu.setReal(vrs(description, *vec("eta"), *vec("nu")), y)
    first = fmu.getReal(probe)
    fmu.doStep(currentCommunicationPoint=1.0, communicationStepSize=0.02)
    fmu.setReal(vrs(description, *vec("eta"), *vec("nu")), y)
    moved = fmu.getReal(probe)
    fmu.setFMUstate(saved)
    fmu.setReal(vrs(description, *vec("eta"), *vec("nu")), y)
    assert fmu.getReal(probe) == first != moved
    fmu.freeFMUstate(saved)
    fmu.freeInstance()


def test_a_gain_out_of_its_domain_is_an_error_naming_it(description, unzipped, capfd):
    """The FMU logs the library's message through the master's logger
    (FMPy's prints it) and returns fmi2Error."""
    fmu = slave(description, unzipped, timing=FEEDTHROUGH)
    fmu.enterInitializationMode()
    fmu.setReal(vrs(description, "alpha"), [1.5])
    with pytest.raises(Exception, match=r"fmi2ExitInitializationMode failed with status 3"):
        fmu.exitInitializationMode()
    logged = capfd.readouterr().out
    assert "invalid parameter `alpha` = 1.5: must lie in the open interval (0, 1)" in logged
    fmu.freeInstance()


def test_a_step_that_is_not_one_period_is_refused(description, unzipped, capfd):
    fmu = slave(description, unzipped, timing=FEEDTHROUGH)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    with pytest.raises(Exception, match=r"fmi2DoStep failed with status 3"):
        fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.01)
    assert "communicationStepSize = 0.01: must equal the parameter period = 0.02" in capfd.readouterr().out
    fmu.freeInstance()


def test_the_state_machine_keeps_parameters_settable_until_initialization_ends(description, unzipped, capfd):
    """Outputs are refused before initialization mode; read during it they
    do not fix the parameters; a step before initialization ends, or a
    parameter set after it, is refused."""
    fmu = slave(description, unzipped, timing=FEEDTHROUGH)
    tau = vrs(description, *vec("tau"))
    with pytest.raises(Exception, match=r"fmi2GetReal failed with status 3"):
        fmu.getReal(tau)
    with pytest.raises(Exception, match=r"fmi2DoStep failed with status 3"):
        fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.02)
    fmu.enterInitializationMode()
    fmu.setReal(vrs(description, *vec("eta"), *vec("nu")), [2.0, 1.0, math.pi / 2, 0.0, 0.0, 0.0])
    before = fmu.getReal(tau)
    fmu.setReal(vrs(description, "k1"), [2.0])  # still allowed (xi would not show: s(0) = 0)
    after = fmu.getReal(tau)
    assert before != after
    fmu.exitInitializationMode()
    assert fmu.getReal(tau) == after
    with pytest.raises(Exception, match=r"fmi2SetReal failed with status 3"):
        fmu.setReal(vrs(description, "k1"), [3.0])
    assert "is a fixed parameter" in capfd.readouterr().out
    fmu.freeInstance()


def test_a_null_buffer_is_an_error_not_a_silent_ok(description, unzipped):
    import ctypes

    fmu = slave(description, unzipped, timing=FEEDTHROUGH)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    lib = fmu.dll
    lib.fmi2GetReal.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_size_t, ctypes.c_void_p]
    lib.fmi2GetReal.restype = ctypes.c_int
    values = (ctypes.c_double * 1)()
    assert lib.fmi2GetReal(fmu.component, None, 1, values) == 3
    assert lib.fmi2GetReal(fmu.component, None, 0, None) == 0
    fmu.freeInstance()
