// GNSS model: the world <-> WGS84 mapping through UTM, the attitude conventions, and the
// noise statistics.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "liotrack/sim/gnss_model.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {


SplineTrajectory still(const SE3& T) {
  SplineTrajectory::Sample s;
  s << T.translation(), T.so3().rpy();
  return SplineTrajectory(-1.0, 1.0, std::vector<SplineTrajectory::Sample>(40, s));
}

TEST(GnssModel, WorldOriginIsTheConfiguredFix) {
  GnssConfig c;
  const GnssModel g(c);
  const Vec3 lla = g.to_lla(Vec3::Zero());
  EXPECT_NEAR(lla.x(), c.origin_latitude, 1e-9);
  EXPECT_NEAR(lla.y(), c.origin_longitude, 1e-9);
  EXPECT_NEAR(lla.z(), c.origin_altitude, 1e-12);
  // 1 km along UTM grid north: about 1000 m / 111.2 km per degree of latitude at 49 deg
  // (meridian arc 111.25 km/deg), slightly turned by the meridian convergence.
  const Vec3 north = g.to_lla(Vec3(0, 1000, 5));
  EXPECT_NEAR(north.x() - c.origin_latitude, 1000.0 / 111250.0, 2e-5);
  EXPECT_NEAR(north.z(), c.origin_altitude + 5.0, 1e-12);
  // Round trip.
  const Vec3 p(1234.5, -987.25, 3.0);
  const Vec3 q = g.to_lla(p);
  EXPECT_NEAR((g.to_world(q.x(), q.y(), q.z()) - p).norm(), 0.0, 1e-6);
  // Karlsruhe (8.42 E) lies west of the zone-32 central meridian (9 E): gamma ~ dlon sin(lat)
  // = -0.44 deg.
  EXPECT_NEAR(g.convergence() / kDeg, (8.4235 - 9.0) * std::sin(49.011 * kDeg), 0.01);
}

TEST(GnssModel, AttitudeConventions) {
  GnssConfig c;
  const GnssModel enu(c);
  c.attitude_convention = AttitudeConvention::NedFrd;
  const GnssModel ned(c);
  // A body heading grid north (ENU yaw 90 deg) with roll 5 deg (left side up) and pitch 3 deg
  // (nose down, R = Rz Ry Rx):
  const SO3 R = SO3::from_rpy(5 * kDeg, 3 * kDeg, 90 * kDeg);
  const Vec3 a = enu.reported_rpy(R);
  EXPECT_NEAR(a.z(), 90 * kDeg - enu.convergence(), 1e-9);  // true-north referenced
  EXPECT_NEAR(a.x(), 5 * kDeg, 1e-9);
  const Vec3 b = ned.reported_rpy(R);
  // NED/FRD: heading clockwise from true north = grid bearing 0 + gamma; roll right side down
  // positive (the same physical roll: left side up), pitch nose up positive (FLU Ry > 0 is
  // nose down).
  EXPECT_NEAR(b.z(), ned.convergence(), 1e-9);
  EXPECT_NEAR(b.x(), 5 * kDeg, 1e-9);
  EXPECT_NEAR(b.y(), -3 * kDeg, 1e-9);
}

TEST(GnssModel, PositionNoiseMatchesTheConfig) {
  GnssConfig c;
  c.rate = 20.0;
  c.horizontal_noise = 0.4;
  c.vertical_noise = 0.8;
  c.yaw_noise = 1.0;
  const GnssModel g(c);
  const auto fixes = g.generate(still(SE3::from_translation(Vec3(10, 20, 1))), 0.0, 200.0, 3);
  ASSERT_EQ(fixes.size(), 4001u);
  double se = 0, sn = 0, su = 0, syaw = 0;
  for (const auto& f : fixes) {
    const Vec3 p = g.to_world(f.latitude, f.longitude, f.altitude);
    se += std::pow(p.x() - 10, 2);
    sn += std::pow(p.y() - 20, 2);
    su += std::pow(p.z() - 1, 2);
    syaw += std::pow(std::remainder(f.rpy->z() - (-g.convergence()), 2 * std::numbers::pi), 2);
  }
  const double n = static_cast<double>(fixes.size());
  // 4000 draws: sample std within ~2.2 % (2 sigma).
  EXPECT_NEAR(std::sqrt(se / n), 0.4, 0.012);
  EXPECT_NEAR(std::sqrt(sn / n), 0.4, 0.012);
  EXPECT_NEAR(std::sqrt(su / n), 0.8, 0.024);
  EXPECT_NEAR(std::sqrt(syaw / n), 1.0 * kDeg, 0.03 * kDeg);
}

TEST(GnssModel, AttitudeLagDelaysTheReportedRoll) {
  // A vessel rolling 4 deg at 5 s period; a 1 s first-order lag reports a smaller, delayed roll
  // (gain 1 / sqrt(1 + (w tau)^2) = 0.62 for w = 2 pi / 5, tau = 1 s).
  std::vector<SplineTrajectory::Sample> c(80, SplineTrajectory::Sample::Zero());
  SplineTrajectory traj(-1.0, 1.0, c);
  traj.add_wave(SplineTrajectory::Roll, {4 * kDeg, 5.0, 0.0});
  GnssConfig cfg;
  cfg.rate = 50.0;
  cfg.attitude_noise = cfg.yaw_noise = 0.0;
  cfg.attitude_lag = 1.0;
  const auto fixes = GnssModel(cfg).generate(traj, 0.0, 60.0, 1);
  double peak = 0.0;
  for (const auto& f : fixes) {
    if (f.t > 20.0) peak = std::max(peak, std::abs(f.rpy->x()));
  }
  const double w = 2 * std::numbers::pi / 5.0;
  // The discrete filter at 50 Hz matches the continuous gain to ~1 %.
  EXPECT_NEAR(peak / (4 * kDeg), 1.0 / std::sqrt(1.0 + w * w), 0.02);
}

}  // namespace
}  // namespace liotrack
