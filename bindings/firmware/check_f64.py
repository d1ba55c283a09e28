"""The f32 firmware against the Rust f64 results (check.sh runs it on the
firmware's QEMU output).

    python3 bindings/firmware/check_f64.py target/check/qemu.txt

Two comparisons, each with its own f64 reference:
1. open loop: the `r` lines, the f32 law fed the measurements and desired
   states of the conformance case ftuo-paper-section-5-3, against that
   case's f64 tau (the corpus, written by the Rust SampledController);
2. closed loop: the firmware's own loop (f32 plant, reference model and
   law) at the printed samples of the first CLOSED_SECONDS, against the Rust
   f64 sampled loop of Section 5.3 (Scenario.run_sampled of `ftuo-ismc` at
   50 Hz); and its |eta_e|inf from 4 s to 5 s within BAND_FACTOR times the
   largest the f64 loop shows there (its chattering band at 50 Hz).

The tolerance on tau, per axis over the whole comparison, is a scale set by
f32's rounding, not a proof: BOUND_FACTOR times the largest |tau - tau_f64|
of RUNS Monte Carlo replays in f64 in which every input and the law's state
after every sample (and, in the closed loop, the plant's state after every
sub-step) are multiplied by 1 + delta, delta ~ U(-2^-24, 2^-24), f32's
representation error (Parker's Monte Carlo arithmetic, restricted to stored
values). It does not bound each sample: the arithmetic inside a step, which
the replays do not perturb, dominates there (24 of the 60 open-loop samples
exceed 4 times their own sample's spread, the worst 8.4 times). The scale is
set where the error is largest, at sample 28 on every axis, where the
fractional powers of the law amplify any error; the firmware's deviation is
at most 0.27 of it, 0.005 at the median sample (measured 2026-12-23). A
bound per operation needs an MCA scalar through the generic core: not done.
After about 3 s the closed loop chatters and f32 and f64 trajectories part
(differences of tens of N by 3.6 s); the closed-loop tau is compared up to
CLOSED_SECONDS only.
"""

from __future__ import annotations

import math
import pathlib
import sys

import numpy as np

REPO = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "bindings"))
sys.path.insert(0, str(REPO / "bindings" / "python" / "examples"))
import asv_fixed_time as asv  # noqa: E402
import corpus  # noqa: E402
import embed_ftuo_ismc as numpy_plant  # noqa: E402

U = 2.0**-24
RUNS = 16
BOUND_FACTOR = 4.0
BAND_FACTOR = 2.0
CLOSED_SECONDS = 3.0
CASE = "ftuo-paper-section-5-3"


def law():
    return asv.FtuoIsmc(asv.InertiaModel.of(asv.Vessel.cybership2()), *numpy_plant.section_5_3_gains())


def envelope(deviations: list[np.ndarray]) -> np.ndarray:
    """BOUND_FACTOR x the largest deviation of any run at any sample, per axis."""
    return BOUND_FACTOR * np.max(deviations, axis=(0, 1))


def open_loop_bound(case: corpus.Case, rng) -> np.ndarray:
    p = lambda x: np.asarray(x) * (1 + rng.uniform(-U, U, np.shape(x)))  # noqa: E731
    want = np.array([s.tau for s in case.samples()])
    deviations = []
    for _ in range(RUNS):
        c = asv.SampledController(law(), max_substep=1e-3)
        taus = []
        for s in case.samples():
            d = asv.Desired(p(s.eta_d), p(s.nu_d), p(s.tau_d), p(s.theta_d))
            taus.append(c.step(s.dt, p(s.eta), p(s.nu), d))
            c.state = p(c.state)
        deviations.append(np.abs(np.array(taus) - want))
    return envelope(deviations)


def closed_loop(samples: int, rng=None):
    """The Section 5.3 loop at 50 Hz around the NumPy plant; with `rng`, every
    stored value perturbed as the module says. Returns tau (n, 3) and
    |eta_e|inf before each tau (n,)."""
    p = (lambda x: np.asarray(x) * (1 + rng.uniform(-U, U, np.shape(x)))) if rng else (lambda x: x)  # noqa: E731
    vessel = asv.Vessel.cybership2()
    plant = numpy_plant.NumpyVessel(vessel.params())
    c = asv.SampledController(law(), max_substep=1e-3)
    reference = asv.ReferenceModel(vessel, [1.0, 2.0, math.pi / 4], [0.0] * 3, max_step=1e-3)
    x = np.array([2.0, 1.0, math.pi / 2, 0.0, 0.0, 0.0])
    taus, errors = [], []
    for k in range(samples):
        d = reference.desired()
        errors.append(np.abs(x[:3] - d.eta).max())
        d = asv.Desired(p(d.eta), p(d.nu), p(d.thrust), p(d.theta))
        tau = c.step(0.02, p(x[:3]), p(x[3:]), d)
        if rng:
            c.state = p(c.state)
        taus.append(tau)
        for j in range(20):
            x = p(numpy_plant.rk4(lambda s, z: plant.rhs(z, tau, numpy_plant.disturbance(s)),
                                  k * 0.02 + j * 1e-3, x, 1e-3))
        reference.advance(0.02)
    return np.array(taus), np.array(errors)


def main(path: str) -> int:
    lines = pathlib.Path(path).read_text().splitlines()
    replayed = np.array([[float(v) for v in line.split()[2:5]] for line in lines if line.startswith("r ")])
    closed = [line.split() for line in lines if line[:1].isdigit()]
    # 250 samples of 5 s at 50 Hz, printed every 5th (firmware.rs).
    assert len(closed) == 50, f"{len(closed)} closed-loop lines, expected 50"
    rng = np.random.default_rng(20200403)
    failures = 0

    case = next(c for c in corpus.cases() if c.name == CASE)
    want = np.array([s.tau for s in case.samples()])
    assert replayed.shape == want.shape, f"{replayed.shape} replayed samples, the case has {want.shape}"
    bound = open_loop_bound(case, rng)
    diff = np.abs(replayed - want)
    over = np.argwhere(diff > bound)
    print(f"open loop, {len(want)} samples of {CASE}: max |tau_f32 - tau_f64| = {diff.max(0)} N "
          f"against the bound {bound} N (largest ratio {(diff / bound).max():.2f})")
    for k, i in over[:5]:
        print(f"  sample {k}, axis {i}: {replayed[k, i]} against {want[k, i]}")
    failures += len(over)

    rust = asv.Scenario.preset("ftuo-ismc").run_sampled(50.0, horizon=5.0)["tau"]
    n = round(CLOSED_SECONDS / 0.02) + 1
    center, errors64 = closed_loop(len(rust))
    # The NumPy plant and the crate's agree to rounding until the loop chatters.
    assert np.abs(center[:n] - rust[:n]).max() < 1e-8, "the NumPy-plant loop is not the Rust loop"
    cbound = envelope([np.abs(closed_loop(n, rng)[0] - center[:n]) for _ in range(RUNS)])
    worst = 0.0
    for w in closed:
        k, tau = int(w[0]), np.array([float(v) for v in w[1:4]])
        if k < n:
            ratio = (np.abs(tau - rust[k]) / cbound).max()
            worst = max(worst, ratio)
            if ratio > 1:
                print(f"  closed loop, sample {k}: tau {tau} against {rust[k]}")
                failures += 1
    print(f"closed loop to {CLOSED_SECONDS} s: tau against the bound {cbound} N (largest ratio {worst:.2f})")
    band64 = errors64[200:].max()
    band32 = max(float(w[4]) for w in closed if int(w[0]) >= 200)
    print(f"closed loop, |eta_e|inf from 4 s to 5 s: f32 {band32:.3g}, f64 {band64:.3g} "
          f"(bound {BAND_FACTOR} x f64)")
    if not band32 <= BAND_FACTOR * band64:
        print("  the f32 loop does not track as the f64 loop does")
        failures += 1
    print("the firmware agrees with the f64 results" if not failures else f"{failures} comparisons out of bound")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
