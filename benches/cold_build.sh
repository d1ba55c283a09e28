#!/usr/bin/env bash
# Cold build time and crate count of a fresh crate that depends on the
# library three ways: the no_std core alone, the root without default
# features, and the root with them (docs/performance.md, "Depending on the
# library"). Each build starts from an empty target directory; run it with
# nothing else on the machine. Usage: bash benches/cold_build.sh [REPO]
set -euo pipefail
repo=$(cd "${1:-$(dirname "$0")/..}" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for kind in core lean full; do
  case $kind in
    core) dep="asv-fixed-time-core = { path = \"$repo/crates/asv-fixed-time-core\" }" ;;
    lean) dep="asv-fixed-time = { path = \"$repo\", default-features = false }" ;;
    full) dep="asv-fixed-time = { path = \"$repo\" }" ;;
  esac
  d=$work/$kind
  mkdir -p "$d/src"
  echo 'fn main() {}' > "$d/src/main.rs"
  printf '[package]\nname = "consumer-%s"\nversion = "0.1.0"\nedition = "2021"\n\n[dependencies]\n%s\n' "$kind" "$dep" > "$d/Cargo.toml"
  (
    cd "$d"
    cargo generate-lockfile -q
    crates=$(($(cargo tree -e normal --prefix none | sed 's/ (.*//' | sort -u | wc -l) - 1))
    start=$(date +%s.%N)
    CARGO_TARGET_DIR="$d/target" cargo build -q
    end=$(date +%s.%N)
    printf '%s: %d crates besides the consumer, cold debug build %.1f s\n' "$kind" "$crates" "$(echo "$end - $start" | bc)"
  )
done
