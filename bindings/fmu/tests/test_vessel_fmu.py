"""The CyberShip II vessel FMU (AsvCyberShip2.fmu) under FMPy.

Its oracle is the conformance corpus: every case's measurements come from
the generator's own closed loop, CyberShip II (6)-(7) under (42), RK4 in
ceil(T/1e-3) sub-steps with tau held, from the case's t0 (the Rust crate's
plant, `Vessel::plant_rhs` and `ode::rk4_step`). Fed each sample's tau over
its period, the FMU must land on the next sample's eta, nu bit for bit.

    python3 bindings/fmu/build_fmu.py && pytest bindings/fmu/tests/test_vessel_fmu.py
"""

from __future__ import annotations

import math
import pathlib
import sys

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu

REPO = pathlib.Path(__file__).resolve().parents[3]
sys.path.insert(0, str(REPO / "bindings"))
import corpus  # noqa: E402
from fmu_support import VESSEL_FMU  # noqa: E402

CASES = corpus.cases()


@pytest.fixture(scope="module")
def vessel_description():
    assert VESSEL_FMU.exists(), "run python3 bindings/fmu/build_fmu.py first"
    return read_model_description(str(VESSEL_FMU))


@pytest.fixture(scope="module")
def vessel_unzipped():
    return extract(str(VESSEL_FMU))


def vessel(description, unzipped, start=0.0, **parameters):
    """An instance in step mode, `parameters` (names, each a number or three) set."""
    by_name = {v.name: v.valueReference for v in description.modelVariables}
    fmu = FMU2Slave(guid=description.guid, unzipDirectory=unzipped, modelIdentifier="AsvCyberShip2",
                    instanceName="vessel")
    fmu.instantiate()
    fmu.setupExperiment(startTime=start)
    fmu.enterInitializationMode()
    for name, value in parameters.items():
        values = list(np.atleast_1d(value))
        names = [name] if len(values) == 1 else [f"{name}[{i}]" for i in (1, 2, 3)]
        fmu.setReal([by_name[n] for n in names], values)
    fmu.exitInitializationMode()
    fmu.vr = by_name
    return fmu


def io(fmu):
    v = fmu.vr
    return [v[f"tau[{i}]"] for i in (1, 2, 3)], [v[f"{q}[{i}]"] for q in ("eta", "nu") for i in (1, 2, 3)]


def test_both_fmus_validate_and_the_vessel_says_what_it_can(vessel_description):
    assert validate_fmu(str(VESSEL_FMU)) == []
    cs = vessel_description.coSimulation
    assert cs.modelIdentifier == "AsvCyberShip2" and cs.canHandleVariableCommunicationStepSize
    assert cs.canGetAndSetFMUstate
    by_name = {v.name: v for v in vessel_description.modelVariables}
    assert by_name["tau[3]"].causality == "input" and by_name["tau[3]"].unit == "N.m"
    assert by_name["eta[3]"].causality == "output" and by_name["eta[3]"].unit == "rad"
    assert by_name["max_step"].causality == "parameter"
    # Its outputs are its state: no input feeds through.
    assert all(not u.dependencies for u in vessel_description.outputs)


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_the_vessel_fed_the_corpus_tau_lands_on_the_next_sample_bit_for_bit(case, vessel_description,
                                                                            vessel_unzipped):
    samples = case.samples()
    t0 = case.header["reference"][0]
    first = samples[0]
    fmu = vessel(vessel_description, vessel_unzipped, start=t0, eta0=first.eta, nu0=first.nu)
    tau, state = io(fmu)
    assert corpus.same_bits(fmu.getReal(state), np.concatenate([first.eta, first.nu]))
    t = t0
    for k, (now, after) in enumerate(zip(samples, samples[1:])):
        fmu.setReal(tau, list(now.tau))
        fmu.doStep(currentCommunicationPoint=t, communicationStepSize=now.dt)
        got = np.array(fmu.getReal(state))
        assert corpus.same_bits(got, np.concatenate([after.eta, after.nu])), f"after sample {k}"
        t += now.dt
    fmu.terminate()
    fmu.freeInstance()


def test_the_disturbance_external_input_and_sub_step_are_what_the_parameters_say(vessel_description,
                                                                                 vessel_unzipped):
    """At rest with tau = 0: with (42) off (amplitudes 0) and no external
    input the vessel stays exactly at rest; (42) alone moves it; the
    external input alone moves it in its own direction; a max_step of 5e-4
    gives another trajectory, within RK4's error of the 1e-3 one."""
    def run(steps=25, h=0.02, tau_ext=(0.0, 0.0, 0.0), **parameters):
        fmu = vessel(vessel_description, vessel_unzipped, eta0=[0.0, 0.0, 0.0], **parameters)
        tau, state = io(fmu)
        fmu.setReal([fmu.vr[f"tau_ext[{i}]"] for i in (1, 2, 3)], list(tau_ext))
        for k in range(steps):
            fmu.doStep(currentCommunicationPoint=k * h, communicationStepSize=h)
        x = np.array(fmu.getReal(state))
        fmu.freeInstance()
        return x

    assert np.array_equal(run(disturbance_amplitude=[0.0, 0.0, 0.0]), np.zeros(6))
    paper = run()
    assert np.abs(paper).max() > 1e-3
    surge = run(disturbance_amplitude=[0.0, 0.0, 0.0], tau_ext=(2.0, 0.0, 0.0))
    assert surge[3] > 0 and abs(surge[4]) < 1e-12 and abs(surge[5]) < 1e-12
    assert not np.array_equal(run(disturbance_amplitude=[18.0, 6.0, 3.0]), paper)
    assert not np.array_equal(run(disturbance_phase=[0.0, math.pi / 6, math.pi / 3]), paper)
    fine = run(max_step=5e-4)
    assert not np.array_equal(fine, paper) and np.abs(fine - paper).max() < 1e-10
    # A variable step: 0.5 s in steps of 0.05 s lands within RK4's error of the 0.02 s run.
    assert np.abs(run(steps=10, h=0.05) - paper).max() < 1e-9


def test_bad_parameters_and_steps_are_errors_naming_them(vessel_description, vessel_unzipped, capfd):
    fmu = FMU2Slave(guid=vessel_description.guid, unzipDirectory=vessel_unzipped,
                    modelIdentifier="AsvCyberShip2", instanceName="vessel")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    vr = {v.name: v.valueReference for v in vessel_description.modelVariables}
    fmu.setReal([vr["max_step"]], [0.0])
    with pytest.raises(Exception, match="status 3"):
        fmu.exitInitializationMode()
    assert "invalid parameter `max_step` = 0: must be > 0" in capfd.readouterr().out
    fmu.freeInstance()
    fmu = vessel(vessel_description, vessel_unzipped)
    with pytest.raises(Exception, match="status 3"):
        fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=-0.02)
    fmu.setReal([vr["tau[2]"]], [math.nan])
    with pytest.raises(Exception, match="status 3"):
        fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.02)
    out = capfd.readouterr().out
    assert "must be finite and > 0" in out and "input `tau[2]` is not finite at t = 0" in out
    fmu.freeInstance()
