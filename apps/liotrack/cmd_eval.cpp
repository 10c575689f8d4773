// `liotrack eval traj` and `liotrack eval mot`: the metrics of eval/ on files.
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "commands.hpp"
#include "common.hpp"
#include "liotrack/eval/flat_metrics.hpp"
#include "liotrack/io/kitti_calib.hpp"
#include "liotrack/io/kitti_label.hpp"
#include "liotrack/io/trajectory_io.hpp"
#include "table.hpp"
#include "track_input.hpp"

namespace liotrack::cli {

/// Options of `eval traj`, all reachable from YAML / --set.
struct EvalTrajConfig {
  ApeConfig ape;                       ///< APE is reported without and with this alignment
  RpeConfig rpe;
  KittiOdometryConfig kitti;
  double period = 0.1;                 ///< s, frame spacing of KITTI-format files without times

  EvalTrajConfig() { ape.alignment = Alignment::SE3; }
  template <class V>
  void fields(V& v) {
    v("ape", ape, "absolute pose error (also reported unaligned)");
    v("rpe", rpe, "relative pose error");
    v("kitti", kitti, "KITTI odometry segments");
    v("period", period, "s, frame spacing for KITTI pose files without a times file");
  }
  void validate() const {
    ape.validate();
    rpe.validate();
    kitti.validate();
    require(period > 0.0, "period", "must be > 0");
  }
};

struct EvalMotConfig {
  MotConfig mot;
  template <class V>
  void fields(V& v) {
    v("mot", mot, "matching and KITTI rules");
  }
  void validate() const { mot.validate(); }
};

namespace {

}  // namespace

Trajectory read_trajectory_file(const std::string& path, const std::string& times, double period) {
  const std::size_t cols = pose_file_columns(path);
  if (cols == 8) return read_tum(path);
  if (cols == 12) {
    return read_kitti_trajectory(path, times.empty() ? std::vector<double>{} : read_times(times), period);
  }
  throw InputError(path, 1, "expected 8 columns (TUM: t x y z qx qy qz qw) or 12 (KITTI: 3x4 pose), found " +
                                std::to_string(cols));
}


void add_stats_row(TextTable& t, const std::string& name, const ErrorStats& s, int digits = 3) {
  t.rows.push_back({name, std::to_string(s.count), fmt_num(s.rmse, digits), fmt_num(s.mean, digits),
                    fmt_num(s.median, digits), fmt_num(s.std, digits), fmt_num(s.max, digits)});
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  if (!out) throw InputError(path, "cannot write the file");
  out << text;
}

namespace {

void register_eval_traj(CLI::App& parent) {
  struct Opts {
    CommonOptions common;
    std::string gt, est, gt_times, est_times, json;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = parent.add_subcommand("traj", "trajectory error: APE, RPE, KITTI odometry error, end drift");
  cmd->add_option("--gt", o->gt, "reference trajectory (TUM, or KITTI 3x4 poses)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--est", o->est, "estimated trajectory (TUM, or KITTI 3x4 poses)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--gt-times", o->gt_times, "times file of a KITTI-format reference")->check(CLI::ExistingFile);
  cmd->add_option("--est-times", o->est_times, "times file of a KITTI-format estimate")->check(CLI::ExistingFile);
  cmd->add_option("--json", o->json, "write every number as JSON to this file")->check(output_file());
  add_common_options(*cmd, o->common);
  add_config_help<EvalTrajConfig>(*cmd);
  cmd->callback([o] {
    setup_logging(o->common);
    EvalTrajConfig cfg;
    if (!resolve_config(cfg, o->common)) return;
    const Trajectory gt = read_trajectory_file(o->gt, o->gt_times, cfg.period);
    const Trajectory est = read_trajectory_file(o->est, o->est_times, cfg.period);

    // The metrics' own errors (no pair of stamps, too few pairs to align) name neither file:
    // they get both, with their time spans, which shows a unit or offset mismatch at once.
    const auto span = [](const Trajectory& t) {
      return t.empty() ? std::string("no poses")
                       : std::to_string(t.size()) + " poses, " + fmt_num(t[0].t, 3) + " to " + fmt_num(t[t.size() - 1].t, 3) +
                             " s";
    };
    const auto scored = [&](auto&& f) {
      try {
        return f();
      } catch (const std::invalid_argument& e) {
        throw InputError(o->est, std::string(e.what()) + " (estimate: " + span(est) + "; reference " + o->gt + ": " +
                                     span(gt) + ")");
      }
    };
    ApeConfig unaligned = cfg.ape;
    unaligned.alignment = Alignment::None;
    const ApeResult ape_raw = scored([&] { return evaluate_ape(gt, est, unaligned); });
    const ApeResult ape = scored([&] { return evaluate_ape(gt, est, cfg.ape); });
    const RpeResult rpe = scored([&] { return evaluate_rpe(gt, est, cfg.rpe); });
    const KittiOdometryResult kitti = scored([&] { return evaluate_kitti_odometry(gt, est, cfg.kitti); });
    const EndDriftResult drift = scored([&] { return evaluate_end_drift(gt, est); });

    TextTable t{{"error", "pairs", "rmse", "mean", "median", "std", "max"}, {}};
    std::string align_name;
    for (const auto& [a, n] : kAlignmentNames)
      if (a == cfg.ape.alignment) align_name = std::string(n);
    if (!ape.alignment.rotation_determined) {
      const Vec3& e = ape.alignment.reference_extent;
      spdlog::warn("eval traj: the reference positions are nearly on a line (extents {:.2f} / {:.3f} / {:.3f} m): the {} "
                   "fit's roll about it follows the noise, so its aligned rotation errors are not the estimate's "
                   "(--set ape.alignment=origin anchors the reference at the first pose instead)",
                   e[0], e[1], e[2], align_name);
    }
    add_stats_row(t, "APE translation [m]", ape_raw.translation);
    add_stats_row(t, "APE rotation [deg]", ape_raw.rotation);
    add_stats_row(t, "APE translation [m], " + align_name + "-aligned", ape.translation);
    add_stats_row(t, "APE rotation [deg], " + align_name + "-aligned", ape.rotation);
    const std::string d = fmt_num(cfg.rpe.delta, cfg.rpe.delta_unit == DeltaUnit::Frames ? 0 : 1) +
                          (cfg.rpe.delta_unit == DeltaUnit::Frames ? " frame" : " m");
    add_stats_row(t, "RPE translation [m] per " + d, rpe.translation, 4);
    add_stats_row(t, "RPE rotation [deg] per " + d, rpe.rotation, 4);
    std::string out = t.render();
    if (kitti.has_segments()) {
      out += "KITTI odometry error: translation " + fmt_num(kitti.translation_percent, 3) + " %, rotation " +
             fmt_num(kitti.rotation_deg_per_m, 5) + " deg/m over " + std::to_string(kitti.segments.size()) +
             " segments\n";
    } else {
      out += "KITTI odometry error: no segment (reference path " + fmt_num(kitti.path_length, 1) +
             " m is shorter than every segment length; set kitti.lengths)\n";
    }
    out += "end drift: " + fmt_num(drift.translation, 3) + " m, " + fmt_num(drift.percent, 3) +
           " % of " + fmt_num(drift.path_length, 1) + " m\n";
    if (ape.unmatched_est || ape.unmatched_ref) {
      spdlog::warn("{} reference and {} estimated poses have no partner within {} s", ape.unmatched_ref,
                   ape.unmatched_est, cfg.ape.association.max_time_diff);
    }
    std::fputs(out.c_str(), stdout);
    if (!o->json.empty()) {
      FlatMetrics m;
      flatten(ape_raw, "ape_unaligned", m);
      flatten(ape, "ape", m);
      flatten(rpe, "rpe", m);
      flatten(kitti, "kitti", m);
      flatten(drift, "end_drift", m);
      write_text(o->json, to_json(m));
    }
  });
}

void register_eval_mot(CLI::App& parent) {
  struct Opts {
    CommonOptions common;
    std::vector<std::string> gt, tracks, calib;
    std::vector<int> frames;
    std::string json;
  };
  auto o = std::make_shared<Opts>();
  auto* cmd = parent.add_subcommand(
      "mot", "multi-object tracking metrics: HOTA, CLEAR MOT, IDF1, sAMOTA (KITTI label_02 files)");
  cmd->add_option("--gt", o->gt, "ground-truth label_02 file(s), one per sequence")->required()->check(CLI::ExistingFile);
  cmd->add_option("--tracks", o->tracks, "tracker output in label_02 format with scores, same order")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--calib", o->calib, "calib file(s), needed for the 3D similarities (mot.similarity)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--frames", o->frames,
                  "frames of each sequence, one per --gt file (the seqmap's length; default: the largest frame "
                  "index in the two files + 1)")
      ->check(CLI::Range(1, 1000001));
  cmd->add_option("--json", o->json, "write every number as JSON to this file")->check(output_file());
  add_common_options(*cmd, o->common);
  add_config_help<EvalMotConfig>(*cmd);
  cmd->callback([o] {
    setup_logging(o->common);
    EvalMotConfig cfg;
    if (!resolve_config(cfg, o->common)) return;
    if (o->gt.size() != o->tracks.size()) {
      throw ConfigError("--tracks", "give one tracks file per --gt file");
    }
    if (!o->frames.empty() && o->frames.size() != o->gt.size()) {
      throw ConfigError("--frames", "give one frame count per --gt file");
    }
    const bool needs_3d = cfg.mot.similarity != MotSimilarity::Iou2d;
    if (needs_3d && o->calib.size() != o->gt.size()) {
      throw ConfigError("--calib", "the 3D similarities need one calib file per sequence");
    }
    std::vector<MotSequence> sequences;
    for (std::size_t s = 0; s < o->gt.size(); ++s) {
      Camera camera;  // unused for 2D: boxes stay in camera coordinates
      if (!o->calib.empty()) camera = *to_calibration(read_kitti_calib(o->calib[s])).camera;
      const auto gt = read_kitti_labels(o->gt[s]);
      const auto tr = read_kitti_labels(o->tracks[s]);
      int gt_end = 0;  // frames each file reaches
      int tr_end = 0;
      for (const auto& l : gt) gt_end = std::max(gt_end, l.frame + 1);
      for (const auto& l : tr) tr_end = std::max(tr_end, l.frame + 1);
      const int frames = o->frames.empty() ? std::max(gt_end, tr_end) : o->frames[s];
      if (std::max(gt_end, tr_end) > frames) {
        const bool in_gt = gt_end >= tr_end;
        throw InputError(in_gt ? o->gt[s] : o->tracks[s], "has frame " + std::to_string((in_gt ? gt_end : tr_end) - 1) +
                                                              ", beyond --frames " + std::to_string(frames));
      }
      const auto gt_frames = kitti_labels_by_frame(gt, camera, static_cast<std::size_t>(frames));
      const auto tr_frames = kitti_labels_by_frame(tr, camera, static_cast<std::size_t>(frames));
      MotSequence seq(static_cast<std::size_t>(frames));
      for (std::size_t f = 0; f < seq.size(); ++f) {
        seq[f].gt = gt_frames[f];
        seq[f].tracks = tr_frames[f];
      }
      sequences.push_back(std::move(seq));
    }
    const MotResult r = [&] {
      try {
        return evaluate_mot(sequences, cfg.mot, log_warnings("eval mot"));
      } catch (const std::invalid_argument& e) {
        // "sequence N frame F: ..." (a repeated id, a non-finite box): name sequence N's files.
        const std::string what = e.what();
        std::size_t seq = 0;
        if (what.starts_with("sequence ")) seq = std::strtoul(what.c_str() + 9, nullptr, 10);
        if (seq >= o->gt.size()) seq = 0;
        const bool gt_side = what.find("ground-truth") != std::string::npos || what.find("DontCare") != std::string::npos;
        throw InputError(gt_side ? o->gt[seq] : o->tracks[seq],
                         what + (gt_side ? " (tracks " + o->tracks[seq] + ")" : " (ground truth " + o->gt[seq] + ")"));
      }
    }();
    TextTable t{{"class", "HOTA", "DetA", "AssA", "MOTA", "MOTP", "IDSW", "Frag", "MT", "ML", "IDF1", "sAMOTA"}, {}};
    for (const auto& c : r.classes) {
      t.rows.push_back({std::string(to_string(c.cls)), fmt_pct(c.trackeval.hota.hota), fmt_pct(c.trackeval.hota.deta),
                        fmt_pct(c.trackeval.hota.assa), fmt_pct(c.clear.mota), fmt_pct(c.clear.motp),
                        std::to_string(c.clear.id_switches), std::to_string(c.clear.fragmentations),
                        std::to_string(c.clear.mostly_tracked), std::to_string(c.clear.mostly_lost),
                        fmt_pct(c.trackeval.identity.idf1), c.amota ? fmt_pct(c.amota->samota) : "-"});
    }
    std::fputs(t.render().c_str(), stdout);
    if (!o->json.empty()) {
      FlatMetrics m;
      flatten(r, "mot", m);
      write_text(o->json, to_json(m));
    }
  });
}

}  // namespace

void register_eval(CLI::App& app) {
  auto* cmd = app.add_subcommand("eval", "evaluate results against ground truth");
  cmd->require_subcommand(1);
  register_eval_traj(*cmd);
  register_eval_mot(*cmd);
  register_eval_kitti(*cmd);
}

}  // namespace liotrack::cli
