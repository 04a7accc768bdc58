#!/usr/bin/env python3
"""The potential model against the converged SPH reference of case (i) (docs/potential.md,
section 5): runs `bench_potential violent`, checks that its table is the document's (all but the
CPU column, which varies with the machine) and that every grid agrees with the reference within
the reference's own uncertainty: the noise floor of its finest pair of levels at the left wall
(docs/convergence_sine05.json, richardson.left.noise_floor, 1.7 mm), on the peak, on the trough
and on the RMS difference over the window where potential flow stays in range.

  check_potential_violent.py BENCH_POTENTIAL SOURCE_DIR
"""
import json
import os
import subprocess
import sys


def fail(why):
    print("check_potential_violent:", why)
    sys.exit(1)


def main():
    bench, source = sys.argv[1], sys.argv[2]
    p = subprocess.run([bench, "violent", "--reference",
                        os.path.join(source, "docs", "convergence_sine05.json")],
                       capture_output=True, text=True, timeout=600)
    if p.returncode != 0:
        fail(f"bench_potential violent: exit {p.returncode}\n{p.stderr}")
    rows = [line for line in p.stdout.splitlines()
            if line.startswith("| ") and " x " in line.split("|")[1]]
    if len(rows) != 4:
        fail(f"expected 4 grid rows, got:\n{p.stdout}")
    doc = open(os.path.join(source, "docs", "potential.md"), encoding="utf-8").read()
    floor = json.load(open(os.path.join(source, "docs", "convergence_sine05.json")))[
        "cases"]["sine05"]["richardson"]["left"]["noise_floor"]
    for row in rows:
        cells = [c.strip() for c in row.strip("|").split("|")]
        without_cpu = "| " + " | ".join(cells[:-1]) + " |"
        if without_cpu not in doc:
            fail(f"docs/potential.md lacks the row (CPU column aside)\n{without_cpu}")
        if cells[1] != "out_of_range" and cells[1] != "succeeded":
            fail(f"{cells[0]}: status {cells[1]}")
        pot_max, ref_max, pot_min, ref_min, rms = map(float, cells[3:8])
        for what, diff in (("peak", pot_max - ref_max), ("trough", pot_min - ref_min), ("RMS", rms)):
            if abs(diff) > floor:
                fail(f"{cells[0]}: {what} differs from the SPH reference by {diff:.4f} m, beyond "
                     f"its noise floor {floor:.4f} m")
    print(f"check_potential_violent: 4 grids within the reference's noise floor ({floor:.4f} m); "
          "the table is docs/potential.md's")


main()
