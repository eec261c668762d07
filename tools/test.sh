#!/usr/bin/env bash
# Installs what is missing, builds with warnings as errors, and runs every test through CTest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/deps.sh --test
bash tools/build.sh -DCEILSIM_WERROR=ON
cd build
ctest --output-on-failure -j2 --timeout 600
