#include "liotrack/io/kitti_label.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <tuple>

#include "liotrack/core/errors.hpp"
#include "liotrack/io/box_projection.hpp"
#include "text_io.hpp"

namespace liotrack {

namespace {

using io_detail::parse_double;
using io_detail::parse_int;
using io_detail::Where;

const Camera& camera_of(const Calibration& calib) {
  if (!calib.camera) throw std::invalid_argument("KITTI label conversion: the calibration has no camera");
  return *calib.camera;
}

// Heading of a box with rotation_y = ry in the rectified camera frame: R_y(ry) * e_x.
Vec3 rect_heading(double ry) { return {std::cos(ry), 0.0, -std::sin(ry)}; }

constexpr double kDontCareDim = -1000.0;

}  // namespace

std::vector<KittiLabel> read_kitti_labels(const std::filesystem::path& path) {
  const std::string p = path.string();
  const std::string text = io_detail::read_file(path);
  const auto lines = io_detail::split_lines(text);
  std::vector<KittiLabel> labels;
  labels.reserve(lines.size());
  for (std::size_t li = 0; li < lines.size(); ++li) {
    const auto t = io_detail::split_ws(lines[li]);
    if (t.empty()) continue;
    const Where at{p, li + 1};
    if (t.size() != 17 && t.size() != 18) {
      throw InputError(p, li + 1, "expected 17 or 18 columns (frame track_id type truncated occluded alpha "
                                  "x1 y1 x2 y2 h w l x y z rotation_y [score]), found " +
                                      std::to_string(t.size()));
    }
    KittiLabel L;
    L.frame = io_detail::parse_frame_index(t[0], at);
    L.track_id = static_cast<int>(parse_int(t[1], at, "track_id"));
    const auto cls = class_from_string(t[2]);
    if (!cls) throw InputError(p, li + 1, "field 'type': unknown object type '" + std::string(t[2]) + "'");
    L.type = *cls;
    L.truncated = parse_double(t[3], at, "truncated");
    L.occluded = static_cast<int>(parse_int(t[4], at, "occluded"));
    L.alpha = parse_double(t[5], at, "alpha");
    L.bbox.x1 = parse_double(t[6], at, "x1");
    L.bbox.y1 = parse_double(t[7], at, "y1");
    L.bbox.x2 = parse_double(t[8], at, "x2");
    L.bbox.y2 = parse_double(t[9], at, "y2");
    L.h = parse_double(t[10], at, "h");
    L.w = parse_double(t[11], at, "w");
    L.l = parse_double(t[12], at, "l");
    // DontCare lines, and the output of 2D-only trackers, fill all three sizes with negative
    // placeholders (-1, -1000): no 3D box. One or two negative sizes are an error.
    const bool no_3d = L.h < 0.0 && L.w < 0.0 && L.l < 0.0;
    for (const auto& [v, name, tok] : {std::tuple{L.h, "h", t[10]}, std::tuple{L.w, "w", t[11]}, std::tuple{L.l, "l", t[12]}}) {
      if (!no_3d && v < 0.0) {
        throw InputError(p, li + 1, std::string("field '") + name + "': '" + std::string(tok) + "' is a negative size");
      }
    }
    L.location = {parse_double(t[13], at, "x"), parse_double(t[14], at, "y"), parse_double(t[15], at, "z")};
    L.rotation_y = parse_double(t[16], at, "rotation_y");
    if (t.size() == 18) L.score = parse_double(t[17], at, "score");
    labels.push_back(L);
  }
  return labels;
}

void write_kitti_labels(const std::filesystem::path& path, const std::vector<KittiLabel>& labels) {
  using io_detail::format_double;
  std::string out;
  out.reserve(labels.size() * 128);
  for (const KittiLabel& L : labels) {
    out += std::to_string(L.frame) + ' ' + std::to_string(L.track_id) + ' ' + std::string(to_string(L.type)) + ' ';
    out += format_double(L.truncated) + ' ' + std::to_string(L.occluded) + ' ' + format_double(L.alpha) + ' ';
    const double v[11] = {L.bbox.x1, L.bbox.y1, L.bbox.x2, L.bbox.y2, L.h, L.w, L.l,
                          L.location.x(), L.location.y(), L.location.z(), L.rotation_y};
    io_detail::append_values(out, v, 11);
    if (L.score) out += ' ' + format_double(*L.score);
    out += '\n';
  }
  io_detail::write_file(path, out);
}

Object3D kitti_label_to_object(const KittiLabel& label, const Camera& camera) {
  Object3D o;
  o.frame = label.frame;
  o.id = label.track_id;
  o.cls = label.type;
  o.score = label.score.value_or(1.0);
  o.image_box = label.bbox;
  o.truncation = label.truncated;
  o.occlusion = label.occluded;
  o.alpha = label.alpha;
  if (label.type == ObjectClass::DontCare) {
    o.box.center = Vec3::Zero();
    o.box.size = Vec3::Zero();
    o.box.yaw = 0.0;
    return o;
  }
  const SE3 T_lidar_rect = camera.T_cam_lidar.inverse();
  // Geometric centre: half the height above the bottom centre (camera y points down).
  const Vec3 center_rect = label.location - Vec3(0.0, 0.5 * label.h, 0.0);
  o.box.center = T_lidar_rect * center_rect;
  o.box.size = {label.l, label.w, label.h};
  const Vec3 heading = T_lidar_rect.so3() * rect_heading(label.rotation_y);
  o.box.yaw = std::atan2(heading.y(), heading.x());
  return o;
}

Object3D kitti_label_to_object(const KittiLabel& label, const Calibration& calib) {
  return kitti_label_to_object(label, camera_of(calib));
}

KittiLabel object_to_kitti_label(const Object3D& object, const Camera& camera, bool with_score) {
  KittiLabel L;
  L.frame = object.frame;
  L.track_id = object.id;
  L.type = object.cls;
  if (with_score) L.score = object.score;
  if (object.cls == ObjectClass::DontCare) {
    L.truncated = -1.0;
    L.occluded = -1;
    L.alpha = -10.0;
    if (object.image_box) L.bbox = *object.image_box;
    L.h = L.w = L.l = kDontCareDim;
    L.location = {-10.0, -1.0, -1.0};
    L.rotation_y = -1.0;
    return L;
  }
  L.truncated = object.truncation;
  L.occluded = object.occlusion;
  const Box3& b = object.box;
  L.l = b.size.x();
  L.w = b.size.y();
  L.h = b.size.z();
  const Vec3 center_rect = camera.T_cam_lidar * b.center;
  L.location = center_rect + Vec3(0.0, 0.5 * L.h, 0.0);
  // rotation_y whose rectified heading R_y(ry) e_x, seen in the LiDAR frame, points along yaw:
  // it must be orthogonal to the LiDAR-frame normal n = (-sin yaw, cos yaw, 0) of the vertical
  // plane through the heading, i.e. cos(ry) m_x - sin(ry) m_z = 0 with m = R_rect_lidar n, and
  // on the positive side of d = (cos yaw, sin yaw, 0).
  const SO3& R_rect_lidar = camera.T_cam_lidar.so3();
  const Vec3 m = R_rect_lidar * Vec3(-std::sin(b.yaw), std::cos(b.yaw), 0.0);
  const Vec3 d = R_rect_lidar * Vec3(std::cos(b.yaw), std::sin(b.yaw), 0.0);
  double ry = std::atan2(m.x(), m.z());
  if (rect_heading(ry).dot(d) < 0.0) ry = wrap_angle(ry + std::numbers::pi);
  L.rotation_y = ry;
  L.alpha = wrap_angle(ry - std::atan2(L.location.x(), L.location.z()));
  if (const auto box2 = project_box(b, camera)) L.bbox = *box2;
  return L;
}

KittiLabel object_to_kitti_label(const Object3D& object, const Calibration& calib, bool with_score) {
  return object_to_kitti_label(object, camera_of(calib), with_score);
}

std::vector<std::vector<Object3D>> kitti_labels_by_frame(const std::vector<KittiLabel>& labels,
                                                         const Camera& camera, std::size_t num_frames) {
  std::size_t n = num_frames;
  for (const KittiLabel& L : labels) n = std::max(n, static_cast<std::size_t>(L.frame) + 1);
  std::vector<std::vector<Object3D>> out(n);
  for (const KittiLabel& L : labels) out[static_cast<std::size_t>(L.frame)].push_back(kitti_label_to_object(L, camera));
  return out;
}

}  // namespace liotrack
