# MPI tests of the ensemble room (launched with mpiexec; TRIBOMC_TEST_ENV lets Open MPI run as root
# and oversubscribe the 2 cores). Test programs under mpi/ are plain MPI executables.
set(_mpiexec ${MPIEXEC_EXECUTABLE})
if(NOT _mpiexec)
  set(_mpiexec mpiexec)
endif()

# The scheduler depends on MPI only: its programs compile scheduler.cpp directly, so they build
# even while other rooms' sources are in flux.
add_executable(ensemble_sched_slow_rank0 mpi/sched_slow_rank0.cpp ${CMAKE_SOURCE_DIR}/src/ensemble/scheduler.cpp)
target_include_directories(ensemble_sched_slow_rank0 PRIVATE ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(ensemble_sched_slow_rank0 PRIVATE MPI::MPI_CXX)
add_test(NAME "ensemble: scheduler keeps granting while rank 0 is in a slow sample (-n 3)"
         COMMAND ${_mpiexec} -n 3 --oversubscribe $<TARGET_FILE:ensemble_sched_slow_rank0>)
set_tests_properties("ensemble: scheduler keeps granting while rank 0 is in a slow sample (-n 3)"
                     PROPERTIES ENVIRONMENT "${TRIBOMC_TEST_ENV}" TIMEOUT 60)

# Micro-benchmark (bench/ensemble_grant_rate.sh runs it at -n 16 --oversubscribe).
add_executable(ensemble_grant_rate mpi/grant_rate.cpp ${CMAKE_SOURCE_DIR}/src/ensemble/scheduler.cpp)
target_include_directories(ensemble_grant_rate PRIVATE ${CMAKE_SOURCE_DIR}/include)
target_link_libraries(ensemble_grant_rate PRIVATE MPI::MPI_CXX)

# Whole-program tests of `tribomc run` (scripts: mpiexec, then h5py comparisons).
add_test(NAME "ensemble: identical /inputs and /samples on 1, 2 and 3 ranks"
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/repro.sh $<TARGET_FILE:tribomc>
                 ${CMAKE_CURRENT_SOURCE_DIR}/scenes/repro.toml ${CMAKE_CURRENT_BINARY_DIR}/repro)
add_test(NAME "ensemble: a 2-rank run killed with SIGKILL resumes to a bit-identical file"
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/kill_resume.sh $<TARGET_FILE:tribomc>
                 ${CMAKE_CURRENT_SOURCE_DIR}/scenes/kill.toml ${CMAKE_CURRENT_BINARY_DIR}/kill 0.3)
set_tests_properties("ensemble: identical /inputs and /samples on 1, 2 and 3 ranks"
                     "ensemble: a 2-rank run killed with SIGKILL resumes to a bit-identical file"
                     PROPERTIES ENVIRONMENT "${TRIBOMC_TEST_ENV}" TIMEOUT 300)
# The same with per-sample event logs (/events): a small cap so some logs are cut and counted.
add_test(NAME "ensemble: identical /events on 1, 2 and 3 ranks (outputs.events on, cap 25)"
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/repro.sh $<TARGET_FILE:tribomc>
                 ${CMAKE_CURRENT_SOURCE_DIR}/scenes/repro.toml ${CMAKE_CURRENT_BINARY_DIR}/repro_events
                 --set outputs.events=true --events-cap 25)
add_test(NAME "ensemble: a 2-rank run killed with SIGKILL early and in the final phase resumes to a bit-identical file"
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/kill_phases.sh $<TARGET_FILE:tribomc>
                 ${CMAKE_CURRENT_SOURCE_DIR}/scenes/kill.toml ${CMAKE_CURRENT_BINARY_DIR}/kill_phases)
set_tests_properties("ensemble: a 2-rank run killed with SIGKILL early and in the final phase resumes to a bit-identical file"
                     PROPERTIES ENVIRONMENT "${TRIBOMC_TEST_ENV}" TIMEOUT 300 LABELS mpi)
add_test(NAME "ensemble: a run with events killed with SIGKILL, its staging cut, resumes to a bit-identical file"
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/kill_resume.sh $<TARGET_FILE:tribomc>
                 ${CMAKE_CURRENT_SOURCE_DIR}/scenes/kill.toml ${CMAKE_CURRENT_BINARY_DIR}/kill_events 0.3
                 --set outputs.events=true)
# Replay (`tribomc solve FILE.h5 --sample I --json`) against the file: closed-form mechanics, and
# the default scene's heat and wear on the RK path (fewer samples).
add_test(NAME "ensemble: solve --sample replays three rows bit for bit with their /events (mechanics)"
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/replay.py $<TARGET_FILE:tribomc>
                 ${CMAKE_CURRENT_SOURCE_DIR}/scenes/repro.toml ${CMAKE_CURRENT_BINARY_DIR}/replay mech
                 --events-cap 40)
add_test(NAME "ensemble: solve --sample replays three rows bit for bit with their /events (heat and wear)"
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/replay.py $<TARGET_FILE:tribomc>
                 ${CMAKE_SOURCE_DIR}/ensembles/default.toml ${CMAKE_CURRENT_BINARY_DIR}/replay heat
                 --set design.samples=24)
# The finish phase redoes /bifurcation from /events (settled impact speeds, not v_impact_max).
add_test(NAME "ensemble: a k sweep with events on stores its bifurcation diagram from /events"
         COMMAND sh -c "rm -f bif.h5 && mpiexec -n 2 $<TARGET_FILE:tribomc> run ${CMAKE_SOURCE_DIR}/ensembles/bifurcation-k.toml --out bif.h5 --quiet --set outputs.events=true --set design.points=81 && /usr/bin/python3 -c \"import h5py, numpy as np; f = h5py.File('bif.h5', 'r'); b = f['bifurcation']; o = b['offsets'][()]; assert b['source'][0] == b'events', b['source'][()]; assert o.size == 82 and o[-1] == b['v_impact'].shape[0] and o[-1] > 81, o; assert np.all(np.diff(o) >= 0); print('bifurcation from /events:', o[-1], 'settled impact speeds over 81 values of k')\""
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties("ensemble: a k sweep with events on stores its bifurcation diagram from /events"
                     PROPERTIES ENVIRONMENT "${TRIBOMC_TEST_ENV}" TIMEOUT 60)
set_tests_properties("ensemble: identical /events on 1, 2 and 3 ranks (outputs.events on, cap 25)"
                     "ensemble: a run with events killed with SIGKILL, its staging cut, resumes to a bit-identical file"
                     "ensemble: solve --sample replays three rows bit for bit with their /events (mechanics)"
                     "ensemble: solve --sample replays three rows bit for bit with their /events (heat and wear)"
                     PROPERTIES ENVIRONMENT "${TRIBOMC_TEST_ENV}" TIMEOUT 300)
add_test(NAME "ensemble: failed samples are stored with reasons, counted as failed, exit 3"
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/failures.sh $<TARGET_FILE:tribomc>
                 ${CMAKE_CURRENT_SOURCE_DIR}/scenes/repro.toml ${CMAKE_CURRENT_BINARY_DIR}/failures)
set_tests_properties("ensemble: failed samples are stored with reasons, counted as failed, exit 3"
                     PROPERTIES ENVIRONMENT "${TRIBOMC_TEST_ENV}" TIMEOUT 60)

# The batch script on a real single-node Slurm started from Debian's packages (label slurm; CI
# runs the label: ctest -L slurm). Installs the packages with apt when they are missing.
add_test(NAME "ensemble: jobs/slurm.sbatch on a local single-node Slurm cluster"
         COMMAND ${CMAKE_SOURCE_DIR}/scripts/slurm_local.sh $<TARGET_FILE:tribomc>
                 ${CMAKE_CURRENT_SOURCE_DIR}/scenes/repro.toml ${CMAKE_CURRENT_BINARY_DIR}/slurm)
set_tests_properties("ensemble: jobs/slurm.sbatch on a local single-node Slurm cluster"
                     PROPERTIES LABELS slurm TIMEOUT 300)

# Sensitivity post-pass and report (issue 5; docs/sensitivity.md): test models through `tribomc run`
# (quick: one run per model; long: the 32-seed coverage and the RMSE slopes), and report.py.
set(_py3 /usr/bin/python3)
add_test(NAME "sensitivity: Ishigami and g-function through tribomc run give the analytic indices within their CIs"
         COMMAND ${_py3} ${CMAKE_CURRENT_SOURCE_DIR}/check_sobol_models.py $<TARGET_FILE:tribomc> ${CMAKE_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/sobol_quick quick)
add_test(NAME "sensitivity: 95 % bootstrap CIs cover the analytic indices in at least 85 % of 32 seeds at N = 2^14"
         COMMAND ${_py3} ${CMAKE_CURRENT_SOURCE_DIR}/check_sobol_models.py $<TARGET_FILE:tribomc> ${CMAKE_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/sobol_coverage coverage)
add_test(NAME "sensitivity: RMSE of the indices falls like N^-1/2 with a Monte Carlo base and faster with Sobol"
         COMMAND ${_py3} ${CMAKE_CURRENT_SOURCE_DIR}/check_sobol_models.py $<TARGET_FILE:tribomc> ${CMAKE_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/sobol_slopes slopes)
add_test(NAME "report: scripts/report.py figures and index.md/html show the file's numbers (heatmap = ST, exceedance and classes = numpy on /samples); Chromium renders index.html"
         COMMAND ${_py3} ${CMAKE_CURRENT_SOURCE_DIR}/check_report.py $<TARGET_FILE:tribomc> ${CMAKE_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/report)
set_tests_properties("sensitivity: Ishigami and g-function through tribomc run give the analytic indices within their CIs"
                     PROPERTIES ENVIRONMENT "${TRIBOMC_TEST_ENV}" TIMEOUT 120)
# ~40 s on an idle 2-core machine (four small runs, five reports, one Chromium screenshot); the
# margin is for a loaded one.
set_tests_properties("report: scripts/report.py figures and index.md/html show the file's numbers (heatmap = ST, exceedance and classes = numpy on /samples); Chromium renders index.html"
                     PROPERTIES ENVIRONMENT "${TRIBOMC_TEST_ENV}" TIMEOUT 300)
set_tests_properties("sensitivity: 95 % bootstrap CIs cover the analytic indices in at least 85 % of 32 seeds at N = 2^14"
                     "sensitivity: RMSE of the indices falls like N^-1/2 with a Monte Carlo base and faster with Sobol"
                     PROPERTIES ENVIRONMENT "${TRIBOMC_TEST_ENV}" TIMEOUT 1800 LABELS long)

# Stop on a target ([design.target], issue 5 item 6): batches, widths recomputed from the file,
# the stop rule, ranks 1/2/3, --resume, saltelli st_width and a class probability.
add_test(NAME "ensemble: a [design.target] run grows in doubling batches and stops when the CI is narrow enough"
         COMMAND ${_py3} ${CMAKE_CURRENT_SOURCE_DIR}/check_target.py $<TARGET_FILE:tribomc> ${CMAKE_CURRENT_BINARY_DIR}/target)
set_tests_properties("ensemble: a [design.target] run grows in doubling batches and stops when the CI is narrow enough"
                     PROPERTIES ENVIRONMENT "${TRIBOMC_TEST_ENV}" TIMEOUT 300)

# Scenes in physical units (issue 7).
include(${CMAKE_CURRENT_SOURCE_DIR}/physical.cmake)

# tribomc summary shows the exceedance probabilities and the class-conditional statistics.
add_test(NAME "summary: exceedance probabilities and class-conditional means, text and --json, equal numpy on /samples"
         COMMAND ${_py3} ${CMAKE_CURRENT_SOURCE_DIR}/check_summary.py $<TARGET_FILE:tribomc> ${CMAKE_CURRENT_BINARY_DIR}/summary)
set_tests_properties("summary: exceedance probabilities and class-conditional means, text and --json, equal numpy on /samples"
                     PROPERTIES ENVIRONMENT "${TRIBOMC_TEST_ENV}" TIMEOUT 120)

# Every dataset of a result file has `units` and `description` (docs/result-file.md "Attributes"),
# and /design marks the saltelli blocks and morris steps (checked against /inputs/values).
add_test(NAME "result file: every dataset has units and a description; /design marks saltelli blocks and morris steps"
         COMMAND ${_py3} ${CMAKE_CURRENT_SOURCE_DIR}/check_attributes.py $<TARGET_FILE:tribomc> ${CMAKE_CURRENT_BINARY_DIR}/attributes)
set_tests_properties("result file: every dataset has units and a description; /design marks saltelli blocks and morris steps"
                     PROPERTIES ENVIRONMENT "${TRIBOMC_TEST_ENV}" TIMEOUT 180)

# Resume from the file alone (docs/result-file.md "Resuming"): `run FILE.h5 --resume` after a kill
# in the row phase (the command `summary` prints) and after a kill while creating the file (only
# FILE.h5.tmp left); a mismatching scene names every differing key.
add_test(NAME "ensemble: run FILE.h5 --resume continues a killed file from its stored scene, also from FILE.h5.tmp"
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/resume_from_file.sh $<TARGET_FILE:tribomc>
                 ${CMAKE_CURRENT_SOURCE_DIR}/scenes/kill.toml ${CMAKE_CURRENT_BINARY_DIR}/resume_from_file)
set_tests_properties("ensemble: run FILE.h5 --resume continues a killed file from its stored scene, also from FILE.h5.tmp"
                     PROPERTIES ENVIRONMENT "${TRIBOMC_TEST_ENV}" TIMEOUT 180)
# Motion types (issue 14; docs/classes.md): the timeline, the settled counts and the survival curves
# against numpy on /samples; summary and report.py on a file written before the motion types.
add_test(NAME "motion: timeline, settled counts and survival equal numpy on /samples; older files still open"
         COMMAND ${_py3} ${CMAKE_CURRENT_SOURCE_DIR}/check_motion.py $<TARGET_FILE:tribomc> ${CMAKE_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/motion)
set_tests_properties("motion: timeline, settled counts and survival equal numpy on /samples; older files still open"
                     PROPERTIES ENVIRONMENT "${TRIBOMC_TEST_ENV}" TIMEOUT 120)

# Pre-flight (issue 19; docs/preflight.md): check's estimate against real files, the 20 TB scene
# refused with nothing written, --max-output and --allow-large, the memory bound measured per rank.
set(_pf_sizes "check's size estimate is within 10 % of the file on six scenes, every dataset listed")
set(_pf_refuse "the 20 TB scene is refused with exit 2 and its file never passes 1 MB")
set(_pf_allow-large "a tiny --max-output refuses a run, --allow-large lets it finish")
set(_pf_memory "peak RSS per rank stays under --max-memory with long series")
set(_pf_reads "summary and report.py read only what they print (bytes read, 200 against 20000 rows)")
foreach(mode sizes refuse allow-large reads memory)
  add_test(NAME "preflight: ${_pf_${mode}}"
           COMMAND ${_py3} ${CMAKE_CURRENT_SOURCE_DIR}/check_preflight.py $<TARGET_FILE:tribomc> ${CMAKE_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/preflight_${mode} ${mode})
  set_tests_properties("preflight: ${_pf_${mode}}" PROPERTIES ENVIRONMENT "${TRIBOMC_TEST_ENV}" TIMEOUT 300 LABELS mpi)
endforeach()
# The memory bound is measured on the release build; AddressSanitizer's shadow memory and
# quarantine double a rank's RSS (414 MB against 198 MB), so the sanitizer build skips it.
set_tests_properties("preflight: ${_pf_memory}" PROPERTIES LABELS "mpi;asan-skip")

# tribomc summary answers first (docs/sensitivity.md "Reading the summary"): layout, bounded
# intervals, the too-few flag, the one sensitivity table, indices outside [0, 1], Spearman/PRCC.
add_test(NAME "summary answers first: intervals in [0, 1], too few to rank, one sensitivity table = /sensitivity, out-of-range indices and Spearman/PRCC disagreements, against numpy"
         COMMAND ${_py3} ${CMAKE_CURRENT_SOURCE_DIR}/check_summary_layout.py $<TARGET_FILE:tribomc> ${CMAKE_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/summary_layout)
set_tests_properties("summary answers first: intervals in [0, 1], too few to rank, one sensitivity table = /sensitivity, out-of-range indices and Spearman/PRCC disagreements, against numpy"
                     PROPERTIES ENVIRONMENT "${TRIBOMC_TEST_ENV}" TIMEOUT 300)

# /summary/<scalar>/mean_ci from the replicates of a randomised design (issue 17, defect 6),
# recomputed with numpy/scipy from /samples grouped by replicate.
add_test(NAME "ensemble: mean_ci of a design with replicates is the t-interval over the replicate means (numpy)"
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_replicate_ci.py $<TARGET_FILE:tribomc>
                 ${CMAKE_CURRENT_BINARY_DIR}/replicate_ci)
set_tests_properties("ensemble: mean_ci of a design with replicates is the t-interval over the replicate means (numpy)"
                     PROPERTIES ENVIRONMENT "${TRIBOMC_TEST_ENV}" TIMEOUT 120)

# solver.accuracy_pilot (issue 16 item 5; docs/result-file.md "/run/accuracy"): /samples unchanged,
# /run/accuracy against work-precision --ensemble's CSV and numpy on its pilot.csv, summary's line.
add_test(NAME "run accuracy pilot: /run/accuracy equals work-precision --ensemble's row, samples unchanged, summary prints the bias"
         COMMAND ${_py3} ${CMAKE_CURRENT_SOURCE_DIR}/check_run_accuracy.py $<TARGET_FILE:tribomc> ${CMAKE_CURRENT_BINARY_DIR}/run_accuracy)
set_tests_properties("run accuracy pilot: /run/accuracy equals work-precision --ensemble's row, samples unchanged, summary prints the bias"
                     PROPERTIES ENVIRONMENT "${TRIBOMC_TEST_ENV}" TIMEOUT 180 LABELS "ensemble;mpi")
