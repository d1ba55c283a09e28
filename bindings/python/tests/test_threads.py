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
    # 0.3 s in 3e5 RK4 sub-steps.
    duration, pause = longest_pause_while(lambda: c.step(0.3, [1.1, 2.0, 0.8], [0.0] * 3, yd))
    assert duration > 0.1
    assert pause < duration / 2
