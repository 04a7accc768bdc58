#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite (README.md, second command):
# the normal suite, then the same tests under sanitizers (scripts/sanitize.sh) and a bounded run
# of each fuzz target (scripts/fuzz.sh, SLOSH_FUZZ_SECONDS per target, 30 here); see
# docs/fuzzing-and-sanitizers.md. Prints the time of each stage at the end.
set -euo pipefail
cd "$(dirname "$0")/.."
times=()
stage() {  # name, command...
  local name=$1 start=$SECONDS
  shift
  "$@"
  times+=("$name $((SECONDS - start)) s")
}
suite() { (cd build && ctest --output-on-failure -j"$(nproc)" --timeout 900 -LE long); }

stage install-deps bash scripts/install-deps.sh --test
stage build bash scripts/build.sh
stage ctest suite
stage sanitizers bash scripts/sanitize.sh
stage fuzz env SLOSH_FUZZ_SECONDS="${SLOSH_FUZZ_SECONDS:-30}" bash scripts/fuzz.sh
echo "test: all stages passed; times: ${times[*]/%/;}"
