# The command line. Everything but main.cpp goes into liotrack_cli so that tests can use it.
execute_process(COMMAND git describe --always --dirty --tags
                WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE LIOTRACK_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
if(NOT LIOTRACK_GIT_DESCRIBE)
  set(LIOTRACK_GIT_DESCRIBE "unknown")
endif()

file(GLOB cli_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM cli_srcs ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(liotrack_cli STATIC ${cli_srcs})
target_include_directories(liotrack_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(liotrack_cli PUBLIC liotrack::core liotrack::geometry liotrack::io liotrack::sim liotrack::eval
    liotrack::tracking liotrack::report liotrack::odometry liotrack::detection liotrack::fusion liotrack::pipeline
    yaml-cpp CLI11::CLI11 spdlog::spdlog nlohmann_json::nlohmann_json)
if(TARGET liotrack_rosbag)
  target_link_libraries(liotrack_cli PUBLIC liotrack::rosbag)
  target_compile_definitions(liotrack_cli PUBLIC LIOTRACK_HAVE_ROSBAG)
endif()
target_compile_definitions(liotrack_cli PUBLIC LIOTRACK_VERSION="${PROJECT_VERSION}"
    LIOTRACK_GIT_DESCRIBE="${LIOTRACK_GIT_DESCRIBE}"
    LIOTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
liotrack_warnings(liotrack_cli)

add_executable(liotrack main.cpp)
target_link_libraries(liotrack PRIVATE liotrack_cli)
liotrack_warnings(liotrack)
