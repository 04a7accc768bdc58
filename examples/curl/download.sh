#!/usr/bin/env bash
# Downloads the results of a finished job: OUTDIR/result.h5 (the engine's HDF5 file),
# OUTDIR/result.csv (t, probe elevations, force, kinetic energy) and OUTDIR/result.json (thinned
# to every 10th sample), and prints the peaks.
#
#   examples/curl/download.sh JOB_ID [OUTDIR]     (OUTDIR default: .)
set -euo pipefail
# shellcheck source=common.sh
. "$(dirname "$0")/common.sh"
id="${1:?usage: download.sh JOB_ID [OUTDIR]}"
out="${2:-.}"
mkdir -p "$out"

# each file is written under a temporary name and renamed once complete (an error answer is
# printed, not left behind as a result file)
fetch() {
  slosh_request 200 "$out/$1.part" "$SLOSH_URL/v1/jobs/$id/$2" || { rm -f "$out/$1.part"; return 1; }
  mv "$out/$1.part" "$out/$1"
}
fetch result.h5 result.h5
fetch result.csv result.csv
fetch result.json "result?every=10"
python3 -c '
import json, sys
r = json.load(open(sys.argv[1]))
print("job {}: {}".format(r["job"], r["status"]) + (" ({})".format(r["reason"]) if r["reason"] else ""))
num = lambda v, spec: "null" if v is None else format(v, spec)  # non-finite values are null
for name, p in r["peaks"]["probes"].items():
    print("  {:8s} max {} m at {} s, min {} m at {} s".format(name, num(p["max"], "+.4f"),
          num(p["t_max"], ".2f"), num(p["min"], "+.4f"), num(p["t_min"], ".2f")))
f = r["peaks"]["force"]
print("  max |force| {} N/m at {} s".format(num(f["max_abs"], ".2f"), num(f["t"], ".2f")))
' "$out/result.json"
echo "wrote $out/result.h5 $out/result.csv $out/result.json" >&2
