#!/usr/bin/env bash
# LAZ decoding speed: whole-process `volchange convert IN.laz OUT.las` against laz-perf (LASzip compiled to
# WebAssembly, npm) decoding the same file in node, runs alternated, medians of wall and CPU (user+sys)
# time. Files: the 697,721-point format-8 file of ../shared/data/laz, the LAZ volchange writes of it, and a
# format-6 LAZ of the same points volchange writes.
# Also volchange at --threads 1 and 2 (the decoding's scaling). Nothing is written outside a temp folder.
# Usage: bench/laz/bench_laz.sh [BUILD_DIR] [RUNS]      (laz-perf from .deps/node: scripts/install-deps.sh)
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$root/build}
runs=${2:-5}
volchange=$build/bin/volchange
shared=${VOLCHANGE_SHARED_DIR:-$root/../shared}
export NODE_PATH=$root/.deps/node/node_modules
[[ -x $volchange ]] || { echo "bench_laz: $volchange is not built" >&2; exit 1; }
[[ -d $NODE_PATH/laz-perf ]] || { echo "bench_laz: laz-perf is not installed ($NODE_PATH): run scripts/install-deps.sh" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# Prints "wall cpu" of one run of the command.
measure() {
  local start end
  start=$(date +%s.%N)
  /usr/bin/time -f "%U %S" -o "$tmp/time" "$@" > /dev/null 2>&1
  end=$(date +%s.%N)
  awk -v s="$start" -v e="$end" '{printf "%.3f %.3f\n", e - s, $1 + $2}' "$tmp/time"
}
median() { sort -n | awk '{v[NR]=$1} END {print (NR % 2) ? v[(NR+1)/2] : (v[NR/2] + v[NR/2+1]) / 2}'; }

big=$shared/data/laz/las_with_several_extra_byte_bloc.laz
[[ -f $big ]] || { echo "bench_laz: $big is absent" >&2; exit 1; }
"$volchange" convert -q "$big" "$tmp/own.laz"
# A format-6 LAZ of the same points written by volchange: the PLY without colour, NIR and confidence but with
# a scanner channel (a LAS 1.4 field), which the writer stores as point format 6.
"$volchange" convert -q --ascii "$big" "$tmp/big.ply"
awk 'BEGIN {h = 1} h && /^property/ {if (++p <= 11) print; next}
     h && /^end_header/ {print "property uchar scanner_channel"; print; h = 0; next}
     h {print; next} {for (i = 1; i <= 11; ++i) printf "%s ", $i; print 1}' "$tmp/big.ply" > "$tmp/f6.ply"
"$volchange" convert -q "$tmp/f6.ply" "$tmp/own_format6.laz"
rm -f "$tmp/big.ply" "$tmp/f6.ply"
echo "load: $(cut -d' ' -f1-3 /proc/loadavg)   runs: $runs"
printf "%-28s %-18s %9s %9s\n" file decoder wall_s cpu_s
for file in "$big" "$tmp/own.laz" "$tmp/own_format6.laz"; do
  name=$(basename "$file")
  : > "$tmp/v2"; : > "$tmp/v1"; : > "$tmp/lp"
  for ((i = 0; i < runs; ++i)); do
    measure "$volchange" convert -q --threads 2 "$file" "$tmp/out.las" >> "$tmp/v2"
    measure node "$root/bench/laz/lazperf_decode.js" "$file" "$tmp/out.rec" >> "$tmp/lp"
    measure "$volchange" convert -q --threads 1 "$file" "$tmp/out.las" >> "$tmp/v1"
  done
  for k in v2 v1 lp; do
    label=$([[ $k == v2 ]] && echo "volchange -j2" || ([[ $k == v1 ]] && echo "volchange -j1" || echo "laz-perf (node)"))
    printf "%-28s %-18s %9s %9s\n" "$name" "$label" "$(cut -d' ' -f1 "$tmp/$k" | median)" "$(cut -d' ' -f2 "$tmp/$k" | median)"
  done
  awk -v a="$(cut -d' ' -f1 "$tmp/lp" | median)" -v b="$(cut -d' ' -f1 "$tmp/v2" | median)" \
      -v c="$(cut -d' ' -f2 "$tmp/lp" | median)" -v d="$(cut -d' ' -f2 "$tmp/v2" | median)" \
      'BEGIN {printf "%-28s laz-perf / volchange -j2: wall %.2f x, cpu %.2f x\n", "", a / b, c / d}' name="$name"
done
