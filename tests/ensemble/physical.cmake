# Scenes in physical units through `tribomc run` on 2 ranks (issue 7; tests/ensemble/check_physical.py):
# /inputs in SI, /inputs_dimensionless and the per-sample scales, the root scales with units,
# `summary --units physical` against an h5py per-sample conversion, replay and report.py in units.
add_test(NAME "physical: a [physical] ensemble on 2 ranks stores SI inputs, mapped inputs and scales; summary and report convert each sample with its own scales"
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_physical.py $<TARGET_FILE:tribomc> ${CMAKE_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/physical)
set_tests_properties("physical: a [physical] ensemble on 2 ranks stores SI inputs, mapped inputs and scales; summary and report convert each sample with its own scales"
                     PROPERTIES ENVIRONMENT "${TRIBOMC_TEST_ENV}" TIMEOUT 400)
# 400 s: 15 s in the release build, past 90 s under AddressSanitizer (CI, 2026-12-25).

# SI in and out (issue 15; tests/ensemble/check_si.py): exceedance limits with units equal the
# fraction of /samples x the stored per-sample scale above them, the exceedance indicator's
# sensitivity, summary in SI by default with class-conditional means in SI, a horizon in seconds.
add_test(NAME "physical: SI exceedance limits equal /samples x the stored scales; summary in SI by default; a horizon in seconds"
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_si.py $<TARGET_FILE:tribomc> ${CMAKE_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/si)
set_tests_properties("physical: SI exceedance limits equal /samples x the stored scales; summary in SI by default; a horizon in seconds"
                     PROPERTIES ENVIRONMENT "${TRIBOMC_TEST_ENV}" TIMEOUT 120)
