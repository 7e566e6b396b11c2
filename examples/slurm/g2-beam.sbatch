#!/bin/bash
# A Slurm job array tracking one muon beam in the g-2 storage ring, one shard per array task:
# task I of N runs `ep g2 --ring --beam BEAM --shard I/N` and writes its partial result, which
# `ep merge` combines into exactly (bit for bit) the result of the unsharded run.
#
#   sbatch --array=1-8 --export=ALL,EP=/path/to/ep,BEAM=100000,OUT=$PWD/parts g2-beam.sbatch
#   ep merge parts/part-*.json
#
# Environment: EP (the ep binary; default `ep` on PATH), BEAM (particles in the whole beam),
# OUT (directory for the partial results; must exist and be shared by the nodes), BEAM_ARGS
# (the beam's other options; the default is the README's beam). Every task must get the same
# BEAM and BEAM_ARGS: the partial results carry the configuration and `ep merge` refuses a mix.
#
#SBATCH --job-name=g2-beam
#SBATCH --cpus-per-task=1
#SBATCH --output=g2-beam-%A_%a.log

set -euo pipefail

EP=${EP:-ep}
BEAM=${BEAM:?set BEAM to the number of particles in the whole beam}
OUT=${OUT:?set OUT to the directory of the partial results}
BEAM_ARGS=${BEAM_ARGS:---sigma-delta 1e-3 --sigma-y 0.01 --sigma-x 0.005 --seed 1 --turns 200}
SHARDS=${SLURM_ARRAY_TASK_COUNT:?submit as a job array (sbatch --array=1-N)}
TASK=${SLURM_ARRAY_TASK_ID:?submit as a job array (sbatch --array=1-N)}

# shellcheck disable=SC2086 # BEAM_ARGS is a list of options
"$EP" g2 --particle muon --magic --ring --beam "$BEAM" $BEAM_ARGS \
    --shard "$TASK/$SHARDS" --threads "${SLURM_CPUS_PER_TASK:-1}" --json \
    > "$OUT/part-$TASK.json.tmp"
mv "$OUT/part-$TASK.json.tmp" "$OUT/part-$TASK.json"
