#pragma once
// 2D detections as COCO-style JSON. Accepted layouts:
//
//   results: [ {"image_id": 3, "bbox": [x, y, w, h], "score": 0.9, "category_id": 1,
//               "category": "boat"}, ... ]
//   dataset: { "images": [{"id": 3, "width": 1242, "height": 375}, ...],          (optional)
//              "annotations": [ {same fields; "score" optional, default 1}, ... ],
//              "categories": [{"id": 1, "name": "boat"}, ...] }                   (optional)
//
// bbox is [x, y, width, height] in pixels with (x, y) the top-left corner. An entry needs
// image_id, bbox and category_id and/or category; a results entry also needs score. Names come
// from "categories" when an entry has only category_id (and ids from names in the other
// direction). "track_id" is read when present (liotrack writes it for boxes made from labels).
// Boxes are clipped to the image when its size is known (options, else the "images" entry of
// the box's image): a box partly outside is clipped, a box wholly outside (no area left) is
// dropped; both are counted and reported through the WarningSink.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "liotrack/core/warnings.hpp"
#include "liotrack/io/sensor_data.hpp"

namespace liotrack {

struct CocoReadOptions {
  int image_width = 0;        ///< px; 0: use the file's "images" sizes, or do not clip
  int image_height = 0;       ///< px
  bool clip_to_image = true;  ///< clip (and drop boxes with no area in the image) when the size is known

  template <class V>
  void fields(V& v) {
    v("image_width", image_width, "px, 0 = from the file");
    v("image_height", image_height, "px, 0 = from the file");
    v("clip_to_image", clip_to_image, "clip boxes to the image, drop those outside");
  }
  void validate() const;
};

/// InputError for a missing or malformed file (naming the line of a JSON syntax error) and for
/// an entry without a required field or with a field of the wrong type (naming the field and
/// the entry index, e.g. "annotations[4]: missing field 'bbox'"); a negative width or height
/// is an InputError too.
std::vector<Detection2D> read_coco_detections(const std::filesystem::path& path, const CocoReadOptions& options = {},
                                              const WarningSink& warnings = {});

/// Removes the boxes whose image_id names no frame of a sequence of `frames` frames (outside
/// [0, frames)) and, when there are any, reports their count once through `warnings`, naming
/// `file`. Returns the boxes kept.
std::vector<Detection2D> boxes_within_frames(std::vector<Detection2D> boxes, std::size_t frames,
                                             const std::string& file, const WarningSink& warnings);

/// Writes the results layout (an array), with "category" when non-empty and "track_id" when
/// >= 0. Numbers read back exactly.
void write_coco_detections(const std::filesystem::path& path, const std::vector<Detection2D>& detections);

/// Detections grouped by image_id.
std::map<int, std::vector<Detection2D>> group_by_image(const std::vector<Detection2D>& detections);

}  // namespace liotrack
