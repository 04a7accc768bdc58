#!/usr/bin/env python3
"""The ensemble figures of docs/ensembles.md are those of the files bench_ensemble wrote.

  check_ensemble_docs.py SOURCE_DIR              the tables are the JSON files (default suite)
  check_ensemble_docs.py SOURCE_DIR --rerun BENCH_ENSEMBLE
      also runs an 8-member ensemble of the sine case with another seed and checks it against
      the documented 32-member distribution, within the sampling error of 8 members (label
      long; about 2 minutes on 2 cores)

Each docs/ensemble_spread_<case>.json gives four table rows, formatted here as in the document;
the document must hold each row exactly.
"""
import json
import math
import os
import subprocess
import sys
import tempfile


PRESET_ACROSS = {"paper": 60, "fast": 30, "accurate": 80}  # particles_x of each preset


def fail(why):
    print("check_ensemble_docs:", why)
    sys.exit(1)


def stats_cell(s, digits):
    f = f"{{:.{digits}f}}"
    return f"{f.format(s['mean'])} ± {f.format(s['sd'])} ({f.format(s['min'])}-{f.format(s['max'])})"


def rows(d):
    """The table rows of one bench_ensemble file, as docs/ensembles.md writes them."""
    out = []
    for n in (str(d["subset"]), str(d["members"])):
        e = d["ensembles"][n]
        out.append(f"| {n} members: mean ± sd (min-max) | {stats_cell(e['left'], 4)} | "
                   f"{stats_cell(e['right'], 4)} | {stats_cell(e['force'], 1)} |")
    res = d["resolutions"]
    across = ", ".join(str(r["particles_x"]) for r in res)
    out.append(f"| member 0 at {across} across | " +
               " | ".join(", ".join(f"{r[q]:.{4 if q != 'force' else 1}f}" for r in res)
                          for q in ("left", "right", "force")) + " |")
    return out


def main():
    source = sys.argv[1]
    doc = open(os.path.join(source, "docs", "ensembles.md"), encoding="utf-8").read()
    files = sorted(f for f in os.listdir(os.path.join(source, "docs"))
                   if f.startswith("ensemble_spread_") and f.endswith(".json"))
    if not files:
        fail("no docs/ensemble_spread_*.json")
    for name in files:
        if name not in doc:
            fail(f"docs/ensembles.md does not name {name}")
        d = json.load(open(os.path.join(source, "docs", name)))
        for row in rows(d):
            if row not in doc:
                fail(f"docs/ensembles.md lacks the row of {name}:\n{row}")
        # member 0 at the preset's own resolution is the run of the resolution row with it
        m0 = d.get("member0") or next(r for r in d["resolutions"]
                                      if r["particles_x"] == PRESET_ACROSS[d["preset"]])
        for r in d["intervals"]:
            # the output interval does not change the run: the force peak is member 0's, bit for bit
            if r["force"] != m0["force"]:
                fail(f"{name}: the force peak at interval {r['interval']} differs from member 0's")
            row = (f"| member 0 at output interval 0.01 / {r['interval']:g} s | " +
                   " | ".join(f"{m0[q]:.{4 if q != 'force' else 1}f} / {r[q]:.{4 if q != 'force' else 1}f}"
                              for q in ("left", "right", "force")) + " |")
            if row not in doc:
                fail(f"docs/ensembles.md lacks the interval row of {name}:\n{row}")
    print(f"check_ensemble_docs: the tables of {', '.join(files)} are in docs/ensembles.md")

    if "--rerun" in sys.argv:
        bench = sys.argv[sys.argv.index("--rerun") + 1]
        ref = json.load(open(os.path.join(source, "docs", "ensemble_spread_sine.json")))
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "rerun.json")
            # seed 2: members 1-7 are new draws (member 0, the lattice, is every seed's)
            subprocess.run([bench, "--case", "sine", "--members", "8", "--subset", "8", "--seed", "2",
                            "--resolutions", "60", "--intervals", "0.02", "--json", out],
                           check=True, stdout=subprocess.DEVNULL)
            d = json.load(open(out))
        for q in ("left", "right", "force"):
            ref_q, new_q = ref["ensembles"][str(ref["members"])][q], d["ensembles"]["8"][q]
            # the mean of 8 draws lies within 3 standard errors (sd / sqrt 8) of the mean of the
            # distribution, here estimated by 32 members (their own standard error added)
            se = ref_q["sd"] * math.sqrt(1 / 8 + 1 / ref["members"])
            if abs(new_q["mean"] - ref_q["mean"]) > 3 * se:
                fail(f"{q}: 8-member mean {new_q['mean']:.5g} is more than 3 standard errors "
                     f"({se:.3g}) from the documented {ref_q['mean']:.5g}")
            # the sd of 8 draws: within the 99.8 % chi-square interval with 7 degrees of freedom
            # (chi2 0.001 = 0.598, chi2 0.999 = 24.32), i.e. 0.29 to 1.86 times the true sd
            ratio = new_q["sd"] / ref_q["sd"]
            if not 0.29 <= ratio <= 1.86:
                fail(f"{q}: 8-member sd {new_q['sd']:.3g} is {ratio:.2f} times the documented "
                     f"{ref_q['sd']:.3g}, outside the sampling interval 0.29-1.86")
        print("check_ensemble_docs: a new 8-member ensemble agrees with the documented one")


if __name__ == "__main__":
    main()
