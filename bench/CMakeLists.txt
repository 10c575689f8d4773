# Google Benchmark programs: one per file bench/*_bench.cpp. Not part of the test command;
# docs/benchmarks.md gives the commands and the results.
file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${bench_srcs})
  get_filename_component(name ${src} NAME_WE)
  # <module>_bench.cpp links liotrack::<module> (plus io and sim, which provide the data), so
  # one module's build problem does not block the other benchmarks.
  string(REGEX REPLACE "_bench$" "" module ${name})
  if(NOT TARGET liotrack_${module})
    continue()  # an optional module (rosbag, pcl) that is not built here
  endif()
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE liotrack::${module})
  target_link_libraries(${name} PRIVATE liotrack::io liotrack::sim benchmark::benchmark)
  liotrack_warnings(${name})
endforeach()

# PCL comparison benchmarks (bench/pcl/*.cpp), only when the PCL adapter liotrack::pcl is built.
if(TARGET liotrack_pcl)
  file(GLOB pcl_bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/pcl/*.cpp)
  foreach(src ${pcl_bench_srcs})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE liotrack::pcl liotrack::detection liotrack::io benchmark::benchmark)
    liotrack_warnings(${name})
  endforeach()
endif()
