#!/bin/sh
# ctest test sanitized_suite:  sh sanitized_suite.sh SOURCE_DIR BUILD_DIR [FUZZ_SECONDS]
# (FUZZ_SECONDS: the cap of each fuzzer's fixed 40,000 runs, default 90)
# Configures BUILD_DIR with clang-14, ASan + UBSan and the fuzzers, builds it, runs its whole
# test suite except the tests labelled no_sanitize, the campaign-scale ones listed below and
# the installed-package consumer (which only re-checks the install rules and would build a
# second project), then each fuzzer for 40,000 seeded runs on its committed corpus. Any sanitizer report fails the test. Exit 77 (ctest:
# skipped) when clang++-14 is not installed.
set -eu
source_dir=$1
build_dir=$2
fuzz_seconds=${3:-90}

if ! command -v clang++-14 >/dev/null 2>&1; then
  echo "sanitized_suite: SKIPPED: clang++-14 not found (Debian package clang-14)"
  exit 77
fi
stamp() { date -u +%H:%M:%S; }
started=$(date +%s)

# Any report is fatal, with a stack trace; leaks are reports too.
export ASAN_OPTIONS="halt_on_error=1:abort_on_error=1:detect_leaks=1:detect_stack_use_after_return=1:check_initialization_order=1"
export UBSAN_OPTIONS="halt_on_error=1:abort_on_error=1:print_stacktrace=1"
export LSAN_OPTIONS="suppressions=$source_dir/tests/robustness/lsan.supp:print_suppressions=0"

# -O2: the simulation tests are Eigen-heavy, and ASan at -O1 runs them 10-15 times slower than
# the release build; -gline-tables-only keeps stack traces with lines at a fraction of -g.
echo "[$(stamp)] configuring $build_dir"
CXX=clang++-14 cmake -S "$source_dir" -B "$build_dir" \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -gline-tables-only" \
  -DPATHDEFORM_SANITIZE=ON -DPATHDEFORM_BUILD_FUZZERS=ON -DPATHDEFORM_BUILD_PYTHON=OFF \
  -DPATHDEFORM_IN_SANITIZED_SUITE=ON >"$build_dir.configure.log" 2>&1 ||
  { cat "$build_dir.configure.log"; exit 1; }

echo "[$(stamp)] building (-j2)"
cmake --build "$build_dir" -j2 >"$build_dir.build.log" 2>&1 ||
  { tail -n 60 "$build_dir.build.log"; exit 1; }
built=$(date +%s)
echo "[$(stamp)] built in $((built - started)) s"

echo "[$(stamp)] ctest under ASan + UBSan"
# Also skipped: the campaign-scale tests, which compare whole campaigns (sharded against
# unsharded, 1 thread against 2, a run against its reproduction) or repeat one check over many
# random cases, and took 800 s of the suite's 1,360 s of CPU under ASan; the release build
# runs them, and the code they drive is exercised here by the other generator, checker,
# deformer, simulation and real-map tests.
skipped='install_and_consume|Shards\.MergedShardsEqualTheUnshardedCampaign|campaign_real_map_cli'
skipped="$skipped|RealMap\.SmallCampaignIsDeterministicAndItsFailuresReproduce|determinism"
skipped="$skipped|Campaign\.ThreadCountDoesNotChangeTheResult|RealMap\.GeneratedCasesKeepTheirRules"
skipped="$skipped|Deformer\.NoIterationAddsACusp|Simulation\.BlockedCorridorStopsSafely"
# The BARN closed-loop runs (issue 13, 90 s of CPU under ASan): the same simulation, planner
# and checker code as the corridor and real-map runs above.
skipped="$skipped|Barn\.ThreeWorldsReachTheGoalWithoutContact|barn_cli|Examples\.BarnWorldWithoutAMapReachesTheGoal"
# A car towing a trailer searched for 300,000 iterations through AutoDiff fields: 2.7 s in the
# release build, 72 s under ASan. The other articulated planning tests run here.
skipped="$skipped|ArticulatedPlanning\.ACarWithATrailerBacksToAGoalBehindIt"
ctest --test-dir "$build_dir" -j2 --output-on-failure --timeout 900 \
  -LE no_sanitize -E "^($skipped)\$"
tested=$(date +%s)
echo "[$(stamp)] tests passed in $((tested - built)) s"

# A fixed seed and number of runs: every machine fuzzes the same inputs, so that what fails
# here fails the same way on a developer's machine (fuzz/run.sh without them explores anew).
# 40,000 runs take 15 to 20 s per target here; fuzz_seconds only caps a slow machine.
echo "[$(stamp)] fuzzers, 40000 runs each (seed 1), $fuzz_seconds s at most"
FUZZ_SEED=1 FUZZ_RUNS=40000 sh "$source_dir/fuzz/run.sh" "$build_dir" "$fuzz_seconds"
done_at=$(date +%s)
echo "[$(stamp)] sanitized_suite passed: build $((built - started)) s, tests $((tested - built)) s," \
  "fuzzers $((done_at - tested)) s, total $((done_at - started)) s"
