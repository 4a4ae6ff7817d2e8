#!/usr/bin/env bash
# Fuzzes every parser with libFuzzer for a bounded time. Usage: scripts/fuzz.sh [seconds per target]
# Builds build/fuzz with clang (coverage, AddressSanitizer, UndefinedBehaviorSanitizer), seeds
# each target with its corpus under tests/data/ and writes new inputs to build/fuzz/corpus/<name>.
# A crash leaves crash-* in build/fuzz and fails the script: add the file to the corpus and fix.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
bash scripts/setup.sh
if ! command -v clang++ >/dev/null 2>&1; then
  echo "fuzz.sh: clang++ is not installed (apt-get install clang libclang-rt-14-dev)" >&2
  exit 2
fi
cmake -S . -B build/fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DRIGBENCH_FUZZ=ON -DRIGBENCH_SANITIZERS="address;undefined" -DRIGBENCH_BUILD_BENCH=OFF >/dev/null
# name:corpus folder under tests/data
targets=(rigLogCsv:db)
for entry in "${targets[@]}"; do
  name=${entry%%:*}
  corpus=${entry#*:}
  cmake --build build/fuzz --target "${name}_fuzz"
  mkdir -p "build/fuzz/corpus/$name"
  echo "== fuzzing $name for $seconds s"
  (cd build/fuzz && "./tests/${name}_fuzz" -max_total_time="$seconds" -max_len=65536 \
    "corpus/$name" "../../tests/data/$corpus" "../../tests/data/$corpus/bad")
done
