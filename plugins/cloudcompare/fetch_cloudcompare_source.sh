#!/usr/bin/env bash
# fetch_cloudcompare_source.sh OUTDIR STAMP
# Debian ships no CloudCompare headers; its source package has them. Downloads the source package of the
# installed cloudcompare (same version, from the archive apt installed it from) with a private sources
# list, lists folder and cache under OUTDIR, so the system's apt configuration is never touched; unpacks it
# to OUTDIR/src with Debian's patches; writes CCCoreLibExport.h (generated at CloudCompare's configure
# time, so not in the tarball); touches STAMP.
set -euo pipefail
out=$1
stamp=$2

version=$(dpkg-query -W -f='${Version}' cloudcompare 2>/dev/null) ||
  { echo "fetch_cloudcompare_source: the cloudcompare package is not installed" >&2; exit 1; }
# The archive the installed binary came from: "500 URI SUITE/COMPONENT ARCH Packages" under "*** VERSION".
origin=$(apt-cache policy cloudcompare | awk -v v="$version" '
  $1 == "***" && $2 == v { found = 1; next }
  found && $NF == "Packages" { print $2, $3; exit }')
[[ -n "$origin" ]] || { echo "fetch_cloudcompare_source: no archive known for cloudcompare $version (apt-get update?)" >&2; exit 1; }
read -r uri suite_component <<<"$origin"
suite=${suite_component%%/*}
component=${suite_component#*/}

apt_dir=$out/apt
rm -rf "$apt_dir" "$out/src"
mkdir -p "$apt_dir/sources" "$apt_dir/lists/partial" "$apt_dir/cache/archives/partial" "$out/download"
echo "deb-src $uri $suite $component" >"$apt_dir/sources/cloudcompare-source.list"
apt_opts=(-q -o "Dir::Etc::SourceList=/dev/null" -o "Dir::Etc::SourceParts=$apt_dir/sources"
          -o "Dir::State::Lists=$apt_dir/lists" -o "Dir::Cache=$apt_dir/cache" -o "APT::Sandbox::User=root")
apt-get "${apt_opts[@]}" update >"$apt_dir/update.log" 2>&1 ||
  { cat "$apt_dir/update.log" >&2; echo "fetch_cloudcompare_source: apt-get update of the private source list failed" >&2; exit 1; }
(cd "$out/download" && apt-get "${apt_opts[@]}" source --download-only "cloudcompare=$version") >"$apt_dir/source.log" 2>&1 ||
  { cat "$apt_dir/source.log" >&2; echo "fetch_cloudcompare_source: apt-get source cloudcompare=$version failed" >&2; exit 1; }
dpkg-source --no-check -x "$out/download/cloudcompare_${version#*:}.dsc" "$out/src" >"$apt_dir/unpack.log" 2>&1 ||
  { cat "$apt_dir/unpack.log" >&2; echo "fetch_cloudcompare_source: dpkg-source -x failed" >&2; exit 1; }
rm -rf "$out/download" "$out"/cloudcompare_*.orig.tar.*  # dpkg-source leaves the tarball beside src

# What CMake's generate_export_header writes for a shared CC_CORE_LIB, seen from a client.
cat >"$out/src/CC/include/CCCoreLibExport.h" <<'HEADER'
#ifndef CC_CORE_LIB_EXPORT_H
#define CC_CORE_LIB_EXPORT_H
#define CC_CORE_LIB_API __attribute__((visibility("default")))
#define CC_CORE_LIB_NO_EXPORT __attribute__((visibility("hidden")))
#endif
HEADER
touch "$stamp"
