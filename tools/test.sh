#!/usr/bin/env bash
# Installs what is missing, builds with warnings as errors, and runs every test through CTest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/deps.sh --test
if [[ -f tests/e2e/package-lock.json ]]; then
  (cd tests/e2e && npm ci --no-audit --no-fund --loglevel=error)
fi
bash tools/build.sh -DCEILSIM_WERROR=ON -DCEILSIM_GUI=ON
cd build
ctest --output-on-failure -j2 --timeout 600
