# The libFuzzer build of the scene parser and validator (scripts/fuzz.sh configures it with
# clang; it is NOT part of the main build, which builds only the g++ corpus replay, see
# tests/hardening/CMakeLists.txt).
#
# Everything parse_scene() reaches is compiled here from source with
# -fsanitize=fuzzer-no-link,address,undefined so that libFuzzer sees its coverage: the model, uq,
# solver (result.cpp only, see below) and io rooms (io without the files that use HDF5), and
# toml++ header-only (TOML_HEADER_ONLY=1, not the Debian shared library) so that the TOML parser
# itself is instrumented. fmt and GSL stay the system's (uninstrumented) libraries.
cmake_minimum_required(VERSION 3.20)
project(tribomc_fuzz LANGUAGES C CXX)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the fuzz build needs clang (CXX=clang++), got ${CMAKE_CXX_COMPILER_ID}")
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
get_filename_component(TRIBOMC_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(GSL REQUIRED)
find_package(fmt REQUIRED)
find_path(TOMLPP_INCLUDE_DIR toml++/toml.h REQUIRED)
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED)

# -fno-sanitize=unreachable: toml++ 3.3.0 (Debian) reaches TOML_UNREACHABLE in
# is_non_ascii_horizontal_whitespace() for code points such as U+00B1 where it expects whitespace
# ("k = 0.987 ± 3"): upstream marzer/tomlplusplus#190 and #295, fixed by PR #305. It cannot be
# patched from here (the macro is not overridable) and would stop every campaign at once; our
# own code has no __builtin_unreachable. tests/hardening/regressions/ keeps the input.
set(_san -fsanitize=address,undefined -fno-sanitize=unreachable -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
add_compile_options(-fsanitize=fuzzer-no-link ${_san} -Wall -Wextra -Wno-unused-parameter)
add_compile_definitions(TOML_HEADER_ONLY=1 TOML_SHARED_LIB=0)

# Sources: the model, uq and io rooms and, of the solver room, only
# result.cpp (scalar names) — the linker map shows parse_scene() and uq::Design reach nothing
# else of the solver, and compiling the solver with ASan costs minutes on 2 cores. If a link
# error names a solver symbol one day, add its file here.
set(_srcs ${TRIBOMC_ROOT}/src/solver/result.cpp)
foreach(room model uq io)
  file(GLOB _s CONFIGURE_DEPENDS ${TRIBOMC_ROOT}/src/${room}/*.cpp)
  list(APPEND _srcs ${_s})
endforeach()
# Leave out every file that uses HDF5 or MPI (h5.cpp, h5_read.cpp, physical_h5.cpp, ...):
# parse_scene() needs none of them, and the fuzz build links neither library.
foreach(_f ${_srcs})
  file(STRINGS ${_f} _io REGEX "#include.*(hdf5|mpi\\.h|h5[_a-z]*\\.hpp)")
  if(_io)
    list(REMOVE_ITEM _srcs ${_f})
  endif()
endforeach()
# Static archive: the linker takes only the objects parse_scene() and the target reach.
add_library(tribomc_fuzzlib STATIC ${_srcs})
target_include_directories(tribomc_fuzzlib PUBLIC ${TRIBOMC_ROOT}/include ${TRIBOMC_ROOT}/src
                            ${TOMLPP_INCLUDE_DIR} ${RANDOM123_INCLUDE_DIR})
target_link_libraries(tribomc_fuzzlib PUBLIC fmt::fmt GSL::gsl Eigen3::Eigen)

add_executable(scene_fuzz scene_fuzz.cpp)
target_link_libraries(scene_fuzz PRIVATE tribomc_fuzzlib)
target_link_options(scene_fuzz PRIVATE -fsanitize=fuzzer ${_san})
