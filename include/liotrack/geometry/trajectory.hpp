#pragma once
// A trajectory: time-stamped poses T_world_body, sorted by time.

#include <optional>
#include <vector>

#include "liotrack/geometry/se3.hpp"

namespace liotrack {

struct StampedPose {
  double t = 0.0;  ///< s
  SE3 T_world_body;
};

class Trajectory {
 public:
  Trajectory() = default;
  explicit Trajectory(std::vector<StampedPose> poses);

  /// Appends a pose; throws std::invalid_argument when t is not finite or not after the last
  /// stamp (the constructor checks the same for every pose).
  void push_back(double t, const SE3& T_world_body);

  [[nodiscard]] std::size_t size() const { return poses_.size(); }
  [[nodiscard]] bool empty() const { return poses_.empty(); }
  [[nodiscard]] const StampedPose& operator[](std::size_t i) const { return poses_[i]; }
  [[nodiscard]] const std::vector<StampedPose>& poses() const { return poses_; }
  [[nodiscard]] auto begin() const { return poses_.begin(); }
  [[nodiscard]] auto end() const { return poses_.end(); }

  /// Pose at time t by decoupled interpolation (slerp + linear) between the neighbours;
  /// nullopt outside [front.t, back.t] or for a NaN t (extrapolation is the caller's decision).
  [[nodiscard]] std::optional<SE3> at(double t) const;

  /// Sum of the distances between consecutive positions (m).
  [[nodiscard]] double path_length() const;

 private:
  std::vector<StampedPose> poses_;
};

}  // namespace liotrack
