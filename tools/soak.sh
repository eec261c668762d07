#!/usr/bin/env bash
# Soak of ceilsim serve: 4 viewers and input for 10 minutes (docs/reliability.md). Needs a build
# (bash tools/build.sh) and tests/e2e's node_modules (npm ci there; tools/test.sh does it).
set -euo pipefail
cd "$(dirname "$0")/.."
CEILSIM_BINARY="${CEILSIM_BINARY:-$PWD/build/bin/ceilsim}" node tests/e2e/soak.js "$@"
