#include "liotrack/eval/amota.hpp"

#include <gtest/gtest.h>

namespace liotrack {
namespace {

Object3D car(int id, double x, double score) {
  Object3D o;
  o.id = id;
  o.cls = ObjectClass::Car;
  o.score = score;
  o.image_box = Box2{x, 100.0, x + 50.0, 150.0};
  o.box.center = Vec3(x / 10.0, 0.0, 0.0);
  o.box.size = Vec3(4.0, 2.0, 1.5);
  return o;
}

TEST(Amota, HandComputedSweep) {
  // Two cars over 40 frames (80 ground-truth objects): car 0 tracked with score 0.9, car 1 with
  // score 0.3, and a false track with score 0.5 in every frame.
  //  - Matched scores: 40 x 0.9, 40 x 0.3. Recall targets k/40 for k = 1..20 are reached within
  //    the 0.9 scores, k = 21..40 need the 0.3 scores.
  //  - Threshold 0.9 keeps car 0 only: TP 40, FN 40, FP 0 -> MOTA 0.5, and
  //    sMOTA = min(1, max(0, 1 - (40 - (1 - r) 80) / (80 r))) = 1 for r <= 0.5.
  //  - Threshold 0.3 keeps every track: TP 80, FP 40 -> MOTA 0.5, sMOTA = 0.5 / r.
  //  sAMOTA = (20 + sum_{k=21}^{40} 0.5 / (k / 40)) / 40 = (20 + 20 (H_40 - H_20)) / 40,
  //  AMOTA = 0.5, AMOTP = 1.
  MotSequence seq(40);
  for (auto& f : seq) {
    f.gt = {car(0, 0.0, 1.0), car(1, 100.0, 1.0)};
    f.tracks = {car(10, 0.0, 0.9), car(11, 100.0, 0.3), car(12, 600.0, 0.5)};
  }
  double h = 0.0;
  for (int k = 21; k <= 40; ++k) h += 1.0 / k;
  MotConfig c = MotConfig::kitti_2d();
  const AmotaResult r = evaluate_amota(std::vector<MotSequence>{seq}, ObjectClass::Car, c);
  ASSERT_EQ(r.curve.size(), 40u);
  EXPECT_NEAR(r.curve[19].score_threshold, 0.9, 1e-12);  // a mean of 40 scores
  EXPECT_NEAR(r.curve[19].recall, 0.5, 1e-12);
  EXPECT_NEAR(r.curve[20].score_threshold, 0.3, 1e-12);
  EXPECT_NEAR(r.samota, (20.0 + 20.0 * h) / 40.0, 1e-9);
  EXPECT_NEAR(r.amota, 0.5, 1e-12);
  EXPECT_NEAR(r.amotp, 1.0, 1e-12);
}

TEST(Amota, TrackScoreIsTheMeanOverTheSequence) {
  // One car over 40 frames tracked by one track whose score alternates 0.2 / 0.8 (mean 0.5),
  // plus a false track of score 0.6: at threshold 0.5 the car's track is kept whole.
  MotSequence seq(40);
  for (std::size_t f = 0; f < seq.size(); ++f) {
    seq[f].gt = {car(0, 0.0, 1.0)};
    seq[f].tracks = {car(10, 0.0, f % 2 == 0 ? 0.2 : 0.8), car(12, 600.0, 0.6)};
  }
  const AmotaResult r = evaluate_amota(std::vector<MotSequence>{seq}, ObjectClass::Car, MotConfig::kitti_2d());
  ASSERT_FALSE(r.curve.empty());
  for (const auto& p : r.curve) {
    EXPECT_NEAR(p.score_threshold, 0.5, 1e-12);
    EXPECT_NEAR(p.mota, 0.0, 1e-12);  // TP 40, FP 40 (the 0.6 track is kept too)
  }
}

TEST(Amota, NoGroundTruth) {
  MotSequence seq(3);
  for (auto& f : seq) f.tracks = {car(1, 0.0, 1.0)};
  const AmotaResult r = evaluate_amota(std::vector<MotSequence>{seq}, ObjectClass::Car, MotConfig::kitti_2d());
  EXPECT_TRUE(r.curve.empty());
  EXPECT_DOUBLE_EQ(r.samota, 0.0);
  EXPECT_THROW((void)evaluate_amota(std::vector<MotSequence>{seq}, ObjectClass::Car, MotConfig::kitti_2d(), 0),
               std::invalid_argument);
}

}  // namespace
}  // namespace liotrack
