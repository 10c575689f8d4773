#include "liotrack/fusion/detection_matching.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace liotrack {

namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string describe(const Detection2D& d, std::size_t index) {
  std::ostringstream os;
  os << "detection " << index << " of image " << d.image_id;
  return os.str();
}

}  // namespace

ObjectClass detection_class(const Detection2D& d) {
  // KITTI's spellings first, except "Person": for a camera detector that is any person
  // (COCO's "person"), not KITTI tracking's sitting person.
  if (const auto c = class_from_string(d.category); c && *c != ObjectClass::Person) return *c;
  const std::string name = lower(d.category);
  static const std::array<std::pair<std::string_view, ObjectClass>, 18> kNames{{
      {"car", ObjectClass::Car},           {"van", ObjectClass::Van},
      {"truck", ObjectClass::Truck},       {"bus", ObjectClass::Truck},
      {"pedestrian", ObjectClass::Pedestrian}, {"person", ObjectClass::Pedestrian},
      {"person_sitting", ObjectClass::PersonSitting}, {"cyclist", ObjectClass::Cyclist},
      {"bicycle", ObjectClass::Cyclist},   {"motorcycle", ObjectClass::Cyclist},
      {"tram", ObjectClass::Tram},         {"train", ObjectClass::Tram},
      {"misc", ObjectClass::Misc},         {"dontcare", ObjectClass::DontCare},
      {"boat", ObjectClass::Boat},         {"ship", ObjectClass::Boat},
      {"buoy", ObjectClass::Buoy},         {"unknown", ObjectClass::Unknown},
  }};
  for (const auto& [n, c] : kNames) {
    if (n == name) return c;
  }
  return ObjectClass::Unknown;
}

void DetectionFilterConfig::validate() const {
  require(!std::isnan(min_score), "min_score", "must not be NaN");
  for (const std::string& c : classes) {
    Detection2D d;
    d.category = c;
    require(detection_class(d) != ObjectClass::Unknown || lower(c) == "unknown", "classes",
            "unknown class name");
  }
  require(std::isfinite(min_size_px) && min_size_px >= 0.0, "min_size_px", "must be finite and >= 0");
}

std::vector<UsableDetection> usable_detections(const std::vector<Detection2D>& detections, int image_width,
                                               int image_height, const DetectionFilterConfig& config,
                                               const WarningSink& sink) {
  std::vector<ObjectClass> keep_classes;
  for (const std::string& c : config.classes) {
    Detection2D d;
    d.category = c;
    keep_classes.push_back(detection_class(d));
  }
  std::vector<UsableDetection> out;
  for (std::size_t i = 0; i < detections.size(); ++i) {
    const Detection2D& d = detections[i];
    const Box2& b = d.bbox;
    if (!std::isfinite(b.x1) || !std::isfinite(b.y1) || !std::isfinite(b.x2) || !std::isfinite(b.y2) ||
        !std::isfinite(d.score)) {
      warn(sink, describe(d, i) + ": non-finite bbox or score; skipped");
      continue;
    }
    if (b.x2 < b.x1 || b.y2 < b.y1) {
      warn(sink, describe(d, i) + ": negative bbox width or height; skipped");
      continue;
    }
    if (d.score < config.min_score) continue;
    const ObjectClass cls = detection_class(d);
    if (!keep_classes.empty() && std::find(keep_classes.begin(), keep_classes.end(), cls) == keep_classes.end()) {
      continue;
    }
    Box2 clipped = b;
    if (image_width > 0 && image_height > 0) {
      clipped = b.clipped(image_width, image_height);
      if (clipped.empty() && !(b.empty())) {
        warn(sink, describe(d, i) + ": box lies outside the image; skipped");
        continue;
      }
    }
    if (clipped.width() < config.min_size_px || clipped.height() < config.min_size_px) continue;
    out.push_back({i, cls, clipped, d});
  }
  return out;
}

void ImageMatchConfig::validate() const {
  require(std::isfinite(max_dt) && max_dt >= 0.0, "max_dt", "must be finite and >= 0");
}

DetectionIndex::DetectionIndex(const std::vector<Detection2D>& detections, const ImageMatchConfig& config,
                               std::map<int, double> image_stamps)
    : config_(config) {
  config_.validate();
  for (const Detection2D& d : detections) by_image_[d.image_id].push_back(d);
  for (const auto& [id, t] : image_stamps) {
    if (!std::isfinite(t)) throw std::invalid_argument("DetectionIndex: image " + std::to_string(id) + " has a non-finite stamp");
    image_by_stamp_.emplace(t, id);
  }
  if (config_.mode == ImageMatch::Timestamp && image_by_stamp_.empty() && !detections.empty()) {
    throw std::invalid_argument("DetectionIndex: timestamp matching needs the image stamps");
  }
}

std::optional<int> DetectionIndex::image_of(std::size_t frame_index, double stamp) const {
  if (config_.mode == ImageMatch::ImageId) return static_cast<int>(frame_index) + config_.id_offset;
  if (image_by_stamp_.empty() || !std::isfinite(stamp)) return std::nullopt;
  auto it = image_by_stamp_.lower_bound(stamp);
  std::optional<std::pair<double, int>> best;
  if (it != image_by_stamp_.end()) best = *it;
  if (it != image_by_stamp_.begin()) {
    const auto prev = std::prev(it);
    if (!best || stamp - prev->first <= best->first - stamp) best = *prev;
  }
  if (!best || std::abs(best->first - stamp) > config_.max_dt) return std::nullopt;
  return best->second;
}

std::vector<Detection2D> DetectionIndex::for_frame(std::size_t frame_index, double stamp) const {
  const auto id = image_of(frame_index, stamp);
  if (!id) return {};
  const auto it = by_image_.find(*id);
  return it == by_image_.end() ? std::vector<Detection2D>{} : it->second;
}

}  // namespace liotrack
