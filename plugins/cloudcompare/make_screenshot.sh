#!/usr/bin/env bash
# make_screenshot.sh BUILD_DIR [OUT.png]
# Remakes docs/cloudcompare.png (or OUT.png): the real /usr/bin/CloudCompare under Xvfb with the qVolChange
# just built in BUILD_DIR, after its menu action on two generated survey dates, both clouds coloured by
# change_score, the console showing the detector's report and the volumes. Needs the targets
# volchange-make-scene and QVOLCHANGE_PLUGIN built in BUILD_DIR, and cloudcompare, xvfb, xauth,
# xdotool, imagemagick, jq (scripts/install-deps.sh). No root and nothing outside a temporary folder is
# touched: CloudCompare runs with a private HOME, XDG_CONFIG_HOME (a fresh profile, hence the default window
# layout the mouse positions below rely on) and XDG_DATA_HOME (where it finds the plugin).
set -euo pipefail

# The GUI is driven through keyboard focus, and without a window manager nobody gives the main window the
# focus back when a dialog closes: every step re-focuses it. Runs inside xvfb-run (see the end).
drive_gui() {
  local work=$1 shot=$2 win
  timeout -k 5 240 /usr/bin/CloudCompare "$work/pair.bin" >"$work/cloudcompare-gui.log" 2>&1 &
  cc_pid=$!
  trap 'kill "$cc_pid" 2>/dev/null || true; wait "$cc_pid" 2>/dev/null || true' EXIT
  fail() {
    import -window root "$work/failed.png" 2>/dev/null || true
    echo "make_screenshot: $1 (screen at that moment: $work/failed.png)" >&2
    exit 1
  }
  win=$(timeout 60 xdotool search --sync --onlyvisible --name '^CloudCompare v') ||
    fail "CloudCompare's main window did not appear"
  xdotool windowmove "$win" 0 0 windowsize "$win" 1600 1000
  sleep 3  # the first paint of the clouds and the layout of the resized window

  # Select both clouds: focus the DB tree (a click on its empty part), then select all of it; the
  # action keeps only the point clouds.
  xdotool mousemove 175 250 click 1
  xdotool key ctrl+a
  # Plugins is the menu left of "3D &Views"; a third-party action comes last in it.
  xdotool key alt+v Left Up Return
  timeout 30 xdotool search --sync --onlyvisible --name '^Volumetric change \(volchange\)$' >/dev/null ||
    fail "the qVolChange dialog did not open (action disabled: were two clouds selected?)"
  xdotool key Return  # OK, every value automatic
  while xdotool search --onlyvisible --name '^Volumetric change \(volchange\)$' >/dev/null; do sleep 0.2; done
  # The comparison runs in the GUI thread: the About box opens only once it is done.
  xdotool windowfocus "$win" key alt+h Down Return
  timeout 180 xdotool search --sync --onlyvisible --name '^About CloudCompare$' >/dev/null ||
    fail "CloudCompare did not come back from the comparison"
  xdotool key Escape
  sleep 0.5
  # The reference cloud alone selected, so that its colour scale and properties are shown.
  xdotool windowfocus "$win" key Home Down
  sleep 0.5
  xdotool key shift+c
  xdotool mousemove 20 585 click 1  # "Iso 1" (front isometric) in the left view toolbar
  xdotool mousemove 845 448 click 4 click 4  # zoom in, over the middle of the 3D view
  xdotool mousemove 1599 999
  sleep 2
  import -window root -strip "$shot"
}

if [[ ${1:-} == --drive-gui ]]; then
  drive_gui "$2" "$3"
  exit
fi

[[ $# -ge 1 && $# -le 2 ]] || { echo "usage: $0 BUILD_DIR [OUT.png]" >&2; exit 2; }
build=$(cd "$1" && pwd)
source_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
out=${2:-$source_dir/docs/cloudcompare.png}
plugin=$build/lib/cloudcompare/plugins/libQVOLCHANGE_PLUGIN.so
for f in /usr/bin/CloudCompare "$build/bin/volchange-make-scene" "$plugin"; do
  [[ -x $f || -f $f ]] || { echo "make_screenshot: $f is missing (cloudcompare installed? targets built?)" >&2; exit 1; }
done
for tool in xvfb-run xdotool import jq; do
  command -v "$tool" >/dev/null || { echo "make_screenshot: $tool is missing (scripts/install-deps.sh)" >&2; exit 1; }
done

work=$(mktemp -d /tmp/volchange-screenshot.XXXXXX)
keep_work=0
trap '[[ $keep_work == 1 ]] || rm -rf "$work"' EXIT
mkdir -p "$work/home" "$work/config" "$work/data/CCCorp/CloudCompare/plugins" "$work/runtime"
chmod 700 "$work/runtime"
cp "$plugin" "$work/data/CCCorp/CloudCompare/plugins/"
export HOME=$work/home XDG_CONFIG_HOME=$work/config XDG_DATA_HOME=$work/data XDG_RUNTIME_DIR=$work/runtime

# One pair of dates of the synthetic demolition, a few 100k points each; it prints the analytic volumes.
"$build/bin/volchange-make-scene" --quiet --out "$work/scene" --pair-points 300000 --format ply
read -r reference target < <(awk -F, 'NR > 1 { printf "%s ", $2 } END { print "" }' "$work/scene/manifest.csv")

# Both dates in one BIN file, which the GUI opens without the PLY and global-shift dialogs. The reference
# gets the scene's own shift (its origin); the later date is shifted 100 m further along x per unit of site
# scale (the site is about 80 m x 70 m at scale 1), so that CloudCompare shows the two side by side and the
# plugin has to bring them back into one frame through their global shifts. CloudCompare's local
# coordinates are global + shift. The same process runs -VOLCHANGE, for the numbers in text.
read -r x y z x_later < <(jq -r '[-.shift[0], -.shift[1], -.shift[2], -.shift[0] + 100 * .options.scale] | @tsv' \
  "$work/scene/truth.json")
QT_QPA_PLATFORM=offscreen timeout -k 5 300 /usr/bin/CloudCompare -SILENT -NO_TIMESTAMP -AUTO_SAVE OFF \
  -O -GLOBAL_SHIFT "$x" "$y" "$z" "$work/scene/$reference" -O -GLOBAL_SHIFT "$x_later" "$y" "$z" "$work/scene/$target" \
  -C_EXPORT_FMT BIN -SAVE_CLOUDS ALL_AT_ONCE FILE "$work/pair.bin" -VOLCHANGE >"$work/cloudcompare-batch.log" 2>&1 ||
  { cat "$work/cloudcompare-batch.log" >&2; echo "make_screenshot: CloudCompare in batch mode failed" >&2; exit 1; }
[[ -s $work/pair.bin ]] || { cat "$work/cloudcompare-batch.log" >&2; echo "make_screenshot: no $work/pair.bin" >&2; exit 1; }
echo "CloudCompare -VOLCHANGE on the same two clouds:"
grep -E '^(HierarchicalOctreeComparator|\[qVolChange\])' "$work/cloudcompare-batch.log" | sed 's/^/  /'

keep_work=1  # on failure, the logs and the last screen stay for a look
timeout -k 10 400 xvfb-run -a -s "-screen 0 1600x1000x24" bash "${BASH_SOURCE[0]}" --drive-gui "$work" "$work/screen.png" ||
  { echo "make_screenshot: the GUI run failed; logs in $work" >&2; exit 1; }
keep_work=0
# Written beside OUT, then renamed over it: a failed copy never replaces the picture.
cp "$work/screen.png" "$out.tmp.$$"
mv -f "$out.tmp.$$" "$out"
echo "wrote $out"
