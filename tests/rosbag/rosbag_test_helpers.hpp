#pragma once
// Helpers of the rosbag tests: an in-memory Dataset, running Debian's python3-rosbag scripts.

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "liotrack/io/dataset.hpp"

namespace liotrack::testing {

/// A Dataset whose frames are given.
class MemoryDataset : public Dataset {
 public:
  DatasetInfo info_;
  Calibration calibration_;
  std::vector<Frame> frames_;

  [[nodiscard]] const DatasetInfo& info() const override { return info_; }
  [[nodiscard]] const Calibration& calibration() const override { return calibration_; }
  [[nodiscard]] Frame frame(std::size_t i) const override { return frames_.at(i); }
};

/// Whether Debian's /usr/bin/python3 has rosbag (python3-rosbag; scripts/setup.sh installs it).
inline bool have_python_rosbag() {
  static const bool ok =
      std::system("/usr/bin/python3 -c 'import rosbag, sensor_msgs.msg, visualization_msgs.msg, tf2_msgs.msg, "
                  "nav_msgs.msg' >/dev/null 2>&1") == 0;
  return ok;
}

/// Runs /usr/bin/python3 SCRIPT ARGS; returns the exit code and fills `output`.
inline int run_python(const std::string& script, const std::string& args, std::string& output) {
  const auto log = std::filesystem::temp_directory_path() / ("liotrack_rosbag_py_" + std::to_string(::getpid()) + ".log");
  const std::string cmd = "/usr/bin/python3 '" + std::string(LIOTRACK_ROSBAG_SCRIPTS) + "/" + script + "' " + args +
                          " >'" + log.string() + "' 2>&1";
  const int rc = std::system(cmd.c_str());
  std::ifstream f(log);
  std::stringstream ss;
  ss << f.rdbuf();
  output = ss.str();
  std::filesystem::remove(log);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

}  // namespace liotrack::testing

#define LIOTRACK_REQUIRE_PYTHON_ROSBAG()                                                              \
  if (!::liotrack::testing::have_python_rosbag()) {                                                  \
    GTEST_SKIP() << "Debian's python3-rosbag is not installed for /usr/bin/python3 (scripts/setup.sh)"; \
  }
