#!/usr/bin/env bash
# Builds the test suite with sanitizers in build dirs of their own and runs it
# (docs/fuzzing-and-sanitizers.md):
#   asan  build-asan, GCC, AddressSanitizer + LeakSanitizer + UndefinedBehaviorSanitizer: the
#         core, io and api unit tests, the server integration tests (they start the real
#         sloshd, built the same way) and the fuzz corpus replays; the slow physics-accuracy
#         tests are left out (SLOSH_ASAN_SKIP below, and why there).
#   tsan  build-tsan, GCC, ThreadSanitizer: the server tests (tests/server), sloshd built with
#         TSan too.
#   scripts/sanitize.sh [asan|tsan]...   (default: both)
# Every report fails the run: halt_on_error, UBSan without recovery, leaks checked at exit.
set -euo pipefail
cd "$(dirname "$0")/.."
stages=("$@")
[ ${#stages[@]} -gt 0 ] || stages=(asan tsan)

# Long physics runs that check accuracy, not memory or threading; the code they run is covered
# by the shorter SPH tests that stay in (symmetry, mass, step properties, violent scenes).
# Under ASan they take about 4x their normal time (a minute and a half each for the
# first two) and would double the stage.
SLOSH_ASAN_SKIP="${SLOSH_ASAN_SKIP:-SphResolutions/SphFreeDecay.*:SphHarmonic.*:SphVariants/SphRest.*:SphElCentro.*}"

# -Og: about half the compile time of -O1 (the test files with GoogleTest, httplib and
# nlohmann-json dominate the build) and still fast enough to run the physics; -g1: line tables
# for the reports. Debug keeps assert() on. GCC 12's -Wmaybe-uninitialized gives false
# positives under ASan (std::regex, std::function), so that warning alone is not an error there.
common=(-DCMAKE_BUILD_TYPE=Debug -DCMAKE_C_FLAGS_DEBUG="-Og -g1" -DCMAKE_CXX_FLAGS_DEBUG="-Og -g1")

configure() {  # dir, sanitizer flags
  local dir=$1 flags=$2
  mkdir -p "$dir"
  cmake -S . -B "$dir" "${common[@]}" -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_C_FLAGS="$flags" \
    -DCMAKE_EXE_LINKER_FLAGS="$flags" > "$dir/build.log" 2>&1 \
    || { tail -30 "$dir/build.log"; exit 1; }
}

build() {  # dir, targets...
  local dir=$1
  shift
  cmake --build "$dir" -j2 --target "$@" >> "$dir/build.log" 2>&1 \
    || { grep -E "error|Error" "$dir/build.log" | head -30; exit 1; }
}

# Runs a GoogleTest binary as two shards side by side (the machine's two cores); every shard
# must pass. Output goes to a log per shard, shown when a shard fails.
run_gtest() {  # log prefix, binary, extra gtest args...
  local prefix=$1 bin=$2
  shift 2
  local pids=() status=0
  for shard in 0 1; do
    GTEST_TOTAL_SHARDS=2 GTEST_SHARD_INDEX=$shard "$bin" "$@" > "$prefix.$shard.log" 2>&1 &
    pids+=($!)
  done
  for shard in 0 1; do
    if ! wait "${pids[$shard]}"; then
      status=1
      echo "sanitize: $(basename "$bin") shard $shard FAILED (log in $prefix.$shard.log):"
      grep -E "FAILED|ERROR|SUMMARY|runtime error|WARNING: ThreadSanitizer" "$prefix.$shard.log" \
        | head -20
    fi
  done
  if [ $status -eq 0 ]; then
    echo "sanitize:   $(basename "$bin"): $(grep -ho '[0-9]* tests\? from [0-9]* test suites\? ran' \
      "$prefix".*.log | awk '{n += $1} END {print n}') tests passed"
  fi
  return $status
}

# Reports go to files (<dir>/reports/<tool>.<pid>), so that those of the sloshd children the
# server tests start are seen too, not only those of the test process.
check_reports() {  # dir
  local files
  files=$(ls "$1"/reports/* 2>/dev/null || true)
  [ -z "$files" ] && return 0
  echo "sanitize: sanitizer reports in $1/reports:"
  for f in $files; do head -40 "$f"; done
  return 1
}

status=0
for stage in "${stages[@]}"; do
  start=$SECONDS
  case "$stage" in
    asan)
      dir=build-asan
      configure $dir "-fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all -fno-omit-frame-pointer -Wno-error=maybe-uninitialized"
      build $dir slosh_core_tests slosh_io_tests slosh_api_tests slosh_server_tests sloshd \
        slosh_fuzz_replay_record slosh_fuzz_replay_job
      echo "sanitize: asan built in $((SECONDS - start)) s (log in $dir/build.log)"
      run_start=$SECONDS
      rm -rf $dir/reports && mkdir -p $dir/reports
      export ASAN_OPTIONS="log_path=$PWD/$dir/reports/asan:halt_on_error=1:detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=1:strict_string_checks=1:check_initialization_order=1"
      export UBSAN_OPTIONS="log_path=$PWD/$dir/reports/ubsan:halt_on_error=1:print_stacktrace=1"
      for t in core io api server; do
        run_gtest "$dir/sanitize-$t" "$dir/tests/slosh_${t}_tests" \
          --gtest_filter="-$SLOSH_ASAN_SKIP" || status=1
      done
      for t in record job; do
        "$dir/tests/slosh_fuzz_replay_$t" "fuzz/corpus/$t" "fuzz/regressions/$t" \
          > "$dir/sanitize-replay-$t.log" 2>&1 \
          && echo "sanitize:   $(tail -1 "$dir/sanitize-replay-$t.log")" \
          || { status=1; echo "sanitize: replay $t FAILED (log in $dir/sanitize-replay-$t.log)"; }
      done
      unset ASAN_OPTIONS UBSAN_OPTIONS
      check_reports $dir || status=1
      echo "sanitize: asan tests ran in $((SECONDS - run_start)) s"
      ;;
    tsan)
      dir=build-tsan
      configure $dir "-fsanitize=thread -fno-omit-frame-pointer"
      build $dir slosh_server_tests sloshd slosh_core_tests
      echo "sanitize: tsan built in $((SECONDS - start)) s (log in $dir/build.log)"
      run_start=$SECONDS
      rm -rf $dir/reports && mkdir -p $dir/reports
      # second_deadlock_stack: both stacks of a lock-order report
      export TSAN_OPTIONS="log_path=$PWD/$dir/reports/tsan:halt_on_error=1:second_deadlock_stack=1"
      run_gtest "$dir/sanitize-server" "$dir/tests/slosh_server_tests" || status=1
      # the engine's second thread (each chunk's share of a step on a thread of its own)
      run_gtest "$dir/sanitize-core-threads" "$dir/tests/slosh_core_tests" \
        --gtest_filter='SphStep.RunIsDeterministicForAnyThreadCount:SphStep.VariableStep*:SphStep.CopiedState*:SphStep.Divergence*' || status=1
      unset TSAN_OPTIONS
      check_reports $dir || status=1
      echo "sanitize: tsan tests ran in $((SECONDS - run_start)) s"
      ;;
    *)
      echo "sanitize: unknown stage $stage (asan, tsan)" >&2
      exit 2
      ;;
  esac
done
exit $status
