#include "liotrack/fusion/fusion_evaluation.hpp"

namespace liotrack {

ObstacleEvalConfig harbour_evaluation() {
  ObstacleEvalConfig c;
  c.classes = {"Boat"};
  c.max_range = 50.0;
  return c;
}

EvaluatedFusion track_and_evaluate(const Dataset& data, const FusionRunConfig& config, const ObstacleEvalConfig& eval,
                                   const WarningSink& warn_sink, const DetectionIndex* detections,
                                   const FusionFrameObserver& observer) {
  eval.validate();  // before the run, not after it
  EvaluatedFusion out;
  out.labels.reserve(data.size());
  out.result = track_obstacles(data, config, warn_sink, detections,
                               [&](const Frame& f, const ObstacleFrame& of, const ObstacleTracker* tracker) {
                                 out.labels.push_back(f.objects_gt);
                                 if (observer) observer(f, of, tracker);
                               });
  out.evaluation = evaluate_obstacles(out.result.frames, out.labels, eval);
  return out;
}

}  // namespace liotrack
