#!/usr/bin/env bash
# bench_paper runs end to end (0.3 s of the record, the fast preset, one and two threads, this
# build against itself as the baseline) and prints what docs/performance.md reads off it: the
# cache-line round trips before and after, the core clock, and one succeeded row per build and thread count
# with finite figures. Timing itself is not tested.
set -euo pipefail
bench=$1
shared=$2
record="$shared/data/ground_motions/I-ELC180.AT2"
[ -f "$record" ] || { echo "no $record"; exit 77; }
out=$("$bench" --record "$record" --duration 0.3 --repeat 1 --threads 1,2 --presets fast \
      --baseline "$(dirname "$bench")/../cli/slosh")
echo "$out"
for when in before after; do
  echo "$out" | grep -Eq "^# cache-line round trip between two threads, $when: [0-9]+ ns$" ||
    { echo "FAIL: no round trip $when"; exit 1; }
done
echo "$out" | grep -Eq "^# core clock: [0-9]+\.[0-9]+ GHz \(a chain of dependent additions\)$" ||
  { echo "FAIL: no core clock"; exit 1; }
for build in this baseline; do
  for threads in 1 2; do
    row=$(echo "$out" | awk -v b="$build" -v t="$threads" '$1 == "fast" && $2 == b && $3 == t')
    [ -n "$row" ] || { echo "FAIL: no row for $build at $threads thread(s)"; exit 1; }
    echo "$row" | awk '{ if ($NF != "succeeded" || !($5 > 0) || !($6 > 0) || !($9 > 0)) exit 1 }' ||
      { echo "FAIL: row $row"; exit 1; }
  done
done
echo "bench_paper: ok"
