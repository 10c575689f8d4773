// A synthetic multi-object scene with known identities: crossing targets (one occluded while
// they cross), a stop-and-go car, a fast car, two parked cars one of which the detector
// persistently sees turned by 180 degrees, a pedestrian, a parked truck that is partly hidden
// for 1.5 s, false positives of the wrong shape next to the parked cars, and random misses. ID switches are counted directly against the
// truth (scene.hpp), for LIO-Track, its Table III ablations and AB3DMOT.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <map>
#include <numbers>
#include <set>
#include <string>

#include "liotrack/tracking/tracker.hpp"
#include "scene.hpp"

namespace liotrack {
namespace {

using testing::planar;
using testing::TruthObject;

constexpr double kDt = 0.1;
constexpr int kFrames = 200;

// Distance along the path of the stop-and-go car: 7 m/s, brakes at 3.5 m/s^2 from t = 5 s,
// stands from 7 s to 10 s, accelerates at 2 m/s^2 back to 7 m/s (t = 13.5 s).
double stop_and_go(double t) {
  if (t < 5.0) return 7.0 * t;
  const double s5 = 35.0;
  if (t < 7.0) return s5 + 7.0 * (t - 5.0) - 1.75 * (t - 5.0) * (t - 5.0);
  const double s7 = s5 + 7.0;
  if (t < 10.0) return s7;
  if (t < 13.5) return s7 + (t - 10.0) * (t - 10.0);
  return s7 + 12.25 + 7.0 * (t - 13.5);
}

std::vector<TruthObject> scene_objects() {
  std::vector<TruthObject> o;
  TruthObject a;  // eastbound along y = 0 at 8 m/s
  a.id = 0;
  a.pose = [](double t) -> std::optional<SE3> { return planar(-20.0 + 8.0 * t, 0.0, 0.0); };
  a.miss_probability = 0.1;
  a.occluded_frames = {73, 74, 75};  // hidden right when it crosses B
  o.push_back(a);
  TruthObject b;  // northbound along x = 40 at 6 m/s, crossing y = 0 at t = 6.9 s (A: 7.5 s)
  b.id = 1;
  b.pose = [](double t) -> std::optional<SE3> { return planar(40.0, 6.0 * (t - 6.9), kPi / 2); };
  b.miss_probability = 0.1;
  o.push_back(b);
  TruthObject c;  // stop-and-go, westbound along y = 7
  c.id = 2;
  c.pose = [](double t) -> std::optional<SE3> { return planar(70.0 - stop_and_go(t), 7.0, kPi); };
  c.miss_probability = 0.1;
  o.push_back(c);
  TruthObject d;  // fast: 25 m/s eastbound along y = -7, leaves after 8 s
  d.id = 3;
  d.pose = [](double t) -> std::optional<SE3> {
    if (t > 8.0) return std::nullopt;
    return planar(-100.0 + 25.0 * t, -7.0, 0.0);
  };
  d.miss_probability = 0.1;
  o.push_back(d);
  TruthObject e;  // parked, seen turned by pi in runs of 15 frames
  e.id = 4;
  e.pose = [](double) -> std::optional<SE3> { return planar(30.0, 12.0, 0.1); };
  e.miss_probability = 0.1;
  e.flipped = [](int k) { return (k / 15) % 2 == 1; };
  o.push_back(e);
  TruthObject f;  // parked behind it
  f.id = 5;
  f.pose = [](double) -> std::optional<SE3> { return planar(36.0, 12.3, 0.1); };
  f.miss_probability = 0.1;
  o.push_back(f);
  TruthObject g;  // a pedestrian on the pavement
  g.id = 6;
  g.cls = ObjectClass::Pedestrian;
  g.size = Vec3(0.8, 0.6, 1.7);
  g.pose = [](double t) -> std::optional<SE3> { return planar(15.0 + 1.3 * t, 15.0, 0.0, 0.9); };
  g.miss_probability = 0.1;
  o.push_back(g);
  TruthObject h;  // a parked truck; for 1.5 s its front half is hidden behind a van, and the
                  // detector boxes only the visible rear 5 m (centre 2.5 m behind the truth)
  h.id = 7;
  h.cls = ObjectClass::Truck;
  h.size = Vec3(10.0, 2.5, 3.4);
  h.pose = [](double) -> std::optional<SE3> { return planar(55.0, -13.0, 0.05, 1.7); };
  h.miss_probability = 0.1;
  h.distort = [](int k, Box3& b) {
    if (k < 120 || k >= 135) return;
    b.center -= 2.5 * Vec3(std::cos(b.yaw), std::sin(b.yaw), 0.0);
    b.size.x() = 5.0;
  };
  o.push_back(h);
  return o;
}

// False positives: in 40 % of the frames a car-class box of the wrong shape (a bush, a partial
// wall) 1-2.5 m from one of the parked cars, and in 20 % one somewhere in the open.
std::vector<Object3D> false_positives(int, std::mt19937_64& gen) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Object3D> out;
  const auto box = [&](const Vec3& c) {
    Object3D d;
    d.cls = ObjectClass::Car;
    d.box.center = c;
    d.box.size = Vec3(1.5 + 1.5 * u(gen), 0.8 + 0.7 * u(gen), 1.0 + 0.6 * u(gen));
    d.box.yaw = kPi * (2.0 * u(gen) - 1.0);
    d.score = 2.0 + 3.0 * u(gen);
    return d;
  };
  if (u(gen) < 0.4) {
    const Vec3 parked = u(gen) < 0.5 ? Vec3(30.0, 12.0, 0.8) : Vec3(36.0, 12.3, 0.8);
    const double r = 1.0 + 1.5 * u(gen);
    const double a = 2.0 * kPi * u(gen);
    out.push_back(box(parked + Vec3(r * std::cos(a), r * std::sin(a), 0.0)));
  }
  if (u(gen) < 0.2) out.push_back(box(Vec3(-30.0 + 100.0 * u(gen), -30.0 + 50.0 * u(gen), 0.8)));
  return out;
}

struct Outcome {
  testing::IdentityCount ids;
  int tracks = 0;
};

Outcome run(const std::vector<testing::SceneFrame>& frames, const TrackerConfig& cfg) {
  Tracker tracker(cfg);
  std::vector<std::vector<Object3D>> truth;
  std::vector<std::vector<Object3D>> tracks;
  std::set<int> ids;
  for (const auto& f : frames) {
    const TrackerStep s = tracker.update(f.t, f.detections, f.T_world_lidar);
    truth.push_back(f.truth);
    tracks.push_back(s.objects);
    for (const Object3D& o : s.objects) ids.insert(o.id);
  }
  Outcome out;
  out.ids = testing::count_identities(truth, tracks, 2.0, 5);
  out.tracks = static_cast<int>(ids.size());
  return out;
}

std::vector<testing::SceneFrame> render_scene(std::uint64_t seed) {
  std::mt19937_64 gen(seed);
  // The ego drives along a parallel road at 3 m/s, weaving slightly; poses are known.
  const auto ego = [](double t) { return SE3(SO3::rot_z(0.02 * std::sin(t)), Vec3(3.0 * t, -20.0, 0.0)); };
  return testing::render(scene_objects(), kFrames, kDt, ego, testing::NoiseModel{}, gen, false_positives);
}

const std::vector<TrackerMethod> kMethods{TrackerMethod::LioTrack, TrackerMethod::NoEskf,
                                          TrackerMethod::NoNdd, TrackerMethod::NoEskfNoNdd,
                                          TrackerMethod::Ab3dmot};

std::string name(TrackerMethod m) { return std::string(kTrackerMethodNames[static_cast<int>(m)].second); }

TEST(Scene, FullTrackerKeepsOneIdPerObjectWhileTheNoNddAblationSwitches) {
  const auto frames = render_scene(7);
  std::map<TrackerMethod, Outcome> r;
  for (const TrackerMethod m : kMethods) {
    r[m] = run(frames, TrackerConfig::preset(m));
    std::string per_object;
    for (const auto& [gid, tids] : r[m].ids.ids_of_truth) {
      per_object += std::to_string(gid) + ":" + std::to_string(tids.size()) + " ";
    }
    RecordProperty(name(m), "switches " + std::to_string(r[m].ids.switches) + " tracks " +
                                std::to_string(r[m].tracks) + " ids/object " + per_object);
  }
  // LIO-Track: every one of the 8 objects has exactly one track id, and no other track is
  // ever reported (no confirmed false track).
  const Outcome& full = r[TrackerMethod::LioTrack];
  EXPECT_EQ(full.ids.switches, 0);
  ASSERT_EQ(full.ids.ids_of_truth.size(), 8u);
  for (const auto& [gid, tids] : full.ids.ids_of_truth) {
    EXPECT_EQ(tids.size(), 1u) << "object " << gid;
  }
  EXPECT_EQ(full.tracks, 8);
  // Without NDD the partly hidden truck (object 7) is lost when its box centre jumps 2.5 m
  // along its length (8 sigma of the detection noise for the pose difference, but within its
  // own extent for the NDD) and comes back under a new id.
  const Outcome& no_ndd = r[TrackerMethod::NoNdd];
  EXPECT_GE(no_ndd.ids.switches, 1);
  EXPECT_GE(no_ndd.ids.ids_of_truth.at(7).size(), 2u);
  // Without the ESKF (the CLAV model on finite differences) and with AB3DMOT, more switches.
  EXPECT_GT(r[TrackerMethod::NoEskf].ids.switches, no_ndd.ids.switches);
  EXPECT_GT(r[TrackerMethod::NoEskfNoNdd].ids.switches, no_ndd.ids.switches);
  EXPECT_GT(r[TrackerMethod::Ab3dmot].ids.switches, no_ndd.ids.switches);
}

TEST(Scene, OverTenRandomScenesTheFullTrackerSwitchesLeast) {
  // The same scene with ten other noise, miss and false-positive draws. Over these seeds
  // LIO-Track has no switch at all, and the no-NDD ablation loses the truck in every one.
  std::map<TrackerMethod, int> total;
  int truck_lost_without_ndd = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const auto frames = render_scene(seed);
    for (const TrackerMethod m : kMethods) {
      const Outcome o = run(frames, TrackerConfig::preset(m));
      total[m] += o.ids.switches;
      if (m == TrackerMethod::NoNdd && o.ids.ids_of_truth.at(7).size() > 1) ++truck_lost_without_ndd;
    }
  }
  for (const TrackerMethod m : kMethods) RecordProperty(name(m), total[m]);
  EXPECT_EQ(total[TrackerMethod::LioTrack], 0);
  EXPECT_EQ(truck_lost_without_ndd, 10);
  for (const TrackerMethod m : kMethods) {
    if (m != TrackerMethod::LioTrack) {
      EXPECT_GT(total[m], total[TrackerMethod::LioTrack]) << name(m);
    }
  }
  EXPECT_GT(total[TrackerMethod::NoEskf], total[TrackerMethod::NoNdd]);
  EXPECT_GT(total[TrackerMethod::Ab3dmot], total[TrackerMethod::NoNdd]);
}

}  // namespace
}  // namespace liotrack
