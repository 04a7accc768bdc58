#!/usr/bin/env python3
"""docs/performance.md's table of the pipes' floors against the built pair loop: for each
preset, the floating-point instructions per eight entries of each of its passes and each
pass's floor in cycles per eight entries, as scripts/pair_loop_floor.py --object counts and
bounds them in the AVX-512 object file of this build.

  check_pair_loop_floor.py PROJECT_DIR OBJECT_FILE
"""
import re
import subprocess
import sys

# the preset's passes: (kernel, density diffusion, pass) of the pair loop's instantiation
PRESETS = {
    "paper": [("SpikyKernel", "false", "0")],
    "fast": [("WendlandC2Kernel", "true", p) for p in "123"],
    "accurate": [("WendlandC2Kernel", "false", p) for p in "123"],
}


def main():
    project, obj = sys.argv[1], sys.argv[2]
    out = subprocess.run([sys.executable, f"{project}/scripts/pair_loop_floor.py", "--object", obj],
                         check=True, capture_output=True, text=True).stdout
    built = {}
    for line in out.splitlines():
        m = re.match(r"(\w+) diffusion=(\w+) artificial=false pass=(\d): \d+ floating-point "
                     r"instructions for \d+ entries, (\d+) per 8 entries, .*at least ([0-9.]+) "
                     r"cycles per 8 entries", line)
        if m:
            built[(m.group(1), m.group(2), m.group(3))] = (int(m.group(4)), float(m.group(5)))
    doc = open(f"{project}/docs/performance.md").read()
    section = doc[doc.index("### The pipes' floors, per preset"):]
    failed = False
    for preset, passes in PRESETS.items():
        row = re.search(rf"^\| {preset} \| [^|]+ \| ([0-9, ]+)[^|]*\| ([^|]+)\|", section, re.M)
        if not row:
            print(f"FAIL: no row for {preset}")
            failed = True
            continue
        documented = [int(v) for v in re.findall(r"\d+", row.group(1))]
        counted = [built[p][0] if p in built else None for p in passes]
        print(f"{preset}: documented {documented}, built {counted}")
        if documented != counted:
            print(f"FAIL: {preset}: the docs say {documented} floating-point instructions per 8 "
                  f"entries, the build has {counted} (rerun scripts/pair_loop_floor.py)")
            failed = True
        # the floor column: each pass's cycles (then their sum after "=", for several passes)
        floors = [float(v) for v in re.findall(r"[0-9]+(?:\.[0-9]+)?", row.group(2).split("=")[0])]
        bounded = [built[p][1] if p in built else None for p in passes]
        print(f"{preset}: documented floors {floors}, built {bounded}")
        if len(floors) != len(bounded) or any(b is None or abs(f - b) > 0.005
                                               for f, b in zip(floors, bounded)):
            print(f"FAIL: {preset}: the docs give floors of {floors} cycles per 8 entries, the "
                  f"build's are {bounded} (rerun scripts/pair_loop_floor.py)")
            failed = True
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
