// `liotrack track` end to end: a short simulated sequence written to disk gives KITTI-format
// tracks that read back to the tracker's own output, the CSV, the index map and the report; a
// bad detections file is one error line naming file and line; on KITTI 0000 the tuned
// LIO-Track beats the AB3DMOT baseline (the regression guard of the tuning).
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "liotrack/io/kitti_calib.hpp"
#include "liotrack/io/kitti_label.hpp"
#include "liotrack/sim/sequence_writer.hpp"
#include "liotrack/sim/simulator.hpp"
#include "cli_testing.hpp"
#include "testing/testing.hpp"
#include "track_eval.hpp"
#include "track_input.hpp"

namespace liotrack::cli {
namespace {

namespace fs = std::filesystem;

ScenarioConfig short_urban() {
  ScenarioConfig c = scenario_preset(SceneKind::Urban);
  c.duration = 3.0;
  c.lidar.beams = 2;
  c.lidar.elevations = {-10.0, 0.0};
  c.lidar.azimuth_steps = 90;
  c.threads = 1;
  return c;
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream s(line);
  while (std::getline(s, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

TEST(TrackCommand, SimulatedSequenceGivesKittiTracksCsvIndexMapAndReport) {
  const fs::path dir = testing::temp_dir();
  const fs::path seq = dir / "urban";
  write_sequence(Simulator(short_urban()), seq);
  const fs::path out = dir / "out";
  const ExeResult r = run_exe("track --sim " + seq.string() + " --out " + out.string() + " -q", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("HOTA"), std::string::npos) << r.out;

  // The same run through the functions the command uses (kitti_pointrcnn preset, world frame).
  const TrackInput input = load_sim_input(seq, PoseSource{"gt", 0.02}, {});
  ASSERT_EQ(input.frames(), 30u);
  ASSERT_TRUE(input.camera);
  const TrackRun run = run_tracker(input, TrackerConfig::kitti_pointrcnn(TrackerMethod::LioTrack), {});
  EXPECT_TRUE(run.world_frame);
  std::map<std::pair<int, int>, Object3D> expected;  // (frame, id) of the tracks in the image
  std::size_t all_tracks = 0;
  for (const auto& frame : run.tracks_lidar) {
    for (const Object3D& o : frame) {
      ++all_tracks;
      if (o.image_box) expected[{o.frame, o.id}] = o;
    }
  }
  ASSERT_GE(expected.size(), 10u);  // 20 (frame, id) pairs in the image in this scene

  // KITTI format: parsed back by the io reader, the same frames, ids and boxes.
  const auto labels = read_kitti_labels(out / "label_02" / "urban.txt");
  ASSERT_EQ(labels.size(), expected.size());
  for (const KittiLabel& l : labels) {
    const auto it = expected.find({l.frame, l.track_id});
    ASSERT_NE(it, expected.end()) << "frame " << l.frame << " id " << l.track_id;
    ASSERT_TRUE(l.score.has_value());
    EXPECT_DOUBLE_EQ(*l.score, it->second.score);
    EXPECT_EQ(l.type, it->second.cls);
    const Object3D back = kitti_label_to_object(l, *input.camera);
    EXPECT_LT((back.box.center - it->second.box.center).norm(), 1e-6);
    EXPECT_LT((back.box.size - it->second.box.size).norm(), 1e-9);
    EXPECT_LT(std::abs(angle_diff(back.box.yaw, it->second.box.yaw)), 1e-6);
    // The 2D box is the projection clipped to the image.
    EXPECT_NEAR(l.bbox.x1, it->second.image_box->x1, 1e-6);
    EXPECT_NEAR(l.bbox.y2, it->second.image_box->y2, 1e-6);
    EXPECT_GE(l.bbox.x1, 0.0);
    EXPECT_LE(l.bbox.x2, input.camera->width);
  }

  // CSV: one row per reported track (also outside the image), LiDAR and world columns.
  std::ifstream csv(out / "urban" / "tracks.csv");
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  const auto header = split_csv(line);
  ASSERT_EQ(header.size(), 26u);
  EXPECT_EQ(header[5], "x");
  EXPECT_EQ(header[15], "x_world");
  std::size_t rows = 0;
  while (std::getline(csv, line)) {
    const auto cells = split_csv(line);
    ASSERT_EQ(cells.size(), 26u) << line;
    const int f = std::stoi(cells[0]);
    const int id = std::stoi(cells[2]);
    const Object3D* w = nullptr;
    for (const Object3D& o : run.tracks_world[static_cast<std::size_t>(f)]) {
      if (o.id == id) w = &o;
    }
    ASSERT_NE(w, nullptr);
    EXPECT_NEAR(std::stod(cells[15]), w->box.center.x(), 1e-9);
    EXPECT_NEAR(std::stod(cells[16]), w->box.center.y(), 1e-9);
    // The LiDAR-frame centre is the world one moved by the frame's pose.
    const Vec3 c_lidar(std::stod(cells[5]), std::stod(cells[6]), std::stod(cells[7]));
    EXPECT_LT((*input.T_world_lidar[static_cast<std::size_t>(f)] * c_lidar - w->box.center).norm(), 1e-6);
    ++rows;
  }
  EXPECT_EQ(rows, all_tracks);

  // Index map (PNG signature, SVG text), the report and the metrics.
  const std::string png = slurp(out / "urban" / "index_map.png");
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_NE(slurp(out / "urban" / "index_map.svg").find("<svg"), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "urban" / "report" / "index.html"));
  EXPECT_TRUE(fs::exists(out / "urban" / "report" / "summary.json"));
  const auto metrics = nlohmann::json::parse(slurp(out / "metrics.json"));
  ASSERT_EQ(metrics["rows"].size(), 1u);
  EXPECT_EQ(metrics["rows"][0]["frames"], 30);
  // The numbers in the JSON are those of the evaluation of the same run.
  const SequenceMetrics m = evaluate_run(input, run, TrackEvalConfig{}, {});
  ASSERT_TRUE(m.mot);
  EXPECT_DOUBLE_EQ(metrics["rows"][0]["mot"]["car.hota.hota"].get<double>(), m.mot->classes[0].trackeval.hota.hota);
  EXPECT_DOUBLE_EQ(metrics["rows"][0]["reference_free"]["average_track_length"].get<double>(),
                   m.reference_free.average_track_length);
}

TEST(TrackCommand, AblationWritesEveryMethodPerSequenceAndCombined) {
  const fs::path dir = testing::temp_dir();
  const fs::path seq = dir / "urban";
  write_sequence(Simulator(short_urban()), seq);
  const fs::path out = dir / "out";
  // The same folder twice: two sequences "urban" and "urban-2" with identical numbers, so the
  // combined counts are exactly twice those of one.
  const ExeResult r = run_exe("track --ablation --methods lio_track,ab3dmot --sim " + seq.string() + " --sim " +
                                  seq.string() + " --out " + out.string() + " -q",
                              dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(out / "ablation.json"));
  ASSERT_EQ(j["rows"].size(), 6u);  // 2 sequences x 2 methods, then the combined row per method
  std::map<std::pair<std::string, std::string>, nlohmann::json> rows;
  for (const auto& row : j["rows"]) rows[{row["sequence"], row["method"]}] = row;
  const TrackInput input = load_sim_input(seq, PoseSource{"gt", 0.02}, {});
  for (const std::string method : {"lio_track", "ab3dmot"}) {
    const auto& one = rows.at({"urban", method});
    const auto& two = rows.at({"urban-2", method});
    const auto& all = rows.at({"sim (all)", method});
    EXPECT_EQ(one["mot"]["car.hota.hota"], two["mot"]["car.hota.hota"]);
    EXPECT_EQ(all["mot"]["car.clear.gt_objects"].get<double>(), 2.0 * one["mot"]["car.clear.gt_objects"].get<double>());
    EXPECT_EQ(all["mot"]["car.clear.tp"].get<double>(), 2.0 * one["mot"]["car.clear.tp"].get<double>());
    EXPECT_EQ(all["reference_free"]["tracks"].get<double>(), 2.0 * one["reference_free"]["tracks"].get<double>());
    EXPECT_NEAR(all["reference_free"]["average_track_length"].get<double>(),
                one["reference_free"]["average_track_length"].get<double>(), 1e-12);
    // The per-sequence numbers are those of the functions (ab3dmot with its score filter).
    const TrackerMethod m = method == "lio_track" ? TrackerMethod::LioTrack : TrackerMethod::Ab3dmot;
    TrackRun run = run_tracker(input, TrackerConfig::kitti_pointrcnn(m), {});
    if (m == TrackerMethod::Ab3dmot) apply_score_filter(run, ScoreFilterConfig{});
    const SequenceMetrics sm = evaluate_run(input, run, TrackEvalConfig{}, {});
    EXPECT_DOUBLE_EQ(one["mot"]["car.clear.mota"].get<double>(), sm.mot->classes[0].clear.mota);
    EXPECT_EQ(read_kitti_labels(out / method / "label_02" / "urban.txt").size(),
              read_kitti_labels(out / method / "label_02" / "urban-2.txt").size());
  }
  const std::string md = slurp(out / "ablation.md");
  EXPECT_NE(md.find("| sim (all) | lio_track | Car |"), std::string::npos) << md;
}

TEST(TrackCommand, BadDetectionsFileIsOneLineNamingFileAndLine) {
  const fs::path dir = testing::temp_dir();
  const fs::path calib = dir / "calib.txt";
  write_kitti_calib(calib, KittiCalib{});
  const fs::path det = testing::write_file(dir / "0000.txt",
                                           "0,2,100,100,200,200,5.0,1.5,1.6,3.9,1.0,1.7,10.0,0.1,0.0\n"
                                           "1,2,100,100,200,200,5.0,1.5,1.6,3.9,1.0,1.7,10.5,0.1,0.0\n"
                                           "2,2,100,100,200,oops,5.0,1.5,1.6,3.9,1.0,1.7,11.0,0.1,0.0\n");
  const ExeResult r = run_exe("track --detections " + det.string() + " --calib " + calib.string() + " --out " +
                            (dir / "out").string(),
                        dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(det.string() + ":3"), std::string::npos) << r.err;
  std::size_t lines = 0;
  for (const char c : r.err) lines += c == '\n';
  EXPECT_EQ(lines, 1u) << r.err;
  // A truncated line (too few columns) likewise.
  testing::write_file(det, "0,2,100,100,200,200,5.0,1.5\n");
  const ExeResult t = run_exe("track --detections " + det.string() + " --calib " + calib.string() + " --out " +
                            (dir / "out").string(),
                        dir);
  EXPECT_EQ(t.code, 1);
  EXPECT_NE(t.err.find(det.string() + ":1"), std::string::npos) << t.err;
  // A missing calibration file is refused before anything runs.
  const ExeResult m = run_exe("track --detections " + det.string() + " --calib " + (dir / "none.txt").string() +
                            " --out " + (dir / "out").string(),
                        dir);
  EXPECT_NE(m.code, 0);
}

TEST(TrackCommand, KittiSequence0000CarHotaOfLioTrackExceedsAb3dmot) {
  LIOTRACK_REQUIRE_KITTI(kitti);
  const TrackInput input = load_kitti_input(kitti, "0000", KittiDatasetConfig{}, PoseSource{"oxts", 0.02}, {});
  ASSERT_EQ(input.frames(), 154u);
  const auto car_hota = [&](const TrackRun& run) {
    const SequenceMetrics m = evaluate_run(input, run, TrackEvalConfig{}, {});
    return m.mot->classes[0].trackeval.hota.hota;  // classes: Car, Pedestrian, Cyclist
  };
  const double lio = car_hota(run_tracker(input, TrackerConfig::kitti_pointrcnn(TrackerMethod::LioTrack), {}));
  TrackRun ab3dmot = run_tracker(input, TrackerConfig::kitti_pointrcnn(TrackerMethod::Ab3dmot), {});
  const double ab3dmot_online = car_hota(ab3dmot);
  apply_score_filter(ab3dmot, ScoreFilterConfig{});  // AB3DMOT's own offline post-processing
  const double ab3dmot_filtered = car_hota(ab3dmot);
  // Measured: lio_track 0.815, ab3dmot 0.695 (online) and 0.771 (with its score filter).
  EXPECT_GT(lio, ab3dmot_filtered + 0.02);
  EXPECT_GT(lio, ab3dmot_online + 0.05);
}

TEST(TrackEval, CombinedReferenceFreeMetricsEqualThoseOfTheJoinedSequences) {
  // Two sequences with disjoint ids: their combination must equal the metrics of both joined
  // one after the other (no id spans the seam, so no run, triplet or size pair crosses it).
  auto& gen = testing::rng();
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto make = [&](int id0, int frames) {
    std::vector<std::vector<Object3D>> tracks(static_cast<std::size_t>(frames));
    std::vector<std::vector<Object3D>> dets(static_cast<std::size_t>(frames));
    for (int f = 0; f < frames; ++f) {
      for (int k = 0; k < 4; ++k) {
        if (u(gen) < 0.2) continue;  // gaps: fragmentation
        Object3D o;
        o.id = id0 + k;
        o.cls = ObjectClass::Car;
        o.box.center = Vec3(2.0 * f + 10.0 * k + (u(gen) < 0.1 ? 3.0 : 0.0), 5.0 * k, 0.0);  // some jumps
        o.box.size = Vec3(4.0 + 0.2 * u(gen), 1.8, 1.5);
        tracks[static_cast<std::size_t>(f)].push_back(o);
        Object3D d = o;
        d.id = -1;
        d.box.center.x() += 0.5 * u(gen);
        dets[static_cast<std::size_t>(f)].push_back(d);
      }
    }
    return std::make_pair(tracks, dets);
  };
  const auto [ta, da] = make(0, 30);
  const auto [tb, db] = make(100, 20);
  const ReferenceFreeResult ra = evaluate_reference_free(ta, da);
  const ReferenceFreeResult rb = evaluate_reference_free(tb, db);
  auto tj = ta;
  auto dj = da;
  tj.insert(tj.end(), tb.begin(), tb.end());
  dj.insert(dj.end(), db.begin(), db.end());
  const ReferenceFreeResult joined = evaluate_reference_free(tj, dj);
  const std::vector<ReferenceFreeResult> parts{ra, rb};
  const ReferenceFreeResult c = combine(parts);
  EXPECT_EQ(c.tracks, joined.tracks);
  EXPECT_EQ(c.jumps, joined.jumps);
  EXPECT_GT(c.jumps, 0u);
  EXPECT_GT(c.resumptions, 0u);
  EXPECT_NEAR(c.average_track_length, joined.average_track_length, 1e-12);
  EXPECT_NEAR(c.match_ratio, joined.match_ratio, 1e-12);
  EXPECT_NEAR(c.fragmentation_rate, joined.fragmentation_rate, 1e-12);
  EXPECT_NEAR(c.jump_rate, joined.jump_rate, 1e-12);
  EXPECT_NEAR(c.size_instability, joined.size_instability, 1e-12);
}

TEST(TrackEval, ScoreFilterRemovesWholeTracksBelowTheirClassMean) {
  // Track 1 (car): scores 4, 2 -> mean 3 < 3.24, removed; track 2 (car): 3, 4 -> 3.5, kept;
  // track 3 (pedestrian): 2.7 -> kept (>= 2.683); track 4 (Misc): never removed.
  TrackRun run;
  run.tracks_world.resize(2);
  const auto obj = [](int id, ObjectClass cls, double score) {
    Object3D o;
    o.id = id;
    o.cls = cls;
    o.score = score;
    return o;
  };
  run.tracks_world[0] = {obj(1, ObjectClass::Car, 4.0), obj(2, ObjectClass::Van, 3.0),
                         obj(3, ObjectClass::Pedestrian, 2.7), obj(4, ObjectClass::Misc, -5.0)};
  run.tracks_world[1] = {obj(1, ObjectClass::Car, 2.0), obj(2, ObjectClass::Van, 4.0)};
  run.tracks_lidar = run.tracks_world;
  EXPECT_EQ(apply_score_filter(run, ScoreFilterConfig{}), 1u);
  for (const auto* frames : {&run.tracks_world, &run.tracks_lidar}) {
    std::set<int> ids;
    for (const auto& f : *frames) {
      for (const Object3D& o : f) ids.insert(o.id);
    }
    EXPECT_EQ(ids, (std::set<int>{2, 3, 4}));
  }
  EXPECT_TRUE(ScoreFilterConfig{}.enabled(TrackerMethod::Ab3dmot));
  EXPECT_FALSE(ScoreFilterConfig{}.enabled(TrackerMethod::LioTrack));
}

TEST(TrackInput, PoseFileIsInterpolatedToTheStampsAndFramesWithoutPoseCoast) {
  const fs::path dir = testing::temp_dir();
  TrackInput in;
  in.name = "x";
  in.stamps = {0.0, 0.1, 0.2, 0.3, 0.9};
  in.detections.resize(5);
  // TUM at 0.0 and 0.2 (x = 0 and 2 m) and 0.31: frame 0.1 interpolates to x = 1, frame 0.3
  // interpolates between 0.2 and 0.31, frame 0.9 has no pose within 0.15 s.
  testing::write_file(dir / "poses.tum",
                      "# t x y z qx qy qz qw\n0.0 0 0 0 0 0 0 1\n0.2 2 0 0 0 0 0 1\n0.31 3.1 0 0 0 0 0 1\n");
  std::vector<std::string> warnings;
  attach_pose_file(in, dir / "poses.tum", 0.15, [&](const std::string& w) { warnings.push_back(w); });
  ASSERT_EQ(in.T_world_lidar.size(), 5u);
  EXPECT_NEAR(in.T_world_lidar[1]->translation().x(), 1.0, 1e-12);
  EXPECT_NEAR(in.T_world_lidar[3]->translation().x(), 3.0, 1e-12);  // interpolated between 0.2 and 0.31
  EXPECT_FALSE(in.T_world_lidar[4].has_value());
  EXPECT_EQ(warnings.size(), 1u);
  // KITTI 3x4 poses: line i is frame i.
  testing::write_file(dir / "poses.txt", "1 0 0 5 0 1 0 0 0 0 1 0\n1 0 0 6 0 1 0 0 0 0 1 0\n");
  attach_pose_file(in, dir / "poses.txt", 0.02, {});
  EXPECT_NEAR(in.T_world_lidar[1]->translation().x(), 6.0, 1e-12);
  EXPECT_FALSE(in.T_world_lidar[2].has_value());
  // A file of neither layout names its first line.
  testing::write_file(dir / "bad.txt", "1 2 3\n");
  try {
    attach_pose_file(in, dir / "bad.txt", 0.02, {});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.txt:1"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace liotrack::cli
