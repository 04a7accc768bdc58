#!/usr/bin/env bash
# Submits a job document as JSON whose excitation.record is {"id": RECORD_ID}, a record uploaded
# before (upload_record.sh); prints the job's id.
#
#   examples/curl/submit_json.sh RECORD_ID [JOB.json]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
# shellcheck source=common.sh
. "$here/common.sh"
record_id="${1:?usage: submit_json.sh RECORD_ID [JOB.json]}"
job="${2:-$here/job.json}"
answer="$(mktemp)"
trap 'rm -f "$answer"' EXIT

# the document of JOB.json with excitation.record replaced by {"id": RECORD_ID}
python3 -c '
import json, sys
job = json.load(open(sys.argv[1]))
job.setdefault("excitation", {})["record"] = {"id": sys.argv[2]}
print(json.dumps(job))
' "$job" "$record_id" |
  slosh_request 202 "$answer" -H "Content-Type: application/json" --data-binary @- "$SLOSH_URL/v1/jobs"
json_field "$answer" id
