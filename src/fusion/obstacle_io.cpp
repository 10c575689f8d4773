#include "liotrack/fusion/obstacle_io.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string_view>

namespace liotrack {

namespace {

template <class E, std::size_t N>
std::string name_of(E e, const EnumNames<E, N>& names) {
  for (const auto& [v, n] : names) {
    if (v == e) return std::string(n);
  }
  return "unknown";
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

nlohmann::json pose_json(const SE3& T) {
  nlohmann::json a = nlohmann::json::array();
  const Mat4 M = T.matrix();
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) a.push_back(M(r, c));
  }
  return a;
}

nlohmann::json obstacle_json(const Obstacle& o) {
  return {{"id", o.id},
          {"class", std::string(to_string(o.cls))},
          {"state", name_of(o.state, kTrackStateNames)},
          {"motion", name_of(o.motion, kMotionStateNames)},
          {"x", o.position.x()},
          {"y", o.position.y()},
          {"vx", o.velocity.x()},
          {"vy", o.velocity.y()},
          {"heading", o.heading},
          {"width", o.width},
          {"length", o.length},
          {"visible_width", o.visible_width},
          {"visible_length", o.visible_length},
          {"detection_index", o.detection_index},
          {"label_track_id", o.label_track_id},
          {"structure", o.structure}};
}

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(path.string() + ": cannot open file for writing");
  out << text;
  if (!out) throw std::runtime_error(path.string() + ": cannot write file");
}

}  // namespace

void write_obstacles_csv(const std::filesystem::path& path, const std::vector<ObstacleFrame>& frames) {
  std::string s =
      "frame,stamp,id,class,state,motion,x,y,vx,vy,heading,width,length,visible_width,visible_length,"
      "detection_index,label_track_id,structure\n";
  for (const ObstacleFrame& f : frames) {
    for (const Obstacle& o : f.obstacles) {
      s += std::to_string(f.frame_index) + "," + num(f.stamp) + "," + std::to_string(o.id) + "," +
           std::string(to_string(o.cls)) + "," + name_of(o.state, kTrackStateNames) + "," +
           name_of(o.motion, kMotionStateNames) + "," + num(o.position.x()) + "," + num(o.position.y()) + "," +
           num(o.velocity.x()) + "," + num(o.velocity.y()) + "," + num(o.heading) + "," + num(o.width) + "," +
           num(o.length) + "," + num(o.visible_width) + "," + num(o.visible_length) + "," +
           std::to_string(o.detection_index) + "," + std::to_string(o.label_track_id) + "," +
           (o.structure ? "1" : "0") + "\n";
    }
  }
  write_text(path, s);
}

std::string obstacles_to_json(const std::vector<ObstacleFrame>& frames, const ObstacleHistories& histories,
                              const Trajectory& platform) {
  nlohmann::json doc;
  doc["frames"] = nlohmann::json::array();
  for (const ObstacleFrame& f : frames) {
    nlohmann::json jf = {{"frame", f.frame_index}, {"stamp", f.stamp}, {"T_inertial_lidar", pose_json(f.T_inertial_lidar)}};
    jf["obstacles"] = nlohmann::json::array();
    for (const Obstacle& o : f.obstacles) jf["obstacles"].push_back(obstacle_json(o));
    doc["frames"].push_back(std::move(jf));
  }
  doc["histories"] = nlohmann::json::array();
  for (const auto& [id, h] : histories) {
    nlohmann::json jh = {{"id", id}, {"class", std::string(to_string(h.cls))}};
    jh["samples"] = nlohmann::json::array();
    for (const ObstacleSample& s : h.samples) {
      jh["samples"].push_back({{"t", s.t},
                               {"x", s.position.x()},
                               {"y", s.position.y()},
                               {"vx", s.velocity.x()},
                               {"vy", s.velocity.y()},
                               {"heading", s.heading},
                               {"width", s.width},
                               {"length", s.length},
                               {"visible_width", s.visible_width},
                               {"visible_length", s.visible_length},
                               {"measured", s.measured},
                               {"motion", name_of(s.motion, kMotionStateNames)}});
    }
    doc["histories"].push_back(std::move(jh));
  }
  doc["platform"] = nlohmann::json::array();
  for (const StampedPose& p : platform) doc["platform"].push_back({{"t", p.t}, {"T_inertial_lidar", pose_json(p.T_world_body)}});
  return doc.dump(1);
}

void write_obstacles_json(const std::filesystem::path& path, const std::vector<ObstacleFrame>& frames,
                          const ObstacleHistories& histories, const Trajectory& platform) {
  write_text(path, obstacles_to_json(frames, histories, platform));
}

}  // namespace liotrack
