// COCO-style 2D detections: both layouts, missing fields, clipping, round trip.

#include <gtest/gtest.h>

#include "liotrack/core/errors.hpp"
#include "liotrack/io/coco_json.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

TEST(CocoJson, ResultsArray) {
  const auto f = testing::write_file(testing::temp_dir() / "r.json", R"([
    {"image_id": 3, "bbox": [10, 20, 30, 40], "score": 0.9, "category_id": 1, "category": "boat"},
    {"image_id": 4, "bbox": [0.5, 1.5, 2, 3], "score": 0.25, "category": "buoy"},
    {"image_id": 3, "bbox": [100, 100, 1, 1], "score": 1, "category_id": 7, "track_id": 12}
  ])");
  const auto d = read_coco_detections(f);
  ASSERT_EQ(d.size(), 3u);
  EXPECT_EQ(d[0].image_id, 3);
  EXPECT_EQ(d[0].bbox.x1, 10.0);
  EXPECT_EQ(d[0].bbox.y1, 20.0);
  EXPECT_EQ(d[0].bbox.x2, 40.0);   // x + w
  EXPECT_EQ(d[0].bbox.y2, 60.0);   // y + h
  EXPECT_EQ(d[0].category, "boat");
  EXPECT_EQ(d[1].category_id, 0);  // no id and no categories table
  EXPECT_EQ(d[1].score, 0.25);
  EXPECT_EQ(d[2].track_id, 12);
  EXPECT_EQ(d[0].track_id, -1);
  const auto g = group_by_image(d);
  EXPECT_EQ(g.at(3).size(), 2u);
  EXPECT_EQ(g.at(4).size(), 1u);
}

TEST(CocoJson, AnnotationsWithCategoriesAndImageSizes) {
  const auto f = testing::write_file(testing::temp_dir() / "a.json", R"({
    "images": [{"id": 1, "width": 100, "height": 50}],
    "categories": [{"id": 1, "name": "boat"}, {"id": 2, "name": "buoy"}],
    "annotations": [
      {"image_id": 1, "bbox": [10, 10, 20, 20], "category_id": 2},
      {"image_id": 1, "bbox": [90, 40, 20, 20], "category": "boat", "score": 0.5},
      {"image_id": 1, "bbox": [200, 10, 5, 5], "category_id": 1},
      {"image_id": 2, "bbox": [200, 10, 5, 5], "category_id": 1}
    ]})");
  std::vector<std::string> warnings;
  const auto d = read_coco_detections(f, {}, [&](const std::string& w) { warnings.push_back(w); });
  ASSERT_EQ(d.size(), 3u);  // the box wholly outside image 1 is dropped; image 2 has no size
  EXPECT_EQ(d[0].category, "buoy");   // name from the categories table
  EXPECT_EQ(d[0].score, 1.0);         // annotations without a score
  EXPECT_EQ(d[1].category_id, 1);     // id from the name
  EXPECT_EQ(d[1].bbox.x2, 100.0);     // clipped to the 100 x 50 image
  EXPECT_EQ(d[1].bbox.y2, 50.0);
  EXPECT_EQ(d[2].image_id, 2);
  EXPECT_EQ(d[2].bbox.x1, 200.0);     // unknown size: kept as is
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("1 boxes clipped to the image, 1 boxes outside the image dropped"), std::string::npos)
      << warnings[0];
  // An image size in the options applies to every image, and clipping can be switched off.
  CocoReadOptions o;
  o.image_width = 150;
  o.image_height = 60;
  EXPECT_EQ(read_coco_detections(f, o).size(), 2u);  // both boxes at x = 200 are outside a 150 px wide image
  o.clip_to_image = false;
  EXPECT_EQ(read_coco_detections(f, o).size(), 4u);
}

void expect_error(const std::string& json, const std::string& what) {
  const auto f = testing::write_file(testing::temp_dir() / "e.json", json);
  try {
    (void)read_coco_detections(f);
    FAIL() << what;
  } catch (const InputError& e) {
    EXPECT_NE(e.reason().find(what), std::string::npos) << e.what();
    EXPECT_EQ(e.path(), f.string());
  }
}

TEST(CocoJson, BoxesOfFramesThatDoNotExistAreDroppedWithOneWarning) {
  std::vector<Detection2D> boxes(4);
  boxes[0].image_id = 0;
  boxes[1].image_id = -7;
  boxes[2].image_id = 9;
  boxes[3].image_id = 10;  // one past the last of 10 frames
  std::vector<std::string> warnings;
  const auto kept = boxes_within_frames(boxes, 10, "b.json", [&](const std::string& w) { warnings.push_back(w); });
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_EQ(kept[0].image_id, 0);
  EXPECT_EQ(kept[1].image_id, 9);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0], "b.json: 2 boxes have an image_id outside the 10 frames; not used");
  warnings.clear();
  EXPECT_EQ(boxes_within_frames(kept, 10, "b.json", [&](const std::string& w) { warnings.push_back(w); }).size(), 2u);
  EXPECT_TRUE(warnings.empty());
}

TEST(CocoJson, MissingAndWrongFieldsNameTheEntry) {
  const std::string ok = R"({"image_id": 1, "bbox": [1, 2, 3, 4], "score": 0.5, "category_id": 1})";
  expect_error("[" + ok + R"(, {"bbox": [1, 2, 3, 4], "score": 0.5, "category_id": 1}])",
               "entry 1: missing field 'image_id'");
  expect_error("[" + ok + R"(, {"image_id": 1, "score": 0.5, "category_id": 1}])", "entry 1: missing field 'bbox'");
  expect_error("[" + ok + R"(, {"image_id": 1, "bbox": [1, 2, 3, 4], "category_id": 1}])",
               "entry 1: missing field 'score'");
  expect_error("[" + ok + R"(, {"image_id": 1, "bbox": [1, 2, 3, 4], "score": 0.5}])", "entry 1: missing field "
                                                                                         "'category_id'");
  expect_error("[" + ok + R"(, {"image_id": 1, "bbox": [1, 2, 3], "score": 0.5, "category_id": 1}])",
               "entry 1: field 'bbox'");
  expect_error("[" + ok + R"(, {"image_id": 1, "bbox": [1, 2, -3, 4], "score": 0.5, "category_id": 1}])",
               "negative width");
  expect_error("[" + ok + R"(, {"image_id": "a", "bbox": [1, 2, 3, 4], "score": 0.5, "category_id": 1}])",
               "entry 1: field 'image_id' is not an integer");
  expect_error(R"({"annotations": [{"image_id": 1, "category_id": 1}]})", "annotations[0]: missing field 'bbox'");
  expect_error(R"({"annotations": [], "categories": [{"id": 1}]})", "categories[0]: missing field 'name'");
  expect_error(R"({"detections": []})", "expected an array");
  const auto f = testing::write_file(testing::temp_dir() / "s.json", "[\n" + ok + ",\n{\"image_id\": }\n]");
  try {
    (void)read_coco_detections(f);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3u) << e.what();  // the syntax error's line
  }
  EXPECT_THROW((void)read_coco_detections(testing::temp_dir() / "none.json"), InputError);
}

TEST(CocoJson, WriteReadRoundTrip) {
  std::vector<Detection2D> d(3);
  d[0] = {5, Box2{10.25, 20.5, 110.75, 60.125}, 0.875, 2, "car", -1};
  d[1] = {5, Box2{0.1, 0.2, 0.3, 0.4}, 0.1, 1, "", 7};
  d[2] = {9, Box2{1e3 / 3, 1e2 / 7, 1e3 / 3 + 50, 1e2 / 7 + 40}, 1.0 / 3, 3, "cyclist", -1};
  const auto f = testing::temp_dir() / "w.json";
  write_coco_detections(f, d);
  CocoReadOptions o;
  o.clip_to_image = false;
  const auto r = read_coco_detections(f, o);
  ASSERT_EQ(r.size(), d.size());
  for (std::size_t i = 0; i < d.size(); ++i) {
    EXPECT_EQ(r[i].image_id, d[i].image_id);
    EXPECT_EQ(r[i].score, d[i].score);
    EXPECT_EQ(r[i].category_id, d[i].category_id);
    EXPECT_EQ(r[i].category, d[i].category);
    EXPECT_EQ(r[i].track_id, d[i].track_id);
    EXPECT_EQ(r[i].bbox.x1, d[i].bbox.x1);
    EXPECT_EQ(r[i].bbox.y1, d[i].bbox.y1);
    // x2 = x + w after w = x2 - x: exact up to one rounding of the sum.
    EXPECT_NEAR(r[i].bbox.x2, d[i].bbox.x2, 1e-12);
    EXPECT_NEAR(r[i].bbox.y2, d[i].bbox.y2, 1e-12);
  }
}

}  // namespace
}  // namespace liotrack
