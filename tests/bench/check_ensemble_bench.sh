#!/usr/bin/env bash
# bench_ensemble --smoke (seconds) on the sine case: it runs, writes its figures, the statistics
# of the subset are those of the first members, and the output interval changes nothing.
#   check_ensemble_bench.sh BENCH_ENSEMBLE
set -euo pipefail
bench=$1
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$bench" --smoke --case sine --json "$out/spread.json" > "$out/table.txt"
grep -q "4 members" "$out/table.txt" || { echo "no 4-member row"; cat "$out/table.txt"; exit 1; }
python3 - "$out/spread.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
def fail(why):
    print("check_ensemble_bench:", why); sys.exit(1)
if d["members"] != 4 or d["subset"] != 2 or d["succeeded"] != 4:
    fail(f"members {d['members']} subset {d['subset']} succeeded {d['succeeded']}")
for n in ("2", "4"):
    for q in ("left", "right", "force"):
        s = d["ensembles"][n][q]
        if not (s["min"] <= s["mean"] <= s["max"] and s["sd"] >= 0 and s["min"] <= s["p84"] <= s["max"]):
            fail(f"inconsistent statistics {n} {q}: {s}")
if len(d["resolutions"]) != 2:
    fail(f"resolutions {d['resolutions']}")
m0 = d["member0"]
if not d["intervals"]:
    fail("no output interval compared")
for row in d["intervals"]:
    # the interval does not change the run (member 0 is the 0.01 s run): the max |base shear| is
    # taken over every step, so not one bit; the elevation peaks are taken at the samples, of
    # which a coarser interval has a subset, so they can only be lower
    if row["force"] != m0["force"]:
        fail(f"interval {row['interval']}: force {row['force']} differs from member 0's {m0['force']}")
    for q in ("left", "right"):
        if row[q] > m0[q]:
            fail(f"interval {row['interval']}: {q} {row[q]} above member 0's {m0[q]}")
print("bench_ensemble smoke: ok")
PY
