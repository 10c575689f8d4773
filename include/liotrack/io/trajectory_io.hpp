#pragma once
// Trajectory files.
//
// TUM (evo, TUM RGB-D tools): one pose a line, "t x y z qx qy qz qw" (s, m, unit quaternion);
// lines starting with '#' are comments.
// KITTI odometry poses: one pose a line, the 12 values of the 3x4 [R | t] row-major
// (T_world_body: body points into the world, m); the line index is the frame.
// Writers print the shortest text that reads back to the same double, so a written trajectory
// reads back exactly (up to the re-normalisation of the rotation, ~1e-16).

#include <filesystem>
#include <vector>

#include "liotrack/geometry/trajectory.hpp"

namespace liotrack {

/// A wrong value count, a value that is not a finite number, a quaternion whose norm is not
/// within 1e-3 of 1 (it is then normalised) or a stamp not after the previous one is an
/// InputError naming the line and field.
Trajectory read_tum(const std::filesystem::path& path);
void write_tum(const std::filesystem::path& path, const Trajectory& trajectory);

/// The poses of a KITTI pose file. A wrong value count (12), a value that is not a finite
/// number, or a rotation block that is not orthonormal within 1e-3 is an InputError naming the
/// line (and field).
std::vector<SE3> read_kitti_poses(const std::filesystem::path& path);

/// The poses of a KITTI pose file stamped with `times` (s, one per pose, increasing; an
/// InputError when the counts differ), or with the frame index times `period` (s) when `times`
/// is empty.
Trajectory read_kitti_trajectory(const std::filesystem::path& path, const std::vector<double>& times = {},
                                 double period = 1.0);

void write_kitti_poses(const std::filesystem::path& path, const std::vector<SE3>& poses);
/// Writes the poses of a trajectory (the stamps are dropped: keep them with write_times()).
void write_kitti_poses(const std::filesystem::path& path, const Trajectory& trajectory);

/// One time a line (s), e.g. the KITTI odometry times.txt; read_times() requires increasing values.
std::vector<double> read_times(const std::filesystem::path& path);
void write_times(const std::filesystem::path& path, const std::vector<double>& times);

}  // namespace liotrack
