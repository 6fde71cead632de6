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
# SECONDS (default 30) is per target; TARGET defaults to all three. New inputs go to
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
  echo "== $target: $seconds s"
  # -timeout: one input taking longer than 10 s is a hang; -rss_limit_mb: a runaway allocation.
  if ! (cd "$build/fuzz" && "$exe" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
        -max_len=4096 -print_final_stats=1 $dict "$work" "$here/corpus/$target"); then
    echo "$0: $target FAILED (see $build/fuzz/crash-* / timeout-* / oom-*)" >&2
    status=1
  fi
done
exit $status
