#!/usr/bin/env bash
# Installs what is missing, builds, and runs the main job on the embedded default (README.md,
# first command): the paper's tank under the project's synthetic record, results in ./out.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
mkdir -p out
./build/cli/slosh run --default -o out/result.h5 --json out/result.json --csv out/result.csv "$@"
