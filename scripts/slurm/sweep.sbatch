#!/usr/bin/env bash
# A sweep on a Slurm cluster (docs/cluster.md): seed 002's grid over CMA-ES's sigma0, ten
# repeats each, the runs spread over every task of the job, one run per task at a time with
# --cpus-per-task threads inside. Task 0 hands the runs out and writes the one database, on the
# node the job starts on; the nodes need no shared file system.
#
#   sbatch scripts/slurm/sweep.sbatch            then: evogait table --sweep 1 --db sweep.db
#
# Everything below the #SBATCH lines can be changed from the environment (sbatch --export):
# EVOGAIT (the program), EVOGAIT_ROBOT, EVOGAIT_GRID, EVOGAIT_REPEATS, EVOGAIT_BUDGET,
# EVOGAIT_DB, and EVOGAIT_LAUNCH (the launcher; tests/cli/mpi_test.sh runs this script with
# mpirun in its place).
#SBATCH --job-name=evogait-sweep
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=8
#SBATCH --cpus-per-task=4
#SBATCH --time=04:00:00
#SBATCH --output=evogait-sweep-%j.log
set -euo pipefail

evogait="${EVOGAIT:-evogait}"
launch="${EVOGAIT_LAUNCH:-srun --mpi=pmix}"
threads="${SLURM_CPUS_PER_TASK:-1}"

# One line, the launcher in front: the same command runs under srun or mpirun.
$launch "$evogait" sweep --mpi --workers "$threads" \
  --robot "${EVOGAIT_ROBOT:-darwin}" --optimizer cmaes \
  --grid "${EVOGAIT_GRID:-sigma0=0.05,0.1,0.2,0.3,0.5}" --repeats "${EVOGAIT_REPEATS:-10}" \
  --budget "${EVOGAIT_BUDGET:-1800}" --db "${EVOGAIT_DB:-sweep.db}" --json
