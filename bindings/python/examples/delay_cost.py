"""What one period of computational delay (a Jacobi master's loop, OSP's
libcosim) costs FTUO-ISMC at 50 Hz: the band of |eta_e|_inf over 4-5 s and
15-20 s and the last sample at or above 1e-2, without and with the delay,
at plant RK4 steps h, h/2, h/4 (1, 0.5, 0.25 ms), from the crate's sampled
loop (Scenario.run_sampled) and the package's reference model.

    python3 bindings/python/examples/delay_cost.py
"""

from __future__ import annotations

import math

import numpy as np

import asv_fixed_time as asv


def eta_error(run) -> np.ndarray:
    """|eta - eta_d|_inf at each sample of a sampled run of Section 5.3."""
    reference = asv.ReferenceModel(asv.Vessel.cybership2(), [1.0, 2.0, math.pi / 4], [0.0] * 3)
    t, out = run["t"], []
    for k in range(len(t)):
        out.append(np.abs(run["plant"][k][:3] - reference.desired().eta).max())
        if k + 1 < len(t):
            reference.advance(t[k + 1] - t[k])
    return np.array(out)


def main() -> None:
    scenario = asv.Scenario.preset("ftuo-ismc")
    print("timing            h (s)    band 4-5 s  band 15-20 s  last >= 1e-2 (s)")
    for timing in ("immediate", "one_period_delay"):
        for h in (1e-3, 5e-4, 2.5e-4):
            run = scenario.run_sampled(50.0, plant_step=h, horizon=20.0, timing=timing)
            e, t = eta_error(run), run["t"]
            band = lambda a, b: e[(t >= a) & (t <= b)].max()  # noqa: E731
            last = t[np.nonzero(e >= 1e-2)[0].max()]
            print(f"{timing:17} {h:<8g} {band(4, 5):<11.3g} {band(15, 20):<13.3g} {last:.2f}")


if __name__ == "__main__":
    main()
