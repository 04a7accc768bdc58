#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/) with clang-14 into ./build-fuzz and runs each for a
# bounded time (docs/fuzzing-and-sanitizers.md). A crash, a sanitizer report, a timeout or an
# out-of-memory input fails the script; libFuzzer keeps the input in build-fuzz/artifacts/<target>/
# and, once the bug is fixed, it belongs in fuzz/regressions/<target>/.
#   scripts/fuzz.sh [TARGET...]          targets: record job (default: both)
# Environment: SLOSH_FUZZ_SECONDS (per target, default 45), SLOSH_FUZZ_BUILD (default build-fuzz).
# New inputs go to build-fuzz/corpus/<target>/ (kept between local runs); the seed corpus
# fuzz/corpus/<target>/ and the regressions are read, never written.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${SLOSH_FUZZ_SECONDS:-45}"
build="${SLOSH_FUZZ_BUILD:-build-fuzz}"
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(record job)

# Debug with -O1: assertions on (a broken invariant is a crash), still fast enough to fuzz
start=$SECONDS
mkdir -p "$build"
cmake -S . -B "$build" -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
  -DCMAKE_BUILD_TYPE=Debug -DCMAKE_C_FLAGS_DEBUG="-O1 -g" -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" \
  -DSLOSH_FUZZ=ON -DSLOSH_BUILD_TESTS=OFF > "$build/build.log" 2>&1 \
  || { tail -30 "$build/build.log"; exit 1; }
build_targets=()
for t in "${targets[@]}"; do build_targets+=("slosh_fuzz_$t"); done
cmake --build "$build" -j2 --target "${build_targets[@]}" >> "$build/build.log" 2>&1 \
  || { tail -50 "$build/build.log"; exit 1; }
echo "fuzz: built ${build_targets[*]} in $((SECONDS - start)) s (log in $build/build.log)"

# detect_leaks: a leak is a finding too; UBSan reports already abort (-fno-sanitize-recover)
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:abort_on_error=1:handle_abort=1:allocator_may_return_null=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
status=0
for t in "${targets[@]}"; do
  work="$build/corpus/$t"
  artifacts="$build/artifacts/$t"
  mkdir -p "$work" "$artifacts"
  log="$build/fuzz-$t.log"
  start=$SECONDS
  # -timeout: s per input (a few ms is typical); -rss_limit_mb also caps a single allocation
  if "$build/fuzz/slosh_fuzz_$t" "$work" "fuzz/corpus/$t" "fuzz/regressions/$t" \
       -dict="fuzz/$t.dict" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
       -max_len=8192 -use_value_profile=1 -print_final_stats=1 \
       -artifact_prefix="$artifacts/" > "$log" 2>&1; then
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
    cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 || true)
    echo "fuzz: $t ok, $runs inputs in $((SECONDS - start)) s, $cov, corpus $(ls "$work" | wc -l) files (log in $log)"
  else
    status=1
    echo "fuzz: $t FAILED after $((SECONDS - start)) s (log in $log):"
    grep -E 'ERROR|SUMMARY|fuzz check failed|Test unit written|runtime error' "$log" | head -20
    echo "fuzz: reproduce with $build/fuzz/slosh_fuzz_$t <input>; after the fix, keep the input"
    echo "      in fuzz/regressions/$t/"
  fi
done
exit $status
