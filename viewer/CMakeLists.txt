# The 3D viewer of the run report (three.js): bundled into one script at build time by
# scripts/setup_viewer.sh when Node.js and npm are found, and its browser test (headless
# Chromium through playwright-core). Without node/npm the C++ build is unchanged and reports
# say that they have no viewer.
find_program(LIOTRACK_NODE node)
find_program(LIOTRACK_NPM npm)
if(NOT LIOTRACK_NODE OR NOT LIOTRACK_NPM)
  message(STATUS "liotrack: node/npm not found, reports will have no 3D viewer")
  return()
endif()

set(LIOTRACK_VIEWER_JS ${CMAKE_CURRENT_BINARY_DIR}/liotrack_viewer.js)
file(GLOB viewer_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.js)
add_custom_command(
  OUTPUT ${LIOTRACK_VIEWER_JS}
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/setup_viewer.sh ${LIOTRACK_VIEWER_JS}
  DEPENDS ${viewer_srcs} ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
          ${PROJECT_SOURCE_DIR}/scripts/setup_viewer.sh
  COMMENT "Bundling the 3D viewer (npm ci, esbuild)"
  VERBATIM)
add_custom_target(liotrack_viewer ALL DEPENDS ${LIOTRACK_VIEWER_JS})
# write_report() copies the bundle from here (ReportConfig::viewer_script overrides it).
target_compile_definitions(liotrack_report PRIVATE LIOTRACK_VIEWER_BUNDLE="${LIOTRACK_VIEWER_JS}")

if(LIOTRACK_BUILD_TESTS)
  # Unit tests of the viewer's data decoding and vertex building (node's test runner).
  add_test(NAME report.viewer_data COMMAND ${LIOTRACK_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/test/data.test.mjs)
  # The browser test: a synthetic report opened from disk in headless Chromium.
  add_executable(report_sample ${PROJECT_SOURCE_DIR}/tests/report/sample_report_main.cpp)
  target_link_libraries(report_sample PRIVATE liotrack::report)
  liotrack_warnings(report_sample)
  add_dependencies(report_sample liotrack_viewer)
  add_test(NAME report.browser
           COMMAND ${LIOTRACK_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/test/browser_test.mjs
                   --sample $<TARGET_FILE:report_sample> --viewer-script ${LIOTRACK_VIEWER_JS}
                   --out ${CMAKE_CURRENT_BINARY_DIR}/browser_test)
  set_tests_properties(report.browser PROPERTIES TIMEOUT 300)
endif()
