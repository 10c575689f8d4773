// Checks of `run`'s input found by a review of bad inputs (2026-12-15): an output folder that
// is a file and negative frame counts are refused while parsing, a KITTI sequence without
// sweeps is an error instead of a LiDAR-only run on nothing.
#include <gtest/gtest.h>

#include "cli_testing.hpp"
#include "liotrack/io/kitti_calib.hpp"
#include "testing/testing.hpp"

namespace liotrack::cli {
namespace {

namespace fs = std::filesystem;

TEST(RunInputChecks, AnOutputThatIsAFileAndNegativeFramesAreRefusedBeforeAnyInputIsRead) {
  const fs::path dir = testing::temp_dir();
  const fs::path file = testing::write_file(dir / "afile", "x");
  fs::create_directories(dir / "nothing");  // an empty simulator folder: reading it would fail
  const ExeResult out = run_exe("run --sim " + (dir / "nothing").string() + " --out " + file.string(), dir);
  EXPECT_NE(out.code, 0);
  EXPECT_NE(out.err.find("is a file, not a folder"), std::string::npos) << out.err;
  const ExeResult neg = run_exe("run --sim " + (dir / "nothing").string() + " --frames -3 --out " + (dir / "o").string(), dir);
  EXPECT_NE(neg.code, 0);
  EXPECT_NE(neg.err.find("--frames"), std::string::npos) << neg.err;
  // Neither got as far as reading the (empty) input.
  EXPECT_EQ(out.err.find("meta.json"), std::string::npos) << out.err;
  EXPECT_EQ(neg.err.find("meta.json"), std::string::npos) << neg.err;
}

TEST(RunInputChecks, AKittiSequenceWithoutSweepsIsAnError) {
  const fs::path root = testing::temp_dir();
  const fs::path tr = root / "training";
  fs::create_directories(tr / "calib");
  write_kitti_calib(tr / "calib" / "0000.txt", KittiCalib{});
  std::string packet = "49 8.4 100";  // three packets of a car standing still (30 values each)
  for (int i = 0; i < 27; ++i) packet += " 0";
  testing::write_file(tr / "oxts" / "0000.txt", packet + "\n" + packet + "\n" + packet + "\n");
  const ExeResult r = run_exe("run --kitti " + root.string() + " --sequence 0000 --detections none --no-report --out " + (root / "o").string(), root);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("the data set has no LiDAR sweeps"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace liotrack::cli
