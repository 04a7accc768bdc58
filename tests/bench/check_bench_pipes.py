#!/usr/bin/env python3
"""bench_pipes runs and prints every figure the pipes' floors rest on (docs/performance.md,
scripts/pair_loop_floor.py): the throughputs a cycle of vaddpd, vmulpd and the shuffles
(vpermt2pd, vunpcklpd, vshuff64x2, vinsertf64x4 from memory) alone and mixed, and the
divider's cycles of a square root and a division, each within what any x86-64 core can do (a zmm instruction at most 8 a cycle and at least 1 every 4 cycles, the divider
between 1 and 64 cycles: bounds of the hardware, not of this machine's figures, which a test
does not assert); it prints them beside the constants scripts/pair_loop_floor.py took from the
bench on the machine of docs/performance.md. Exit 77 (skipped) where the machine has no
AVX-512.

  check_bench_pipes.py BENCH_PIPES PROJECT_DIR
"""
import re
import subprocess
import sys

ROWS = ["vaddpd", "vmulpd", "vpermt2pd", "vaddpd + vmulpd", "vpermt2pd + vaddpd",
        "vpermt2pd + vmulpd", "vpermt2pd + vaddpd + vmulpd", "vunpcklpd",
        "vunpcklpd + vaddpd + vmulpd", "vshuff64x2", "vshuff64x2 + vaddpd + vmulpd",
        "vinsertf64x4 (memory)", "vinsertf64x4 (memory) + vaddpd + vmulpd"]


def main():
    bench, project = sys.argv[1], sys.argv[2]
    run = subprocess.run([bench], capture_output=True, text=True)
    if run.returncode == 77:
        print(run.stdout.strip())
        return 77
    print(run.stdout)
    if run.returncode != 0:
        print(f"FAIL: bench_pipes exited {run.returncode}: {run.stderr}")
        return 1
    failed = False
    for name in ROWS:
        m = re.search(rf"^{re.escape(name)}\s+([0-9.]+) a cycle$", run.stdout, re.M)
        if not m or not 0.25 <= float(m.group(1)) <= 8.0:
            print(f"FAIL: no sensible figure for {name}")
            failed = True
    divider = {}
    for name in ["vsqrtpd", "vdivpd"]:
        m = re.search(rf"^{name}\s+([0-9.]+) cycles each$", run.stdout, re.M)
        if not m or not 1.0 <= float(m.group(1)) <= 64.0:
            print(f"FAIL: no sensible figure for {name}")
            failed = True
        else:
            divider[name] = float(m.group(1))
    script = open(f"{project}/scripts/pair_loop_floor.py").read()
    m = re.search(r"^SQRT_CYCLES, DIV_CYCLES, SHUFFLE_SLOTS, PIPES = ([0-9.]+), ([0-9.]+), (\d+), (\d+)$",
                  script, re.M)
    if not m:
        print("FAIL: scripts/pair_loop_floor.py has no constants line")
        return 1
    print(f"pair_loop_floor.py: square root {m.group(1)} cycles, division {m.group(2)} cycles; "
          f"this run: {divider}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
