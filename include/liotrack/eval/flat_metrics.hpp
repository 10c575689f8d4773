#pragma once
// A flat, JSON-ready form of every metric result: named numbers ("ape.translation.rmse",
// "car.clear.mota", ...), in a fixed order, so that the CLI and the report write tables and
// JSON without knowing each result struct. Names and units: docs/metrics.md.

#include <string>
#include <string_view>
#include <vector>

#include "liotrack/eval/kitti_odometry.hpp"
#include "liotrack/eval/map_cleaning.hpp"
#include "liotrack/eval/mot_metrics.hpp"
#include "liotrack/eval/reference_free.hpp"
#include "liotrack/eval/trajectory_metrics.hpp"

namespace liotrack {

struct NamedValue {
  std::string name;
  double value = 0.0;  ///< NaN where the metric is undefined (no segment, no ground truth, ...)
};
using FlatMetrics = std::vector<NamedValue>;

// Each appends under `prefix` ("" for none; a non-empty prefix is followed by '.').
void flatten(const ErrorStats& s, std::string_view prefix, FlatMetrics& out);
void flatten(const ApeResult& r, std::string_view prefix, FlatMetrics& out);
void flatten(const RpeResult& r, std::string_view prefix, FlatMetrics& out);
void flatten(const EndDriftResult& r, std::string_view prefix, FlatMetrics& out);
void flatten(const KittiOdometryResult& r, std::string_view prefix, FlatMetrics& out);
void flatten(const MotResult& r, std::string_view prefix, FlatMetrics& out);
void flatten(const ReferenceFreeResult& r, std::string_view prefix, FlatMetrics& out);
void flatten(const MapCleaningResult& r, std::string_view prefix, FlatMetrics& out);

/// {"name": value, ...} with shortest round-trip numbers; NaN and infinities are written as null.
[[nodiscard]] std::string to_json(const FlatMetrics& metrics);

}  // namespace liotrack
