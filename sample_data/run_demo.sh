#!/usr/bin/env bash
# make demo: `volchange series` on the sample demolition series, then the measured volumes beside the
# scene's analytic ones. Usage: sample_data/run_demo.sh BUILD_DIR
set -euo pipefail

build_dir=${1:?usage: run_demo.sh BUILD_DIR}
build_dir=$(cd "$build_dir" && pwd)
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
volchange="$build_dir/bin/volchange"
data="$here/demolition"
out="$build_dir/demo"

fail() { echo "run_demo: $*" >&2; exit 1; }
[[ -x "$volchange" ]] || fail "$volchange is missing: build first (make build)"
"$volchange" series --help >/dev/null 2>&1 || fail "this volchange has no 'series' command yet"

if [[ ! -f "$data/manifest.csv" ]]; then
  # The series is generated, not stored: make it once with the scene generator's defaults.
  make_scene="$build_dir/bin/volchange-make-scene"
  [[ -x "$make_scene" ]] || fail "$data/manifest.csv is missing and $make_scene is not built"
  data="$build_dir/demo-data/demolition"
  if [[ ! -f "$data/manifest.csv" ]]; then
    echo "run_demo: generating the demolition series in $data"
    "$make_scene" --out "$data"
  fi
fi

echo "run_demo: volchange series $data/manifest.csv -o $out"
start=$(date +%s)
"$volchange" series "$data/manifest.csv" -o "$out" --quiet
echo "run_demo: series took $(( $(date +%s) - start )) s"

if [[ -f "$data/truth.json" ]]; then
  echo
  echo "measured vs analytic (truth.json):"
  # truth.json is nlohmann-json output (sorted keys, one per line): pick each interval's fields.
  awk -v csv="$out/volumes.csv" '
    BEGIN {
      while ((getline line < csv) > 0) {
        if (line ~ /^from,/) continue
        split(line, f, ","); key = f[1] "," f[2]; removed[key] = f[4]; added[key] = f[5]
      }
      printf "%-10s  %-10s  %12s  %12s  %8s  %12s  %12s\n", "from", "to", "removed_m3", "truth", "error", "added_m3", "truth"
    }
    /"intervals"/ { inside = 1 }
    inside && /"added_m3":/   { v = $2; gsub(/,/, "", v); a = v }
    inside && /"removed_m3":/ { v = $2; gsub(/,/, "", v); r = v }
    inside && /"from":/       { v = $2; gsub(/[",]/, "", v); from = v }
    inside && /"to":/         { v = $2; gsub(/[",]/, "", v); key = from "," v
      if (key in removed) {
        err = r > 0 ? sprintf("%+.2f%%", 100 * (removed[key] - r) / r) : "-"
        printf "%-10s  %-10s  %12.2f  %12.2f  %8s  %12.2f  %12.2f\n", from, v, removed[key], r, err, added[key], a
      }
    }' "$data/truth.json"
fi
echo
echo "outputs in $out:"
echo "  volumes.csv volumes.json volumes.svg changes_by_date.ply changes_top.png changes_oblique.png"
echo "  one folder per interval, as volchange detect writes (reference.ply target.ply changed_voxels.ply changes.json height_change.tif/.csv report.txt)"
