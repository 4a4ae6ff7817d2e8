#!/usr/bin/env bash
# Fuzzes every parser with libFuzzer for a bounded time. Usage: scripts/fuzz.sh [seconds per target]
# Builds build/fuzz with clang (coverage, AddressSanitizer, UndefinedBehaviorSanitizer), seeds
# each target with its corpus under tests/data/ and writes new inputs to build/fuzz/corpus/<name>.
# A crash leaves <target>-crash-* in build/fuzz and fails the script (after the other targets
# ran): add the file to the target's corpus and fix. Targets: tests/fuzz/*Fuzz.cpp.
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
# name:corpus folder under tests/data:largest input. Every parser of outside input has one:
# the rig-log CSV, the rig parameter file, the experiment JSON and the rig-link datagrams.
targets=(rigLogCsv:db:65536 rigFile:params:65536 experimentJson:experiment:65536
         rigLinkPacket:link:256)
names=()
for entry in "${targets[@]}"; do names+=("${entry%%:*}_fuzz"); done
cmake --build build/fuzz --target "${names[@]}"
failed=0
for entry in "${targets[@]}"; do
  IFS=: read -r name corpus maxlen <<<"$entry"
  mkdir -p "build/fuzz/corpus/$name"
  # Seeds: the corpus folders; for the parameter file also the shipped rig.toml (copied into the
  # working corpus: a file argument would make libFuzzer only run that file).
  seeds=("../../tests/data/$corpus" "../../tests/data/$corpus/bad")
  if [ "$name" = rigFile ]; then cp resources/rig.toml "build/fuzz/corpus/$name/shipped-rig.toml"; fi
  echo "== fuzzing $name for $seconds s"
  # A crash fails this target but the others still run; the script fails at the end.
  if ! (cd build/fuzz && "./tests/${name}_fuzz" -max_total_time="$seconds" -max_len="$maxlen" \
    -artifact_prefix="$name-" "corpus/$name" "${seeds[@]}"); then
    echo "== $name: the fuzzer found a crash (build/fuzz/$name-crash-*)" >&2
    failed=1
  fi
done
exit "$failed"
