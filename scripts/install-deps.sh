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

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$p")
done
[[ ${#missing[@]} -eq 0 ]] && exit 0

if [[ $(id -u) -eq 0 ]]; then as_root=(); else as_root=(sudo); fi
echo "install-deps: installing ${missing[*]}" >&2
"${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -q
"${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
