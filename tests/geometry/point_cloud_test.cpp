// PointCloud: field bookkeeping of select, append, remove_non_finite and check_consistent.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "liotrack/geometry/point_cloud.hpp"

namespace liotrack {
namespace {

// A cloud of n points with every field set to a value derived from the index.
PointCloud full_cloud(int n, int offset = 0) {
  PointCloud c;
  for (int i = 0; i < n; ++i) {
    const int k = i + offset;
    c.points.emplace_back(k, 2.0 * k, -k);
    c.intensity.push_back(0.01f * static_cast<float>(k));
    c.time.push_back(0.001f * static_cast<float>(k));
    c.ring.push_back(static_cast<std::uint16_t>(k % 64));
    c.label.push_back(k % 3);
    c.semantic.push_back(static_cast<Semantic>(k % 13));
  }
  return c;
}

void expect_point(const PointCloud& c, std::size_t i, int k) {
  EXPECT_EQ(c.points[i], Vec3(k, 2.0 * k, -k));
  EXPECT_EQ(c.intensity[i], 0.01f * static_cast<float>(k));
  EXPECT_EQ(c.time[i], 0.001f * static_cast<float>(k));
  EXPECT_EQ(c.ring[i], k % 64);
  EXPECT_EQ(c.label[i], k % 3);
  EXPECT_EQ(c.semantic[i], static_cast<Semantic>(k % 13));
}

TEST(PointCloud, SelectKeepsEveryField) {
  const PointCloud c = full_cloud(10);
  const std::vector<std::size_t> idx = {7, 2, 2, 9};
  const PointCloud s = c.select(idx);
  ASSERT_EQ(s.size(), 4u);
  EXPECT_NO_THROW(s.check_consistent());
  for (std::size_t i = 0; i < idx.size(); ++i) expect_point(s, i, static_cast<int>(idx[i]));
  // Absent fields stay absent.
  PointCloud bare;
  bare.points = c.points;
  const PointCloud sb = bare.select(idx);
  EXPECT_EQ(sb.size(), 4u);
  EXPECT_FALSE(sb.has_intensity() || sb.has_time() || sb.has_ring() || sb.has_label() || sb.has_semantic());
  EXPECT_TRUE(c.select(std::vector<std::size_t>{}).empty());
  EXPECT_THROW((void)c.select(std::vector<std::size_t>{3, 10}), std::out_of_range);
}

TEST(PointCloud, AppendConcatenatesFields) {
  PointCloud a = full_cloud(3);
  a.append(full_cloud(4, 3));
  ASSERT_EQ(a.size(), 7u);
  EXPECT_NO_THROW(a.check_consistent());
  for (int i = 0; i < 7; ++i) expect_point(a, static_cast<std::size_t>(i), i);
  // Into an empty cloud: takes the other's fields.
  PointCloud e;
  e.append(full_cloud(2));
  EXPECT_EQ(e.size(), 2u);
  EXPECT_TRUE(e.has_semantic());
  // An empty cloud appended: no change (it has no fields, but nothing to add either).
  PointCloud b = full_cloud(2);
  b.append(PointCloud{});
  EXPECT_EQ(b.size(), 2u);
  EXPECT_NO_THROW(b.check_consistent());
}

TEST(PointCloud, AppendMismatchThrowsAndLeavesTheCloudUnchanged) {
  PointCloud a = full_cloud(3);
  PointCloud other = full_cloud(2);
  other.semantic.clear();  // the last field checked: earlier ones must not be appended
  EXPECT_THROW(a.append(other), std::logic_error);
  EXPECT_EQ(a.size(), 3u);
  EXPECT_EQ(a.intensity.size(), 3u);
  EXPECT_EQ(a.label.size(), 3u);
  EXPECT_NO_THROW(a.check_consistent());
}

TEST(PointCloud, RemoveNonFiniteCompactsEveryField) {
  PointCloud c = full_cloud(6);
  c.points[1].x() = std::nan("");
  c.points[4].z() = INFINITY;
  c.points[5].y() = -INFINITY;
  EXPECT_EQ(c.remove_non_finite(), 3u);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_NO_THROW(c.check_consistent());
  expect_point(c, 0, 0);
  expect_point(c, 1, 2);
  expect_point(c, 2, 3);
  EXPECT_EQ(c.remove_non_finite(), 0u);
  EXPECT_EQ(c.size(), 3u);
}

TEST(PointCloud, CheckConsistentNamesTheField) {
  const char* names[] = {"intensity", "time", "ring", "label", "semantic"};
  for (int f = 0; f < 5; ++f) {
    PointCloud c = full_cloud(4);
    switch (f) {
      case 0: c.intensity.pop_back(); break;
      case 1: c.time.push_back(0.0f); break;
      case 2: c.ring.pop_back(); break;
      case 3: c.label.pop_back(); break;
      default: c.semantic.pop_back(); break;
    }
    try {
      c.check_consistent();
      ADD_FAILURE() << names[f] << " not detected";
    } catch (const std::logic_error& e) {
      EXPECT_NE(std::string(e.what()).find(names[f]), std::string::npos) << e.what();
    }
  }
  PointCloud c = full_cloud(4);
  c.clear();
  EXPECT_TRUE(c.empty());
  EXPECT_FALSE(c.has_intensity());
  EXPECT_NO_THROW(c.check_consistent());
}

}  // namespace
}  // namespace liotrack
