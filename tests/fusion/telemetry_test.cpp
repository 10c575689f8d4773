#include "liotrack/fusion/telemetry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "testing/testing.hpp"

namespace liotrack {
namespace {


// UTM by the Krueger series to third order in n (the textbook formulas, written independently
// of GeographicLib; sub-millimetre inside a zone).
Vec2 utm_krueger(double lat_deg, double lon_deg, int zone) {
  const double a = 6378137.0;
  const double f = 1.0 / 298.257223563;
  const double n = f / (2.0 - f);
  const double A = a / (1.0 + n) * (1.0 + n * n / 4.0 + n * n * n * n / 64.0);
  const double alpha[3] = {n / 2.0 - 2.0 * n * n / 3.0 + 5.0 * n * n * n / 16.0,
                           13.0 * n * n / 48.0 - 3.0 * n * n * n / 5.0, 61.0 * n * n * n / 240.0};
  const double phi = lat_deg * kDeg;
  const double dlam = (lon_deg - (6.0 * zone - 183.0)) * kDeg;
  const double c = 2.0 * std::sqrt(n) / (1.0 + n);
  const double t = std::sinh(std::atanh(std::sin(phi)) - c * std::atanh(c * std::sin(phi)));
  const double xi = std::atan(t / std::cos(dlam));
  const double eta = std::atanh(std::sin(dlam) / std::sqrt(1.0 + t * t));
  double E = eta;
  double N = xi;
  for (int j = 1; j <= 3; ++j) {
    E += alpha[j - 1] * std::cos(2 * j * xi) * std::sinh(2 * j * eta);
    N += alpha[j - 1] * std::sin(2 * j * xi) * std::cosh(2 * j * eta);
  }
  const double k0 = 0.9996;
  return {500000.0 + k0 * A * E, k0 * A * N};
}

GnssFix fix_at(double t, double lat, double lon, double alt, Vec3 rpy,
               AttitudeConvention conv = AttitudeConvention::NedFrd) {
  GnssFix f;
  f.t = t;
  f.latitude = lat;
  f.longitude = lon;
  f.altitude = alt;
  f.rpy = rpy;
  f.attitude_convention = conv;
  return f;
}

TEST(Telemetry, UtmOfTheGeographicLibDocumentationPoint) {
  // GeoConvert(1): "33.3 44.4" is "38n 444140.54 3684706.36".
  const UtmPoint p = to_utm(33.3, 44.4);
  EXPECT_EQ(p.zone, 38);
  EXPECT_TRUE(p.north);
  EXPECT_NEAR(p.easting, 444140.54, 0.01);
  EXPECT_NEAR(p.northing, 3684706.36, 0.01);
}

TEST(Telemetry, UtmAgreesWithAnIndependentKruegerSeries) {
  // The first OXTS fix of KITTI sequence 0000 (Karlsruhe, zone 32) and a few others.
  const std::vector<std::pair<double, double>> ll = {
      {49.011212804408, 8.4228850417969}, {33.3, 44.4}, {-33.9, 18.4}, {60.1, 24.9}};
  for (const auto& [lat, lon] : ll) {
    const UtmPoint p = to_utm(lat, lon);
    const Vec2 ref = utm_krueger(lat, lon, p.zone);
    EXPECT_NEAR(p.easting, ref.x(), 1e-3) << lat << " " << lon;
    EXPECT_NEAR(p.northing - (p.north ? 0.0 : 10000000.0), ref.y(), 1e-3) << lat << " " << lon;
  }
  EXPECT_THROW((void)to_utm(std::numeric_limits<double>::quiet_NaN(), 8.0), std::invalid_argument);
}

TEST(Telemetry, NedIsTheUtmDifferenceWithSwappedAxesAndInvertedZ) {
  TelemetryConfig cfg;
  cfg.grid_yaw = false;
  TelemetryProjector proj(cfg);
  const double lat0 = 49.011212804408;
  const double lon0 = 8.4228850417969;
  const auto T0 = proj.T_ned_vessel(fix_at(0.0, lat0, lon0, 112.8, Vec3::Zero()));
  ASSERT_TRUE(T0);
  EXPECT_LT(T0->translation().norm(), 1e-9);  // the first fix is the origin
  const double lat1 = lat0 + 0.0005;
  const double lon1 = lon0 + 0.001;
  const auto T1 = proj.T_ned_vessel(fix_at(1.0, lat1, lon1, 114.8, Vec3::Zero()));
  ASSERT_TRUE(T1);
  const Vec2 u0 = utm_krueger(lat0, lon0, 32);
  const Vec2 u1 = utm_krueger(lat1, lon1, 32);
  EXPECT_NEAR(T1->translation().x(), u1.y() - u0.y(), 1e-3);  // north = northing difference
  EXPECT_NEAR(T1->translation().y(), u1.x() - u0.x(), 1e-3);  // east = easting difference
  EXPECT_NEAR(T1->translation().z(), -2.0, 1e-9);             // 2 m higher = 2 m up = d -2
  // By hand, at the mean latitude 49.0115 deg: a degree of latitude is
  // 111132.954 - 559.822 cos(2 lat) + 1.175 cos(4 lat) = 111209.96 m and one of longitude
  // 111412.84 cos(lat) - 93.5 cos(3 lat) + 0.118 cos(5 lat) = 73155.0 m (WGS84 series), so the
  // step is 55.605 m north and 73.155 m east on the ground. UTM scales it by
  // k = 0.9996 (1 + (dlam cos(lat))^2 / 2) = 0.99962 at dlam = -0.577 deg from zone 32's
  // meridian and turns it by the convergence g = dlam sin(lat) = -0.4357 deg:
  // north = k (55.605 cos g + 73.155 sin g) = 55.026 m, east = k (73.155 cos g - 55.605 sin g)
  // = 73.548 m.
  EXPECT_NEAR(T1->translation().x(), 55.026, 0.01);
  EXPECT_NEAR(T1->translation().y(), 73.548, 0.01);
}

TEST(Telemetry, AttitudeConventionsAndTheSeedLidarAxes) {
  TelemetryConfig cfg;
  cfg.grid_yaw = false;
  TelemetryProjector proj(cfg);
  // NED/FRD yaw +90 deg: heading east; the vessel's forward axis is NED east.
  const auto Tn = proj.T_ned_vessel(fix_at(0.0, 45.0, 9.0, 0.0, Vec3(0, 0, kPi / 2)));
  ASSERT_TRUE(Tn);
  EXPECT_TRUE((Tn->so3() * Vec3::UnitX()).isApprox(Vec3(0, 1, 0), 1e-12));
  EXPECT_TRUE((Tn->so3() * Vec3::UnitY()).isApprox(Vec3(-1, 0, 0), 1e-12));  // right = south
  // ENU/FLU yaw 0 (KITTI OXTS: facing east): forward = NED east, right = south, down = down.
  const auto Te = proj.T_ned_vessel(fix_at(1.0, 45.0, 9.0, 0.0, Vec3::Zero(), AttitudeConvention::EnuFlu));
  ASSERT_TRUE(Te);
  EXPECT_TRUE(Te->so3().matrix().isApprox(Tn->so3().matrix(), 1e-12));
  // ENU/FLU roll +10 deg (left side up, right side down) is NED/FRD roll +10 deg (right down).
  const auto Tr = proj.T_ned_vessel(fix_at(2.0, 45.0, 9.0, 0.0, Vec3(0.1745, 0, 0), AttitudeConvention::EnuFlu));
  ASSERT_TRUE(Tr);
  EXPECT_NEAR((Tr->so3() * Vec3::UnitY()).z(), std::sin(0.1745), 1e-12);
  // Seed axes: LiDAR x right, y forward, z up.
  const SO3 R = axes_rotation("RFU");
  EXPECT_TRUE((R * Vec3::UnitX()).isApprox(Vec3(0, 1, 0)));
  EXPECT_TRUE((R * Vec3::UnitY()).isApprox(Vec3(1, 0, 0)));
  EXPECT_TRUE((R * Vec3::UnitZ()).isApprox(Vec3(0, 0, -1)));
  // A LiDAR point 10 m ahead and 1 m up, on a vessel heading north at the origin.
  TelemetryProjector p2(cfg);
  ASSERT_TRUE(p2.add(fix_at(0.0, 45.0, 9.0, 0.0, Vec3::Zero())));
  const auto T = p2.T_ned_lidar_at(0.0);
  ASSERT_TRUE(T);
  EXPECT_TRUE((*T * Vec3(0, 10, 1)).isApprox(Vec3(10, 0, -1), 1e-12));
  EXPECT_THROW((void)axes_rotation("RFD"), ConfigError);  // left-handed
  EXPECT_THROW((void)axes_rotation("RFX"), ConfigError);
  EXPECT_THROW((void)axes_rotation("RF"), ConfigError);
}

TEST(Telemetry, GridYawMakesHeadingsAgreeWithUtmPositions) {
  // Off the central meridian the grid is turned by the convergence; a vessel heading true
  // north must point along the UTM displacement of a step due north.
  TelemetryProjector proj;  // grid_yaw = true
  const double lat = 49.0;
  const double lon = 6.2;  // 2.8 deg west of zone 32's meridian: convergence about -2.1 deg
  const auto T0 = proj.T_ned_vessel(fix_at(0.0, lat, lon, 0.0, Vec3::Zero()));
  const auto T1 = proj.T_ned_vessel(fix_at(1.0, lat + 0.001, lon, 0.0, Vec3::Zero()));
  ASSERT_TRUE(T0 && T1);
  const Vec3 d = T1->translation() - T0->translation();
  const double bearing_of_step = std::atan2(d.y(), d.x());
  EXPECT_NEAR(bearing_of_step, T0->so3().yaw(), 2e-5);
  EXPECT_NEAR(T0->so3().yaw(), 2.8 * std::sin(lat * kDeg) * kDeg, 0.002);  // -gamma, by hand
}

TEST(Telemetry, BadFixesGapsAndTimeOrder) {
  TelemetryConfig cfg;
  cfg.max_gap = 0.5;
  cfg.max_extrapolation = 0.15;
  TelemetryProjector proj(cfg);
  std::vector<std::string> warnings;
  const WarningSink sink = [&](const std::string& w) { warnings.push_back(w); };
  GnssFix nan_fix = fix_at(0.0, std::numeric_limits<double>::quiet_NaN(), 9.0, 0.0, Vec3::Zero());
  EXPECT_FALSE(proj.add(nan_fix, sink));
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("non-finite"), std::string::npos);
  GnssFix no_att = fix_at(0.0, 45.0, 9.0, 0.0, Vec3::Zero());
  no_att.rpy.reset();
  EXPECT_FALSE(proj.add(no_att, sink));
  EXPECT_NE(warnings.back().find("attitude"), std::string::npos);
  EXPECT_FALSE(proj.add(fix_at(0.0, 95.0, 9.0, 0.0, Vec3::Zero()), sink));  // latitude > 90
  EXPECT_FALSE(proj.origin());  // no valid fix yet: no origin
  // Valid fixes at 0, 0.1, 0.2 s, moving north; then a gap to 2.0 s.
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(proj.add(fix_at(0.1 * k, 45.0 + 1e-5 * k, 9.0, 0.0, Vec3::Zero()), sink));
  EXPECT_FALSE(proj.add(fix_at(0.1, 45.0, 9.0, 0.0, Vec3::Zero()), sink));  // not after the last
  EXPECT_NE(warnings.back().find("not after"), std::string::npos);
  EXPECT_TRUE(proj.add(fix_at(2.0, 45.0003, 9.0, 0.0, Vec3::Zero()), sink));
  const std::size_t before = warnings.size();
  const auto mid = proj.T_ned_vessel_at(0.15, sink);
  ASSERT_TRUE(mid);
  const auto a = proj.T_ned_vessel_at(0.1);
  const auto b = proj.T_ned_vessel_at(0.2);
  EXPECT_TRUE(mid->translation().isApprox(0.5 * (a->translation() + b->translation()), 1e-9))
      << mid->translation().transpose() << " | " << a->translation().transpose() << " | "
      << b->translation().transpose();
  EXPECT_EQ(warnings.size(), before);
  EXPECT_FALSE(proj.T_ned_vessel_at(1.0, sink));  // inside the 1.8 s gap
  EXPECT_NE(warnings.back().find("gap"), std::string::npos);
  EXPECT_TRUE(proj.T_ned_vessel_at(2.1, sink));   // 0.1 s after the last fix: held
  EXPECT_FALSE(proj.T_ned_vessel_at(2.5, sink));  // 0.5 s after: no pose
  EXPECT_FALSE(proj.T_ned_vessel_at(-1.0, sink));
}

TEST(Telemetry, ConfigErrorsNameTheField) {
  TelemetryConfig cfg;
  cfg.lidar_axes = "XYZ";
  try {
    TelemetryProjector p(cfg);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "lidar_axes");
  }
  cfg = {};
  cfg.origin_from_first_fix = false;
  cfg.origin_latitude = std::numeric_limits<double>::quiet_NaN();
  try {
    TelemetryProjector p(cfg);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "origin_latitude");
  }
}

TEST(AttitudeFilter, LowPassStepByHand) {
  AttitudeFilterConfig cfg;
  cfg.mode = AttitudeFilterMode::LowPass;
  cfg.tau = 0.4;
  AttitudeFilter f(cfg);
  (void)f.update(0.0, SO3::identity());
  // a = dt / (tau + dt) = 0.1 / 0.5 = 0.2 of a 10-degree roll step per sample.
  const SO3 R1 = f.update(0.1, SO3::rot_x(0.1745));
  EXPECT_NEAR(R1.rpy().x(), 0.2 * 0.1745, 1e-12);
  const SO3 R2 = f.update(0.2, SO3::rot_x(0.1745));
  EXPECT_NEAR(R2.rpy().x(), 0.1745 - 0.8 * 0.8 * 0.1745, 1e-12);
  // A sample after a gap > max_dt restarts at the measurement.
  EXPECT_NEAR(f.update(5.0, SO3::rot_x(0.3)).rpy().x(), 0.3, 1e-12);
}

TEST(AttitudeFilter, ComplementaryRemovesTelemetryNoiseOfWaveRoll) {
  // Wave roll 5 deg at 0.2 Hz; telemetry roll with 2 deg white noise at 10 Hz; exact gyro at
  // 100 Hz. The complementary filter (tau 1 s) must cut the RMS error at least in half.
  AttitudeFilterConfig cfg;
  cfg.mode = AttitudeFilterMode::Complementary;
  cfg.tau = 1.0;
  AttitudeFilter f(cfg);
  std::normal_distribution<double> noise(0.0, 2.0 * kDeg);
  const double A = 5.0 * kDeg;
  const double w = 2.0 * kPi * 0.2;
  double se_raw = 0.0;
  double se_filt = 0.0;
  int n = 0;
  for (int k = 0; k <= 600; ++k) {
    const double t = 0.1 * k;
    if (k > 0) {
      for (int j = 1; j <= 10; ++j) {
        const double tg = 0.1 * (k - 1) + 0.01 * j;
        // Mean rate over (tg - 0.01, tg]: the difference of the roll angle.
        const double rate = (A * std::sin(w * tg) - A * std::sin(w * (tg - 0.01))) / 0.01;
        f.add_gyro(tg, Vec3(rate, 0, 0));
      }
    }
    const double truth = A * std::sin(w * t);
    const double meas = truth + noise(testing::rng());
    const SO3 R = f.update(t, SO3::rot_x(meas));
    if (k >= 50) {  // after the start-up transient
      se_raw += (meas - truth) * (meas - truth);
      se_filt += (R.rpy().x() - truth) * (R.rpy().x() - truth);
      ++n;
    }
  }
  const double rms_raw = std::sqrt(se_raw / n);
  const double rms_filt = std::sqrt(se_filt / n);
  EXPECT_NEAR(rms_raw, 2.0 * kDeg, 0.3 * kDeg);
  EXPECT_LT(rms_filt, 0.5 * rms_raw);
}

}  // namespace
}  // namespace liotrack

namespace liotrack {
namespace {

// The constant-velocity filter of the fix positions: a vessel at 2.5 m/s due north-east with
// 0.5 m white noise on each fix (10 Hz, the simulated harbour's telemetry). After 5 s of
// settling the filtered positions must be well closer to the truth than the raw ones and carry
// no lag along the track (a constant velocity is the filter's own model).
TEST(Telemetry, PositionFilterReducesWhiteFixNoiseWithoutLag) {
  const double lat0 = 44.4056, lon0 = 8.926;
  const double m_per_deg_lat = 111132.0, m_per_deg_lon = 111320.0 * std::cos(lat0 * kDeg);
  std::normal_distribution<double> noise(0.0, 0.5);
  TelemetryConfig raw_cfg;  // one fixed origin for all three (a noisy first fix would shift it)
  raw_cfg.origin_from_first_fix = false;
  raw_cfg.origin_latitude = lat0;
  raw_cfg.origin_longitude = lon0;
  raw_cfg.position_sigma_acc = 0.0;  // raw fixes (the filter is on by default)
  TelemetryConfig kf_cfg = raw_cfg;
  kf_cfg.position_sigma_acc = 0.5;
  kf_cfg.position_sigma = 0.5;
  TelemetryProjector truth(raw_cfg), raw(raw_cfg), kf(kf_cfg);
  double raw_ss = 0.0, kf_ss = 0.0, along = 0.0;
  int n = 0;
  const Vec2 dir = Vec2(1.0, 1.0).normalized();  // (north, east)
  for (int k = 0; k <= 600; ++k) {
    const double t = 0.1 * k;
    const Vec2 ne = 2.5 * t * dir;
    const Vec2 e(noise(testing::rng()), noise(testing::rng()));
    const Vec3 rpy(0.0, 0.0, std::atan2(dir.y(), dir.x()));
    ASSERT_TRUE(truth.add(fix_at(t, lat0 + ne.x() / m_per_deg_lat, lon0 + ne.y() / m_per_deg_lon, 0.0, rpy)));
    const GnssFix noisy =
        fix_at(t, lat0 + (ne.x() + e.x()) / m_per_deg_lat, lon0 + (ne.y() + e.y()) / m_per_deg_lon, 0.0, rpy);
    ASSERT_TRUE(raw.add(noisy));
    ASSERT_TRUE(kf.add(noisy));
    if (t < 5.0) continue;
    const Vec2 p = truth.trajectory().poses().back().T_world_body.translation().head<2>();
    const Vec2 d_raw = raw.trajectory().poses().back().T_world_body.translation().head<2>() - p;
    const Vec2 d_kf = kf.trajectory().poses().back().T_world_body.translation().head<2>() - p;
    raw_ss += d_raw.squaredNorm();
    kf_ss += d_kf.squaredNorm();
    along += d_kf.dot(dir);
    ++n;
  }
  const double raw_rms = std::sqrt(raw_ss / n), kf_rms = std::sqrt(kf_ss / n);
  RecordProperty("raw_rms_m", std::to_string(raw_rms));
  RecordProperty("kf_rms_m", std::to_string(kf_rms));
  RecordProperty("along_m", std::to_string(along / n));
  EXPECT_NEAR(raw_rms, 0.5 * std::sqrt(2.0), 0.06);  // the noise itself: 0.71 m
  EXPECT_LT(kf_rms, 0.5 * raw_rms);                  // measured 0.29 m (raw 0.71 m)
  EXPECT_LT(std::abs(along / n), 0.1);               // measured 0.004 m
}

TEST(Telemetry, PositionFilterConfigIsChecked) {
  TelemetryConfig c;
  c.position_sigma_acc = -1.0;
  EXPECT_THROW(c.validate(), ConfigError);
  c.position_sigma_acc = 0.5;
  c.position_sigma = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(c.validate(), ConfigError);
}

}  // namespace
}  // namespace liotrack
