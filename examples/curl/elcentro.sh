#!/usr/bin/env bash
# The whole story with curl: upload the El Centro record, submit job.json with it twice (one
# multipart request; then JSON referring to the uploaded record by id), wait for both, download
# the HDF5 and CSV results.
#
#   examples/curl/elcentro.sh [RECORD_FILE] [OUTDIR]
#
# RECORD_FILE: e.g. ../shared/data/ground_motions/I-ELC180.AT2; without it a small synthetic CSV
# record is written to OUTDIR and used, so the example runs anywhere. OUTDIR default: ./out/curl.
# SLOSH_URL: the server (default http://127.0.0.1:8080).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
record="${1:-}"
out="${2:-out/curl}"
mkdir -p "$out"

if [ -z "$record" ]; then
  # 4 s at 100 Hz, in g: two sinusoids off the tank's first sloshing mode (1.1 Hz), ramped up
  record="$out/synthetic.csv"
  awk 'BEGIN {
    pi = 3.14159265358979; print "time,accel"
    for (k = 0; k <= 400; k++) {
      t = k * 0.01; ramp = (t < 1.0) ? t : 1.0
      printf "%.2f,%.6f\n", t, ramp * (0.15 * sin(2 * pi * 2.3 * t) + 0.08 * sin(2 * pi * 4.1 * t))
    }
  }' > "$record"
  echo "no record given: using the synthetic record $record" >&2
fi

echo "== 1. multipart: job.json and the record in one request" >&2
job1="$("$here/submit_multipart.sh" "$record" "$here/job.json")"
echo "job $job1 queued" >&2

echo "== 2. upload the record once, then submit JSON that refers to it by id" >&2
record_id="$("$here/upload_record.sh" "$record")"
job2="$("$here/submit_json.sh" "$record_id" "$here/job.json")"
echo "job $job2 queued" >&2

echo "== 3. wait for both" >&2
"$here/wait_job.sh" "$job1"
"$here/wait_job.sh" "$job2"

echo "== 4. download the results" >&2
"$here/download.sh" "$job1" "$out/multipart"
"$here/download.sh" "$job2" "$out/by-id"
