#!/usr/bin/env python3
"""The violent chart's table in docs/accuracy.md (section 9) and the violent-regime rows of
api/src/resolution.cpp and the presets' violent figures in docs/job.md and the README are those of
docs/speed_violent.csv, the file that
`bench_speed_vs_accuracy violent` wrote.

  check_violent_docs.py SOURCE_DIR [--print]

With --print, prints the table as the document should hold it.
"""
import csv
import os
import sys

# the rows of api/src/resolution.cpp's kMeasuredViolent: label -> (kernel, beta, fourtakas, across)
RESOLUTION_ROWS = {
    "nx30_wendland_beta3": ("kWendlandC2", 3.0, False, 30),
    "fast": ("kWendlandC2", 3.0, True, 30),
    "nx40_fourtakas": ("kWendlandC2", 3.0, True, 40),
    "nx60_fourtakas": ("kWendlandC2", 3.0, True, 60),
    "nx30_beta4_fourtakas": ("kWendlandC2", 4.0, True, 30),
    "nx40_beta4_fourtakas": ("kWendlandC2", 4.0, True, 40),
    "accurate": ("kWendlandC2", 4.0, False, 80),
}


def fail(why):
    print("check_violent_docs:", why)
    sys.exit(1)


def table(rows):
    out = ["| configuration | across | CPU per member (s) | left peak (m) | right peak (m) | "
           "wall peak error | max \\|base shear\\| (N/m) | base shear error | on the front of |",
           "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        fronts = [name for name, key in (("peaks", "on_front"), ("base shear", "on_force_front"))
                  if r[key] == "1"]
        across = r["options"].split()[0].split("=")[1]
        out.append(f"| `{r['label']}` | {across} | {float(r['cpu_s']):.2f} | "
                   f"{float(r['left_mean_m']):.4f} | {float(r['right_mean_m']):.4f} | "
                   f"{100 * float(r['peak_error']):+.1f} % | {float(r['force_mean_n_per_m']):.1f} | "
                   f"{100 * float(r['force_error']):+.1f} % | {', '.join(fronts) or '-'} |")
    return "\n".join(out)


def main():
    source = sys.argv[1]
    rows = list(csv.DictReader(open(os.path.join(source, "docs", "speed_violent.csv"))))
    if not rows:
        fail("docs/speed_violent.csv has no rows")
    t = table(rows)
    if "--print" in sys.argv:
        print(t)
        return
    doc = open(os.path.join(source, "docs", "accuracy.md"), encoding="utf-8").read()
    for line in t.splitlines():
        if line not in doc:
            fail(f"docs/accuracy.md lacks the row\n{line}")
    code = open(os.path.join(source, "api", "src", "resolution.cpp"), encoding="utf-8").read()
    violent = code[code.index("kMeasuredViolent[] = {"):]
    violent = violent[:violent.index("};")]
    by_label = {r["label"]: r for r in rows}
    for label, (kernel, beta, fourtakas, across) in RESOLUTION_ROWS.items():
        if label not in by_label:
            fail(f"docs/speed_violent.csv has no row {label}")
        err = float(by_label[label]["error"])
        row = (f"{{core::KernelType::{kernel}, {beta:.1f}, {'true' if fourtakas else 'false'}, "
               f"{across}, {err:.4f}}}")
        if row not in violent:
            fail(f"api/src/resolution.cpp lacks the violent row {row} ({label})")
    if violent.count("{core::KernelType::") != len(RESOLUTION_ROWS):
        fail("api/src/resolution.cpp has violent rows that docs/speed_violent.csv does not give")
    # the presets' violent figures in the tables of presets of docs/job.md and the README
    for name in ("docs/job.md", "README.md"):
        text = open(os.path.join(source, name), encoding="utf-8").read()
        for preset in ("paper", "fast", "accurate"):
            r = by_label[preset]
            def pct(x):
                return f"{100 * float(x):+.1f} %".replace("-", "\u2212")
            cells = f"| {pct(r['peak_error'])} | {pct(r['force_error'])} | {float(r['cpu_s']):.1f} s |"
            if not any(line.startswith(f"| `{preset}`") and line.endswith(cells)
                       for line in text.splitlines()):
                fail(f"{name}'s row of {preset} does not end with {cells}")
    print("check_violent_docs: the violent table, the resolution rows and the presets of docs/job.md "
          "and the README are docs/speed_violent.csv")


main()
