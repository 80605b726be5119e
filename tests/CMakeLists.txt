find_package(Catch2 REQUIRED)
include(Catch)

# One Catch2 executable per room, from tests/<room>/*.cpp; each TEST_CASE becomes a CTest test.
# A room may add its own tests (MPI launches, scripts) in tests/<room>/CMakeLists.txt.
set(TRIBOMC_TEST_ENV "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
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
    catch_discover_tests(test_${room} TEST_PREFIX "${room}: " PROPERTIES ENVIRONMENT "${TRIBOMC_TEST_ENV}"
                         DISCOVERY_MODE PRE_TEST)
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${room}/CMakeLists.txt)
    add_subdirectory(${room})
  endif()
endforeach()

# The documentation links only to files in the repository (issue 18): every relative link and
# anchor in README.md and docs/*.md resolves.
add_test(NAME "docs: every relative link in README.md and docs/*.md resolves inside the repository"
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_links.py ${CMAKE_SOURCE_DIR})
