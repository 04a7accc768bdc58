#!/usr/bin/env bash
# The Slurm routes end to end on a single-node cluster started here: MUNGE with a generated key
# and slurmctld + slurmd from tests/slurm/slurm.conf.in, everything (key, sockets, state, spool,
# pid and log files) under one temporary directory, on free ports that are not Slurm's defaults.
# tests/slurm/check_routes.py then runs a 4-task campaign locally (slosh campaign run), as a
# Slurm job array (slosh campaign slurm), through sloshd --executor slurm and through sloshd
# --executor local, and checks the tables and that all four give the same results bit for bit.
# The daemons started here are stopped by their pid files when the script exits, pass or fail.
# Registered with ctest by tests/CMakeLists.txt (label slurm).
#
#   run_slurm_test.sh SLOSH SLOSHD SOURCE_DIR
#
# Exit 0 passed, 1 failed, 77 skipped (a package is not installed, or not root: slurmd needs it).
set -euo pipefail

slosh="${1:?usage: run_slurm_test.sh SLOSH SLOSHD SOURCE_DIR}"
sloshd="$2"
source_dir="$3"

for tool in munged slurmctld slurmd sbatch squeue scancel sinfo python3; do
  command -v "$tool" > /dev/null ||
    { echo "SKIP: $tool is not installed (scripts/install-deps.sh --test installs slurm-wlm and munge)"; exit 77; }
done
[ "$(id -u)" -eq 0 ] || { echo "SKIP: slurmd must run as root for this test"; exit 77; }

# kill_by_pidfile PIDFILE: SIGKILL to the pid a daemon wrote, if it still runs
kill_by_pidfile() {
  local pid
  [ -s "$1" ] || return 0
  pid="$(cat "$1")"
  kill -0 "$pid" 2> /dev/null && kill -KILL "$pid" 2> /dev/null
  return 0
}

# A run that was killed outright (SIGKILL, as ctest does on its timeout) cannot stop its daemons,
# which detach from it: slurmd then keeps its port and its spool and the next run cannot start.
# Each run writes its own pid to owner.pid; a directory whose owner is gone is such a leftover.
for stale in "${TMPDIR:-/tmp}"/slosh-slurm-*; do
  [ -d "$stale" ] || continue
  owner="$(cat "$stale/owner.pid" 2> /dev/null || true)"
  if [ -n "$owner" ] && kill -0 "$owner" 2> /dev/null; then continue; fi
  echo "stopping the daemons left by an earlier run in $stale"
  for daemon in slurmd slurmctld munged; do kill_by_pidfile "$stale/$daemon.pid"; done
  rm -rf "$stale"
done

tmp="$(mktemp -d "${TMPDIR:-/tmp}/slosh-slurm-XXXXXX")"
echo $$ > "$tmp/owner.pid"
# munged wants the socket's directories searchable by everyone and the key private
chmod 755 "$tmp"
mkdir -m 700 "$tmp/munge"
mkdir -m 755 "$tmp/run" "$tmp/state" "$tmp/spool" "$tmp/work"

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

# stop_daemon NAME PIDFILE: SIGTERM, up to 15 s, then SIGKILL
stop_daemon() {
  local name="$1" pidfile="$2" pid waited=0
  [ -s "$pidfile" ] || return 0
  pid="$(cat "$pidfile")"
  kill -0 "$pid" 2> /dev/null || return 0
  kill -TERM "$pid" 2> /dev/null || true
  while kill -0 "$pid" 2> /dev/null && [ "$waited" -lt 150 ]; do
    sleep 0.1
    waited=$((waited + 1))
  done
  if kill -0 "$pid" 2> /dev/null; then
    echo "$name ($pid) did not stop within 15 s of SIGTERM; killing it" >&2
    kill -KILL "$pid" 2> /dev/null || true
  fi
}

cleanup() {
  local status=$?
  stop_daemon slurmd "$tmp/slurmd.pid"
  stop_daemon slurmctld "$tmp/slurmctld.pid"
  stop_daemon munged "$tmp/munged.pid"
  if [ "$status" -ne 0 ]; then
    for log in munged.log slurmctld.log slurmd.log; do
      [ -f "$tmp/$log" ] && { echo "---- $log (last 25 lines)" >&2; tail -n 25 "$tmp/$log" >&2; }
    done
  fi
  rm -rf "$tmp"
  exit "$status"
}
trap cleanup EXIT
trap 'exit 1' INT TERM

started=$(date +%s)

# ---- MUNGE
dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$tmp/munge/munge.key"
munged --key-file="$tmp/munge/munge.key" --socket="$tmp/run/munge.socket" \
  --pid-file="$tmp/munged.pid" --log-file="$tmp/munged.log" --seed-file="$tmp/munge/seed" ||
  fail "munged did not start"

# ---- Slurm: two free ports, the configuration, the daemons
host="$(hostname -s)"
cpus="$(nproc)"
export SLURM_CONF="$tmp/slurm.conf"

# start_slurm: two free ports, the configuration, the controller; false when it did not come up.
# The ports are free when probed but another process may take one before slurmctld binds it:
# then slurmctld logs "Address already in use" and exits, and the caller tries again on new
# ports.
start_slurm() {
  local waited=0
  # a failed attempt's log is kept beside, so that "fatal" below is this attempt's
  [ -f "$tmp/slurmctld.log" ] && mv "$tmp/slurmctld.log" "$tmp/slurmctld.log.$attempt"
  # below the kernel's ephemeral range, which the parallel tests' port-0 servers and every
  # client connection (scontrol's among them) draw from, so that none of them takes these
  read -r ctld_port slurmd_port < <(python3 -c '
import random, socket
low = int(open("/proc/sys/net/ipv4/ip_local_port_range").read().split()[0])
ports = []
while len(ports) < 2:
    port = random.randrange(10000, max(low, 20000))
    with socket.socket() as s:
        try:
            s.bind(("127.0.0.1", port))
        except OSError:
            continue
    if port not in ports:
        ports.append(port)
print(*ports)')
  sed -e "s|@HOST@|$host|g" -e "s|@CTLD_PORT@|$ctld_port|g" -e "s|@SLURMD_PORT@|$slurmd_port|g" \
    -e "s|@MUNGE_SOCKET@|$tmp/run/munge.socket|g" -e "s|@DIR@|$tmp|g" -e "s|@CPUS@|$cpus|g" \
    -e "s|@MEMORY@|500|g" "$source_dir/tests/slurm/slurm.conf.in" > "$tmp/slurm.conf"
  slurmctld || return 1
  # the controller writes its pid file once it runs and exits soon after when its port is taken
  # (logging "fatal"); a daemon that exited may linger as a zombie that kill -0 still finds, so
  # the controller counts as up only when it answers a ping
  while [ "$waited" -lt 100 ]; do
    grep -q "fatal:" "$tmp/slurmctld.log" 2> /dev/null && return 1
    if [ -s "$tmp/slurmctld.pid" ] && timeout 3 scontrol ping 2> /dev/null | grep -q "is UP"; then
      return 0
    fi
    sleep 0.1
    waited=$((waited + 1))
  done
  return 1
}

attempt=1
until start_slurm; do
  echo "slurmctld did not come up on port $ctld_port (attempt $attempt): $(grep -m1 "fatal:" "$tmp/slurmctld.log" 2> /dev/null || tail -n 1 "$tmp/slurmctld.log" 2> /dev/null)"
  stop_daemon slurmctld "$tmp/slurmctld.pid"
  rm -f "$tmp/slurmctld.pid"
  [ "$attempt" -lt 3 ] || fail "slurmctld did not start in 3 attempts"
  attempt=$((attempt + 1))
done
slurmd || fail "slurmd did not start"
# bounded by the clock, each sinfo by timeout: an unreachable controller makes sinfo wait for
# its MessageTimeout (10 s) and more
deadline=$((SECONDS + 30))
until [ "$(timeout 5 sinfo -h -o %T 2> /dev/null)" = "idle" ]; do
  [ "$SECONDS" -lt "$deadline" ] ||
    fail "the node did not become idle within 30 s: $(timeout 5 sinfo 2>&1)"
  sleep 0.1
done
echo "Slurm up in $(($(date +%s) - started)) s: node $host, $cpus CPUs, controller port $ctld_port"

# ---- the routes
# bounded here, below ctest's TIMEOUT, so that a stuck route fails with its messages and the
# daemons are stopped by cleanup (ctest's own timeout kills this script before it can)
timeout -k 10 170 python3 "$source_dir/tests/slurm/check_routes.py" --slosh "$slosh" \
  --sloshd "$sloshd" --work "$tmp/work" || fail "the Slurm routes do not agree (see above)"
echo "PASS: slurm routes in $(($(date +%s) - started)) s"
