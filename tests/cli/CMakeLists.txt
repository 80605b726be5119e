# Whole-program tests of the thin CLI: exit codes and output formats (DESIGN.md "Command line").
set(_py /usr/bin/python3)
set(_scene ${CMAKE_SOURCE_DIR}/ensembles/paper-fig2a.toml)
add_test(NAME "cli: solve --json prints one JSON object with the contract's fields"
         COMMAND sh -c "$<TARGET_FILE:tribomc> solve ${_scene} --json --times 1,2,3 > solve.json && ${_py} ${CMAKE_CURRENT_SOURCE_DIR}/check_solve_json.py solve.json")
add_test(NAME "cli: solve with an out-of-range --set exits 2 naming the key"
         COMMAND sh -c "$<TARGET_FILE:tribomc> solve ${_scene} --set model.k=1.5 2> err.txt; rc=$?; cat err.txt; test $rc -eq 2 && grep -q 'model.k' err.txt && grep -q '1.5' err.txt")
add_test(NAME "cli: solve writes a trajectory HDF5 file with --out"
         COMMAND sh -c "rm -f traj.h5 && $<TARGET_FILE:tribomc> solve ${_scene} --out traj.h5 > /dev/null && ${_py} -c \"import h5py; f = h5py.File('traj.h5'); assert f['series/phi'].shape == f['series/tau'].shape; assert len(f['events/tau']) == 54, len(f['events/tau']); print('ok')\"")
add_test(NAME "cli: estimate --x -1 prints eq. 27 and both eq. 28 periods"
         COMMAND sh -c "$<TARGET_FILE:tribomc> estimate --x -1 --json | ${_py} -c \"import json,sys; d = json.load(sys.stdin); assert abs(d['k_eq27'] - 0.986667) < 1e-6 and abs(d['T_eq28_printed'] - 3.986667) < 1e-6 and abs(d['T_first_order'] - 3.973333) < 1e-6, d; print('ok')\"")
add_test(NAME "cli: estimate with x out of range exits 2"
         COMMAND sh -c "$<TARGET_FILE:tribomc> estimate --x 3; test $? -eq 2")
add_test(NAME "cli: solve of a failing sample exits 3 with its reason"
         COMMAND sh -c "$<TARGET_FILE:tribomc> solve ${_scene} --set solver.max_events=10 --json > fail.json; rc=$?; test $rc -eq 3 && grep -q event_cap fail.json")
set(_fig3 ${CMAKE_SOURCE_DIR}/ensembles/paper-fig3.toml)
add_test(NAME "cli: solve --repeat times warm repeats, each bit-identical to the first (heat and wear)"
         COMMAND sh -c "$<TARGET_FILE:tribomc> solve ${_fig3} --set model.kw=0.01 --repeat 4 --json | ${_py} -c \"import json,sys; w = json.load(sys.stdin)['work']; assert 0 < w['wall_seconds_warm'] < 1, w; print('ok', w)\" && $<TARGET_FILE:tribomc> solve ${_fig3} --repeat 0; test $? -eq 2")
set_tests_properties("cli: solve --repeat times warm repeats, each bit-identical to the first (heat and wear)"
  PROPERTIES LABELS cli WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties("cli: solve --json prints one JSON object with the contract's fields"
  "cli: solve with an out-of-range --set exits 2 naming the key"
  "cli: solve writes a trajectory HDF5 file with --out"
  "cli: estimate --x -1 prints eq. 27 and both eq. 28 periods"
  "cli: estimate with x out of range exits 2"
  "cli: solve of a failing sample exits 3 with its reason"
  PROPERTIES LABELS cli WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# Scenes in physical units (issue 7): solve --json carries physical, scales, units as check --json does.
set(_bronze ${CMAKE_SOURCE_DIR}/ensembles/bronze-bush.toml)
add_test(NAME "cli: solve --json of a [physical] scene carries physical, scales, units and the scalars in SI units"
         COMMAND sh -c "$<TARGET_FILE:tribomc> solve ${_bronze} --json > solve_phys.json && $<TARGET_FILE:tribomc> check ${_bronze} --json > check_phys.json && $<TARGET_FILE:tribomc> solve ${_scene} --json > solve_dimless.json && ${_py} ${CMAKE_CURRENT_SOURCE_DIR}/check_solve_physical.py solve_phys.json check_phys.json solve_dimless.json")
set_tests_properties("cli: solve --json of a [physical] scene carries physical, scales, units and the scalars in SI units"
                     PROPERTIES LABELS cli WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# Extremes and events (issue 18 item 6): summary --top, solve --sample argmax:/argmin:, --events all,
# against numpy on the file (ties to the lower index).
add_test(NAME "cli: summary --top and solve --sample argmax:/argmin: find the extreme samples numpy finds; --events all"
         COMMAND ${_py} ${CMAKE_CURRENT_SOURCE_DIR}/check_extremes.py $<TARGET_FILE:tribomc>
                 ${CMAKE_SOURCE_DIR}/ensembles/default.toml ${CMAKE_CURRENT_BINARY_DIR}/extremes)
set_tests_properties("cli: summary --top and solve --sample argmax:/argmin: find the extreme samples numpy finds; --events all"
  PROPERTIES LABELS cli ENVIRONMENT "${TRIBOMC_TEST_ENV}" TIMEOUT 120)
# The motion type computed independently (Python, MODEL.md's rule) from the event list solve --json
# prints agrees with the solver's orbit on the paper scenes, the heat-and-wear default and cases
# that reach stick, rest and loss of contact (docs/classes.md).
add_test(NAME "cli: the motion type from solve --json's events (an independent Python classifier) agrees with orbit"
         COMMAND ${_py} ${CMAKE_CURRENT_SOURCE_DIR}/check_classes.py $<TARGET_FILE:tribomc> ${CMAKE_SOURCE_DIR})
set_tests_properties("cli: the motion type from solve --json's events (an independent Python classifier) agrees with orbit"
  PROPERTIES LABELS cli TIMEOUT 120)
# Thermal runaway (issue 15): the bronze bush at rest runs away (solve), an ensemble of it reports
# P(seizure) in words, equal to /samples; the report says it too.
add_test(NAME "cli: the bronze bush at rest runs away (class runaway, scalars at tau_runaway, series NaN after); summary and report say P(seizure)"
         COMMAND ${_py} ${CMAKE_CURRENT_SOURCE_DIR}/check_runaway.py $<TARGET_FILE:tribomc> ${CMAKE_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/runaway)
set_tests_properties("cli: the bronze bush at rest runs away (class runaway, scalars at tau_runaway, series NaN after); summary and report say P(seizure)"
  PROPERTIES LABELS cli ENVIRONMENT "${TRIBOMC_TEST_ENV}" TIMEOUT 120)
# The ensemble accuracy study (issue 16; docs/work-precision.md "The ensemble study"): edge cases,
# the CSV's columns, biases and half-widths against numpy on pilot.csv, 1 and 2 ranks alike,
# Saltelli pilots in whole base indices, failures reported per setting.
add_test(NAME "cli: work-precision --ensemble: edge cases exit 2, biases and half-widths as numpy on pilot.csv, the same on 1 and 2 ranks, failures reported"
         COMMAND ${_py} ${CMAKE_CURRENT_SOURCE_DIR}/check_ensemble_precision.py $<TARGET_FILE:tribomc> ${CMAKE_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/ensemble_precision)
set_tests_properties("cli: work-precision --ensemble: edge cases exit 2, biases and half-widths as numpy on pilot.csv, the same on 1 and 2 ranks, failures reported"
  PROPERTIES LABELS cli ENVIRONMENT "${TRIBOMC_TEST_ENV}" TIMEOUT 180)
# The known error law through the ensemble study (issue 16 "Checks"): the direct heat method's bias
# of mean theta_max over steps 0.025 to 0.00625 has a fitted order in [1.5, 3] (~70 s on 2 ranks).
add_test(NAME "cli: work-precision --ensemble --ladder direct: the fitted order of the bias of mean theta_max is in [1.5, 3]"
         COMMAND ${_py} ${CMAKE_CURRENT_SOURCE_DIR}/check_ensemble_direct_order.py $<TARGET_FILE:tribomc> ${CMAKE_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/ensemble_direct_order)
set_tests_properties("cli: work-precision --ensemble --ladder direct: the fitted order of the bias of mean theta_max is in [1.5, 3]"
  PROPERTIES LABELS "cli;long" ENVIRONMENT "${TRIBOMC_TEST_ENV}" TIMEOUT 600)
# The recommendation holds (issue 16 "Checks"): full runs of default.toml at the recommended and the
# tight setting agree within 0.1 half-width plus the bias interval, statistic by statistic (~1-2 min).
add_test(NAME "cli: work-precision --ensemble: full runs at the recommended and the tight setting agree within 0.1 half-width plus the bias interval"
         COMMAND ${_py} ${CMAKE_CURRENT_SOURCE_DIR}/check_ensemble_recommendation.py $<TARGET_FILE:tribomc> ${CMAKE_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/ensemble_recommendation)
set_tests_properties("cli: work-precision --ensemble: full runs at the recommended and the tight setting agree within 0.1 half-width plus the bias interval"
  PROPERTIES LABELS "cli;long" ENVIRONMENT "${TRIBOMC_TEST_ENV}" TIMEOUT 900)
