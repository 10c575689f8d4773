// The accumulated labelled world map: voxel cap, range limit, non-finite points skipped, and
// every kept point with its label, capture time, frame and online-removal flag.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "liotrack/core/errors.hpp"
#include "liotrack/pipeline/labelled_map.hpp"

namespace liotrack {
namespace {

TEST(LabelledMap, KeepsTheFirstPointsPerVoxelWithTheirFields) {
  LabelledMapConfig cfg;
  cfg.voxel = 1.0;
  cfg.max_points_per_voxel = 2;
  cfg.max_range = 50.0;
  LabelledMap map(cfg);
  const SE3 T_world_lidar = SE3::from_translation(Vec3(100.0, 0.0, 0.0));
  PointCloud sweep;
  // Three points in voxel (110, 0, 0) of the world (the third is dropped), one in another voxel,
  // one beyond max_range, one NaN.
  for (const Vec3& p : {Vec3(10.1, 0.2, 0.3), Vec3(10.5, 0.5, 0.5), Vec3(10.9, 0.9, 0.9), Vec3(12.5, 0.5, 0.5),
                        Vec3(60.0, 0.0, 0.0), Vec3(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0)}) {
    sweep.points.push_back(p);
  }
  sweep.label = {7, 0, 7, 0, 0, 0};
  sweep.time = {0.01f, 0.02f, 0.03f, 0.04f, 0.05f, 0.06f};
  map.insert(sweep, {1, 0, 0, 1, 0, 0}, T_world_lidar, 2.0, 5);
  ASSERT_EQ(map.size(), 3u);
  EXPECT_NEAR((map.cloud().points[0] - Vec3(110.1, 0.2, 0.3)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((map.cloud().points[2] - Vec3(112.5, 0.5, 0.5)).norm(), 0.0, 1e-12);
  EXPECT_EQ(map.cloud().label, (std::vector<std::int32_t>{7, 0, 0}));
  EXPECT_FALSE(map.cloud().has_time());
  ASSERT_EQ(map.times().size(), 3u);
  EXPECT_NEAR(map.times()[0], 2.01, 1e-6);
  EXPECT_NEAR(map.times()[2], 2.04, 1e-6);
  EXPECT_EQ(map.removed_online(), (std::vector<std::uint8_t>{1, 0, 1}));
  EXPECT_EQ(map.frames(), (std::vector<std::uint32_t>{5, 5, 5}));
  // A second sweep: the full voxel takes nothing more, the other one more point.
  map.insert(sweep, {}, T_world_lidar, 2.1, 6);
  EXPECT_EQ(map.size(), 4u);
  EXPECT_EQ(map.removed_online().back(), 0);
  // Wrong flag count.
  EXPECT_THROW(map.insert(sweep, {1, 0}, T_world_lidar, 2.2, 7), std::logic_error);
}

TEST(LabelledMap, NonFiniteTimeFallsBackToTheStampAndCopiesAreDeep) {
  LabelledMapConfig cfg;
  cfg.voxel = 1.0;
  cfg.max_points_per_voxel = 1;
  LabelledMap map(cfg);
  PointCloud sweep;
  sweep.points = {Vec3(5.2, 0.2, 0.2), Vec3(7.2, 0.2, 0.2)};
  sweep.time = {std::numeric_limits<float>::quiet_NaN(), 0.05f};
  map.insert(sweep, {}, SE3(), 3.0, 0);
  ASSERT_EQ(map.times().size(), 2u);
  EXPECT_DOUBLE_EQ(map.times()[0], 3.0);  // the stamp, not NaN
  EXPECT_NEAR(map.times()[1], 3.05, 1e-6);
  // A copy has its own voxel counts: inserting into it leaves the original as it was, and the
  // copy's full voxels take nothing more.
  LabelledMap copy = map;
  PointCloud other;
  other.points = {Vec3(9.5, 0.5, 0.5), Vec3(5.7, 0.7, 0.7)};  // a new voxel, a full one
  copy.insert(other, {}, SE3(), 3.1, 1);
  EXPECT_EQ(copy.size(), 3u);
  EXPECT_EQ(map.size(), 2u);
  map.insert(other, {}, SE3(), 3.1, 1);
  EXPECT_EQ(map.size(), 3u);  // the original's counts did not see the copy's insert
}

TEST(LabelledMap, MarkRemovedOnlineSetsFlagsInARangeAndNeverClearsThem) {
  LabelledMapConfig cfg;
  cfg.voxel = 1.0;
  LabelledMap map(cfg);
  PointCloud sweep;
  for (int i = 0; i < 5; ++i) sweep.points.push_back(Vec3(2.5 + i, 0.5, 0.5));  // five voxels
  map.insert(sweep, {0, 1, 0, 0, 0}, SE3(), 1.0, 0);
  ASSERT_EQ(map.size(), 5u);
  const std::vector<std::uint8_t> flags{1, 0, 0};
  map.mark_removed_online(2, flags);  // points 2, 3, 4: only 2 is set
  EXPECT_EQ(map.removed_online(), (std::vector<std::uint8_t>{0, 1, 1, 0, 0}));
  const std::vector<std::uint8_t> zeros{0, 0};
  map.mark_removed_online(1, zeros);  // a zero flag leaves a removed point removed
  EXPECT_EQ(map.removed_online(), (std::vector<std::uint8_t>{0, 1, 1, 0, 0}));
  map.mark_removed_online(5, {});  // an empty range at the end is fine
  EXPECT_THROW(map.mark_removed_online(4, zeros), std::out_of_range);
  EXPECT_THROW(map.mark_removed_online(6, {}), std::out_of_range);
}

TEST(LabelledMap, ReleaseMovesTheContentsOutAndStartsAfresh) {
  LabelledMapConfig cfg;
  cfg.voxel = 1.0;
  cfg.max_points_per_voxel = 1;
  LabelledMap map(cfg);
  PointCloud sweep;
  sweep.points = {Vec3(2.5, 0.5, 0.5), Vec3(3.5, 0.5, 0.5)};
  sweep.label = {4, 0};
  map.insert(sweep, {1, 0}, SE3(), 1.0, 0);
  PointCloud cloud;
  std::vector<double> times;
  std::vector<std::uint8_t> removed;
  map.release(cloud, times, removed);
  ASSERT_EQ(cloud.size(), 2u);
  EXPECT_EQ(cloud.label, (std::vector<std::int32_t>{4, 0}));
  EXPECT_EQ(times, (std::vector<double>{1.0, 1.0}));
  EXPECT_EQ(removed, (std::vector<std::uint8_t>{1, 0}));
  EXPECT_EQ(map.size(), 0u);
  EXPECT_TRUE(map.times().empty());
  EXPECT_TRUE(map.removed_online().empty());
  EXPECT_TRUE(map.frames().empty());
  // The voxel counts start afresh: the same sweep fills the same voxels again.
  map.insert(sweep, {}, SE3(), 2.0, 1);
  EXPECT_EQ(map.size(), 2u);
  EXPECT_EQ(map.frames(), (std::vector<std::uint32_t>{1, 1}));
}

TEST(LabelledMapConfig, RejectsBadValues) {
  LabelledMapConfig c;
  c.voxel = 0.0;
  EXPECT_THROW(c.validate(), ConfigError);
  c = {};
  c.max_points_per_voxel = 0;
  EXPECT_THROW(c.validate(), ConfigError);
}

}  // namespace
}  // namespace liotrack
