#!/usr/bin/env bash
# Installs the Debian 12 packages volchange needs, only those that are missing.
# Root runs apt-get directly; anyone else goes through sudo.
set -euo pipefail

packages=(
  build-essential cmake pkg-config ccache
  libeigen3-dev libpcl-dev libopenmpi-dev liboctomap-dev libceres-dev libopencv-dev
  libboost-program-options-dev libboost-filesystem-dev
  libgtest-dev libgmock-dev nlohmann-json3-dev libgdal-dev libexiv2-dev libnanoflann-dev
  # qVolChange (plugins/cloudcompare): the CloudCompare it loads into, Qt to build it, dpkg-source to unpack
  # the headers from Debian's source package; Xvfb, xdotool, ImageMagick and jq for its screenshot.
  cloudcompare qtbase5-dev libqt5opengl5-dev dpkg-dev xvfb xauth xdotool imagemagick jq
  # colmap: the registration tests load the exported model in `colmap model_analyzer`, the Strecha bench
  # runs its mapper. Its command-line tools need no display; on top of the packages above it adds 4 MB
  # (libfreeimage3 libjxr0 libraw20), ~25 s to unpack.
  colmap
)

# laz-perf (LASzip compiled to WebAssembly, from npm) is the independent LAZ decoder the LAZ tests and
# bench/laz check volchange against: node and npm from Debian unless some node is already there.
command -v npm > /dev/null 2>&1 || packages+=(nodejs npm)

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$p")
done
if [[ ${#missing[@]} -gt 0 ]]; then
  if [[ $(id -u) -eq 0 ]]; then as_root=(); else as_root=(sudo); fi
  echo "install-deps: installing ${missing[*]}" >&2
  "${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -q
  "${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# laz-perf into the project's ignored .deps/node (tests/common/test_laz.cpp and bench/laz find it there),
# pinned, so that nothing is fetched at test time.
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
if [[ ! -f $root/.deps/node/node_modules/laz-perf/package.json ]]; then
  echo "install-deps: installing laz-perf (npm) into $root/.deps/node" >&2
  mkdir -p "$root/.deps/node"
  npm install --prefix "$root/.deps/node" --no-audit --no-fund --loglevel=error laz-perf@0.0.7 > /dev/null
fi
