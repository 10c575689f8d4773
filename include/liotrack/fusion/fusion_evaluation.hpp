#pragma once
// One call for a data set with labels (the simulator's harbour, KITTI): the obstacle tracker
// over the whole sequence (fusion_run.hpp) and its evaluation against each frame's labelled
// boxes (obstacle_evaluation.hpp), reading every frame once.

#include <vector>

#include "liotrack/fusion/fusion_run.hpp"
#include "liotrack/fusion/obstacle_evaluation.hpp"

namespace liotrack {

struct EvaluatedFusion {
  FusionResult result;                        ///< frames, histories, platform trajectory, timing
  std::vector<std::vector<Object3D>> labels;  ///< Frame::objects_gt of each processed frame
  ObstacleEvaluation evaluation;              ///< evaluate_obstacles(result.frames, labels, eval)
};

/// The evaluation the harbour numbers of docs/fusion.md use: boats within 50 m.
[[nodiscard]] ObstacleEvalConfig harbour_evaluation();

/// track_obstacles(data, config, warn_sink, detections, observer) keeping the labels, then
/// evaluate_obstacles. The harbour: `track_and_evaluate(SimDataset(simulate(scenario)),
/// FusionRunConfig::harbour(), harbour_evaluation())`. Throws as those two.
[[nodiscard]] EvaluatedFusion track_and_evaluate(const Dataset& data, const FusionRunConfig& config,
                                                 const ObstacleEvalConfig& eval, const WarningSink& warn_sink = {},
                                                 const DetectionIndex* detections = nullptr,
                                                 const FusionFrameObserver& observer = {});

}  // namespace liotrack
