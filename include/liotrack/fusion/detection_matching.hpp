#pragma once
// Camera detections for the fusion: the boxes of a LiDAR frame's image (by image_id, or by
// image timestamp within a tolerance), checked and mapped to object classes.
//
// Seed 001 (Sec. IV-B2) had to start the parsing of its JSON "at the exact moment" the
// obstacle appeared; here the match is explicit: ImageMatch::ImageId takes the boxes whose
// image_id equals the frame index (plus id_offset); ImageMatch::Timestamp takes the image whose
// stamp is nearest the sweep's stamp when within max_dt. Frames without boxes and frames with
// many boxes are normal.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "liotrack/core/config.hpp"
#include "liotrack/core/warnings.hpp"
#include "liotrack/io/object.hpp"
#include "liotrack/io/sensor_data.hpp"

namespace liotrack {

/// Class of a detection: its category name as KITTI spells it ("Car", "Pedestrian"), any case,
/// or a COCO name (person -> Pedestrian, bicycle -> Cyclist, car, truck, bus -> Truck, boat);
/// Unknown otherwise.
[[nodiscard]] ObjectClass detection_class(const Detection2D& detection);

struct DetectionFilterConfig {
  double min_score = -1e9;             ///< detections below are dropped (scores are detector-specific)
  std::vector<std::string> classes;    ///< class names kept (KITTI spelling); empty = all
  double min_size_px = 2.0;            ///< px, boxes narrower or lower (after clipping) are dropped

  template <class V>
  void fields(V& v) {
    v("min_score", min_score, "detections with a lower score are dropped");
    v("classes", classes, "class names kept (empty = all), e.g. [Car, Pedestrian]");
    v("min_size_px", min_size_px, "px, smaller boxes (after clipping) are dropped");
  }
  void validate() const;
};

/// A usable box: the detection, its index in the input list, its class and the clipped box.
struct UsableDetection {
  std::size_t index = 0;
  ObjectClass cls = ObjectClass::Unknown;
  Box2 box;               ///< clipped to the image
  Detection2D detection;
};

/// The usable boxes of one image. Documented skips, each with a warning: a non-finite bbox or
/// score, a negative width/height, a box with no area inside the image (image_width/height
/// > 0). Boxes partly outside are clipped silently; low scores, unlisted classes and tiny
/// boxes are dropped silently (configuration, not bad input).
[[nodiscard]] std::vector<UsableDetection> usable_detections(const std::vector<Detection2D>& detections,
                                                             int image_width, int image_height,
                                                             const DetectionFilterConfig& config,
                                                             const WarningSink& warn_sink = {});

enum class ImageMatch { ImageId, Timestamp };
inline constexpr EnumNames<ImageMatch, 2> kImageMatchNames{
    {{ImageMatch::ImageId, "image_id"}, {ImageMatch::Timestamp, "timestamp"}}};

struct ImageMatchConfig {
  ImageMatch mode = ImageMatch::ImageId;
  int id_offset = 0;      ///< image_id = frame index + id_offset
  double max_dt = 0.05;   ///< s, timestamp mode: largest |image stamp - sweep stamp|

  template <class V>
  void fields(V& v) {
    v("mode", mode, "image_id|timestamp", kImageMatchNames);
    v("id_offset", id_offset, "image_id = frame index + id_offset");
    v("max_dt", max_dt, "s, timestamp mode: largest image-to-sweep time difference");
  }
  void validate() const;
};

/// Detections of a whole sequence (e.g. one COCO file), served per LiDAR frame.
class DetectionIndex {
 public:
  /// `image_stamps` maps image_id to its stamp (s); needed for ImageMatch::Timestamp only.
  DetectionIndex(const std::vector<Detection2D>& detections, const ImageMatchConfig& config = {},
                 std::map<int, double> image_stamps = {});

  /// The boxes of the image matched to a frame (empty when none).
  [[nodiscard]] std::vector<Detection2D> for_frame(std::size_t frame_index, double stamp) const;
  /// The image_id matched to a frame, nullopt when none.
  [[nodiscard]] std::optional<int> image_of(std::size_t frame_index, double stamp) const;

 private:
  ImageMatchConfig config_;
  std::map<int, std::vector<Detection2D>> by_image_;
  std::map<double, int> image_by_stamp_;
};

}  // namespace liotrack
