#!/usr/bin/env bash
# Runs one experiment as a Slurm job array of N shards, then merges the parts once every shard
# has finished. Each array task runs shard (task id + 1) of N into OUT; the merge job waits for
# the whole array (afterok) and writes OUT/<name>.csv and its figures, byte-identical to an
# unsharded `placelearn run`.
#
#   scripts/slurm-shards.sh experiments/scaling.toml 8 results/scaling [extra sbatch options]
#
# A shard that is interrupted (preempted, out of time) resumes from its finished units when
# the array task is requeued. Needs `placelearn` built (cargo build --release) on the shared
# file system.
set -euo pipefail
if [ $# -lt 3 ]; then
  echo "usage: $0 EXPERIMENT.toml N OUT_DIR [sbatch options...]" >&2
  exit 2
fi
exp=$1 n=$2 out=$3
shift 3
bin=${PLACELEARN:-$(pwd)/target/release/placelearn}
mkdir -p "$out/slurm-logs"
array=$(sbatch --parsable --array=0-$((n - 1)) --requeue "$@" \
  --output="$out/slurm-logs/shard-%a.log" \
  --wrap="$bin run $exp --shard \$((SLURM_ARRAY_TASK_ID + 1))/$n -o $out")
sbatch --dependency=afterok:"$array" "$@" --output="$out/slurm-logs/merge.log" \
  --wrap="$bin merge $exp -o $out"
echo "submitted array $array ($n shards) and its merge into $out"
