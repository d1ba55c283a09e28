"""The Python binding's cost over the Rust calls it wraps.

1. SampledController.step of FTUO-ISMC (Section 5.3 gains), one 1 ms step
   in one RK4 sub-step, state kept: the same sample as the criterion bench
   "SampledController::step, FtuoIsmc, 1 ms in one sub-step". The overhead
   is this minus that.
2. One 50 s Section 5 run (ftuo-ismc at h = 1 ms) from Python, against the
   criterion group "Section 5 run, 50 s at h = 1 ms".

Each figure is the minimum over repeats of the mean over a batch (timeit's
advice: the minimum is the run least disturbed by the rest of the machine).

    pip install ./bindings/python
    python3 benches/python_overhead.py
    cargo bench --bench simulation -- "SampledController::step, FtuoIsmc|Section 5 run"
"""

import math
import timeit

import numpy as np

import asv_fixed_time as asv

v = asv.Vessel.cybership2()
law = asv.FtuoIsmc(
    asv.InertiaModel.of(v),
    asv.FixedTimeGains.uniform(0.3, 5.0),
    asv.ReachingGains(xi_1=4.0, xi_2=4.0, alpha=0.1, beta=2.0),
    asv.ObserverGains.section_5_3(),
)
c = asv.SampledController(law, max_substep=1e-3)
eta, nu = np.array([1.2, 1.9, 0.8]), np.array([0.1, 0.0, 0.05])
yd = asv.Desired.of_model(v, [1.0, 2.0, 0.7], [0.0, 0.0, 0.0], [5.0, 2.0, 1.0])
c.step(1e-3, eta, nu, yd)

n = 100_000
step = min(timeit.repeat(lambda: c.step(1e-3, eta, nu, yd), number=n, repeat=7)) / n
print(f"SampledController.step from Python (numpy arrays): {step * 1e6:.3f} µs")
as_lists = ([1.2, 1.9, 0.8], [0.1, 0.0, 0.05])
step_l = min(timeit.repeat(lambda: c.step(1e-3, *as_lists, yd), number=n, repeat=7)) / n
print(f"SampledController.step from Python (lists):        {step_l * 1e6:.3f} µs")

sc = asv.Scenario.preset("ftuo-ismc")
run = min(timeit.repeat(sc.run, number=1, repeat=10))
print(f"Scenario.preset('ftuo-ismc').run() from Python, 50 s at 1 ms: {run * 1e3:.1f} ms")
assert math.isfinite(step) and math.isfinite(run)
