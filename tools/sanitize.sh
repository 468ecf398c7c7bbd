#!/usr/bin/env bash
# Builds the tree under AddressSanitizer + UBSan and under ThreadSanitizer
# (CMakePresets.json: build-asan, build-tsan) and runs the whole ctest suite
# under each, with the sanitizer options of the presets (halt on the first
# report, stack traces, tools/sanitize/*.supp; for tsan, oneTBB built under
# TSan by tools/sanitize/build-tsan-tbb.sh). Out of CI: a full run takes
# hours on two cores.
#
#   tools/sanitize.sh                 # asan, then tsan
#   tools/sanitize.sh tsan -R robot   # one preset; the rest goes to ctest
#   JOBS=8 tools/sanitize.sh asan
#
# A compiler launcher comes from the environment, never from the presets:
#   CMAKE_CXX_COMPILER_LAUNCHER=ccache tools/sanitize.sh
# Exit status: 0 when every preset built and passed, else the first failure's.
set -uo pipefail
cd "$(dirname "$0")/.."
jobs=${JOBS:-2}
presets=()
while [[ $# -gt 0 && ( $1 == asan || $1 == tsan ) ]]; do presets+=("$1"); shift; done
[[ ${#presets[@]} -eq 0 ]] && presets=(asan tsan)
status=0
for preset in "${presets[@]}"; do
  echo "== $preset: configure, build, ctest"
  if ! cmake --preset "$preset" >/dev/null; then echo "== $preset: configure failed"; [[ $status -eq 0 ]] && status=1; continue; fi
  if ! nice -n 5 cmake --build --preset "$preset" -j"$jobs"; then echo "== $preset: build failed"; [[ $status -eq 0 ]] && status=1; continue; fi
  # TSan needs oneTBB instrumented too (the test preset puts it on LD_LIBRARY_PATH).
  if [[ $preset == tsan ]] && ! JOBS=$jobs tools/sanitize/build-tsan-tbb.sh; then echo "== tsan: instrumented oneTBB failed"; [[ $status -eq 0 ]] && status=1; continue; fi
  # The preset sets ASAN_OPTIONS/UBSAN_OPTIONS/LSAN_OPTIONS or TSAN_OPTIONS
  # (CMakePresets.json); child processes the tests start inherit them.
  ctest --preset "$preset" -j"$jobs" "$@"
  rc=$?
  echo "== $preset: ctest exit $rc"
  [[ $rc -ne 0 && $status -eq 0 ]] && status=$rc
done
exit $status
