#!/usr/bin/env bash
# A Spotter sweep as a Slurm job array: each array task runs its own slice of the grid.
#
#   sbatch --array=0-9 examples/slurm/sweep.sbatch configs/paper/cartpole.yaml /shared/sweeps/cartpole
#   # ... when the array is done (or any time, for a partial look):
#   spotter report /shared/sweeps/cartpole --out reports/cartpole
#
# The array must be 0-(N-1) (any MIN and STEP work too): spotter reads SLURM_ARRAY_TASK_ID,
# SLURM_ARRAY_TASK_MIN, SLURM_ARRAY_TASK_STEP and SLURM_ARRAY_TASK_COUNT and takes slice
# (ID-MIN)/STEP of COUNT: run i of the grid belongs to task i mod COUNT. The tasks share nothing
# but the output folder, which must be on a shared file system with POSIX locks (NFS with lockd,
# Lustre mounted with -o flock). Resubmitting the same array resumes: finished runs are skipped,
# partial ones continue from their checkpoints; a task killed at its time limit (Slurm sends
# SIGTERM first) leaves its runs resumable.
#
# Each task runs --jobs runs at a time, one CPU each (PPO on the small envs wants one thread).
#SBATCH --job-name=spotter-sweep
#SBATCH --cpus-per-task=4
#SBATCH --mem-per-cpu=1G
#SBATCH --time=04:00:00
#SBATCH --signal=TERM@60
#SBATCH --output=spotter-sweep-%A_%a.out
set -euo pipefail

FILE=${1:?usage: sbatch --array=0-(N-1) sweep.sbatch FILE.yaml OUT_DIR}
OUT=${2:?usage: sbatch --array=0-(N-1) sweep.sbatch FILE.yaml OUT_DIR}
SPOTTER=${SPOTTER:-spotter}   # or the full path of build/bin/spotter

export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
# exec: Slurm's SIGTERM goes straight to the sweep, which forwards it to its runs.
exec "$SPOTTER" sweep "$FILE" --jobs "${SLURM_CPUS_PER_TASK:-1}" --out "$OUT"
