#!/usr/bin/env python3
"""The pipes' floor of the pair loop's passes (docs/performance.md).

Runs a job under `perf record` with the built CLI, reads `perf annotate` of each pass of the
pair loop (`groups<...>`), takes its hot inner loop (the innermost backward jump holding half
the pass's samples or more) and counts its floating-point instructions: the
arithmetic (add, sub, mul, max, min), the square roots and divisions, the compares and the
shuffles (vshuff64x2, vpermt2pd, vperm*, vunpck*, vinsert*, valign*). On the AMD processor of
this machine four floating-point pipes take 256 bits each per cycle, so an instruction on a zmm
register holds a pipe two cycles: a loop of N such instructions needs at least N / 2 cycles,
whatever else it does (loads, index arithmetic and branches run on other ports). The entries per
iteration are the lanes of the loop's vectors times the groups it steps (16 in the two-group
loop, 8 otherwise), read off the loop's own vector-load count.

  scripts/pair_loop_floor.py JOB.json [--slosh build/cli/slosh]

Needs perf (Debian: linux-perf) and a build in ./build.
"""
import argparse
import collections
import os
import re
import subprocess
import sys
import tempfile

ARITH = re.compile(r"^v(add|sub|mul|max|min)pd$")
DIVIDER = re.compile(r"^v(sqrt|div)pd$")
COMPARE = re.compile(r"^vcmp[a-z]*pd$")
SHUFFLE = re.compile(r"^v(shuf|perm|unpck|insert|valign)")


def functions(annotate):
    """(name, [(percent, address, mnemonic, operands)]) per annotated function."""
    out, cur = [], None
    for line in annotate.splitlines():
        m = re.match(r"\s+:\s+\d+\s+([0-9a-f]+) <(.*)>:$", line)
        if m:
            cur = (m.group(2), [])
            out.append(cur)
            continue
        m = re.match(r"\s+([0-9.]+)\s+:\s+([0-9a-f]+):\s+(\S+)\s*(.*)$", line)
        if m and cur is not None:
            cur[1].append((float(m.group(1)), int(m.group(2), 16), m.group(3), m.group(4)))
    return out


def hottest_loop(ins):
    """The innermost loop holding half the function's samples or more: (share, body)."""
    addr = [i[1] for i in ins]
    best = None
    for k, (_, a, op, arg) in enumerate(ins):
        m = re.match(r"([0-9a-f]+)", arg)
        if not op.startswith("j") or not m:
            continue
        target = int(m.group(1), 16)
        if target < a and target in addr:
            body = ins[addr.index(target): k + 1]
            share = sum(b[0] for b in body)
            if share >= 50.0 and (best is None or len(body) < len(best[1])):
                best = (share, body)
    return best


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("job")
    ap.add_argument("--slosh", default=os.path.join(os.path.dirname(__file__), "..", "build", "cli", "slosh"))
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        data = os.path.join(tmp, "perf.data")
        subprocess.run(["perf", "record", "-q", "-o", data, args.slosh, "run", args.job, "--json",
                        os.path.join(tmp, "result.json"), "--quiet"], check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        annotate = subprocess.run(["perf", "annotate", "-i", data, "--stdio"], check=True,
                                  capture_output=True, text=True).stdout
    total = 0.0
    for name, ins in functions(annotate):
        if "groups<" not in name:
            continue
        found = hottest_loop(ins)
        if not found:
            continue
        share, body = found
        c = collections.Counter()
        loads = 0
        for _, _, op, arg in body:
            if ARITH.match(op): c["arithmetic"] += 1
            elif DIVIDER.match(op): c["sqrt/div"] += 1
            elif COMPARE.match(op): c["compare"] += 1
            elif SHUFFLE.match(op) and "(" not in arg: c["shuffle"] += 1
            if op.startswith("movslq"): loads += 1
        entries = loads  # one index load per entry (the records of an entry share it)
        fp = sum(c.values())
        cycles = fp / 2.0 * 8.0 / entries
        total += cycles
        pass_name = re.search(r"Pass\)(\d)", name)
        label = {"0": "fused", "1": "gradient", "2": "continuity", "3": "force"}.get(pass_name.group(1) if pass_name else "", "?")
        print(f"{label} pass: loop of {len(body)} instructions "
              f"for {entries} entries ({share:.0f} % of the pass), {dict(c)}: "
              f"{fp} floating-point instructions, at least {cycles:.1f} cycles per 8 entries")
    print(f"all passes: at least {total:.1f} cycles per 8 entries of each pass")


if __name__ == "__main__":
    sys.exit(main())
