#!/usr/bin/env bash
# Installs what is missing, builds, and runs ceilsim's main job on the built-in default world:
# the headless run (map, trajectories, metrics into out/), then the UI: a desktop window where
# a display exists, otherwise `ceilsim serve` for a browser (it prints the address).
# CEILSIM_NO_UI=1 stops after the headless run.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/deps.sh
bash tools/build.sh
build/bin/ceilsim run --out out
if [[ "${CEILSIM_NO_UI:-}" == 1 || ! -t 0 ]]; then
  exit 0
fi
if [[ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]]; then
  exec build/bin/ceilsim gui
else
  exec build/bin/ceilsim serve
fi
