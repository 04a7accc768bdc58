#!/usr/bin/env bash
# Runs every bench_validate case and bench_speed_vs_accuracy in a mode (--smoke: seconds, checks
# the pipeline; --quick: minutes) into a temporary folder and checks that each exits 0 and writes
# its CSV and SVG files. Exit 77 (skipped) when the reference data folder is absent.
#   run_benches.sh BENCH_VALIDATE BENCH_SPEED SHARED_DIR --smoke|--quick
set -euo pipefail
validate=$1 speed=$2 shared=$3 mode=$4
data=$shared/data
for f in validation/faltinsen2000_fig7_digitized.csv validation/bouscasse2013_series5_fig19_digitized.csv \
         ground_motions/I-ELC180.AT2; do
  if [[ ! -f $data/$f ]]; then echo "skipped: $data/$f not available"; exit 77; fi
done
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$validate" linear "$mode" --out "$out"
"$validate" faltinsen "$mode" --out "$out" --data "$data/validation/faltinsen2000_fig7_digitized.csv"
"$validate" bouscasse "$mode" --out "$out" --data "$data/validation/bouscasse2013_series5_fig19_digitized.csv"
"$validate" paper "$mode" --out "$out" --record "$data/ground_motions/I-ELC180.AT2"
"$validate" resolution "$mode" --out "$out"
"$speed" all "$mode" --out "$out" --data "$data/validation/faltinsen2000_fig7_digitized.csv"
"$speed" violent "$mode" --out "$out"
# a resumed sweep keeps the ensemble means and recomputes the same errors against the reference
mkdir -p "$out/resumed"
"$speed" violent "$mode" --out "$out/resumed" --resume "$out/speed_violent.csv"
cmp -s "$out/speed_violent.csv" "$out/resumed/speed_violent.csv" ||
  { echo "the resumed violent sweep differs"; diff "$out/speed_violent.csv" "$out/resumed/speed_violent.csv"; exit 1; }
for f in validate_linear.csv validate_linear.svg validate_faltinsen.csv validate_faltinsen.svg \
         validate_bouscasse.csv validate_bouscasse.svg validate_paper.csv validate_resolution.csv \
         validate_paper_snapshots.svg speed_linear.csv speed_linear.svg speed_faltinsen.csv \
         speed_faltinsen.svg speed_violent.csv speed_violent.svg speed_violent_force.svg; do
  [[ -s $out/$f ]] || { echo "missing or empty: $f"; exit 1; }
done
for f in "$out"/*.svg; do
  head -c 5 "$f" | grep -q '<?xml' || { echo "not an SVG: $f"; exit 1; }
  tail -c 8 "$f" | grep -q '</svg>' || { echo "unterminated SVG: $f"; exit 1; }
done
# a missing data file is reported by name with a non-zero exit
if "$validate" faltinsen --smoke --out "$out" --data "$out/absent.csv" 2> "$out/err.txt"; then
  echo "an absent data file was accepted"; exit 1
fi
grep -q "absent.csv" "$out/err.txt" || { echo "the error does not name the file"; exit 1; }
if "$speed" violent --smoke --out "$out" --reference "$out/absent.json" 2> "$out/err.txt"; then
  echo "an absent reference was accepted"; exit 1
fi
grep -q "absent.json" "$out/err.txt" || { echo "the error does not name the reference"; exit 1; }
echo "benches ran ($mode)"
