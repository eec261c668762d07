#!/usr/bin/env bash
# Fails when a test, tool or build file reads something outside the repository (a clone has no
# ../shared beside it): names any line that points at ../shared or at the absolute /work/.
set -euo pipefail
cd "$(dirname "$0")/.."
hits=$(git ls-files --cached --others --exclude-standard -- tests tools app engine cmake CMakeLists.txt .ci \
  | grep -vE '^tests/e2e/(node_modules|package-lock\.json)|^tools/check_self_contained\.sh$' \
  | xargs grep -nIE "\.\./shared|(^|[[:space:]\"'(=:,])/work/" 2>/dev/null || true)
if [[ -n "$hits" ]]; then
  echo "check_self_contained: these lines read outside the repository:" >&2
  echo "$hits" >&2
  exit 1
fi
echo "check_self_contained: no test, tool or build file reads outside the repository"
