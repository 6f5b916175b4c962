#!/usr/bin/env bash
# Builds the libFuzzer targets (the `fuzz` preset: clang, ASan + UBSan) and runs each for a bounded
# time from a corpus of the shipped data files plus the kept regression inputs
# (tests/faults/regressions/<case>/). Exits non-zero if any target finds a crash, a hang, an
# undocumented exception or accepted garbage; the input is left in build/fuzz/artifacts/.
# docs/reliability.md "Fuzzing".
#
#   tools/fuzz.sh [SECONDS_PER_TARGET (default 30)] [CASE ...]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
shift || true
cases=("$@")
if [ ${#cases[@]} -eq 0 ]; then
  cases=(urdf scenario svr contact postures spatial_distribution tip_prior)
fi

mkdir -p build
cmake --preset fuzz > build/fuzz-configure.log 2>&1 || { cat build/fuzz-configure.log; exit 1; }
cmake --build --preset fuzz -j 2

out=build/fuzz
mkdir -p "$out/artifacts"
status=0
for c in "${cases[@]}"; do
  corpus="$out/corpus/$c"
  mkdir -p "$corpus"
  bin="$out/fuzz/domo_fuzz_$c"
  DOMO_FUZZ_WRITE_SEEDS="$corpus" "$bin" -runs=0 "$corpus" > "$out/$c.seed.log" 2>&1
  echo "fuzz $c: ${seconds} s from $(ls "$corpus" | wc -l) corpus inputs and $(ls tests/faults/regressions/$c | wc -l) regression inputs"
  if ! ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
      "$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2560 -print_final_stats=1 \
      -artifact_prefix="$out/artifacts/$c-" "$corpus" "tests/faults/regressions/$c" > "$out/$c.log" 2>&1; then
    echo "fuzz $c: FAILED (log $out/$c.log)"
    tail -40 "$out/$c.log"
    status=1
  else
    grep -E "stat::number_of_executed_units|cov:" "$out/$c.log" | tail -2 | sed "s/^/fuzz $c: /"
  fi
done
exit $status
