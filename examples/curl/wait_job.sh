#!/usr/bin/env bash
# Polls GET /v1/jobs/JOB_ID until the job has finished, printing its progress on stderr.
# Exit status: 0 succeeded, 1 failed, cancelled, timed out or unreachable, 3 diverged (the partial
# results can still be downloaded).
#
#   examples/curl/wait_job.sh JOB_ID
set -euo pipefail
# shellcheck source=common.sh
. "$(dirname "$0")/common.sh"
id="${1:?usage: wait_job.sh JOB_ID}"
interval="${SLOSH_POLL_INTERVAL:-0.5}"
timeout="${SLOSH_WAIT_TIMEOUT:-600}"
answer="$(mktemp)"
trap 'rm -f "$answer"' EXIT

start=$SECONDS
while :; do
  slosh_request 200 "$answer" "$SLOSH_URL/v1/jobs/$id"
  # one line: the status, then what to show
  line="$(python3 -c '
import json, sys
j = json.load(open(sys.argv[1]))
status = j["status"]
text = ""
if status == "running":
    text = "{:5.1f} %, t = {:.2f} s, {:.0f} steps/s, ETA {:.0f} s".format(
        100 * (j.get("progress") or 0), j.get("sim_time") or 0,
        j.get("steps_per_second") or 0, j.get("eta_seconds") or 0)
elif status == "diverged":
    text = j.get("reason") or ""
elif status == "failed":
    text = j.get("error") or ""
print(status, text)
' "$answer")"
  status="${line%% *}"
  echo "job $id: $line" >&2
  case "$status" in
    succeeded) exit 0 ;;
    diverged) exit 3 ;;
    failed | cancelled) exit 1 ;;
  esac
  if [ $((SECONDS - start)) -ge "$timeout" ]; then
    echo "error: job $id still $status after $timeout s (SLOSH_WAIT_TIMEOUT)" >&2
    exit 1
  fi
  sleep "$interval"
done
