#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan) in the asan preset's
# build-asan/ (CMakePresets.json; the same build runs the whole ctest suite
# under the sanitizers) and runs them (tools/fuzz/README.md). Outside CI: a run
# takes minutes to hours.
#
#   tools/fuzz/run-fuzzers.sh [--build-only | --no-build] [--time SECONDS] [--runs N] [--jobs J] [TARGET...]
#
# Each target starts from its seed corpus (tools/fuzz/seeds/TARGET.txt, written
# to build-asan/corpus/TARGET/, where the corpus the run grows is kept) and runs
# until --time seconds (default 1800) or --runs executions, whichever comes
# first, with -timeout=1 (an input slower than 1 s is a finding) and the
# target's dictionary (tools/fuzz/dictionaries/TARGET.dict) if any. Targets run
# one after the other at nice 19; logs in build-asan/logs/TARGET.log, findings
# (crash-*, timeout-*, oom-*, leak-*) in build-asan/findings/TARGET/. A finding
# is kept in tests/fuzz/regressions/TARGET/ once fixed, where ctest replays it.
# VISATEC_FUZZ_BUILD=DIR runs (with --no-build) the binaries of a copy of
# build-asan's bin/ and lib/ in DIR, so that build-asan can be rebuilt meanwhile.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build_dir=${VISATEC_FUZZ_BUILD:-$root/build-asan}
time_s=1800 runs=-1 build_only=0 rebuild=1 jobs=${VISATEC_FUZZ_JOBS:-2}
targets=()
while [ $# -gt 0 ]; do
  case $1 in
    --build-only) build_only=1 ;;
    --no-build) rebuild=0 ;;  # for a second run beside one that built
    --time) time_s=$2; shift ;;
    --runs) runs=$2; shift ;;
    --jobs) jobs=$2; shift ;;
    -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
    *) targets+=("$1") ;;
  esac
  shift
done
if [ ${#targets[@]} -eq 0 ]; then  # every target: each has a seed list
  for list in "$root"/tools/fuzz/seeds/*.txt; do targets+=("$(basename "$list" .txt)"); done
fi

launcher=()
command -v ccache > /dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
# The asan preset: clang, RelWithDebInfo at -O1 without NDEBUG (the project's
# and Eigen's asserts stay on), VISATEC_FUZZ=ON; line tables only
# (CMakeLists.txt): enough for the sanitizers' stack traces.
if [ $rebuild = 1 ]; then
  [ "$build_dir" = "$root/build-asan" ] || { echo "VISATEC_FUZZ_BUILD needs --no-build" >&2; exit 2; }
  (cd "$root" && cmake --preset asan "${launcher[@]}" > /dev/null)
  nice -n 10 cmake --build "$build_dir" -j "$jobs" --target visatec-fuzz-seeds "${targets[@]/#/visatec-fuzz-}"
fi
[ $build_only = 1 ] && exit 0
# The libraries beside the binaries run (ahead of the build's RUNPATH).
export LD_LIBRARY_PATH=$build_dir/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}

mkdir -p "$build_dir/logs"
for target in "${targets[@]}"; do
  corpus=$build_dir/corpus/$target findings=$build_dir/findings/$target
  mkdir -p "$corpus" "$findings"
  "$build_dir/bin/visatec-fuzz-seeds" "$root/tools/fuzz/seeds/$target.txt" "$root" "$corpus"
  dictionary=()
  [ -f "$root/tools/fuzz/dictionaries/$target.dict" ] && dictionary=(-dict="$root/tools/fuzz/dictionaries/$target.dict")
  echo "fuzzing $target for ${time_s} s (log: $build_dir/logs/$target.log)"
  : > "$build_dir/logs/$target.log"
  # libFuzzer stops at its first finding. A timeout on a loaded machine may be
  # the machine's: it is run again alone, and when it is within 1 s then, set
  # aside (findings/TARGET/busy/) and the run goes on for the time left; any
  # other finding ends the target's run.
  end=$((SECONDS + time_s)) executions=0
  while [ $((end - SECONDS)) -gt 5 ]; do
    status=0
    ASAN_OPTIONS=abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
      nice -n 19 "$build_dir/bin/visatec-fuzz-$target" -timeout=1 -max_len=8192 -rss_limit_mb=2048 \
      -max_total_time=$((end - SECONDS)) -runs="$runs" -print_final_stats=1 -artifact_prefix="$findings/" \
      "${dictionary[@]}" "$corpus" >> "$build_dir/logs/$target.log" 2>&1 || status=$?
    executions=$((executions + $(grep "^stat::number_of_executed_units" "$build_dir/logs/$target.log" | tail -1 | awk '{print $2}')))
    [ $status = 0 ] && break
    finding=$(ls -t $(find "$findings" -maxdepth 1 -type f) 2> /dev/null | head -1)
    if [[ $(basename "$finding") == timeout-* ]] &&
       "$build_dir/bin/visatec-fuzz-$target" -timeout=1 -runs=3 "$finding" > /dev/null 2>&1; then
      mkdir -p "$findings/busy" && mv "$finding" "$findings/busy/"
      echo "$target: $(basename "$finding") is within 1 s when run again alone (a busy machine); going on"
      continue
    fi
    echo "$target: FINDING $finding (log: $build_dir/logs/$target.log)"
    break
  done
  # The corpus is kept across the restarts: the coverage is the largest reached.
  most() { grep -oE "$1: [0-9]+" "$build_dir/logs/$target.log" | awk '$2 > m {m = $2} END {print m + 0}'; }
  echo "$target: $executions executions in $((SECONDS - end + time_s)) s, cov: $(most cov) ft: $(most ft)," \
       "corpus $(ls "$corpus" | wc -l) files"
done
