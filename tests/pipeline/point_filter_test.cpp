// LioOdometry's point filter hook (a compatible addition to odometry for the online corridor
// filter): called once a sweep with the range-filtered sweep, its removed points counted, a
// wrong flag count rejected.

#include <gtest/gtest.h>

#include <stdexcept>

#include "liotrack/odometry/lio_odometry.hpp"

namespace liotrack {
namespace {

// A closed room 20 x 14 x 4 m around the sensor: points on a 0.25 m grid on every face.
Frame room_frame(std::size_t index) {
  Frame f;
  f.index = index;
  f.stamp = 0.1 * static_cast<double>(index + 1);
  const Vec3 lo(-10.0, -7.0, -1.7);
  const Vec3 hi(10.0, 7.0, 2.3);
  for (int axis = 0; axis < 3; ++axis) {
    const int a = (axis + 1) % 3;
    const int b = (axis + 2) % 3;
    for (const double side : {lo[axis], hi[axis]}) {
      for (double u = lo[a]; u <= hi[a]; u += 0.25) {
        for (double v = lo[b]; v <= hi[b]; v += 0.25) {
          Vec3 p;
          p[axis] = side;
          p[a] = u;
          p[b] = v;
          f.cloud.points.push_back(p);
        }
      }
    }
  }
  return f;
}

TEST(LioOdometryPointFilter, RemovesTheFlaggedPointsBeforeRegistration) {
  OdometryConfig cfg = odometry_preset("default");
  cfg.mode = OdometryMode::LidarOnly;
  LioOdometry odom(cfg, Calibration{});
  std::size_t calls = 0;
  std::size_t expected_removed = 0;
  odom.set_point_filter([&](const PointCloud& sweep, double stamp, const SE3&) {
    ++calls;
    EXPECT_GT(stamp, 0.0);
    std::vector<std::uint8_t> keep(sweep.size(), 1);
    expected_removed = 0;
    for (std::size_t i = 0; i < sweep.size(); ++i) {
      if (sweep.points[i].x() > 9.0) {  // the +x wall
        keep[i] = 0;
        ++expected_removed;
      }
    }
    return keep;
  });
  for (std::size_t k = 0; k < 3; ++k) {
    const OdometryStep s = odom.process(room_frame(k));
    EXPECT_EQ(calls, k + 1);
    EXPECT_GT(expected_removed, 0u);
    EXPECT_EQ(s.num_filtered_points, expected_removed);
    // The room without one wall still pins the pose (it does not move).
    EXPECT_LT(s.T_world_lidar.translation().norm(), 0.05) << k;
  }
  // An empty vector keeps everything; a vector of another length is a logic error.
  odom.set_point_filter([](const PointCloud&, double, const SE3&) { return std::vector<std::uint8_t>{}; });
  EXPECT_EQ(odom.process(room_frame(3)).num_filtered_points, 0u);
  odom.set_point_filter([](const PointCloud&, double, const SE3&) { return std::vector<std::uint8_t>{1, 0}; });
  EXPECT_THROW((void)odom.process(room_frame(4)), std::logic_error);
}

}  // namespace
}  // namespace liotrack
