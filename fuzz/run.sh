#!/bin/sh
# Runs the libFuzzer targets on their committed seed corpora.
#
#   fuzz/run.sh BUILD_DIR [SECONDS] [TARGET...]
#
# BUILD_DIR was configured with clang and -DPATHDEFORM_BUILD_FUZZERS=ON (and usually
# -DPATHDEFORM_SANITIZE=ON), e.g.
#   CXX=clang++-14 cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo \
#     -DPATHDEFORM_SANITIZE=ON -DPATHDEFORM_BUILD_FUZZERS=ON -DPATHDEFORM_BUILD_PYTHON=OFF
#   cmake --build build-fuzz -j2 --target fuzz_scenario fuzz_map fuzz_deformer
#   fuzz/run.sh build-fuzz 60
# SECONDS (default 30) is per target; TARGET defaults to all three. FUZZ_SEED and FUZZ_RUNS
# (environment) fix libFuzzer's seed and its number of runs per target, for a run that any
# machine repeats input for input (the sanitized suite's); SECONDS then only caps the time.
# Without them each run explores anew. New inputs go to
# BUILD_DIR/fuzz/corpus/<target> (the committed corpus is only read); a crash leaves
# BUILD_DIR/fuzz/crash-* and a non-zero exit status. Turn a crash into a regression test
# (tests/data/bad/ or tests/robustness/) before fixing it.
set -eu
[ $# -ge 1 ] || { echo "usage: $0 BUILD_DIR [SECONDS] [TARGET...]" >&2; exit 2; }
build=$(cd "$1" && pwd)
seconds=${2:-30}
shift; [ $# -ge 1 ] && shift
here=$(cd "$(dirname "$0")" && pwd)
targets=${*:-fuzz_scenario fuzz_map fuzz_deformer}

# Any sanitizer report is a failure; leaks too.
export ASAN_OPTIONS="${ASAN_OPTIONS:-halt_on_error=1:abort_on_error=1:detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:abort_on_error=1:print_stacktrace=1}"

status=0
for target in $targets; do
  exe="$build/fuzz/$target"
  [ -x "$exe" ] || { echo "$0: $exe not built" >&2; exit 2; }
  work="$build/fuzz/corpus/$target"
  mkdir -p "$work"
  dict=""
  case $target in
    fuzz_scenario) dict="-dict=$here/scenario.dict" ;;
    fuzz_map) dict="-dict=$here/map.dict" ;;
  esac
  repeat=""
  [ -n "${FUZZ_SEED:-}" ] && repeat="-seed=$FUZZ_SEED"
  [ -n "${FUZZ_RUNS:-}" ] && repeat="$repeat -runs=$FUZZ_RUNS"
  echo "== $target: $seconds s at most $repeat"
  # -timeout: one input taking longer than 10 s is a hang; -rss_limit_mb: a runaway allocation.
  if ! (cd "$build/fuzz" && "$exe" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
        -max_len=4096 -print_final_stats=1 $repeat $dict "$work" "$here/corpus/$target"); then
    echo "$0: $target FAILED (see $build/fuzz/crash-* / timeout-* / oom-*)" >&2
    status=1
  fi
done
exit $status
