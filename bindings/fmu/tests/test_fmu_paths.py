"""The controller FMU's paths the co-simulation replays do not take, each a
test a plausible bug fails (bindings/hand_bugs.py applies them), and what a
strict importer expects of an FMI 2.0 co-simulation FMU.

    python3 bindings/fmu/build_fmu.py && pytest bindings/fmu/tests/test_fmu_paths.py
"""

from __future__ import annotations

import ctypes
import math
import subprocess

import numpy as np
import pytest
from fmpy.fmi2 import fmi2FMUstate

from fmu_support import DELAYED, FEEDTHROUGH, FMU, VESSEL_FMU, description, slave, unzipped, vec, vrs  # noqa: F401

Y = [2.0, 1.0, math.pi / 2, 0.1, -0.05, 0.02]


def started(description, unzipped, timing=FEEDTHROUGH, **integers):
    fmu = slave(description, unzipped, timing=timing)
    fmu.enterInitializationMode()
    for name, value in integers.items():
        fmu.setInteger(vrs(description, name), [value])
    fmu.exitInitializationMode()
    return fmu


def run(fmu, description, steps, t0=0.0, y=Y):
    """set, get, step for `steps` periods with a measurement that moves: the taus."""
    inputs, tau = vrs(description, *vec("eta"), *vec("nu")), vrs(description, *vec("tau"))
    out = []
    for k in range(steps):
        fmu.setReal(inputs, [v + 0.01 * k * (i + 1) for i, v in enumerate(y)])
        out.append(fmu.getReal(tau))
        fmu.doStep(currentCommunicationPoint=t0 + k * 0.02, communicationStepSize=0.02)
    return np.array(out)


def test_a_communication_point_the_fmu_is_not_at_is_refused(description, unzipped, capfd):
    fmu = started(description, unzipped)
    run(fmu, description, 3)
    with pytest.raises(Exception, match="status 3"):
        fmu.doStep(currentCommunicationPoint=0.08, communicationStepSize=0.02)
    assert "currentCommunicationPoint = 0.08: the FMU is at t = 0.06" in capfd.readouterr().out
    fmu.doStep(currentCommunicationPoint=0.06, communicationStepSize=0.02)
    fmu.freeInstance()


@pytest.mark.parametrize("h", [0.0202, 0.0198, 0.02 * (1 + 1e-6)])
def test_a_step_off_the_period_by_1_percent_or_1e_6_is_refused(h, description, unzipped, capfd):
    fmu = started(description, unzipped)
    with pytest.raises(Exception, match="status 3"):
        fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=h)
    assert f"communicationStepSize = {h!r}" in capfd.readouterr().out
    fmu.freeInstance()


def test_a_step_of_whole_periods_is_refused_with_the_reason(description, unzipped, capfd):
    assert not description.coSimulation.canHandleVariableCommunicationStepSize
    fmu = started(description, unzipped)
    with pytest.raises(Exception, match="status 3"):
        fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.06)
    out = capfd.readouterr().out
    assert "(3 periods: the FMU would sample 3 times while the master passes the plant one tau" in out
    fmu.freeInstance()


def test_reset_then_initialization_reproduces_the_first_run_bit_for_bit(description, unzipped):
    fmu = slave(description, unzipped, timing=FEEDTHROUGH)
    fmu.setReal(vrs(description, "k1"), [3.0])
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    first = run(fmu, description, 20)
    fmu.reset()
    # After fmi2Reset every parameter is at its start value again (k1 = 5).
    assert fmu.getReal(vrs(description, "k1")) == [5.0]
    fmu.setupExperiment(startTime=0.0)
    fmu.setInteger(vrs(description, "timing"), [FEEDTHROUGH])
    fmu.setReal(vrs(description, "k1"), [3.0])
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    assert np.array_equal(run(fmu, description, 20), first)
    fmu.freeInstance()


@pytest.mark.parametrize("timing", [FEEDTHROUGH, DELAYED])
def test_a_restored_state_steps_from_its_own_time(timing, description, unzipped, capfd):
    """Restore, then step at the restored time: the future equals the
    original's; a step at the time before restoring is refused."""
    fmu = started(description, unzipped, timing=timing)
    run(fmu, description, 10)
    saved = fmu.getFMUstate()
    later = run(fmu, description, 10, t0=0.2)
    fmu.setFMUstate(saved)
    with pytest.raises(Exception, match="status 3"):
        fmu.doStep(currentCommunicationPoint=0.4, communicationStepSize=0.02)
    # Its clock is the sum of the steps: 0.19999999999999998 after ten of 0.02.
    assert "currentCommunicationPoint = 0.4: the FMU is at t = 0.19999" in capfd.readouterr().out
    assert np.array_equal(run(fmu, description, 10, t0=0.2), later)
    fmu.freeFMUstate(saved)
    fmu.freeInstance()


def test_a_state_saved_over_an_existing_one_holds_the_new_moment(description, unzipped):
    """libcosim saves into a state it already has: fmi2GetFMUstate with a
    non-NULL state overwrites it in place."""
    fmu = started(description, unzipped)
    run(fmu, description, 5)
    state = fmu.getFMUstate()
    address = state.value
    run(fmu, description, 5, t0=0.1)
    fmu.fmi2GetFMUstate(fmu.component, ctypes.byref(state))
    assert state.value == address
    later = run(fmu, description, 5, t0=0.2)
    fmu.setFMUstate(state)
    assert np.array_equal(run(fmu, description, 5, t0=0.2), later)
    fmu.freeFMUstate(state)
    assert state.value is None
    fmu.freeInstance()


@pytest.mark.parametrize("name, values", [("law", (2, 0, 1)), ("observer", (0, 1, 0)),
                                          ("own_reference", (True, False))])
def test_a_parameter_changed_in_initialization_mode_is_the_one_the_run_uses(name, values, description,
                                                                             unzipped):
    """tau read in initialization mode (feedthrough), then the parameter
    changed, then the run: its taus equal those of an instance made with
    that value alone, the first one included (no tau of the old value kept)."""
    inputs = vrs(description, *vec("eta"), *vec("nu"))
    desired = vrs(description, *vec("eta_d"), *vec("nu_d"), *vec("tau_d"))
    if name == "own_reference":
        def set_(f, v):
            f.setBoolean(vrs(description, name), [v])
    else:
        def set_(f, v):
            f.setInteger(vrs(description, name), [v])

    def instance(before=None):
        f = slave(description, unzipped, timing=FEEDTHROUGH)
        f.enterInitializationMode()
        f.setInteger(vrs(description, "law"), [1])  # FTDO-ISMC: both observers apply
        f.setReal(inputs, Y)
        f.setReal(desired, [1.5, 2.5, 0.5, 0.1, 0.0, 0.0, 5.0, 2.0, 0.0])
        if before is not None:
            set_(f, before)
            f.getReal(vrs(description, *vec("tau")))
        return f

    def taus(f):
        got = [f.getReal(vrs(description, *vec("tau")))]  # in initialization mode, after the change
        f.exitInitializationMode()
        got.append(f.getReal(vrs(description, *vec("tau"))))  # the inputs of initialization
        got += list(run(f, description, 10))
        f.freeInstance()
        return np.array(got)

    seen = []
    for before, value in zip(values, values[1:]):
        changed = instance(before)
        set_(changed, value)
        alone = instance()
        set_(alone, value)
        seen.append(taus(alone))
        assert np.array_equal(taus(changed), seen[-1]), f"{name}: {before} then {value}"
    assert not np.array_equal(seen[0], seen[1] if len(seen) > 1 else taus(instance(values[0])))


def test_setup_experiment_only_after_instantiation_and_with_a_finite_start(description, unzipped, capfd):
    fmu = slave(description, unzipped)
    fmu.enterInitializationMode()
    with pytest.raises(Exception, match="status 3"):
        fmu.setupExperiment(startTime=1.0)
    assert "fmi2SetupExperiment is allowed only after fmi2Instantiate" in capfd.readouterr().out
    fmu.freeInstance()
    fmu = slave(description, unzipped)
    for bad in (math.nan, math.inf):
        with pytest.raises(Exception, match="status 3"):
            fmu.setupExperiment(startTime=bad)
    assert "startTime = NaN: must be finite" in capfd.readouterr().out
    fmu.freeInstance()


@pytest.mark.parametrize("timing", [FEEDTHROUGH, DELAYED])
def test_outputs_are_readable_after_terminate(timing, description, unzipped):
    """Read after fmi2Terminate (nothing read before it, so nothing cached)
    they equal what the same instance restored to before the termination
    gives."""
    fmu = started(description, unzipped, timing=timing)
    run(fmu, description, 5)
    outputs = vrs(description, *vec("tau"), *vec("s"), *vec("eta_d_used"), *vec("nu_d_used"))
    fmu.setReal(vrs(description, *vec("eta"), *vec("nu")), Y)
    saved = fmu.getFMUstate()
    fmu.terminate()
    after = fmu.getReal(outputs)
    fmu.setFMUstate(saved)
    assert fmu.getReal(outputs) == after
    fmu.freeFMUstate(saved)
    fmu.freeInstance()


def test_log_categories_are_declared_and_logging_on_is_honoured(description, unzipped, capfd):
    assert [c.name for c in description.logCategories] == ["logStatusError", "logEvents"]
    from fmpy.fmi2 import FMU2Slave

    def init(logging_on, categories=None):
        f = FMU2Slave(guid=description.guid, unzipDirectory=unzipped,
                      modelIdentifier=description.coSimulation.modelIdentifier, instanceName="c")
        f.instantiate(loggingOn=logging_on)
        if categories is not None:
            f.setDebugLogging(True, categories)
        f.setupExperiment(startTime=0.0)
        f.enterInitializationMode()
        f.exitInitializationMode()
        f.freeInstance()
        return capfd.readouterr().out

    assert "law 2 (0 ISMC, 1 FTDO-ISMC, 2 FTUO-ISMC), observer 0, timing 1 (one period of delay)" in init(True)
    assert "law 2" not in init(False)
    assert "law 2" in init(False, ["logEvents"])
    assert "law 2" not in init(True, ["logStatusError"])
    f = slave(description, unzipped)
    with pytest.raises(Exception, match="status 3"):
        f.setDebugLogging(True, ["logEverything"])
    assert 'no log category "logEverything"' in capfd.readouterr().out
    f.freeInstance()


def test_integer_parameters_declare_their_range(description):
    by_name = {v.name: v for v in description.modelVariables}
    for name, top in (("law", 2), ("observer", 1), ("timing", 1)):
        assert (int(by_name[name].min), int(by_name[name].max)) == (0, top), name


def test_the_two_models_have_their_own_guid_and_the_binary_refuses_others(description, unzipped):
    from fmpy import read_model_description
    from fmpy.fmi2 import FMU2Slave

    vessel = read_model_description(str(VESSEL_FMU))
    assert description.guid != vessel.guid
    f = FMU2Slave(guid="{00000000-0000-0000-0000-000000000000}", unzipDirectory=unzipped,
                  modelIdentifier=description.coSimulation.modelIdentifier, instanceName="c")
    with pytest.raises(Exception, match="Failed to instantiate"):
        f.instantiate()


@pytest.mark.parametrize("fmu_path", [FMU, VESSEL_FMU], ids=["controller", "vessel"])
def test_the_shared_object_exports_the_fmi2_functions_only(fmu_path, unzipped):
    import zipfile

    with zipfile.ZipFile(fmu_path) as z:
        name = [n for n in z.namelist() if n.endswith(".so")][0]
        data = z.read(name)
    path = fmu_path.with_suffix(".so.check")
    path.write_bytes(data)
    symbols = subprocess.run(["nm", "-D", "--defined-only", str(path)], check=True, capture_output=True,
                             text=True).stdout.split()
    path.unlink()
    exported = [s for s in symbols[2::3]]
    assert exported and all(s.startswith("fmi2") for s in exported), [s for s in exported if not s.startswith("fmi2")]
    assert "fmi2DoStep" in exported and "fmi2GetFMUstate" in exported


def test_the_outputs_declare_the_feedthrough_dependencies(description):
    """tau and s on every input; eta_d_used, nu_d_used on eta_d, nu_d only."""
    inputs = {v.name for v in description.modelVariables if v.causality == "input"}
    for unknown in description.outputs:
        name = unknown.variable.name
        deps = {d.name for d in unknown.dependencies}
        if name.startswith(("tau", "s[")):
            assert deps == inputs, name
        else:
            base = "eta_d" if name.startswith("eta_d_used") else "nu_d"
            assert deps == {f"{base}[{i}]" for i in (1, 2, 3)}, name
    assert len(description.outputs) == 12


def test_a_long_run_on_a_nanosecond_clock_keeps_stepping(description, unzipped):
    """Ten days in, libcosim's steps (t_{k+1} - t_k of its integer-nanosecond
    times in f64) are 0.02 s only to ~1e-10 relative; the FMU takes them."""
    start_ns = 864_000 * 10**9  # 10 days
    t = lambda k: (start_ns + k * 20_000_000) / 1e9  # noqa: E731
    steps = [t(k + 1) - t(k) for k in range(50)]
    assert max(abs(h - 0.02) for h in steps) > 1e-9 * 0.02
    fmu = slave(description, unzipped, start=t(0), timing=DELAYED)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    inputs = vrs(description, *vec("eta"), *vec("nu"))
    for k, h in enumerate(steps):
        fmu.setReal(inputs, Y)
        fmu.doStep(currentCommunicationPoint=t(k), communicationStepSize=h)
    assert all(math.isfinite(v) for v in fmu.getReal(vrs(description, *vec("tau"))))
    fmu.freeInstance()
