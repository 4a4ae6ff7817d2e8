#!/usr/bin/env bash
# Runs clang-tidy (.clang-tidy) against the Release build's compile commands, in parallel.
# Usage:
#   scripts/tidy.sh              every .cpp of the project's layers (core, sim, hw, db, widgets,
#                                app; not tests/ or bench/): 10-20 min on two cores
#   scripts/tidy.sh --realtime   the real-time path only: each .cpp whose header declares a
#                                function "@note real-time safe", and the control loop (what
#                                scripts/test.sh runs in CI; about 2 min)
#   scripts/tidy.sh REGEX        the files matching REGEX
# Exits non-zero on any finding.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
# compile_commands.json (and Qt's generated headers) come from the Release tree.
[ -f build/release/compile_commands.json ] || bash scripts/build.sh release
if [ "${1:-}" = --realtime ]; then
  list=(hw/controlLoop.cpp)
  while IFS= read -r header; do
    [ -f "${header%.h}.cpp" ] && list+=("${header%.h}.cpp")
  done < <(grep -rl --include='*.h' '@note real-time safe' core hw sim | sort)
  # run-clang-tidy takes regexes: anchor each file's absolute path.
  files=$(printf "$PWD/%s\$|" "${list[@]}")
  files="(${files%|})"
  echo "tidy: ${#list[@]} files of the real-time path"
else
  files=${1:-"$PWD/(core|sim|hw|db|widgets|app)/.*\\.cpp$"}
fi
# GCC-only warning flags in the compile commands are unknown to clang: not a finding. Clang's
# -Wconversion also implies -Wsign-conversion, which GCC's (the project's compiler) does not.
run-clang-tidy -quiet -p build/release -j "$jobs" -extra-arg=-Wno-unknown-warning-option \
  -extra-arg=-Wno-sign-conversion "$files"
