# Google Benchmark harness: one executable per bench/bench_*.cpp (never timed assertions in tests).
file(GLOB _bench_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${_bench_src})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE tribomc_io tribomc_solver benchmark::benchmark_main)
  target_compile_definitions(${name} PRIVATE TRIBOMC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endforeach()
