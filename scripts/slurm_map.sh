#!/usr/bin/env bash
# A period map on a Slurm cluster, without Python: one array task per shard, then one
# merge. Submit from the repository root (after `cargo build --release -p wheelrail-cli`):
#
#   sbatch --array=0-15 scripts/slurm_map.sh            # 16 shards
#   sbatch --dependency=afterok:<array job id> --wrap "target/release/wheelrail merge out/slurm-map"
#
# The grid is X and Y (environment, as for --x and --y), the folder OUT.
# Each task runs shard $SLURM_ARRAY_TASK_ID of $SLURM_ARRAY_TASK_COUNT: the row chunks k with
# k mod N = I, journalled in out/slurm-map/shard-I-of-N (the folder must be on a file system
# every node sees). A task that is killed (time limit, pre-emption) is resubmitted with the
# same command: --resume reuses the rows it finished. `wheelrail merge` checks that every
# shard ran the same command and finished, and writes map.csv, run.json and map.png exactly
# as an unsharded `wheelrail map` would (bit for bit; run.json's `execution` differs).
#
# Cost: about 5 core-hours for 1000 × 1000 points with --lyapunov, less without (measured
# on a 200 × 200 map, BENCHMARKS.md); with 16 tasks of 8 cores, a few minutes per task. The same lines work for
# `wheelrail basins` and `wheelrail sweep` (with its own options).
#SBATCH --job-name=wheelrail-map
#SBATCH --cpus-per-task=8
#SBATCH --time=01:00:00
#SBATCH --output=out/slurm-map/%A_%a.log
#SBATCH --requeue
set -euo pipefail
: "${SLURM_ARRAY_TASK_ID:?submit with sbatch --array=0-(N-1)}"
: "${SLURM_ARRAY_TASK_COUNT:?submit with sbatch --array=0-(N-1)}"
OUT=${OUT:-out/slurm-map}
X=${X:-omega:1.08:1.15:1000}
Y=${Y:-mu_k22:100:1400:1000}
mkdir -p "$OUT"
SHARD="$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT"
ARGS=(map --x "$X" --y "$Y" --set zeta=0.013
      --threads "${SLURM_CPUS_PER_TASK:-1}" --out "$OUT" --shard "$SHARD")
DIR=$(printf '%s/shard-%03d-of-%03d' "$OUT" "$SLURM_ARRAY_TASK_ID" "$SLURM_ARRAY_TASK_COUNT")
if [ -f "$DIR/chunks/spec.json" ]; then
  ARGS+=(--resume)   # a requeued task: keep what it finished
fi
target/release/wheelrail "${ARGS[@]}"
