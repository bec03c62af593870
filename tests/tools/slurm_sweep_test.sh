#!/usr/bin/env bash
# The Slurm path of ptisim sweep, for real: a single-node Slurm (munged,
# slurmctld and slurmd on localhost, private sockets, ports and state under a
# temporary folder, started and stopped here) runs the Slurm array script of
# an emitted sweep; `ptisim merge` of it must give the same table as the local
# worker pool for the same seeds. Run by tools/test in CI (it needs root for
# slurmd and takes about a minute); not part of the default ctest run.
# Usage: slurm_sweep_test.sh PATH_TO_PTISIM
set -u
ptisim="$1"
source "$(dirname "$0")/cli_test_lib.sh"

for tool in munged mungekey slurmctld slurmd sbatch sinfo; do
  command -v "$tool" >/dev/null || { echo "FAIL: $tool not found (tools/setup installs slurm-wlm and munge)"; exit 1; }
done

s="$tmp/slurm"
mkdir -p "$s/state" "$s/spool" "$s/munge"
chmod 700 "$s/munge"
mungekey --create --keyfile="$s/munge/munge.key" --force >/dev/null 2>&1 ||
  dd if=/dev/urandom of="$s/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$s/munge/munge.key"
munged --force --key-file="$s/munge/munge.key" --socket="$s/munge/munge.sock" \
  --pid-file="$s/munge/munged.pid" --log-file="$s/munge/munged.log" \
  --seed-file="$s/munge/munged.seed"

node=$(hostname -s)
cpus=$(nproc)
# Ports away from Slurm's defaults, so a real Slurm on the machine is not touched.
cat >"$s/slurm.conf" <<CONF
ClusterName=ptisimtest
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=26817
SlurmdPort=26818
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$s/munge/munge.sock
CredType=cred/munge
StateSaveLocation=$s/state
SlurmdSpoolDir=$s/spool
SlurmctldPidFile=$s/slurmctld.pid
SlurmdPidFile=$s/slurmd.pid
SlurmctldLogFile=$s/slurmctld.log
SlurmdLogFile=$s/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$s/slurm.conf"

stop_slurm() {
  [ -f "$s/slurmd.pid" ] && kill "$(cat "$s/slurmd.pid")" 2>/dev/null
  [ -f "$s/slurmctld.pid" ] && kill "$(cat "$s/slurmctld.pid")" 2>/dev/null
  [ -f "$s/munge/munged.pid" ] && kill "$(cat "$s/munge/munged.pid")" 2>/dev/null
  sleep 1
  rm -rf "$tmp"
}
trap stop_slurm EXIT

slurmctld -f "$s/slurm.conf"
slurmd -f "$s/slurm.conf"
up=0
for _ in $(seq 1 30); do
  if sinfo -h -o '%T' 2>/dev/null | grep -Eq '^(idle|mixed|allocated)'; then up=1; break; fi
  sleep 1
done
if [ "$up" -ne 1 ]; then
  echo "FAIL: the node did not come up"; sinfo 2>&1; tail -20 "$s/slurmctld.log" "$s/slurmd.log"; exit 1
fi

tiny=(--frames 60 --size 320x240)
sweep=(--set slam.semantic.window=6,10 --seeds 2 "${tiny[@]}")
check "local sweep" run 0 sweep "${sweep[@]}" --jobs 2 --out "$tmp/local"
check "emit the jobs" run 0 sweep "${sweep[@]}" --out "$tmp/slurm_sweep" --emit-jobs "$tmp/jobs.txt"
# One CPU a task here so the two-core node runs two at once.
check "sbatch runs the array to the end" sbatch --wait --cpus-per-task=1 "$tmp/jobs.txt.sbatch"
check "four reports" test "$(ls "$tmp"/slurm_sweep/runs/*/report.json 2>/dev/null | wc -l)" -eq 4
check "merge of the Slurm run" run 0 merge "$tmp/slurm_sweep" --out "$tmp/slurm_merged"

deterministic "$tmp/local/results.csv" >"$tmp/local.det"
deterministic "$tmp/slurm_merged/results.csv" >"$tmp/slurm.det"
check "Slurm and the local pool agree" same "$tmp/local.det" "$tmp/slurm.det"

finish
