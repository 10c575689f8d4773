// TUM and KITTI trajectory files: exact round trips and bad input.

#include <gtest/gtest.h>

#include "liotrack/core/errors.hpp"
#include "liotrack/io/trajectory_io.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

Trajectory random_trajectory(std::size_t n) {
  std::normal_distribution<double> g(0.0, 1.0);
  Trajectory tr;
  double t = 1317042145.964389445;  // absolute stamps lose nothing either
  for (std::size_t i = 0; i < n; ++i) {
    t += 0.1 + 0.01 * std::abs(g(testing::rng()));
    const Vec3 p(100 * g(testing::rng()), 100 * g(testing::rng()), g(testing::rng()));
    const Vec3 w(g(testing::rng()), g(testing::rng()), g(testing::rng()));
    tr.push_back(t, SE3(SO3::exp(w), p));
  }
  return tr;
}

TEST(Tum, RoundTripIsExact) {
  const auto f = testing::temp_dir() / "t.tum";
  const Trajectory tr = random_trajectory(200);
  write_tum(f, tr);
  const Trajectory r = read_tum(f);
  ASSERT_EQ(r.size(), tr.size());
  for (std::size_t i = 0; i < tr.size(); ++i) {
    EXPECT_EQ(r[i].t, tr[i].t);
    EXPECT_EQ(r[i].T_world_body.translation(), tr[i].T_world_body.translation());
    EXPECT_LT((r[i].T_world_body.rotation() - tr[i].T_world_body.rotation()).cwiseAbs().maxCoeff(), 1e-15);
  }
}

TEST(Tum, HandWrittenLinesAndComments) {
  const auto f = testing::write_file(testing::temp_dir() / "t.tum",
                                     "# t x y z qx qy qz qw\n0.5 1 2 3 0 0 0.70710678 0.70710678\n\n"
                                     "  # comment\n0.6 1 2 3 0 0 0 1\n");
  const Trajectory r = read_tum(f);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].t, 0.5);
  EXPECT_NEAR(r[0].T_world_body.so3().yaw(), M_PI / 2, 1e-8);  // 90 deg about z
  EXPECT_EQ(r[1].T_world_body.translation(), Vec3(1, 2, 3));
}

void expect_error(const std::string& text, std::size_t line, const std::string& what) {
  const auto f = testing::write_file(testing::temp_dir() / "b.tum", text);
  try {
    (void)read_tum(f);
    FAIL() << what;
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(e.reason().find(what), std::string::npos) << e.what();
  }
}

TEST(Tum, BadInput) {
  const std::string ok = "0 0 0 0 0 0 0 1\n";
  expect_error(ok + "1 0 0 0 0 0 1\n", 2, "expected 8 values");
  expect_error(ok + "1 0 0 zero 0 0 0 1\n", 2, "field 'z'");
  expect_error(ok + "1 0 0 0 0 0 0 inf\n", 2, "field 'qw'");
  expect_error(ok + "1 0 0 0 1 0 0 1\n", 2, "quaternion norm");
  expect_error(ok + "0 0 0 0 0 0 0 1\n", 2, "not after the previous stamp");
  EXPECT_THROW((void)read_tum(testing::temp_dir() / "none.tum"), InputError);
}

TEST(KittiPoses, RoundTripIsExactAndTimesAreAttached) {
  const auto dir = testing::temp_dir();
  const Trajectory tr = random_trajectory(100);
  write_kitti_poses(dir / "p.txt", tr);
  std::vector<double> times;
  for (const auto& s : tr) times.push_back(s.t);
  write_times(dir / "times.txt", times);
  const Trajectory r = read_kitti_trajectory(dir / "p.txt", read_times(dir / "times.txt"));
  ASSERT_EQ(r.size(), tr.size());
  for (std::size_t i = 0; i < tr.size(); ++i) {
    EXPECT_EQ(r[i].t, tr[i].t);
    EXPECT_EQ(r[i].T_world_body.translation(), tr[i].T_world_body.translation());
    EXPECT_LT((r[i].T_world_body.rotation() - tr[i].T_world_body.rotation()).cwiseAbs().maxCoeff(), 1e-15);
  }
  const Trajectory by_index = read_kitti_trajectory(dir / "p.txt", {}, 0.1);
  EXPECT_NEAR(by_index[7].t, 0.7, 1e-15);
  EXPECT_THROW((void)read_kitti_trajectory(dir / "p.txt", {0.0, 1.0}), InputError);
}

TEST(KittiPoses, HandWrittenAndBadLines) {
  const auto dir = testing::temp_dir();
  const auto f = testing::write_file(dir / "p.txt", "1 0 0 1.5 0 1 0 -2 0 0 1 0.25\n0 -1 0 0 1 0 0 0 0 0 1 0\n");
  const auto poses = read_kitti_poses(f);
  ASSERT_EQ(poses.size(), 2u);
  EXPECT_EQ(poses[0].translation(), Vec3(1.5, -2, 0.25));
  EXPECT_NEAR(poses[1].so3().yaw(), M_PI / 2, 1e-15);
  const auto bad_count = testing::write_file(dir / "c.txt", "1 0 0 1.5 0 1 0 -2 0 0 1\n");
  EXPECT_THROW((void)read_kitti_poses(bad_count), InputError);
  const auto not_rot = testing::write_file(dir / "r.txt", "1 0 0 0 0 1 0 0 0 0 1 0\n2 0 0 0 0 1 0 0 0 0 1 0\n");
  try {
    (void)read_kitti_poses(not_rot);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2u);
    EXPECT_NE(e.reason().find("not a rotation"), std::string::npos);
  }
  const auto word = testing::write_file(dir / "w.txt", "1 0 0 0 0 1 0 0 0 0 1 x\n");
  try {
    (void)read_kitti_poses(word);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(e.reason().find("field 'T(2,3)'"), std::string::npos) << e.what();
  }
  const auto times = testing::write_file(dir / "t.txt", "0\n0.1\n0.1\n");
  EXPECT_THROW((void)read_times(times), InputError);
}

}  // namespace
}  // namespace liotrack
