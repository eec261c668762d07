#!/usr/bin/env bash
# Installs what is missing, builds, and runs ceilsim's main job on the built-in default world.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/deps.sh
bash tools/build.sh
build/bin/ceilsim run --out out
