// LioTrackConfig follows the fields() protocol of core/config.hpp: every field is of a
// supported type (checked at compile time), names are unique per level, the defaults validate.

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include "liotrack/pipeline/lio_track.hpp"

namespace liotrack {
namespace {

struct Probe {
  template <class... A>
  void operator()(A&&...) {}
};
template <class T>
concept HasFields = requires(T& t, Probe& p) { t.fields(p); };

template <class T>
constexpr bool kScalar = std::is_same_v<T, bool> || std::is_same_v<T, int> || std::is_same_v<T, std::size_t> ||
                         std::is_same_v<T, double> || std::is_same_v<T, std::string> || std::is_same_v<T, Vec3> ||
                         std::is_same_v<T, std::vector<double>> || std::is_same_v<T, std::vector<std::string>>;

struct FieldCheck {
  std::vector<std::string> keys;
  std::string prefix;
  int duplicates = 0;
  std::set<std::string> level;

  template <class T>
  void operator()(const char* name, T& value, const char*) {
    record(name);
    if constexpr (HasFields<T>) {
      FieldCheck inner;
      inner.prefix = prefix + name + ".";
      value.fields(inner);
      keys.insert(keys.end(), inner.keys.begin(), inner.keys.end());
      duplicates += inner.duplicates;
    } else {
      static_assert(kScalar<T>, "unsupported field type (core/config.hpp)");
    }
  }
  template <class E, std::size_t N>
  void operator()(const char* name, E&, const char*, const EnumNames<E, N>&) {
    static_assert(std::is_enum_v<E>);
    record(name);
  }
  void record(const char* name) {
    if (!level.insert(name).second) ++duplicates;
    keys.push_back(prefix + name);
  }
};

TEST(LioTrackConfig, FieldsProtocol) {
  LioTrackConfig cfg;
  FieldCheck check;
  cfg.fields(check);
  EXPECT_EQ(check.duplicates, 0);
  const std::set<std::string> keys(check.keys.begin(), check.keys.end());
  for (const char* k : {"joint.coupling", "joint.sigma_motion", "joint.sigma_velocity", "joint.sigma_fast",
                        "joint.ndd_weight", "corridor.k_steps", "corridor.margin", "corridor.online",
                        "corridor.offline", "detections", "map.voxel", "odometry.smoother.linear_solver"}) {
    EXPECT_TRUE(keys.count(k)) << k;
  }
  EXPECT_NO_THROW(cfg.validate());
}

}  // namespace
}  // namespace liotrack
