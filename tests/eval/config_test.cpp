// Every eval config lists its fields (core/config.hpp protocol) and validate() names the bad one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "liotrack/eval/kitti_odometry.hpp"
#include "liotrack/eval/mot_data.hpp"
#include "liotrack/eval/reference_free.hpp"
#include "liotrack/eval/trajectory_metrics.hpp"

namespace liotrack {
namespace {

// Collects "prefix.name" of every leaf field, recursing into nested configs.
struct KeyCollector {
  std::string prefix;
  std::vector<std::string>* keys;
  template <class T, class... Rest>
  void operator()(const char* name, T& value, const char* /*help*/, Rest&&... /*names*/) {
    const std::string key = prefix.empty() ? name : prefix + "." + name;
    if constexpr (requires(T& t, KeyCollector& v) { t.fields(v); }) {
      KeyCollector inner{key, keys};
      value.fields(inner);
    } else {
      keys->push_back(key);
    }
  }
};

template <class C>
std::vector<std::string> keys_of(C config) {
  std::vector<std::string> keys;
  KeyCollector v{"", &keys};
  config.fields(v);
  return keys;
}

bool has(const std::vector<std::string>& keys, const std::string& k) {
  return std::find(keys.begin(), keys.end(), k) != keys.end();
}

TEST(EvalConfig, FieldsAreListed) {
  EXPECT_TRUE(has(keys_of(ApeConfig{}), "association.max_time_diff"));
  EXPECT_TRUE(has(keys_of(ApeConfig{}), "alignment"));
  EXPECT_EQ(keys_of(RpeConfig{}).size(), 8u);
  EXPECT_TRUE(has(keys_of(KittiOdometryConfig{}), "lengths"));
  EXPECT_TRUE(has(keys_of(MotConfig{}), "kitti.min_height"));
  EXPECT_EQ(keys_of(MotConfig{}).size(), 11u);
  EXPECT_TRUE(has(keys_of(ReferenceFreeConfig{}), "jump_threshold"));
}

template <class C, class F>
void expect_field_error(C config, F&& mutate, const std::string& field) {
  mutate(config);
  try {
    config.validate();
    FAIL() << "expected a ConfigError for " << field;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), field);
  }
}

TEST(EvalConfig, ValidateNamesTheField) {
  EXPECT_NO_THROW(MotConfig{}.validate());
  EXPECT_NO_THROW(MotConfig::simulator().validate());
  expect_field_error(MotConfig{}, [](MotConfig& c) { c.zero_distance = -1.0; }, "zero_distance");
  expect_field_error(MotConfig{}, [](MotConfig& c) { c.kitti.min_height = std::nan(""); }, "min_height");
  expect_field_error(MotConfig{}, [](MotConfig& c) { c.classes = {"DontCare"}; }, "classes");
  expect_field_error(KittiOdometryConfig{}, [](KittiOdometryConfig& c) { c.lengths = {100.0, -5.0}; }, "lengths");
  expect_field_error(RpeConfig{}, [](RpeConfig& c) { c.rel_delta_tol = 1.5; }, "rel_delta_tol");
  expect_field_error(ApeConfig{}, [](ApeConfig& c) { c.association.time_offset = std::nan(""); }, "time_offset");
  expect_field_error(ReferenceFreeConfig{}, [](ReferenceFreeConfig& c) { c.match_threshold = 2.0; }, "match_threshold");
}

}  // namespace
}  // namespace liotrack
