// Detections in (matching, checking, COCO files) and obstacles out (CSV, JSON).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "liotrack/fusion/detection_matching.hpp"
#include "liotrack/fusion/obstacle_io.hpp"
#include "liotrack/io/coco_json.hpp"
#include "testing/testing.hpp"

namespace liotrack {
namespace {

Detection2D det(int image, Box2 b, std::string cat, double score = 0.9) {
  Detection2D d;
  d.image_id = image;
  d.bbox = b;
  d.category = std::move(cat);
  d.score = score;
  return d;
}

TEST(DetectionClass, KittiAndCocoNames) {
  EXPECT_EQ(detection_class(det(0, {}, "Car")), ObjectClass::Car);
  EXPECT_EQ(detection_class(det(0, {}, "car")), ObjectClass::Car);
  EXPECT_EQ(detection_class(det(0, {}, "person")), ObjectClass::Pedestrian);
  // Not KITTI tracking's sitting person: a camera detector's "Person" is any person.
  EXPECT_EQ(detection_class(det(0, {}, "Person")), ObjectClass::Pedestrian);
  EXPECT_EQ(detection_class(det(0, {}, "bicycle")), ObjectClass::Cyclist);
  EXPECT_EQ(detection_class(det(0, {}, "boat")), ObjectClass::Boat);
  EXPECT_EQ(detection_class(det(0, {}, "Person_sitting")), ObjectClass::PersonSitting);
  EXPECT_EQ(detection_class(det(0, {}, "zebra")), ObjectClass::Unknown);
}

TEST(UsableDetections, BadBoxesAreSkippedWithWarnings) {
  std::vector<std::string> warnings;
  const WarningSink sink = [&](const std::string& w) { warnings.push_back(w); };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Detection2D> in = {
      det(3, {10, 10, 50, 60}, "boat"),            // 0 fine
      det(3, {nan, 10, 50, 60}, "boat"),           // 1 NaN: warned
      det(3, {1300, 10, 1400, 60}, "boat"),        // 2 outside the 1242 x 375 image: warned
      det(3, {-40, 300, 100, 420}, "boat"),        // 3 partly outside: clipped
      det(3, {50, 10, 40, 60}, "boat"),            // 4 negative width: warned
      det(3, {10, 10, 50, 60}, "boat", 0.1),       // 5 low score: dropped silently
      det(3, {10, 10, 50, 60}, "car"),             // 6 class not kept: dropped silently
      det(3, {10, 10, 11, 60}, "boat"),            // 7 1 px wide: dropped silently
      det(3, {10, 10, 50, 60}, "boat", nan),       // 8 NaN score: warned
  };
  DetectionFilterConfig cfg;
  cfg.min_score = 0.3;
  cfg.classes = {"Boat"};
  const auto out = usable_detections(in, 1242, 375, cfg, sink);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].index, 0u);
  EXPECT_EQ(out[1].index, 3u);
  EXPECT_DOUBLE_EQ(out[1].box.x1, 0.0);
  EXPECT_DOUBLE_EQ(out[1].box.y2, 375.0);
  EXPECT_EQ(out[1].cls, ObjectClass::Boat);
  ASSERT_EQ(warnings.size(), 4u);
  EXPECT_NE(warnings[0].find("detection 1 of image 3"), std::string::npos);
  EXPECT_NE(warnings[1].find("outside the image"), std::string::npos);
  EXPECT_NE(warnings[2].find("negative"), std::string::npos);
  EXPECT_NE(warnings[3].find("non-finite"), std::string::npos);
  DetectionFilterConfig bad;
  bad.classes = {"Spaceship"};
  EXPECT_THROW(bad.validate(), ConfigError);
}

TEST(DetectionIndex, MatchByImageIdAndByTimestamp) {
  const std::vector<Detection2D> all = {det(10, {1, 1, 5, 5}, "car"), det(10, {2, 2, 6, 6}, "car"),
                                        det(11, {3, 3, 7, 7}, "car"), det(13, {4, 4, 8, 8}, "car")};
  ImageMatchConfig by_id;
  by_id.id_offset = 10;
  const DetectionIndex a(all, by_id);
  EXPECT_EQ(a.for_frame(0, 0.0).size(), 2u);
  EXPECT_EQ(a.for_frame(1, 0.1).size(), 1u);
  EXPECT_TRUE(a.for_frame(2, 0.2).empty());  // image 12 has no boxes: a normal empty frame
  // Images stamped at 33 ms spacing; sweeps at 100 ms; tolerance 20 ms.
  ImageMatchConfig by_t;
  by_t.mode = ImageMatch::Timestamp;
  by_t.max_dt = 0.02;
  const DetectionIndex b(all, by_t, {{10, 1.000}, {11, 1.033}, {12, 1.066}, {13, 1.099}});
  EXPECT_EQ(b.image_of(0, 1.005), 10);
  EXPECT_EQ(b.image_of(0, 1.090), 13);
  EXPECT_EQ(b.for_frame(0, 1.095).size(), 1u);
  EXPECT_FALSE(b.image_of(0, 1.2));  // 101 ms from the last image
  EXPECT_TRUE(b.for_frame(0, 1.2).empty());
  EXPECT_THROW(DetectionIndex(all, by_t), std::invalid_argument);  // no stamps
}

TEST(CocoDetections, MissingFieldIsAnInputErrorAndOutsideBoxesAreDropped) {
  const auto dir = testing::temp_dir();
  // A results file whose third entry lacks its bbox.
  const auto bad = testing::write_file(dir / "bad.json", R"([
    {"image_id": 0, "bbox": [10, 20, 30, 40], "score": 0.9, "category": "boat"},
    {"image_id": 1, "bbox": [10, 20, 30, 40], "score": 0.8, "category": "boat"},
    {"image_id": 1, "score": 0.7, "category": "boat"}
  ])");
  try {
    (void)read_coco_detections(bad);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), bad.string());
    EXPECT_NE(e.reason().find("bbox"), std::string::npos);
  }
  // Boxes outside the image: the reader clips or drops them with a warning; what it keeps is
  // usable by the fusion.
  const auto good = testing::write_file(dir / "good.json", R"([
    {"image_id": 0, "bbox": [10, 20, 30, 40], "score": 0.9, "category": "boat"},
    {"image_id": 0, "bbox": [1300, 20, 30, 40], "score": 0.9, "category": "boat"},
    {"image_id": 0, "bbox": [1230, 20, 30, 40], "score": 0.9, "category": "boat"}
  ])");
  std::vector<std::string> warnings;
  CocoReadOptions opt;
  opt.image_width = 1242;
  opt.image_height = 375;
  const auto dets = read_coco_detections(good, opt, [&](const std::string& w) { warnings.push_back(w); });
  EXPECT_EQ(dets.size(), 2u);
  EXPECT_FALSE(warnings.empty());
  const auto usable = usable_detections(dets, 1242, 375, {});
  ASSERT_EQ(usable.size(), 2u);
  EXPECT_LE(usable[1].box.x2, 1242.0);
}

std::vector<ObstacleFrame> two_frames() {
  ObstacleFrame f;
  f.frame_index = 7;
  f.stamp = 0.7;
  f.T_inertial_lidar = SE3::from_xyz_yaw(Vec3(1, 2, 3), 0.5);
  Obstacle o;
  o.id = 4;
  o.cls = ObjectClass::Boat;
  o.state = TrackState::Confirmed;
  o.motion = MotionState::Moving;
  o.position = Vec2(12.25, -3.0 / 7.0);
  o.velocity = Vec2(1.5, -0.25);
  o.heading = 0.1;
  o.width = 2.0;
  o.length = 5.0;
  o.visible_width = 0.5;
  o.visible_length = 4.5;
  o.detection_index = 2;
  o.label_track_id = 9;
  f.obstacles = {o};
  ObstacleFrame g = f;
  g.frame_index = 8;
  g.stamp = 0.8;
  g.obstacles[0].state = TrackState::Coasting;
  g.obstacles[0].detection_index = -1;
  return {f, g};
}

TEST(ObstacleIo, CsvRowsByHand) {
  const auto path = testing::temp_dir() / "obstacles.csv";
  write_obstacles_csv(path, two_frames());
  std::ifstream in(path);
  std::string header, row1, row2, extra;
  std::getline(in, header);
  std::getline(in, row1);
  std::getline(in, row2);
  EXPECT_FALSE(std::getline(in, extra));
  EXPECT_EQ(header,
            "frame,stamp,id,class,state,motion,x,y,vx,vy,heading,width,length,visible_width,visible_length,"
            "detection_index,label_track_id,structure");
  EXPECT_EQ(row1.substr(0, row1.find(",-0.428")), "7,0.69999999999999996,4,Boat,confirmed,moving,12.25");
  EXPECT_NE(row2.find(",coasting,"), std::string::npos);
  // x of the first row reads back exactly.
  std::stringstream ss(row1);
  std::string cell;
  for (int i = 0; i < 8; ++i) std::getline(ss, cell, ',');
  EXPECT_EQ(std::stod(cell), -3.0 / 7.0);
  EXPECT_THROW(write_obstacles_csv(testing::temp_dir() / "no" / "such" / "dir" / "x.csv", two_frames()),
               std::runtime_error);
}

TEST(ObstacleIo, JsonRoundTripOfNumbersAndLayout) {
  ObstacleHistories h;
  h[4].id = 4;
  h[4].cls = ObjectClass::Boat;
  ObstacleSample s;
  s.t = 0.7;
  s.position = Vec2(12.25, -3.0 / 7.0);
  s.measured = true;
  h[4].samples = {s};
  Trajectory platform;
  platform.push_back(0.7, SE3::from_xyz_yaw(Vec3(1, 2, 3), 0.5));
  const nlohmann::json j = nlohmann::json::parse(obstacles_to_json(two_frames(), h, platform));
  ASSERT_EQ(j["frames"].size(), 2u);
  EXPECT_EQ(j["frames"][0]["frame"], 7);
  EXPECT_EQ(j["frames"][0]["obstacles"][0]["y"].get<double>(), -3.0 / 7.0);
  EXPECT_EQ(j["frames"][0]["obstacles"][0]["motion"], "moving");
  EXPECT_EQ(j["frames"][1]["obstacles"][0]["state"], "coasting");
  EXPECT_EQ(j["frames"][0]["T_inertial_lidar"].size(), 16u);
  EXPECT_DOUBLE_EQ(j["frames"][0]["T_inertial_lidar"][3].get<double>(), 1.0);  // row-major: t_x
  EXPECT_EQ(j["histories"][0]["samples"][0]["y"].get<double>(), -3.0 / 7.0);
  EXPECT_EQ(j["platform"][0]["t"].get<double>(), 0.7);
}

}  // namespace
}  // namespace liotrack
