#!/usr/bin/env bash
# A sag_sweep as a Slurm job array: each array task runs one shard of the sweep's cases
# into its own folder; `sag_sweep merge` joins them when all are done (docs/hpc.md).
#
#   sbatch --array=1-32 scripts/hpc/slurm-array.sh data/sweeps/paper.toml results/paper
#   # afterwards (or as a dependent job, sbatch --dependency=afterok:<jobid> ...):
#   sag_sweep merge results/paper/shard-*-of-32 --out results/paper/merged
#
# A task that is killed (time limit, node failure) is resubmitted as it is: the shard's
# journal keeps every finished case and the rerun does only the rest.
#SBATCH --job-name=sag_sweep
#SBATCH --cpus-per-task=4
#SBATCH --mem-per-cpu=1G
#SBATCH --time=24:00:00
#SBATCH --output=sag_sweep-%A_%a.log
set -euo pipefail
config="${1:?usage: slurm-array.sh SWEEP.toml OUT_DIR}"
out="${2:?usage: slurm-array.sh SWEEP.toml OUT_DIR}"
sweep="${SAGMILL_SWEEP:-sag_sweep}"          # the binary (on PATH after an install)
task="${SLURM_ARRAY_TASK_ID:?not in a Slurm array job}"
count="${SLURM_ARRAY_TASK_COUNT:?not in a Slurm array job}"
# Slurm's array indices are 1..count here (--array=1-N), the shard's i of i/n.
threads="${SLURM_CPUS_PER_TASK:-1}"
export OMP_NUM_THREADS="$threads" OMP_PROC_BIND=close OMP_PLACES=cores
exec "$sweep" run "$config" --shard "$task/$count" --threads "$threads" --quiet --no-plots \
  --out "$out/shard-$task-of-$count"
