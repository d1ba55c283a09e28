#!/usr/bin/env bash
# The f32 law on an emulated Cortex-M4F: builds the firmware for
# thumbv7em-none-eabihf, runs it under qemu-system-arm (mps2-an386), runs the
# same loop on the host, and requires the printed tau lines to be equal;
# holds the firmware's tau against the Rust f64 results (check_f64.py: the
# conformance case replayed open loop, the closed loop of Section 5.3, its
# tracking band) within a bound derived from f32 rounding; then prints the
# firmware's footprint and the figures it measured of itself.
#   bash bindings/firmware/check.sh     (needs qemu-system-arm and the target)
set -euo pipefail
cd "$(dirname "$0")"
out=target/check
mkdir -p "$out"

cargo fmt --check
cargo clippy --quiet --release -- -D warnings
cargo clippy --quiet --release --target thumbv7em-none-eabihf -- -D warnings
cargo build --quiet --release --target thumbv7em-none-eabihf
cargo run --quiet --release >"$out/host.txt"
timeout 600 cargo run --quiet --release --target thumbv7em-none-eabihf >"$out/qemu.txt"

grep -v '^#' "$out/qemu.txt" >"$out/qemu-tau.txt"
if ! diff -u "$out/host.txt" "$out/qemu-tau.txt"; then
  echo "the firmware's tau differs from the host run of the same code (above)"; exit 1
fi
echo "tau at $(grep -vc '^r ' "$out/host.txt") closed-loop samples (every 0.1 s of 5 s) and $(grep -c '^r ' "$out/host.txt") replayed corpus samples: the Cortex-M4F under QEMU equals the host, bit for bit"
echo "-- against the Rust f64 results (needs the Python package asv_fixed_time)"
python3 check_f64.py "$out/qemu-tau.txt"
grep '^#' "$out/qemu.txt"
echo "# footprint (size; flash = text + data, static RAM = data + bss):"
size target/thumbv7em-none-eabihf/release/firmware
