#!/usr/bin/env python3
"""Independent settling times of the Lemma 1 double integrator (the t_f certificate).

    python3 verification/lemma1_settling.py            # full grid, rewrites lemma1_settling.json
    python3 verification/lemma1_settling.py --check    # regenerate in memory, exit 1 if stale
    python3 verification/lemma1_settling.py --check --quick  # only the argmax states (a few s)

Closed loop (eq. (2) with the rho' terms restored: errata E1 of docs/errata.md):
    x1' = x2,  x2' = -u,
    u = k1[x1]^r1 + k1' x1 + k1''[x1]^r1' + k2[x2]^r2 + k2' x2 + k2''[x2]^r2',
    [x]^a = |x|^a sign(x),  r1 = p/(2-p), r2 = p, r1' = (4-3p)/(2-p), r2' = (4-3p)/(3-2p).

For each initial state x0 = r (cos theta, sin theta), theta = pi k / 24 (k = 0..23),
r = 10^d (d = -3..6), the settling time is the last time t with |x(t)|_inf = tolerance
(1e-4), computed as a root of SciPy's DOP853 dense output, not a sample time. Each run
stops once |x|_inf < tolerance * 1e-3 (as the Rust certificate does), or fails at the
20 s horizon.

How the last crossing is found without missing a graze between two steps: a local
maximum of |x1| lies at a zero of x1' = x2 and one of |x2| at a zero of x2' = -u, so
both are located as (non-terminal) events. After the last event at which that component
is >= tolerance, each |x_i| is monotone until its next extremum, which is below the
tolerance, so it crosses the tolerance downwards at most once; the settling time is the
later of the two crossings (brentq on the dense output). The result is then checked by
sampling the dense output 16 times per step from the settling time to the stop.

This shares no code with the Rust crate (nor with model.py): the law is written out here
in floating point from the equation above.
"""
import json
import math
import os
import sys
import time

sys.dont_write_bytecode = True  # keep the tree clean
HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "lemma1_settling.json")

import numpy  # noqa: E402
import scipy  # noqa: E402
from scipy.integrate import solve_ivp  # noqa: E402
from scipy.optimize import brentq  # noqa: E402

PINNED = {"numpy": "2.4.6", "scipy": "1.17.1"}

DIRECTIONS = 24          # theta_k = pi k / DIRECTIONS, k = 0..DIRECTIONS-1
DECADES = list(range(-3, 7))  # r = 10^d
TOLERANCE = 1e-4         # |x|_inf settling threshold
STOP_FACTOR = 1e-3       # stop once |x|_inf < TOLERANCE * STOP_FACTOR
HORIZON = 20.0           # s
GAIN = 5.0               # all six gains (Section 5)
RHOS = (0.7, 0.3)        # Sections 5.1/5.2 and 5.3
RTOL, ATOL = 1e-11, 1e-14
RTOL_FINE, ATOL_FINE = 1e-12, 1e-15  # the error estimate: 10x tighter
SAMPLES_PER_STEP = 16    # post-check of "stays below" after the settling time
BRENT_XTOL = 1e-15

METHOD = (
    "scipy.integrate.solve_ivp, method DOP853, rtol {rtol:g}, atol {atol:g}, dense output; "
    "events: x2 = 0 (extrema of x1), u = 0 (extrema of x2), and the terminal stop "
    "|x|_inf = tolerance*{stop:g}; settling time = the last crossing of |x|_inf = tolerance, "
    "brentq (xtol {xtol:g}) on the dense output after the last extremum at or above the "
    "tolerance, checked by sampling the dense output {sps} times per step up to the stop; "
    "error estimate: the argmax states rerun at rtol {rtolf:g}, atol {atolf:g}, and the grid "
    "supremum's state rerun with method Radau at rtol {rtol:g}, atol {atol:g}"
).format(rtol=RTOL, atol=ATOL, stop=STOP_FACTOR, xtol=BRENT_XTOL, sps=SAMPLES_PER_STEP,
         rtolf=RTOL_FINE, atolf=ATOL_FINE)


def exponents(rho):
    return {
        "rho1": rho / (2.0 - rho),
        "rho2": rho,
        "rho1_prime": (4.0 - 3.0 * rho) / (2.0 - rho),
        "rho2_prime": (4.0 - 3.0 * rho) / (3.0 - 2.0 * rho),
    }


def gains(rho):
    # The field names of the crate's FixedTimeGains, so the object deserializes into it.
    return {"rho": rho, "k1": GAIN, "k1_prime": GAIN, "k1_double_prime": GAIN,
            "k2": GAIN, "k2_prime": GAIN, "k2_double_prime": GAIN}


def make_law(rho):
    g = gains(rho)
    e = exponents(rho)
    k1, k1p, k1pp = g["k1"], g["k1_prime"], g["k1_double_prime"]
    k2, k2p, k2pp = g["k2"], g["k2_prime"], g["k2_double_prime"]
    a1, a1p, a2, a2p = e["rho1"], e["rho1_prime"], e["rho2"], e["rho2_prime"]

    def sig(x, a):
        return math.copysign(abs(x) ** a, x)

    def u(x1, x2):
        return (k1 * sig(x1, a1) + k1p * x1 + k1pp * sig(x1, a1p)
                + k2 * sig(x2, a2) + k2p * x2 + k2pp * sig(x2, a2p))

    return u


class SettlingFailure(Exception):
    pass


def settling_time(u, x0, rtol=RTOL, atol=ATOL, method="DOP853"):
    """Exact last crossing of |x|_inf = TOLERANCE, or None if the stop is not reached."""
    stop = TOLERANCE * STOP_FACTOR

    def rhs(_t, y):
        x1 = float(y[0])
        x2 = float(y[1])
        return [x2, -u(x1, x2)]

    def ev_stop(_t, y):
        return max(abs(y[0]), abs(y[1])) - stop
    ev_stop.terminal = True
    ev_stop.direction = -1

    def ev_x1_extremum(_t, y):
        return y[1]

    def ev_x2_extremum(_t, y):
        return u(float(y[0]), float(y[1]))

    sol = solve_ivp(rhs, (0.0, HORIZON), [float(x0[0]), float(x0[1])], method=method,
                    rtol=rtol, atol=atol, dense_output=True,
                    events=[ev_stop, ev_x1_extremum, ev_x2_extremum])
    if sol.status != 1 or len(sol.t_events[0]) == 0:
        return None  # horizon reached (or integrator failure) before the stop
    t_stop = float(sol.t_events[0][0])
    dense = sol.sol

    def comp(i, t):
        return abs(float(dense(t)[i]))

    # Extremum times per component: x1 at zeros of x2, x2 at zeros of u.
    extrema = [[float(t) for t in sol.t_events[1]], [float(t) for t in sol.t_events[2]]]
    # The last time t0 at which some component is >= TOLERANCE at an extremum (or t = 0).
    t0 = 0.0
    for i in (0, 1):
        for t in extrema[i]:
            if t <= t_stop and comp(i, t) >= TOLERANCE:
                t0 = max(t0, t)
    crossing = t0
    for i in (0, 1):
        if comp(i, t0) < TOLERANCE:
            continue
        # |x_i| is monotone from t0 to its next extremum (or the stop), ending below.
        nxt = [t for t in extrema[i] if t > t0 and t <= t_stop]
        t1 = min(nxt) if nxt else t_stop
        if comp(i, t1) >= TOLERANCE:
            raise SettlingFailure(f"component {i} not below tolerance at {t1} from {x0}")
        ti = brentq(lambda t, i=i: comp(i, t) - TOLERANCE, t0, t1, xtol=BRENT_XTOL,
                    maxiter=500)
        crossing = max(crossing, ti)
    # Check: |x|_inf < TOLERANCE on (crossing, t_stop], sampled SAMPLES_PER_STEP per step.
    steps = [t for t in sol.t if t > crossing] + [t_stop]
    prev = crossing
    for t_next in steps:
        for j in range(1, SAMPLES_PER_STEP + 1):
            t = prev + (t_next - prev) * j / SAMPLES_PER_STEP
            if max(comp(0, t), comp(1, t)) >= TOLERANCE:
                raise SettlingFailure(f"|x|_inf >= tolerance at t = {t} > {crossing} from {x0}")
        prev = t_next
    return crossing


def initial_state(k, decade):
    theta = math.pi * k / DIRECTIONS
    r = 10.0 ** decade
    return [r * math.cos(theta), r * math.sin(theta)]


def first_argmax(values):
    """Index of the first maximum (None, i.e. no settling, counts as +infinity)."""
    best, arg = -math.inf, None
    for i, v in enumerate(values):
        v = math.inf if v is None else v
        if v > best:
            best, arg = v, i
    return arg


def build_law(rho, grid=None):
    """One law's record. With `grid` (a committed settling_times table) the grid is not
    recomputed; only the argmax states are integrated (the --check subset)."""
    u = make_law(rho)
    if grid is None:
        grid = [[settling_time(u, initial_state(k, d)) for d in DECADES]
                for k in range(DIRECTIONS)]
    # Grid supremum: first maximum in the order direction-major, decade-minor.
    flat = [grid[k][j] for k in range(DIRECTIONS) for j in range(len(DECADES))]
    idx = first_argmax(flat)
    k_sup, j_sup = divmod(idx, len(DECADES))
    sup = grid[k_sup][j_sup]
    states = {}  # (k, j) -> (time at RTOL, recomputed; time at RTOL_FINE)

    def fine(k, j):
        if (k, j) not in states:
            x0 = initial_state(k, DECADES[j])
            states[(k, j)] = (settling_time(u, x0), settling_time(u, x0, RTOL_FINE, ATOL_FINE))
        return states[(k, j)]

    decade_argmax = []
    for j, d in enumerate(DECADES):
        k = first_argmax([grid[kk][j] for kk in range(DIRECTIONS)])
        t, tf = fine(k, j)
        decade_argmax.append({
            "decade": d, "direction": k, "x0": initial_state(k, d),
            "settling_time": t, "settling_time_fine": tf,
        })
    decade_times, decade_times_fine = [], []
    for j, d in enumerate(DECADES):
        t, tf = fine(k_sup, j)
        decade_times.append([10.0 ** d, t])
        decade_times_fine.append(tf)
    diffs = []
    for (k, j), (t, tf) in sorted(states.items()):
        if t is None or tf is None:
            continue
        diffs.append(abs(tf - t))
    # A second integrator (implicit, Radau IIA order 5) at the grid supremum's state.
    radau = settling_time(u, initial_state(k_sup, DECADES[j_sup]), method="Radau")
    tm = [t for _, t in decade_times]
    n = len(tm)
    if None in tm[-3:]:
        q, bound = None, None
    else:
        d1, d2 = tm[n - 2] - tm[n - 3], tm[n - 1] - tm[n - 2]
        q = d2 / d1
        qc = min(max(q, 0.0), 1.0)
        bound = sup + max(d2, 0.0) * qc / (1.0 - qc) if qc < 1.0 else None
    kappa = (1.0 - rho) / (2.0 - rho)
    return {
        "rho": rho,
        "gains": gains(rho),
        "exponents": exponents(rho),
        "tolerance": TOLERANCE,
        "settling_times": grid,
        "grid_supremum": sup,
        "argmax": initial_state(k_sup, DECADES[j_sup]),
        "argmax_direction": k_sup,
        "argmax_decade": DECADES[j_sup],
        "decade_argmax": decade_argmax,
        "decade_times": decade_times,
        "decade_times_fine": decade_times_fine,
        "tail_ratio": q,
        "kappa_infinity": kappa,
        "tail_ratio_predicted": 10.0 ** (-kappa),
        "bound": bound,
        "error_estimate": {
            "rtol_fine": RTOL_FINE, "atol_fine": ATOL_FINE, "states": len(diffs),
            "max_abs_difference": max(diffs) if diffs else None,
            "radau_at_argmax": radau,
            "radau_difference": None if radau is None else abs(radau - fine(k_sup, j_sup)[0]),
        },
    }


def build(committed=None):
    laws = []
    for i, rho in enumerate(RHOS):
        grid = None if committed is None else committed["laws"][i]["settling_times"]
        laws.append(build_law(rho, grid))
    return {
        "source": "verification/lemma1_settling.py",
        "method": METHOD,
        "versions": dict(PINNED),
        "grid": {
            "directions": DIRECTIONS,
            "angle": "theta_k = pi*k/directions, k = 0..directions-1; x0 = r*(cos theta_k, sin theta_k)",
            "decades": DECADES,
            "horizon": HORIZON,
            "tolerance": TOLERANCE,
            "stop": TOLERANCE * STOP_FACTOR,
        },
        "laws": laws,
    }


# How far a number may move between two machines and still count as
# current: 25 x the script's own error estimate of a settling time (the
# largest, 3.9e-11 s, is the difference between its two integrators), with
# 1e-12 of the magnitude for large numbers. Two machines' NumPy/SciPy
# (their exp and pow kernels) were seen to move the settling times by up
# to 3e-11 s and the error estimates themselves (noise of that size) by
# 40 % of their value, so both are held at this absolute level.
CHECK_ATOL = 1e-9


def json_distance(a, b):
    """Largest difference between the numbers of two JSON values of the same
    shape, in units of the allowed difference max(CHECK_ATOL, 1e-12 |x|); None
    where the shapes, keys or non-numbers differ."""
    if isinstance(a, bool) or isinstance(b, bool):
        return 0.0 if a == b else None
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        if a == b:
            return 0.0
        return abs(a - b) / max(CHECK_ATOL, 1e-12 * max(abs(a), abs(b)))
    if isinstance(a, dict) and isinstance(b, dict):
        if a.keys() != b.keys():
            return None
        parts = [json_distance(a[k], b[k]) for k in a]
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            return None
        parts = [json_distance(x, y) for x, y in zip(a, b)]
    else:
        return 0.0 if a == b else None
    if any(p is None for p in parts):
        return None
    return max(parts, default=0.0)


def dumps(obj):
    return json.dumps(obj, indent=1, sort_keys=True, allow_nan=False) + "\n"


def main(argv):
    args = argv[1:]
    check = "--check" in args
    quick = "--quick" in args
    if [a for a in args if a not in ("--check", "--quick")] or (quick and not check):
        print(f"usage: {argv[0]} [--check [--quick]]", file=sys.stderr)
        return 2
    for mod, ver in ((numpy, PINNED["numpy"]), (scipy, PINNED["scipy"])):
        if mod.__version__ != ver:
            print(f"warning: {mod.__name__} {mod.__version__} installed, {ver} pinned "
                  "(output may differ)", file=sys.stderr)
    t0 = time.time()
    committed = None
    if check:
        try:
            with open(OUT, encoding="utf-8") as fh:
                current = fh.read()
        except FileNotFoundError:
            print("STALE: verification/lemma1_settling.json is missing", file=sys.stderr)
            return 1
        if quick:
            try:
                committed = json.loads(current)
            except ValueError:
                print("STALE: verification/lemma1_settling.json is not JSON", file=sys.stderr)
                return 1
    try:
        text = dumps(build(committed))
    except (KeyError, IndexError, TypeError) as exc:
        print(f"STALE: verification/lemma1_settling.json has another layout ({exc!r})",
              file=sys.stderr)
        return 1
    elapsed = time.time() - t0
    if check:
        what = "argmax states (grid read from the file)" if quick else "full grid"
        worst = 0.0
        if current != text:
            # Another CPU's NumPy/SciPy kernels (exp, pow, the SIMD paths)
            # round differently in the last bits: every number within its
            # allowed difference and everything else equal counts as current.
            worst = json_distance(json.loads(current), json.loads(text))
            if worst is None or worst > 1.0:
                print("STALE: verification/lemma1_settling.json differs from what "
                      f"verification/lemma1_settling.py generates ({what}; largest "
                      f"difference {worst} x the allowed max({CHECK_ATOL:g}, 1e-12 |x|)); "
                      "run `python3 verification/lemma1_settling.py` and commit the result",
                      file=sys.stderr)
                return 1
        print(f"up to date: {what}, largest difference {worst:.2f} x the allowed "
              f"max({CHECK_ATOL:g}, 1e-12 |x|), {elapsed:.1f} s")
        return 0
    with open(OUT, "w", encoding="utf-8", newline="\n") as fh:
        fh.write(text)
    data = json.loads(text)
    for law in data["laws"]:
        print(f"rho = {law['rho']}: grid sup {law['grid_supremum']:.6f} s at "
              f"x0 = {law['argmax']} (k = {law['argmax_direction']}, "
              f"decade {law['argmax_decade']}), q = {law['tail_ratio']:.4f} "
              f"(predicted {law['tail_ratio_predicted']:.4f}), error estimate "
              f"{law['error_estimate']['max_abs_difference']:.2e} s")
    print(f"wrote verification/lemma1_settling.json in {elapsed:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
