// ROS 1 bags on the command line: `convert` writes a data set as a bag, `info` lists it, `run
// --bag` reads it back and gives the trajectory of the direct run, `run --out-bag` writes the
// results; bad bags are one-line errors.
#ifdef LIOTRACK_HAVE_ROSBAG

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_testing.hpp"
#include "liotrack/io/trajectory_io.hpp"
#include "testing/testing.hpp"

namespace liotrack::cli {
namespace {

namespace fs = std::filesystem;

/// The line of `text` that contains `what` ("" when none).
std::string line_with(const std::string& text, const std::string& what) {
  const std::size_t at = text.find(what);
  if (at == std::string::npos) return {};
  const std::size_t begin = text.rfind('\n', at) == std::string::npos ? 0 : text.rfind('\n', at) + 1;
  return text.substr(begin, text.find('\n', at) - begin);
}

double max_pose_difference(const Trajectory& a, const Trajectory& b) {
  EXPECT_EQ(a.size(), b.size());
  double d = 0.0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    d = std::max(d, std::abs(a[i].t - b[i].t));
    d = std::max(d, (a[i].T_world_body.translation() - b[i].T_world_body.translation()).norm());
    d = std::max(d, (a[i].T_world_body.rotation() - b[i].T_world_body.rotation()).norm());
  }
  return d;
}

TEST(BagCommand, KittiBagRunGivesTheDirectRunsTrajectory) {
  LIOTRACK_REQUIRE_KITTI(kitti);
  const fs::path dir = liotrack::testing::temp_dir();
  const fs::path bag = dir / "k.bag";
  ExeResult r = run_exe("convert kitti --data " + kitti.string() + " --sequence 0000 --frames 30 --out-bag " +
                            bag.string() + " -q",
                        dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("30 frames"), std::string::npos) << r.out;

  r = run_exe("info " + bag.string(), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* t : {"/points_raw", "/imu_raw", "/gnss/fix", "/ground_truth/odometry"}) {
    EXPECT_NE(line_with(r.out, t).find(" 30 msgs"), std::string::npos) << t << "\n" << r.out;
  }
  EXPECT_NE(line_with(r.out, "/points_raw").find("sensor_msgs/PointCloud2"), std::string::npos) << r.out;
  EXPECT_NE(line_with(r.out, "/tf_static").find(" 1 msgs"), std::string::npos) << r.out;

  r = run_exe("run --kitti " + kitti.string() + " --sequence 0000 --frames 30 --detections none --no-report --out " +
                  (dir / "direct").string() + " -q",
              dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const fs::path out_bag = dir / "results.bag";
  r = run_exe("run --bag " + bag.string() + " --odometry-preset kitti --set input.bag.time_offset=-1317000000 "
                  "--detections none --no-report --out " + (dir / "bag").string() + " --out-bag " + out_bag.string() +
                  " -q",
              dir);
  ASSERT_EQ(r.code, 0) << r.err;
  // The same sweeps, IMU, GNSS and extrinsic reach the odometry: the same trajectory. The stamps
  // go through +-1317000000 s in double (~1e-7 s ulp), so not bit-identical; measured 3.7e-12.
  EXPECT_LT(max_pose_difference(read_tum(dir / "direct" / "trajectory.tum"), read_tum(dir / "bag" / "trajectory.tum")),
            1e-6);

  r = run_exe("info " + out_bag.string(), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* t : {"/liotrack/odometry", "/liotrack/deskewed", "/tf "}) {
    EXPECT_NE(line_with(r.out, t).find(" 30 msgs"), std::string::npos) << t << "\n" << r.out;
  }
  EXPECT_NE(line_with(r.out, "/liotrack/odometry").find("nav_msgs/Odometry"), std::string::npos) << r.out;
  EXPECT_NE(line_with(r.out, "/liotrack/map").find(" 1 msgs"), std::string::npos) << r.out;
  EXPECT_NE(line_with(r.out, "/liotrack/path").find("nav_msgs/Path"), std::string::npos) << r.out;
}

TEST(BagCommand, SimulatedSceneThroughABag) {
  const fs::path dir = liotrack::testing::temp_dir();
  const fs::path bag = dir / "urban.bag";
  ExeResult r = run_exe("convert sim --scene urban --frames 20 --out-bag " + bag.string() + " -q", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  r = run_exe("info " + bag.string(), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(line_with(r.out, "/points_raw").find(" 20 msgs"), std::string::npos) << r.out;
  EXPECT_NE(line_with(r.out, "/detections").find("visualization_msgs/MarkerArray"), std::string::npos) << r.out;
  r = run_exe("run --bag " + bag.string() + " --set input.bag.gt_topic=/ground_truth/odometry --detections none "
                  "--no-report --out " + (dir / "run").string() + " -q",
              dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto m = nlohmann::json::parse(slurp(dir / "run" / "metrics.json"));
  EXPECT_EQ(m["frames"].get<double>(), 20.0);
  // Against the ground truth the bag carries (/ground_truth/odometry): measured APE 0.013 m,
  // as the in-memory run of these 20 sweeps (`run --sim-scene urban --frames 20`: 0.013 m);
  // a bound of 0.05 m catches a broken bag path (wrong extrinsic, stamps or point fields).
  EXPECT_LT(m["ape.translation_m.rmse"].get<double>(), 0.05);
}

TEST(BagCommand, BadBagsAreOneLineErrors) {
  const fs::path dir = liotrack::testing::temp_dir();
  const fs::path bag = dir / "urban.bag";
  ASSERT_EQ(run_exe("convert sim --scene urban --frames 3 --out-bag " + bag.string() + " -q", dir).code, 0);
  // Cut in the middle of a chunk (a recording that stopped): the documented recovery, the
  // complete messages listed, with a warning that names the file and says what happened.
  const std::string bytes = slurp(bag);
  const fs::path cut = dir / "cut.bag";
  liotrack::testing::write_file(cut, bytes.substr(0, bytes.size() / 2));
  ExeResult r = run_exe("info " + cut.string(), dir);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("cut.bag"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("truncated"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("index:       missing"), std::string::npos) << r.out;
  // Cut inside the 4096-byte bag header: nothing to recover, an error.
  liotrack::testing::write_file(cut, bytes.substr(0, 100));
  r = run_exe("info " + cut.string(), dir);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("cut.bag"), std::string::npos) << r.err;
  // Not a bag at all.
  const fs::path text = dir / "text.bag";
  liotrack::testing::write_file(text, "hello\n");
  r = run_exe("info " + text.string(), dir);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("text.bag"), std::string::npos) << r.err;
  // A topic that is not in the bag.
  r = run_exe("run --bag " + bag.string() + " --set input.bag.lidar_topic=/nope --no-report --out " +
                  (dir / "x").string(),
              dir);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("/nope"), std::string::npos) << r.err;
  // A missing data folder.
  r = run_exe("convert kitti --data " + (dir / "missing").string() + " --out-bag " + (dir / "y.bag").string(), dir);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.err.find("missing"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace liotrack::cli

#endif  // LIOTRACK_HAVE_ROSBAG
