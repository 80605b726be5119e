# Hardening tests (issue 6; docs/hardening.md): fuzz-corpus replay, bad input at the command line,
# faults (full disk, vanished output folder), numerical guards on /summary and /sensitivity.
# Everything here runs the real binaries; MPI runs use `mpirun -q -n 2` via TRIBOMC_TEST_ENV.

# The libFuzzer target's entry point, built with the project's compiler and fed every file of
# fuzz/corpus (scripts/fuzz.sh grows and minimises that corpus with clang + libFuzzer).
add_executable(fuzz_scene_replay ${CMAKE_SOURCE_DIR}/fuzz/scene_fuzz.cpp ${CMAKE_SOURCE_DIR}/fuzz/replay_main.cpp)
target_link_libraries(fuzz_scene_replay PRIVATE tribomc_io)
add_test(NAME "hardening: the saved fuzz corpus replays through parse_scene with every property holding"
         COMMAND fuzz_scene_replay ${CMAKE_SOURCE_DIR}/fuzz/corpus ${CMAKE_CURRENT_SOURCE_DIR}/regressions
                 ${CMAKE_SOURCE_DIR}/ensembles ${CMAKE_CURRENT_SOURCE_DIR}/scenes)
set_tests_properties("hardening: the saved fuzz corpus replays through parse_scene with every property holding"
                     PROPERTIES LABELS "hardening;io" TIMEOUT 300)

set(_py /usr/bin/python3)
foreach(group check solve run estimate summary work-precision)
  add_test(NAME "hardening: bad input to tribomc ${group} exits 2 with one line naming key, value and allowed"
           COMMAND ${_py} ${CMAKE_CURRENT_SOURCE_DIR}/cli_bad_input.py $<TARGET_FILE:tribomc>
                   ${CMAKE_CURRENT_BINARY_DIR}/bad_${group} ${group})
  # 900 s: about a hundred runs of tribomc each; under AddressSanitizer on a loaded 2-core machine
  # the run group passed 300 s.
  set_tests_properties("hardening: bad input to tribomc ${group} exits 2 with one line naming key, value and allowed"
                       PROPERTIES ENVIRONMENT "${TRIBOMC_TEST_ENV}" TIMEOUT 900 LABELS "hardening;cli")
endforeach()

# Numerical guards: no NaN or inf under /summary or /sensitivity of an ensemble with failed
# samples and NaN periods; statistics skip them.
add_test(NAME "hardening: no NaN or inf reaches /summary or /sensitivity when samples fail or give NaN"
         COMMAND ${_py} ${CMAKE_CURRENT_SOURCE_DIR}/nan_guards.py $<TARGET_FILE:tribomc>
                 ${CMAKE_CURRENT_SOURCE_DIR}/scenes/nan.toml ${CMAKE_CURRENT_BINARY_DIR}/nan_guards)
set_tests_properties("hardening: no NaN or inf reaches /summary or /sensitivity when samples fail or give NaN"
                     PROPERTIES ENVIRONMENT "${TRIBOMC_TEST_ENV}" TIMEOUT 300 LABELS "hardening;mpi")

# Faults during a 2-rank run: a full disk (ulimit -f, SIGXFSZ ignored) while the file is created
# and during the final phase, the output folder removed mid-run, and an error on one rank only.
foreach(mode disk-create disk-finish disk-events vanished one-rank)
  add_test(NAME "hardening: fault ${mode} ends a 2-rank run with a clear message and a non-zero exit"
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/faults.sh $<TARGET_FILE:tribomc>
                   ${CMAKE_CURRENT_SOURCE_DIR}/scenes/disk.toml ${CMAKE_CURRENT_BINARY_DIR}/fault_${mode} ${mode})
  set_tests_properties("hardening: fault ${mode} ends a 2-rank run with a clear message and a non-zero exit"
                       PROPERTIES ENVIRONMENT "${TRIBOMC_TEST_ENV}" TIMEOUT 300 LABELS "hardening;mpi")
endforeach()

# One line per error under mpiexec (issue 18 item 8): `bash jobs/local.sh BAD.toml OUT.h5` prints
# tribomc's one line and exits 2; too many ranks for the slots, and a silent mpiexec failure, say so.
add_test(NAME "hardening: jobs/local.sh with a bad scene prints one line and exits 2 (mpiexec -q), slots checked"
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpiexec_one_line.sh $<TARGET_FILE:tribomc> ${CMAKE_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/one_line)
set_tests_properties("hardening: jobs/local.sh with a bad scene prints one line and exits 2 (mpiexec -q), slots checked"
                     PROPERTIES ENVIRONMENT "${TRIBOMC_TEST_ENV}" TIMEOUT 120 LABELS "hardening;mpi")
