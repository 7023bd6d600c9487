#!/usr/bin/env bash
# A sag_sweep over MPI ranks in one Slurm allocation: ranks take cases one at a time from
# rank 0 (which keeps the journal); each rank runs its cases on OpenMP threads (docs/hpc.md).
#
#   sbatch --nodes=4 --ntasks-per-node=8 --cpus-per-task=4 scripts/hpc/mpi.sh \
#          data/sweeps/paper.toml results/paper-mpi
#   # or by hand on one machine: SAGMILL_MPIRUN="mpirun -np 2" bash scripts/hpc/mpi.sh CONFIG OUT
#
# Killed? Submit it again: the journal keeps every finished case.
#SBATCH --job-name=sag_sweep_mpi
#SBATCH --mem-per-cpu=1G
#SBATCH --time=24:00:00
#SBATCH --output=sag_sweep_mpi-%j.log
set -euo pipefail
config="${1:?usage: mpi.sh SWEEP.toml OUT_DIR}"
out="${2:?usage: mpi.sh SWEEP.toml OUT_DIR}"
sweep="${SAGMILL_SWEEP:-sag_sweep}"
threads="${SLURM_CPUS_PER_TASK:-${OMP_NUM_THREADS:-1}}"
export OMP_NUM_THREADS="$threads" OMP_PROC_BIND=close OMP_PLACES=cores
launcher="${SAGMILL_MPIRUN:-srun}"
# shellcheck disable=SC2086 # the launcher is a command line
exec $launcher "$sweep" run "$config" --mpi --threads "$threads" --quiet --out "$out"
