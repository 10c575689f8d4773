// PointCloud2 decoding for the driver layouts (hand-serialised messages, both endiannesses),
// per-point time detection, organised clouds, bad messages, and the encode/decode round trip.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <map>

#include "liotrack/rosbag/point_cloud2.hpp"

namespace liotrack {
namespace {

constexpr std::int64_t kStamp = 1'600'000'000'300'000'000LL;  // 1600000000.3 s
constexpr int kN = 10;

// A hand-serialised PointCloud2 (the .msg field order), written independently of the library.
struct Msg {
  std::vector<std::uint8_t> b;
  bool big = false;
  template <class T>
  void put(T v, bool data_endian = false) {
    std::uint8_t x[sizeof(T)];
    std::memcpy(x, &v, sizeof(T));
    if (data_endian && big) std::reverse(x, x + sizeof(T));
    b.insert(b.end(), x, x + sizeof(T));
  }
  void str(const std::string& s) {
    put<std::uint32_t>(static_cast<std::uint32_t>(s.size()));
    b.insert(b.end(), s.begin(), s.end());
  }
};

struct Field {
  std::string name;
  std::uint32_t offset;
  std::uint8_t type;  // 2 u8, 4 u16, 6 u32, 7 f32, 8 f64
};

// Value of field `name` of point k (the formula of the fixtures, see make_fixtures.py).
using Values = std::function<double(const std::string&, int)>;

double base_value(const std::string& n, int k) {
  if (n == "x") return 1 + 0.5 * k;
  if (n == "y") return -2 + 0.25 * k;
  if (n == "z") return 0.125 * k - 1;
  if (n == "intensity") return 10 + k;
  if (n == "ring" || n == "line") return k % 4;
  return 0;
}

std::vector<std::uint8_t> make_cloud(const std::vector<Field>& fields, std::uint32_t step, const Values& value,
                                     bool big, std::uint32_t height = 1, std::uint32_t pad = 0,
                                     std::vector<int> nan_points = {}) {
  Msg m;
  m.big = big;
  m.put<std::uint32_t>(0);
  m.put<std::uint32_t>(static_cast<std::uint32_t>(kStamp / 1'000'000'000));
  m.put<std::uint32_t>(static_cast<std::uint32_t>(kStamp % 1'000'000'000));
  m.str("lidar");
  const std::uint32_t width = kN / height;
  m.put(height);
  m.put(width);
  m.put<std::uint32_t>(static_cast<std::uint32_t>(fields.size()));
  for (const auto& f : fields) {
    m.str(f.name);
    m.put(f.offset);
    m.put(f.type);
    m.put<std::uint32_t>(1);
  }
  m.put<std::uint8_t>(big);
  m.put(step);
  const std::uint32_t row_step = step * width + pad;
  m.put(row_step);
  m.put<std::uint32_t>(row_step * height);
  const std::size_t data_at = m.b.size();
  m.b.resize(data_at + row_step * height, 0xee);
  for (int k = 0; k < kN; ++k) {
    Msg p;
    p.big = big;
    const std::size_t at = data_at + static_cast<std::size_t>(k / width) * row_step + (k % width) * step;
    for (const auto& f : fields) {
      double v = value(f.name, k);
      if (f.name == "x" && std::count(nan_points.begin(), nan_points.end(), k)) v = std::nan("");
      p.b.clear();
      switch (f.type) {
        case 2: p.put(static_cast<std::uint8_t>(v), true); break;
        case 4: p.put(static_cast<std::uint16_t>(v), true); break;
        case 6: p.put(static_cast<std::uint32_t>(v), true); break;
        case 7: p.put(static_cast<float>(v), true); break;
        default: p.put(v, true); break;
      }
      std::memcpy(m.b.data() + at + f.offset, p.b.data(), p.b.size());
    }
  }
  m.put<std::uint8_t>(nan_points.empty());
  return m.b;
}

struct Layout {
  std::string name;
  std::vector<Field> fields;
  std::uint32_t step;
  Values value;
  PointTimeUnit unit;
  PointTimeReference reference;
};

std::vector<Layout> layouts() {
  const double stamp_s = static_cast<double>(kStamp) / 1e9;
  return {
      {"velodyne", {{"x", 0, 7}, {"y", 4, 7}, {"z", 8, 7}, {"intensity", 16, 7}, {"ring", 20, 4}, {"time", 24, 7}}, 32,
       [](const std::string& n, int k) { return n == "time" ? 0.01 * k : base_value(n, k); },
       PointTimeUnit::Seconds, PointTimeReference::Relative},
      {"ouster",
       {{"x", 0, 7}, {"y", 4, 7}, {"z", 8, 7}, {"intensity", 16, 7}, {"t", 20, 6}, {"reflectivity", 24, 4},
        {"ring", 26, 4}, {"ambient", 28, 4}, {"range", 32, 6}},
       48, [](const std::string& n, int k) { return n == "t" ? 1e7 * k : base_value(n, k); },
       PointTimeUnit::Nanoseconds, PointTimeReference::Relative},
      {"hesai", {{"x", 0, 7}, {"y", 4, 7}, {"z", 8, 7}, {"intensity", 16, 7}, {"timestamp", 24, 8}, {"ring", 32, 4}}, 48,
       [=](const std::string& n, int k) { return n == "timestamp" ? stamp_s + 0.01 * k : base_value(n, k); },
       PointTimeUnit::Seconds, PointTimeReference::Absolute},
      {"livox",
       {{"x", 0, 7}, {"y", 4, 7}, {"z", 8, 7}, {"intensity", 12, 7}, {"tag", 16, 2}, {"line", 17, 2}, {"timestamp", 18, 8}},
       26, [](const std::string& n, int k) { return n == "timestamp" ? static_cast<double>(kStamp + 10'000'000LL * k) : base_value(n, k); },
       PointTimeUnit::Nanoseconds, PointTimeReference::Absolute},
      {"xyz", {{"x", 0, 7}, {"y", 4, 7}, {"z", 8, 7}}, 12, base_value, PointTimeUnit::Auto, PointTimeReference::Auto},
      {"xyzi", {{"x", 0, 7}, {"y", 4, 7}, {"z", 8, 7}, {"intensity", 12, 7}}, 16, base_value, PointTimeUnit::Auto,
       PointTimeReference::Auto},
  };
}

class DriverLayouts : public ::testing::TestWithParam<std::tuple<int, bool>> {};

TEST_P(DriverLayouts, DecodeToTheFormulaValues) {
  const Layout L = layouts()[static_cast<std::size_t>(std::get<0>(GetParam()))];
  const bool big = std::get<1>(GetParam());
  const auto bytes = make_cloud(L.fields, L.step, L.value, big);
  const PointCloud2View v = parse_point_cloud2(bytes);
  EXPECT_EQ(v.stamp_ns, kStamp);
  EXPECT_EQ(v.frame_id, "lidar");
  EXPECT_EQ(v.is_bigendian, big);
  const DecodedCloud d = decode_point_cloud2(v);
  EXPECT_EQ(d.layout, L.name);
  ASSERT_EQ(d.cloud.size(), static_cast<std::size_t>(kN));
  EXPECT_EQ(d.dropped_non_finite, 0u);
  const bool has_i = L.name != "xyz";
  const bool has_ring = L.name != "xyz" && L.name != "xyzi";
  EXPECT_EQ(d.cloud.has_intensity(), has_i);
  EXPECT_EQ(d.cloud.has_ring(), has_ring);
  EXPECT_EQ(d.cloud.has_time(), has_ring);
  for (int k = 0; k < kN; ++k) {
    const auto i = static_cast<std::size_t>(k);
    // Exact: every formula value is a float32.
    EXPECT_EQ(d.cloud.points[i], Vec3(1 + 0.5 * k, -2 + 0.25 * k, 0.125 * k - 1)) << L.name << " point " << k;
    if (has_i) {
      EXPECT_EQ(d.cloud.intensity[i], 10.0f + static_cast<float>(k));
    }
    if (has_ring) {
      EXPECT_EQ(d.cloud.ring[i], k % 4);
    }
    // 1 us: float64 absolute stamps carry ~0.25 us (s since 1970) or 256 ns (ns since 1970).
    if (has_ring) {
      EXPECT_NEAR(d.cloud.time[i], 0.01 * k, 1e-6) << L.name << " point " << k;
    }
  }
  EXPECT_EQ(d.time_unit, L.unit);
  EXPECT_EQ(d.time_reference, L.reference);
}

INSTANTIATE_TEST_SUITE_P(Drivers, DriverLayouts, ::testing::Combine(::testing::Range(0, 6), ::testing::Bool()));

TEST(PointCloud2, OrganisedCloudWithRowPaddingDropsNaNPoints) {
  const Layout L = layouts()[0];
  for (const bool big : {false, true}) {
    const auto bytes = make_cloud(L.fields, L.step, L.value, big, 2, 8, {3, 7});
    const auto v = parse_point_cloud2(bytes);
    EXPECT_EQ(v.height, 2u);
    EXPECT_EQ(v.row_step, 5 * 32 + 8u);
    const auto d = decode_point_cloud2(v);
    EXPECT_EQ(d.dropped_non_finite, 2u);
    ASSERT_EQ(d.cloud.size(), 8u);
    std::size_t j = 0;
    for (int k = 0; k < kN; ++k) {
      if (k == 3 || k == 7) continue;
      EXPECT_EQ(d.cloud.points[j], Vec3(1 + 0.5 * k, -2 + 0.25 * k, 0.125 * k - 1));
      EXPECT_NEAR(d.cloud.time[j], 0.01 * k, 1e-7);
      EXPECT_EQ(d.cloud.ring[j], k % 4);
      ++j;
    }
  }
}

TEST(PointCloud2, Float64Coordinates) {
  const auto bytes = make_cloud({{"x", 0, 8}, {"y", 8, 8}, {"z", 16, 8}}, 24, base_value, true);
  const auto d = decode_point_cloud2(parse_point_cloud2(bytes));
  ASSERT_EQ(d.cloud.size(), static_cast<std::size_t>(kN));
  EXPECT_EQ(d.cloud.points[9], Vec3(5.5, 0.25, 0.125));
}

// The unit of a relative time field is found from its span for every unit and sweep length
// from 2 ms to 1 s (brute force over the grid).
TEST(PointCloud2, TimeUnitDetectedForEveryUnitAndSweepLength) {
  const std::map<PointTimeUnit, double> per_second = {{PointTimeUnit::Seconds, 1.0},
                                                      {PointTimeUnit::Milliseconds, 1e3},
                                                      {PointTimeUnit::Microseconds, 1e6},
                                                      {PointTimeUnit::Nanoseconds, 1e9}};
  for (const auto& [unit, scale] : per_second) {
    for (const double sweep : {0.002, 0.05, 0.1, 0.2, 0.99}) {
      const std::uint8_t type = unit == PointTimeUnit::Seconds || unit == PointTimeUnit::Milliseconds ? 8 : 6;
      const auto bytes = make_cloud({{"x", 0, 7}, {"y", 4, 7}, {"z", 8, 7}, {"time", 12, type}}, 20,
                                    [&](const std::string& n, int k) {
                                      return n == "time" ? std::round(sweep * k / (kN - 1) * scale) : base_value(n, k);
                                    },
                                    false);
      const auto d = decode_point_cloud2(parse_point_cloud2(bytes));
      EXPECT_EQ(d.time_unit, unit) << "scale " << scale << " sweep " << sweep;
      EXPECT_EQ(d.time_reference, PointTimeReference::Relative);
      EXPECT_NEAR(d.cloud.time.back(), sweep, 1e-6 + 1.0 / scale);
    }
  }
}

TEST(PointCloud2, ConfiguredUnitAndReferenceOverrideDetection) {
  const auto bytes = make_cloud({{"x", 0, 7}, {"y", 4, 7}, {"z", 8, 7}, {"time", 12, 7}}, 16,
                                [](const std::string& n, int k) { return n == "time" ? 10.0 * k : base_value(n, k); },
                                false);
  PointCloud2Config cfg;
  cfg.time_unit = PointTimeUnit::Milliseconds;  // 0..90 ms; detection alone would say ms too
  auto d = decode_point_cloud2(parse_point_cloud2(bytes), cfg);
  EXPECT_NEAR(d.cloud.time[9], 0.09, 1e-8);  // cloud.time is float32: 0.09 to 4e-9
  cfg.time_unit = PointTimeUnit::Microseconds;
  d = decode_point_cloud2(parse_point_cloud2(bytes), cfg);
  EXPECT_NEAR(d.cloud.time[9], 90e-6, 1e-11);  // float32: 90e-6 to 1.4e-12
  cfg.time_reference = PointTimeReference::Ignore;
  d = decode_point_cloud2(parse_point_cloud2(bytes), cfg);
  EXPECT_FALSE(d.cloud.has_time());
  EXPECT_TRUE(d.time_field.empty());
}

TEST(PointCloud2, MinRangeDropsNearPoints) {
  const auto bytes = make_cloud({{"x", 0, 7}, {"y", 4, 7}, {"z", 8, 7}}, 12, base_value, false);
  PointCloud2Config cfg;
  cfg.min_range = 3.0;
  const auto d = decode_point_cloud2(parse_point_cloud2(bytes), cfg);
  std::size_t near = 0;  // brute force
  for (int k = 0; k < kN; ++k) near += Vec3(1 + 0.5 * k, -2 + 0.25 * k, 0.125 * k - 1).norm() < 3.0;
  EXPECT_GT(near, 0u);
  EXPECT_EQ(d.dropped_near, near);
  EXPECT_EQ(d.cloud.size(), kN - near);
  cfg.min_range = -1;
  EXPECT_THROW(cfg.validate(), ConfigError);
}

TEST(PointCloud2, BadMessagesAreClearErrors) {
  const auto expect_error = [](const std::vector<std::uint8_t>& bytes, const std::string& part) {
    try {
      (void)decode_point_cloud2(parse_point_cloud2(bytes));
      ADD_FAILURE() << "decoded";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  expect_error(make_cloud({{"x", 0, 7}, {"y", 4, 7}, {"intensity", 8, 7}}, 12, base_value, false), "no x, y and z");
  expect_error(make_cloud({{"x", 0, 2}, {"y", 4, 7}, {"z", 8, 7}}, 12, base_value, false), "not float32/float64");
  expect_error(make_cloud({{"x", 0, 7}, {"y", 4, 7}, {"z", 10, 7}}, 12, base_value, false), "does not fit in point_step");
  expect_error(make_cloud({{"x", 0, 7}, {"y", 4, 9}, {"z", 8, 7}}, 12, base_value, false), "unknown datatype");
  auto cut = make_cloud({{"x", 0, 7}, {"y", 4, 7}, {"z", 8, 7}}, 12, base_value, false);
  cut.resize(cut.size() - 30);
  expect_error(cut, "cut short");
  // data length field says fewer bytes than height * row_step needs.
  auto short_data = make_cloud({{"x", 0, 7}, {"y", 4, 7}, {"z", 8, 7}}, 12, base_value, false);
  const std::size_t len_at = short_data.size() - 1 - 120 - 4;
  const std::uint32_t fewer = 60;
  std::memcpy(short_data.data() + len_at, &fewer, 4);
  short_data.resize(len_at + 4 + 60 + 1);
  short_data.back() = 1;
  expect_error(short_data, "needs 120");
}

TEST(PointCloud2, EncodeDecodeIsBitExactForEveryField) {
  PointCloud c;
  for (int k = 0; k < 100; ++k) {
    c.points.emplace_back(static_cast<float>(0.37 * k - 5), static_cast<float>(std::sin(k)), static_cast<float>(1e-3 * k * k));
    c.intensity.push_back(static_cast<float>(k) / 99.0f);
    c.time.push_back(static_cast<float>(-0.05 + 0.001 * k));
    c.ring.push_back(static_cast<std::uint16_t>(k % 64));
    c.label.push_back(k % 5 == 0 ? kStaticLabel : k);
    c.semantic.push_back(static_cast<Semantic>(k % 13));
  }
  const auto bytes = encode_point_cloud2(c, kStamp, "velodyne");
  const auto v = parse_point_cloud2(bytes);
  EXPECT_EQ(v.stamp_ns, kStamp);
  EXPECT_EQ(v.frame_id, "velodyne");
  EXPECT_TRUE(v.is_dense);
  PointCloud2Config cfg;
  cfg.time_unit = PointTimeUnit::Seconds;  // liotrack writes seconds relative to the stamp
  cfg.time_reference = PointTimeReference::Relative;
  const auto d = decode_point_cloud2(v, cfg);
  EXPECT_EQ(d.cloud.points, c.points);
  EXPECT_EQ(d.cloud.intensity, c.intensity);
  EXPECT_EQ(d.cloud.time, c.time);
  EXPECT_EQ(d.cloud.ring, c.ring);
  EXPECT_EQ(d.cloud.label, c.label);
  EXPECT_EQ(d.cloud.semantic, c.semantic);
  // Auto detection reads the same times (span 0.099 s, centred near 0: relative seconds).
  EXPECT_EQ(decode_point_cloud2(v).cloud.time, c.time);
}

}  // namespace
}  // namespace liotrack
