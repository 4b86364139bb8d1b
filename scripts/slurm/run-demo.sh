#!/bin/bash
# The README's "Large sweeps on a cluster" recipe, run for real on a one-node
# Slurm cluster on this machine (Debian's slurm-wlm and munge, no cgroups):
#   1. the unsharded sweep, for reference;
#   2. a job array of 4 shards, one of which gets a 1-minute time limit with
#      --signal=B:TERM@50 so that Slurm sends it SIGTERM part-way (B: signals
#      the batch step, which `exec` makes the sweep itself; without B: Slurm
#      signals only srun steps). A shard takes longer than the limit, so the
#      time limit's own SIGTERM stops it at the latest;
#   3. `sweep merge` refusing the incomplete shard;
#   4. that shard resubmitted with --resume;
#   5. the merge, compared byte for byte (cmp) with the unsharded sweep.
# Run as root from the repository: bash scripts/slurm/run-demo.sh
# Not part of the tests (it installs packages and takes a few minutes).
set -euo pipefail

REPO=$(cd "$(dirname "$0")/../.." && pwd)
W=${W:-/tmp/capsim-slurm-demo}
CAPSIM=${CAPSIM:-$REPO/target/release/capsim}
# A small sweep (200 points) made slow enough per point (a long transient) for
# a shard to outlive its limit: over a minute per shard on one core.
SWEEP=(sweep paper-fig3 --range 0.5:2.5 --steps 200 --transient ${TRANSIENT:-30000} --record 50)

say() { printf '\n== %s\n' "$*"; }

say "install slurm-wlm and munge"
if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
  apt-get update -q >/dev/null
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q slurm-wlm munge >/dev/null
fi
slurmctld -V
[ -x "$CAPSIM" ] || (cd "$REPO" && cargo build --release -q)
"$CAPSIM" --version

rm -rf "$W"
mkdir -p "$W"/{state,spool,log,shards}
PIDS=()
cleanup() {
  # Stop only the daemons this script started, by their pid.
  for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null || true; done
}
trap cleanup EXIT

say "start munge"
if [ ! -s /etc/munge/munge.key ]; then mungekey --create --force; fi
chown munge:munge /etc/munge/munge.key && chmod 400 /etc/munge/munge.key
mkdir -p "$W/munge" && chown munge:munge "$W/munge" && chmod 755 "$W/munge"
chmod 755 "$W"
runuser -u munge -- /usr/sbin/munged --socket="$W/munge/socket" --pid-file="$W/munge/munged.pid" \
  --log-file="$W/munge/munged.log" --seed-file="$W/munge/seed"
sleep 1
PIDS+=("$(cat "$W/munge/munged.pid")")

say "start slurmctld and slurmd (one node: localhost)"
export SLURM_CONF="$W/slurm.conf"
cat > "$SLURM_CONF" <<CONF
ClusterName=capsim-demo
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$W/munge/socket
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
StateSaveLocation=$W/state
SlurmdSpoolDir=$W/spool
SlurmctldPidFile=$W/slurmctld.pid
SlurmdPidFile=$W/slurmd.pid
SlurmctldLogFile=$W/log/slurmctld.log
SlurmdLogFile=$W/log/slurmd.log
KillWait=30
OverTimeLimit=0
NodeName=localhost NodeHostname=localhost CPUs=$(nproc) State=UNKNOWN
PartitionName=demo Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld
sleep 2
PIDS+=("$(cat "$W/slurmctld.pid")")
slurmd -N localhost
sleep 3
PIDS+=("$(cat "$W/slurmd.pid")")
sinfo

say "reference: the unsharded sweep"
"$CAPSIM" "${SWEEP[@]}" --threads "$(nproc)" --out "$W/full"

say "job array: 4 shards; shard 3 gets a 1-minute limit with SIGTERM 50 s before it"
cat > "$W/shard.sh" <<JOB
#!/bin/bash
#SBATCH --array=0-3
#SBATCH --cpus-per-task=1
#SBATCH --time=10
#SBATCH --signal=B:TERM@50
#SBATCH --output=$W/log/shard-%a.out
exec "$CAPSIM" ${SWEEP[*]} --threads 1 --shard \${SLURM_ARRAY_TASK_ID}/4 \\
  --out $W/shards/\${SLURM_ARRAY_TASK_ID} \${RESUME:-}
JOB
cat "$W/shard.sh"
JOB=$(sbatch --parsable --hold "$W/shard.sh")
scontrol update JobId="${JOB}_3" TimeLimit=1
scontrol release "$JOB"
sleep 2
squeue -o '%.12i %.8T %.10l %.10M %R'
while squeue -h -j "$JOB" | grep -q .; do sleep 5; done
for i in 0 1 2 3; do printf 'shard %s: ' "$i"; tail -n 1 "$W/log/shard-$i.out"; done
grep -h "JobId=${JOB}_3" "$W/log/slurmctld.log" | grep -E "WEXITSTATUS|Time limit" || true
grep -h '"done"\|"complete"' "$W/shards/3/manifest.json" "$W/shards/3.partial/manifest.json" 2>/dev/null || true

say "merge refuses the incomplete shard (exit 2 expected)"
set +e
"$CAPSIM" sweep merge "$W"/shards/{0,1,2,3} --out "$W/merged"
echo "exit $?"; set -e
if [ -e "$W/merged" ]; then echo "merged written: the shard was not interrupted"; exit 1; fi
echo "nothing written"

say "resubmit shard 3 with --resume"
sbatch --wait --array=3 --time=10 --export=ALL,RESUME=--resume "$W/shard.sh"
tail -n 1 "$W/log/shard-3.out"

say "merge and compare with the unsharded sweep"
"$CAPSIM" sweep merge "$W"/shards/{0,1,2,3} --out "$W/merged"
for f in sweep.csv poincare.csv manifest.json; do
  cmp "$W/full/$f" "$W/merged/$f" && echo "$f: identical ($(wc -l < "$W/full/$f") lines)"
done
say "done"
