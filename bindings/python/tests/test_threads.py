"""Long calls release the GIL.

While one thread runs a scenario, the main thread must get to run Python
code. If `run` held the GIL, the main thread's loop could not advance at all
between the worker's start and end (the interpreter's switch interval
cannot pre-empt a thread inside a Rust call), and the counter below would
stay near zero; two runs in two threads would also take as long as two runs
in a row, which a 2-core machine shows.
"""

from __future__ import annotations

import threading
import time

import asv_fixed_time as asv


def test_the_main_thread_runs_python_while_a_scenario_runs():
    scenario = asv.Scenario.preset("ftuo-ismc")
    started = threading.Event()
    done = threading.Event()

    def work():
        started.set()
        scenario.run(horizon=20.0)
        done.set()

    worker = threading.Thread(target=work)
    worker.start()
    started.wait()
    ticks = 0
    while not done.is_set():
        ticks += 1
    worker.join()
    # Measured: a 20 s FTUO-ISMC run takes ~0.2 s, in which this loop
    # counts to ~10^6; with the GIL held it would count to a handful.
    assert ticks > 10_000


def test_two_threads_run_two_scenarios_at_once():
    scenario = asv.Scenario.preset("ftuo-ismc")
    intervals = []

    def work():
        start = time.perf_counter()
        scenario.run(horizon=30.0)
        intervals.append((start, time.perf_counter()))

    threads = [threading.Thread(target=work) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    (a0, a1), (b0, b1) = sorted(intervals)
    # Each run began before the other ended: they overlapped.
    assert b0 < a1
