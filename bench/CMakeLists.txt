# Google Benchmark micro-benchmarks (every *_bench.cc) and whole-run bench configs (*.yaml).
find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
if(bench_sources)
  add_executable(seedbed_bench ${bench_sources})
  target_link_libraries(seedbed_bench PRIVATE seedbed seedbed_warnings benchmark::benchmark
                        benchmark::benchmark_main)
  target_include_directories(seedbed_bench PRIVATE ${CMAKE_SOURCE_DIR})
  # The bench scenes (bench/*.yaml) and their packings (bench/data, or $SEEDBED_BENCH_DATA).
  target_compile_definitions(seedbed_bench PRIVATE SEEDBED_BENCH_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
                             SEEDBED_BENCH_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
endif()

# Exports the clumps of a checkpoint as a packing CSV (how bench/data/bed_clumps.csv was made).
add_executable(seedbed_checkpoint_to_csv tools/checkpoint_to_csv.cc)
target_link_libraries(seedbed_checkpoint_to_csv PRIVATE seedbed seedbed_warnings)
