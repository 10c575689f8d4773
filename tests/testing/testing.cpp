#include "testing/testing.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

namespace liotrack::testing {

std::optional<std::filesystem::path> kitti_dir() {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("LIOTRACK_KITTI_DIR"); env && *env) {
    if (fs::is_directory(fs::path(env) / "training")) return fs::path(env);
    return std::nullopt;
  }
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
  static std::mt19937_64 gen(20261214);
  return gen;
}

}  // namespace liotrack::testing
