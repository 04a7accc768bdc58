#!/usr/bin/env bash
# The instruction mix of the built pair loop (docs/performance.md): for each instruction set's
# object file, the double-precision arithmetic instructions on packed vectors (pd: two doubles
# in an xmm register, four in a ymm register) against scalar ones (sd). Needs a build in
# ./build (scripts/build.sh) and objdump.
set -euo pipefail
cd "$(dirname "$0")/.."
dir=build/core/CMakeFiles/slosh_core.dir/src/sph
for isa in pair_forces pair_forces_avx2 pair_forces_avx512; do
  obj="$dir/$isa.cpp.o"
  [ -f "$obj" ] || { echo "pair_loop_mix: $obj not built" >&2; exit 1; }
  objdump -d --no-show-raw-insn "$obj" | awk -v name="$isa" '
    $2 ~ /^v?(add|sub|mul|div|sqrt|max|min)pd$/ { if ($3 ~ /%zmm/) zmm++; else if ($3 ~ /%ymm/) ymm++; else xmm++ }
    $2 ~ /^v?(add|sub|mul|div|sqrt|max|min)sd$/ { sd++ }
    $2 ~ /^v?sqrtpd$/ { sqrtpd++ }
    $2 ~ /^v?divpd$/ { divpd++ }
    $2 ~ /^vf(n)?m(add|sub)/ { fma++ }
    END { printf "%-19s packed zmm %4d, ymm %4d, xmm %4d, scalar %4d (of them sqrtpd %d, divpd %d), fma %d\n",
                 name, zmm, ymm, xmm, sd, sqrtpd, divpd, fma }'
done
