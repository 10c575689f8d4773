#include "liotrack/eval/reference_free.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace liotrack {
namespace {

Object3D at(int id, double x, double y = 0.0, Vec3 size = Vec3(4.0, 2.0, 1.5)) {
  Object3D o;
  o.id = id;
  o.cls = ObjectClass::Car;
  o.box.center = Vec3(x, y, 0.0);
  o.box.size = size;
  return o;
}

TEST(ReferenceFree, HandComputed) {
  // 6 frames. Track 1 moves 1 m a frame in frames 0-5, except that in frame 3 it is 2 m off to
  // the side (a jump). Track 2 exists in frames 0-1 and 4-5 (one resumption) at rest, with its
  // length 4 m in frames 0-1 and 4.4 m in frames 4-5. Detections: one per track and frame
  // present, each 0.3 m from its track, plus one stray detection in frame 2.
  std::vector<std::vector<Object3D>> tracks(6);
  std::vector<std::vector<Object3D>> dets(6);
  for (int f = 0; f < 6; ++f) {
    tracks[f].push_back(at(1, f, f == 3 ? 2.0 : 0.0));
    dets[f].push_back(at(-1, f + 0.3, f == 3 ? 2.0 : 0.0));
    if (f <= 1 || f >= 4) {
      const double l = f <= 1 ? 4.0 : 4.4;
      tracks[f].push_back(at(2, 50.0, 0.0, Vec3(l, 2.0, 1.5)));
      dets[f].push_back(at(-1, 50.3, 0.0));
    }
  }
  dets[2].push_back(at(-1, 100.0));
  const ReferenceFreeResult r = evaluate_reference_free(tracks, dets);
  // Average length: (6 + 4) / 2 = 5 frames. Fragmentation: (0 + 1) / 2 = 0.5.
  EXPECT_EQ(r.tracks, 2u);
  EXPECT_DOUBLE_EQ(r.average_track_length, 5.0);
  EXPECT_DOUBLE_EQ(r.fragmentation_rate, 0.5);
  // Matches: 10 of 11 detections (the stray one has no track within 1 m).
  EXPECT_EQ(r.detections, 11u);
  EXPECT_EQ(r.matched_detections, 10u);
  EXPECT_DOUBLE_EQ(r.match_ratio, 10.0 / 11.0);
  // Triplets: track 1 has f = 1..4 (4), track 2 none (its runs are 2 frames long). The residual
  // |c(f+1) - 2 c(f) + c(f-1)| is 2 m at f = 2 and 4, 4 m at f = 3, 0 at f = 1: 3 jumps of 4.
  EXPECT_EQ(r.triplets, 4u);
  EXPECT_EQ(r.jumps, 3u);
  EXPECT_DOUBLE_EQ(r.jump_rate, 0.75);
  // Size pairs: track 1 five pairs of 0 change; track 2 the pairs (0,1) and (4,5), also 0 (the
  // size change happens across the gap, which is no pair). Then make one pair change.
  EXPECT_EQ(r.size_pairs, 7u);
  EXPECT_DOUBLE_EQ(r.size_instability, 0.0);
  tracks[5][1].box.size.x() = 4.0;  // 4.4 -> 4.0 from frame 4 to 5
  const ReferenceFreeResult s = evaluate_reference_free(tracks, dets);
  EXPECT_NEAR(s.size_instability, (0.4 / Vec3(4.4, 2.0, 1.5).norm()) / 7.0, 1e-12);
}

TEST(ReferenceFree, EmptyAndBadInput) {
  const ReferenceFreeResult r = evaluate_reference_free({}, {});
  EXPECT_EQ(r.tracks, 0u);
  EXPECT_TRUE(std::isnan(r.average_track_length));
  EXPECT_TRUE(std::isnan(r.match_ratio));

  std::vector<std::vector<Object3D>> tracks(2);
  tracks[0] = {at(1, 0.0), at(1, 5.0)};
  EXPECT_THROW((void)evaluate_reference_free(tracks, {}), std::invalid_argument);
  tracks[0] = {at(1, std::nan(""))};
  EXPECT_THROW((void)evaluate_reference_free(tracks, {}), std::invalid_argument);
  tracks[0] = {at(1, 0.0)};
  std::vector<std::vector<Object3D>> dets(3);
  EXPECT_THROW((void)evaluate_reference_free(tracks, dets), std::invalid_argument);
  ReferenceFreeConfig bad;
  bad.jump_threshold = 0.0;
  EXPECT_THROW((void)evaluate_reference_free(tracks, {}, bad), ConfigError);
}

TEST(ReferenceFree, ClassFilter) {
  std::vector<std::vector<Object3D>> tracks(1);
  tracks[0] = {at(1, 0.0), at(2, 10.0)};
  tracks[0][1].cls = ObjectClass::Pedestrian;
  ReferenceFreeConfig c;
  c.classes = {"Pedestrian"};
  EXPECT_EQ(evaluate_reference_free(tracks, {}, c).tracks, 1u);
}

}  // namespace
}  // namespace liotrack
