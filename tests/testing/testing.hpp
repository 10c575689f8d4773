#pragma once
// Helpers shared by the test suites.

#include <filesystem>
#include <functional>
#include <optional>
#include <random>
#include <string>

#include <Eigen/Core>

#include "liotrack/core/errors.hpp"

namespace liotrack::testing {

/// The shared KITTI tracking folder (env LIOTRACK_KITTI_DIR, set by ctest; else
/// ../shared/data/kitti-tracking beside the checkout), or nullopt when it is absent. Use through LIOTRACK_REQUIRE_KITTI(dir).
std::optional<std::filesystem::path> kitti_dir();

/// A fresh, empty folder under the system temp dir, named after the running test.
std::filesystem::path temp_dir();

/// Writes text to a file (creating folders) and returns its path.
std::filesystem::path write_file(const std::filesystem::path& path, const std::string& text);

/// Central-difference Jacobian of f at x, where x is perturbed by `plus(x, delta)` and
/// outputs are compared by `minus(f(x+), f(x-))`; both default to vector addition.
template <int In, int Out>
Eigen::Matrix<double, Out, In> numeric_jacobian(
    const std::function<Eigen::Matrix<double, Out, 1>(const Eigen::Matrix<double, In, 1>&)>& f,
    double h = 1e-6) {
  Eigen::Matrix<double, Out, In> J;
  for (int i = 0; i < In; ++i) {
    Eigen::Matrix<double, In, 1> d = Eigen::Matrix<double, In, 1>::Zero();
    d[i] = h;
    J.col(i) = (f(d) - f(-d)) / (2.0 * h);
  }
  return J;
}

/// The field named by the ConfigError that config.validate() throws; "" when it does not throw.
template <class Config>
std::string config_error_field(const Config& config) {
  try {
    config.validate();
  } catch (const ConfigError& e) {
    return e.field();
  }
  return "";
}

/// A deterministic generator, reseeded from the test's name at the start of each test.
std::mt19937_64& rng();

}  // namespace liotrack::testing

/// Skips the current test with a clear message when the shared KITTI data is not present.
#define LIOTRACK_REQUIRE_KITTI(dir_var)                                                        \
  const auto dir_var##_opt = ::liotrack::testing::kitti_dir();                                 \
  if (!dir_var##_opt) {                                                                        \
    GTEST_SKIP() << "KITTI tracking data not found (set LIOTRACK_KITTI_DIR or place it at "    \
                    "../shared/data/kitti-tracking beside the checkout)";                      \
  }                                                                                            \
  const std::filesystem::path dir_var = *dir_var##_opt
