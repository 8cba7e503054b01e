# bench/: Google Benchmarks (run in Release: scripts/bench.sh).
find_package(benchmark REQUIRED)
file(GLOB _bench_src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${_bench_src})
  get_filename_component(n ${src} NAME_WE)
  add_executable(${n} ${src})
  target_link_libraries(${n} PRIVATE rimu_xbus rimu_sim rimu_daemon benchmark::benchmark rimu_warnings)
endforeach()
