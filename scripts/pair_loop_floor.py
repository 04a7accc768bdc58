#!/usr/bin/env python3
"""The pipes' floor of the pair loop's passes (docs/performance.md).

Runs a job under `perf record` with the built CLI, reads `perf annotate` of each pass of the
pair loop (`groups<...>`), takes its hot inner loop (the innermost backward jump holding half
the pass's samples or more) and counts its floating-point instructions: the
arithmetic (add, sub, mul, max, min), the square roots, the divisions, the compares and the
shuffles (vshuff64x2, vpermt2pd, vperm*, vinsert*, valign*, with a memory operand or not:
vinsertf64x4 from memory takes a shuffle's slots beside arithmetic, bench_pipes) and the in-lane
unpacks (vunpck*). The floor of
a loop is what its floating-point instructions need of the pipes at the least, whatever else it
does (loads, index arithmetic and branches run on other ports), on this machine's AMD EPYC
(Zen 5: AVX-512 on four 512-bit pipes), as bench/bench_pipes.cpp measures them (22 Dec 2026):
vaddpd and vmulpd two a cycle each and 3.8 a cycle mixed, vpermt2pd two a cycle alone but only
2.3 a cycle mixed with additions or multiplications, vunpcklpd four a cycle alone but, a third of
a mix with additions and multiplications, 3.1 a cycle (vshuff64x2 2.6, vinsertf64x4 from
memory 2.8), a square root 7.5 cycles and a division 4.0 cycles of the divider (11.6 both). So
a loop needs at least
    max((2 shuffles + unpacks + arithmetic + compares + square roots + divisions) / 4,
        7.5 square roots + 4.0 divisions)
cycles: four pipes, a shuffle taking two of their slots and every other instruction one (the
measured mixes run 6-30 % slower than this bound, the unpacks' the most), and the divider. The
entries per iteration are the lanes of the loop's vectors times the groups it steps (16 in the
two-group loop, 8 otherwise), read off the loop's own index loads.

  scripts/pair_loop_floor.py JOB.json [--slosh build/cli/slosh]
  scripts/pair_loop_floor.py --object build/core/CMakeFiles/slosh_core.dir/src/sph/pair_forces_avx512.cpp.o

The first needs perf (Debian: linux-perf) and a build in ./build. The second needs objdump
alone: it reads every instantiation of the pass in the object file (kernel, density diffusion,
artificial viscosity, pass) and takes, without samples, the innermost loop with the most
floating-point instructions, which is the one the first finds hot (the two-group loop on
AVX-512); tests/bench/check_pair_loop_floor.py checks docs/performance.md against it.
"""
import argparse
import collections
import os
import re
import subprocess
import sys
import tempfile

ARITH = re.compile(r"^v(add|sub|mul|max|min)pd$")
SQRT = re.compile(r"^vsqrtpd$")
DIV = re.compile(r"^vdivpd$")
# bench_pipes on this machine (above): the divider's cycles for each, and a shuffle's pipe slots
SQRT_CYCLES, DIV_CYCLES, SHUFFLE_SLOTS, PIPES = 7.5, 4.0, 2, 4
# an in-lane unpack's slots: one, as alone it runs four a cycle (a third of a mix with additions
# and multiplications it takes 1.9, so one keeps the floor below what the mix runs at)
UNPACK_SLOTS = 1
COMPARE = re.compile(r"^vcmp[a-z]*pd$")
UNPACK = re.compile(r"^vunpck")
SHUFFLE = re.compile(r"^v(shuf|perm|insert|valign)")


def functions(listing, header, instruction):
    """(name, [(percent, address, mnemonic, operands)]) per function of a disassembly listing:
    `header` matches a function's first line (its name in group 1), `instruction` an
    instruction's line (percent, address, mnemonic and operands in the groups named so; a
    listing without samples has no percent)."""
    out, cur = [], None
    for line in listing.splitlines():
        m = re.match(header, line)
        if m:
            cur = (m.group(1), [])
            out.append(cur)
            continue
        m = re.match(instruction, line)
        if m and cur is not None:
            d = m.groupdict()
            cur[1].append((float(d.get("percent") or 0.0), int(d["address"], 16), d["op"], d["args"]))
    return out


ANNOTATE = (r"\s+:\s+\d+\s+[0-9a-f]+ <(.*)>:$",
            r"\s+(?P<percent>[0-9.]+)\s+:\s+(?P<address>[0-9a-f]+):\s+(?P<op>\S+)\s*(?P<args>.*)$")
OBJDUMP = (r"[0-9a-f]+ <(.*)>:$", r"\s+(?P<address>[0-9a-f]+):\s+(?P<op>\S+)\s*(?P<args>.*)$")


def loops(ins):
    """The loops of a function: (first, last) instruction indices of each backward jump."""
    addr = [i[1] for i in ins]
    out = []
    for k, (_, a, op, arg) in enumerate(ins):
        m = re.match(r"([0-9a-f]+)", arg)
        if op.startswith("j") and m and int(m.group(1), 16) < a and int(m.group(1), 16) in addr:
            out.append((addr.index(int(m.group(1), 16)), k))
    return out


def hottest_loop(ins):
    """The innermost loop holding half the function's samples or more: (share, body)."""
    best = None
    for first, last in loops(ins):
        body = ins[first: last + 1]
        share = sum(b[0] for b in body)
        if share >= 50.0 and (best is None or len(body) < len(best[1])):
            best = (share, body)
    return best


def widest_inner_loop(ins):
    """The innermost loop (one holding no other) with the most floating-point instructions."""
    found = loops(ins)
    inner = [(s, e) for s, e in found
             if not any(s <= s2 and e2 <= e and (s2, e2) != (s, e) for s2, e2 in found)]
    best = None
    for s, e in inner:
        body = ins[s: e + 1]
        fp = sum(1 for _, _, op, arg in body if classify(op, arg))
        if best is None or fp > best[0]:
            best = (fp, body)
    return best[1] if best else None


def classify(op, arg):
    if ARITH.match(op): return "arithmetic"
    if SQRT.match(op): return "sqrt"
    if DIV.match(op): return "div"
    if COMPARE.match(op): return "compare"
    if UNPACK.match(op): return "unpack"
    if SHUFFLE.match(op): return "shuffle"
    return None


def floor_cycles(c):
    """The pipes' and the divider's floor of a loop of counts c, in cycles."""
    slots = (SHUFFLE_SLOTS * c["shuffle"] + UNPACK_SLOTS * c["unpack"] + c["arithmetic"] +
             c["compare"] + c["sqrt"] + c["div"])
    return max(slots / PIPES, SQRT_CYCLES * c["sqrt"] + DIV_CYCLES * c["div"])


def mix(body):
    """(counts by kind, entries per iteration, floor in cycles per 8 entries)."""
    c = collections.Counter(k for k in (classify(op, arg) for _, _, op, arg in body) if k)
    entries = sum(1 for _, _, op, _ in body if op.startswith("movslq"))  # one index an entry
    return c, entries, floor_cycles(c) * 8.0 / entries


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("job", nargs="?")
    ap.add_argument("--slosh", default=os.path.join(os.path.dirname(__file__), "..", "build", "cli", "slosh"))
    ap.add_argument("--object")
    args = ap.parse_args()
    if args.object:
        listing = subprocess.run(["objdump", "-d", "--no-show-raw-insn", "-C", args.object],
                                 check=True, capture_output=True, text=True).stdout
        for name, ins in functions(listing, *OBJDUMP):
            m = re.search(r"^double .*groups<slosh::core::(\w+), (true|false), (true|false), \(slosh::core::sph::Pass\)(\d)>\(", name)
            if not m:
                continue
            body = widest_inner_loop(ins)
            if not body:
                continue
            c, entries, cycles = mix(body)
            print(f"{m.group(1)} diffusion={m.group(2)} artificial={m.group(3)} pass={m.group(4)}: "
                  f"{sum(c.values())} floating-point instructions for {entries} entries, "
                  f"{sum(c.values()) * 8 // entries} per 8 entries, {dict(sorted(c.items()))}, "
                  f"at least {cycles:.2f} cycles per 8 entries")
        return 0
    if not args.job:
        ap.error("a job, or --object")
    with tempfile.TemporaryDirectory() as tmp:
        data = os.path.join(tmp, "perf.data")
        subprocess.run(["perf", "record", "-q", "-o", data, args.slosh, "run", args.job, "--json",
                        os.path.join(tmp, "result.json"), "--quiet"], check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        annotate = subprocess.run(["perf", "annotate", "-i", data, "--stdio"], check=True,
                                  capture_output=True, text=True).stdout
    total = 0.0
    for name, ins in functions(annotate, *ANNOTATE):
        if "groups<" not in name:
            continue
        found = hottest_loop(ins)
        if not found:
            continue
        share, body = found
        c, entries, cycles = mix(body)
        fp = sum(c.values())
        total += cycles
        pass_name = re.search(r"Pass\)(\d)", name)
        label = {"0": "fused", "1": "gradient", "2": "continuity", "3": "force"}.get(pass_name.group(1) if pass_name else "", "?")
        print(f"{label} pass: loop of {len(body)} instructions "
              f"for {entries} entries ({share:.0f} % of the pass), {dict(sorted(c.items()))}: "
              f"{fp} floating-point instructions, at least {cycles:.2f} cycles per 8 entries")
    print(f"all passes: at least {total:.2f} cycles per 8 entries of each pass")


if __name__ == "__main__":
    sys.exit(main())
