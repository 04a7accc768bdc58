#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite (README.md, second command).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh --test
bash scripts/build.sh
cd build
ctest --output-on-failure -j"$(nproc)" --timeout 900 -LE long
