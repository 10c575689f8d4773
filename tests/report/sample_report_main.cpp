// Writes the synthetic sample report (sample_report.hpp) into a folder, for the browser test
// (viewer/test/browser_test.mjs). Usage: report_sample OUT_DIR [VIEWER_SCRIPT]
#include <cstdio>
#include <exception>

#include "liotrack/report/report_writer.hpp"
#include "sample_report.hpp"

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: %s OUT_DIR [VIEWER_SCRIPT]\n", argv[0]);
    return 2;
  }
  try {
    liotrack::report::ReportConfig config;
    if (argc == 3) config.viewer_script = argv[2];
    liotrack::report::write_report(liotrack::report::testing::make_sample_report(), argv[1], config,
                                   [](const std::string& w) { std::fprintf(stderr, "warning: %s\n", w.c_str()); });
  } catch (const std::exception& e) {
    std::fprintf(stderr, "report_sample: %s\n", e.what());
    return 1;
  }
  return 0;
}
