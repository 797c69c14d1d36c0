#!/bin/bash
#SBATCH --job-name=sting-study
#SBATCH --array=1-4
#SBATCH --cpus-per-task=4
#SBATCH --time=01:00:00
#SBATCH --signal=B:TERM@60
# One shard of a trade study per task of a Slurm job array:
#   sbatch --array=1-N examples/cookbook/study_array.sbatch STUDY OUT N
# runs shard K of N (K the task's index) into OUT/shards/K, on a file system
# every node sees; then merge once. A task stopped at its time limit (SIGTERM
# a minute before) keeps its cases: submit it again (--array=K) to run the
# rest. Outside Slurm it runs the N shards in turn and merges them, by default
# examples/guide/lhs_radii.study.json in 4 shards into a temporary folder.
set -eu
sting=${STING:-build/sting}
study=${1:-examples/guide/lhs_radii.study.json}
n=${3:-4}
if [ -n "${SLURM_ARRAY_TASK_ID:-}" ]; then
  out=${2:?give the output folder: sbatch --array=1-N study_array.sbatch STUDY OUT N}
  exec "$sting" study "$study" --out "$out/shards/$SLURM_ARRAY_TASK_ID" \
    --shard "$SLURM_ARRAY_TASK_ID/$n" --jobs "${SLURM_CPUS_PER_TASK:-0}" --resume --quiet
fi
out=${2:-$(mktemp -d)}
for k in $(seq "$n"); do
  "$sting" study "$study" --out "$out/shards/$k" --shard "$k/$n" --resume --quiet
done
"$sting" study "$study" --merge "$out"/shards/* --out "$out/merged"
echo "merged: $out/merged/results.csv"
