#!/usr/bin/env bash
# Sets up, builds and runs the main job: the workbench on the simulated rig with its embedded run
# database. With a display (DISPLAY or WAYLAND_DISPLAY set) it opens the workbench window; without
# one it runs the headless equivalent: the controller design report, then a PD experiment on the
# simulated rig recorded into the run database, then the list of stored runs.
# Extra arguments go to the workbench (e.g. --db PATH).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh release rigbench rigbench-cli
if [ -n "${DISPLAY:-}" ] || [ -n "${WAYLAND_DISPLAY:-}" ]; then
  exec build/release/app/rigbench "$@"
fi
cli=build/release/app/rigbench-cli
echo "No display: running the headless workbench (rigbench-cli)."
"$cli" design
"$cli" run --controller pd --notes "scripts/run.sh: PD on the standard trajectory" --tag run.sh
"$cli" list --limit 10
