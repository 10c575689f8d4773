// Checks of `run`'s input found by a review of bad inputs (2026-12-15): an output folder that
// is a file and negative frame counts are refused while parsing, a KITTI sequence without
// sweeps is an error instead of a LiDAR-only run on nothing.
#include <gtest/gtest.h>

#include "cli_testing.hpp"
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
  testing::write_file(tr / "calib" / "0000.txt",
                      "P0: 1 0 0 0 0 1 0 0 0 0 1 0\nP1: 1 0 0 0 0 1 0 0 0 0 1 0\nP2: 700 0 600 0 0 700 180 0 0 0 1 0\n"
                      "P3: 1 0 0 0 0 1 0 0 0 0 1 0\nR_rect: 1 0 0 0 1 0 0 0 1\n"
                      "Tr_velo_cam: 0 -1 0 0 0 0 -1 0 1 0 0 0\nTr_imu_velo: 1 0 0 -1 0 1 0 0 0 0 1 0\n");
  std::string oxts;
  for (int i = 0; i < 3; ++i) {
    oxts += "49 8.4" + std::string(i == 0 ? "" : "0001") + " 100 0 0 0 0 0 0 0 0 0 0 9.81 0 0 9.81 0 0 0 0 0 0 0.5 0.1 4 9 4 4 0\n";
  }
  testing::write_file(tr / "oxts" / "0000.txt", oxts);
  const ExeResult r = run_exe("run --kitti " + root.string() + " --sequence 0000 --detections none --no-report --out " + (root / "o").string(), root);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("the data set has no LiDAR sweeps"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace liotrack::cli
