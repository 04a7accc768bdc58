#!/usr/bin/env bash
# Checks the Dockerfile without a Docker engine: Debian 12, the README's install script, the
# README's build, a non-root user, the port, the data volume and sloshd as the command.
#
#   check_dockerfile.sh SOURCE_DIR
set -euo pipefail
source_dir="${1:?usage: check_dockerfile.sh SOURCE_DIR}"
dockerfile="$source_dir/Dockerfile"
failures=0

# expect DESCRIPTION EXTENDED_REGEX: one instruction line of the Dockerfile matches
expect() {
  if grep -Eq -- "$2" "$dockerfile"; then
    echo "ok: $1"
  else
    echo "FAIL: $1 (no line matches /$2/)" >&2
    failures=$((failures + 1))
  fi
}

expect "based on Debian 12" '^FROM debian:12(-slim)?( |$)'
expect "copies the install script" '^COPY scripts/install-deps\.sh '
expect "runs the README's install script" '^RUN bash scripts/install-deps\.sh'
expect "builds with the README's build script" '^RUN bash scripts/build\.sh'
expect "installs sloshd" 'install .*build/server/sloshd'
expect "runs as a non-root user" '^USER [a-z_][a-z0-9_-]*$'
expect "exposes port 8080" '^EXPOSE 8080$'
expect "keeps the data directory in a volume" '^VOLUME \["/var/lib/slosh"\]$'
expect "runs sloshd on 0.0.0.0:8080 with its data in the volume" \
  '^CMD \["sloshd", "--host", "0\.0\.0\.0", "--port", "8080", "--data-dir", "/var/lib/slosh"\]$'

# the user is not root, and no later instruction switches back
user="$(grep -E '^USER ' "$dockerfile" | tail -n 1 | awk '{print $2}')"
if [ "$user" = "root" ] || [ "$user" = "0" ]; then
  echo "FAIL: the last USER is root" >&2
  failures=$((failures + 1))
fi
# the command comes after the USER switch, and there is no entrypoint to run something else
if grep -Eq '^ENTRYPOINT ' "$dockerfile"; then
  echo "FAIL: an ENTRYPOINT would wrap or replace sloshd" >&2
  failures=$((failures + 1))
fi
last_user_line="$(grep -nE '^USER ' "$dockerfile" | tail -n 1 | cut -d: -f1)"
cmd_line="$(grep -nE '^CMD ' "$dockerfile" | tail -n 1 | cut -d: -f1)"
if [ -z "$last_user_line" ] || [ -z "$cmd_line" ] || [ "$cmd_line" -lt "$last_user_line" ]; then
  echo "FAIL: CMD must follow USER" >&2
  failures=$((failures + 1))
fi

# the install script the Dockerfile runs is the one the README and CI use, and it exists
[ -f "$source_dir/scripts/install-deps.sh" ] || { echo "FAIL: scripts/install-deps.sh is missing" >&2; failures=$((failures + 1)); }
grep -q "scripts/install-deps.sh" "$source_dir/README.md" ||
  { echo "FAIL: README.md does not name scripts/install-deps.sh" >&2; failures=$((failures + 1)); }
# the build context keeps local build trees out
grep -Eq '^build\*?/?$|^build\*/$' "$source_dir/.dockerignore" ||
  { echo "FAIL: .dockerignore does not exclude build directories" >&2; failures=$((failures + 1)); }

[ "$failures" -eq 0 ] || { echo "$failures Dockerfile checks failed" >&2; exit 1; }
echo "PASS: Dockerfile"
