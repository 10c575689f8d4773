#include "liotrack/io/kitti_detections.hpp"

#include <stdexcept>
#include <string>

#include "liotrack/core/errors.hpp"
#include "liotrack/io/kitti_label.hpp"
#include "text_io.hpp"

namespace liotrack {

namespace {
constexpr std::size_t kColumns = 15;
constexpr const char* kNames[kColumns] = {"frame", "type", "x1", "y1", "x2", "y2", "score", "h",
                                          "w", "l", "x", "y", "z", "rotation_y", "alpha"};
}  // namespace

std::optional<int> ab3dmot_type_code(ObjectClass cls) {
  switch (cls) {
    case ObjectClass::Pedestrian: return 1;
    case ObjectClass::Car: return 2;
    case ObjectClass::Cyclist: return 3;
    default: return std::nullopt;
  }
}

std::optional<ObjectClass> ab3dmot_class(int code) {
  switch (code) {
    case 1: return ObjectClass::Pedestrian;
    case 2: return ObjectClass::Car;
    case 3: return ObjectClass::Cyclist;
    default: return std::nullopt;
  }
}

std::vector<Object3D> read_kitti_detections(const std::filesystem::path& path, const Camera& camera) {
  const std::string p = path.string();
  const std::string text = io_detail::read_file(path);
  std::vector<Object3D> out;
  const auto lines = io_detail::split_lines(text);
  out.reserve(lines.size());
  for (std::size_t li = 0; li < lines.size(); ++li) {
    if (io_detail::trim(lines[li]).empty()) continue;
    const auto t = io_detail::split_on(lines[li], ',');
    const io_detail::Where at{p, li + 1};
    if (t.size() != kColumns) {
      throw InputError(p, li + 1, "expected 15 comma-separated columns (frame,type,x1,y1,x2,y2,score,h,w,l,"
                                  "x,y,z,rotation_y,alpha), found " + std::to_string(t.size()));
    }
    double v[kColumns];
    for (std::size_t c = 2; c < kColumns; ++c) v[c] = io_detail::parse_double(t[c], at, kNames[c]);
    const int frame = io_detail::parse_frame_index(t[0], at);
    const long long code = io_detail::parse_int(t[1], at, "type");
    const auto cls = ab3dmot_class(static_cast<int>(code));
    if (!cls) {
      throw InputError(p, li + 1, "field 'type': unknown code " + std::string(t[1]) +
                                      " (1 Pedestrian, 2 Car, 3 Cyclist)");
    }
    KittiLabel L;
    L.frame = static_cast<int>(frame);
    L.type = *cls;
    L.bbox = {v[2], v[3], v[4], v[5]};
    L.score = v[6];
    L.h = v[7];
    L.w = v[8];
    L.l = v[9];
    L.location = {v[10], v[11], v[12]};
    L.rotation_y = v[13];
    L.alpha = v[14];
    Object3D o = kitti_label_to_object(L, camera);
    o.id = -1;
    out.push_back(o);
  }
  return out;
}

void write_kitti_detections(const std::filesystem::path& path, const std::vector<Object3D>& detections,
                            const Camera& camera) {
  std::string out;
  out.reserve(detections.size() * 128);
  for (const Object3D& o : detections) {
    const auto code = ab3dmot_type_code(o.cls);
    if (!code) {
      throw std::invalid_argument("write_kitti_detections: class " + std::string(to_string(o.cls)) +
                                  " has no AB3DMOT type code");
    }
    const KittiLabel L = object_to_kitti_label(o, camera);
    const Box2 b = o.image_box ? *o.image_box : L.bbox;
    out += std::to_string(o.frame) + ',' + std::to_string(*code) + ',';
    const double v[13] = {b.x1, b.y1, b.x2, b.y2, o.score, L.h, L.w, L.l, L.location.x(),
                          L.location.y(), L.location.z(), L.rotation_y, L.alpha};
    io_detail::append_values(out, v, 13, ',');
    out += '\n';
  }
  io_detail::write_file(path, out);
}

std::vector<std::vector<Object3D>> group_by_frame(const std::vector<Object3D>& objects, std::size_t num_frames) {
  std::size_t n = num_frames;
  for (const Object3D& o : objects) {
    if (o.frame < 0) throw std::invalid_argument("group_by_frame: negative frame " + std::to_string(o.frame));
    n = std::max(n, static_cast<std::size_t>(o.frame) + 1);
  }
  std::vector<std::vector<Object3D>> out(n);
  for (const Object3D& o : objects) out[static_cast<std::size_t>(o.frame)].push_back(o);
  return out;
}

}  // namespace liotrack
