// Hand-built tracking cases whose metric values are worked out by hand in the comments, for the
// KITTI devkit's CLEAR MOT and for TrackEval's HOTA, identity and CLEAR.
#include "liotrack/eval/mot_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace liotrack {
namespace {

// A KITTI-like object: class, id, a 50 x 50 px image box with its left edge at x (and a 3D box
// at x / 10 m, so that 3D variants see the same layout).
Object3D obj(int id, double x, ObjectClass cls = ObjectClass::Car, int occlusion = 0,
             double truncation = 0.0, double h = 50.0) {
  Object3D o;
  o.id = id;
  o.cls = cls;
  o.image_box = Box2{x, 100.0, x + 50.0, 100.0 + h};
  o.box.center = Vec3(x / 10.0, 0.0, 0.0);
  o.box.size = Vec3(4.0, 2.0, 1.5);
  o.occlusion = occlusion;
  o.truncation = truncation;
  return o;
}

Object3D dontcare(double x1, double y1, double x2, double y2) {
  Object3D o;
  o.cls = ObjectClass::DontCare;
  o.image_box = Box2{x1, y1, x2, y2};
  return o;
}

MotConfig car_only() {
  MotConfig c;
  c.classes = {"Car"};
  c.amota = false;
  return c;
}

ClassMotResult eval_car(const MotSequence& seq, const MotConfig& config = car_only()) {
  const std::vector<MotSequence> seqs = {seq};
  return evaluate_mot(seqs, config).classes.at(0);
}

TEST(Mot, PerfectTrackerScoresOneEverywhere) {
  // Three cars over 20 frames, tracked exactly: 60 ground-truth objects, all matched.
  MotSequence seq(20);
  for (auto& f : seq) {
    for (int id = 0; id < 3; ++id) f.gt.push_back(obj(id, 100.0 * id));
    f.tracks = f.gt;
  }
  MotConfig config = car_only();
  config.amota = true;
  const ClassMotResult r = eval_car(seq, config);
  EXPECT_EQ(r.clear.tp, 60u);
  EXPECT_EQ(r.clear.fp + r.clear.fn + r.clear.id_switches + r.clear.fragmentations, 0u);
  EXPECT_DOUBLE_EQ(r.clear.mota, 1.0);
  EXPECT_DOUBLE_EQ(r.clear.motp, 1.0);
  EXPECT_DOUBLE_EQ(r.clear.modp, 1.0);
  EXPECT_DOUBLE_EQ(r.clear.mt_ratio, 1.0);
  EXPECT_DOUBLE_EQ(r.clear.precision, 1.0);
  EXPECT_DOUBLE_EQ(r.clear.recall, 1.0);
  EXPECT_DOUBLE_EQ(r.trackeval.hota.hota, 1.0);
  EXPECT_DOUBLE_EQ(r.trackeval.hota.deta, 1.0);
  EXPECT_DOUBLE_EQ(r.trackeval.hota.assa, 1.0);
  EXPECT_DOUBLE_EQ(r.trackeval.hota.loca, 1.0);
  EXPECT_DOUBLE_EQ(r.trackeval.identity.idf1, 1.0);
  EXPECT_DOUBLE_EQ(r.trackeval.clear.mota, 1.0);
  ASSERT_TRUE(r.amota.has_value());
  // 60 matched scores reach every recall target 1/40 .. 40/40: 40 points of sMOTA = MOTA = 1.
  EXPECT_EQ(r.amota->curve.size(), 40u);
  EXPECT_DOUBLE_EQ(r.amota->samota, 1.0);
  EXPECT_DOUBLE_EQ(r.amota->amota, 1.0);
  EXPECT_DOUBLE_EQ(r.amota->amotp, 1.0);
}

TEST(Mot, OneIdSwitch) {
  // One car over 6 frames, output as track 1 in frames 0-2 and as track 2 in frames 3-5.
  MotSequence seq(6);
  for (int f = 0; f < 6; ++f) {
    seq[f].gt = {obj(0, 0.0)};
    seq[f].tracks = {obj(f < 3 ? 1 : 2, 0.0)};
  }
  const ClassMotResult r = eval_car(seq);
  // Devkit: trajectory [1 1 1 2 2 2]: a switch at frame 3 (previous frame tracked), which is
  // also a fragmentation (the next frame is tracked). MOTA = 1 - 1/6.
  EXPECT_EQ(r.clear.id_switches, 1u);
  EXPECT_EQ(r.clear.fragmentations, 1u);
  EXPECT_EQ(r.clear.tp, 6u);
  EXPECT_NEAR(r.clear.mota, 1.0 - 1.0 / 6.0, 1e-12);
  EXPECT_EQ(r.clear.mostly_tracked, 1u);
  // TrackEval CLEAR: one switch, no gap so no fragmentation.
  EXPECT_EQ(r.trackeval.clear.id_switches, 1u);
  EXPECT_EQ(r.trackeval.clear.fragmentations, 0u);
  EXPECT_NEAR(r.trackeval.clear.mota, 5.0 / 6.0, 1e-12);
  // IDF1: the best id match covers 3 of 6 frames: IDTP 3, IDFN 3, IDFP 3 -> 3 / (3 + 3) = 0.5.
  EXPECT_EQ(r.trackeval.identity.idtp, 3u);
  EXPECT_NEAR(r.trackeval.identity.idf1, 0.5, 1e-12);
  // HOTA: every frame a true positive (DetA 1); each of the two track ids shares 3 of 6 + 3
  // frames: A(c) = 3 / (6 + 3 - 3) = 0.5 for every match, AssA = 0.5, HOTA = sqrt(0.5).
  // AssRe = 3/6 = 0.5 and AssPr = 3/3 = 1 for every match.
  const HotaResult& h = r.trackeval.hota;
  EXPECT_NEAR(h.deta, 1.0, 1e-12);
  EXPECT_NEAR(h.assa, 0.5, 1e-12);
  EXPECT_NEAR(h.hota, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(h.assre, 0.5, 1e-12);
  EXPECT_NEAR(h.asspr, 1.0, 1e-12);
}

TEST(Mot, MissesFalsePositivesAndAFragmentation) {
  // One car over 8 frames; track 1 follows it except in frames 3 and 4, where a false track 9
  // far away is output instead.
  MotSequence seq(8);
  for (int f = 0; f < 8; ++f) {
    seq[f].gt = {obj(0, 0.0)};
    if (f == 3 || f == 4) {
      seq[f].tracks = {obj(9, 600.0)};
    } else {
      seq[f].tracks = {obj(1, 0.0)};
    }
  }
  const ClassMotResult r = eval_car(seq);
  // Devkit: TP 6, FN 2, FP 2, no switch; trajectory [1 1 1 - - 1 1 1] resumes at frame 5 with
  // frame 6 tracked: one fragmentation. MOTA = 1 - (2 + 2) / 8 = 0.5; tracked 6/8 -> PT.
  EXPECT_EQ(r.clear.tp, 6u);
  EXPECT_EQ(r.clear.fn, 2u);
  EXPECT_EQ(r.clear.fp, 2u);
  EXPECT_EQ(r.clear.id_switches, 0u);
  EXPECT_EQ(r.clear.fragmentations, 1u);
  EXPECT_NEAR(r.clear.mota, 0.5, 1e-12);
  EXPECT_NEAR(r.clear.recall, 0.75, 1e-12);
  EXPECT_NEAR(r.clear.precision, 0.75, 1e-12);
  EXPECT_NEAR(r.clear.false_alarm_rate, 0.25, 1e-12);
  EXPECT_EQ(r.clear.partly_tracked, 1u);
  // TrackEval: the same counts; the gap is a fragmentation (tracked again after untracked).
  EXPECT_EQ(r.trackeval.clear.fragmentations, 1u);
  EXPECT_NEAR(r.trackeval.clear.mota, 0.5, 1e-12);
  // IDF1: IDTP 6 (gt with track 1), IDFN 2, IDFP 2 -> 6 / (6 + 2) = 0.75.
  EXPECT_NEAR(r.trackeval.identity.idf1, 0.75, 1e-12);
  // HOTA: TP 6, FN 2, FP 2 -> DetA = 6/10; A(c) = 6 / (8 + 6 - 6) = 0.75 -> AssA 0.75;
  // HOTA = sqrt(0.45). DetRe = DetPr = 0.75.
  const HotaResult& h = r.trackeval.hota;
  EXPECT_NEAR(h.deta, 0.6, 1e-12);
  EXPECT_NEAR(h.assa, 0.75, 1e-12);
  EXPECT_NEAR(h.hota, std::sqrt(0.45), 1e-12);
  EXPECT_NEAR(h.detre, 0.75, 1e-12);
  EXPECT_NEAR(h.detpr, 0.75, 1e-12);
}

TEST(Mot, SwitchAfterAGapDevkitVersusTrackEval) {
  // Track 1 in frames 0-2, nothing matching in frame 3 (a false track elsewhere), track 2 in
  // frames 4-6. The devkit counts a switch only when the previous frame was tracked: IDSW 0,
  // one fragmentation. TrackEval compares with the last matched track: IDSW 1, Frag 1.
  MotSequence seq(7);
  for (int f = 0; f < 7; ++f) {
    seq[f].gt = {obj(0, 0.0)};
    seq[f].tracks = {f == 3 ? obj(9, 600.0) : obj(f < 3 ? 1 : 2, 0.0)};
  }
  const ClassMotResult r = eval_car(seq);
  EXPECT_EQ(r.clear.id_switches, 0u);
  EXPECT_EQ(r.clear.fragmentations, 1u);
  EXPECT_NEAR(r.clear.mota, 1.0 - 2.0 / 7.0, 1e-12);  // FN 1, FP 1
  EXPECT_EQ(r.trackeval.clear.id_switches, 1u);
  EXPECT_EQ(r.trackeval.clear.fragmentations, 1u);
  EXPECT_NEAR(r.trackeval.clear.mota, (6.0 - 1.0 - 1.0) / 7.0, 1e-12);
}

TEST(Mot, PartialOverlapAndLocalisationThresholds) {
  // A 50 x 50 box against one shifted by d = 50 (1 - 0.62) / 1.62 px: IoU = (50 - d)/(50 + d)
  // = 0.62. Matches for alpha = 0.05 .. 0.60 (12 of 19), misses above: HOTA = 12/19; LocA is
  // 0.62 where matched and 1 (TrackEval's value without matches) elsewhere.
  const double d = 50.0 * (1.0 - 0.62) / 1.62;
  MotSequence seq(1);
  seq[0].gt = {obj(0, 0.0)};
  seq[0].tracks = {obj(5, d)};
  const ClassMotResult r = eval_car(seq);
  const HotaResult& h = r.trackeval.hota;
  EXPECT_NEAR(h.hota, 12.0 / 19.0, 1e-12);
  EXPECT_NEAR(h.loca, (12 * 0.62 + 7.0) / 19.0, 1e-9);
  EXPECT_EQ(h.per_alpha[11].tp, 1u);  // alpha 0.60
  EXPECT_EQ(h.per_alpha[12].tp, 0u);  // alpha 0.65
  EXPECT_EQ(h.per_alpha[12].fn, 1u);
  EXPECT_NEAR(r.clear.mota, 1.0, 1e-12);
  EXPECT_NEAR(r.clear.motp, 0.62, 1e-9);
}

TEST(Mot, KittiIgnoreRules) {
  // One frame with every KITTI rule:
  //  gt 0 car            + track 10 on it      -> TP
  //  gt 1 car, occ 3     + track 11 on it      -> ignored TP
  //  gt 2 car, trunc 1   (no track)            -> ignored FN
  //  gt 3 van            + track 12 (car) on it-> ignored TP (distractor ground truth)
  //  gt 4 car, occ 2     (no track)            -> FN (occlusion 2 is still counted)
  //  track 13, 20 px high                      -> ignored (<= 25 px)
  //  track 14, 80 % inside DontCare            -> ignored
  //  track 15, 30 % inside DontCare            -> FP
  //  track 16, a van                           -> ignored (distractor track)
  MotSequence seq(1);
  auto& f = seq[0];
  f.gt = {obj(0, 0), obj(1, 100, ObjectClass::Car, 3), obj(2, 200, ObjectClass::Car, 0, 1.0),
          obj(3, 300, ObjectClass::Van), obj(4, 400, ObjectClass::Car, 2),
          dontcare(600, 100, 640, 150), dontcare(800, 100, 815, 150)};
  f.tracks = {obj(10, 0), obj(11, 100), obj(12, 300), obj(13, 500, ObjectClass::Car, 0, 0.0, 20.0),
              obj(14, 590), obj(15, 800), obj(16, 1000, ObjectClass::Van)};
  // Track 14 covers x 590..640: 40 of 50 px inside [600, 640]; track 15: 15 of 50 inside.
  const ClassMotResult r = eval_car(seq);
  const ClearMotResult& c = r.clear;
  EXPECT_EQ(c.tp, 3u);
  EXPECT_EQ(c.ignored_tp, 2u);
  EXPECT_EQ(c.fn, 1u);
  EXPECT_EQ(c.ignored_fn, 1u);
  EXPECT_EQ(c.fp, 1u);
  EXPECT_EQ(c.ignored_tracks, 3u);
  EXPECT_EQ(c.gt_objects, 2u);
  EXPECT_NEAR(c.mota, 0.0, 1e-12);  // 1 - (1 + 1) / 2
  EXPECT_EQ(c.gt_trajectories, 5u);
  EXPECT_EQ(c.ignored_trajectories, 3u);  // ids 1, 2, 3 are ignored in every frame
  EXPECT_EQ(c.mostly_tracked, 1u);
  EXPECT_EQ(c.mostly_lost, 1u);
  EXPECT_NEAR(c.mt_ratio, 0.5, 1e-12);
  // TrackEval's preprocessing keeps gt 0 and 4 and tracks 10 and 15 (the van track is not even
  // loaded): TP 1, FN 1, FP 1.
  EXPECT_EQ(r.trackeval.gt_dets, 2u);
  EXPECT_EQ(r.trackeval.tracker_dets, 2u);
  EXPECT_EQ(r.trackeval.clear.tp, 1u);
  EXPECT_EQ(r.trackeval.clear.fn, 1u);
  EXPECT_EQ(r.trackeval.clear.fp, 1u);

  // Without the KITTI rules every car counts (van ground truth and van tracks drop out).
  MotConfig off = car_only();
  off.kitti.enabled = false;
  const ClassMotResult o = eval_car(seq, off);
  // Counted: gt 0, 1, 2, 4 (the van is not a car) and the car tracks 10-15. Tracks 10 and 11
  // match gt 0 and 1; 12 (on the van), 13, 14, 15 are false positives; gt 2 and 4 are missed.
  EXPECT_EQ(o.clear.tp, 2u);
  EXPECT_EQ(o.clear.fn, 2u);
  EXPECT_EQ(o.clear.fp, 4u);
}

TEST(Mot, VanTrackOnACarDevkitVersusTrackEval) {
  // The devkit loads van tracks for the car class; one matching a car is a true positive.
  // TrackEval loads only car tracks, so the car is missed.
  MotSequence seq(1);
  seq[0].gt = {obj(0, 0)};
  seq[0].tracks = {obj(7, 0, ObjectClass::Van)};
  const ClassMotResult r = eval_car(seq);
  EXPECT_EQ(r.clear.tp, 1u);
  EXPECT_EQ(r.clear.fn, 0u);
  EXPECT_EQ(r.trackeval.clear.tp, 0u);
  EXPECT_EQ(r.trackeval.clear.fn, 1u);
}

TEST(Mot, PedestrianDistractorAndCyclistClass) {
  MotSequence seq(1);
  seq[0].gt = {obj(0, 0, ObjectClass::PersonSitting), obj(1, 100, ObjectClass::Cyclist)};
  seq[0].tracks = {obj(5, 0, ObjectClass::Pedestrian), obj(6, 100, ObjectClass::Cyclist)};
  MotConfig c = car_only();
  c.classes = {"Pedestrian", "Cyclist"};
  const std::vector<MotSequence> seqs = {seq};
  const MotResult r = evaluate_mot(seqs, c);
  ASSERT_EQ(r.classes.size(), 2u);
  // Pedestrian: the only match is a person sitting: ignored, no ground truth counts.
  EXPECT_EQ(r.classes[0].clear.ignored_tp, 1u);
  EXPECT_EQ(r.classes[0].clear.gt_objects, 0u);
  EXPECT_TRUE(std::isnan(r.classes[0].clear.mota));
  EXPECT_EQ(r.classes[0].trackeval.tracker_dets, 0u);
  // Cyclist: a plain match.
  EXPECT_DOUBLE_EQ(r.classes[1].clear.mota, 1.0);
  EXPECT_DOUBLE_EQ(r.classes[1].trackeval.hota.hota, 1.0);
}

TEST(Mot, KittiTrackingPersonIsTrackEvalsDistractorAndNotLoadedByTheDevkit) {
  // KITTI's tracking labels spell a sitting person "Person". A pedestrian track on one, and a
  // pedestrian tracked exactly. TrackEval: Pedestrian's distractor, so the track matched to
  // it is removed (1 tracker detection left, HOTA 1). The devkit does not load "Person"
  // lines: the track on it is a false positive (MOTA (1 - 1) / 1 = 0).
  MotSequence seq(1);
  seq[0].gt = {obj(0, 0, ObjectClass::Person), obj(1, 100, ObjectClass::Pedestrian)};
  seq[0].tracks = {obj(5, 0, ObjectClass::Pedestrian), obj(6, 100, ObjectClass::Pedestrian)};
  MotConfig c = car_only();
  c.classes = {"Pedestrian"};
  const ClassMotResult r = eval_car(seq, c);
  EXPECT_EQ(r.trackeval.tracker_dets, 1u);
  EXPECT_EQ(r.trackeval.clear.fp, 0u);
  EXPECT_DOUBLE_EQ(r.trackeval.hota.hota, 1.0);
  EXPECT_EQ(r.clear.gt_objects, 1u);
  EXPECT_EQ(r.clear.tp, 1u);
  EXPECT_EQ(r.clear.fp, 1u);
  EXPECT_EQ(r.clear.ignored_tp, 0u);
  EXPECT_DOUBLE_EQ(r.clear.mota, 0.0);
  // Person_sitting is the devkit's distractor (and, our extension, TrackEval-side too): the
  // devkit ignores the match.
  seq[0].gt[0].cls = ObjectClass::PersonSitting;
  const ClassMotResult s = eval_car(seq, c);
  EXPECT_EQ(s.clear.fp, 0u);
  EXPECT_EQ(s.clear.ignored_tp, 1u);
  EXPECT_DOUBLE_EQ(s.clear.mota, 1.0);
  EXPECT_EQ(s.trackeval.tracker_dets, 1u);
}

TEST(Mot, SequencesAreCombined) {
  // Sequence A: the OneIdSwitch case (6 gt, 1 switch); sequence B: 4 perfectly tracked frames.
  MotSequence a(6);
  for (int f = 0; f < 6; ++f) {
    a[f].gt = {obj(0, 0.0)};
    a[f].tracks = {obj(f < 3 ? 1 : 2, 0.0)};
  }
  MotSequence b(4);
  for (auto& f : b) {
    f.gt = {obj(0, 0.0)};  // the same ids in another sequence are other objects
    f.tracks = {obj(1, 0.0)};
  }
  const std::vector<MotSequence> seqs = {a, b};
  const ClassMotResult r = evaluate_mot(seqs, car_only()).classes[0];
  EXPECT_EQ(r.clear.tp, 10u);
  EXPECT_EQ(r.clear.id_switches, 1u);
  EXPECT_EQ(r.clear.gt_trajectories, 2u);
  EXPECT_NEAR(r.clear.mota, 0.9, 1e-12);
  // IDTP: 3 in A + 4 in B = 7 of 10 -> IDF1 = 7 / 10.
  EXPECT_NEAR(r.trackeval.identity.idf1, 0.7, 1e-12);
  // HOTA: DetA 1; AssA = (6 * 0.5 + 4 * 1) / 10 = 0.7.
  EXPECT_NEAR(r.trackeval.hota.assa, 0.7, 1e-12);
}

TEST(Mot, BadInput) {
  MotSequence seq(1);
  seq[0].gt = {obj(0, 0)};
  seq[0].tracks = {obj(1, 0), obj(1, 100)};  // one id twice
  const std::vector<MotSequence> dup = {seq};
  EXPECT_THROW((void)evaluate_mot(dup, car_only()), std::invalid_argument);

  seq[0].tracks = {obj(1, 0)};
  seq[0].tracks[0].image_box.reset();  // 2D IoU without an image box
  const std::vector<MotSequence> nobox = {seq};
  EXPECT_THROW((void)evaluate_mot(nobox, car_only()), std::invalid_argument);

  seq[0].tracks = {obj(1, 0), obj(-1, 300)};  // a negative id: skipped with a warning
  const std::vector<MotSequence> neg = {seq};
  int warnings = 0;
  const MotResult r = evaluate_mot(neg, car_only(), [&](const std::string&) { ++warnings; });
  EXPECT_GE(warnings, 1);
  EXPECT_EQ(r.classes[0].clear.fp, 0u);

  seq[0].tracks = {obj(1, 0)};
  seq[0].tracks[0].score = std::nan("");
  const std::vector<MotSequence> nan_score = {seq};
  EXPECT_THROW((void)evaluate_mot(nan_score, car_only()), std::invalid_argument);

  MotConfig three_d = MotConfig::simulator();
  three_d.classes = {"Car"};
  seq[0].tracks = {obj(1, 0)};
  seq[0].tracks[0].box.center.x() = std::nan("");  // a non-finite 3D box
  const std::vector<MotSequence> nan_box = {seq};
  EXPECT_THROW((void)evaluate_mot(nan_box, three_d), std::invalid_argument);

  MotConfig bad = car_only();
  bad.classes = {"Spaceship"};
  EXPECT_THROW((void)evaluate_mot(neg, bad), ConfigError);
  bad = car_only();
  bad.match_threshold = 0.0;
  EXPECT_THROW((void)evaluate_mot(neg, bad), ConfigError);
}

TEST(Mot, ThreeDimensionalSimulatorConfig) {
  // No image boxes at all: 3D IoU without KITTI rules. Two cars, the second tracked by a box
  // moved 1 m along its length (4 m): 3D IoU = 3 / 5 = 0.6 >= 0.25.
  MotSequence seq(2);
  for (auto& f : seq) {
    Object3D a = obj(0, 0);
    Object3D b = obj(1, 200);
    a.image_box.reset();
    b.image_box.reset();
    f.gt = {a, b};
    Object3D tb = b;
    tb.id = 8;
    tb.box.center.x() += 1.0;
    Object3D ta = a;
    ta.id = 7;
    f.tracks = {ta, tb};
  }
  MotConfig c = MotConfig::simulator();
  c.classes = {"Car"};
  const ClassMotResult r = evaluate_mot(std::vector<MotSequence>{seq}, c).classes[0];
  EXPECT_DOUBLE_EQ(r.clear.mota, 1.0);
  EXPECT_NEAR(r.clear.motp, (1.0 + 0.6) / 2.0, 1e-9);
  ASSERT_TRUE(r.amota.has_value());
  // Only 4 matched scores: recall targets 1/40 .. reach at most 4 points (see amota.hpp).
  EXPECT_LE(r.amota->curve.size(), 4u);
  EXPECT_LT(r.amota->samota, 1.0);
}

}  // namespace
}  // namespace liotrack
