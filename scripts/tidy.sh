#!/usr/bin/env bash
# Runs clang-tidy (.clang-tidy) over every .cpp of the project's layers (core, sim, hw, db,
# widgets, app; not tests/ or bench/), in parallel, against the Release build's compile commands.
# Usage: scripts/tidy.sh [regex of files, default all]. Exits non-zero on any finding.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
# compile_commands.json (and Qt's generated headers) come from the Release tree.
[ -f build/release/compile_commands.json ] || bash scripts/build.sh release
files=${1:-"$PWD/(core|sim|hw|db|widgets|app)/.*\\.cpp$"}
# GCC-only warning flags in the compile commands are unknown to clang: not a finding. Clang's
# -Wconversion also implies -Wsign-conversion, which GCC's (the project's compiler) does not.
run-clang-tidy -quiet -p build/release -j "$jobs" -extra-arg=-Wno-unknown-warning-option \
  -extra-arg=-Wno-sign-conversion "$files"
