#pragma once
// A picture of one sweep for people: top view of the LiDAR frame, points coloured by their
// label (static points by semantic class in muted colours, each dynamic object in its own
// bright colour), ground-truth boxes outlined, the sensor at the centre. PNG via cairo.

#include <filesystem>
#include <vector>

#include "liotrack/geometry/point_cloud.hpp"
#include "liotrack/io/object.hpp"

namespace liotrack {

struct PreviewConfig {
  double half_extent = 60.0;   ///< m shown on each side of the sensor
  int pixels = 1000;           ///< image width and height
};

/// Writes the PNG; throws std::runtime_error naming the path when it cannot be written and
/// std::invalid_argument for a bad config.
void write_preview_png(const PointCloud& cloud, const std::vector<Object3D>& objects,
                       const std::filesystem::path& png, const PreviewConfig& config = {});

}  // namespace liotrack
