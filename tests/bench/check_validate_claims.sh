#!/usr/bin/env bash
# bench_validate's exit status follows its claims (bench/validate.cpp): the Faltinsen case at 12
# and 24 particles across holds them (exit 0); the same runs listed finest first claim that the
# difference from the converged potential-flow solution shrinks from 24 to 12 across, which it
# does not (exit 3, the claim named on stderr).
set -uo pipefail
bench="$1"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
"$bench" faltinsen --quick --nx 12,24 --out "$out" > "$out/ok.log" 2>&1
code=$?
if [ "$code" -eq 1 ] && grep -q "cannot\|missing\|No such" "$out/ok.log"; then
  echo "skipped: the reference data is absent"; cat "$out/ok.log"; exit 77
fi
[ "$code" -eq 0 ] || { echo "expected exit 0 for 12,24, got $code"; cat "$out/ok.log"; exit 1; }
grep -q "# claim: faltinsen2000: RMS difference from the reference model potential80x20 shrinks with resolution .*: ok" "$out/ok.log" \
  || { echo "no convergence claim printed"; cat "$out/ok.log"; exit 1; }
"$bench" faltinsen --quick --nx 24,12 --out "$out" > "$out/bad.log" 2>&1
code=$?
[ "$code" -eq 3 ] || { echo "expected exit 3 for 24,12, got $code"; cat "$out/bad.log"; exit 1; }
grep -q "claim(s) failed" "$out/bad.log" || { echo "the failed claim is not named"; exit 1; }
echo "bench_validate claims: ok"
