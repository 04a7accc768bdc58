#!/usr/bin/env bash
# Runs one of the examples against a real sloshd: started on 127.0.0.1 with --port 0 and a fresh
# data directory, its port read from its first stdout line, and always stopped (SIGTERM, wait)
# when this script exits. Registered with ctest by tests/CMakeLists.txt.
#
#   run_examples.sh EXAMPLE SLOSHD CLIENT SOURCE_DIR SHARED_DIR
#
# EXAMPLE: curl (El Centro from SHARED_DIR/data when there, else the synthetic fallback),
# curl_synthetic (always the fallback), screen_tanks, cpp_client. Exit 0 passed, 1 failed,
# 77 skipped (curl or python3 missing).
set -euo pipefail

example="${1:?usage: run_examples.sh EXAMPLE SLOSHD CLIENT SOURCE_DIR SHARED_DIR}"
sloshd="$2"
client="$3"
source_dir="$4"
shared_dir="$5"
examples="$source_dir/examples"
elcentro="$shared_dir/data/ground_motions/I-ELC180.AT2"

for tool in curl python3; do
  command -v "$tool" > /dev/null || { echo "SKIP: $tool is not installed"; exit 77; }
done

tmp="$(mktemp -d "${TMPDIR:-/tmp}/slosh-examples-XXXXXX")"
pid=""

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

# ---- the server

stop_server() {
  [ -n "$pid" ] || return 0
  kill -TERM "$pid" 2> /dev/null || true
  local waited=0
  while kill -0 "$pid" 2> /dev/null && [ "$waited" -lt 300 ]; do
    sleep 0.1
    waited=$((waited + 1))
  done
  if kill -0 "$pid" 2> /dev/null; then
    echo "sloshd did not stop within 30 s of SIGTERM; killing it" >&2
    kill -KILL "$pid" 2> /dev/null || true
  fi
  local status=0
  wait "$pid" 2> /dev/null || status=$?
  [ "$status" -eq 0 ] || echo "note: sloshd exited with status $status" >&2
  pid=""
}

cleanup() {
  local status=$?
  stop_server
  if [ "$status" -ne 0 ] && [ -f "$tmp/sloshd.log" ]; then
    echo "---- sloshd log (last 40 lines)" >&2
    tail -n 40 "$tmp/sloshd.log" >&2
  fi
  rm -rf "$tmp"
  exit "$status"
}
trap cleanup EXIT

# start_server [SLOSHD_ARGS...]: sets SLOSH_URL from the "listening" line
start_server() {
  # the SLOSH_* variables sloshd reads must not leak in from the environment
  env -u SLOSH_HOST -u SLOSH_PORT -u SLOSH_DATA_DIR -u SLOSH_WORKERS \
    "$sloshd" --host 127.0.0.1 --port 0 --data-dir "$tmp/data" "$@" \
    > "$tmp/sloshd.out" 2> "$tmp/sloshd.log" &
  pid=$!
  local line="" tries=0
  local pattern='^sloshd: listening on http://127\.0\.0\.1:([0-9]+)$'
  until [[ "$line" =~ $pattern ]]; do
    kill -0 "$pid" 2> /dev/null || fail "sloshd exited before listening"
    [ "$tries" -lt 300 ] || fail "sloshd did not print its listening line within 30 s"
    sleep 0.1
    tries=$((tries + 1))
    line="$(head -n 1 "$tmp/sloshd.out")"
  done
  export SLOSH_URL="http://127.0.0.1:${BASH_REMATCH[1]}"
  echo "sloshd $pid listening at $SLOSH_URL"
}

# ---- checks

# check_results DIR: DIR/result.h5 is an HDF5 file, DIR/result.csv has the header of job.json's
# probes and one row per output time (0 to 2.5 s every 0.01 s), DIR/result.json succeeded
check_results() {
  local dir="$1"
  python3 - "$dir" << 'EOF' || fail "the results in $dir are wrong"
import csv, json, sys
d = sys.argv[1]
with open(d + "/result.h5", "rb") as f:
    assert f.read(8) == b"\x89HDF\r\n\x1a\n", "result.h5 lacks the HDF5 signature"
rows = list(csv.reader(open(d + "/result.csv")))
assert rows[0] == ["t", "left", "right", "force", "kinetic_energy", "moment_ebp", "moment_ibp",
                   "roof_force"], rows[0]
assert len(rows) == 1 + 251, f"{len(rows) - 1} rows, expected 251 (0 to 2.5 s every 0.01 s)"
for row in rows[1:]:
    assert len(row) == 8 and all(float(v) == float(v) for v in row), row
assert abs(float(rows[-1][0]) - 2.5) < 1e-9, rows[-1]
r = json.load(open(d + "/result.json"))
assert r["status"] == "succeeded" and r["model"] == "sph", (r["status"], r["model"])
assert set(r["peaks"]["probes"]) == {"left", "right"}, r["peaks"]
assert r["effective"]["particles"] == 240, r["effective"]["particles"]
print(f"{d}: HDF5 signature, CSV header and {len(rows) - 1} rows, JSON peaks: ok")
EOF
}

run_curl() {
  local record="$1"
  start_server
  "$examples/curl/elcentro.sh" "$record" "$tmp/out" > "$tmp/curl.txt" 2> "$tmp/curl.err" ||
    { cat "$tmp/curl.err" "$tmp/curl.txt" >&2; fail "examples/curl/elcentro.sh failed"; }
  cat "$tmp/curl.txt"
  check_results "$tmp/out/multipart"
  check_results "$tmp/out/by-id"
  # both submission forms ran the same document on the same record
  python3 - "$tmp/out" "${record:-synthetic.csv}" << 'EOF' || fail "the two forms differ"
import json, os, sys
a = json.load(open(sys.argv[1] + "/multipart/result.json"))
b = json.load(open(sys.argv[1] + "/by-id/result.json"))
assert a["peaks"] == b["peaks"], (a["peaks"], b["peaks"])
for r in (a, b):
    assert r["effective"]["excitation"]["record"] == os.path.basename(sys.argv[2]), r["effective"]["excitation"]
print("multipart and by-id results agree:", a["peaks"]["probes"])
EOF
  grep -q "max |force|" "$tmp/curl.txt" || fail "elcentro.sh printed no peaks"
}

case "$example" in
  curl)
    if [ -f "$elcentro" ]; then
      run_curl "$elcentro"
    else
      echo "note: $elcentro is absent; using the synthetic fallback"
      run_curl ""
    fi
    ;;

  curl_synthetic)
    run_curl ""
    [ -s "$tmp/out/synthetic.csv" ] || fail "no synthetic record was written"
    ;;

  screen_tanks)
    script="$examples/screen_tanks.py"
    help="$(python3 "$script" --help)"
    for option in record --synthetic --lengths --fills --freeboards --breadth --model \
      --particles-x --end --pga --url --out; do
      grep -q -- "$option" <<< "$help" || fail "--help does not explain $option"
    done

    # one worker and a queue of two: a running SPH job plus two queued tanks fill the queue, so
    # the script meets 429 answers and must wait out their Retry-After
    start_server --workers 1 --queue-size 2
    curl -sS -f -o /dev/null -H "Content-Type: application/json" "$SLOSH_URL/v1/jobs" -d '{
      "tank": {"length": 0.4, "height": 0.4, "fill_height": 0.1},
      "excitation": {"record": {"synthetic": {"duration": 3.0}}},
      "numerics": {"particles_x": 30}, "output": {"interval": 0.05}}' ||
      fail "the blocking job was not accepted"
    if [ -f "$elcentro" ]; then
      record=("$elcentro" --pga 0.2457)
    else
      echo "note: $elcentro is absent; using --synthetic"
      record=(--synthetic --end 10)
    fi
    python3 "$script" "${record[@]}" --model linear --lengths 0.4,0.8 --fills 0.1,0.2 \
      --freeboards 0.02,1.0 --breadth 2 --poll 0.2 --out "$tmp/linear.csv" \
      > "$tmp/linear.txt" 2> "$tmp/linear.err" ||
      { cat "$tmp/linear.err" "$tmp/linear.txt" >&2; fail "the linear screening failed"; }
    cat "$tmp/linear.txt"
    grep -q "queue is full (429): retrying in" "$tmp/linear.err" ||
      fail "the screening met no full queue (the 429 path went untested)"
    python3 - "$tmp/linear.csv" "$tmp/linear.json" << 'EOF' || fail "the linear table is wrong"
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 8, f"{len(rows)} rows, expected 2 lengths x 2 fills x 2 freeboards = 8"
assert [int(r["rank"]) for r in rows] == list(range(1, 9))
tanks = set()
for r in rows:
    assert r["status"] == "succeeded" and r["model"] == "linear", r
    peak, fb = float(r["peak_m"]), float(r["freeboard_m"])
    assert abs(float(r["height_m"]) - (float(r["fill_m"]) + fb)) < 1e-9, r
    assert abs(float(r["margin_m"]) - (fb - peak)) < 1e-12, r
    assert r["verdict"] == ("pass" if peak < fb else "fail"), r
    assert r["peak_probe"] in ("left", "right"), r
    assert float(r["base_shear_N"]) > 0, r
    tanks.add((r["length_m"], r["fill_m"], r["freeboard_m"]))
assert len(tanks) == 8, tanks
ratios = [float(r["ratio"]) for r in rows]
assert ratios == sorted(ratios, reverse=True), ratios
# 2 cm of freeboard is overtopped, 1 m is not
assert {r["verdict"] for r in rows if r["freeboard_m"] == "0.02"} == {"fail"}
assert {r["verdict"] for r in rows if r["freeboard_m"] == "1.0"} == {"pass"}
doc = json.load(open(sys.argv[2]))
assert len(doc["tanks"]) == 8 and doc["tanks"][0]["job"] == rows[0]["job"], doc["tanks"][0]
print("linear table: 8 ranked rows, pass/fail consistent with the peaks: ok")
EOF

    # one SPH tank, short and coarse
    python3 "$script" "${record[@]}" --model sph --particles-x 24 --end 1 --lengths 0.4 \
      --fills 0.1 --freeboards 0.3 --out "$tmp/sph.csv" > "$tmp/sph.txt" 2> "$tmp/sph.err" ||
      { cat "$tmp/sph.err" "$tmp/sph.txt" >&2; fail "the SPH screening failed"; }
    cat "$tmp/sph.txt"
    python3 - "$tmp/sph.csv" << 'EOF' || fail "the SPH table is wrong"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 1, rows
r = rows[0]
assert r["model"] == "sph" and r["status"] == "succeeded", r
assert 0 < float(r["peak_m"]) < 0.3 and r["verdict"] == "pass", r
print("SPH table: ok")
EOF

    # a job over a limit: the server's message and field are printed, the exit status is 1
    status=0
    python3 "$script" --synthetic --model sph --particles-x 5000 --end 1 --out "$tmp/bad.csv" \
      -q > /dev/null 2> "$tmp/bad.err" || status=$?
    [ "$status" -eq 1 ] || fail "a rejected job gave exit status $status, expected 1"
    grep -q "HTTP 422 invalid_field (field numerics.particles_x)" "$tmp/bad.err" ||
      { cat "$tmp/bad.err" >&2; fail "the rejection does not name the field"; }
    grep -q "max_particles" "$tmp/bad.err" || fail "the rejection does not name the limit"
    ;;

  cpp_client)
    start_server
    if [ -f "$elcentro" ]; then
      args=(--record "$elcentro")
    else
      echo "note: $elcentro is absent; using the synthetic record"
      args=()
    fi
    for model in sph linear; do
      "$client" "${args[@]}" --model "$model" --particles-x 24 --end 1.5 --poll 0.2 \
        > "$tmp/$model.txt" 2> "$tmp/$model.err" ||
        { cat "$tmp/$model.err" "$tmp/$model.txt" >&2; fail "the C++ client failed ($model)"; }
      cat "$tmp/$model.txt"
      grep -q "^status succeeded, model $model" "$tmp/$model.txt" || fail "no success ($model)"
      grep -Eq "^  probe left +max [+-][0-9.]+ m" "$tmp/$model.txt" || fail "no left peak ($model)"
      grep -Eq "^  probe right +max [+-][0-9.]+ m" "$tmp/$model.txt" || fail "no right peak ($model)"
      grep -q "max |force|" "$tmp/$model.txt" || fail "no force peak ($model)"
      grep -q "succeeded" "$tmp/$model.err" || fail "no progress lines ($model)"
    done
    status=0
    "$client" --synthetic-typo 1 > /dev/null 2>&1 || status=$?
    [ "$status" -eq 2 ] || fail "a bad option gave exit status $status, expected 2"
    status=0
    "$client" --particles-x 5000 > /dev/null 2> "$tmp/bad.err" || status=$?
    [ "$status" -eq 1 ] || fail "a rejected job gave exit status $status, expected 1"
    grep -q "(field numerics.particles_x)" "$tmp/bad.err" ||
      { cat "$tmp/bad.err" >&2; fail "the rejection does not name the field"; }
    ;;

  *)
    fail "unknown example '$example'"
    ;;
esac
echo "PASS: $example"
