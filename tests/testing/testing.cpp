#include "testing/testing.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>

namespace liotrack::testing {

std::optional<std::filesystem::path> kitti_dir() {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("LIOTRACK_KITTI_DIR"); env && *env) {
    if (fs::is_directory(fs::path(env) / "training")) return fs::path(env);
    return std::nullopt;
  }
  // Beside the checkout, as ../shared/data/kitti-tracking.
  const fs::path beside = fs::path(LIOTRACK_SOURCE_DIR) / ".." / "shared" / "data" / "kitti-tracking";
  if (fs::is_directory(beside / "training")) return fs::weakly_canonical(beside);
  return std::nullopt;
}

std::filesystem::path temp_dir() {
  namespace fs = std::filesystem;
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "test";
  for (char& c : name) {
    if (c == '/') c = '_';
  }
  const fs::path dir = fs::temp_directory_path() / "liotrack_tests" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::filesystem::path write_file(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::mt19937_64& rng() {
  // Reseeded at the start of every test from the test's name, so that results do not depend on
  // which tests ran before (filters, shuffling).
  static std::mt19937_64 gen;
  static const ::testing::TestInfo* seeded_for = nullptr;
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  if (info != seeded_for || info == nullptr) {
    seeded_for = info;
    std::uint64_t h = 1469598103934665603ull;  // FNV-1a of "suite.name"
    const std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "";
    for (char c : name) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
    gen.seed(h);
  }
  return gen;
}

}  // namespace liotrack::testing
