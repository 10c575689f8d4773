// `liotrack eval mot` end to end: the sequence length from the files or from --frames (the
// reference tools' seqmap), its errors, and KITTI tracking's "Person" class in the labels;
// errors of `eval traj` that name both files.
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "cli_testing.hpp"
#include "testing/testing.hpp"

namespace liotrack::cli {
namespace {

namespace fs = std::filesystem;

// One car in frames 0 and 1, tracked exactly, and a false positive in frame 1; a sitting
// person ("Person", as KITTI's tracking labels spell it) in frame 1.
struct MotFiles {
  fs::path dir, gt, tracks;
};
MotFiles mot_files() {
  MotFiles f;
  f.dir = testing::temp_dir();
  const std::string car = " Car 0 0 0 100 100 200 200 1.5 1.6 3.9 1 1.7 10 0";
  f.gt = testing::write_file(f.dir / "gt.txt", "0 0" + car + "\n1 0" + car +
                                                   "\n1 3 Person 0 0 0 300 100 350 200 1.7 0.6 0.8 3 1.7 10 0\n");
  f.tracks = testing::write_file(f.dir / "tracks.txt", "0 5" + car + " 1.0\n1 5" + car +
                                                           " 1.0\n1 6 Car 0 0 0 500 100 600 200 1.5 1.6 3.9 5 1.7 10 0 1.0\n");
  return f;
}

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

TEST(EvalMotCommand, FramesComeFromTheFilesOrFromTheOption) {
  const MotFiles f = mot_files();
  const std::string base = "eval mot -q --gt " + f.gt.string() + " --tracks " + f.tracks.string();
  const ExeResult a = run_exe(base + " --json " + (f.dir / "a.json").string(), f.dir);
  ASSERT_EQ(a.code, 0) << a.err;
  const auto ja = read_json(f.dir / "a.json");
  // 2 tp, 1 fp, no miss: MOTA = 1 - 1 / 2; FAR = fp / frames = 1 / 2 (frames 0-1 in the files).
  EXPECT_DOUBLE_EQ(ja["mot.car.clear.mota"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(ja["mot.car.clear.far"].get<double>(), 0.5);
  // The seqmap says 4 frames: FAR = 1 / 4; MOTA does not change.
  const ExeResult b = run_exe(base + " --frames 4 --json " + (f.dir / "b.json").string(), f.dir);
  ASSERT_EQ(b.code, 0) << b.err;
  const auto jb = read_json(f.dir / "b.json");
  EXPECT_DOUBLE_EQ(jb["mot.car.clear.far"].get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(jb["mot.car.clear.mota"].get<double>(), 0.5);
  // The sitting person is no pedestrian: none counted.
  EXPECT_DOUBLE_EQ(jb["mot.pedestrian.clear.gt_objects"].get<double>(), 0.0);
}

TEST(EvalMotCommand, FramesShorterThanTheFilesOrOfTheWrongCountAreErrors) {
  const MotFiles f = mot_files();
  const std::string base = "eval mot --gt " + f.gt.string() + " --tracks " + f.tracks.string();
  const ExeResult shorter = run_exe(base + " --frames 1", f.dir);
  EXPECT_EQ(shorter.code, 1);
  EXPECT_NE(shorter.err.find(f.gt.string() + ": has frame 1, beyond --frames 1"), std::string::npos) << shorter.err;
  const ExeResult count = run_exe(base + " --frames 4 --frames 5", f.dir);
  EXPECT_EQ(count.code, 1);
  EXPECT_NE(count.err.find("--frames"), std::string::npos) << count.err;
}

TEST(EvalMotCommand, AnIdGivenTwiceInAFrameNamesTheTracksFile) {
  const MotFiles f = mot_files();
  std::ofstream(f.tracks, std::ios::app) << "1 5 Car 0 0 0 100 100 200 200 1.5 1.6 3.9 1 1.7 10 0 1.0\n";
  const ExeResult r = run_exe("eval mot --gt " + f.gt.string() + " --tracks " + f.tracks.string(), f.dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(f.tracks.string() + ": sequence 0 frame 1: track id 5 appears twice (ground truth " + f.gt.string()),
            std::string::npos)
      << r.err;
  // A ground-truth id twice: the ground-truth file is named.
  const MotFiles g = mot_files();
  std::ofstream(g.gt, std::ios::app) << "1 0 Car 0 0 0 100 100 200 200 1.5 1.6 3.9 1 1.7 10 0\n";
  const ExeResult q = run_exe("eval mot --gt " + g.gt.string() + " --tracks " + g.tracks.string(), g.dir);
  EXPECT_EQ(q.code, 1);
  EXPECT_NE(q.err.find(g.gt.string() + ": sequence 0 frame 1: ground-truth id 0 appears twice (tracks " + g.tracks.string()),
            std::string::npos)
      << q.err;
}

// Found by a review of bad inputs (2026-12-15): errors that named no file.
TEST(EvalTrajCommand, StampsThatNeverMeetNameBothFilesAndTheirSpans) {
  const fs::path dir = testing::temp_dir();
  std::string gt;
  std::string est;
  for (int i = 0; i < 5; ++i) {
    gt += std::to_string(0.1 * i) + " " + std::to_string(i) + " 0 0 0 0 0 1\n";
    est += std::to_string(1000.0 + 0.1 * i) + " " + std::to_string(i) + " 0 0 0 0 0 1\n";  // shifted by 1000 s
  }
  const fs::path g = testing::write_file(dir / "gt.tum", gt);
  const fs::path e = testing::write_file(dir / "est.tum", est);
  // A --json path that is a folder is refused before anything runs.
  const ExeResult folder = run_exe("eval traj --gt " + g.string() + " --est " + e.string() + " --json " + dir.string(), dir);
  EXPECT_NE(folder.code, 0);
  EXPECT_NE(folder.err.find("is a folder, not a file"), std::string::npos) << folder.err;
  const ExeResult r = run_exe("eval traj --gt " + g.string() + " --est " + e.string(), dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(e.string() + ": associate: no matching timestamps"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("estimate: 5 poses, 1000.000 to 1000.400 s; reference " + g.string() + ": 5 poses, 0.000 to 0.400 s"),
            std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace liotrack::cli
