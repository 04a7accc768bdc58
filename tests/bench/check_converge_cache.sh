#!/usr/bin/env bash
# bench_converge --cache: a study that is run again reads its levels from the cache instead of
# running them, and writes the same figures bit for bit; a cached level of other numerics (here
# another ladder's finest level, which has fewer members, under the same file name) is not used.
#
#   check_converge_cache.sh BENCH_CONVERGE WORK_DIR
set -euo pipefail
bench="${1:?usage: check_converge_cache.sh BENCH_CONVERGE WORK_DIR}"
work="$2"
rm -rf "$work"
mkdir -p "$work"

"$bench" --smoke --cache "$work/levels" --json "$work/first.json" 2> "$work/first.err" > /dev/null
[ "$(ls "$work/levels" | wc -l)" -eq 3 ] || { echo "FAIL: not one cache file per level"; exit 1; }
if grep -q "read from" "$work/first.err"; then echo "FAIL: an empty cache was read"; exit 1; fi

"$bench" --smoke --cache "$work/levels" --json "$work/second.json" 2> "$work/second.err" > /dev/null
[ "$(grep -c "read from" "$work/second.err")" -eq 3 ] ||
  { echo "FAIL: the second run did not read its 3 levels:"; cat "$work/second.err"; exit 1; }
cmp "$work/first.json" "$work/second.json" ||
  { echo "FAIL: the figures from the cache differ from those of the run"; exit 1; }

# a file under a level's name whose key (numerics, excitation) differs is run again
f="$(ls "$work"/levels/*16x*)"
python3 - "$f" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
d["key"]["numerics"]["beta"] = 4.0
json.dump(d, open(sys.argv[1], "w"))
PY
"$bench" --smoke --cache "$work/levels" --json "$work/third.json" 2> "$work/third.err" > /dev/null
grep -q "holds other numerics" "$work/third.err" ||
  { echo "FAIL: a level of other numerics was used:"; cat "$work/third.err"; exit 1; }
python3 - "$work/first.json" "$work/third.json" <<'PY' ||
import json, sys
def figures(d):  # everything but the wall times, which a run again changes
    if isinstance(d, dict):
        return {k: figures(v) for k, v in d.items() if k != "wall_seconds"}
    return [figures(v) for v in d] if isinstance(d, list) else d
a, b = (figures(json.load(open(p))) for p in sys.argv[1:])
sys.exit(0 if a == b else 1)
PY
  { echo "FAIL: the level run again gives other figures"; exit 1; }
echo "PASS: levels read from the cache, figures identical, a level of other numerics run again"
