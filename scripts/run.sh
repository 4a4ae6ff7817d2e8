#!/usr/bin/env bash
# Sets up, builds and runs the main job: the controller design report of the thesis's designs
# (headless; the workbench window arrives with the GUI).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh release rigbench-cli
exec build/release/app/rigbench-cli design "$@"
