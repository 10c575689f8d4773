#include "liotrack/detection/background_memory.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <set>

#include "liotrack/cloud/voxel_key.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

// Points on the surface of an axis-aligned box [lo, hi] every `step` m (world frame).
std::vector<Vec3> box_surface(const Vec3& lo, const Vec3& hi, double step) {
  std::vector<Vec3> out;
  for (double x = lo.x(); x <= hi.x() + 1e-9; x += step) {
    for (double y = lo.y(); y <= hi.y() + 1e-9; y += step) {
      for (double z = lo.z(); z <= hi.z() + 1e-9; z += step) {
        const bool on_face = std::abs(x - lo.x()) < 1e-9 || std::abs(x - hi.x()) < 1e-9 ||
                             std::abs(y - lo.y()) < 1e-9 || std::abs(y - hi.y()) < 1e-9 ||
                             std::abs(z - hi.z()) < 1e-9;
        if (on_face) out.emplace_back(x, y, z);
      }
    }
  }
  return out;
}

// Points filling the box [lo, hi] every `step` m (foliage returns fill its volume).
std::vector<Vec3> box_volume(const Vec3& lo, const Vec3& hi, double step) {
  std::vector<Vec3> out;
  for (double x = lo.x(); x <= hi.x() + 1e-9; x += step) {
    for (double y = lo.y(); y <= hi.y() + 1e-9; y += step) {
      for (double z = lo.z(); z <= hi.z() + 1e-9; z += step) out.emplace_back(x, y, z);
    }
  }
  return out;
}

std::size_t count_ones(const std::vector<std::uint8_t>& v) {
  return static_cast<std::size_t>(std::count(v.begin(), v.end(), std::uint8_t{1}));
}

TEST(BackgroundMemoryConfig, ValidateNamesTheField) {
  BackgroundMemoryConfig c;
  EXPECT_NO_THROW(c.validate());
  c.voxel_size = 0.0;
  try {
    c.validate();
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "voxel_size");
  }
  c = {};
  c.min_hits = 0;
  EXPECT_THROW(BackgroundMemory{c}, ConfigError);
  c = {};
  c.tall_height = std::numeric_limits<double>::infinity();
  EXPECT_THROW(c.validate(), ConfigError);
}

// A 4 m high static wall and a car that drives in at sweep 10, parks at sweep 20 and stays.
// With min_age 10 / min_hits 5 the wall becomes background at sweep 10 (first seen at 0) and
// stays so; the car never does: moving, its voxels are young; parked, it is long-lived but only
// 1.5 m tall.
TEST(BackgroundMemory, StaticWallAndACarThatArrivesAndParks) {
  BackgroundMemoryConfig cfg;  // voxel 0.5, min_age 10, min_hits 5, tall 3.0, gap 1.0
  BackgroundMemory memory(cfg);
  const std::vector<Vec3> wall = box_surface(Vec3(10.0, -5.0, 0.1), Vec3(10.2, 5.0, 4.0), 0.1);
  const Vec3 sensor(0.0, 0.0, 1.7);
  for (std::uint32_t sweep = 0; sweep < 60; ++sweep) {
    std::vector<Vec3> points = wall;
    std::vector<Vec3> car;
    if (sweep >= 10) {
      // Drives along -y towards its slot at y = 0, 1 m per sweep, parked from sweep 20.
      const double y = sweep < 20 ? 10.0 - (sweep - 10.0) : 0.0;
      car = box_surface(Vec3(5.0, y - 2.1, 0.2), Vec3(6.8, y + 2.1, 1.7), 0.1);
      points.insert(points.end(), car.begin(), car.end());
    }
    memory.update(points, sensor);
    EXPECT_EQ(memory.sweeps(), sweep + 1);
    const std::vector<std::uint8_t> bg = memory.background(points);
    const std::size_t wall_bg = count_ones(std::vector<std::uint8_t>(bg.begin(), bg.begin() + static_cast<std::ptrdiff_t>(wall.size())));
    const std::size_t car_bg = count_ones(std::vector<std::uint8_t>(bg.begin() + static_cast<std::ptrdiff_t>(wall.size()), bg.end()));
    EXPECT_EQ(wall_bg, sweep >= 10 ? wall.size() : 0u) << "sweep " << sweep;
    EXPECT_EQ(car_bg, 0u) << "sweep " << sweep;
  }
  // Hand-computed ages: a wall voxel seen every sweep since 0; a voxel of the parked car seen
  // from sweep 20 on (the car passed y = 0 only while parking).
  const auto wall_voxel = memory.voxel(Vec3(10.05, 0.05, 2.05));
  ASSERT_TRUE(wall_voxel);
  EXPECT_EQ(wall_voxel->first_seen, 0u);
  EXPECT_EQ(wall_voxel->last_seen, 59u);
  EXPECT_EQ(wall_voxel->hits, 60u);
  EXPECT_TRUE(wall_voxel->long_lived);
  EXPECT_TRUE(wall_voxel->tall);
  const auto car_voxel = memory.voxel(Vec3(5.05, -2.05, 1.65));
  ASSERT_TRUE(car_voxel);
  EXPECT_EQ(car_voxel->first_seen, 20u);
  EXPECT_EQ(car_voxel->hits, 40u);
  EXPECT_TRUE(car_voxel->long_lived);
  EXPECT_FALSE(car_voxel->tall);
  EXPECT_FALSE(memory.is_background(Vec3(5.05, -2.05, 1.65)));
  EXPECT_TRUE(memory.is_background(Vec3(10.05, 0.05, 2.05)));
  EXPECT_FALSE(memory.is_background(Vec3(-50.0, 0.0, 0.0)));  // never seen
}

// A tree crown from 3.5 m to 6 m above a parked car (top 1.6 m): the gap of 1.9 m exceeds
// run_gap, so the crown is a tall run of its own and the car stays foreground.
TEST(BackgroundMemory, CarUnderATreeCrownIsNotBackground) {
  BackgroundMemory memory(BackgroundMemoryConfig{});
  const std::vector<Vec3> car = box_surface(Vec3(0.0, 0.0, 0.2), Vec3(4.0, 1.8, 1.6), 0.1);
  const std::vector<Vec3> crown = box_volume(Vec3(-1.0, -1.0, 3.5), Vec3(3.0, 2.5, 6.0), 0.25);
  std::vector<Vec3> all = car;
  all.insert(all.end(), crown.begin(), crown.end());
  for (int k = 0; k < 15; ++k) memory.update(all, Vec3::Zero());
  const auto bg = memory.background(all);
  EXPECT_EQ(count_ones(std::vector<std::uint8_t>(bg.begin(), bg.begin() + static_cast<std::ptrdiff_t>(car.size()))), 0u);
  EXPECT_EQ(count_ones(std::vector<std::uint8_t>(bg.begin() + static_cast<std::ptrdiff_t>(car.size()), bg.end())), crown.size());
}

// The flags against a brute-force reimplementation of the rule on random occupancy: every
// voxel's sweeps are recorded in a std::map, and long-lived / tall are recomputed from them.
TEST(BackgroundMemory, FlagsEqualABruteForceOfTheRule) {
  BackgroundMemoryConfig cfg;
  cfg.voxel_size = 1.0;
  cfg.min_age = 4;
  cfg.min_hits = 3;
  cfg.forget_after = 5;
  cfg.tall_height = 3.0;
  cfg.run_gap = 1.0;
  BackgroundMemory memory(cfg);
  std::map<VoxelKey, std::vector<std::uint32_t>> seen;  // sweeps in which the voxel was hit
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::size_t checked = 0;
  std::size_t checked_tall = 0;
  for (std::uint32_t sweep = 0; sweep < 40; ++sweep) {
    std::vector<Vec3> points;
    for (int x = 0; x < 3; ++x) {
      for (int z = 0; z < 8; ++z) {
        if (u(testing::rng()) < 0.2 + 0.3 * x) {  // sparse, medium and dense columns
          points.emplace_back(x + 0.5, 0.5, z + 0.5);
          points.emplace_back(x + 0.2, 0.7, z + 0.9);  // a second point in the same voxel
        }
      }
    }
    memory.update(points, Vec3::Zero());
    for (const Vec3& p : points) {
      auto& s = seen[voxel_key(p, 1.0)];
      if (s.empty() || s.back() != sweep) s.push_back(sweep);
    }
    for (int x = 0; x < 3; ++x) {
      // Brute force: a voxel's current life starts after its last gap of more than forget_after.
      std::map<int, bool> long_lived;
      for (int z = 0; z < 8; ++z) {
        const auto it = seen.find(VoxelKey{x, 0, z});
        if (it == seen.end() || sweep - it->second.back() > 5u) continue;
        std::size_t begin = 0;
        for (std::size_t j = 1; j < it->second.size(); ++j) {
          if (it->second[j] - it->second[j - 1] > 5u) begin = j;
        }
        const std::uint32_t first = it->second[begin];
        const std::size_t hits = it->second.size() - begin;
        long_lived[z] = sweep - first >= 4u && hits >= 3u;
      }
      for (int z = 0; z < 8; ++z) {
        const Vec3 p(x + 0.5, 0.5, z + 0.5);
        const auto age = memory.voxel(p);
        const auto it = seen.find(VoxelKey{x, 0, z});
        if (it == seen.end() || it->second.back() != sweep) continue;  // flags refresh only when seen
        ASSERT_TRUE(age);
        EXPECT_EQ(age->long_lived, long_lived[z]) << "sweep " << sweep << " x " << x << " z " << z;
        // Tall: the points of the run of long-lived voxels (gaps of at most one empty voxel) span
        // >= 3 m; each voxel z holds points at z + 0.5 and z + 0.9.
        bool tall = false;
        if (long_lived[z]) {
          int lo = z;
          int hi = z;
          for (bool grown = true; grown;) {
            grown = false;
            for (int g = 1; g <= 2; ++g) {
              if (long_lived.count(lo - g) && long_lived[lo - g]) { lo -= g; grown = true; break; }
            }
            for (int g = 1; g <= 2; ++g) {
              if (long_lived.count(hi + g) && long_lived[hi + g]) { hi += g; grown = true; break; }
            }
          }
          tall = (hi + 0.9) - (lo + 0.5) >= 3.0 - 1e-6;
        }
        EXPECT_EQ(age->tall, tall) << "sweep " << sweep << " x " << x << " z " << z;
        ++checked;
        checked_tall += tall;
      }
    }
  }
  // Both outcomes occur often (the test would pass trivially otherwise).
  EXPECT_GT(checked, 400u);
  EXPECT_GT(checked_tall, 100u);
  EXPECT_LT(checked_tall, checked - 100u);
}

TEST(BackgroundMemory, ForgottenVoxelsStartANewLife) {
  BackgroundMemoryConfig cfg;
  cfg.forget_after = 3;
  BackgroundMemory memory(cfg);
  const std::vector<Vec3> p{Vec3(1.0, 1.0, 1.0)};
  memory.update(p, Vec3::Zero());  // sweep 0
  memory.update(p, Vec3::Zero());  // sweep 1
  for (int k = 0; k < 4; ++k) memory.update({}, Vec3::Zero());  // sweeps 2-5 unseen
  memory.update(p, Vec3::Zero());  // sweep 6: 5 sweeps since last seen > forget_after
  const auto a = memory.voxel(p[0]);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->first_seen, 6u);
  EXPECT_EQ(a->hits, 1u);
  // Seen again within forget_after: the same life goes on.
  memory.update({}, Vec3::Zero());
  memory.update(p, Vec3::Zero());  // sweep 8
  EXPECT_EQ(memory.voxel(p[0])->first_seen, 6u);
  EXPECT_EQ(memory.voxel(p[0])->hits, 2u);
}

TEST(BackgroundMemory, StructureMarksAreBackgroundAtOnceAndFarColumnsAreDropped) {
  BackgroundMemoryConfig cfg;
  cfg.max_distance = 50.0;
  BackgroundMemory memory(cfg);
  const std::vector<Vec3> hedge = box_surface(Vec3(3.0, -10.0, 0.2), Vec3(3.8, 10.0, 1.4), 0.2);
  memory.update(hedge, Vec3::Zero());  // sweep 0
  EXPECT_EQ(count_ones(memory.background(hedge)), 0u);
  memory.mark_structure(hedge);
  EXPECT_EQ(count_ones(memory.background(hedge)), hedge.size());
  EXPECT_TRUE(memory.voxel(hedge.front())->structure);
  const std::size_t voxels = memory.num_voxels();
  EXPECT_GT(voxels, 0u);
  // Far columns go at the next purge (every 10 sweeps); the sensor moved 100 m away.
  for (int k = 0; k < 10; ++k) memory.update({}, Vec3(100.0, 0.0, 0.0));
  EXPECT_EQ(memory.num_voxels(), 0u);
  memory.clear();
  EXPECT_EQ(memory.sweeps(), 0u);
}

TEST(BackgroundMemory, NonFinitePointsAreIgnored) {
  BackgroundMemory memory(BackgroundMemoryConfig{});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Vec3> bad{Vec3(nan, 0.0, 0.0), Vec3(0.0, std::numeric_limits<double>::infinity(), 0.0)};
  memory.update(bad, Vec3::Zero());
  EXPECT_EQ(memory.num_voxels(), 0u);
  const auto bg = memory.background(bad);
  EXPECT_EQ(bg, (std::vector<std::uint8_t>{0, 0}));
  memory.mark_structure(bad);
  EXPECT_FALSE(memory.voxel(bad[0]));
}

}  // namespace
}  // namespace liotrack
