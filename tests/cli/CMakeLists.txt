# Tests of the command line: the config binder (unit) and end-to-end runs of the executable.
file(GLOB cli_test_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(cli_test ${cli_test_srcs})
target_link_libraries(cli_test PRIVATE liotrack_cli liotrack_testing GTest::gtest_main)
target_compile_definitions(cli_test PRIVATE LIOTRACK_EXE="$<TARGET_FILE:liotrack>")
add_dependencies(cli_test liotrack)
liotrack_warnings(cli_test)
gtest_discover_tests(cli_test PROPERTIES ENVIRONMENT "LIOTRACK_KITTI_DIR=${LIOTRACK_KITTI_DIR}"
                     DISCOVERY_TIMEOUT 60)
