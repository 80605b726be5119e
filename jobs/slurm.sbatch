#!/bin/bash
# A tribomc ensemble as a Slurm batch job.
#
#   sbatch [--ntasks=N] jobs/slurm.sbatch SCENE OUT.h5 [extra tribomc run options]
#
# - One MPI rank per task; rank 0 also computes (its scheduler thread answers chunk requests), so
#   ask for as many tasks as cores. --cpus-per-task=1 is right: a rank is single-threaded apart
#   from rank 0's mostly idle server thread.
# - The binary is $TRIBOMC (export it, or sbatch --export=ALL,TRIBOMC=/path/to/tribomc), default
#   build/tribomc of the checkout the script is submitted from ($SLURM_SUBMIT_DIR).
# - --resume is always passed: a requeued or restarted job continues the file where the previous
#   attempt stopped (only rows not yet run are computed), and a first attempt starts it.
# - Ranks are started with mpirun (Open MPI reads the allocation from Slurm). `srun --mpi=pmix`
#   works as well with Debian's Open MPI; --mpi=pmi2 does not.
# - Exit status: tribomc's (0 ok, 2 bad input, 3 finished with failed samples, 1 other).
# - mpirun runs with -q (Open MPI 4.1): an error is tribomc's one line, without the two blocks
#   mpirun adds when a rank exits non-zero. -q also hides Open MPI's own failures (e.g. "not enough
#   slots": exit 1, no text; under Slurm the slots are the allocation's tasks, so -n SLURM_NTASKS
#   fits); a failure without any message is reported below with how to see it.
#SBATCH --job-name=tribomc
#SBATCH --ntasks=2
#SBATCH --cpus-per-task=1
#SBATCH --time=01:00:00
#SBATCH --requeue
#SBATCH --output=tribomc-%j.out
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: sbatch [--ntasks=N] jobs/slurm.sbatch SCENE OUT.h5 [tribomc run options]" >&2
  exit 2
fi
scene=$1 out=$2
shift 2
submit=${SLURM_SUBMIT_DIR:-$PWD}
tribomc=${TRIBOMC:-$submit/build/tribomc}
if [ "$(id -u)" = 0 ]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
echo "tribomc ensemble: $scene -> $out on ${SLURM_NTASKS:-?} tasks (job ${SLURM_JOB_ID:-?})"
errlog=$(mktemp)
trap 'rm -f "$errlog"' EXIT
set +e
{ mpirun -q -n "${SLURM_NTASKS:-2}" "$tribomc" run "$scene" --out "$out" --resume "$@" 2>&1 1>&3 3>&- \
    | tee "$errlog" >&2 3>&-; rc=${PIPESTATUS[0]}; } 3>&1
set -e
if [ "$rc" != 0 ] && [ ! -s "$errlog" ]; then
  echo "error: mpirun exited with code $rc without a message (-q hides Open MPI's own errors); rerun without -q to see it" >&2
fi
if [ "$rc" = 0 ] || [ "$rc" = 3 ]; then "$tribomc" summary "$out"; fi
exit "$rc"
