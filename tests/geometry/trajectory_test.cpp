// Trajectory: interpolation against hand values, range and stamp checks, path length.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "liotrack/geometry/trajectory.hpp"

namespace liotrack {
namespace {


TEST(Trajectory, InterpolatesRotationAndTranslationSeparately) {
  Trajectory tr;
  tr.push_back(1.0, SE3::identity());
  tr.push_back(3.0, SE3::from_xyz_yaw(Vec3(2.0, 4.0, -2.0), kPi / 2));
  // A quarter of the way: a quarter of the translation, a quarter of the 90-degree turn.
  const auto q = tr.at(1.5);
  ASSERT_TRUE(q.has_value());
  EXPECT_LT((q->translation() - Vec3(0.5, 1.0, -0.5)).norm(), 1e-12);
  EXPECT_NEAR(q->so3().yaw(), kPi / 8, 1e-12);
  EXPECT_LT((q->rotation() - SO3::rot_z(kPi / 8).matrix()).norm(), 1e-12);
  // At the stamps themselves: the stored poses.
  EXPECT_LT((tr.at(1.0)->matrix() - Mat4::Identity()).norm(), 1e-15);
  EXPECT_LT((tr.at(3.0)->matrix() - tr[1].T_world_body.matrix()).norm(), 1e-15);
  // Rotation about a tilted axis: slerp keeps the axis, linear in angle.
  Trajectory t2;
  const Vec3 axis = Vec3(1.0, -2.0, 0.5).normalized();
  t2.push_back(0.0, SE3(SO3::exp(0.2 * axis), Vec3::Zero()));
  t2.push_back(1.0, SE3(SO3::exp(1.4 * axis), Vec3(1, 1, 1)));
  EXPECT_LT((t2.at(0.75)->so3().log() - 1.1 * axis).norm(), 1e-12);
}

TEST(Trajectory, OutsideTheRangeIsNullopt) {
  Trajectory tr;
  EXPECT_FALSE(tr.at(0.0).has_value());
  tr.push_back(0.0, SE3::identity());
  EXPECT_TRUE(tr.at(0.0).has_value());
  EXPECT_FALSE(tr.at(0.1).has_value());
  tr.push_back(1.0, SE3::identity());
  EXPECT_FALSE(tr.at(-1e-9).has_value());
  EXPECT_FALSE(tr.at(1.0 + 1e-9).has_value());
  EXPECT_FALSE(tr.at(std::nan("")).has_value());
  EXPECT_FALSE(tr.at(INFINITY).has_value());
  EXPECT_FALSE(tr.at(-INFINITY).has_value());
}

TEST(Trajectory, StampsMustIncrease) {
  Trajectory tr;
  tr.push_back(1.0, SE3::identity());
  EXPECT_THROW(tr.push_back(1.0, SE3::identity()), std::invalid_argument);
  EXPECT_THROW(tr.push_back(0.5, SE3::identity()), std::invalid_argument);
  EXPECT_THROW(tr.push_back(std::nan(""), SE3::identity()), std::invalid_argument);
  EXPECT_EQ(tr.size(), 1u);
  Trajectory empty;
  EXPECT_THROW(empty.push_back(std::nan(""), SE3::identity()), std::invalid_argument);
  EXPECT_THROW(empty.push_back(INFINITY, SE3::identity()), std::invalid_argument);
  EXPECT_THROW(Trajectory({{0.0, SE3()}, {2.0, SE3()}, {1.0, SE3()}}), std::invalid_argument);
  EXPECT_THROW(Trajectory({{0.0, SE3()}, {0.0, SE3()}}), std::invalid_argument);
  EXPECT_THROW(Trajectory({{std::nan(""), SE3()}}), std::invalid_argument);
  EXPECT_NO_THROW(Trajectory({{0.0, SE3()}, {0.1, SE3()}}));
}

TEST(Trajectory, PathLength) {
  Trajectory tr;
  EXPECT_EQ(tr.path_length(), 0.0);
  tr.push_back(0.0, SE3::from_translation(Vec3(0, 0, 0)));
  EXPECT_EQ(tr.path_length(), 0.0);
  tr.push_back(1.0, SE3::from_translation(Vec3(3, 4, 0)));    // 5
  tr.push_back(2.0, SE3::from_xyz_yaw(Vec3(3, 4, 12), 1.0));  // 12, rotation does not count
  tr.push_back(3.0, SE3::from_translation(Vec3(3, 4, 12)));   // 0
  EXPECT_NEAR(tr.path_length(), 17.0, 1e-12);
}

}  // namespace
}  // namespace liotrack
