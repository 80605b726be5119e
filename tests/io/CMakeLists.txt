# `tribomc check` run as a real binary: exit codes 0 and 2, one-line messages, valid JSON.
set(_check ${CMAKE_CURRENT_SOURCE_DIR}/check_cli.sh)
set(_fig2a ${CMAKE_SOURCE_DIR}/ensembles/paper-fig2a.toml)
add_test(NAME "io: tribomc check exits 0 on the Figure 2a scene"
         COMMAND sh ${_check} good $<TARGET_FILE:tribomc> ${_fig2a})
add_test(NAME "io: tribomc check exits 2 on an unknown key, one line on stderr"
         COMMAND sh ${_check} bad $<TARGET_FILE:tribomc> ${CMAKE_CURRENT_SOURCE_DIR}/data/bad-unknown-key.toml)
add_test(NAME "io: tribomc check exits 2 on an out-of-range --set"
         COMMAND sh ${_check} badset $<TARGET_FILE:tribomc> ${_fig2a})
add_test(NAME "io: tribomc check --json prints one valid JSON object"
         COMMAND sh ${_check} json $<TARGET_FILE:tribomc> ${_fig2a})
set_tests_properties("io: tribomc check exits 0 on the Figure 2a scene"
                     "io: tribomc check exits 2 on an unknown key, one line on stderr"
                     "io: tribomc check exits 2 on an out-of-range --set"
                     "io: tribomc check --json prints one valid JSON object"
                     PROPERTIES ENVIRONMENT "${TRIBOMC_TEST_ENV}" LABELS "io;cli")
