# Google Benchmark programs: one per file bench/*_bench.cpp. Not part of the test command;
# docs/benchmarks.md gives the commands and the results.
file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${bench_srcs})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE liotrack::pipeline liotrack::sim liotrack::fusion
                        liotrack::eval benchmark::benchmark)
  liotrack_warnings(${name})
endforeach()
