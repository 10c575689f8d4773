// The on-disk layout: a written sequence reads back through SimLayoutDataset as the frames
// the simulator rendered; the same seed writes byte-identical files; broken files give
// errors that name the file, the line and the field.

#include <gtest/gtest.h>

#include <unistd.h>

#include <fstream>
#include <iterator>
#include <sstream>

#include "liotrack/core/errors.hpp"
#include "liotrack/io/kitti_velodyne.hpp"
#include "liotrack/io/sim_layout.hpp"
#include "liotrack/sim/sequence_writer.hpp"
#include "liotrack/sim/simulator.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

namespace fs = std::filesystem;

ScenarioConfig tiny(SceneKind scene = SceneKind::Urban) {
  ScenarioConfig c = scenario_preset(scene);
  c.duration = 1.0;
  c.lidar.azimuth_steps = 500;  // a small sweep keeps the files small
  return c;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Replaces line `line` (1-based) of a text file.
void replace_line(const fs::path& p, std::size_t line, const std::string& text) {
  std::istringstream in(slurp(p));
  std::string out;
  std::string l;
  for (std::size_t k = 1; std::getline(in, l); ++k) out += (k == line ? text : l) + "\n";
  testing::write_file(p, out);
}

TEST(SimLayout, RoundTripThroughTheDataset) {
  const fs::path dir = testing::temp_dir() / "urban";
  const Simulator sim(tiny());
  const WriteSummary s = write_sequence(sim, dir);
  EXPECT_EQ(s.frames, 10u);
  for (const char* f : {"meta.json", "calib.txt", "times.txt", "imu.csv", "gnss.csv", "detections_lidar.csv",
                        "detections_2d.json", "gt/poses_lidar.tum", "gt/poses_imu.tum", "gt/objects_lidar.csv",
                        "gt/label_02.txt", "gt/imu_bias.csv", "detections/Car/0000.txt", "velodyne/000009.pcd",
                        "preview.png"}) {
    EXPECT_TRUE(fs::is_regular_file(dir / f)) << f;
  }
  const SimLayoutDataset ds(dir);
  ASSERT_EQ(ds.size(), 10u);
  EXPECT_EQ(ds.meta().scene, "urban");
  EXPECT_EQ(ds.meta().seed, 1u);
  EXPECT_TRUE(ds.info().has_imu && ds.info().has_gnss && ds.info().has_gt_poses && ds.info().has_gt_objects);
  ASSERT_TRUE(ds.calibration().camera);
  EXPECT_NEAR((ds.calibration().T_lidar_imu.matrix() - sim.calibration().T_lidar_imu.matrix()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((ds.calibration().camera->P - sim.calibration().camera->P).norm(), 0.0, 1e-9);
  for (const std::size_t i : {0u, 4u, 9u}) {
    const Frame a = sim.frame(i);
    const Frame b = ds.frame(i);
    EXPECT_DOUBLE_EQ(a.stamp, b.stamp);
    ASSERT_EQ(a.cloud.size(), b.cloud.size());
    for (std::size_t k = 0; k < a.cloud.size(); k += 13) {
      EXPECT_NEAR((a.cloud.points[k] - b.cloud.points[k]).norm(), 0.0, 1e-5);  // float32 on disk
      EXPECT_EQ(a.cloud.label[k], b.cloud.label[k]);
      EXPECT_EQ(a.cloud.semantic[k], b.cloud.semantic[k]);
      EXPECT_EQ(a.cloud.ring[k], b.cloud.ring[k]);
      EXPECT_EQ(a.cloud.time[k], b.cloud.time[k]);
    }
    ASSERT_EQ(a.imu.size(), b.imu.size());
    for (std::size_t k = 0; k < a.imu.size(); ++k) {
      EXPECT_EQ(a.imu[k].t, b.imu[k].t);
      EXPECT_EQ(a.imu[k].acc, b.imu[k].acc);
    }
    ASSERT_EQ(a.gnss.size(), b.gnss.size());
    for (std::size_t k = 0; k < a.gnss.size(); ++k) EXPECT_EQ(a.gnss[k].latitude, b.gnss[k].latitude);
    ASSERT_EQ(a.objects_gt.size(), b.objects_gt.size());
    for (std::size_t k = 0; k < a.objects_gt.size(); ++k) {
      EXPECT_EQ(a.objects_gt[k].id, b.objects_gt[k].id);
      EXPECT_EQ(a.objects_gt[k].box.center, b.objects_gt[k].box.center);
      EXPECT_EQ(a.objects_gt[k].image_box.has_value(), b.objects_gt[k].image_box.has_value());
    }
    ASSERT_EQ(a.detections.size(), b.detections.size());
    ASSERT_EQ(a.detections_2d.size(), b.detections_2d.size());
    ASSERT_TRUE(b.T_world_lidar_gt);
    EXPECT_NEAR((a.T_world_lidar_gt->matrix() - b.T_world_lidar_gt->matrix()).norm(), 0.0, 1e-12);
  }
}

TEST(SimLayout, SameSeedWritesIdenticalBytes) {
  const fs::path a = testing::temp_dir() / "a";
  const fs::path b = testing::temp_dir() / "b";
  ScenarioConfig c = tiny(SceneKind::Harbour);
  c.threads = 1;
  (void)write_sequence(Simulator(c), a);
  c.threads = 2;
  (void)write_sequence(Simulator(c), b);
  std::size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), a);
    ASSERT_TRUE(fs::is_regular_file(b / rel)) << rel;
    std::string x = slurp(e.path());
    std::string y = slurp(b / rel);
    if (rel == "meta.json") {
      // The config echo records the thread count itself; everything else must be equal.
      x.replace(x.find("\"threads\": \"1\""), 14, "");
      y.replace(y.find("\"threads\": \"2\""), 14, "");
    }
    EXPECT_TRUE(x == y) << rel;
    ++files;
  }
  EXPECT_GT(files, 20u);
}

class BrokenLayout : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // One copy per process: ctest runs the tests of this suite as parallel processes.
    pristine_ = fs::temp_directory_path() / "liotrack_tests" / ("BrokenLayout_pristine_" + std::to_string(::getpid()));
    fs::remove_all(pristine_);
    (void)write_sequence(Simulator(tiny()), pristine_);
  }
  static void TearDownTestSuite() { fs::remove_all(pristine_); }
  void SetUp() override {
    dir_ = testing::temp_dir() / "broken";
    fs::copy(pristine_, dir_, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  }
  static inline fs::path pristine_;
  /// Expects SimLayoutDataset (or frame(i)) to throw an InputError naming `file` and `line`.
  void expect_error(const std::string& file, std::size_t line, const std::string& words, int frame = -1) {
    try {
      const SimLayoutDataset ds(dir_);
      if (frame >= 0) (void)ds.frame(static_cast<std::size_t>(frame));
      FAIL() << "no error for " << file;
    } catch (const InputError& e) {
      EXPECT_NE(e.path().find(file), std::string::npos) << e.what();
      EXPECT_EQ(e.line(), line) << e.what();
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  }
  fs::path dir_;
};

TEST_F(BrokenLayout, MissingMeta) {
  fs::remove(dir_ / "meta.json");
  expect_error("meta.json", 0, "cannot open");
}

TEST_F(BrokenLayout, MalformedMeta) {
  testing::write_file(dir_ / "meta.json", "{\n  \"name\": \"x\",\n  \"scene\": \n}\n");
  expect_error("meta.json", 4, "invalid JSON");
}

TEST_F(BrokenLayout, MetaFieldOfWrongType) {
  std::string m = slurp(dir_ / "meta.json");
  m.replace(m.find("\"num_frames\": 10"), 16, "\"num_frames\": \"ten\"");
  testing::write_file(dir_ / "meta.json", m);
  expect_error("meta.json", 0, "num_frames");
}

TEST_F(BrokenLayout, TruncatedImuLine) {
  replace_line(dir_ / "imu.csv", 5, "0.03,1.0,2.0");
  expect_error("imu.csv", 5, "expected 7");
}

TEST_F(BrokenLayout, NonFiniteImuValue) {
  replace_line(dir_ / "imu.csv", 3, "0.01,nan,0,9.8,0,0,0");
  expect_error("imu.csv", 3, "ax");
}

TEST_F(BrokenLayout, ImuTimeJump) {
  replace_line(dir_ / "imu.csv", 4, "0.0,0,0,9.8,0,0,0");
  expect_error("imu.csv", 4, "does not increase");
}

TEST_F(BrokenLayout, BadGnssConvention) {
  std::istringstream in(slurp(dir_ / "gnss.csv"));
  std::string header;
  std::string row;
  std::getline(in, header);
  std::getline(in, row);
  const auto pos = row.find(",enu,");
  ASSERT_NE(pos, std::string::npos);
  row.replace(pos, 5, ",up,");
  replace_line(dir_ / "gnss.csv", 2, row);
  expect_error("gnss.csv", 2, "convention");
}

TEST_F(BrokenLayout, UnknownObjectClass) {
  std::istringstream in(slurp(dir_ / "gt" / "objects_lidar.csv"));
  std::string header;
  std::string row;
  std::getline(in, header);
  std::getline(in, row);
  const auto a = row.find(',', row.find(',') + 1);
  const auto b = row.find(',', a + 1);
  row.replace(a + 1, b - a - 1, "Spaceship");
  replace_line(dir_ / "gt" / "objects_lidar.csv", 2, row);
  expect_error("objects_lidar.csv", 2, "class");
}

TEST_F(BrokenLayout, FrameCountMismatch) {
  replace_line(dir_ / "times.txt", 10, "");
  expect_error("times.txt", 0, "num_frames");
}

TEST_F(BrokenLayout, MissingSweep) {
  fs::remove(dir_ / "velodyne" / "000003.pcd");
  const SimLayoutDataset ds(dir_);
  EXPECT_NO_THROW((void)ds.frame(2));
  expect_error("000003.pcd", 0, "", 3);
}

TEST_F(BrokenLayout, TruncatedSweep) {
  const fs::path p = dir_ / "velodyne" / "000001.pcd";
  const std::string bytes = slurp(p);
  testing::write_file(p, bytes.substr(0, bytes.size() - 100));
  expect_error("000001.pcd", 0, "", 1);
}

}  // namespace
}  // namespace liotrack
