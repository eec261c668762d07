#!/usr/bin/env bash
# Builds the fuzz tree (build-fuzz/, clang-14, libFuzzer + ASan + UBSan) and runs each fuzz
# target for a while, one after another on one core, then prints per target the executions
# and the coverage (cov: edges, ft: features) from libFuzzer's final stats.
#   bash tools/fuzz.sh                 every target, 20 s each
#   bash tools/fuzz.sh 180             every target, 180 s each
#   bash tools/fuzz.sh 60 ply pfm      the named targets only
# New inputs go to build-fuzz/fuzz/corpus/<target>/ (the repository's fuzz/corpus/<target>/ is
# only read); a crash leaves its input in build-fuzz/fuzz/artifacts/<target>/ and fails the run.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-20}"
shift || true
bash tools/deps.sh
missing=()
for p in clang-14 libfuzzer-14-dev libclang-rt-14-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -DCEILSIM_FUZZ=ON \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g" >/dev/null
cmake --build build-fuzz -j"$(nproc)"
targets=("$@")
if ((${#targets[@]} == 0)); then
  for f in fuzz/fuzz_*.cpp; do
    n=$(basename "$f" .cpp)
    [[ -x build-fuzz/bin/$n ]] && targets+=("${n#fuzz_}")
  done
fi
failed=0
printf '%-15s %10s %10s %8s %8s %s\n' target seconds execs cov ft result
for t in "${targets[@]}"; do
  work=build-fuzz/fuzz/corpus/$t
  art=build-fuzz/fuzz/artifacts/$t
  log=build-fuzz/fuzz/$t.log
  mkdir -p "$work" "$art"
  rc=0
  # One process, one core (no -jobs): the runs are sequential and their figures comparable.
  ASAN_OPTIONS=detect_leaks=1 build-fuzz/bin/fuzz_"$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$art/" \
    "$work" "fuzz/corpus/$t" >"$log" 2>&1 || rc=$?
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | tail -1 | grep -o '[0-9]*$' || true)
  last=$(grep -E '^#[0-9]+' "$log" | grep -E 'cov: ' | tail -1 || true)
  cov=$(grep -o 'cov: [0-9]*' <<<"$last" | grep -o '[0-9]*' || true)
  ft=$(grep -o 'ft: [0-9]*' <<<"$last" | grep -o '[0-9]*' || true)
  result=ok
  if ((rc != 0)); then result="FAILED (rc $rc, see $log)"; failed=1; fi
  printf '%-15s %10s %10s %8s %8s %s\n' "$t" "$seconds" "${execs:-?}" "${cov:-?}" "${ft:-?}" "$result"
done
exit $failed
