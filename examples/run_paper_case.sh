#!/usr/bin/env bash
# Runs the seed paper's case: 0.4 m x 0.4 m tank, 0.1 m of water, 900 particles, dt = 5e-5 s,
# the record scaled to 0.2457 g, snapshots at the paper's eight times (Figure 6).
#
#   examples/run_paper_case.sh [RECORD.AT2] [OUTDIR]
#
# With no record it uses the project's synthetic record (40 s). Results: OUTDIR/paper.{h5,xmf,
# json,csv} (default OUTDIR: ./out/paper).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
slosh="${SLOSH:-$here/../build/cli/slosh}"
record="${1:-}"
out="${2:-out/paper}"
mkdir -p "$out"
if [ -n "$record" ]; then
  record_json="{\"format\": \"at2\", \"path\": \"$(cd "$(dirname "$record")" && pwd)/$(basename "$record")\"}"
else
  record_json='{"synthetic": {"duration": 40.0, "dt": 0.01, "pga_g": 0.2457, "seed": 1}}'
fi
cat > "$out/job.json" <<JOB
{
  "tank":   {"length": 0.4, "breadth": 0.3, "height": 0.4, "fill_height": 0.1},
  "fluid":  {"density": 1000.0, "viscosity": 0.001},
  "excitation": {"record": $record_json, "scale_to_pga": 0.2457, "start": 0.0, "end": 40.0},
  "numerics": {"preset": "paper"},
  "output": {"interval": 0.01,
             "probes": [{"name": "left", "x": 0.01}, {"name": "centre", "x": 0.2},
                        {"name": "right", "x": 0.39}],
             "snapshots": [24.235, 24.71, 24.97, 25.19, 25.79, 26.51, 28.825, 29.26]}
}
JOB
exec "$slosh" run "$out/job.json" -o "$out/paper.h5" --json "$out/paper.json" --csv "$out/paper.csv"
