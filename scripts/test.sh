#!/usr/bin/env bash
# Sets up, builds and runs every RigBench test: the Release build (warnings as errors), with
# RIGBENCH_TIDY=1 clang-tidy over its compile commands, the same suites under AddressSanitizer +
# UndefinedBehaviorSanitizer, then, with RIGBENCH_TSAN=1, the threaded suites under
# ThreadSanitizer.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
jobs=$(nproc 2>/dev/null || echo 2)
export QT_QPA_PLATFORM=offscreen

echo "== Release build and tests"
bash scripts/build.sh release
ctest --test-dir build/release --output-on-failure -j "$jobs"

# clang-tidy costs 10-20 s of CPU per file (Eigen and Qt headers), 125 files: 10-20 min on two
# cores, which the 60-minute budget of this script does not hold next to the sanitizer builds,
# and it has not yet been run clean over the whole tree. Opt in until both are settled.
if [ "${RIGBENCH_TIDY:-0}" = 1 ]; then
  echo "== clang-tidy over the project's sources ($SECONDS s so far)"
  bash scripts/tidy.sh
fi

echo "== AddressSanitizer + UndefinedBehaviorSanitizer build and tests ($SECONDS s so far)"
bash scripts/build.sh sanitize
# Leaks in third-party libraries (fontconfig under Qt) are suppressed by tests/sanitizers/lsan.supp.
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  LSAN_OPTIONS="suppressions=$PWD/tests/sanitizers/lsan.supp" \
  ctest --test-dir build/sanitize --output-on-failure -j "$jobs"

# ThreadSanitizer: opt in (RIGBENCH_TSAN=1) for now. Its cold build of hw_tests and db_tests comes
# on top of the two full builds above, and the last CI of this script alone took 38 of its 60
# minutes; it runs once it has been measured on a clean machine within that budget.
if [ "${RIGBENCH_TSAN:-0}" != 1 ]; then
  echo "== all done in $SECONDS s (ThreadSanitizer skipped: RIGBENCH_TSAN=1 runs it)"
  exit 0
fi
echo "== ThreadSanitizer over the threaded suites ($SECONDS s so far)"
# The suites with threads of their own, whole: hw_tests (control loop and its telemetry, retune
# channel, pause, whole runs of hw::runExperiment, the networked rig over UDP) and db_tests (run
# recorder, its ring, a killed recording). Only these two executables are built (build/tsan); the
# GUI is left out because Qt itself is not instrumented. Measured: 26 s for both suites.
bash scripts/build.sh tsan hw_tests db_tests
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$PWD/tests/sanitizers/tsan.supp"
build/tsan/tests/hw_tests --gtest_brief=1
build/tsan/tests/db_tests --gtest_brief=1
echo "== all done in $SECONDS s"
