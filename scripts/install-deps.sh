#!/usr/bin/env bash
# Installs the Debian 12 packages slosh needs, only those missing. Run as root.
# Shared by README.md's commands, .ci/run and the Dockerfile, so that they cannot drift.
#   install-deps.sh          what building and running the service needs
#   install-deps.sh --test   that, plus what the test suite drives: clang (fuzzers, sanitizers),
#                            Debian's Chromium and ChromeDriver (the web page's end-to-end test),
#                            Slurm and MUNGE (the single-node cluster of the campaign tests)
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libcpp-httplib-dev nlohmann-json3-dev libeigen3-dev libhdf5-dev libgtest-dev
  python3 curl ca-certificates
)
if [ "${1:-}" = "--test" ]; then
  packages+=(
    clang-14 libclang-rt-14-dev
    chromium chromium-driver
    slurm-wlm munge
  )
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "install-deps: all packages present"
fi
