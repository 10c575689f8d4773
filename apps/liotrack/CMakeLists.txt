file(GLOB app_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(liotrack ${app_srcs})
target_link_libraries(liotrack PRIVATE liotrack::core liotrack::geometry liotrack::io
    yaml-cpp CLI11::CLI11 spdlog::spdlog nlohmann_json::nlohmann_json)
target_compile_definitions(liotrack PRIVATE LIOTRACK_VERSION="${PROJECT_VERSION}")
liotrack_warnings(liotrack)
