"""The FMUs under OSP's libcosim (libcosimpy 0.0.6, which bundles libcosim
and libcosimc), the master maritime co-simulation runs with.

libcosim's fixed-step algorithm is a Jacobi master: each step it sets every
slave's inputs (what it read after the previous step), calls fmi2DoStep on
all of them, then reads the outputs. It counts time in integer nanoseconds
and passes t_k = (k * 20 000 000) / 1e9 and the step t_{k+1} - t_k in f64
(0.02 s within an ulp or so). The Rust reference is the crate's sampled loop
with one period of delay on that clock (`Scenario.run_sampled(...,
timing="one_period_delay", clock="nanoseconds")`), which shares no code with
libcosim, FMPy or the FMU's FMI layer.

    python3 bindings/fmu/build_fmu.py && pytest bindings/fmu/tests/test_libcosim.py
"""

from __future__ import annotations

import math
import pathlib
import sys

import numpy as np

# Not skipped when missing: CI installs it (pip install libcosimpy==0.0.6).
import libcosimpy as libcosim  # noqa: E402
import libcosimpy._internal  # noqa: E402,F401
from libcosimpy.CosimExecution import CosimExecution  # noqa: E402
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level  # noqa: E402
from libcosimpy.CosimManipulator import CosimManipulator  # noqa: E402
from libcosimpy.CosimObserver import CosimObserver  # noqa: E402
from libcosimpy.CosimSlave import CosimLocalSlave  # noqa: E402

import asv_fixed_time as asv  # noqa: E402

REPO = pathlib.Path(__file__).resolve().parents[3]
OSP = REPO / "bindings" / "fmu" / "osp" / "OspSystemStructure.xml"
sys.path.insert(0, str(REPO / "bindings" / "python" / "examples"))
import delay_cost  # noqa: E402  (its |eta_e| against the package's reference model)
import embed_ftuo_ismc as plant_example  # noqa: E402
from fmu_support import FEEDTHROUGH, FMU, vec  # noqa: E402

STEP_NS = 20_000_000
log_output_level(CosimLogLevel.ERROR)


def references(execution, name):
    index = execution.slave_index_from_instance_name(name)
    return index, {v.name.decode(): v.reference for v in execution.slave_variables(index)}


def run_osp(seconds):
    execution = CosimExecution.from_osp_config_file(str(OSP))
    observer = CosimObserver.create_last_value()
    assert execution.add_observer(observer)
    vessel, vn = references(execution, "vessel")
    controller, cn = references(execution, "controller")
    state = [vn[n] for n in vec("eta") + vec("nu")]
    tau = [cn[n] for n in vec("tau")]
    times, plant, taus = [], [], []
    for _ in range(round(seconds / 0.02)):
        assert execution.step(), libcosim._internal.get_last_error_message()
        times.append(execution.status().current_time)
        plant.append(observer.last_real_values(vessel, state))
        taus.append(observer.last_real_values(controller, tau))
    return np.array(times), np.array(plant), np.array(taus)


def test_the_osp_system_equals_the_rust_loop_with_one_period_of_delay_bit_for_bit():
    """OspSystemStructure.xml (the vessel FMU and the controller FMU, eta, nu
    one way and tau the other, Section 5.3's initial values) run by
    libcosim for 10 s. After step k libcosim reads the vessel at t_{k+1} and
    the tau the controller computed from the sample at t_k, which the vessel
    applies over [t_{k+1}, t_{k+2})."""
    times, plant, taus = run_osp(10.0)
    assert np.array_equal(times, STEP_NS * np.arange(1, 501))
    rust = asv.Scenario.preset("ftuo-ismc").run_sampled(
        50.0, horizon=10.0, timing="one_period_delay", clock="nanoseconds")
    assert np.array_equal(rust["t"][1:], [(k * STEP_NS) / 1e9 for k in range(1, 501)])
    # Measured: every number equal to the bit (500 steps).
    assert np.array_equal(rust["plant"][1:], plant)
    assert np.array_equal(rust["tau"][1:], taus[:-1])
    assert np.array_equal(rust["tau"][0], np.zeros(3))
    # The tracking it reaches (stated in docs/fmu.md): |eta_e| 1.03e-2 at
    # 4 s and 7.3e-3 at 10 s, against 5.2e-4 and 8.3e-4 without the delay
    # (the same law in a set-get-step loop on the same clock).
    e = delay_cost.eta_error(rust)
    assert 5e-3 < e[200] < 2e-2 and 3e-3 < e[500] < 1.5e-2
    immediate = asv.Scenario.preset("ftuo-ismc").run_sampled(50.0, horizon=10.0, clock="nanoseconds")
    e_now = delay_cost.eta_error(immediate)
    assert e_now[500] < e[500] / 5


def test_a_libcosim_driven_controller_around_a_python_plant_equals_the_delayed_rust_controller():
    """The issue's user: the controller FMU alone in libcosim (default
    parameters: timing = 1, one period of delay), eta, nu set by an override manipulator before
    each step, tau read by a last-value observer after it, and a NumPy
    CyberShip II integrated over each 20 ms with the tau read after the
    previous step (the Jacobi order). tau must equal the package's
    SampledController with one period of delay fed the same measurements
    over the same periods, bit for bit, so the law's state integrated the
    tau the plant received."""
    execution = CosimExecution.from_step_size(STEP_NS)
    index = execution.add_local_slave(CosimLocalSlave(fmu_path=str(FMU), instance_name="controller"))
    manipulator, observer = CosimManipulator.create_override(), CosimObserver.create_last_value()
    assert execution.add_manipulator(manipulator) and execution.add_observer(observer)
    _, names = references(execution, "controller")
    inputs = [names[n] for n in vec("eta") + vec("nu")]
    tau_vr = [names[n] for n in vec("tau")]
    vessel = plant_example.NumpyVessel(asv.Vessel.cybership2().params())
    x = np.array([2.0, 1.0, math.pi / 2, 0.0, 0.0, 0.0])
    applied = np.zeros(3)
    ys, taus = [], []
    for k in range(250):
        t, t_next = (k * STEP_NS) / 1e9, ((k + 1) * STEP_NS) / 1e9
        assert manipulator.slave_real_values(index, inputs, list(x))
        assert execution.step()
        ys.append(x.copy())
        h = (t_next - t) / 20
        for j in range(20):
            x = plant_example.rk4(lambda s, z: vessel.rhs(z, applied, plant_example.disturbance(s)),
                                  t + j * h, x, h)
        applied = np.array(observer.last_real_values(index, tau_vr))
        taus.append(applied)
    law = asv.FtuoIsmc(asv.InertiaModel.of(asv.Vessel.cybership2()), *plant_example.section_5_3_gains())
    rust = asv.SampledController(law, max_substep=1e-3, timing="one_period_delay")
    reference = asv.ReferenceModel(asv.Vessel.cybership2(), [1.0, 2.0, math.pi / 4], [0.0] * 3)
    returned = []
    for k, y in enumerate(ys):
        dt = ((k + 1) * STEP_NS) / 1e9 - (k * STEP_NS) / 1e9
        returned.append(rust.step(dt, y[:3], y[3:], reference.desired()))
        reference.advance(dt)
    # Step k returns the tau computed at k-1: what libcosim read after step k-1.
    assert np.array_equal(returned[0], np.zeros(3))
    assert np.array_equal(np.array(returned[1:]), np.array(taus[:-1]))
    # The plant tracks as the delayed Rust loop does (|eta_e| near 1e-2 at 4 s).
    t = [(k * STEP_NS) / 1e9 for k in range(len(ys))]
    assert delay_cost.eta_error({"t": t, "plant": np.array(ys)})[200] < 2e-2


def test_direct_feedthrough_under_libcosim_is_refused_not_a_silent_wrong_tau(capfd):
    """timing = 0 (direct feedthrough) is for a Gauss-Seidel master. libcosim reads after
    stepping, which with feedthrough would be tau from the last point's
    inputs and the state after the step: the read is an error that names
    the timing, and libcosim's step fails."""
    log_output_level(CosimLogLevel.WARNING)
    try:
        execution = CosimExecution.from_step_size(STEP_NS)
        index = execution.add_local_slave(CosimLocalSlave(fmu_path=str(FMU), instance_name="controller"))
        _, names = references(execution, "controller")
        assert execution.integer_initial_value(index, names["timing"], FEEDTHROUGH)
        observer = CosimObserver.create_last_value()
        execution.add_observer(observer)
        ok = execution.step()
        messages = capfd.readouterr()
    finally:
        log_output_level(CosimLogLevel.ERROR)
    assert not ok
    assert "timing = 0 (direct feedthrough)" in messages.out + messages.err
