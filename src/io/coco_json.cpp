#include "liotrack/io/coco_json.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "liotrack/core/config.hpp"
#include "liotrack/core/errors.hpp"
#include "text_io.hpp"

namespace liotrack {

namespace {

using nlohmann::json;

struct ImageSize {
  double width = 0.0;
  double height = 0.0;
};

std::size_t line_of_byte(const std::string& text, std::size_t byte) {
  std::size_t line = 1;
  for (std::size_t i = 0; i < std::min(byte, text.size()); ++i) line += text[i] == '\n' ? 1 : 0;
  return line;
}

// Reads entry[key] as a number/integer/string, or fails naming the entry and the field.
class EntryReader {
 public:
  EntryReader(const json& entry, std::string where, const std::string& path)
      : entry_(entry), where_(std::move(where)), path_(path) {
    if (!entry_.is_object()) fail("", "is not an object");
  }
  [[nodiscard]] bool has(const char* key) const { return entry_.contains(key) && !entry_.at(key).is_null(); }
  [[nodiscard]] double number(const char* key) const {
    if (!has(key)) fail(key, "missing");
    const json& v = entry_.at(key);
    if (!v.is_number()) fail(key, "is not a number");
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(key, "is not finite");
    return d;
  }
  [[nodiscard]] int integer(const char* key) const {
    if (!has(key)) fail(key, "missing");
    const json& v = entry_.at(key);
    if (!v.is_number_integer()) fail(key, "is not an integer");
    return v.get<int>();
  }
  [[nodiscard]] std::string string(const char* key) const {
    if (!has(key)) fail(key, "missing");
    const json& v = entry_.at(key);
    if (!v.is_string()) fail(key, "is not a string");
    return v.get<std::string>();
  }
  [[nodiscard]] const json& at(const char* key) const {
    if (!has(key)) fail(key, "missing");
    return entry_.at(key);
  }
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    if (key.empty()) throw InputError(path_, where_ + ": " + what);
    if (what == "missing") throw InputError(path_, where_ + ": missing field '" + key + "'");
    throw InputError(path_, where_ + ": field '" + key + "' " + what);
  }

 private:
  const json& entry_;
  std::string where_;
  const std::string& path_;
};

}  // namespace

void CocoReadOptions::validate() const {
  require(image_width >= 0, "image_width", "must be >= 0 px");
  require(image_height >= 0, "image_height", "must be >= 0 px");
  require((image_width == 0) == (image_height == 0), "image_width", "give both image sizes or neither");
}

std::vector<Detection2D> boxes_within_frames(std::vector<Detection2D> boxes, std::size_t frames,
                                             const std::string& file, const WarningSink& warnings) {
  const auto outside = std::erase_if(boxes, [&](const Detection2D& d) {
    return d.image_id < 0 || static_cast<std::size_t>(d.image_id) >= frames;
  });
  if (outside > 0) {
    warn(warnings, file + ": " + std::to_string(outside) + " boxes have an image_id outside the " +
                       std::to_string(frames) + " frames; not used");
  }
  return boxes;
}

std::vector<Detection2D> read_coco_detections(const std::filesystem::path& path, const CocoReadOptions& options,
                                              const WarningSink& warnings) {
  options.validate();
  const std::string p = path.string();
  const std::string text = io_detail::read_file(path);
  json root;
  try {
    root = json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError(p, line_of_byte(text, e.byte), std::string("invalid JSON: ") + e.what());
  } catch (const json::exception& e) {  // e.g. a number beyond double's range
    throw InputError(p, std::string("invalid JSON: ") + e.what());
  }
  const json* entries = nullptr;
  std::string list_name;
  bool results_layout = false;
  std::map<int, std::string> names;
  std::map<std::string, int> ids;
  std::map<int, ImageSize> sizes;
  if (root.is_array()) {
    entries = &root;
    list_name = "entry";
    results_layout = true;
  } else if (root.is_object() && root.contains("annotations")) {
    entries = &root.at("annotations");
    if (!entries->is_array()) throw InputError(p, "'annotations' is not an array");
    list_name = "annotations";
    if (root.contains("categories")) {
      const json& cats = root.at("categories");
      if (!cats.is_array()) throw InputError(p, "'categories' is not an array");
      for (std::size_t i = 0; i < cats.size(); ++i) {
        const EntryReader c(cats[i], "categories[" + std::to_string(i) + "]", p);
        const int id = c.integer("id");
        const std::string name = c.string("name");
        names[id] = name;
        ids[name] = id;
      }
    }
    if (root.contains("images")) {
      const json& imgs = root.at("images");
      if (!imgs.is_array()) throw InputError(p, "'images' is not an array");
      for (std::size_t i = 0; i < imgs.size(); ++i) {
        const EntryReader im(imgs[i], "images[" + std::to_string(i) + "]", p);
        if (im.has("width") && im.has("height")) sizes[im.integer("id")] = {im.number("width"), im.number("height")};
      }
    }
  } else {
    throw InputError(p, "expected an array of detections or an object with 'annotations'");
  }

  std::vector<Detection2D> out;
  out.reserve(entries->size());
  std::size_t clipped = 0;
  std::size_t dropped = 0;
  for (std::size_t i = 0; i < entries->size(); ++i) {
    const std::string where = results_layout ? "entry " + std::to_string(i) : list_name + "[" + std::to_string(i) + "]";
    const EntryReader e((*entries)[i], where, p);
    Detection2D d;
    d.image_id = e.integer("image_id");
    const json& bbox = e.at("bbox");
    if (!bbox.is_array() || bbox.size() != 4) e.fail("bbox", "is not an array [x, y, width, height]");
    double b[4];
    for (std::size_t k = 0; k < 4; ++k) {
      if (!bbox[k].is_number()) e.fail("bbox", "has a value that is not a number");
      b[k] = bbox[k].get<double>();
      if (!std::isfinite(b[k])) e.fail("bbox", "has a value that is not finite");
    }
    if (b[2] < 0.0 || b[3] < 0.0) e.fail("bbox", "has a negative width or height");
    d.bbox = Box2::from_xywh(b[0], b[1], b[2], b[3]);
    if (results_layout || e.has("score")) d.score = e.number("score");
    if (!e.has("category_id") && !e.has("category")) e.fail("", "missing field 'category_id' (and no 'category')");
    if (e.has("category")) d.category = e.string("category");
    if (e.has("category_id")) {
      d.category_id = e.integer("category_id");
      if (d.category.empty()) {
        if (const auto it = names.find(d.category_id); it != names.end()) d.category = it->second;
      }
    } else if (const auto it = ids.find(d.category); it != ids.end()) {
      d.category_id = it->second;
    }
    if (e.has("track_id")) d.track_id = e.integer("track_id");

    ImageSize size{static_cast<double>(options.image_width), static_cast<double>(options.image_height)};
    if (size.width <= 0.0) {
      if (const auto it = sizes.find(d.image_id); it != sizes.end()) size = it->second;
    }
    if (options.clip_to_image && size.width > 0.0 && size.height > 0.0) {
      const Box2 c = d.bbox.clipped(size.width, size.height);
      if (c.empty()) {
        ++dropped;
        continue;
      }
      if (c.x1 != d.bbox.x1 || c.y1 != d.bbox.y1 || c.x2 != d.bbox.x2 || c.y2 != d.bbox.y2) ++clipped;
      d.bbox = c;
    }
    out.push_back(std::move(d));
  }
  if (clipped + dropped > 0) {
    warn(warnings, p + ": " + std::to_string(clipped) + " boxes clipped to the image, " + std::to_string(dropped) +
                       " boxes outside the image dropped");
  }
  return out;
}

void write_coco_detections(const std::filesystem::path& path, const std::vector<Detection2D>& detections) {
  json arr = json::array();
  for (const Detection2D& d : detections) {
    json e;
    e["image_id"] = d.image_id;
    e["bbox"] = {d.bbox.x1, d.bbox.y1, d.bbox.width(), d.bbox.height()};
    e["score"] = d.score;
    e["category_id"] = d.category_id;
    if (!d.category.empty()) e["category"] = d.category;
    if (d.track_id >= 0) e["track_id"] = d.track_id;
    arr.push_back(std::move(e));
  }
  io_detail::write_file(path, arr.dump(1) + "\n");
}

std::map<int, std::vector<Detection2D>> group_by_image(const std::vector<Detection2D>& detections) {
  std::map<int, std::vector<Detection2D>> out;
  for (const Detection2D& d : detections) out[d.image_id].push_back(d);
  return out;
}

}  // namespace liotrack
