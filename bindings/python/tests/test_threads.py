"""Long calls release the GIL.

While one thread is inside a long call, the main thread must get to run
Python code. A thread inside a Rust call that holds the GIL cannot be
pre-empted, so the main thread's ticks would pause for the whole call; the
tests bound the longest pause by half the call's duration.
"""

from __future__ import annotations

import threading
import time

import numpy as np
import pytest

import asv_fixed_time as asv


def longest_pause_while(call) -> tuple[float, float]:
    """Runs `call` in a thread and ticks in this one meanwhile; returns the
    call's duration and the longest stretch of it with no tick of this
    thread: the gaps between the call's start, the ticks inside the call and
    its end. With the GIL held through the call, that is the call's whole
    duration; released, it is about the interpreter's switch interval (5 ms).

    The span is the worker's own (taken just before and after the call), not
    this thread's: a thread blocked on the GIL from the moment the worker
    starts would otherwise see its first tick only after the call, and
    measure no gap at all (an earlier version of this test did, and could
    not fail)."""
    done = threading.Event()
    span = []

    def work():
        span.append(time.perf_counter())
        call()
        span.append(time.perf_counter())
        done.set()

    ticks = []
    worker = threading.Thread(target=work)
    worker.start()
    while not done.is_set():
        ticks.append(time.perf_counter())
    worker.join()
    start, end = span
    inside = [start] + [t for t in ticks if start < t < end] + [end]
    return end - start, max(b - a for a, b in zip(inside, inside[1:]))


def test_the_main_thread_runs_python_while_a_scenario_runs():
    scenario = asv.Scenario.preset("ftuo-ismc")
    duration, pause = longest_pause_while(scenario.run)
    assert duration > 0.1, "the run must outlast a few switch intervals"
    assert pause < duration / 2


def test_a_long_sampled_step_releases_the_gil():
    v = asv.Vessel.cybership2()
    law = asv.Ismc(v, asv.FixedTimeGains.uniform(0.3, 5.0),
                   asv.ReachingGains(xi_1=4.0, xi_2=4.0, alpha=0.5, beta=2.0))
    c = asv.SampledController(law, max_substep=1e-6)
    yd = asv.Desired.of_model(v, [1.0, 2.0, 0.7], [0.0] * 3, [5.0, 0.0, 0.0])
    # A sample of dt seconds is dt/1e-6 RK4 sub-steps. The call must outlast
    # a few switch intervals for the pause to mean anything; how long 3e5
    # sub-steps take depends on the machine (0.098 s in one CI run), so the
    # sample grows until the call lasts over 0.1 s.
    for dt in (0.3, 1.0, 3.0, 10.0):
        duration, pause = longest_pause_while(
            lambda: c.step(dt, [1.1, 2.0, 0.8], [0.0] * 3, yd))
        if duration > 0.1:
            break
    assert duration > 0.1, f"even 1e7 sub-steps took only {duration} s"
    assert pause < duration / 2


def small_study(horizon: float) -> asv.Study:
    """Two sampled points of the ISMC (50 and 100 Hz under one limit) over `horizon` s."""
    return asv.Study.from_toml(
        'study = "sampling-and-limits"\nrates = [50.0, 100.0]\n'
        "limits = [[100.0, 100.0, 20.0]]\nunlimited = false\n"
        f'horizon = {horizon!r}\nlaws = ["ismc-case1"]\n'
    )


def batch_law() -> asv.FtuoIsmc:
    return asv.FtuoIsmc(asv.InertiaModel.of(asv.Vessel.cybership2()), asv.FixedTimeGains.uniform(0.3, 5.0),
                        asv.ReachingGains(xi_1=4.0, xi_2=4.0, alpha=0.1, beta=2.0), asv.ObserverGains.section_5_3())


def reference_advance(size: float):
    r = asv.ReferenceModel(asv.Vessel.cybership2(), [1.0, 2.0, 0.7], [0.0] * 3, max_step=1e-6)
    return lambda: r.advance(size)


# Each call that claims to release the GIL, with a size knob that makes it
# last longer: the knob grows until the call outlasts 0.05 s (ten switch
# intervals of 5 ms), whatever the machine's speed.
CALLS = {
    "ReferenceModel.advance": (reference_advance, (0.3, 1.0, 3.0, 10.0)),
    "Scenario.run_sampled": (
        lambda size: lambda: asv.Scenario.preset("ftuo-ismc").run_sampled(50.0, horizon=size),
        (50.0, 200.0, 800.0, 3200.0)),
    "Study.run_point": (lambda size: lambda: small_study(size).run_point(0),
                        (50.0, 200.0, 800.0, 3200.0)),
    "run_sweep": (lambda size: lambda: asv.run_sweep(small_study(size)), (50.0, 200.0, 800.0)),
    "Vessel.plant_rhs over a batch": (
        lambda n: lambda: asv.Vessel.cybership2().plant_rhs(
            np.ones((int(n), 3)), np.ones((int(n), 3)), np.ones((int(n), 3))),
        (1e5, 4e5, 1.6e6)),
    "Vessel.coriolis over a batch": (
        lambda n: lambda: asv.Vessel.cybership2().coriolis(np.ones((int(n), 3))),
        (1e5, 4e5, 1.6e6)),
    "FtuoIsmc.derivative over a batch": (
        lambda n: lambda: batch_law().derivative(
            0.0, np.zeros((int(n), 9)), np.ones((int(n), 3)), np.ones((int(n), 3)),
            asv.Desired.of_model(asv.Vessel.cybership2(), [1.0, 2.0, 0.7], [0.0] * 3, [5.0, 2.0, 0.0]),
            np.ones((int(n), 3))),
        (3e4, 1.2e5, 4.8e5)),
    # One call has no knob: 0.1 s here, over the premise's 0.05 s.
    "lemma1_certificate": (
        lambda size: lambda: asv.lemma1_certificate(asv.FixedTimeGains.uniform(0.3, 5.0)),
        (None,)),
}


@pytest.mark.parametrize("name", list(CALLS))
def test_each_long_call_releases_the_gil(name):
    """A call that held the GIL throughout would pause the ticks for its
    whole duration."""
    make, sizes = CALLS[name]
    for size in sizes:
        duration, pause = longest_pause_while(make(size))
        if duration > 0.05:
            break
    assert duration > 0.05, f"{name}: even the largest size took only {duration} s"
    assert pause < duration / 2, f"{name}: the main thread paused {pause} s of {duration} s"
