#!/usr/bin/env bash
# The Slurm adapter, run for real (docs/scale-out.md): starts a single-node Slurm on this machine (Debian's munge
# and slurm-wlm; slurmctld and slurmd on localhost, configured in a scratch folder; root), runs a small plan
# (match, replay and DCRL on two VPAM settings, DDT on one, smoke budget, two seeds) as a job array of 2 shards with
# scripts/slurm-array.sh, requeues one running array task (scontrol requeue: the task is killed and runs again,
# resuming from claims and checkpoints), and compares every run file, learning curve and the leaderboard with one
# local process running the same plan, field for field except wall-clock.
# Usage: [OSIL_BIN=path] scripts/check-slurm.sh [WORK_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
work=$(realpath -m "${1:-$(mktemp -d)}")
export OSIL_BIN=$(realpath "${OSIL_BIN:-build/osil-bench}")
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
mkdir -p "$work/slurm/state" "$work/slurm/spool"
host=$(hostname -s)
cpus=$(nproc)
export SLURM_CONF="$work/slurm/slurm.conf"
cat >"$SLURM_CONF" <<CONF
ClusterName=osil-check
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$work/slurm/state
SlurmdSpoolDir=$work/slurm/spool
SlurmctldPidFile=$work/slurm/slurmctld.pid
SlurmdPidFile=$work/slurm/slurmd.pid
SlurmctldLogFile=$work/slurm/slurmctld.log
SlurmdLogFile=$work/slurm/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
JobRequeue=1
NodeName=$host CPUs=$cpus State=UNKNOWN
PartitionName=check Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
stop() {
  [ -f "$work/slurm/slurmd.pid" ] && kill "$(cat "$work/slurm/slurmd.pid")" 2>/dev/null || true
  [ -f "$work/slurm/slurmctld.pid" ] && kill "$(cat "$work/slurm/slurmctld.pid")" 2>/dev/null || true
}
trap stop EXIT
if ! pgrep -x munged >/dev/null; then
  mkdir -p /run/munge && chown munge:munge /run/munge 2>/dev/null || true # no init system in a container
  munged --force
fi
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"
for _ in $(seq 60); do
  sinfo -h -o %t 2>/dev/null | grep -qE '^(idle|mix|alloc)' && break
  sleep 1
done
sinfo -h -o %t | grep -qE '^(idle|mix|alloc)' || { echo "check-slurm: the node did not come up" >&2; exit 1; }


echo "check-slurm: the plan by one process in $work/a" >&2
plan_a=$(scripts/small-plan.sh "$work/a" "Slurm check")
"$OSIL_BIN" run --plan "$plan_a" --no-progress --quiet >"$work/a.log" 2>&1
echo "check-slurm: the plan as a Slurm array of 2 in $work/b" >&2
plan_b=$(scripts/small-plan.sh "$work/b" "Slurm check")
t0=$(date +%s)
job=$(SBATCH_ARGS="--output=$work/b-%A_%a.log" scripts/slurm-array.sh 2 --plan "$plan_b")
# Requeue array task 1 once it has run a while: Slurm kills it and starts it again.
for _ in $(seq 120); do
  [ "$(squeue -h -j "${job}_1" -o %T 2>/dev/null)" = RUNNING ] && break
  sleep 1
done
sleep 8
scontrol requeue "${job}_1"
echo "check-slurm: requeued array task ${job}_1" >&2
while [ -n "$(squeue -h 2>/dev/null)" ]; do sleep 2; done
t1=$(date +%s)
echo "check-slurm: the array and its leaderboard job took $((t1 - t0)) s; comparing" >&2
echo "check-slurm: array task ${job}_1: $(scontrol show job "${job}_1" | grep -o 'Restarts=[0-9]*')" >&2
python3 scripts/compare_campaigns.py check-slurm "$work/a" "$work/b"
