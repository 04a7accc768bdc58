#!/usr/bin/env bash
# bench_validate's exit status follows its claims (bench/validate.cpp): the Faltinsen case at 12
# and 24 particles across holds them (exit 0); the same runs listed finest first claim that the
# difference from the converged potential-flow solution shrinks from 24 to 12 across, which it
# does not (exit 3, the claim named on stderr). Then the figures docs/accuracy.md quotes for
# the --quick run are that run's.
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
# the figures docs/accuracy.md quotes for `bench_validate faltinsen --quick` (30 and 40 across):
# the relative RMS error against the data and the RMS difference from the potential-flow
# reference, and that reference's own uncertainty, as printed to three decimals
docs="$(dirname "$0")/../../docs/accuracy.md"
"$bench" faltinsen --quick --out "$out" > "$out/quick.log" 2>&1
code=$?
[ "$code" -eq 0 ] || { echo "faltinsen --quick exited $code"; cat "$out/quick.log"; exit 1; }
figures=$(python3 - "$out/quick.log" <<'PY'
import re, sys
log = open(sys.argv[1]).read()
data = {m.group(1): float(m.group(2)) for m in re.finditer(r"^(nx\d+)\s+\d+\s+\d+\s+\S+\s+\S+\s+\S+\s+(\S+)", log, re.M)}
model = {m.group(1): float(m.group(2)) for m in re.finditer(r"^# (nx\d+) against the reference model \S+: RMS difference (\S+)", log, re.M)}
own = float(re.search(r"its own uncertainty, the RMS difference of \S+ from it: (\S+)", log).group(1))
print(f"{data['nx30']:.3f} {data['nx40']:.3f} {model['nx30']:.3f} {model['nx40']:.3f} {own:.3f}")
PY
) || { echo "cannot read the quick run's figures"; cat "$out/quick.log"; exit 1; }
read -r d30 d40 m30 m40 own <<< "$figures"
text=$(tr '\n' ' ' < "$docs" | tr -s ' ')
for quoted in "$d30 of the measured RMS at 30 across and $d40 at 40" "potential-flow solution $m30 and $m40 of its RMS" "uncertainty is $own"; do
  grep -qF "$quoted" <<< "$text" || { echo "docs/accuracy.md does not say: $quoted"; exit 1; }
done
echo "bench_validate claims: ok"
