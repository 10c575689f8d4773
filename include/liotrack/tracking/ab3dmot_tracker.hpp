#pragma once
// The AB3DMOT baseline (Weng et al., "3D Multi-Object Tracking: A Baseline and New Evaluation
// Metrics", IROS 2020) as a tracker of its own. It is the same Tracker (the same lifecycle,
// association and reporting code) configured with TrackerConfig::preset(TrackerMethod::Ab3dmot):
// the linear Kalman filter of ab3dmot_filter.hpp, 3D GIoU (centre distance for cyclists),
// Hungarian (greedy for pedestrians), min_hits 3 and max_age 2 for cars, no score split.

#include <utility>

#include "liotrack/tracking/tracker.hpp"

namespace liotrack {

class Ab3dmotTracker : public Tracker {
 public:
  explicit Ab3dmotTracker(WarningSink warnings = {})
      : Tracker(TrackerConfig::preset(TrackerMethod::Ab3dmot), std::move(warnings)) {}
  /// A modified AB3DMOT configuration; the method is forced to ab3dmot.
  Ab3dmotTracker(TrackerConfig config, WarningSink warnings)
      : Tracker(with_method(std::move(config)), std::move(warnings)) {}

 private:
  static TrackerConfig with_method(TrackerConfig c) {
    c.method = TrackerMethod::Ab3dmot;
    return c;
  }
};

}  // namespace liotrack
