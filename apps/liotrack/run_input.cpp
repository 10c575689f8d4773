#include "run_input.hpp"

#include <filesystem>
#include <sstream>

#include "liotrack/core/errors.hpp"
#include "liotrack/io/sim_layout.hpp"
#include "liotrack/sim/sim_dataset.hpp"
#ifdef LIOTRACK_HAVE_ROSBAG
#include "liotrack/rosbag/rosbag_dataset.hpp"
#endif

namespace liotrack::cli {

void add_input_options(CLI::App& cmd, InputOptions& o) {
  cmd.add_option("--kitti", o.kitti, "KITTI tracking root (…/kitti-tracking), with --sequence")
      ->check(CLI::ExistingDirectory);
  cmd.add_option("--sequence", o.sequence, "KITTI tracking sequence")->capture_default_str();
  cmd.add_option("--kitti-raw", o.kitti_raw, "KITTI raw drive folder (…_sync); set kitti_raw.calib_file")
      ->check(CLI::ExistingDirectory);
  cmd.add_option("--sim", o.sim, "a folder written by `liotrack sim`")->check(CLI::ExistingDirectory);
  cmd.add_option("--sim-scene", o.sim_scene, "simulate this scene in memory: urban|highway|intersection|harbour")
      ->check(CLI::IsMember({"urban", "highway", "intersection", "harbour"}));
  cmd.add_option("--frames", o.frames, "use the first N frames (0 = all)")->check(CLI::Range(0, 1000000));
#ifdef LIOTRACK_HAVE_ROSBAG
  cmd.add_option("--bag", o.bag, "a ROS 1 bag (topics: bag.lidar_topic, bag.imu_topic, ...)")
      ->check(CLI::ExistingFile);
#endif
}

InputKind2 input_kind(const InputOptions& o) {
  int n = 0;
  InputKind2 kind = InputKind2::Kitti;
  if (!o.kitti.empty()) ++n, kind = InputKind2::Kitti;
  if (!o.kitti_raw.empty()) ++n, kind = InputKind2::KittiRaw;
  if (!o.sim.empty()) ++n, kind = InputKind2::SimLayout;
  if (!o.sim_scene.empty()) ++n, kind = InputKind2::SimScene;
  if (!o.bag.empty()) ++n, kind = InputKind2::Bag;
  if (n != 1) {
    throw ConfigError("input", "give exactly one input: --kitti DIR, --kitti-raw DIR, --sim DIR, --sim-scene NAME"
#ifdef LIOTRACK_HAVE_ROSBAG
                               " or --bag FILE"
#endif
    );
  }
  return kind;
}

SceneKind parse_scene(const std::string& name, const std::string& option) {
  for (const auto& [k, n] : kSceneKindNames) {
    if (n == name) return k;
  }
  throw ConfigError(option, "unknown scene '" + name + "' (expected urban|highway|intersection|harbour)");
}

void apply_scene_preset(const InputOptions& o, InputConfig& config) {
  if (!o.sim_scene.empty()) config.sim = scenario_preset(parse_scene(o.sim_scene));
}

namespace {

// Limits a data set to its first n frames.
class FirstFrames : public Dataset {
 public:
  FirstFrames(std::unique_ptr<Dataset> inner, std::size_t n) : inner_(std::move(inner)), info_(inner_->info()) {
    info_.num_frames = std::min(n, info_.num_frames);
  }
  [[nodiscard]] const DatasetInfo& info() const override { return info_; }
  [[nodiscard]] const Calibration& calibration() const override { return inner_->calibration(); }
  [[nodiscard]] Frame frame(std::size_t i) const override { return inner_->frame(i); }

 private:
  std::unique_ptr<Dataset> inner_;
  DatasetInfo info_;
};

}  // namespace

std::unique_ptr<Dataset> open_input(const InputOptions& o, const InputConfig& config, const WarningSink& warnings) {
  std::unique_ptr<Dataset> ds;
  switch (input_kind(o)) {
    case InputKind2::Kitti:
      ds = std::make_unique<KittiTrackingDataset>(o.kitti, o.sequence, config.kitti, warnings);
      break;
    case InputKind2::KittiRaw:
      ds = std::make_unique<KittiRawDataset>(o.kitti_raw, config.kitti_raw, warnings);
      break;
    case InputKind2::SimLayout:
      ds = std::make_unique<SimLayoutDataset>(o.sim, warnings);
      break;
    case InputKind2::SimScene: {
      ScenarioConfig sc = config.sim;
      if (o.frames > 0 && set_duration(sc, static_cast<double>(o.frames) / sc.rate)) {
        std::ostringstream os;
        os << "--frames " << o.frames << ": the intersection's wait is shortened to " << sc.ego_stop_duration
           << " s (half the sequence) so that the ego still drives on";
        warn(warnings, os.str());
      }
      ds = std::make_unique<SimDataset>(std::make_shared<Simulator>(sc));
      break;
    }
    case InputKind2::Bag:
#ifdef LIOTRACK_HAVE_ROSBAG
      ds = std::make_unique<RosbagDataset>(o.bag, config.bag, warnings);
      break;
#else
      throw ConfigError("--bag", "this build has no ROS bag support (libroslz4-dev was not found)");
#endif
  }
  if (o.frames > 0 && o.frames < ds->size()) ds = std::make_unique<FirstFrames>(std::move(ds), o.frames);
  return ds;
}

std::string input_name(const InputOptions& o) {
  switch (input_kind(o)) {
    case InputKind2::Kitti: return o.sequence;
    case InputKind2::KittiRaw: return std::filesystem::path(o.kitti_raw).filename().string();
    case InputKind2::SimLayout: return std::filesystem::path(o.sim).filename().string();
    case InputKind2::SimScene: return o.sim_scene;
    case InputKind2::Bag: return std::filesystem::path(o.bag).stem().string();
  }
  return "run";
}

}  // namespace liotrack::cli
