// `liotrack track`: 3D multi-object tracking of detections (+ optional ego poses), its outputs
// and evaluation, and `--ablation` (seed 000, Table III) over several methods and sequences.
#include <fstream>
#include <map>
#include <memory>

#include "commands.hpp"
#include "common.hpp"
#include "liotrack/report/process_stats.hpp"
#include "liotrack/report/report_writer.hpp"
#include "progress.hpp"
#include "run_input.hpp"
#include "table.hpp"
#include "track_eval.hpp"
#include "track_output.hpp"

namespace liotrack::cli {

namespace fs = std::filesystem;

/// Every option of `track`, reachable from YAML / --set.
struct TrackCommandConfig {
  TrackerConfig tracker;               ///< TrackerConfig::kitti_pointrcnn(--method) (or preset), then the overrides
  KittiDatasetConfig kitti;            ///< --kitti (detections are always the PointRCNN ones)
  ScenarioConfig sim = scenario_preset(SceneKind::Urban);  ///< --sim-scene (preset of the scene)
  bool sim_cheap_lidar = true;         ///< render a 2-beam sweep: tracking needs no points
  double pose_max_time_diff = 0.02;    ///< s, TUM pose to frame stamp (--poses FILE)
  ScoreFilterConfig score_filter;      ///< AB3DMOT's offline mean-score filter of whole tracks
  TrackEvalConfig eval;
  report::ReportConfig report;

  template <class V>
  void fields(V& v) {
    v("tracker", tracker, "multi-object tracker (preset of --method)");
    v("kitti", kitti, "KITTI tracking input");
    v("sim", sim, "in-memory simulator of --sim-scene");
    v("sim_cheap_lidar", sim_cheap_lidar, "render a 2-beam sweep for --sim-scene (no effect on detections)");
    v("pose_max_time_diff", pose_max_time_diff, "s, largest TUM pose to frame stamp distance");
    v("score_filter", score_filter, "offline removal of low-score tracks (AB3DMOT post-processing)");
    v("eval", eval, "evaluation");
    v("report", report, "run report");
  }
  void validate() const {
    prefixed("tracker.", [&] { tracker.validate(); });
    prefixed("kitti.", [&] { kitti.validate(); });
    prefixed("sim.", [&] { sim.validate(); });
    require(pose_max_time_diff >= 0.0, "pose_max_time_diff", "must be >= 0");
    prefixed("score_filter.", [&] { score_filter.validate(); });
    prefixed("eval.", [&] { eval.validate(); });
    prefixed("report.", [&] { report.validate(); });
  }

 private:
  // A nested config's error with the full key ("tracker.car.max_age").
  template <class F>
  static void prefixed(const std::string& prefix, F&& validate) {
    try {
      validate();
    } catch (const ConfigError& e) {
      const std::string what = e.what();
      const std::string head = e.field() + ": ";
      throw ConfigError(prefix + e.field(), what.rfind(head, 0) == 0 ? what.substr(head.size()) : what);
    }
  }
};

namespace {

struct Opts {
  CommonOptions common;
  std::string kitti;
  std::vector<std::string> sequences;
  std::vector<std::string> sim_dirs;
  std::vector<std::string> sim_scenes;
  std::vector<std::size_t> sim_seeds{1};
  std::string detections, calib, labels;
  std::string poses = "oxts";
  std::string method = "lio_track";
  std::string tracker_preset = "kitti_pointrcnn";
  bool ablation = false;
  std::vector<std::string> methods{"lio_track", "no_ndd", "no_eskf", "no_eskf_no_ndd", "ab3dmot"};
  std::string out;
  bool no_report = false;
};

TrackerMethod parse_method(const std::string& name, const char* option) {
  for (const auto& [m, n] : kTrackerMethodNames) {
    if (n == name) return m;
  }
  throw ConfigError(option, "unknown method '" + name + "' (expected lio_track|no_eskf|no_ndd|no_eskf_no_ndd|ab3dmot)");
}

/// Defaults with the method's preset and the scene's scenario, then --config and --set.
TrackCommandConfig make_config(const Opts& o, TrackerMethod method, const std::string& scene) {
  TrackCommandConfig c;
  if (o.tracker_preset == "kitti_pointrcnn") c.tracker = TrackerConfig::kitti_pointrcnn(method);
  else if (o.tracker_preset == "default") c.tracker = TrackerConfig::preset(method);
  else throw ConfigError("--tracker-preset", "unknown preset '" + o.tracker_preset + "' (kitti_pointrcnn|default)");
  if (!scene.empty()) c.sim = scenario_preset(parse_scene(scene));
  load_config(c, o.common.config_files, o.common.sets);
  c.tracker.method = method;
  return c;
}

std::vector<TrackInput> load_inputs(const Opts& o, const TrackCommandConfig& base) {
  const PoseSource poses{o.poses, base.pose_max_time_diff};
  const WarningSink warnings = log_warnings("track");
  std::vector<TrackInput> inputs;
  if (!o.kitti.empty()) {
    if (o.sequences.empty()) throw ConfigError("--sequence", "give the KITTI sequence(s) to track with --kitti");
    for (const std::string& s : o.sequences) {
      spdlog::info("reading KITTI {} sequence {}", o.kitti, s);
      inputs.push_back(load_kitti_input(o.kitti, s, base.kitti, poses, warnings));
    }
  } else if (!o.sequences.empty()) {
    throw ConfigError("--sequence", "needs --kitti DIR");
  }
  for (const std::string& d : o.sim_dirs) {
    spdlog::info("reading simulated sequence {}", d);
    inputs.push_back(load_sim_input(d, poses, warnings));
  }
  for (const std::string& scene : o.sim_scenes) {
    for (const std::size_t seed : o.sim_seeds) {
      TrackCommandConfig c = make_config(o, TrackerMethod::LioTrack, scene);
      c.sim.seed = seed;
      spdlog::info("simulating {} seed {} ({} frames)", scene, seed, c.sim.num_frames());
      inputs.push_back(simulate_input(c.sim, poses, c.sim_cheap_lidar));
    }
  }
  if (!o.detections.empty()) {
    if (o.calib.empty()) throw ConfigError("--calib", "--detections needs the calib file of its sequence");
    inputs.push_back(load_detections_input(o.detections, o.calib, o.labels, base.kitti.frame_period, poses, warnings));
  } else if (!o.labels.empty()) {
    throw ConfigError("--labels", "needs --detections FILE");
  }
  if (inputs.empty()) {
    throw ConfigError("input", "give --kitti DIR --sequence S, --sim DIR, --sim-scene NAME or --detections FILE");
  }
  if (o.poses != "oxts" && o.poses != "gt" && o.poses != "none" && inputs.size() > 1) {
    throw ConfigError("--poses", "a pose file belongs to one sequence; give one input");
  }
  // Unique output names.
  std::map<std::string, int> seen;
  for (TrackInput& in : inputs) {
    const int k = seen[in.name]++;
    if (k > 0) in.name += "-" + std::to_string(k + 1);
  }
  return inputs;
}

/// The MOT sequences of one kind (KITTI or simulator) evaluated together.
std::optional<MotResult> combined_mot(const std::vector<TrackInput>& inputs, const std::vector<TrackRun>& runs,
                                      InputKind kind, const TrackEvalConfig& eval, const WarningSink& warnings) {
  std::vector<MotSequence> seqs;
  const MotConfig mot = eval.mot_for(kind);
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const bool same = inputs[i].kind == kind || (kind == InputKind::Kitti && inputs[i].kind == InputKind::Detections);
    if (same && inputs[i].has_gt()) seqs.push_back(mot_sequence(inputs[i], runs[i], mot, eval.sim_max_occlusion));
  }
  if (seqs.empty()) return std::nullopt;
  return evaluate_mot(seqs, mot, warnings);
}

/// Per-kind "combined" rows when more than one sequence was tracked.
void add_combined_rows(std::vector<ResultRow>& rows, const std::vector<TrackInput>& inputs,
                       const std::vector<TrackRun>& runs, const std::vector<ResultRow>& per_sequence,
                       const std::string& method, const TrackEvalConfig& eval, const WarningSink& warnings) {
  if (inputs.size() < 2) return;
  for (const InputKind kind : {InputKind::Kitti, InputKind::Simulator}) {
    std::vector<ReferenceFreeResult> rf;
    ResultRow row;
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      const bool same = inputs[i].kind == kind || (kind == InputKind::Kitti && inputs[i].kind == InputKind::Detections);
      if (!same) continue;
      rf.push_back(per_sequence[i].reference_free);
      row.seconds += per_sequence[i].seconds;
      row.frames += per_sequence[i].frames;
    }
    if (rf.size() < 2) continue;
    row.sequence = kind == InputKind::Kitti ? "KITTI (all)" : "sim (all)";
    row.method = method;
    row.mot = combined_mot(inputs, runs, kind, eval, warnings);
    row.reference_free = combine(rf);
    rows.push_back(std::move(row));
  }
}

void write_text_file(const fs::path& path, const std::string& text) {
  if (path.has_parent_path()) fs::create_directories(path.parent_path());
  std::ofstream out(path);
  if (!out) throw InputError(path.string(), "cannot write the file");
  out << text;
}

report::MetricsTable mot_table(const ResultRow& row) {
  report::MetricsTable t;
  t.caption = "MOT metrics (" + row.sequence + ")";
  FlatMetrics m;
  if (row.mot) flatten(*row.mot, "", m);
  t.rows.push_back({row.method, m});
  for (const char* cls : {"car", "pedestrian", "cyclist"}) {
    for (const char* k : {"hota.hota", "hota.deta", "hota.assa", "clear.mota", "clear.motp", "clear.id_switches",
                          "clear.fragmentations", "identity.idf1", "amota.samota", "clear.gt_objects"}) {
      t.only.push_back(std::string(cls) + "." + k);
    }
  }
  return t;
}

report::MetricsTable rf_table(const ResultRow& row) {
  report::MetricsTable t;
  t.caption = "Reference-free metrics (seed 000, Table III)";
  FlatMetrics m;
  flatten(row.reference_free, "", m);
  t.rows.push_back({row.method, m});
  return t;
}

void write_run_report(const fs::path& dir, const TrackInput& input, const TrackRun& run, const ResultRow& row,
                      const TrackCommandConfig& cfg) {
  report::RunReport r;
  r.title = "liotrack track " + input.name + " (" + row.method + ")";
  r.command_line = command_line();
  r.config_yaml = dump_yaml(cfg);
  r.version = LIOTRACK_GIT_DESCRIBE;
  r.tracking.tracks = run.tracks_world;
  r.tracking.frame_times = input.stamps;
  if (row.mot) r.tracking.tables.push_back(mot_table(row));
  r.tracking.tables.push_back(rf_table(row));
  if (run.world_frame) {
    Trajectory ego;
    for (std::size_t i = 0; i < input.frames(); ++i) {
      if (input.T_world_lidar[i]) ego.push_back(input.stamps[i], *input.T_world_lidar[i]);
    }
    if (input.poses_source == "oxts" || input.poses_source == "gt") r.trajectory.ground_truth = ego;
    else r.trajectory.estimate = ego;
  }
  for (std::size_t i = 0; i < run.frame_seconds.size(); ++i) r.timing.add(i, "tracking", run.frame_seconds[i]);
  r.peak_memory_bytes = report::peak_memory_bytes();
  r.notes.push_back(std::string("tracking frame: ") +
                    (run.world_frame ? "world (ego poses: " + input.poses_source + ")" : "LiDAR (no ego poses)"));
  if (row.mot) {
    r.notes.push_back(input.kind == InputKind::Simulator
                          ? "MOT metrics: 3D IoU >= 0.25, every simulated object within range (MotConfig::simulator)"
                          : "MOT metrics: eval.preset (default: KITTI rules, 2D IoU >= 0.5 of the image boxes)");
  }
  report::write_report(r, dir, cfg.report, log_warnings("report"));
}

void run_track(const Opts& o) {
  const TrackerMethod method = parse_method(o.method, "--method");
  TrackCommandConfig cfg = make_config(o, method, o.sim_scenes.empty() ? "" : o.sim_scenes.front());
  if (o.common.print_config) {
    std::fputs(dump_yaml(cfg).c_str(), stdout);
    return;
  }
  const std::vector<TrackInput> inputs = load_inputs(o, cfg);
  const fs::path out = o.out;
  const WarningSink warnings = log_warnings("track");
  std::vector<TrackRun> runs;
  std::vector<ResultRow> rows;
  std::size_t total = 0;
  for (const TrackInput& in : inputs) total += in.frames();
  Progress progress("track", total, o.common.verbose);
  std::size_t done = 0;
  for (const TrackInput& in : inputs) {
    TrackRun run = run_tracker(in, cfg.tracker, warnings);
    if (cfg.score_filter.enabled(method)) {
      const std::size_t n = apply_score_filter(run, cfg.score_filter);
      spdlog::info("{}: {} tracks below the mean-score thresholds removed (score_filter)", in.name, n);
    }
    done += in.frames();
    progress.update(done);
    const SequenceMetrics m = evaluate_run(in, run, cfg.eval, log_warnings("eval"));
    ResultRow row{in.name, o.method, m.mot, m.reference_free, run.seconds, in.frames()};
    const fs::path seq_dir = out / in.name;
    if (in.camera) {
      write_tracks_kitti(out / "label_02" / (in.name + ".txt"), run, *in.camera);
    } else {
      spdlog::warn("{}: no camera, no KITTI-format tracks written", in.name);
    }
    write_tracks_csv(seq_dir / "tracks.csv", in, run);
    write_index_map(seq_dir / "index_map", in, run, cfg.report.figure_width, cfg.report.figure_height);
    if (!o.no_report) write_run_report(seq_dir / "report", in, run, row, cfg);
    rows.push_back(std::move(row));
    runs.push_back(std::move(run));
  }
  progress.finish();
  const std::vector<ResultRow> per_sequence = rows;
  add_combined_rows(rows, inputs, runs, per_sequence, o.method, cfg.eval, log_warnings("eval"));
  std::fputs(render_text(rows).c_str(), stdout);
  write_text_file(out / "metrics.json", render_json(rows));
  write_text_file(out / "metrics.md", render_markdown(rows, "liotrack track (" + o.method + ")"));
  write_text_file(out / "config.yaml", dump_yaml(cfg));
}

void run_ablation(const Opts& o) {
  std::vector<TrackerMethod> methods;
  for (const std::string& m : o.methods) methods.push_back(parse_method(m, "--methods"));
  const std::string scene = o.sim_scenes.empty() ? "" : o.sim_scenes.front();
  const TrackCommandConfig base = make_config(o, methods.front(), scene);
  if (o.common.print_config) {
    std::fputs(dump_yaml(base).c_str(), stdout);
    return;
  }
  const std::vector<TrackInput> inputs = load_inputs(o, base);
  const fs::path out = o.out;
  const WarningSink warnings = log_warnings("track");
  std::vector<ResultRow> per_sequence_all;
  std::vector<ResultRow> combined_all;
  std::size_t total = 0;
  for (const TrackInput& in : inputs) total += in.frames() * methods.size();
  Progress progress("ablation", total, o.common.verbose);
  std::size_t done = 0;
  for (std::size_t k = 0; k < methods.size(); ++k) {
    const TrackCommandConfig cfg = make_config(o, methods[k], scene);
    std::vector<TrackRun> runs;
    std::vector<ResultRow> rows;
    for (const TrackInput& in : inputs) {
      TrackRun run = run_tracker(in, cfg.tracker, warnings);
      if (cfg.score_filter.enabled(methods[k])) apply_score_filter(run, cfg.score_filter);
      done += in.frames();
      progress.update(done);
      const SequenceMetrics m = evaluate_run(in, run, cfg.eval, log_warnings("eval"));
      if (in.camera) write_tracks_kitti(out / o.methods[k] / "label_02" / (in.name + ".txt"), run, *in.camera);
      rows.push_back({in.name, o.methods[k], m.mot, m.reference_free, run.seconds, in.frames()});
      runs.push_back(std::move(run));
    }
    std::vector<ResultRow> combined;
    add_combined_rows(combined, inputs, runs, rows, o.methods[k], cfg.eval, log_warnings("eval"));
    per_sequence_all.insert(per_sequence_all.end(), rows.begin(), rows.end());
    combined_all.insert(combined_all.end(), combined.begin(), combined.end());
  }
  progress.finish();
  // Rows grouped by sequence (the methods side by side), the combined rows last.
  std::vector<ResultRow> rows;
  for (const TrackInput& in : inputs) {
    for (const ResultRow& r : per_sequence_all) {
      if (r.sequence == in.name) rows.push_back(r);
    }
  }
  for (const char* name : {"KITTI (all)", "sim (all)"}) {
    for (const ResultRow& r : combined_all) {
      if (r.sequence == name) rows.push_back(r);
    }
  }
  std::fputs(render_text(rows).c_str(), stdout);
  write_text_file(out / "ablation.json", render_json(rows));
  write_text_file(out / "ablation.md", render_markdown(rows, "Ablation (seed 000, Table III)"));
  write_text_file(out / "config.yaml", dump_yaml(base));
}

}  // namespace

void register_track(CLI::App& app) {
  auto o = std::make_shared<Opts>();
  auto* cmd = app.add_subcommand(
      "track", "3D multi-object tracking of detections (+ ego poses): tracks, index map, report, metrics");
  cmd->add_option("--kitti", o->kitti, "KITTI tracking root (training/, detections/)")->check(CLI::ExistingDirectory);
  cmd->add_option("--sequence", o->sequences, "KITTI sequence(s), e.g. 0000 (repeatable or comma-separated)")
      ->delimiter(',');
  cmd->add_option("--sim", o->sim_dirs, "simulator output folder(s) (liotrack sim)")->check(CLI::ExistingDirectory);
  cmd->add_option("--sim-scene", o->sim_scenes, "simulate in memory: urban|highway|intersection|harbour (sim.* keys)")
      ->delimiter(',');
  cmd->add_option("--sim-seed", o->sim_seeds, "seed(s) of --sim-scene, comma-separated (over sim.seed)")
      ->delimiter(',');
  cmd->add_option("--detections", o->detections, "AB3DMOT-format detections file")->check(CLI::ExistingFile);
  cmd->add_option("--calib", o->calib, "KITTI calib file of --detections")->check(CLI::ExistingFile);
  cmd->add_option("--labels", o->labels, "label_02 ground truth of --detections (optional)")->check(CLI::ExistingFile);
  cmd->add_option("--poses", o->poses,
                  "ego poses: oxts|gt (the data set's), none (LiDAR-frame tracking), or a TUM/KITTI file of "
                  "T_world_lidar");
  cmd->add_option("--method", o->method, "lio_track|no_eskf|no_ndd|no_eskf_no_ndd|ab3dmot (TrackerConfig::preset)");
  cmd->add_option("--tracker-preset", o->tracker_preset,
                  "kitti_pointrcnn (TrackerConfig::kitti_pointrcnn, tuned on KITTI) or default (::preset)");
  cmd->add_flag("--ablation", o->ablation, "run every --methods on every input and write ablation.{json,md}");
  cmd->add_option("--methods", o->methods, "methods of --ablation (comma-separated)")->delimiter(',');
  cmd->add_option("--out", o->out, "output folder")->required()->check(output_folder());
  cmd->add_flag("--no-report", o->no_report, "skip the HTML run report");
  add_common_options(*cmd, o->common);
  add_config_help<TrackCommandConfig>(*cmd);
  cmd->callback([o] {
    setup_logging(o->common);
    if (o->ablation) run_ablation(*o);
    else run_track(*o);
  });
}

}  // namespace liotrack::cli
