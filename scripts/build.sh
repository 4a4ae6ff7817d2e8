#!/usr/bin/env bash
# Configures and builds one RigBench build tree. Usage: scripts/build.sh <release|sanitize|tsan> [targets...]
set -euo pipefail
cd "$(dirname "$0")/.."
kind=${1:-release}; shift || true
jobs=$(nproc 2>/dev/null || echo 2)
# A compiler cache, where one is installed, makes rebuilds of other checkouts cheap.
launcher=()
if command -v ccache >/dev/null 2>&1; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
case "$kind" in
  release)
    cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release -DRIGBENCH_WERROR=ON "${launcher[@]}" >/dev/null ;;
  sanitize)
    # Debug build with AddressSanitizer and UndefinedBehaviorSanitizer; -O1 keeps the simulator
    # tests fast enough while keeping stack traces readable.
    cmake -S . -B build/sanitize -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-g -O1" \
      -DRIGBENCH_WERROR=ON -DRIGBENCH_SANITIZERS="address;undefined" -DRIGBENCH_BUILD_BENCH=OFF "${launcher[@]}" >/dev/null ;;
  tsan)
    # ThreadSanitizer over the threaded suites (scripts/test.sh builds only their targets). -O1
    # as in the sanitize build; tests only, no benches, no GUI (Qt itself is not instrumented,
    # so TSan cannot see its synchronisation and would report its own atomics).
    cmake -S . -B build/tsan -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-g -O1" \
      -DRIGBENCH_WERROR=ON -DRIGBENCH_SANITIZERS=thread -DRIGBENCH_BUILD_BENCH=OFF "${launcher[@]}" >/dev/null ;;
  *) echo "build.sh: unknown build kind '$kind' (release|sanitize|tsan)" >&2; exit 2 ;;
esac
if [ $# -gt 0 ]; then
  cmake --build "build/$kind" -j "$jobs" --target "$@"
else
  cmake --build "build/$kind" -j "$jobs"
fi
