#!/usr/bin/env bash
# Builds the oneTBB runtime (libtbb.so.12) with -fsanitize=thread for the ThreadSanitizer step of
# scripts/test_full.sh, and prints the folder that holds it (put it first on LD_LIBRARY_PATH).
#
# Why: Debian's libtbb12 is not instrumented, so TSan cannot see the fork and join of any
# tbb::parallel_for and reports every hand-off of data into and out of a loop as a race (thousands of
# false reports, docs/input.md). The source is Debian's own: the upstream tarball of the version of
# libtbb-dev installed here, from deb.debian.org's pool, checked against the SHA-256 of Debian's
# .dsc. Same version and soname as the installed runtime, so nothing of ours is rebuilt; the headers
# stay Debian's. About 45 s on this 2-core machine; the result is kept in $out and reused.
#   scripts/tsan_onetbb.sh [OUT]   (default build-tsan/onetbb)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-build-tsan/onetbb}
version=$(dpkg-query -W -f='${Version}' libtbb-dev 2>/dev/null || true)
upstream=${version%%-*}
# Debian bookworm's onetbb_2021.8.0.orig.tar.xz (Checksums-Sha256 of onetbb_2021.8.0-2+deb12u1.dsc)
declare -A sha256=([2021.8.0]=7e9111b8bb59c8800bf6d0b06afe7b0891937443d2dae1ee1101c8e2ede6a7ef)
if [[ -z "$upstream" || -z "${sha256[$upstream]:-}" ]]; then
  echo "tsan_onetbb: libtbb-dev ${version:-is not installed}; this script knows the source of oneTBB 2021.8.0" \
       "(Debian 12) only: add the SHA-256 of Debian's onetbb_${upstream:-X}.orig.tar.xz to it" >&2
  exit 1
fi
lib=$out/lib
if [[ -f "$lib/libtbb.so.12" && -f "$out/VERSION" && "$(cat "$out/VERSION")" == "$upstream" ]]; then
  echo "$lib"; exit 0
fi
rm -rf "$out"; mkdir -p "$out"
tarball=$out/onetbb_$upstream.orig.tar.xz
url=http://deb.debian.org/debian/pool/main/o/onetbb/onetbb_$upstream.orig.tar.xz
curl -fsS -o "$tarball" "$url" || { echo "tsan_onetbb: cannot download $url" >&2; exit 1; }
echo "${sha256[$upstream]}  $tarball" | sha256sum -c --quiet - >&2 ||
  { echo "tsan_onetbb: $tarball does not match Debian's SHA-256; refusing to build it" >&2; exit 1; }
tar -C "$out" -xf "$tarball"
src=$out/oneTBB-$upstream
cmake -S "$src" -B "$out/build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTBB_SANITIZE=thread \
  -DTBB_TEST=OFF -DTBB_EXAMPLES=OFF -DTBB_STRICT=OFF -DTBBMALLOC_BUILD=OFF >"$out/cmake.log" 2>&1 ||
  { echo "tsan_onetbb: cmake failed (see $out/cmake.log)" >&2; exit 1; }
cmake --build "$out/build" --target tbb -j "$(nproc)" >"$out/build.log" 2>&1 ||
  { echo "tsan_onetbb: the build failed (see $out/build.log)" >&2; exit 1; }
mkdir -p "$lib"
cp -P "$out"/build/*/libtbb.so.12* "$lib"/
echo "$upstream" >"$out/VERSION"
echo "$lib"
