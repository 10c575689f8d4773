#include "viewer_data.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <nlohmann/json.hpp>

#include "html.hpp"
#include "liotrack/cloud/voxel_downsample.hpp"
#include "liotrack/report/timing.hpp"

namespace liotrack::report::detail {
namespace {

using nlohmann::json;

static_assert(std::endian::native == std::endian::little,
              "the viewer reads float32 little endian; add a byte swap for this platform");

std::string base64(const std::uint8_t* data, std::size_t n) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((n + 2) / 3 * 4);
  for (std::size_t i = 0; i < n; i += 3) {
    const std::uint32_t b0 = data[i];
    const std::uint32_t b1 = i + 1 < n ? data[i + 1] : 0;
    const std::uint32_t b2 = i + 2 < n ? data[i + 2] : 0;
    const std::uint32_t v = (b0 << 16) | (b1 << 8) | b2;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < n ? kAlphabet[(v >> 6) & 63] : '=';
    out += i + 2 < n ? kAlphabet[v & 63] : '=';
  }
  return out;
}

std::string base64_floats(const std::vector<float>& v) {
  return base64(reinterpret_cast<const std::uint8_t*>(v.data()), v.size() * sizeof(float));
}

double round_mm(double v) { return std::round(v * 1000.0) / 1000.0; }

Vec3 pick_origin(const RunReport& r) {
  const auto first_finite = [](const Trajectory& t) -> std::optional<Vec3> {
    for (const auto& p : t) {
      if (p.T_world_body.translation().allFinite()) return p.T_world_body.translation();
    }
    return std::nullopt;
  };
  if (r.trajectory.estimate) {
    if (auto p = first_finite(*r.trajectory.estimate)) return *p;
  }
  if (r.trajectory.ground_truth) {
    if (auto p = first_finite(*r.trajectory.ground_truth)) return *p;
  }
  for (const auto* c : {r.map.after ? &*r.map.after : nullptr, r.map.before ? &*r.map.before : nullptr}) {
    if (c == nullptr) continue;
    for (const Vec3& p : c->points) {
      if (p.allFinite()) return p;
    }
  }
  for (const auto& frame : r.tracking.tracks) {
    for (const auto& o : frame) {
      if (o.box.center.allFinite()) return o.box.center;
    }
  }
  return Vec3::Zero();
}

json trajectory_json(const Trajectory& traj, const char* key, const char* name, const Color& color,
                     const Vec3& origin, ViewerDataStats& stats) {
  std::vector<float> pos;
  json t = json::array();
  for (const auto& p : traj) {
    const Vec3 x = p.T_world_body.translation() - origin;
    if (!x.allFinite()) {
      ++stats.skipped_points;
      continue;
    }
    t.push_back(p.t);
    for (int k = 0; k < 3; ++k) pos.push_back(static_cast<float>(x[k]));
  }
  return {{"key", key}, {"name", name}, {"color", hex(color)}, {"t", t}, {"positions", base64_floats(pos)}};
}

}  // namespace

std::vector<std::size_t> decimate(const PointCloud& cloud, double voxel, std::size_t max_points, bool top_view) {
  if (max_points == 0) return {};
  // Keys relative to the first finite point: far-away coordinates (UTM) keep a small key range.
  Vec3 ref = Vec3::Zero();
  for (const Vec3& p : cloud.points) {
    if (p.allFinite()) {
      ref = p;
      break;
    }
  }
  const auto pick = [&](const std::vector<std::size_t>& subset) {
    std::vector<Vec3> pts;
    pts.reserve(subset.size());
    for (const std::size_t i : subset) {
      const Vec3 p = cloud.points[i] - ref;
      pts.push_back(top_view ? Vec3(p.x(), p.y(), 0.0) : p);
    }
    std::vector<std::size_t> kept = voxel_downsample_indices(pts, voxel);
    for (std::size_t& k : kept) k = subset[k];
    return kept;
  };
  std::vector<std::size_t> stat, dyn;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    (cloud.has_label() && cloud.label[i] > kStaticLabel ? dyn : stat).push_back(i);
  }
  std::vector<std::size_t> kept = pick(stat);
  const std::vector<std::size_t> kept_dyn = pick(dyn);
  kept.insert(kept.end(), kept_dyn.begin(), kept_dyn.end());
  if (kept.size() > max_points) {
    std::vector<std::size_t> strided;
    const double step = static_cast<double>(kept.size()) / static_cast<double>(max_points);
    for (std::size_t k = 0; k < max_points; ++k) strided.push_back(kept[static_cast<std::size_t>(k * step)]);
    kept.swap(strided);
  }
  return kept;
}

std::string hex(const Color& c) {
  char buf[8];
  const auto b = [](double v) { return static_cast<int>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0)); };
  std::snprintf(buf, sizeof(buf), "#%02x%02x%02x", b(c.r), b(c.g), b(c.b));
  return buf;
}

bool has_viewer_content(const RunReport& r) {
  return (r.map.before && !r.map.before->empty()) || (r.map.after && !r.map.after->empty()) ||
         (r.trajectory.estimate && !r.trajectory.estimate->empty()) ||
         (r.trajectory.ground_truth && !r.trajectory.ground_truth->empty()) || !r.tracking.tracks.empty();
}

std::string viewer_data_js(const RunReport& r, const std::map<int, Color>& id_colors,
                           const ReportConfig& config, ViewerDataStats& stats) {
  const Vec3 origin = pick_origin(r);
  json data;
  data["title"] = r.title;
  data["origin"] = {origin.x(), origin.y(), origin.z()};

  json maps = json::array();
  std::vector<double> heights;
  const auto add_map = [&](const PointCloud& cloud, const char* key, const char* name) {
    const std::vector<std::size_t> idx = decimate(cloud, config.viewer_voxel, config.viewer_max_points, false);
    std::vector<float> pos;
    std::vector<std::uint8_t> dyn;
    pos.reserve(3 * idx.size());
    for (const std::size_t i : idx) {
      const Vec3 p = cloud.points[i] - origin;
      for (int k = 0; k < 3; ++k) pos.push_back(static_cast<float>(p[k]));
      heights.push_back(p.z());
      if (cloud.has_label()) dyn.push_back(cloud.label[i] > kStaticLabel ? 1 : 0);
    }
    stats.map_points += idx.size();
    maps.push_back({{"key", key}, {"name", name}, {"count", idx.size()}, {"positions", base64_floats(pos)},
                    {"dynamic", cloud.has_label() ? json(base64(dyn.data(), dyn.size())) : json(nullptr)}});
  };
  if (r.map.after) add_map(*r.map.after, "after", "Static map (after cleaning)");
  if (r.map.before) add_map(*r.map.before, "before", "Map before filtering");
  data["maps"] = maps;
  data["z_range"] = heights.empty() ? json{0.0, 1.0}
                                    : json{quantile(heights, 0.02), quantile(heights, 0.98)};

  json trajs = json::array();
  if (r.trajectory.estimate) {
    trajs.push_back(trajectory_json(*r.trajectory.estimate, "estimate", "Ego trajectory (estimate)",
                                    Color::categorical(0), origin, stats));
  }
  if (r.trajectory.ground_truth) {
    trajs.push_back(trajectory_json(*r.trajectory.ground_truth, "ground_truth", "Ground truth",
                                    Color::gray(0.15), origin, stats));
  }
  data["trajectories"] = trajs;

  // Frames of the time slider: the tracker's frames, else the estimated poses.
  const auto& tracks = r.tracking.tracks;
  const Trajectory* est = r.trajectory.estimate ? &*r.trajectory.estimate : nullptr;
  json t = json::array(), ego = json::array(), boxes = json::array();
  const std::size_t n_frames = !tracks.empty() ? tracks.size() : est ? est->size() : 0;
  for (std::size_t f = 0; f < n_frames; ++f) {
    double tf = static_cast<double>(f);
    if (!r.tracking.frame_times.empty()) {
      tf = r.tracking.frame_times[f];
    } else if (est && est->size() == n_frames) {
      tf = (*est)[f].t;
    }
    t.push_back(tf);
    long e = -1;
    if (est && !est->empty()) {
      if (r.tracking.frame_times.empty()) {
        e = est->size() == n_frames ? static_cast<long>(f) : -1;
      } else {  // last pose at or before the frame's time
        const auto it = std::upper_bound(est->begin(), est->end(), tf,
                                         [](double v, const StampedPose& p) { return v < p.t; });
        e = static_cast<long>(it - est->begin()) - 1;
      }
    }
    ego.push_back(e);
    json fb = json::array();
    if (f < tracks.size()) {
      for (const Object3D& o : tracks[f]) {
        const Vec3 c = o.box.center - origin;
        if (o.id < 0 || !c.allFinite() || !o.box.size.allFinite() || !std::isfinite(o.box.yaw)) {
          ++stats.skipped_boxes;
          continue;
        }
        fb.push_back({o.id, static_cast<int>(o.cls), round_mm(c.x()), round_mm(c.y()), round_mm(c.z()),
                      round_mm(o.box.size.x()), round_mm(o.box.size.y()), round_mm(o.box.size.z()),
                      std::round(o.box.yaw * 1e4) / 1e4});
        ++stats.boxes;
      }
    }
    boxes.push_back(fb);
  }
  stats.frames = n_frames;
  data["frames"] = {{"t", t}, {"ego", ego}, {"boxes", boxes}};

  json classes = json::array();
  for (int c = 0; c <= static_cast<int>(ObjectClass::Person); ++c) {
    classes.push_back(std::string(to_string(static_cast<ObjectClass>(c))));
  }
  data["classes"] = classes;
  json ids = json::object();
  for (const auto& [id, color] : id_colors) ids[std::to_string(id)] = hex(color);
  data["ids"] = ids;
  return "window.LIOTRACK_VIEWER_DATA = " + data.dump(-1, ' ', false, json::error_handler_t::replace) + ";\n";
}

std::string viewer_html(const std::string& title) {
  return "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
         "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
         "<title>3D viewer: " + escape(title) + "</title>\n"
         "<style>html,body{margin:0;height:100%;overflow:hidden;background:#14161a;"
         "font:13px system-ui,sans-serif;color:#e8e8e8}</style>\n"
         "</head>\n<body>\n"
         "<noscript>The 3D viewer needs JavaScript.</noscript>\n"
         "<div id=\"liotrack-viewer\"></div>\n"
         "<script src=\"viewer_data.js\"></script>\n"
         "<script src=\"liotrack_viewer.js\"></script>\n"
         "</body>\n</html>\n";
}

}  // namespace liotrack::report::detail
