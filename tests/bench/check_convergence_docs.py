#!/usr/bin/env python3
"""The convergence tables of docs/convergence.md are those of the file bench_converge wrote.

  check_convergence_docs.py SOURCE_DIR

Each docs/convergence_<case>.json gives the rows of the two tables, formatted here as in the
document; the document must hold each row exactly. The Richardson figures are recomputed from
the level means, so a file edited by hand fails too.
"""
import json
import math
import os
import sys


def fail(why):
    print("check_convergence_docs:", why)
    sys.exit(1)


def level_row(level):
    if "left" not in level:  # fewer than two members succeeded: no statistics
        return (f"| {level['particles_x']} | {level['succeeded']} of {level['members']} | "
                f"{level['status']} | - | - | - |")
    def cell(q, digits):
        s = level[q]
        return f"{s['mean']:.{digits}f} ± {s['standard_error']:.{digits}f}"
    rms = level["rms_left_vs_finest"]
    return (f"| {level['particles_x']} | {level['succeeded']} | {cell('left', 4)} | "
            f"{cell('right', 4)} | {cell('force', 1)} | {f'{rms:.4f}' if rms > 0 else '0'} |")


def main():
    source = sys.argv[1]
    doc = open(os.path.join(source, "docs", "convergence.md"), encoding="utf-8").read()
    files = sorted(f for f in os.listdir(os.path.join(source, "docs"))
                   if f.startswith("convergence_") and f.endswith(".json"))
    if not files:
        fail("no docs/convergence_*.json")
    for name in files:
        if name not in doc:
            fail(f"docs/convergence.md does not name {name}")
        d = json.load(open(os.path.join(source, "docs", name)))
        for case, c in d["cases"].items():
            levels = c["levels"]
            for level in levels:
                row = level_row(level)
                if row not in doc:
                    fail(f"docs/convergence.md lacks the row of {name} ({case}):\n{row}")
            if c["richardson"] is None:
                # the three finest levels are not all usable: the document must say so
                if not all("left" in l for l in levels[-3:]) and "no convergence figures" in doc:
                    continue
                fail(f"{case}: no Richardson figures, and docs/convergence.md does not say why")
            a, b, z = levels[-3:]
            r = z["particles_x"] / b["particles_x"]
            for q in ("left", "right", "force"):
                rich = c["richardson"][q]
                q1, q2, q3 = a[q]["mean"], b[q]["mean"], z[q]["mean"]
                d12, d23 = q1 - q2, q2 - q3
                if abs(abs(d23) - rich["finest_pair_difference"]) > 1e-12:
                    fail(f"{case} {q}: finest-pair difference {rich['finest_pair_difference']}")
                se = math.hypot(b[q]["standard_error"], z[q]["standard_error"])
                if abs(se - rich["noise_floor"]) > 1e-12:
                    fail(f"{case} {q}: noise floor {rich['noise_floor']} is not {se}")
                if d12 * d23 > 0 and abs(d23) < abs(d12):
                    p = math.log(d12 / d23) / math.log(r)
                    if abs(p - rich["order"]) > 1e-9:
                        fail(f"{case} {q}: order {rich['order']} is not {p}")
                    shown = f"| {p:.1f} |"
                    if shown not in doc:
                        fail(f"{case} {q}: the order {p:.1f} is not in the document")
                elif rich["order"] is not None:
                    fail(f"{case} {q}: an order for differences that do not shrink")
    # the presets against the finest level of each reference: case (i), and case (iii) once its
    # study is in docs/
    tables = [("sine05", "convergence_sine05.json",
               (("paper", "ensemble_spread_sine.json"), ("fast", "preset_sine05_fast.json"),
                ("accurate", "preset_sine05_accurate.json")))]
    if os.path.exists(os.path.join(source, "docs", "convergence_elcentro.json")):
        tables.append(("elcentro", "convergence_elcentro.json",
                       (("paper", "ensemble_spread_elcentro.json"),
                        ("fast", "preset_elcentro_fast.json"),
                        ("accurate", "preset_elcentro_accurate.json"))))
    # case (ii): the stiff reference, the presets' base shear only (every peak is the roof)
    tables.append(("sine15", "convergence_sine15_b5000.json",
                   (("fast", "preset_sine15_fast.json"), ("accurate", "preset_sine15_accurate.json"),
                    ("paper", "preset_sine15_paper.json"))))
    for case, reference, presets in tables:
        check_presets(source, doc, case, reference, presets)
    print(f"check_convergence_docs: the tables of {', '.join(files)} and of the presets are in "
          "docs/convergence.md")


def check_presets(source, doc, case, reference, presets):
    ref = json.load(open(os.path.join(source, "docs", reference)))
    finest = ref["cases"][case]["levels"][-1]
    for preset, name in presets:
        d = json.load(open(os.path.join(source, "docs", name)))
        e = d["ensembles"][str(d["members"])]
        if case == "sine15":  # the base shear alone, or the divergence
            if d["succeeded"] == 0:
                row = (f"| `{preset}` | 0 of {d['members']} | diverged | "
                       f"{d['wall_seconds']:.0f} s |")
            else:
                m, r = e["force"]["mean"], finest["force"]["mean"]
                row = (f"| `{preset}` | {d['succeeded']} of {d['members']} | "
                       f"{m:.1f} ({100 * (m / r - 1):+.0f} %) | {d['wall_seconds']:.0f} s |")
            if row not in doc:
                fail(f"docs/convergence.md lacks the row of {name}:\n{row}")
            continue
        cells = []
        for q, digits in (("left", 4), ("right", 4), ("force", 1)):
            m, r = e[q]["mean"], finest[q]["mean"]
            cells.append(f"{m:.{digits}f} ({100 * (m / r - 1):+.0f} %)")
        row = (f"| `{preset}` | {d['members']} | " + " | ".join(cells) +
               f" | {d['wall_seconds']:.0f} s |")
        if row not in doc:
            fail(f"docs/convergence.md lacks the row of {name}:\n{row}")


if __name__ == "__main__":
    main()
