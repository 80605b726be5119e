#!/bin/sh
# Build with AddressSanitizer + UndefinedBehaviorSanitizer and run the unit and MPI tests
# (issue 6 item 3; docs/hardening.md). Called from .ci/run.
#
#   scripts/test-sanitize.sh [extra ctest arguments]
#
# Build dir: $ASAN_BUILD (default build-asan), -DTRIBOMC_SANITIZE=ON. Tests: every CTest test
# except the labels long and slurm (and asan-skip: tests too slow under ASan to be worth it).
# Any ASan/UBSan report fails its test: halt_on_error=1 for both, leaks checked at exit with the
# suppressions in tests/lsan.supp (allocations inside Open MPI / PMIx / hwloc only).
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
build=${ASAN_BUILD:-$root/build-asan}
jobs=${JOBS:-2}
t0=$(date +%s)
# No -Werror here: the main CI build enforces it; this build is about run-time findings.
cmake -S "$root" -B "$build" -DTRIBOMC_SANITIZE=ON -DTRIBOMC_BENCHMARKS=OFF \
      -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build" -j"$jobs"
t1=$(date +%s)
# fast_unwind_on_malloc=0: Open MPI's libraries have no frame pointers and it dlcloses its MCA
# components at MPI_Finalize, so the fast unwinder records one frame in an unloaded module
# ("<unknown module>", which GCC 12's LSan cannot suppress). The slow DWARF unwinder records the
# whole allocation stack, whose libmpi/libopen-pal frames tests/lsan.supp then matches.
export ASAN_OPTIONS="detect_leaks=1:halt_on_error=1:abort_on_error=0:exitcode=86:strict_init_order=1:detect_stack_use_after_return=0:check_initialization_order=1:fast_unwind_on_malloc=0:malloc_context_size=30"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:exitcode=87"
export LSAN_OPTIONS="suppressions=$root/tests/lsan.supp:print_suppressions=0"
# Open MPI as root, more ranks than cores (also set per test; repeated here for scripts' mpiexec).
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
set +e
(cd "$build" && ctest -LE 'long|slurm|asan-skip' -j"$jobs" --output-on-failure --timeout 900 "$@")
rc=$?
t2=$(date +%s)
echo "test-sanitize.sh: build $((t1 - t0)) s, tests $((t2 - t1)) s, total $((t2 - t0)) s, ctest exit $rc" >&2
exit $rc
