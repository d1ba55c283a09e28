#!/usr/bin/env bash
# The C ABI, checked from C: the header is cbindgen's current output, the
# example compiles with -Wall -Werror and runs, its tau equals the Rust
# sampled loop's fed the same measurements, and it runs clean under
# AddressSanitizer and UndefinedBehaviorSanitizer; and the conformance
# corpus (golden/conformance) replayed by tests/conformance.c, equal bit for
# bit, plain and under the sanitizers.
#   bash bindings/c/check.sh        (needs cbindgen: cargo install cbindgen)
set -euo pipefail
cd "$(dirname "$0")/../.."
out=target/c
mkdir -p "$out"

echo "-- the header is current"
cbindgen --quiet --config bindings/c/cbindgen.toml --crate asv-fixed-time-c --output "$out/asv_fixed_time.h"
diff -u bindings/c/include/asv_fixed_time.h "$out/asv_fixed_time.h"

echo "-- the static library, the example with -Wall -Werror"
cargo build --quiet -p asv-fixed-time-c
lib=target/debug/libasv_fixed_time_c.a
cc -std=c11 -Wall -Wextra -Werror -I bindings/c/include bindings/c/examples/embed.c "$lib" \
  -lm -lpthread -ldl -o "$out/embed"
RUST_BACKTRACE=0 "$out/embed" "$out/embed-tau.txt" 2>"$out/embed.stderr"

echo "-- its tau against the Rust sampled loop, with the paper's gains and with distinct ones"
python3 bindings/c/tests/compare_tau.py "$out/embed-tau.txt"
RUST_BACKTRACE=0 "$out/embed" "$out/embed-distinct.txt" distinct >/dev/null 2>>"$out/embed.stderr"
python3 bindings/c/tests/compare_tau.py "$out/embed-distinct.txt" distinct

echo "-- under AddressSanitizer and UndefinedBehaviorSanitizer"
cc -std=c11 -Wall -Wextra -Werror -g -fsanitize=address,undefined -fno-sanitize-recover=all \
  -I bindings/c/include bindings/c/examples/embed.c "$lib" -lm -lpthread -ldl -o "$out/embed-san"
ASAN_OPTIONS=detect_leaks=1:halt_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
  RUST_BACKTRACE=0 "$out/embed-san" "$out/embed-san-tau.txt" >"$out/embed-san.out" 2>"$out/embed-san.stderr"
if grep -E "ERROR: (Address|Leak)Sanitizer|runtime error:" "$out/embed-san.stderr"; then
  echo "a sanitizer reported (above)"; exit 1
fi
cmp "$out/embed-tau.txt" "$out/embed-san-tau.txt"
echo "no sanitizer report; the instrumented run wrote the same tau"

echo "-- the conformance corpus replayed from C, bit for bit, plain and under the sanitizers"
cc -std=c11 -Wall -Wextra -Werror -I bindings/c/include bindings/c/tests/conformance.c "$lib" \
  -lm -lpthread -ldl -o "$out/conformance"
"$out/conformance" golden/conformance/*.txt | tee "$out/conformance.out"
cases=$(ls golden/conformance/*.txt | wc -l)
equal=$(grep -c 'equal bit for bit' "$out/conformance.out")
[ "$cases" -ge 15 ] && [ "$equal" = "$cases" ] || { echo "$equal of $cases cases replayed"; exit 1; }
cc -std=c11 -Wall -Wextra -Werror -g -fsanitize=address,undefined -fno-sanitize-recover=all \
  -I bindings/c/include bindings/c/tests/conformance.c "$lib" -lm -lpthread -ldl -o "$out/conformance-san"
ASAN_OPTIONS=detect_leaks=1:halt_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
  "$out/conformance-san" golden/conformance/*.txt >"$out/conformance-san.out" 2>"$out/conformance-san.stderr" || {
  cat "$out/conformance-san.stderr"; echo "the sanitized conformance replay failed (above)"; exit 1; }
if grep -E "ERROR: (Address|Leak)Sanitizer|runtime error:" "$out/conformance-san.stderr"; then
  echo "a sanitizer reported in the conformance replay (above)"; exit 1
fi
[ "$(grep -c 'equal bit for bit' "$out/conformance-san.out")" = "$cases" ] || { echo "the sanitized replay did not replay every case"; exit 1; }
echo "the sanitized replay: all $cases cases equal, no sanitizer report"
