// The YAML/--set binder over the fields() protocol: every type, nesting, unknown keys, bad
// values, line numbers, and the dump/load round trip.
#include "config_binding.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "demo.hpp"
#include "run_output.hpp"

#include "testing/testing.hpp"

namespace liotrack::cli {
namespace {

enum class Mode { Fast, Exact };
constexpr EnumNames<Mode, 2> kModeNames{{{Mode::Fast, "fast"}, {Mode::Exact, "exact"}}};

struct InnerConfig {
  double voxel_size = 1.0;  ///< m
  int max_points = 20;
  template <class V>
  void fields(V& v) {
    v("voxel_size", voxel_size, "m");
    v("max_points", max_points, "points per voxel");
  }
  void validate() const { require(voxel_size > 0, "voxel_size", "must be > 0"); }
};

struct OuterConfig {
  bool enabled = true;
  std::size_t threads = 1;
  std::string name = "urban";
  Vec3 offset = Vec3(0.1, 0.2, 0.3);
  std::vector<double> lengths{100, 200};
  Mode mode = Mode::Fast;
  InnerConfig map;
  template <class V>
  void fields(V& v) {
    v("enabled", enabled, "on/off");
    v("threads", threads, "worker threads");
    v("name", name, "scene");
    v("offset", offset, "m");
    v("lengths", lengths, "m");
    v("mode", mode, "fast|exact", kModeNames);
    v("map", map, "the map");
  }
  void validate() const { map.validate(); }
};

TEST(ConfigBinding, AppliesEveryFieldTypeFromYaml) {
  OuterConfig c;
  apply_yaml(c, YAML::Load("enabled: false\nthreads: 2\nname: harbour\noffset: [1, 2, 3]\n"
                           "lengths: [5, 10, 20]\nmode: exact\nmap: {voxel_size: 0.5, max_points: 7}\n"));
  EXPECT_FALSE(c.enabled);
  EXPECT_EQ(c.threads, 2u);
  EXPECT_EQ(c.name, "harbour");
  EXPECT_EQ(c.offset, Vec3(1, 2, 3));
  EXPECT_EQ(c.lengths, (std::vector<double>{5, 10, 20}));
  EXPECT_EQ(c.mode, Mode::Exact);
  EXPECT_DOUBLE_EQ(c.map.voxel_size, 0.5);
  EXPECT_EQ(c.map.max_points, 7);
}

TEST(ConfigBinding, MissingKeysKeepDefaults) {
  OuterConfig c;
  apply_yaml(c, YAML::Load("map: {max_points: 3}"));
  EXPECT_DOUBLE_EQ(c.map.voxel_size, 1.0);
  EXPECT_EQ(c.map.max_points, 3);
  EXPECT_EQ(c.name, "urban");
}

TEST(ConfigBinding, UnknownKeyIsNamedWithSuggestion) {
  OuterConfig c;
  try {
    apply_yaml(c, YAML::Load("map: {voxel_sise: 0.5}"));
    FAIL() << "expected an error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "map.voxel_sise");
    EXPECT_NE(std::string(e.what()).find("did you mean 'map.voxel_size'"), std::string::npos) << e.what();
  }
}

TEST(ConfigBinding, BadValuesAreNamed) {
  OuterConfig c;
  EXPECT_THROW(apply_yaml(c, YAML::Load("threads: 1.5")), ConfigError);
  EXPECT_THROW(apply_yaml(c, YAML::Load("threads: -1")), ConfigError);
  EXPECT_THROW(apply_yaml(c, YAML::Load("offset: [1, 2]")), ConfigError);
  EXPECT_THROW(apply_yaml(c, YAML::Load("map: 3")), ConfigError);
  try {
    apply_yaml(c, YAML::Load("mode: slow"));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "mode");
    EXPECT_NE(std::string(e.what()).find("fast|exact"), std::string::npos);
  }
  try {
    apply_yaml(c, YAML::Load("map: {voxel_size: abc}"));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "map.voxel_size");
  }
}

// validate() errors of nested structs name the full key, whether the struct names its fields
// bare ("voxel_size") or with its own section ("imu.rate").
TEST(ConfigBinding, ValidationErrorsNameTheFullKey) {
  OuterConfig c;
  try {
    load_config(c, {}, {"map.voxel_size=-1"});
    FAIL() << "expected an error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "map.voxel_size");
    EXPECT_EQ(e.reason(), "must be > 0");
  }
  EXPECT_EQ(qualified_field("input.sim.imu", "imu.rate"), "input.sim.imu.rate");
  EXPECT_EQ(qualified_field("input.sim.imu", "rate"), "input.sim.imu.rate");
  EXPECT_EQ(qualified_field("imu", "imu.rate"), "imu.rate");
  EXPECT_EQ(qualified_field("odometry.imu", "gyro_noise"), "odometry.imu.gyro_noise");
  EXPECT_EQ(qualified_field("odometry", ""), "odometry");
  // A valid configuration passes.
  OuterConfig ok;
  EXPECT_NO_THROW(load_config(ok, {}, {"map.voxel_size=0.5"}));
}

TEST(ConfigBinding, OverridesBuildNestedKeys) {
  OuterConfig c;
  apply_yaml(c, override_to_yaml("map.voxel_size=0.25"));
  apply_yaml(c, override_to_yaml("lengths=[1,2]"));
  apply_yaml(c, override_to_yaml("enabled=false"));
  EXPECT_DOUBLE_EQ(c.map.voxel_size, 0.25);
  EXPECT_EQ(c.lengths, (std::vector<double>{1, 2}));
  EXPECT_FALSE(c.enabled);
  EXPECT_THROW(override_to_yaml("novalue"), ConfigError);
  EXPECT_THROW(override_to_yaml("a..b=1"), ConfigError);
  EXPECT_THROW(apply_yaml(c, override_to_yaml("map.nothing=1")), ConfigError);
}

TEST(ConfigBinding, FileErrorsNameFileAndLine) {
  const auto dir = liotrack::testing::temp_dir();
  const auto f = liotrack::testing::write_file(dir / "c.yaml", "name: x\nmap:\n  voxel_size: 0.5\n  bogus: 1\n");
  OuterConfig c;
  try {
    load_config(c, {f.string()}, {});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), f.string());
    EXPECT_EQ(e.line(), 4u);
    EXPECT_NE(std::string(e.what()).find("map.bogus"), std::string::npos) << e.what();
  }
  const auto g = liotrack::testing::write_file(dir / "bad.yaml", "a: [1, 2\n");
  EXPECT_THROW(load_config(c, {g.string()}, {}), InputError);
  EXPECT_THROW(load_config(c, {(dir / "missing.yaml").string()}, {}), InputError);
  // A key or a section given twice in one mapping (yaml-cpp would read the first, silently).
  const auto d = liotrack::testing::write_file(dir / "dup.yaml", "map:\n  voxel_size: 0.7\n  voxel_size: 0.9\n");
  try {
    load_config(c, {d.string()}, {});
    FAIL() << "no error for a key given twice";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3u);
    EXPECT_NE(std::string(e.what()).find("map.voxel_size: given twice in one mapping (first on line 2)"),
              std::string::npos)
        << e.what();
  }
  const auto s = liotrack::testing::write_file(dir / "dup_section.yaml", "map:\n  voxel_size: 0.7\nname: y\nmap:\n  max_points: 3\n");
  try {
    load_config(c, {s.string()}, {});
    FAIL() << "no error for a section given twice";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 4u);
    EXPECT_NE(std::string(e.what()).find("map: given twice"), std::string::npos) << e.what();
  }
  // validate() runs after the overrides.
  EXPECT_THROW(load_config(c, {}, {"map.voxel_size=0"}), ConfigError);
}

TEST(ConfigBinding, DumpLoadsBackToTheSameValues) {
  OuterConfig c;
  c.name = "harbour";
  c.mode = Mode::Exact;
  c.map.voxel_size = 0.125;
  c.offset = Vec3(-1.5, 0.0, 2.25);
  // The largest size_t (a "no limit" default, e.g. a cluster's maximum size): a double
  // cannot carry it, and `liotrack config run`'s dump did not load back.
  c.threads = std::numeric_limits<std::size_t>::max();
  const std::string yaml = dump_yaml(c);
  EXPECT_NE(yaml.find("# m"), std::string::npos) << yaml;
  OuterConfig d;
  apply_yaml(d, YAML::Load(yaml));
  EXPECT_EQ(d.name, "harbour");
  EXPECT_EQ(d.mode, Mode::Exact);
  EXPECT_DOUBLE_EQ(d.map.voxel_size, 0.125);
  EXPECT_EQ(d.offset, c.offset);
  EXPECT_EQ(d.threads, std::numeric_limits<std::size_t>::max());
  // Integers in other forms, and out of range.
  apply_yaml(d, YAML::Load("threads: 20.0\nmap: {max_points: -7}"));
  EXPECT_EQ(d.threads, 20u);
  EXPECT_EQ(d.map.max_points, -7);
  EXPECT_THROW(apply_yaml(d, YAML::Load("map: {max_points: 3000000000}")), ConfigError);
  EXPECT_THROW(apply_yaml(d, YAML::Load("threads: -1")), ConfigError);
}

TEST(ConfigBinding, TheRunAndDemoDumpsLoadBack) {
  // `liotrack config run` / `config demo` output given back with --config: both hold a SIZE_MAX
  // ("no limit", e.g. a cluster's largest size), which failed to load.
  const std::string run = dump_yaml(RunConfig{});
  ASSERT_NE(run.find("18446744073709551615"), std::string::npos);
  RunConfig r;
  apply_yaml(r, YAML::Load(run));
  EXPECT_EQ(dump_yaml(r), run);
  const std::string demo = dump_yaml(DemoConfig{});
  DemoConfig d;
  apply_yaml(d, YAML::Load(demo));
  EXPECT_EQ(dump_yaml(d), demo);
}

}  // namespace
}  // namespace liotrack::cli
