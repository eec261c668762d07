#!/usr/bin/env bash
# Runs the test suite under the sanitizers (docs/reliability.md):
#   bash tools/sanitize.sh asan   # the whole suite under ASan + UBSan (build-asan/)
#   bash tools/sanitize.sh tsan   # the threaded parts under TSan (build-tsan/): render threads,
#                                 # the web server and its guard, the relocalizer's threads
#   bash tools/sanitize.sh        # both
# A finding fails the test that made it (halt_on_error / exitcode), so ctest's summary is the
# result; a `ceilsim serve` of the e2e tests that a finding ends is reported with its stderr by
# tests/e2e/lib/harness.js. The e2e tests' time bounds are scaled in a sanitizer's build
# (CEILSIM_E2E_TIME_FACTOR: 10 under TSan, 3 under ASan; tests/e2e/CMakeLists.txt), never the
# server's own limits. Extra arguments go to ctest (e.g. -R Pattern).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/deps.sh --test
if [[ -f tests/e2e/package-lock.json && ! -d tests/e2e/node_modules ]]; then
  (cd tests/e2e && npm ci --no-audit --no-fund --loglevel=error)
fi
kinds=("${1:-all}")
[[ "${kinds[0]}" == all ]] && kinds=(asan tsan)
[[ $# -gt 0 ]] && shift
status=0
for kind in "${kinds[@]}"; do
  case "$kind" in
    asan)
      flag=-DCEILSIM_SANITIZE=ON
      export ASAN_OPTIONS=detect_leaks=0:halt_on_error=1:abort_on_error=0:detect_stack_use_after_return=0
      export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
      filter=()
      ;;
    tsan)
      flag=-DCEILSIM_TSAN=ON
      # Mesa's llvmpipe threads synchronize inside the uninstrumented libOSMesa (tools/tsan.supp).
      export TSAN_OPTIONS="halt_on_error=1 exitcode=66 second_deadlock_stack=1 suppressions=$PWD/tools/tsan.supp"
      # The parts with threads of their own.
      filter=(-R 'Guard|ConnectionLimiter|Web|web|Render|Parallel|Thread|Relocaliz|Frame|e2e|Serve|Sweep|Slurm|Bytes|Scoring')
      ;;
    *) echo "tools/sanitize.sh: '$kind' is not asan or tsan" >&2; exit 2 ;;
  esac
  dir=build-$kind
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCEILSIM_GUI=ON "$flag" >/dev/null
  cmake --build "$dir" -j"$(nproc)"
  echo "== $kind: ctest in $dir"
  (cd "$dir" && ctest --output-on-failure -j2 --timeout 1800 "${filter[@]}" "$@") || status=1
done
exit $status
