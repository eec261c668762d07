#!/usr/bin/env bash
# A real one-node Slurm cluster for `ceilsim sweep --slurm`: a munge key and munged on its own
# socket, slurmctld and slurmd with a slurm.conf for this host on free ports, state, spool,
# logs and pid files in a temp folder. A 2 x 2 sweep of tiny runs is submitted as one job
# array, waited for and collected, then run locally; the metrics must be the same bytes (all
# but the wall-clock timings). The daemons are stopped by their pids on exit.
#   slurm_cluster_test.sh CEILSIM_BINARY SOURCE_DIR
set -euo pipefail
ceilsim=$1
export PATH=/usr/sbin:/usr/bin:/sbin:/bin:$PATH
T=$(mktemp -d /tmp/ceilsim_slurm_test.XXXXXX)
pids=()
stop() {
  for f in "$T/slurmd.pid" "$T/slurmctld.pid" "$T/munge/munged.pid"; do
    [[ -s $f ]] || continue
    local p
    p=$(cat "$f")
    kill "$p" 2>/dev/null || continue
    for _ in $(seq 100); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$p" 2>/dev/null || true
  done
}
fail() {
  echo "FAIL: $*" >&2
  for l in "$T"/log/*.log; do echo "--- $l" >&2; tail -20 "$l" >&2 || true; done
  exit 1
}
trap 'stop; rm -rf "$T"' EXIT

# A free TCP port on this host: nothing answers on it.
free_port() {
  local p
  for _ in $(seq 200); do
    p=$((20000 + RANDOM % 40000))
    if ! (exec 3<>/dev/tcp/127.0.0.1/$p) 2>/dev/null; then echo "$p"; return; fi
  done
  fail "no free port"
}

mkdir -p "$T/munge" "$T/state" "$T/spool" "$T/log" "$T/work"
chmod 700 "$T/munge"
head -c 1024 /dev/urandom >"$T/munge/munge.key"
chmod 600 "$T/munge/munge.key"
munged -f --socket="$T/munge/munge.sock" --key-file="$T/munge/munge.key" \
  --pid-file="$T/munge/munged.pid" --log-file="$T/log/munged.log" --seed-file="$T/munge/seed" ||
  fail "munged did not start"

host=$(hostname -s)
cpus=$(nproc)
ctl_port=$(free_port)
d_port=$(free_port)
while [[ $d_port == "$ctl_port" ]]; do d_port=$(free_port); done
cat >"$T/slurm.conf" <<EOF
ClusterName=ceilsimtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctl_port
SlurmdPort=$d_port
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$T/munge/munge.sock
SlurmUser=$(id -un)
SlurmdUser=root
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/log/slurmctld.log
SlurmdLogFile=$T/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
MailProg=/bin/true
# Task ids must be < MaxArraySize: 3 splits the 4 runs into arrays of 3 and 1 (ids + offset).
MaxArraySize=3
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$T/slurm.conf
slurmctld -i || fail "slurmctld did not start"
slurmd || fail "slurmd did not start"
for _ in $(seq 300); do
  [[ $(sinfo -h -o %T 2>/dev/null) == idle ]] && break
  sleep 0.1
done
[[ $(sinfo -h -o %T 2>/dev/null) == idle ]] || fail "the node did not come up: $(sinfo 2>&1)"

# The sweep: 2 seeds x 2 shares of a five-motion run at 40x30.
cd "$T/work"
cat >base.yaml <<'EOF'
camera: {width: 40, height: 30, threads: 1}
trajectory: [{drive: 0.3}, {turn: 30}, {drive: 0.3}, {turn: -30}, {drive: 0.3}]
EOF
cat >spec.yaml <<'EOF'
verb: run
base: base.yaml
seeds: [1, 2]
grid:
  localization.scan_information_share: [0.1, 0.3]
EOF
# A 2 x 2 sweep submitted while the node is drained: every task waits in the queue, status says so.
scontrol update nodename="$host" state=drain reason=test || fail "cannot drain the node"
"$ceilsim" sweep --spec spec.yaml --out "$T/work/slurm" --slurm --jobs 2 --time 5 \
  --cpus-per-task 1 >submit.txt 2>&1 || { cat submit.txt; fail "the Slurm sweep failed"; }
cat submit.txt
[[ $(grep -c "submitted job array" submit.txt) == 2 ]] || fail "not two job arrays submitted"
grep -q '^#SBATCH --array=0-2%2$' slurm/slurm/sweep_0_0.sbatch || fail "array line: $(cat slurm/slurm/sweep_0_0.sbatch)"
grep -q '^#SBATCH --array=0%2$' slurm/slurm/sweep_0_1.sbatch || fail "array line: $(cat slurm/slurm/sweep_0_1.sbatch)"
grep -q 'sweep task .* --run $((SLURM_ARRAY_TASK_ID + 3))$' slurm/slurm/sweep_0_1.sbatch ||
  fail "offset: $(cat slurm/slurm/sweep_0_1.sbatch)"
grep -q '^#SBATCH --cpus-per-task=1$' slurm/slurm/sweep_0_0.sbatch || fail "no --cpus-per-task"
grep -q '^#SBATCH --time=5$' slurm/slurm/sweep_0_0.sbatch || fail "no --time"
"$ceilsim" sweep status "$T/work/slurm" | tee status.txt
grep -q "4 runs (run): 0 done, 0 failed, 0 running, 4 pending" status.txt || fail "status while queued"
"$ceilsim" sweep --spec spec.yaml --out "$T/work/slurm" --slurm | tee again.txt
grep -q "queued or running already" again.txt || fail "queued runs were submitted again"
[[ ! -e slurm/slurm/sweep_1_0.sbatch ]] || fail "a second submission was written"
scontrol update nodename="$host" state=resume || fail "cannot resume the node"
for _ in $(seq 240); do
  "$ceilsim" sweep status "$T/work/slurm" >status.txt
  grep -q ": 4 done," status.txt && break
  sleep 0.5
done
cat status.txt
ls slurm/slurm/task_*_*.out >/dev/null || fail "no task logs"
"$ceilsim" sweep status "$T/work/slurm" | tee status.txt
grep -q "4 runs (run): 4 done, 0 failed, 0 running, 0 pending" status.txt || fail "status"
"$ceilsim" sweep collect "$T/work/slurm" || fail "collect"
# Submitting again: nothing left.
"$ceilsim" sweep --spec spec.yaml --out "$T/work/slurm" --slurm | grep -q "nothing to submit" ||
  fail "a done sweep was submitted again"

# A failing run on Slurm (a world that does not load), waited for: recorded, exit code 1.
printf 'walls: missing_walls.png\nscale: 0.05\n' >broken.yaml
printf 'verb: run\nbase: base.yaml\nworlds: [broken.yaml]\n' >broken_spec.yaml
rc=0
"$ceilsim" sweep --spec broken_spec.yaml --out "$T/work/broken" --slurm --wait >broken.txt 2>&1 || rc=$?
cat broken.txt
[[ $rc == 1 ]] || fail "a failed run on Slurm: exit $rc, expected 1"
grep -q '"exit_code": 2' broken/runs/0000/failed.json || fail "failed.json: $(cat broken/runs/0000/failed.json)"
"$ceilsim" sweep status "$T/work/broken" | grep -q "1 runs (run): 0 done, 1 failed" || fail "status of the failed sweep"

# The same sweep here.
"$ceilsim" sweep --spec spec.yaml --out "$T/work/local" --jobs 2 || fail "the local sweep failed"
"$ceilsim" sweep collect "$T/work/local" || fail "collect (local)"
for r in 0000 0001 0002 0003; do
  cmp "slurm/runs/$r/scenario.yaml" "local/runs/$r/scenario.yaml" || fail "scenario $r differs"
  # Every metric but the wall-clock ones, byte for byte.
  diff <(grep -v -e '"timing_ms\.' -e '"wall_time_s"' "slurm/runs/$r/metrics.json") \
    <(grep -v -e '"timing_ms\.' -e '"wall_time_s"' "local/runs/$r/metrics.json") ||
    fail "run $r: Slurm and local metrics differ"
  grep -q '"ate.estimate_m"' "slurm/runs/$r/metrics.json" || fail "run $r: no ATE"
  cmp "slurm/runs/$r/out/trajectory_est.txt" "local/runs/$r/out/trajectory_est.txt" ||
    fail "run $r: estimated trajectories differ"
done
[[ $(wc -l <slurm/results.csv) == 5 ]] || fail "results.csv: $(cat slurm/results.csv)"
grep -q "data:image/png;base64," slurm/report.html || fail "report without plots"
echo "PASS: Slurm and local sweeps agree on 4 runs"
