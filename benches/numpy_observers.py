"""A plain NumPy implementation of the two observer runs of Section 5, written
from the paper's equations and docs/errata.md and sharing no code with the
crate: Section 5.2 (FTDO (29)-(30) with the FTDO-ISMC law (31)) and Section
5.3 (FTUO (36)-(38) with the completed FTUO-ISMC law (39), errata E11), both
under the disturbance d(t) of (42), from case 1 of Section 5.

    python3 benches/numpy_observers.py [--write golden/independent/observers-numpy.json]
                                       [--crate DIR ...]

Each closed loop (plant (6)-(7), desired trajectory (13)-(14), the law's z of
(22) and its observer state: 21 states) is integrated by classical RK4, law
and observer evaluated in every stage, t = k h, at h = 1e-3, 5e-4 and
2.5e-4 for the 50 s horizon, recorded every 0.01 s (t = 0, 0.01, ..., 50).
The parameters, gains and initial states are read from
scenarios/ftdo-ismc.toml and scenarios/ftuo-ismc.toml. Beside each of those
six runs go six round-off probes: the same run with x(0), phi(0) or x_d(0)
moved by one ulp up or down. The 42 runs are lanes of one vectorised
integration over ticks of the finest step; on each tick the lanes whose
step is due take one RK4 step together. About 5 min on one core.

The observers' sign() switching amplifies last-bit differences after about
0.6 s, so the traces of two implementations cannot be compared pointwise
beyond that. The script measures what the switching leaves stable, per law
and per step:

- settling times of ||eta_e||_inf and ||sigma_e||_inf to 1e-2 and 1e-3, and
  the surface time of ||s||_inf to 1e-3 (s of (22)), each the recorded
  sample after the last recorded sample at or above the level (null: the
  last recorded sample is at or above it);
- the peak |tau_i| per axis over the recorded samples, and over the first
  stage of every RK4 step (t = k h, k = 0 .. steps - 1, as the crate's
  summary.json `peak_tau` takes it);
- the estimation band: max over recorded t >= 10 s of |estimate_i - true_i|,
  the estimate being d-hat of (29) against d(t) of (42) (FTDO) or Phi-hat of
  (37) against the lumped Phi of (36) evaluated with the plant's C and D at
  the recorded state (FTUO); and the same max over the second half of the
  records (index floor(0.5 n) on), the crate report's `observer.band`;
- the recorded eta and nu over t in [0, 0.5] at h = 1e-3, for the pointwise
  comparison before the switching sets in;
- per step, the largest change each of these undergoes in the six probes
  (`roundoff`: the round-off sensitivity), and the step dependence
  (`spread`: h vs h/2, h vs h/4, h/2 vs h/4).

It prints the wall time. --write writes the JSON file that the Rust test
module `independent_observers` (tests/independent_observers.rs) reads: it
runs the crate's presets `ftdo-ismc` and `ftuo-ismc` at the same three
steps, computes the same quantities from the crate's Trace and asserts each
against this file's value at the same step within three times its measured
round-off sensitivity (at least one record interval for a time), and the
crate's early trace within three times the probes' change of it. --crate DIR
(repeatable) reads DIR/summary.json and DIR/traces/<name>.csv, as written by
`asv-fixed-time simulate scenarios/<name>.toml --out DIR`, and prints the
crate's numbers beside these at h = 1e-3. Needs numpy and Python 3.11
(tomllib).
"""

import csv
import json
import os
import sys
import time

import numpy as np

from numpy_observer_loop import LAWS, STEPS, PERTURBATIONS, load_scenario, integrate

EARLY_END = 0.5
BAND_FROM = 10.0
LEVELS = (1e-2, 1e-3)
SURFACE_LEVEL = 1e-3
COMMAND = "python3 benches/numpy_observers.py --write golden/independent/observers-numpy.json"



def settling_time(times, values, level):
    """The recorded time after the last recorded sample at or above `level`
    (the first one if none is; None if the last sample is): the settling
    time of eta_e, sigma_e (20) or the reaching time of s (22)."""
    above = np.flatnonzero(~(values < level))
    if len(above) == 0:
        return float(times[0])
    if above[-1] + 1 < len(times):
        return float(times[above[-1] + 1])
    return None


def measure(rec, peak_step):
    """The stable quantities of one run: settling times of ||eta_e||_inf and
    ||sigma_e||_inf (20), the surface time of ||s||_inf (22), peak |tau_i|
    of (31)/(39), and the estimation bands of d-hat (29) against d (42) or
    Phi-hat (37) against Phi (36)."""
    t = np.array([r[0] for r in rec])
    eta_e, sigma_e, s = (np.array([r[i] for r in rec]) for i in (3, 4, 5))
    tau, est, truth = (np.array([r[i] for r in rec]) for i in (6, 7, 8))
    ne, ns, nsurf = (np.abs(a).max(axis=1) for a in (eta_e, sigma_e, s))
    err = np.abs(est - truth)
    half = int(len(t) * 0.5)
    return {
        "records": len(t),
        "settling_eta": {f"{lv:.0e}".replace("e-0", "e-"): settling_time(t, ne, lv) for lv in LEVELS},
        "settling_sigma": {f"{lv:.0e}".replace("e-0", "e-"): settling_time(t, ns, lv) for lv in LEVELS},
        "surface_time": settling_time(t, nsurf, SURFACE_LEVEL),
        "peak_tau_recorded": np.abs(tau).max(axis=0).tolist(),
        "peak_tau_steps": peak_step.tolist(),
        "band_from_10s": err[t >= BAND_FROM - 1e-9].max(axis=0).tolist(),
        "band_second_half": err[half:].max(axis=0).tolist(),
    }


QUANTITIES = (("settling_eta", "1e-2"), ("settling_eta", "1e-3"), ("settling_sigma", "1e-2"),
              ("settling_sigma", "1e-3"), ("surface_time", None),
              ("peak_tau_recorded", None), ("peak_tau_steps", None), ("band_from_10s", None),
              ("band_second_half", None))


def distance(a, b):
    """Per quantity of `measure`, |a - b|: one number for a time (0 where
    both are None; None where only one is: a time that one run has and the
    other has not), one per axis for the peak thrust and the bands."""
    out = {}
    for key, sub in QUANTITIES:
        x, y = (m[key][sub] if sub else m[key] for m in (a, b))
        name = f"{key}.{sub}" if sub else key
        if isinstance(x, list):
            out[name] = [abs(p - q) for p, q in zip(x, y)]
        elif x is None or y is None:
            out[name] = 0.0 if x is None and y is None else None
        else:
            out[name] = abs(x - y)
    return out


def worst(distances):
    """Per quantity (and axis), the largest of several `distance` results
    (None if any is None)."""
    out = {}
    for name in distances[0]:
        vals = [d[name] for d in distances]
        if any(v is None for v in vals):
            out[name] = None
        elif isinstance(vals[0], list):
            out[name] = [max(v[i] for v in vals) for i in range(len(vals[0]))]
        else:
            out[name] = max(vals)
    return out


def spread(per_step):
    """The step dependence of every quantity: `distance` between h and h/2,
    h and h/4, h/2 and h/4."""
    a, b, c = per_step.values()
    return {"h_h2": distance(a, b), "h_h4": distance(a, c), "h2_h4": distance(b, c)}


def early_trace(rec):
    """The recorded eta (6) and nu (7) for t <= 0.5 s."""
    rec = [r for r in rec if r[0] <= EARLY_END + 1e-9]
    return {"t": [r[0] for r in rec], "eta": [r[1].tolist() for r in rec],
            "nu": [r[2].tolist() for r in rec]}


def trace_distance(a, b):
    """max |eta, nu difference| between two early traces."""
    return max(abs(x - y) for key in ("eta", "nu") for ra, rb in zip(a[key], b[key])
               for x, y in zip(ra, rb))


def crate_comparison(dirs, result):
    """Prints the crate's summary.json numbers and its early-trace distance
    to this implementation at h = 1e-3 (the crate's CLI writes them with
    `asv-fixed-time simulate scenarios/<name>.toml --out DIR`)."""
    for d in dirs:
        with open(os.path.join(d, "summary.json")) as f:
            summary = json.load(f)
        for name, run in summary["runs"].items():
            if name not in result:
                continue
            ours = result[name]["steps"]["0.001"]
            print(f"\n{name}: crate ({d}) vs NumPy at h = 1e-3")
            for lv in ("1e-2", "1e-3"):
                print(f"  settling eta {lv}: crate {run['settling_time']['eta'][lv]}, numpy {ours['settling_eta'][lv]}")
                print(f"  settling sigma {lv}: crate {run['settling_time']['sigma'][lv]}, numpy {ours['settling_sigma'][lv]}")
            print(f"  surface time: crate {run['surface_time']}, numpy {ours['surface_time']}")
            print(f"  peak tau (every step): crate {run['peak_tau']}, numpy {ours['peak_tau_steps']}")
            print(f"  band (second half): crate {run['observer']['band']}, numpy {ours['band_second_half']}")
            path = os.path.join(d, "traces", f"{name}.csv")
            with open(path) as f:
                rows = list(csv.DictReader(f))
            early = result[name]["early_trace"]
            worst = 0.0
            cols = ["x", "y", "phi", "u", "v", "r"]
            for k, t in enumerate(early["t"]):
                row = rows[k]
                assert abs(float(row["t"]) - t) < 1e-9
                ours_row = early["eta"][k] + early["nu"][k]
                worst = max(worst, max(abs(float(row[c]) - v) for c, v in zip(cols, ours_row)))
            print(f"  early trace t <= {EARLY_END}: max |eta, nu difference| = {worst:.3e} "
                  f"(CSV values, {len(early['t'])} records)")
            late = 0.0
            full = result[name]["full_h1"]
            for row, ours_row in zip(rows, full):
                late = max(late, max(abs(float(row[c]) - v) for c, v in zip(cols, ours_row)))
            print(f"  whole trace: max |eta, nu difference| = {late:.3e}")


def main():
    args = sys.argv[1:]
    out, crate_dirs = None, []
    while args:
        a = args.pop(0)
        if a == "--write":
            out = args.pop(0)
        elif a == "--crate":
            crate_dirs.append(args.pop(0))
        else:
            sys.exit(f"unknown argument {a}\n{__doc__}")
    scenarios = {name: load_scenario(name) for name in LAWS}
    start = time.perf_counter()
    lanes, records, peak_step = integrate(scenarios)
    wall = time.perf_counter() - start
    print(f"numpy RK4, ftdo-ismc and ftuo-ismc at h = {', '.join(f'{h:g}' for h in STEPS)} s, "
          f"50 s each, each beside {len(PERTURBATIONS)} one-ulp probes "
          f"({len(lanes.names)} lanes of one vectorised loop): {wall:.1f} s wall")
    result = {"generated_by": COMMAND}
    for name in LAWS:
        per_step, roundoff, early, full = {}, {}, None, None
        for h in STEPS:
            idx = [i for i in range(len(lanes.names))
                   if lanes.names[i] == name and lanes.h[i] == h]
            base = [i for i in idx if lanes.perturbation[i] is None][0]
            probes = [i for i in idx if lanes.perturbation[i] is not None]
            key = repr(h)
            per_step[key] = measure(records[base], peak_step[base])
            probe_measures = [measure(records[i], peak_step[i]) for i in probes]
            roundoff[key] = worst([distance(per_step[key], m) for m in probe_measures])
            roundoff[key]["early_trace"] = max(
                trace_distance(early_trace(records[base]), early_trace(records[i])) for i in probes)
            if h == STEPS[0]:
                early = early_trace(records[base])
                full = [r[1].tolist() + r[2].tolist() for r in records[base]]
        result[name] = {"steps": per_step, "roundoff": roundoff, "spread": spread(per_step),
                        "early_trace": early, "full_h1": full}
    for name in LAWS:
        print(f"\n{name}")
        for h, m in result[name]["steps"].items():
            print(f"  h = {h}: {json.dumps(m)}")
            print(f"    one-ulp probes, largest change: {json.dumps(result[name]['roundoff'][h])}")
        for pair, d in result[name]["spread"].items():
            print(f"  step spread {pair}: {json.dumps(d)}")
    if crate_dirs:
        crate_comparison(crate_dirs, result)
    if out:
        for name in LAWS:
            del result[name]["full_h1"]
        result["definitions"] = {
            "steps": "RK4 steps h = 1e-3, 5e-4, 2.5e-4; horizon 50 s; records every 0.01 s, t = 0 .. 50",
            "settling_eta, settling_sigma": "recorded t after the last record with ||eta_e||_inf (||sigma_e||_inf) >= level; null if the last record is",
            "surface_time": f"the same for ||s||_inf, level {SURFACE_LEVEL}",
            "peak_tau_recorded": "max |tau_i| over the recorded samples",
            "peak_tau_steps": "max |tau_i| over the first stage of every RK4 step, t = k h, k < steps",
            "band_from_10s": "max over recorded t >= 10 s of |estimate_i - true_i|; true = d (ftdo), Phi of (36) (ftuo)",
            "band_second_half": "the same from record index floor(0.5 * records) (t >= 25 s)",
            "spread": "|X(h) - X(h/2)|, |X(h) - X(h/4)|, |X(h/2) - X(h/4)| (per axis for peak_tau and the bands)",
            "roundoff": "per step, the largest change of each quantity (per axis for peak_tau and the bands), and of the early trace, when x(0), phi(0) or x_d(0) moves by one ulp up or down (six probes): the round-off sensitivity",
            "early_trace": "recorded eta, nu at h = 1e-3 for t <= 0.5 s",
        }
        with open(out, "w") as f:
            json.dump(result, f, indent=1)
            f.write("\n")
        print(f"wrote {out}")


if __name__ == "__main__":
    main()
