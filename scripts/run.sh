#!/usr/bin/env bash
# Installs what is missing, builds, and starts the service (README.md, first command): sloshd on
# its defaults (127.0.0.1:8080, data in ./var, one worker per two cores). Extra arguments go to
# sloshd, e.g. `bash scripts/run.sh --port 9000 --workers 2`.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
exec ./build/server/sloshd "$@"
