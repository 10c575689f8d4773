#include "liotrack/eval/map_cleaning.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace liotrack {
namespace {

TEST(MapCleaning, PointRates) {
  // 6 static points (2 removed by mistake), 4 dynamic points of objects 3 and 7 (3 removed).
  const std::vector<std::int32_t> labels = {0, 0, 0, 0, 0, 0, 3, 3, 7, 7};
  const std::vector<bool> kept = {true, true, false, true, false, true, false, false, true, false};
  const MapCleaningResult r = evaluate_map_cleaning(labels, kept);
  EXPECT_EQ(r.static_total, 6u);
  EXPECT_EQ(r.static_kept, 4u);
  EXPECT_EQ(r.dynamic_total, 4u);
  EXPECT_EQ(r.dynamic_removed, 3u);
  EXPECT_DOUBLE_EQ(r.preservation_rate, 4.0 / 6.0);
  EXPECT_DOUBLE_EQ(r.rejection_rate, 0.75);
}

TEST(MapCleaning, NoDynamicPointsGivesNoRejectionRate) {
  const std::vector<std::int32_t> labels = {0, 0};
  const MapCleaningResult r = evaluate_map_cleaning(labels, {true, true});
  EXPECT_DOUBLE_EQ(r.preservation_rate, 1.0);
  EXPECT_TRUE(std::isnan(r.rejection_rate));
}

TEST(MapCleaning, UnlabelledPointsAreNotCounted) {
  // PointRates' points plus three unlabelled ones (two removed): the same rates.
  const std::vector<std::int32_t> labels = {0, 0, 0, 0, 0, 0, 3, 3, 7, 7, kUnlabelled, kUnlabelled, kUnlabelled};
  const std::vector<bool> kept = {true, true, false, true, false, true, false, false, true, false, false, true, false};
  const MapCleaningResult r = evaluate_map_cleaning(labels, kept);
  EXPECT_EQ(r.static_total, 6u);
  EXPECT_EQ(r.dynamic_total, 4u);
  EXPECT_DOUBLE_EQ(r.preservation_rate, 4.0 / 6.0);
  EXPECT_DOUBLE_EQ(r.rejection_rate, 0.75);
  // Voxels: an unlabelled point in an otherwise empty voxel adds no voxel.
  PointCloud c;
  c.points = {Vec3(0.1, 0.1, 0.1), Vec3(5.1, 0.1, 0.1)};
  c.label = {kStaticLabel, kUnlabelled};
  const MapCleaningResult v = evaluate_map_cleaning_voxels(c, {true, false}, 1.0);
  EXPECT_EQ(v.static_total, 1u);
  EXPECT_DOUBLE_EQ(v.preservation_rate, 1.0);
}

TEST(MapCleaning, BadInput) {
  const std::vector<std::int32_t> labels = {0, -2};
  EXPECT_THROW((void)evaluate_map_cleaning(labels, {true, true}), std::invalid_argument);
  const std::vector<std::int32_t> ok = {0, 1};
  EXPECT_THROW((void)evaluate_map_cleaning(ok, {true}), std::invalid_argument);
}

TEST(MapCleaning, VoxelRates) {
  // Voxel size 1 m. Voxel A (0,0,0): 3 static points, 1 kept -> a kept static voxel.
  // Voxel B (5,0,0): 2 static points, none kept -> a lost static voxel.
  // Voxel C (0,5,0): 2 dynamic points, both removed -> a removed dynamic voxel.
  // Voxel D (0,0,5): 1 static (kept) and 2 dynamic points, one dynamic kept -> a kept static
  //   voxel and a dynamic voxel that is not removed.
  // Plus one NaN point (skipped with a warning). PR = 2/3, RR = 1/2.
  PointCloud c;
  const auto add = [&](Vec3 p, std::int32_t label) {
    c.points.push_back(p);
    c.label.push_back(label);
  };
  std::vector<bool> kept;
  add({0.1, 0.1, 0.1}, 0), kept.push_back(true);
  add({0.5, 0.5, 0.5}, 0), kept.push_back(false);
  add({0.9, 0.2, 0.3}, 0), kept.push_back(false);
  add({5.2, 0.1, 0.1}, 0), kept.push_back(false);
  add({5.7, 0.9, 0.1}, 0), kept.push_back(false);
  add({0.1, 5.5, 0.1}, 4), kept.push_back(false);
  add({0.3, 5.1, 0.9}, 4), kept.push_back(false);
  add({0.1, 0.1, 5.1}, 0), kept.push_back(true);
  add({0.2, 0.2, 5.2}, 9), kept.push_back(true);
  add({0.3, 0.3, 5.3}, 9), kept.push_back(false);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  add({nan, 0.0, 0.0}, 0), kept.push_back(true);
  int warnings = 0;
  const MapCleaningResult r = evaluate_map_cleaning_voxels(c, kept, 1.0, [&](const std::string&) { ++warnings; });
  EXPECT_EQ(r.static_total, 3u);
  EXPECT_EQ(r.static_kept, 2u);
  EXPECT_EQ(r.dynamic_total, 2u);
  EXPECT_EQ(r.dynamic_removed, 1u);
  EXPECT_DOUBLE_EQ(r.preservation_rate, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(r.rejection_rate, 0.5);
  EXPECT_EQ(r.skipped_points, 1u);
  EXPECT_EQ(warnings, 1);
  // Point-wise on the same cloud (NaN point included): static 7, kept 3; dynamic 4, removed 3.
  const MapCleaningResult p = evaluate_map_cleaning(c.label, kept);
  EXPECT_DOUBLE_EQ(p.preservation_rate, 3.0 / 7.0);
  EXPECT_DOUBLE_EQ(p.rejection_rate, 0.75);

  EXPECT_THROW((void)evaluate_map_cleaning_voxels(c, kept, 0.0), std::invalid_argument);
  PointCloud unlabeled;
  unlabeled.points = c.points;
  EXPECT_THROW((void)evaluate_map_cleaning_voxels(unlabeled, kept, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace liotrack
