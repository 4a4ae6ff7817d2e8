#!/usr/bin/env bash
# Sets up, builds and runs every RigBench test: the Release build (warnings as errors), the same
# suites under AddressSanitizer + UndefinedBehaviorSanitizer, clang-tidy over the real-time path,
# then the threaded suites under ThreadSanitizer.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
jobs=$(nproc 2>/dev/null || echo 2)
export QT_QPA_PLATFORM=offscreen

echo "== Release build and tests"
bash scripts/build.sh release
ctest --test-dir build/release --output-on-failure -j "$jobs"

echo "== AddressSanitizer + UndefinedBehaviorSanitizer build and tests ($SECONDS s so far)"
bash scripts/build.sh sanitize
# Leaks in third-party libraries (fontconfig under Qt) are suppressed by tests/sanitizers/lsan.supp.
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  LSAN_OPTIONS="suppressions=$PWD/tests/sanitizers/lsan.supp" \
  ctest --test-dir build/sanitize --output-on-failure -j "$jobs"

# clang-tidy (.clang-tidy) over the real-time path: the code the control thread runs, about 2 min
# on two cores. The whole tree costs 10-20 min (Eigen and Qt headers, 10-20 s of CPU a file),
# which the 60-minute budget does not hold next to the three builds: RIGBENCH_TIDY=all
# runs it over everything, RIGBENCH_TIDY=0 skips it.
tidy_by=${RIGBENCH_TIDY_START_BY:-3200}
case "${RIGBENCH_TIDY:-realtime}" in
  0) echo "== clang-tidy skipped (RIGBENCH_TIDY=0)" ;;
  all) echo "== clang-tidy over every project source ($SECONDS s so far)"; bash scripts/tidy.sh ;;
  *)
    if [ "$SECONDS" -gt "$tidy_by" ]; then
      echo "== clang-tidy SKIPPED: $SECONDS s have passed, it starts only before $tidy_by s" \
        "(about 3 min; the script's budget is 60 min)"
    else
      echo "== clang-tidy over the real-time path ($SECONDS s so far)"; bash scripts/tidy.sh --realtime
    fi ;;
esac

# ThreadSanitizer over the suites with threads of their own: hw_tests (control loop and its
# telemetry, retune channel, pause, hw::ExperimentRun, the networked rig over UDP), db_tests (run
# recorder, its ring, a killed recording) and session_tests (app::RunSession's recording thread,
# the calibration procedures' watcher). The GUI is left out: Qt itself is not instrumented, so
# TSan cannot see its synchronisation. Measured cold on this 2-core machine (no compiler cache):
# the build of hw_tests and db_tests 11.1 CPU-min (about 6 min), their tests 30 s. On the clean CI
# machine the tidy and TSan stages together took about 820 s (3267 s in all against 2449 s
# without them), so TSan is given 800 s and must start by 2700 s.
# The stage starts only while the whole script can still end within its 60 minutes; otherwise it
# says so and is skipped (RIGBENCH_TSAN=0 skips it always; RIGBENCH_TSAN_START_BY=seconds moves
# the limit).
if [ "${RIGBENCH_TSAN:-1}" = 0 ]; then
  echo "== all done in $SECONDS s (ThreadSanitizer skipped: RIGBENCH_TSAN=0)"
  exit 0
fi
start_by=${RIGBENCH_TSAN_START_BY:-2700}
if [ "$SECONDS" -gt "$start_by" ]; then
  echo "== ThreadSanitizer SKIPPED: $SECONDS s have passed, it starts only before $start_by s" \
    "(on the clean CI machine it takes about 13 min; the script's budget is 60 min)"
  echo "== all done in $SECONDS s"
  exit 0
fi
echo "== ThreadSanitizer over the threaded suites ($SECONDS s so far)"
bash scripts/build.sh tsan hw_tests db_tests session_tests
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$PWD/tests/sanitizers/tsan.supp"
# LinkStartupGrace counts frames against the wall clock over 80-200 ms windows; TSan's 5-15x
# slowdown changes those counts, not the threads' synchronisation (it runs in the other stages).
build/tsan/tests/hw_tests --gtest_brief=1 --gtest_filter='-LinkStartupGrace.*'
build/tsan/tests/db_tests --gtest_brief=1
build/tsan/tests/session_tests --gtest_brief=1
echo "== all done in $SECONDS s"
