#!/usr/bin/env bash
# The whole test suite on a fresh Debian 12 machine: install dependencies, build with warnings as
# errors, run every CTest test (unit, MPI on 1-3 ranks, CLI, scripts). Long validation runs carry
# the CTest label `long` and the Slurm test the label `slurm`; set TRIBOMC_TEST_LABELS=quick to
# skip both (CI runs everything while the total stays well inside its 90-minute budget).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
BUILD_DIR=${BUILD_DIR:-build} bash scripts/build.sh -DTRIBOMC_WERROR=ON
cd "${BUILD_DIR:-build}"
args=(--output-on-failure -j2 --timeout 900)
if [ "${TRIBOMC_TEST_LABELS:-all}" = quick ]; then
  args+=(-LE "long|slurm")
fi
ctest "${args[@]}"
