#include "liotrack/eval/trajectory_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "liotrack/eval/kitti_odometry.hpp"

namespace liotrack {
namespace {


// n poses along x, `spacing` m apart, 0.1 s apart, heading along x.
Trajectory line(std::size_t n, double spacing = 1.0, double t0 = 0.0) {
  Trajectory t;
  for (std::size_t i = 0; i < n; ++i) {
    t.push_back(t0 + 0.1 * static_cast<double>(i), SE3::from_translation({spacing * static_cast<double>(i), 0, 0}));
  }
  return t;
}

// A 10 m x 10 m square, 1 m steps, heading along the direction of travel (40 poses).
Trajectory square() {
  Trajectory t;
  const Vec3 corners[4] = {{0, 0, 0}, {10, 0, 0}, {10, 10, 0}, {0, 10, 0}};
  double time = 0.0;
  for (int side = 0; side < 4; ++side) {
    const Vec3 a = corners[side];
    const Vec3 b = corners[(side + 1) % 4];
    for (int k = 0; k < 10; ++k) {
      t.push_back(time, SE3::from_xyz_yaw(a + (b - a) * (k / 10.0), side * std::numbers::pi / 2));
      time += 0.1;
    }
  }
  return t;
}

Trajectory transformed(const Trajectory& in, const SE3& T, double scale = 1.0) {
  Trajectory out;
  for (const auto& p : in) out.push_back(p.t, T * SE3(p.T_world_body.so3(), scale * p.T_world_body.translation()));
  return out;
}

TEST(Association, NearestStampWithinTolerance) {
  const Trajectory ref = line(10);
  Trajectory est;
  // Stamps 0.004 s late, plus one pose far from any reference stamp.
  for (int i = 0; i < 5; ++i) est.push_back(0.1 * i + 0.004, SE3());
  est.push_back(0.75, SE3());
  const AssociatedPoses p = associate(ref, est);
  ASSERT_EQ(p.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_EQ(p.ref_index[k], k);
    EXPECT_EQ(p.est_index[k], k);
    EXPECT_DOUBLE_EQ(p.stamps[k], 0.1 * static_cast<double>(k));
  }
  EXPECT_EQ(p.unmatched_ref, 5u);
  EXPECT_EQ(p.unmatched_est, 1u);

  AssociationConfig offset;
  offset.time_offset = 10.0;  // shifts every estimate stamp out of reach
  EXPECT_THROW((void)associate(ref, est, offset), std::invalid_argument);
  AssociationConfig bad;
  bad.max_time_diff = -1.0;
  EXPECT_THROW((void)associate(ref, est, bad), ConfigError);
  EXPECT_THROW((void)associate(ref, Trajectory{}), std::invalid_argument);
}

TEST(Association, NonFinitePoseIsAnError) {
  const Trajectory ref = line(5);
  Trajectory est;
  for (int i = 0; i < 5; ++i) {
    est.push_back(0.1 * i, SE3::from_translation({i == 3 ? std::nan("") : 1.0 * i, 0, 0}));
  }
  try {
    (void)evaluate_ape(ref, est);
    FAIL() << "expected an exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("pose 3"), std::string::npos) << e.what();
  }
}

TEST(Ape, StraightLineWithKnownOffset) {
  const Trajectory ref = line(20);
  const Trajectory est = transformed(ref, SE3::from_translation({0.3, 0.4, 0.0}));
  const ApeResult r = evaluate_ape(ref, est);
  EXPECT_EQ(r.translation.count, 20u);
  EXPECT_NEAR(r.translation.rmse, 0.5, 1e-12);  // |(0.3, 0.4)| at every pose
  EXPECT_NEAR(r.translation.mean, 0.5, 1e-12);
  EXPECT_NEAR(r.translation.std, 0.0, 1e-12);
  EXPECT_NEAR(r.rotation.max, 0.0, 1e-9);

  ApeConfig aligned;
  aligned.alignment = Alignment::Origin;
  EXPECT_NEAR(evaluate_ape(ref, est, aligned).translation.max, 0.0, 1e-12);
}

TEST(Ape, RotatedSquareUnalignedAndAligned) {
  const Trajectory ref = square();
  // The estimate is the square turned by 30 deg about z around the origin and moved by (1, 2, 3).
  const SE3 T = SE3::from_xyz_yaw({1, 2, 3}, 30 * kDeg);
  const Trajectory est = transformed(ref, T);

  const ApeResult none = evaluate_ape(ref, est);
  // Hand-computed: pose p moves to R p + t, its error is |(R - I) p + t|; every heading is off by 30 deg.
  double sse = 0.0;
  for (const auto& p : ref) {
    const Vec3 x = p.T_world_body.translation();
    sse += (T.so3() * x + T.translation() - x).squaredNorm();
  }
  EXPECT_NEAR(none.translation.rmse, std::sqrt(sse / 40.0), 1e-9);
  EXPECT_NEAR(none.translation_errors[0], std::sqrt(1 + 4 + 9), 1e-9);  // the origin moves by t
  EXPECT_NEAR(none.rotation.mean, 30.0, 1e-9);
  EXPECT_NEAR(none.rotation.std, 0.0, 1e-9);

  for (const Alignment a : {Alignment::SE3, Alignment::Sim3, Alignment::Origin}) {
    ApeConfig c;
    c.alignment = a;
    const ApeResult r = evaluate_ape(ref, est, c);
    EXPECT_NEAR(r.translation.max, 0.0, 1e-9) << static_cast<int>(a);
    EXPECT_NEAR(r.rotation.max, 0.0, 1e-6) << static_cast<int>(a);
    EXPECT_NEAR(r.alignment.scale, 1.0, 1e-9);
  }
}

TEST(Ape, AlignmentOnANearlyStraightPathReportsTheRollAsUndetermined) {
  // The square: by symmetry var x = var y = 670 / 40 = 16.75 m^2 (sums by hand: 85 + 250 + 85 +
  // 250 about the mean 5) and cov xy = 0, so the extents are (sqrt 16.75, sqrt 16.75, 0).
  ApeConfig se3;
  se3.alignment = Alignment::SE3;
  const ApeResult sq = evaluate_ape(square(), square(), se3);
  EXPECT_NEAR(sq.alignment.reference_extent[0], std::sqrt(16.75), 1e-9);
  EXPECT_NEAR(sq.alignment.reference_extent[1], std::sqrt(16.75), 1e-9);
  EXPECT_NEAR(sq.alignment.reference_extent[2], 0.0, 1e-9);
  EXPECT_TRUE(sq.alignment.rotation_determined);
  // 40 m straight with +-2 cm of sideways wiggle (extents 11.5 m and 0.014 m): the fit's roll
  // about the path follows the estimate's 1 cm of noise, and the aligned rotation errors show
  // degrees that the estimate (whose headings are exact) does not have.
  Trajectory ref;
  Trajectory est;
  for (int i = 0; i < 40; ++i) {
    const double s = i % 2 == 0 ? 1.0 : -1.0;
    ref.push_back(0.1 * i, SE3::from_translation({1.0 * i, 0.02 * std::sin(i), 0.0}));
    est.push_back(0.1 * i, SE3::from_translation({1.0 * i, 0.02 * std::sin(i), 0.01 * s}));
  }
  const ApeResult r = evaluate_ape(ref, est, se3);
  EXPECT_FALSE(r.alignment.rotation_determined);
  EXPECT_NEAR(r.alignment.reference_extent[0], std::sqrt((40.0 * 40.0 - 1.0) / 12.0), 1e-3);
  EXPECT_LT(r.alignment.reference_extent[1], 0.02);
  EXPECT_GT(r.rotation.rmse, 1.0) << r.rotation.rmse;  // deg (1.26 here): the roll fitted to the noise
  ApeConfig none;
  none.alignment = Alignment::None;
  EXPECT_NEAR(evaluate_ape(ref, est, none).rotation.max, 0.0, 1e-12);
  EXPECT_TRUE(evaluate_ape(ref, est, none).alignment.rotation_determined);  // no fit, nothing to flag

  // A reference that stands still (a 2 cm circle; extents 0.014 / 0.014 m) with 1 cm of noise
  // in the estimate: round in shape, so only the residual test catches it.
  Trajectory still;
  Trajectory noisy;
  for (int i = 0; i < 40; ++i) {
    const double a = 2.0 * std::numbers::pi * i / 40.0;
    const Vec3 p(0.02 * std::cos(a), 0.02 * std::sin(a), 0.0);
    still.push_back(0.1 * i, SE3::from_translation(p));
    noisy.push_back(0.1 * i, SE3::from_translation(p + Vec3(0, 0, i % 2 == 0 ? 0.01 : -0.01)));
  }
  const ApeResult s = evaluate_ape(still, noisy, se3);
  EXPECT_NEAR(s.alignment.reference_extent[0], 0.02 / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(s.alignment.reference_extent[1], 0.02 / std::sqrt(2.0), 1e-9);
  EXPECT_FALSE(s.alignment.rotation_determined);
}

TEST(Ape, Sim3RecoversScale) {
  const Trajectory ref = square();
  const Trajectory est = transformed(ref, SE3::from_xyz_yaw({5, -1, 0}, -0.4), 0.5);  // half size
  ApeConfig se3;
  se3.alignment = Alignment::SE3;
  EXPECT_GT(evaluate_ape(ref, est, se3).translation.rmse, 1.0);  // a rigid fit cannot undo scale
  ApeConfig sim3;
  sim3.alignment = Alignment::Sim3;
  const ApeResult r = evaluate_ape(ref, est, sim3);
  EXPECT_NEAR(r.alignment.scale, 2.0, 1e-9);
  EXPECT_NEAR(r.translation.max, 0.0, 1e-9);
}

TEST(Ape, ConstantHeadingError) {
  const Trajectory ref = line(10);
  Trajectory est;
  for (const auto& p : ref) est.push_back(p.t, SE3(SO3::rot_z(2.0 * kDeg), p.T_world_body.translation()));
  const ApeResult r = evaluate_ape(ref, est);
  EXPECT_NEAR(r.rotation.rmse, 2.0, 1e-9);
  EXPECT_NEAR(r.rotation.min, 2.0, 1e-9);
  EXPECT_NEAR(r.translation.max, 0.0, 1e-12);
}

TEST(Rpe, SingleJump) {
  // 30 poses 1 m apart; from pose 12 on the estimate is 0.5 m further along y: one jump.
  const Trajectory ref = line(30);
  Trajectory est;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    const Vec3 p = ref[i].T_world_body.translation() + (i >= 12 ? Vec3(0, 0.5, 0) : Vec3::Zero());
    est.push_back(ref[i].t, SE3::from_translation(p));
  }
  const RpeResult r = evaluate_rpe(ref, est);  // delta 1 frame, all pairs
  ASSERT_EQ(r.pairs.size(), 29u);
  for (std::size_t k = 0; k < r.pairs.size(); ++k) {
    EXPECT_NEAR(r.translation_errors[k], r.pairs[k].second == 12 ? 0.5 : 0.0, 1e-12);
  }
  EXPECT_NEAR(r.translation.max, 0.5, 1e-12);
  EXPECT_NEAR(r.translation.mean, 0.5 / 29.0, 1e-12);
  EXPECT_NEAR(r.translation.rmse, std::sqrt(0.25 / 29.0), 1e-12);
  EXPECT_NEAR(r.translation.median, 0.0, 1e-12);
  EXPECT_NEAR(r.rotation.max, 0.0, 1e-9);

  RpeConfig d3;
  d3.delta = 3;  // pairs (9,12), (10,13), (11,14) straddle the jump
  const RpeResult r3 = evaluate_rpe(ref, est, d3);
  EXPECT_EQ(r3.pairs.size(), 27u);
  EXPECT_NEAR(r3.translation.sse, 3 * 0.25, 1e-12);

  RpeConfig consecutive = d3;
  consecutive.all_pairs = false;  // pairs (0,3), (3,6), ..., (24,27): only (9,12) straddles
  const RpeResult rc = evaluate_rpe(ref, est, consecutive);
  EXPECT_EQ(rc.pairs.size(), 9u);
  EXPECT_NEAR(rc.translation.sse, 0.25, 1e-12);
}

TEST(Rpe, MetersDelta) {
  // Poses 0.5 m apart over 20 m; delta 5 m of path is exactly 10 poses.
  const Trajectory ref = line(41, 0.5);
  Trajectory est;
  for (const auto& p : ref) est.push_back(p.t, SE3::from_translation(1.02 * p.T_world_body.translation()));
  RpeConfig c;
  c.delta = 5.0;
  c.delta_unit = DeltaUnit::Meters;
  const RpeResult r = evaluate_rpe(ref, est, c);
  // The estimate's path: 0.51 m a step; 5 m is nearest to 10 steps (5.1 m), within 10 %, for
  // i = 0 .. 30. From i = 31 the path left is 9 steps, 4.59 m, still within 10 % of 5 m.
  ASSERT_EQ(r.pairs.size(), 32u);
  for (std::size_t k = 0; k < 31; ++k) EXPECT_EQ(r.pairs[k].second, r.pairs[k].first + 10);
  EXPECT_EQ(r.pairs[31], (std::pair<std::size_t, std::size_t>{31, 40}));
  // 5.1 m estimated vs 5.0 m true, and 4.59 m vs 4.5 m for the last pair.
  EXPECT_NEAR(r.translation.mean, (31 * 0.1 + 0.09) / 32.0, 1e-9);

  c.pairs_from_reference = true;  // 4.5 m left from i = 31 is exactly the lower bound
  EXPECT_EQ(evaluate_rpe(ref, est, c).pairs.size(), 32u);
  c.rel_delta_tol = 0.001;  // 5.1 m is not within 5 mm of 5 m: no pair on the estimate
  c.pairs_from_reference = false;
  EXPECT_TRUE(evaluate_rpe(ref, est, c).pairs.empty());
  EXPECT_TRUE(evaluate_rpe(ref, est, c).translation.empty());

  RpeConfig consecutive;
  consecutive.delta = 5.0;
  consecutive.delta_unit = DeltaUnit::Meters;
  consecutive.all_pairs = false;
  consecutive.pairs_from_reference = true;
  // evo's loop: ids where the accumulated path reaches 5 m: 10, 20, 30, 40 -> 3 pairs.
  const RpeResult rc = evaluate_rpe(ref, est, consecutive);
  ASSERT_EQ(rc.pairs.size(), 3u);
  EXPECT_EQ(rc.pairs[0], (std::pair<std::size_t, std::size_t>{10, 20}));
}

TEST(Rpe, TooShortAndBadConfig) {
  const Trajectory ref = line(5);
  RpeConfig c;
  c.delta = 10;
  EXPECT_TRUE(evaluate_rpe(ref, ref, c).pairs.empty());
  c.delta = 1.5;  // frames must be whole
  EXPECT_THROW((void)evaluate_rpe(ref, ref, c), ConfigError);
  c.delta = 0.0;
  EXPECT_THROW((void)evaluate_rpe(ref, ref, c), ConfigError);
}

TEST(EndDrift, LinearDrift) {
  // 101 poses over 100 m; the estimate drifts 1 cm per metre sideways: 1 m at the end.
  const Trajectory ref = line(101);
  Trajectory est;
  for (const auto& p : ref) {
    const Vec3 x = p.T_world_body.translation();
    est.push_back(p.t, SE3::from_translation(x + Vec3(0, 0.01 * x.x(), 0)));
  }
  const EndDriftResult d = evaluate_end_drift(ref, est);
  EXPECT_NEAR(d.translation, 1.0, 1e-12);
  EXPECT_NEAR(d.path_length, 100.0, 1e-12);
  EXPECT_NEAR(d.percent, 1.0, 1e-12);
}

// KITTI odometry metric on a 1 km straight line with poses 1 m apart. A segment of length L
// starting at frame f ends at the first frame l with d(l) > d(f) + L, i.e. l = f + L + 1, so
// its true displacement is L + 1 m; there are floor((999 - L) / 10) + 1 starts per length.
struct KittiSetup {
  std::vector<double> lengths = {100, 200, 300, 400, 500, 600, 700, 800};
  std::size_t count(double L) const { return static_cast<std::size_t>(std::floor((999.0 - L) / 10.0)) + 1; }
};

TEST(KittiOdometry, ConstantScaleError) {
  const Trajectory ref = line(1001);
  const double eps = 0.01;  // the estimate measures every distance 1 % too long
  Trajectory est;
  for (const auto& p : ref) est.push_back(p.t, SE3::from_translation((1.0 + eps) * p.T_world_body.translation()));
  const KittiOdometryResult r = evaluate_kitti_odometry(ref, est);
  ASSERT_TRUE(r.has_segments());
  const KittiSetup s;
  // Per segment: |t(E)| / L = eps (L + 1) / L; rotation error 0.
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < s.lengths.size(); ++k) {
    const double L = s.lengths[k];
    EXPECT_EQ(r.per_length[k].count, s.count(L));
    EXPECT_NEAR(r.per_length[k].translation_percent, 100.0 * eps * (L + 1) / L, 1e-9);
    EXPECT_NEAR(r.per_length[k].rotation_deg_per_m, 0.0, 1e-12);
    sum += static_cast<double>(s.count(L)) * eps * (L + 1) / L;
    n += s.count(L);
  }
  EXPECT_EQ(r.segments.size(), n);
  EXPECT_NEAR(r.translation_percent, 100.0 * sum / static_cast<double>(n), 1e-9);
  EXPECT_NEAR(r.translation_percent, 1.0, 0.01);  // ~ the scale error itself
  EXPECT_NEAR(r.rotation_deg_per_m, 0.0, 1e-12);
}

TEST(KittiOdometry, YawRateError) {
  // The estimate turns kappa rad per metre travelled (a gyro bias); its positions follow the
  // turned heading (an arc of radius 1 / kappa), so the relative rotation error of a segment
  // is kappa (L + 1) and the rotation error kappa (L + 1) / L rad/m.
  const double kappa = 1e-4;
  const Trajectory ref = line(1001);
  Trajectory est;
  Vec3 p = Vec3::Zero();
  for (std::size_t i = 0; i < ref.size(); ++i) {
    const double s = static_cast<double>(i);
    if (i > 0) p += SO3::rot_z(kappa * (s - 0.5)) * Vec3::UnitX();  // midpoint heading of the step
    est.push_back(ref[i].t, SE3(SO3::rot_z(kappa * s), p));
  }
  const KittiOdometryResult r = evaluate_kitti_odometry(ref, est);
  const KittiSetup s;
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < s.lengths.size(); ++k) {
    const double L = s.lengths[k];
    EXPECT_NEAR(r.per_length[k].rotation_deg_per_m, kappa * (L + 1) / L * 180.0 / std::numbers::pi, 1e-9);
    sum += static_cast<double>(s.count(L)) * kappa * (L + 1) / L;
    n += s.count(L);
  }
  EXPECT_NEAR(r.rotation_deg_per_m, sum / static_cast<double>(n) * 180.0 / std::numbers::pi, 1e-9);
  // Translation: the chord of the arc vs the straight segment; |t(E)| ~ kappa (L+1)^2 / 2.
  EXPECT_NEAR(r.per_length[0].translation_percent, 100.0 * kappa * 101.0 * 101.0 / 2.0 / 100.0, 0.01);
}

TEST(KittiOdometry, ShortRunHasNoSegmentUnlessLengthsAreShort) {
  const Trajectory ref = line(51);  // 50 m
  const KittiOdometryResult none = evaluate_kitti_odometry(ref, ref);
  EXPECT_FALSE(none.has_segments());
  EXPECT_TRUE(std::isnan(none.translation_percent));
  EXPECT_EQ(none.per_length.size(), 8u);
  EXPECT_EQ(none.per_length[0].count, 0u);
  EXPECT_TRUE(std::isnan(none.per_length[0].translation_percent));

  KittiOdometryConfig c;
  c.lengths = {10, 20, 30, 40};
  const KittiOdometryResult r = evaluate_kitti_odometry(ref, ref, c);
  ASSERT_TRUE(r.has_segments());
  EXPECT_NEAR(r.translation_percent, 0.0, 1e-12);
  // L = 10: starts 0..30 (f + 11 <= 50); L = 40: start 0 only.
  EXPECT_EQ(r.per_length[0].count, 4u);
  EXPECT_EQ(r.per_length[3].count, 1u);
  c.step = 0;
  EXPECT_THROW((void)evaluate_kitti_odometry(ref, ref, c), ConfigError);
}

}  // namespace
}  // namespace liotrack
