#!/bin/bash
# Start a single-node Slurm on this machine (Debian's slurm-wlm and munge: munged, slurmctld
# and slurmd on localhost), run the g-2 beam as a job array (g2-beam.sbatch), merge the
# partial results with `ep merge`, and compare with the single-process run: the JSON must be
# identical apart from the timing fields (wall_seconds, particle_turns_per_second, threads).
# Needs root (apt-get, daemons). Stops the daemons it started when it ends.
#
#   examples/slurm/run-local.sh [PARTICLES [SHARDS]]      (EP=/path/to/ep to skip the build)

set -euo pipefail

PARTICLES=${1:-200}
SHARDS=${2:-4}
HERE=$(cd "$(dirname "$0")" && pwd)
REPO=$(cd "$HERE/../.." && pwd)
WORK=${WORK:-$(mktemp -d /tmp/ep-slurm.XXXXXX)}
BEAM_ARGS=${BEAM_ARGS:---sigma-delta 1e-3 --sigma-y 0.01 --sigma-x 0.005 --seed 1 --turns 200}
export BEAM_ARGS

say() { printf '+ %s\n' "$*"; }

if ! command -v slurmctld > /dev/null || ! command -v munged > /dev/null; then
    say "apt-get install slurm-wlm munge"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge > "$WORK/apt.log"
fi
if [ -z "${EP:-}" ]; then
    say "cargo build --release -p ep-cli"
    (cd "$REPO" && cargo build --release -q -p ep-cli)
    EP="${CARGO_TARGET_DIR:-$REPO/target}/release/ep"
fi
export EP

# munge: the key the package made, a socket of our own.
mkdir -p "$WORK/munge" "$WORK/state" "$WORK/spool" "$WORK/parts"
chown munge:munge "$WORK/munge"
[ -s /etc/munge/munge.key ] || { say "mungekey"; mungekey --create; chown munge:munge /etc/munge/munge.key; }
MUNGE_SOCKET="$WORK/munge/munge.socket"
say "munged"
runuser -u munge -- /usr/sbin/munged --socket="$MUNGE_SOCKET" --pid-file="$WORK/munge/munged.pid" \
    --log-file="$WORK/munge/munged.log" --seed-file="$WORK/munge/munged.seed"

NODE=$(hostname -s)
export SLURM_CONF="$WORK/slurm.conf"
cat > "$SLURM_CONF" <<CONF
ClusterName=ep-local
SlurmctldHost=$NODE
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$MUNGE_SOCKET
CredType=cred/munge
StateSaveLocation=$WORK/state
SlurmdSpoolDir=$WORK/spool
SlurmctldPidFile=$WORK/slurmctld.pid
SlurmdPidFile=$WORK/slurmd.pid
SlurmctldLogFile=$WORK/slurmctld.log
SlurmdLogFile=$WORK/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
$(slurmd -C | head -n 1) State=UNKNOWN
PartitionName=local Nodes=$NODE Default=YES MaxTime=INFINITE State=UP
CONF

stop() {
    for pid in "$WORK/slurmd.pid" "$WORK/slurmctld.pid" "$WORK/munge/munged.pid"; do
        [ -s "$pid" ] && kill "$(cat "$pid")" 2> /dev/null || true
    done
}
trap stop EXIT

say "slurmctld; slurmd"
slurmctld
slurmd
for _ in $(seq 60); do
    sinfo -h -o '%T' 2> /dev/null | grep -qE '^(idle|mixed|allocated)' && break
    sleep 1
done
sinfo

say "sbatch --wait --array=1-$SHARDS g2-beam.sbatch (beam of $PARTICLES)"
(cd "$WORK" && sbatch --wait --array="1-$SHARDS" \
    --export="ALL,EP=$EP,BEAM=$PARTICLES,OUT=$WORK/parts" "$HERE/g2-beam.sbatch")
ls -l "$WORK/parts"
cat "$WORK"/g2-beam-*.log

say "ep merge parts/part-*.json"
"$EP" merge "$WORK"/parts/part-*.json > "$WORK/merged.json"
say "ep g2 --ring --beam $PARTICLES (one process, 2 threads)"
# shellcheck disable=SC2086
"$EP" g2 --particle muon --magic --ring --beam "$PARTICLES" $BEAM_ARGS --threads 2 --json \
    > "$WORK/single.json" 2> /dev/null

timing='del(.wall_seconds, .particle_turns_per_second, .threads)'
jq -S -c "$timing" "$WORK/single.json" > "$WORK/single.cmp"
jq -S -c . "$WORK/merged.json" > "$WORK/merged.cmp"
jq . "$WORK/merged.json"
if cmp -s "$WORK/single.cmp" "$WORK/merged.cmp"; then
    echo "IDENTICAL: the merged job array equals the single-process run (timing fields aside)"
else
    echo "DIFFERENT:"; diff "$WORK/single.cmp" "$WORK/merged.cmp" || true
    exit 1
fi
