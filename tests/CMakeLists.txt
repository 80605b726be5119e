find_package(Catch2 REQUIRED)
include(Catch)

# One Catch2 executable per room, from tests/<room>/*.cpp; each TEST_CASE becomes a CTest test.
# A room may add its own tests (MPI launches, scripts) in tests/<room>/CMakeLists.txt.
set(TRIBOMC_TEST_ENV "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
# Registers the TEST_CASEs of one room's executable (Catch2 2.13's catch_discover_tests, run after
# the build): those tagged [long] get the CTest label `long` (so `ctest -LE 'long|slurm'`, the
# quick suite, leaves them out), in a second discovery pass with the tag filter. The environment
# is set from a CTest include file: catch_discover_tests hands PROPERTIES to its script as one
# unquoted list, which splits a `;`-list value into separate arguments (only the first variable
# reached the tests).
function(tribomc_discover_catch_tests target room)
  set(_has_long FALSE)
  foreach(_f ${ARGN})
    file(STRINGS ${_f} _long_tags REGEX "\\[long\\]")
    if(_long_tags)
      set(_has_long TRUE)
    endif()
  endforeach()
  set(_lists ${target}_quick)
  if(_has_long)
    catch_discover_tests(${target} TEST_PREFIX "${room}: " TEST_SPEC "[long]" TEST_LIST ${target}_long
                         PROPERTIES LABELS long)
    catch_discover_tests(${target} TEST_PREFIX "${room}: " TEST_SPEC "~[long]" TEST_LIST ${target}_quick)
    list(APPEND _lists ${target}_long)
  else()
    catch_discover_tests(${target} TEST_PREFIX "${room}: " TEST_LIST ${target}_quick)
  endif()
  set(_env_file ${CMAKE_CURRENT_BINARY_DIR}/${target}_environment.cmake)
  set(_script "")
  foreach(_l ${_lists})
    string(APPEND _script "if(DEFINED ${_l})\n  set_tests_properties(\${${_l}} PROPERTIES ENVIRONMENT "
                          "[==[${TRIBOMC_TEST_ENV}]==])\nendif()\n")
  endforeach()
  file(WRITE ${_env_file} "${_script}")
  # After the discovery include files (appended above), so the tests exist when it runs.
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${_env_file})
endfunction()

foreach(room model solver uq io ensemble cli hardening)
  file(GLOB _tsrc CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${room}/*.cpp)
  if(_tsrc)
    add_executable(test_${room} ${_tsrc})
    set(_lib tribomc_${room})
    if(room STREQUAL "cli")
      set(_lib tribomc_ensemble)
    endif()
    target_link_libraries(test_${room} PRIVATE ${_lib} Catch2::Catch2WithMain)
    target_compile_definitions(test_${room} PRIVATE TRIBOMC_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                               TRIBOMC_BINARY="$<TARGET_FILE:tribomc>")
    tribomc_discover_catch_tests(test_${room} "${room}" ${_tsrc})
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${room}/CMakeLists.txt)
    add_subdirectory(${room})
  endif()
endforeach()

# The registration above, read back from CTest (issue 17, defect 4): each TEST_CASE once, with the
# whole environment, and the label long exactly for the [long] ones.
set(_catch_exes)
foreach(room model solver uq io ensemble cli hardening)
  if(TARGET test_${room})
    list(APPEND _catch_exes $<TARGET_FILE:test_${room}>)
  endif()
endforeach()
add_test(NAME "tests: every Catch test is registered once, with the OMPI environment, and [long] ones labelled long"
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/registration/check_registration.py ${CMAKE_CTEST_COMMAND}
                 ${CMAKE_BINARY_DIR} ${_catch_exes})

# The documentation links only to files in the repository (issue 18): every relative link and
# anchor in README.md and docs/*.md resolves.
add_test(NAME "docs: every relative link in README.md and docs/*.md resolves inside the repository"
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_links.py ${CMAKE_SOURCE_DIR})
