#!/usr/bin/env python3
"""bench_pass runs for every preset and prints, for each pass of the preset's integrator (AB4:
the fused pass; symplectic: gradient, continuity, force), the time of a pass, its cycles per
block of eight list entries and its kernel evaluations per second (docs/performance.md). What
it asserts are the list's invariants and the hardware's bounds, not this machine's figures: the
list holds every pair within h (entries >= pairs) in whole blocks of eight, and a block takes
at least one cycle (its eight lanes' square roots or reads need one) and less than 10 000.

  check_bench_pass.py BENCH_PASS
"""
import re
import subprocess
import sys

PASSES = {"paper": ["fused"], "fast": ["gradient", "continuity", "force"],
          "accurate": ["gradient", "continuity", "force"]}


def main():
    bench = sys.argv[1]
    failed = False
    for preset, passes in PASSES.items():
        run = subprocess.run([bench, "--preset", preset, "--warm", "0.02", "--calls", "3",
                              "--repeat", "3"], capture_output=True, text=True)
        print(run.stdout)
        if run.returncode != 0:
            print(f"FAIL: bench_pass --preset {preset} exited {run.returncode}: {run.stderr}")
            failed = True
            continue
        head = re.search(r"(\d+) list entries \((\d+) blocks of 8\), (\d+) pairs within h",
                         run.stdout)
        if not head:
            print(f"FAIL: {preset}: no list line")
            failed = True
            continue
        entries, blocks, pairs = (int(head.group(i)) for i in (1, 2, 3))
        if entries % 8 != 0 or blocks * 8 != entries or entries < pairs or pairs <= 0:
            print(f"FAIL: {preset}: {entries} entries, {blocks} blocks, {pairs} pairs")
            failed = True
        for name in passes:
            m = re.search(rf"^{name}\s+([0-9.]+)\s+([0-9.]+)\s+([0-9.e+]+)$", run.stdout, re.M)
            if not m or not 1.0 <= float(m.group(2)) < 1e4 or float(m.group(1)) <= 0.0:
                print(f"FAIL: {preset}: no sensible figures for the {name} pass")
                failed = True
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
