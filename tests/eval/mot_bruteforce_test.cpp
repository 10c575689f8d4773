// Random small sequences checked against brute force: the devkit's per-frame matching (most
// gated pairs first, then the largest total IoU) and IDF1's global id matching.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <map>
#include <random>
#include <set>

#include "liotrack/eval/clear_mot.hpp"
#include "liotrack/eval/hota.hpp"
#include "liotrack/geometry/overlap.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

Object3D box(int id, double x, double y) {
  Object3D o;
  o.id = id;
  o.cls = ObjectClass::Car;
  o.image_box = Box2{x, y, x + 40.0, y + 40.0};
  return o;
}

// Every partial matching of rows to columns: the best (count, IoU sum) lexicographically among
// pairs with IoU >= 0.5.
std::pair<int, double> best_matching(const std::vector<Object3D>& g, const std::vector<Object3D>& t) {
  std::pair<int, double> best{0, 0.0};
  std::vector<char> used(t.size(), 0);
  std::function<void(std::size_t, int, double)> rec = [&](std::size_t i, int n, double s) {
    if (i == g.size()) {
      if (n > best.first || (n == best.first && s > best.second + 1e-12)) best = {n, s};
      return;
    }
    rec(i + 1, n, s);  // row i unmatched
    for (std::size_t j = 0; j < t.size(); ++j) {
      if (used[j]) continue;
      const double v = iou_2d(*g[i].image_box, *t[j].image_box);
      if (v < 0.5) continue;
      used[j] = 1;
      rec(i + 1, n + 1, s + v);
      used[j] = 0;
    }
  };
  rec(0, 0, 0.0);
  return best;
}

TEST(MotBruteForce, DevkitMatchingAndIdentity) {
  auto& rng = testing::rng();
  std::uniform_real_distribution<double> jitter(-15.0, 15.0);
  std::uniform_int_distribution<int> coin(0, 3);
  MotConfig config;
  config.kitti.enabled = false;
  config.classes = {"Car"};
  for (int trial = 0; trial < 60; ++trial) {
    // Up to 4 objects on a crowded strip (boxes overlap each other), 8 frames, a tracker that
    // jitters, drops objects and relabels them at random.
    MotSequence seq(8);
    for (auto& f : seq) {
      for (int id = 0; id < 4; ++id) {
        if (coin(rng) == 0) continue;
        const Object3D g = box(id, 25.0 * id, 0.0);
        f.gt.push_back(g);
        if (coin(rng) == 0) continue;
        f.tracks.push_back(box(10 + coin(rng), g.image_box->x1 + jitter(rng), jitter(rng)));
      }
      // Keep track ids unique within the frame.
      std::set<int> seen;
      std::erase_if(f.tracks, [&](const Object3D& o) { return !seen.insert(o.id).second; });
    }
    const std::vector<MotSequence> seqs = {seq};
    const ClearMotResult c = evaluate_clear_mot(seqs, ObjectClass::Car, config);
    std::size_t tp = 0;
    double iou_sum = 0.0;
    std::size_t n_gt = 0;
    std::size_t n_tr = 0;
    for (const auto& f : seq) {
      const auto [n, s] = best_matching(f.gt, f.tracks);
      tp += static_cast<std::size_t>(n);
      iou_sum += s;
      n_gt += f.gt.size();
      n_tr += f.tracks.size();
    }
    ASSERT_EQ(c.tp, tp) << "trial " << trial;
    EXPECT_EQ(c.fn, n_gt - tp);
    EXPECT_EQ(c.fp, n_tr - tp);
    if (tp > 0) {
      EXPECT_NEAR(c.motp, iou_sum / static_cast<double>(tp), 1e-9);
    }

    // IDTP: the best one-to-one map of ground-truth ids to track ids, by enumeration.
    std::map<std::pair<int, int>, int> co;  // (gt id, track id) -> frames with IoU >= 0.5
    for (const auto& f : seq) {
      for (const auto& g : f.gt) {
        for (const auto& t : f.tracks) {
          if (iou_2d(*g.image_box, *t.image_box) >= 0.5) ++co[{g.id, t.id}];
        }
      }
    }
    int best = 0;
    std::vector<int> tracks = {-1, -1, -1, -1, 10, 11, 12, 13};  // -1: unmatched
    std::sort(tracks.begin(), tracks.end());
    do {  // the first 4 entries are the tracks of gt ids 0..3
      int sum = 0;
      for (int g = 0; g < 4; ++g) {
        const int t = tracks[static_cast<std::size_t>(g)];
        if (t >= 0) sum += co.contains({g, t}) ? co[{g, t}] : 0;
      }
      best = std::max(best, sum);
    } while (std::next_permutation(tracks.begin(), tracks.end()));
    const TrackEvalResult te = evaluate_trackeval(seqs, ObjectClass::Car, config);
    EXPECT_EQ(te.identity.idtp, static_cast<std::size_t>(best)) << "trial " << trial;
    EXPECT_EQ(te.identity.idtp + te.identity.idfn, n_gt);
    EXPECT_EQ(te.identity.idtp + te.identity.idfp, n_tr);
  }
}

}  // namespace
}  // namespace liotrack
