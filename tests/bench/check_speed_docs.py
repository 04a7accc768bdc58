#!/usr/bin/env python3
"""The table of the speed-accuracy sweeps (docs/accuracy.md, section 5) is that of
docs/speed_linear.csv and docs/speed_faltinsen.csv, the files `bench_speed_vs_accuracy linear` and
`faltinsen` wrote, and the presets' frequency errors in docs/job.md and the README are
theirs; and what the section says of the potential-flow family holds in those files: its
frequency error shrinks with the grid and stays below that of every SPH configuration, and at
40 x 10 and finer below 0.1 % (the grid error of the model's own convergence test,
PotentialModel.FrequencyConvergesAtSecondOrderInSpace: below 1e-3 at 40 x 10).

  check_speed_docs.py SOURCE_DIR [--print]

With --print, prints the table as the document should hold it.
"""
import csv
import os
import sys


def fail(why):
    print("check_speed_docs:", why)
    sys.exit(1)


def effective(options):
    """The options column of a row: "30x8, beta 3, wendland_c2, symplectic, dt auto 0.00104 s
    (c0dt/h 0.364), delta 0.1, settle 0.5 s", or the potential grid's settings."""
    kv = dict(item.split("=", 1) for item in options.split() if "=" in item)
    if options.startswith("potential"):
        return (f"potential flow, {kv['cells']} cells, RK4 dt {float(kv['dt']):.3g} s, "
                f"damping {100 * float(kv['zeta']):.3f} %")
    out = [f"{kv['nx']}x{kv['ny']}", f"beta {float(kv['beta']):g}", kv["kernel"], kv["integrator"],
           f"dt {kv['time_step']} {float(kv['dt']):.3g} s (c0dt/h {float(kv['c0dt/h']):.3f})"]
    if float(kv["delta"]) > 0:
        out.append(f"delta {float(kv['delta']):g}" + (f" {kv['form']}" if "form" in kv else ""))
    if float(kv["alpha"]) > 0:
        out.append(f"alpha {float(kv['alpha']):g}")
    if float(kv["settle"]) > 0:
        out.append(f"settle {float(kv['settle']):g} s")
    return ", ".join(out)


def table(linear, faltinsen):
    lines = ["| configuration | options (effective) | linear: CPU (s) | \\|f err\\| | damping | front | "
             "Faltinsen: CPU (s) | RMS / RMS measured | peak error (mm) | front |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for label, a in linear.items():
        b = faltinsen.get(label)
        if b is None:
            fail(f"docs/speed_faltinsen.csv has no row {label}")
        lin = (f"{float(a['cpu_s']):.2f} | {100 * float(a['error']):.3f} % | "
               f"{100 * float(a['damping_ratio']):.2f} %" if a["status"] == "succeeded"
               else f"{float(a['cpu_s']):.2f} | {a['status']} | -")
        fal = (f"{float(b['cpu_s']):.2f} | {float(b['error']):.3f} | "
               f"{1000 * float(b['peak_error_m']):+.0f}" if b["status"] == "succeeded"
               else f"{float(b['cpu_s']):.2f} | {b['status']} | -")
        lines.append(f"| `{label}` | {effective(a['options'])} | {lin} | "
                     f"{'**yes**' if a['on_front'] == '1' else ''} | {fal} | "
                     f"{'**yes**' if b['on_front'] == '1' else ''} |")
    return lines


def main():
    source = sys.argv[1]
    docs = os.path.join(source, "docs")
    linear = {r["label"]: r for r in csv.DictReader(open(os.path.join(docs, "speed_linear.csv")))}
    faltinsen = {r["label"]: r for r in csv.DictReader(open(os.path.join(docs, "speed_faltinsen.csv")))}
    family = [label for label in linear if label.startswith("potential_")]
    if len(family) < 3:
        fail(f"docs/speed_linear.csv has {len(family)} potential rows, not the ladder")
    lines = table(linear, faltinsen)
    if "--print" in sys.argv:
        print("\n".join(lines))
        return
    doc = open(os.path.join(docs, "accuracy.md"), encoding="utf-8").read()
    for line in lines:
        if line not in doc:
            fail(f"docs/accuracy.md lacks the row\n{line}")
    # the claims of the section
    errors = [float(linear[label]["error"]) for label in family]
    if any(later >= earlier for earlier, later in zip(errors, errors[1:])):
        fail(f"the potential family's frequency error does not shrink with the grid: {errors}")
    best_sph = min(float(r["error"]) for label, r in linear.items()
                   if not label.startswith("potential_") and r["status"] == "succeeded")
    if max(errors) >= best_sph:
        fail(f"a potential grid ({max(errors):.4f}) is not below the best SPH point ({best_sph:.4f})")
    for label in family:
        if int(label.split("_")[1].split("x")[0]) >= 40 and float(linear[label]["error"]) >= 1e-3:
            fail(f"{label}: frequency error {linear[label]['error']} not below 0.1 %")
    # the presets' frequency errors in the tables of presets of docs/job.md and the README
    for name in ("docs/job.md", "README.md"):
        text = open(os.path.join(source, name), encoding="utf-8").read()
        for preset in ("paper", "fast", "accurate"):
            v = f"{100 * float(linear[preset]['freq_error']):.2f} %"
            if not any(line.startswith(f"| `{preset}`") and (f"| {v} |" in line or f"| +{v} |" in line)
                       for line in text.splitlines()):
                fail(f"{name}'s row of {preset} does not give the frequency error {v}")
    print(f"check_speed_docs: the table of the two sweeps is docs/accuracy.md's; the potential "
          f"family's frequency error {100 * errors[0]:.3f} % ... {100 * errors[-1]:.3f} %, below "
          f"the best SPH point's {100 * best_sph:.2f} %")


main()
