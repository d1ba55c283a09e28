"""Long calls release the GIL.

While one thread is inside a long call, the main thread must get to run
Python code. A thread inside a Rust call that holds the GIL cannot be
pre-empted, so the main thread's ticks would pause for the whole call; the
tests bound the longest pause by half the call's duration.
"""

from __future__ import annotations

import threading
import time

import asv_fixed_time as asv


def longest_pause_while(call) -> tuple[float, float]:
    """Runs `call` in a thread and ticks in this one meanwhile; returns the
    call's duration and the longest gap between two ticks. With the GIL held
    through the call, the gap is the call's whole duration; released, it is
    about the interpreter's switch interval (5 ms)."""
    started, done = threading.Event(), threading.Event()
    span = []

    def work():
        started.set()
        t0 = time.perf_counter()
        call()
        span.append(time.perf_counter() - t0)
        done.set()

    worker = threading.Thread(target=work)
    worker.start()
    started.wait()
    last, longest = time.perf_counter(), 0.0
    while not done.is_set():
        now = time.perf_counter()
        longest, last = max(longest, now - last), now
    worker.join()
    return span[0], longest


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
