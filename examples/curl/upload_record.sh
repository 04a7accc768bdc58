#!/usr/bin/env bash
# Uploads an earthquake record (PEER AT2 or CSV) once, so that many jobs can use it; prints the
# record's id on stdout and its summary (npts, dt, duration, PGA) on stderr.
#
#   examples/curl/upload_record.sh RECORD_FILE
set -euo pipefail
# shellcheck source=common.sh
. "$(dirname "$0")/common.sh"
record="${1:?usage: upload_record.sh RECORD_FILE}"
answer="$(mktemp)"
trap 'rm -f "$answer"' EXIT

# multipart with a "file" part: the file name becomes the record's name; the format is detected
slosh_request 201 "$answer" -F "file=@$record" "$SLOSH_URL/v1/records"
python3 -c '
import json, sys
r = json.load(open(sys.argv[1]))
print("record {id}: {name} ({format}), {npts} samples, dt {dt} s, {duration:.2f} s, "
      "PGA {pga_g:.4f} g at {pga_time:.2f} s".format(**r), file=sys.stderr)
' "$answer"
json_field "$answer" id
