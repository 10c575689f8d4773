// OXTS packets: parsing (tracking and raw layouts), bad input, the devkit pose conversion
// against values worked out by hand, and the IMU/GNSS samples.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "liotrack/core/errors.hpp"
#include "liotrack/io/kitti_oxts.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

namespace fs = std::filesystem;

// Line 0 of training/oxts/0000.txt.
const char* kLine0 =
    "49.011212804408 8.4228850417969 112.83492279053 0.022447 1e-05 -1.2219096732051 -3.3256321640686 "
    "1.1384311814592 3.5147680214713 0.037625160413037 -0.03878884255623 -0.29437452763793 0.037166856911681 "
    "9.9957015129717 -0.30581030960531 -0.19635662515203 9.9942128010936 -0.017332142869546 0.024792163815438 "
    "0.14511808479348 -0.017498934149631 0.021393359392165 0.14563031426063 0.49229361157748 0.068883960397178 "
    "4 10 4 4 0";

OxtsPacket packet(double lat, double lon, double alt, double roll, double pitch, double yaw) {
  OxtsPacket p;
  p.lat = lat;
  p.lon = lon;
  p.alt = alt;
  p.roll = roll;
  p.pitch = pitch;
  p.yaw = yaw;
  return p;
}

TEST(Oxts, ParsesAllThirtyFieldsInOrder) {
  const auto f = testing::write_file(testing::temp_dir() / "o.txt", std::string(kLine0) + "\n" + kLine0 + "\n");
  const auto pk = read_oxts_tracking(f);
  ASSERT_EQ(pk.size(), 2u);
  const OxtsPacket& p = pk[0];
  EXPECT_EQ(p.lat, 49.011212804408);
  EXPECT_EQ(p.alt, 112.83492279053);
  EXPECT_EQ(p.pitch, 1e-05);
  EXPECT_EQ(p.vf, 3.5147680214713);
  EXPECT_EQ(p.ax, -0.29437452763793);
  EXPECT_EQ(p.az, 9.9957015129717);
  EXPECT_EQ(p.au, 9.9942128010936);
  EXPECT_EQ(p.wz, 0.14511808479348);
  EXPECT_EQ(p.wu, 0.14563031426063);
  EXPECT_EQ(p.vel_accuracy, 0.068883960397178);
  EXPECT_EQ(p.navstat, 4);
  EXPECT_EQ(p.numsats, 10);
  EXPECT_EQ(p.orimode, 0);
}

void expect_oxts_error(const std::string& line, const std::string& what) {
  const auto f = testing::write_file(testing::temp_dir() / "bad.txt", std::string(kLine0) + "\n" + line + "\n");
  try {
    (void)read_oxts_tracking(f);
    FAIL() << "no error: " << what;
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2u) << e.what();
    EXPECT_EQ(e.path(), f.string());
    EXPECT_NE(e.reason().find(what), std::string::npos) << e.what();
  }
}

TEST(Oxts, MalformedLinesNameLineAndField) {
  const std::string good = kLine0;
  expect_oxts_error(good.substr(0, good.rfind(' ')), "expected 30 OXTS values");
  expect_oxts_error(good + " 7", "found 31");
  std::string word = good;
  word.replace(word.find("112.83492279053"), 15, "abc");
  expect_oxts_error(word, "field 'alt': 'abc' is not a number");
  std::string nan = good;
  nan.replace(nan.find("-1.2219096732051"), 16, "nan");
  expect_oxts_error(nan, "field 'yaw'");
  std::string frac = good;
  frac.replace(frac.rfind(" 4 10"), 5, " 4.5 10");
  expect_oxts_error(frac, "field 'navstat': '4.5' is not an integer");
  EXPECT_THROW((void)read_oxts_tracking(testing::temp_dir() / "none.txt"), InputError);
}

TEST(Oxts, PosesByTheDevkitConversionByHand) {
  // Mercator scale s = cos(49 deg) = 0.656059029; R_e = 6378137 m.
  // 0.001 deg of longitude: s * R_e * 0.001 * pi / 180 = 0.656059029 * 111.319491 = 73.032157 m east.
  // 0.001 deg of latitude: s R_e (ln tan(pi (90 + 49.001) / 360) - ln tan(pi (90 + 49) / 360))
  //   = R_e d (1 + tan(49 deg) d / 2) with d = 1.745329e-5 rad (second-order Taylor term of
  //   ln tan(pi/4 + lat/2), whose derivative is 1 / cos(lat))
  //   = 111.319491 + 0.001118 = 111.320608 m north.
  std::vector<OxtsPacket> p{packet(49.0, 8.4, 100.0, 0, 0, 0), packet(49.0, 8.401, 101.5, 0, 0, 0),
                            packet(49.001, 8.4, 100.0, 0, 0, 0), packet(49.0, 8.4, 100.0, 0.1, 0.2, 0.3)};
  auto T = oxts_to_poses(p);
  ASSERT_EQ(T.size(), 4u);
  EXPECT_NEAR((T[0].matrix() - Mat4::Identity()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((T[1].translation() - Vec3(73.032157, 0, 1.5)).norm(), 0.0, 1e-6);
  EXPECT_NEAR((T[2].translation() - Vec3(0, 111.320608, 0)).norm(), 0.0, 1e-6);
  // R = Rz(yaw) Ry(pitch) Rx(roll): R(2,0) = -sin(pitch) = -0.198669, R(2,1) = cos(pitch) sin(roll)
  // = 0.980067 * 0.099833 = 0.097843, R(1,0) = sin(yaw) cos(pitch) = 0.295520 * 0.980067 = 0.289629.
  const Mat3 R = T[3].rotation();
  EXPECT_NEAR(R(2, 0), -0.198669, 1e-6);
  EXPECT_NEAR(R(2, 1), 0.097843, 1e-6);
  EXPECT_NEAR(R(1, 0), 0.289629, 1e-6);
  // World = the first IMU pose: if the car faces north at frame 0 (yaw = pi/2), a point 73.03 m
  // east is 73.03 m to its right (world -y), and a car heading east has turned by -pi/2.
  p[0].yaw = kPi / 2;
  p[1].yaw = 0.0;
  T = oxts_to_poses(p);
  EXPECT_NEAR((T[1].translation() - Vec3(0, -73.032157, 1.5)).norm(), 0.0, 1e-6);
  EXPECT_NEAR(T[1].so3().yaw(), -kPi / 2, 1e-12);
  EXPECT_NEAR((T[2].translation() - Vec3(111.320608, 0, 0)).norm(), 0.0, 1e-6);
}

TEST(Oxts, ImuSampleUsesTheBodyFrameFields) {
  const auto pk = read_oxts_tracking(testing::write_file(testing::temp_dir() / "o.txt", kLine0));
  const ImuSample s = oxts_imu_sample(pk[0], 2.5);
  EXPECT_EQ(s.t, 2.5);
  EXPECT_EQ(s.acc, Vec3(-0.29437452763793, 0.037166856911681, 9.9957015129717));   // ax ay az
  EXPECT_EQ(s.gyro, Vec3(-0.017332142869546, 0.024792163815438, 0.14511808479348));  // wx wy wz
  const GnssFix g = oxts_gnss_fix(pk[0], 2.5);
  EXPECT_EQ(g.latitude, 49.011212804408);
  EXPECT_EQ(g.longitude, 8.4228850417969);
  EXPECT_EQ(g.position_std, Vec3::Constant(0.49229361157748));
  ASSERT_TRUE(g.rpy);
  EXPECT_EQ(*g.rpy, Vec3(0.022447, 1e-05, -1.2219096732051));
  ASSERT_TRUE(g.velocity_enu);
  EXPECT_EQ(*g.velocity_enu, Vec3(1.1384311814592, -3.3256321640686, -0.03878884255623));  // ve vn vu
}

TEST(Oxts, WriteReadRoundTripIsExact) {
  const auto dir = testing::temp_dir();
  const auto pk = read_oxts_tracking(testing::write_file(dir / "o.txt", kLine0));
  write_oxts_tracking(dir / "w.txt", pk);
  const auto again = read_oxts_tracking(dir / "w.txt");
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(again[0].values(), pk[0].values());
  EXPECT_EQ(again[0].numsats, pk[0].numsats);
}

fs::path make_raw_drive(const fs::path& dir, const std::vector<std::string>& stamps, std::size_t files) {
  std::string ts;
  for (const auto& s : stamps) ts += s + "\n";
  testing::write_file(dir / "oxts" / "timestamps.txt", ts);
  for (std::size_t i = 0; i < files; ++i) {
    char name[32];
    std::snprintf(name, sizeof(name), "%010zu.txt", i);
    testing::write_file(dir / "oxts" / "data" / name, std::string(kLine0) + "\n");
  }
  return dir;
}

TEST(Oxts, RawLayoutWithTimestamps) {
  const auto d = make_raw_drive(testing::temp_dir(), {"2011-09-26 13:04:32.349659964", "2011-09-26 13:04:32.459792166",
                                                      "2011-09-26 13:04:32.559701953"}, 3);
  const OxtsSequence s = read_oxts_raw(d);
  ASSERT_EQ(s.packets.size(), 3u);
  ASSERT_EQ(s.t.size(), 3u);
  EXPECT_EQ(s.t[0], 0.0);
  EXPECT_NEAR(s.t[1], 0.110132202, 1e-12);
  EXPECT_NEAR(s.t[2], 0.210041989, 1e-12);
  EXPECT_EQ(s.packets[2].lat, 49.011212804408);
}

TEST(Oxts, RawLayoutBadInput) {
  {  // a packet file is missing
    const auto d = make_raw_drive(testing::temp_dir(), {"2011-09-26 13:04:32.1", "2011-09-26 13:04:32.2"}, 1);
    try {
      (void)read_oxts_raw(d);
      FAIL();
    } catch (const InputError& e) {
      EXPECT_NE(e.path().find("0000000001.txt"), std::string::npos) << e.what();
    }
  }
  {  // more packet files than stamps
    const auto d = make_raw_drive(testing::temp_dir(), {"2011-09-26 13:04:32.1"}, 2);
    EXPECT_THROW((void)read_oxts_raw(d), InputError);
  }
  {  // time going back
    const auto d = make_raw_drive(testing::temp_dir(), {"2011-09-26 13:04:32.2", "2011-09-26 13:04:32.1"}, 2);
    try {
      (void)read_oxts_raw(d);
      FAIL();
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), 2u);
      EXPECT_NE(e.reason().find("non-monotonic"), std::string::npos) << e.what();
    }
  }
}

TEST(OxtsReal, EveryFileParsesAndRawMatchesTracking) {
  LIOTRACK_REQUIRE_KITTI(kitti);
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(kitti / "training" / "oxts")) {
    const auto pk = read_oxts_tracking(e.path());
    EXPECT_GT(pk.size(), 100u) << e.path();
    // Body-frame vs level-frame fields: ay - al = g sin(roll), ax - af = -g sin(pitch), on average
    // over the sequence (docs/formats.md); g = 9.81 m/s^2.
    double dy = 0.0, py = 0.0, dx = 0.0, px = 0.0;
    for (const OxtsPacket& p : pk) {
      dy += p.ay - p.al;
      py += 9.81 * std::sin(p.roll);
      dx += p.ax - p.af;
      px += -9.81 * std::sin(p.pitch);
    }
    const double m = static_cast<double>(pk.size());
    EXPECT_NEAR(dy / m, py / m, 0.005) << e.path();
    EXPECT_NEAR(dx / m, px / m, 0.005) << e.path();
    n += pk.size();
  }
  EXPECT_GT(n, 1000u);
  const auto tracking = read_oxts_tracking(kitti / "training" / "oxts" / "0000.txt");
  const auto raw = read_oxts_raw(kitti / "raw" / "2011_09_26" / "2011_09_26_drive_0005_sync");
  ASSERT_EQ(raw.packets.size(), tracking.size());
  for (std::size_t i = 0; i < tracking.size(); ++i) EXPECT_EQ(raw.packets[i].values(), tracking[i].values()) << i;
  // Spacing 0.0998-0.1102 s (the data README).
  for (std::size_t i = 1; i < raw.t.size(); ++i) {
    EXPECT_GT(raw.t[i] - raw.t[i - 1], 0.099);
    EXPECT_LT(raw.t[i] - raw.t[i - 1], 0.111);
  }
  // Sequence 0000 covers about 69 m.
  const auto T = oxts_to_poses(tracking);
  double len = 0.0;
  for (std::size_t i = 1; i < T.size(); ++i) len += (T[i].translation() - T[i - 1].translation()).norm();
  EXPECT_NEAR(len, 69.0, 2.0);
}

}  // namespace
}  // namespace liotrack
