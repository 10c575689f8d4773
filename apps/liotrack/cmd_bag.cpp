// ROS 1 bags on the command line:
//   `liotrack info FILE.bag`   topics, types, message counts, rates and the time span;
//   `liotrack convert kitti|kitti-raw|sim ... --out-bag F`   a data set written as a bag that
//   `liotrack run --bag F` reads back (sweeps, IMU, GNSS, ground truth, detections, tf_static).
#include <cstdio>

#include "commands.hpp"
#include "common.hpp"
#include "progress.hpp"
#include "run_input.hpp"

#ifdef LIOTRACK_HAVE_ROSBAG
#include "liotrack/rosbag/bag_info.hpp"
#include "liotrack/rosbag/convert.hpp"
#endif

namespace liotrack::cli {

#ifdef LIOTRACK_HAVE_ROSBAG

namespace {

/// What `convert` takes from --config/--set: the input's keys and the bag's topics.
struct ConvertRunConfig {
  InputConfig input;
  ConvertConfig convert;

  template <class V>
  void fields(V& v) {
    v("input", input, "the data set");
    v("convert", convert, "topics, frames and stamps of the bag");
  }
  void validate() const {
    input.validate();
    convert.validate();
  }
};

struct ConvertOpts {
  CommonOptions common;
  InputOptions input;
  std::string out_bag;
};

void add_convert_source(CLI::App& parent, const std::string& name, const std::string& help,
                        const std::function<void(CLI::App&, ConvertOpts&)>& add_options) {
  auto o = std::make_shared<ConvertOpts>();
  auto* cmd = parent.add_subcommand(name, help);
  add_options(*cmd, *o);
  cmd->add_option("--frames", o->input.frames, "convert the first N frames (0 = all)")->check(CLI::Range(0, 1000000));
  cmd->add_option("--out-bag", o->out_bag, "the bag to write")->required()->check(output_file());
  add_common_options(*cmd, o->common);
  add_config_help<ConvertRunConfig>(*cmd);
  const bool kitti_tracking = name == "kitti";
  cmd->callback([o, kitti_tracking] {
    setup_logging(o->common);
    ConvertRunConfig cfg;
    apply_scene_preset(o->input, cfg.input);
    // KITTI tracking frames are stamped from 0 s; ROS time is unsigned and rosbag's C++ tools
    // skip a record time of 0, so these bags start at 1317000000 s (read them back with
    // --set bag.time_offset=-1317000000 to get the original stamps).
    if (kitti_tracking) cfg.convert.time_offset = 1317000000.0;
    if (!resolve_config(cfg, o->common)) return;
    const auto warnings = log_warnings("convert");
    const auto dataset = open_input(o->input, cfg.input, warnings);
    Progress progress("convert", dataset->size(), o->common.verbose);
    const ConvertStats s = convert_to_bag(*dataset, o->out_bag, cfg.convert, warnings,
                                          [&](std::size_t i, std::size_t) { progress.update(i + 1); });
    progress.finish();
    std::printf("%s: %zu frames (%zu points), %zu IMU, %zu GNSS, %zu ground-truth poses, %zu detection arrays; "
                "%zu messages, %.1f MB\n",
                o->out_bag.c_str(), s.frames, s.points, s.imu, s.gnss, s.gt, s.detections, s.messages,
                static_cast<double>(s.bytes) / 1e6);
  });
}

}  // namespace

void register_bag(CLI::App& app) {
  {
    struct Opts {
      CommonOptions common;
      std::string bag;
    };
    auto o = std::make_shared<Opts>();
    auto* cmd = app.add_subcommand("info", "list a ROS 1 bag: topics, types, message counts, rates, time span");
    cmd->add_option("bag", o->bag, "the bag")->required()->check(CLI::ExistingFile);
    add_common_options(*cmd, o->common);
    cmd->callback([o] {
      setup_logging(o->common);
      const BagInfo info = read_bag_info(o->bag, log_warnings("info"));
      std::string text = format_bag_info(info);
      if (!text.empty() && text.back() != '\n') text += '\n';
      std::fputs(text.c_str(), stdout);
    });
  }
  auto* convert = app.add_subcommand("convert", "write a data set as a ROS 1 bag (read back by `run --bag`)");
  convert->require_subcommand(1);
  add_convert_source(*convert, "kitti", "a KITTI tracking sequence (sweeps, OXTS as Imu/NavSatFix, ground truth)",
                     [](CLI::App& cmd, ConvertOpts& o) {
                       cmd.add_option("--data", o.input.kitti, "KITTI tracking root (…/kitti-tracking)")
                           ->required()
                           ->check(CLI::ExistingDirectory);
                       cmd.add_option("--sequence", o.input.sequence, "sequence")->capture_default_str();
                     });
  add_convert_source(*convert, "kitti-raw", "a KITTI raw drive (…_sync; set input.kitti_raw.calib_file)",
                     [](CLI::App& cmd, ConvertOpts& o) {
                       cmd.add_option("--data", o.input.kitti_raw, "the drive folder")->required()->check(CLI::ExistingDirectory);
                     });
  add_convert_source(*convert, "sim", "a simulated sequence: a `liotrack sim` folder or a scene simulated in memory",
                     [](CLI::App& cmd, ConvertOpts& o) {
                       auto* dir = cmd.add_option("--sim", o.input.sim, "a folder written by `liotrack sim`")
                                       ->check(CLI::ExistingDirectory);
                       auto* scene = cmd.add_option("--scene", o.input.sim_scene, "urban|highway|intersection|harbour")
                                         ->check(CLI::IsMember({"urban", "highway", "intersection", "harbour"}));
                       dir->excludes(scene);
                       scene->excludes(dir);
                     });
}

#else

void register_bag(CLI::App&) {}  // built without libroslz4-dev: no bag commands

#endif

}  // namespace liotrack::cli
