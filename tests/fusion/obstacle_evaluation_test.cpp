// evaluate_obstacles: hand-computed errors, counts, id switches, false moving reports, and the
// one-to-one matching against a brute-force search over all matchings.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <random>

#include "liotrack/fusion/obstacle_evaluation.hpp"

namespace liotrack {
namespace {


Object3D label(int id, ObjectClass cls, const Vec3& c, double yaw = 0.0, const Vec3& v = Vec3::Zero(),
               bool in_image = true) {
  Object3D o;
  o.id = id;
  o.cls = cls;
  o.box.center = c;
  o.box.size = Vec3(4.0, 2.0, 1.5);
  o.box.yaw = yaw;
  o.velocity = v;
  if (in_image) o.image_box = Box2{10, 10, 50, 50};
  return o;
}

Obstacle obstacle(int id, const Vec2& p, double heading = 0.0, TrackState state = TrackState::Confirmed,
                  MotionState motion = MotionState::Unknown) {
  Obstacle o;
  o.id = id;
  o.position = p;
  o.heading = heading;
  o.state = state;
  o.motion = motion;
  o.length = 4.5;
  o.width = 1.8;
  return o;
}

TEST(ObstacleEvaluation, HandComputedErrorsAndCounts) {
  // Frame 0: identity pose. Frame 1: the platform moved by (10, 5) and turned by 90 deg, so a
  // label at (3, 0) in the LiDAR frame is at (10, 8) in the inertial frame.
  std::vector<ObstacleFrame> frames(2);
  frames[1].T_inertial_lidar = SE3(SO3::rot_z(kPi / 2), Vec3(10, 5, 0));
  std::vector<std::vector<Object3D>> labels(2);
  labels[0] = {label(1, ObjectClass::Car, Vec3(10, 0, 0)),                          // scored
               label(2, ObjectClass::Car, Vec3(60, 0, 0)),                          // beyond 50 m
               label(3, ObjectClass::Car, Vec3(0, 20, 0), 0.0, Vec3::Zero(), false),  // not in the image
               label(4, ObjectClass::DontCare, Vec3(5, 5, 0))};
  frames[0].obstacles = {obstacle(11, Vec2(10.3, 0.4)),    // 0.5 m from label 1
                         obstacle(12, Vec2(60, 1)),        // on label 2: matched, not scored
                         obstacle(13, Vec2(5, 5)),         // only DontCare there: unmatched
                         obstacle(14, Vec2(0, 20), 0.0, TrackState::Tentative)};  // not reported
  labels[1] = {label(1, ObjectClass::Car, Vec3(3, 0, 0), 0.2)};
  frames[1].obstacles = {obstacle(11, Vec2(10, 9), kPi / 2 + 0.1)};  // 1 m from (10, 8)
  const ObstacleEvaluation e = evaluate_obstacles(frames, labels);
  EXPECT_EQ(e.reported, 4u);  // 3 confirmed in frame 0, 1 in frame 1
  EXPECT_EQ(e.reported_ids, 3u);
  EXPECT_EQ(e.unmatched_reports, 1u);
  EXPECT_EQ(e.all.labelled, 2u);
  EXPECT_EQ(e.all.matched, 2u);
  ASSERT_EQ(e.matches.size(), 2u);
  EXPECT_NEAR(e.matches[0].centre_error, 0.5, 1e-12);
  EXPECT_NEAR(e.matches[1].centre_error, 1.0, 1e-12);
  EXPECT_NEAR(e.matches[0].range, 10.0, 1e-12);
  // Heading: label yaw 0.2 turned by 90 deg = pi/2 + 0.2 in the inertial frame; obstacle pi/2 + 0.1.
  EXPECT_NEAR(e.matches[1].heading_error, 0.1, 1e-12);
  EXPECT_NEAR(e.matches[0].length_error, 0.5, 1e-12);
  EXPECT_NEAR(e.matches[0].width_error, -0.2, 1e-12);
  EXPECT_NEAR(e.all.centre_median, 0.75, 1e-12);
  EXPECT_NEAR(e.all.centre_mean, 0.75, 1e-12);
  EXPECT_NEAR(e.all.centre_p90, 0.5 + 0.9 * 0.5, 1e-12);
  EXPECT_NEAR(e.all.length_median, 0.5, 1e-12);
  EXPECT_NEAR(e.all.width_median, 0.2, 1e-12);
  EXPECT_EQ(e.all.objects, 1u);
  EXPECT_EQ(e.all.tracked_objects, 1u);
  EXPECT_EQ(e.all.id_switches, 0u);
  ASSERT_EQ(e.by_class.size(), 1u);
  EXPECT_EQ(e.by_class[0].name, "Car");
  ASSERT_EQ(e.by_range.size(), 5u);
  EXPECT_EQ(e.by_range[0].labelled, 1u);  // 3 m
  EXPECT_EQ(e.by_range[1].labelled, 1u);  // 10 m: bins are [lo, hi)
  EXPECT_EQ(e.by_range[0].name, "0-10 m");
  ASSERT_EQ(e.objects.size(), 1u);
  EXPECT_EQ(e.objects[0].frames, 2u);
  EXPECT_NEAR(e.objects[0].min_range, 3.0, 1e-12);

  // Without coasting obstacles and with a class filter.
  frames[1].obstacles[0].state = TrackState::Coasting;
  ObstacleEvalConfig cfg;
  cfg.include_coasting = false;
  EXPECT_EQ(evaluate_obstacles(frames, labels, cfg).all.matched, 1u);
  cfg.classes = {"Pedestrian"};
  EXPECT_EQ(evaluate_obstacles(frames, labels, cfg).all.labelled, 0u);
  // Without the image requirement label 3 is scored (and missed).
  cfg = {};
  cfg.require_in_image = false;
  EXPECT_EQ(evaluate_obstacles(frames, labels, cfg).all.labelled, 3u);
}

TEST(ObstacleEvaluation, IdSwitchesAndDistinctIds) {
  // Label 7 matched to obstacles 1, 1, 2, 1 and missed once: two switches, ids {1, 2}.
  const int ids[5] = {1, 1, 2, -1, 1};
  std::vector<ObstacleFrame> frames(5);
  std::vector<std::vector<Object3D>> labels(5);
  for (int k = 0; k < 5; ++k) {
    labels[k] = {label(7, ObjectClass::Boat, Vec3(20, 0, 0))};
    if (ids[k] > 0) frames[k].obstacles = {obstacle(ids[k], Vec2(20.1, 0))};
  }
  const ObstacleEvaluation e = evaluate_obstacles(frames, labels);
  EXPECT_EQ(e.all.labelled, 5u);
  EXPECT_EQ(e.all.matched, 4u);
  EXPECT_NEAR(e.all.recall(), 0.8, 1e-12);
  EXPECT_EQ(e.all.id_switches, 2u);
  EXPECT_EQ(e.all.obstacle_ids, 2u);
  ASSERT_EQ(e.objects.size(), 1u);
  EXPECT_EQ(e.objects[0].obstacle_ids, (std::vector<int>{1, 2}));
  EXPECT_EQ(e.objects[0].id_switches, 2u);
  EXPECT_EQ(e.objects[0].matched, 4u);
}

TEST(ObstacleEvaluation, HeadingOfMovingLabelsIsTheFullAngleAndFalseMovingReports) {
  std::vector<ObstacleFrame> frames(1);
  std::vector<std::vector<Object3D>> labels(1);
  labels[0] = {label(1, ObjectClass::Boat, Vec3(10, 0, 0), 0.0, Vec3(3, 0, 0)),   // moving east
               label(2, ObjectClass::Boat, Vec3(10, 10, 0), 0.0),                 // moored
               label(3, ObjectClass::Boat, Vec3(10, -10, 0), 0.0)};
  frames[0].obstacles = {obstacle(1, Vec2(10, 0), kPi - 0.1, TrackState::Confirmed, MotionState::Moving),
                         obstacle(2, Vec2(10, 10), kPi - 0.1, TrackState::Confirmed, MotionState::Moving),
                         obstacle(3, Vec2(10, -10), 0.0, TrackState::Confirmed, MotionState::Static),
                         obstacle(4, Vec2(30, 0), 0.0, TrackState::Coasting, MotionState::Moving),
                         // a second track on the moving boat: unmatched, but not a false moving report
                         obstacle(5, Vec2(11, 0.5), 0.0, TrackState::Confirmed, MotionState::Moving)};
  const ObstacleEvaluation e = evaluate_obstacles(frames, labels);
  ASSERT_EQ(e.matches.size(), 3u);
  EXPECT_TRUE(e.matches[0].moving);
  EXPECT_NEAR(e.matches[0].heading_error, kPi - 0.1, 1e-12);  // backwards
  EXPECT_FALSE(e.matches[1].moving);
  EXPECT_NEAR(e.matches[1].heading_error, 0.1, 1e-12);        // modulo pi
  EXPECT_EQ(e.unmatched_reports, 2u);                         // obstacles 4 and 5
  EXPECT_EQ(e.false_moving_reports, 1u);                      // obstacle 2 (moored)
  EXPECT_EQ(e.false_moving_ids, (std::vector<int>{2}));
  EXPECT_EQ(e.false_moving_coasting, 1u);                     // obstacle 4 (coasting on nothing)
  // The moving row: label 1 alone, matched by obstacle 1 at 0 m with the backwards heading.
  EXPECT_EQ(e.moving.labelled, 1u);
  EXPECT_EQ(e.moving.matched, 1u);
  EXPECT_NEAR(e.moving.centre_median, 0.0, 1e-12);
  EXPECT_NEAR(e.moving.heading_median, kPi - 0.1, 1e-12);
  EXPECT_EQ(e.all.labelled, 3u);
}

// Brute force: the maximum number of pairs within the gate, then the least total distance.
std::pair<int, double> brute_force(const std::vector<Vec2>& obs, const std::vector<Vec2>& gts, double gate) {
  std::vector<int> perm(gts.size());
  std::iota(perm.begin(), perm.end(), 0);
  int best_n = -1;
  double best_cost = 0.0;
  do {
    int n = 0;
    double c = 0.0;
    for (std::size_t i = 0; i < obs.size() && i < perm.size(); ++i) {
      const double d = (obs[i] - gts[static_cast<std::size_t>(perm[i])]).norm();
      if (d <= gate) {
        ++n;
        c += d;
      }
    }
    if (n > best_n || (n == best_n && c < best_cost - 1e-12)) {
      best_n = n;
      best_cost = c;
    }
  } while (std::next_permutation(perm.begin(), perm.end()));
  return {best_n, best_cost};
}

TEST(ObstacleEvaluation, MatchingEqualsBruteForce) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 8.0);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<ObstacleFrame> frames(1);
    std::vector<std::vector<Object3D>> labels(1);
    std::vector<Vec2> obs;
    std::vector<Vec2> gts;
    for (int j = 0; j < 6; ++j) {
      gts.emplace_back(u(rng), u(rng));
      labels[0].push_back(label(j + 1, ObjectClass::Car, Vec3(gts.back().x(), gts.back().y(), 0)));
    }
    for (int i = 0; i < 5; ++i) {
      obs.emplace_back(u(rng), u(rng));
      frames[0].obstacles.push_back(obstacle(i + 1, obs.back()));
    }
    const ObstacleEvaluation e = evaluate_obstacles(frames, labels);
    const auto [n, cost] = brute_force(obs, gts, 3.0);
    ASSERT_EQ(static_cast<int>(e.all.matched), n) << "trial " << trial;
    double sum = 0.0;
    for (const ObstacleMatch& m : e.matches) sum += m.centre_error;
    ASSERT_NEAR(sum, cost, 1e-9) << "trial " << trial;
  }
}

TEST(ObstacleEvaluation, FramesWithoutPoseMissTheirLabelsAndBadArguments) {
  std::vector<ObstacleFrame> frames(1);
  frames[0].has_pose = false;
  frames[0].obstacles = {obstacle(1, Vec2(10, 0))};
  std::vector<std::vector<Object3D>> labels(1);
  labels[0] = {label(1, ObjectClass::Car, Vec3(10, 0, 0))};
  const ObstacleEvaluation e = evaluate_obstacles(frames, labels);
  EXPECT_EQ(e.all.labelled, 1u);
  EXPECT_EQ(e.all.matched, 0u);
  EXPECT_TRUE(std::isnan(e.all.centre_median));
  labels.emplace_back();
  EXPECT_THROW((void)evaluate_obstacles(frames, labels), std::invalid_argument);
  ObstacleEvalConfig cfg;
  cfg.range_edges = {0, 20, 10};
  try {
    cfg.validate();
    FAIL();
  } catch (const ConfigError& err) {
    EXPECT_EQ(err.field(), "range_edges");
  }
  cfg = {};
  cfg.classes = {"Boats"};
  EXPECT_THROW(cfg.validate(), ConfigError);
}

}  // namespace
}  // namespace liotrack
