"""The C loop's tau against the Rust sampled loop fed the same measurements.

Reads the log that `embed` writes (eta, nu, tau per sample, %.17g), feeds
the measurements with the Section 5.3 gains to examples/replay_sampled.rs (a
separate Rust program over the library's SampledController and
ReferenceModel), and compares tau sample by sample. Catches a gain or an
array passed to the wrong slot of the ABI's structs, eta and nu swapped, a
desired state not advanced, a state lost between calls.

    python3 bindings/c/tests/compare_tau.py LOG [distinct]
"""

import math
import pathlib
import subprocess
import sys

REPO = pathlib.Path(__file__).resolve().parents[3]
# Section 5.3: T, Lemma 1 (rho, k1 .. k2''), reaching (xi_1, xi_2, alpha,
# beta), observer (lambda_1[3], lambda_2[3], beta[3], gamma[3]).
SETTINGS = [0.02, 0.3] + [5.0] * 6 + [4.0, 4.0, 0.1, 2.0] + [6.0] * 6 + [9.0, 7.0, 4.0, 0.3, 0.3, 0.6]
# embed.c's distinct(): every pair of gains differs, so a field swap shows.
DISTINCT = ([0.02, 0.4, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0] + [2.5, 3.5, 0.3, 1.7]
            + [5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 9.5, 7.5, 4.5, 0.4, 0.5, 1.2])


def main(path: str, settings: list) -> int:
    rows = [[float(v) for v in line.split()] for line in open(path)]
    if len(rows) != 1000 or any(len(r) != 9 for r in rows):
        print(f"{path}: expected 1000 rows of 9 numbers")
        return 1
    stdin = " ".join(repr(v) for v in settings) + "\n"
    stdin += "\n".join(" ".join(repr(v) for v in r[:6]) for r in rows) + "\n"
    done = subprocess.run(["cargo", "run", "-q", "--example", "replay_sampled"], cwd=REPO,
                          input=stdin, capture_output=True, text=True, check=True)
    rust = [[float(v) for v in line.split()] for line in done.stdout.splitlines()]
    assert len(rust) == len(rows)
    worst = max(abs(a - b) for r, q in zip(rows, rust) for a, b in zip(r[6:], q))
    equal = sum(r[6:] == q for r, q in zip(rows, rust))
    print(f"tau of the C loop vs the Rust sampled loop, {len(rows)} samples: "
          f"max |difference| = {worst:.3e} N, {equal} samples equal bit for bit")
    finite = all(math.isfinite(v) for r in rows for v in r) and all(math.isfinite(v) for q in rust for v in q)
    if not finite or not worst <= 1e-12:
        print("the C loop's tau differs from the Rust loop's by more than 1e-12")
        return 1
    return 0


if __name__ == "__main__":
    distinct = len(sys.argv) > 2 and sys.argv[2] == "distinct"
    sys.exit(main(sys.argv[1], DISTINCT if distinct else SETTINGS))
