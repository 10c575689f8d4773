#pragma once
// Writers of the obstacle tracker's output, for the CLI and the report module.
//
// CSV (one row per reported obstacle per frame), columns:
//   frame,stamp,id,class,state,motion,x,y,vx,vy,heading,width,length,visible_width,
//   visible_length,detection_index,label_track_id,structure
// (m, m/s, rad, s; class/state/motion as names). JSON:
//   { "frames": [ { "frame", "stamp", "T_inertial_lidar": [16, row-major],
//                   "obstacles": [ {same fields as the CSV} ] } ],
//     "histories": [ { "id", "class", "samples": [ {"t","x","y","vx","vy","heading","width",
//                      "length","visible_width","visible_length","measured","motion"} ] } ],
//     "platform": [ {"t", "T_inertial_lidar": [16]} ] }
// Numbers are written with 17 significant digits (exact round trip of doubles). A file that
// cannot be written throws std::runtime_error naming it.

#include <filesystem>
#include <string>
#include <vector>

#include "liotrack/fusion/obstacle.hpp"
#include "liotrack/geometry/trajectory.hpp"

namespace liotrack {

void write_obstacles_csv(const std::filesystem::path& path, const std::vector<ObstacleFrame>& frames);

/// The JSON document above as a string (`histories` and `platform` may be empty).
[[nodiscard]] std::string obstacles_to_json(const std::vector<ObstacleFrame>& frames,
                                            const ObstacleHistories& histories, const Trajectory& platform);

void write_obstacles_json(const std::filesystem::path& path, const std::vector<ObstacleFrame>& frames,
                          const ObstacleHistories& histories, const Trajectory& platform);

}  // namespace liotrack
