# Google Benchmark micro-benchmarks (every *_bench.cc) and whole-run bench configs (*.yaml).
find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
if(bench_sources)
  add_executable(seedbed_bench ${bench_sources})
  target_link_libraries(seedbed_bench PRIVATE seedbed seedbed_warnings benchmark::benchmark
                        benchmark::benchmark_main)
  target_include_directories(seedbed_bench PRIVATE ${CMAKE_SOURCE_DIR})
endif()
