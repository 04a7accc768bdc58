#!/usr/bin/env bash
# Submits a job and its record in one multipart request (the record is stored as a record of its
# own and the job refers to it); prints the job's id.
#
#   examples/curl/submit_multipart.sh RECORD_FILE [JOB.json]
#
# The job document's excitation.record may give only format, dt, units and name (here: {}).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
# shellcheck source=common.sh
. "$here/common.sh"
record="${1:?usage: submit_multipart.sh RECORD_FILE [JOB.json]}"
job="${2:-$here/job.json}"
answer="$(mktemp)"
trap 'rm -f "$answer"' EXIT

slosh_request 202 "$answer" -F "job=@$job" -F "record=@$record" "$SLOSH_URL/v1/jobs"
json_field "$answer" id
