#!/bin/bash
# dump_results.sh BIN_DIR OUT_DIR [PAIR_DIR]
#
# Dumps what the detector decides, with the timings masked, so that a speed-up can be shown not to change
# any result: `diff -r` two dumps made by two builds (before / after) and expect no output.
#   - the 500k demolition pair (volchange-make-scene --pair-points 500000 --format ply, written once to
#     PAIR_DIR): every file `volchange detect` writes (per-point flags and scores, changed voxels,
#     changes.json, the raster), report.txt and changes.json with their seconds masked;
#   - bench_families --seeds 1-3 --no-anchors --verbose (all families: P / R / F1, FP / FN by point class);
#   - detection_breakdown --seed 1, 2, 3 (the demolition series: per-class errors, depths, volumes).
# Usage: bench/detection/dump_results.sh build/bin /tmp/before; (change, rebuild);
#        bench/detection/dump_results.sh build/bin /tmp/after; diff -r /tmp/before /tmp/after
set -euo pipefail
bin=$(cd "$1" && pwd)
out=$2
pair=${3:-${TMPDIR:-/tmp}/volchange_pair500k}
mkdir -p "$out"
# Timings: "1.234 s", "seconds": 0.123 in JSON, the report's depth table's last column, and the last
# column of bench_families' rows (seconds per run).
mask() {
  sed -E -e 's/[0-9]+\.[0-9]+ s([^a-z0-9]|$)/T s\1/g' -e 's/("[a-z_]*seconds"): [0-9.e+-]+/\1: T/' \
    -e 's/^( +[0-9]+ +[0-9.]+ +[0-9.e+]+ +[0-9]+ +[0-9]+ +[0-9]+) +[0-9.]+$/\1 T/'
}
if [ ! -f "$pair/2021-03-25.ply" ]; then
  "$bin/volchange-make-scene" --out "$pair" --pair-points 500000 --format ply --quiet > /dev/null
fi
rm -rf "$out/pair500k"
"$bin/volchange" detect "$pair/2021-03-16.ply" "$pair/2021-03-25.ply" -o "$out/pair500k" --quiet > /dev/null
for f in report.txt changes.json; do mask < "$out/pair500k/$f" > "$out/pair500k/$f.masked" && rm "$out/pair500k/$f"; done
# Both benches exit 1 while the targets do not hold: their output is what is compared.
{ "$bin/bench_families" --seeds 1-3 --no-anchors --verbose || true; } | mask |
  sed -E '/volchange \(defaults\)/s/ +[0-9]+\.[0-9]+$/ T/' > "$out/families.txt"
for seed in 1 2 3; do
  { "$bin/detection_breakdown" --seed "$seed" || true; } | mask > "$out/breakdown_$seed.txt"
done
