// The MOT metrics on the real KITTI tracking labels of sequence 0000 (shared data): the labels
// used as tracker output score 100 %, and a swap of two track ids in the middle gives exactly
// two ID switches.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "liotrack/eval/mot_metrics.hpp"
#include "liotrack/io/kitti_calib.hpp"
#include "liotrack/io/kitti_label.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

constexpr std::size_t kFrames = 154;  // sequence 0000

// Ground truth of sequence 0000 with 3D boxes in the LiDAR frame (io's conversion).
MotSequence load_sequence(const std::filesystem::path& dir) {
  const auto labels = read_kitti_labels(dir / "training/label_02/0000.txt");
  const Calibration calib = to_calibration(read_kitti_calib(dir / "training/calib/0000.txt"));
  const auto by_frame = kitti_labels_by_frame(labels, *calib.camera, kFrames);
  MotSequence seq(kFrames);
  for (std::size_t f = 0; f < kFrames; ++f) {
    seq[f].gt = by_frame[f];
    for (const Object3D& o : by_frame[f]) {
      if (o.cls != ObjectClass::DontCare) seq[f].tracks.push_back(o);
    }
  }
  return seq;
}

bool counted_car(const Object3D& o) { return o.cls == ObjectClass::Car && o.occlusion <= 2 && o.truncation <= 0.0; }

TEST(KittiMot, LabelsAsTrackerScoreFullMarks) {
  LIOTRACK_REQUIRE_KITTI(dir);
  const MotSequence seq = load_sequence(dir);
  const std::vector<MotSequence> seqs = {seq};
  // Label counts of 0000 (see the file): Car 243, Van 292, Pedestrian 22, Cyclist 154.
  std::size_t cars = 0, vans = 0, counted = 0;
  for (const auto& f : seq) {
    for (const auto& o : f.gt) {
      cars += o.cls == ObjectClass::Car;
      vans += o.cls == ObjectClass::Van;
      counted += counted_car(o);
    }
  }
  ASSERT_EQ(cars, 243u);
  ASSERT_EQ(vans, 292u);

  for (const MotConfig& base : {MotConfig::kitti_2d(), MotConfig::kitti_3d()}) {
    const MotResult r = evaluate_mot(seqs, base);
    ASSERT_EQ(r.classes.size(), 3u);
    for (const ClassMotResult& c : r.classes) {
      SCOPED_TRACE(std::string(to_string(c.cls)) + (base.similarity == MotSimilarity::Iou3d ? " 3D" : " 2D"));
      EXPECT_DOUBLE_EQ(c.clear.mota, 1.0);
      EXPECT_NEAR(c.clear.motp, 1.0, 1e-9);
      EXPECT_EQ(c.clear.id_switches, 0u);
      EXPECT_EQ(c.clear.fragmentations, 0u);
      EXPECT_EQ(c.clear.fp + c.clear.fn, 0u);
      EXPECT_NEAR(c.trackeval.hota.hota, 1.0, 1e-9);
      EXPECT_NEAR(c.trackeval.hota.loca, 1.0, 1e-9);
      EXPECT_DOUBLE_EQ(c.trackeval.identity.idf1, 1.0);
      EXPECT_DOUBLE_EQ(c.trackeval.clear.mota, 1.0);
      ASSERT_TRUE(c.amota.has_value());
      if (c.cls != ObjectClass::Pedestrian) {
        EXPECT_DOUBLE_EQ(c.amota->samota, 1.0);
        EXPECT_DOUBLE_EQ(c.amota->amota, 1.0);
      } else {
        // 22 matched pedestrians reach only 21 of the 40 recall targets (AB3DMOT's rule).
        EXPECT_EQ(c.amota->curve.size(), 21u);
        EXPECT_NEAR(c.amota->samota, 21.0 / 40.0, 1e-12);
      }
      if (c.cls == ObjectClass::Car) {
        EXPECT_EQ(c.clear.tp, cars + vans);  // the devkit counts ignored matches as tp
        EXPECT_EQ(c.clear.gt_objects, counted);
        EXPECT_EQ(c.trackeval.gt_dets, counted);
      }
    }
  }
}

TEST(KittiMot, SwappedIdsInTheMiddleGiveExactlyTwoSwitches) {
  LIOTRACK_REQUIRE_KITTI(dir);
  MotSequence seq = load_sequence(dir);
  // Two cars counted (not occluded > 2, not truncated) in frames k-1 and k and present at k+1.
  const std::size_t k = 135;
  const auto counted_ids = [&](std::size_t f) {
    std::set<int> ids;
    for (const auto& o : seq[f].gt) {
      if (counted_car(o)) ids.insert(o.id);
    }
    return ids;
  };
  std::set<int> present_next;
  for (const auto& o : seq[k + 1].gt) present_next.insert(o.id);
  std::vector<int> both;
  for (const int id : counted_ids(k - 1)) {
    if (counted_ids(k).contains(id) && present_next.contains(id)) both.push_back(id);
  }
  ASSERT_GE(both.size(), 2u);
  const int a = both[0];
  const int b = both[1];
  for (std::size_t f = k; f < kFrames; ++f) {
    for (auto& t : seq[f].tracks) {
      if (t.id == a) {
        t.id = b;
      } else if (t.id == b) {
        t.id = a;
      }
    }
  }
  // Counted frames of the two cars before and from k (TrackEval keeps exactly these).
  std::map<int, std::pair<double, double>> n;  // id -> (before k, from k)
  std::size_t counted = 0;
  for (std::size_t f = 0; f < kFrames; ++f) {
    for (const auto& o : seq[f].gt) {
      if (!counted_car(o)) continue;
      ++counted;
      if (o.id == a || o.id == b) (f < k ? n[o.id].first : n[o.id].second) += 1.0;
    }
  }
  MotConfig config = MotConfig::kitti_2d();
  config.classes = {"Car"};
  config.amota = false;
  const ClassMotResult r = evaluate_mot(std::vector<MotSequence>{seq}, config).classes[0];
  EXPECT_EQ(r.clear.id_switches, 2u);
  EXPECT_EQ(r.clear.fragmentations, 2u);  // the devkit counts each switch as a fragment too
  EXPECT_EQ(r.clear.gt_objects, counted);
  EXPECT_NEAR(r.clear.mota, 1.0 - 2.0 / static_cast<double>(counted), 1e-12);
  EXPECT_EQ(r.trackeval.clear.id_switches, 2u);
  EXPECT_EQ(r.trackeval.clear.fragmentations, 0u);
  // IDF1: every other car keeps its id; the two cars are matched either to their own ids
  // (their frames before k) or to the swapped ones (frames from k), whichever covers more.
  const double keep = n[a].first + n[b].first;
  const double swap = n[a].second + n[b].second;
  const double idtp = static_cast<double>(counted) - (keep + swap) + std::max(keep, swap);
  EXPECT_NEAR(r.trackeval.identity.idf1, idtp / static_cast<double>(counted), 1e-12);
  EXPECT_LT(r.trackeval.hota.assa, 1.0);
  EXPECT_DOUBLE_EQ(r.trackeval.hota.deta, 1.0);
}

}  // namespace
}  // namespace liotrack
