# shellcheck shell=bash
# Shared by the curl examples (sourced, not run): the base URL, one request helper that checks the
# HTTP status and prints the server's error, and a JSON field reader (python3, standard library).
#
#   SLOSH_URL            base URL of sloshd (default http://127.0.0.1:8080)
#   SLOSH_POLL_INTERVAL  s between polls of a running job (default 0.5)
#   SLOSH_WAIT_TIMEOUT   s to wait for a job before giving up (default 600)

SLOSH_URL="${SLOSH_URL:-http://127.0.0.1:8080}"
SLOSH_URL="${SLOSH_URL%/}"

# json_field FILE PATH: prints the value at PATH ("id", "error.message", "peaks.force.max_abs");
# strings as they are, null as an empty line, objects and lists as JSON.
json_field() {
  python3 -c '
import json, sys
value = json.load(open(sys.argv[1]))
for key in sys.argv[2].split("."):
    value = value[int(key)] if isinstance(value, list) else value.get(key)
    if value is None:
        break
print("" if value is None else value if isinstance(value, str) else json.dumps(value))
' "$1" "$2"
}

# slosh_request EXPECTED_STATUS OUTFILE CURL_ARGS...: runs curl with the body saved to OUTFILE;
# returns 0 when the answer has EXPECTED_STATUS, otherwise prints the status and the server's
# {"error": {"code", "message", "field"}} to stderr and returns 1.
slosh_request() {
  local expected="$1" out="$2" status
  shift 2
  if ! status="$(curl -sS -o "$out" -w '%{http_code}' "$@")"; then
    echo "error: no answer from $SLOSH_URL (is sloshd running? set SLOSH_URL)" >&2
    return 1
  fi
  if [ "$status" != "$expected" ]; then
    python3 -c '
import json, sys
status, path = sys.argv[1], sys.argv[2]
try:
    error = json.load(open(path))["error"]
    where = " (field {})".format(error["field"]) if error.get("field") else ""
    print("error: HTTP {} {}{}: {}".format(status, error["code"], where, error["message"]),
          file=sys.stderr)
except (ValueError, KeyError, TypeError):
    print("error: HTTP {}: {}".format(status, open(path, errors="replace").read(500)),
          file=sys.stderr)
' "$status" "$out"
    return 1
  fi
}
