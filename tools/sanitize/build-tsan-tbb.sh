#!/usr/bin/env bash
# Builds oneTBB's libtbb.so.12 under ThreadSanitizer into build-tsan-tbb/lib,
# from the Debian source package of the installed libtbb12 (same version as
# the headers the project compiles against, so nothing else is rebuilt). The
# tsan test preset puts that folder first on LD_LIBRARY_PATH, for visatec and
# for OpenCV alike.
#
# Why: Debian's libtbb is not instrumented, so TSan cannot see the
# synchronisation inside oneTBB's scheduler (its task pools and waits are
# atomics compiled without TSan): every hand-over of data from one flow-graph
# task to the next, even oneTBB's own task objects, reads as a data race.
# With an instrumented libtbb those hand-overs are seen, and what TSan reports
# is real.
#
#   tools/sanitize/build-tsan-tbb.sh      # once; tools/sanitize.sh tsan runs it when the library is missing
#
# Needs Debian's package sources reachable (apt-get source, with a private
# package list: the system's apt configuration is not touched) and dpkg-dev.
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$PWD
out=$root/build-tsan-tbb
jobs=${JOBS:-2}
version=$(dpkg-query -W -f='${Version}' libtbb12)
[[ -n $version ]] || { echo "build-tsan-tbb: libtbb12 is not installed" >&2; exit 1; }
if [[ -f $out/lib/libtbb.so.12 && $(cat "$out/version" 2>/dev/null) == "$version" ]]; then
  echo "build-tsan-tbb: $out/lib/libtbb.so.12 ($version) is there"; exit 0
fi
rm -rf "$out"; mkdir -p "$out/apt/lists/partial" "$out/source"
cat >"$out/apt/sources.list" <<EOF
deb-src http://deb.debian.org/debian $(. /etc/os-release; echo "$VERSION_CODENAME") main
deb-src http://deb.debian.org/debian-security $(. /etc/os-release; echo "$VERSION_CODENAME")-security main
EOF
apt_options=(-o Dir::Etc::SourceList="$out/apt/sources.list" -o Dir::Etc::SourceParts=/dev/null
             -o Dir::State::Lists="$out/apt/lists" -o Dir::Cache="$out/apt/cache")
apt-get "${apt_options[@]}" update -qq
(cd "$out/source" && apt-get "${apt_options[@]}" source -qq "onetbb=$version")
src=$(find "$out/source" -mindepth 1 -maxdepth 1 -type d -name 'onetbb-*' | head -1)
[[ -d $src ]] || { echo "build-tsan-tbb: no onetbb source unpacked in $out/source" >&2; exit 1; }
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
cmake -S "$src" -B "$out/build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=g++ \
  -DTBB_SANITIZE=thread -DTBB_TEST=OFF -DTBB_EXAMPLES=OFF -DTBBMALLOC_BUILD=OFF -DTBB_STRICT=OFF \
  "${launcher[@]}" >/dev/null
nice -n 5 cmake --build "$out/build" -j"$jobs" --target tbb
mkdir -p "$out/lib"
cp -P "$(find "$out/build" -name 'libtbb.so.12*' -type f | head -1)" "$out/lib/"
(cd "$out/lib" && ln -sf libtbb.so.12.* libtbb.so.12)
echo "$version" >"$out/version"
echo "build-tsan-tbb: $out/lib/libtbb.so.12 ($version)"
