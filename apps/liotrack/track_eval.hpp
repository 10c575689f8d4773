#pragma once
// Running the tracker on a TrackInput and scoring it: the MOT metrics against the ground truth
// (eval/mot_metrics.hpp: KITTI 2D rules for KITTI, 3D IoU for the simulator) and the
// reference-free metrics of seed 000, Table III (eval/reference_free.hpp), per sequence and
// combined over sequences. Used by `liotrack track` and its --ablation mode.

#include <cmath>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "liotrack/eval/mot_metrics.hpp"
#include "liotrack/eval/reference_free.hpp"
#include "liotrack/tracking/tracker_config.hpp"
#include "track_input.hpp"

namespace liotrack::cli {

/// Which MotConfig scores a sequence.
enum class MotPreset { Auto, Kitti2d, Kitti3d, Simulator, Custom };
inline constexpr EnumNames<MotPreset, 5> kMotPresetNames{{
    {MotPreset::Auto, "auto"},
    {MotPreset::Kitti2d, "kitti_2d"},
    {MotPreset::Kitti3d, "kitti_3d"},
    {MotPreset::Simulator, "simulator"},
    {MotPreset::Custom, "custom"},
}};

struct TrackEvalConfig {
  MotPreset preset = MotPreset::Auto;  ///< auto: kitti_2d for KITTI labels, simulator for simulated data
  MotConfig custom;                    ///< used when preset = custom
  ReferenceFreeConfig reference_free;  ///< on the tracks in the tracking frame (world with poses)
  int sim_max_occlusion = 2;  ///< simulated ground truth above this occlusion (3: no ray reaches it) is not counted

  template <class V>
  void fields(V& v) {
    v("preset", preset, "auto|kitti_2d|kitti_3d|simulator|custom", kMotPresetNames);
    v("custom", custom, "MOT matching when preset = custom");
    v("reference_free", reference_free, "reference-free metrics (seed 000, Table III)");
    v("sim_max_occlusion", sim_max_occlusion, "largest occlusion level (0-3) of counted simulated ground truth");
  }
  void validate() const {
    custom.validate();
    reference_free.validate();
    require(sim_max_occlusion >= 0 && sim_max_occlusion <= 3, "sim_max_occlusion", "must be in [0, 3]");
  }
  /// The MotConfig for a sequence of this kind.
  [[nodiscard]] MotConfig mot_for(InputKind kind) const;
};

/// AB3DMOT's confidence post-processing (its scripts/post_processing/trk_conf_threshold.py, used
/// for its KITTI HOTA / 2D results): every track whose mean score over the sequence is below its
/// class's threshold is removed. Offline: it needs the whole sequence. Thresholds: AB3DMOT's
/// get_threshold() for PointRCNN on KITTI (Car 3.240738, Pedestrian 2.683133, Cyclist 3.645319).
enum class ScoreFilterMode { Auto, On, Off };
inline constexpr EnumNames<ScoreFilterMode, 3> kScoreFilterModeNames{{
    {ScoreFilterMode::Auto, "auto"},
    {ScoreFilterMode::On, "on"},
    {ScoreFilterMode::Off, "off"},
}};

struct ScoreFilterConfig {
  ScoreFilterMode mode = ScoreFilterMode::Auto;  ///< auto: on for the ab3dmot method only
  double car = 3.240738;         ///< mean track score below which a Car/Van/Truck/Tram track is removed
  double pedestrian = 2.683133;  ///< the same for Pedestrian/Person_sitting
  double cyclist = 3.645319;     ///< the same for Cyclist (other classes are kept)

  template <class V>
  void fields(V& v) {
    v("mode", mode, "auto (ab3dmot only)|on|off", kScoreFilterModeNames);
    v("car", car, "mean-score threshold of car tracks");
    v("pedestrian", pedestrian, "mean-score threshold of pedestrian tracks");
    v("cyclist", cyclist, "mean-score threshold of cyclist tracks");
  }
  void validate() const {
    require(std::isfinite(car), "car", "must be finite");
    require(std::isfinite(pedestrian), "pedestrian", "must be finite");
    require(std::isfinite(cyclist), "cyclist", "must be finite");
  }
  [[nodiscard]] bool enabled(TrackerMethod method) const {
    return mode == ScoreFilterMode::On || (mode == ScoreFilterMode::Auto && method == TrackerMethod::Ab3dmot);
  }
};

/// One tracker run over a sequence.
struct TrackRun {
  std::vector<std::vector<Object3D>> tracks_lidar;  ///< per frame, LiDAR frame (image_box through the camera)
  std::vector<std::vector<Object3D>> tracks_world;  ///< per frame, tracking frame (world with poses)
  std::vector<std::vector<Object3D>> detections_world;  ///< the detections in the tracking frame
  bool world_frame = false;
  double seconds = 0.0;              ///< wall time of the tracker alone
  std::vector<double> frame_seconds; ///< the same per frame
  int skipped_detections = 0;
};

/// Runs a Tracker over every frame. Output objects get frame = frame index and, when the input
/// has a camera, image_box = project_box() of the LiDAR-frame box (nullopt outside the image).
[[nodiscard]] TrackRun run_tracker(const TrackInput& input, const TrackerConfig& config, const WarningSink& warnings);

/// Removes the tracks of ScoreFilterConfig from a run (tracks_lidar and tracks_world alike);
/// returns the number of track ids removed.
std::size_t apply_score_filter(TrackRun& run, const ScoreFilterConfig& config);

/// Ground truth and tracks of one run as the MOT metrics take them. For the KITTI rules the
/// tracks without an image box (outside the camera) are left out: the benchmark scores the image.
/// Simulated ground truth above `sim_max_occlusion` is left out (the simulator keeps every
/// object within 80 m, also those hidden behind buildings that no detector could see).
[[nodiscard]] MotSequence mot_sequence(const TrackInput& input, const TrackRun& run, const MotConfig& config,
                                       int sim_max_occlusion = 2);

struct SequenceMetrics {
  std::optional<MotResult> mot;         ///< when the input has ground truth
  ReferenceFreeResult reference_free;   ///< all evaluated classes together
};

[[nodiscard]] SequenceMetrics evaluate_run(const TrackInput& input, const TrackRun& run,
                                           const TrackEvalConfig& config, const WarningSink& warnings);

/// Reference-free metrics of several sequences as one: the counts are summed and the rates
/// recomputed from them (the size instability weighted by the size pairs).
[[nodiscard]] ReferenceFreeResult combine(std::span<const ReferenceFreeResult> parts);

/// The five numbers of the summary of one class: HOTA, MOTA (devkit), IDSW (devkit), IDF1, sAMOTA.
struct ClassSummary {
  std::string cls;
  double hota = 0.0, mota = 0.0, idf1 = 0.0, samota = 0.0;
  std::size_t id_switches = 0, fragmentations = 0, gt_objects = 0;
};
[[nodiscard]] std::vector<ClassSummary> summarize(const MotResult& r);

}  // namespace liotrack::cli
