#pragma once
// A classical LiDAR object detector that needs no trained model: ground segmentation (concentric
// zones, ground_segmentation.hpp) -> removal of the static background (background_memory.hpp,
// when a pose is given) -> Euclidean clustering of what remains (cloud/clustering.hpp) -> an
// oriented box per cluster (box_fitting.hpp) -> class and score from size, shape and point
// count (object_classifier.hpp). The output is what the trackers take: Object3D in the LiDAR
// frame, id = -1.
//
// Working frame: the LiDAR frame, or, with level_with_pose and a pose, the LiDAR frame turned
// so that z is the world's up (roll and pitch of T_world_lidar removed, the heading kept; for
// a rolling vessel). Boxes are built there and turned back into the LiDAR frame (upright in the
// working frame, Box3::transformed).
//
// Per sweep: non-finite points are neither ground nor background and are never clustered;
// points closer than ground.zone_edges.front() (the ego vehicle) or farther than max_range are
// not clustered; points higher than max_point_height above the local ground are not clustered
// (canopies, overhangs) but do enter the background memory. The background acts on clusters,
// not points (removing points cuts walls into car-sized pieces): a cluster with at least
// background_fraction of its points in background voxels is background (background_fraction
// <= 0: background points are removed before clustering instead). Clusters larger than
// max_object_extent are structure: no box, and their voxels are marked in the memory. A
// classified cluster thinner than continuation_max_width whose long axis runs on into
// background voxels (any long-lived voxel with continuation_static) within
// continuation_length is a piece of a wall cut out by occlusion and is dropped. A classified
// cluster with more than max_static_fraction of its points in long-lived voxels is static and
// is dropped (harbour preset; off by default, so parked cars stay). The detector
// is stateful (the memory and a sweep counter that fills Object3D::frame): one detector per
// sensor stream, sweeps in time order; reset() starts a new stream.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string_view>
#include <vector>

#include "liotrack/cloud/clustering.hpp"
#include "liotrack/detection/background_memory.hpp"
#include "liotrack/detection/box_fitting.hpp"
#include "liotrack/detection/ground_segmentation.hpp"
#include "liotrack/detection/object_classifier.hpp"
#include "liotrack/geometry/point_cloud.hpp"
#include "liotrack/io/object.hpp"

namespace liotrack {

/// Named ClassicalDetectorConfig (not DetectorConfig: that is the simulator's detector model).
struct ClassicalDetectorConfig {
  GroundSegmentationConfig ground;
  BackgroundMemoryConfig background;
  bool use_background = true;        ///< remove the static background when a pose is given
  double background_fraction = 0.3;  ///< clusters with at least this fraction of background points are background
  ClusteringConfig clustering{0.5, 5, std::numeric_limits<std::size_t>::max(), 0.0, ClusterSpace::Xy, ClusterSearch::Grid};
  BoxFitConfig box;
  ClassifierConfig classifier;
  double max_range = 60.0;           ///< m, bird's-eye range of the points clustered
  double max_point_height = 3.0;     ///< m above the local ground; higher points are not clustered
  double max_object_extent = 16.0;   ///< m, larger clusters (axis-aligned bird's-eye extent) are structure
  bool mark_structure = true;        ///< mark the voxels of structure clusters in the memory
  double continuation_length = 8.0;  ///< m, a cluster whose line continues into background this far is a wall piece (0: off)
  double continuation_offset = 0.3;  ///< m, lateral tolerance of that continuation
  double continuation_max_width = 0.3;  ///< m, only clusters this thin (one face) are tested
  bool continuation_static = false;  ///< the continuation may be any long-lived voxel, not only background
  double max_static_fraction = 1.0;  ///< classified clusters with more of their points in long-lived voxels are dropped (>= 1: off)
  bool level_with_pose = false;      ///< work in the gravity-levelled LiDAR frame when a pose is given
  bool keep_unknown = false;         ///< also report clusters no rule accepts (Unknown, score 0)
  double min_score = 0.0;            ///< detections scoring less are dropped

  template <class V>
  void fields(V& v) {
    v("ground", ground, "ground segmentation");
    v("background", background, "background voxel memory");
    v("use_background", use_background, "remove the static background when a pose is given");
    v("background_fraction", background_fraction, "clusters with this fraction of background points are background (<= 0: remove points)");
    v("clustering", clustering, "Euclidean clustering");
    v("box", box, "box fitting");
    v("classifier", classifier, "class rules");
    v("max_range", max_range, "m, range of the clustered points");
    v("max_point_height", max_point_height, "m above ground, higher points are not clustered");
    v("max_object_extent", max_object_extent, "m, larger clusters are structure");
    v("mark_structure", mark_structure, "mark structure clusters in the background memory");
    v("continuation_length", continuation_length, "m, reach of the wall-continuation test (0: off)");
    v("continuation_offset", continuation_offset, "m, lateral tolerance of the wall-continuation test");
    v("continuation_max_width", continuation_max_width, "m, widest cluster the wall-continuation test applies to");
    v("continuation_static", continuation_static, "continuation into any long-lived voxel (quay walls)");
    v("max_static_fraction", max_static_fraction, "classified clusters with more points in long-lived voxels are dropped (>= 1: off)");
    v("level_with_pose", level_with_pose, "level the sweep with the pose's roll and pitch");
    v("keep_unknown", keep_unknown, "report unclassified clusters too");
    v("min_score", min_score, "detections scoring less are dropped");
  }
  /// Throws ConfigError naming the field (nested ones as "ground.max_tilt").
  void validate() const;
};

/// Presets: "urban" (HDL-64E at 1.73 m, KITTI: Car, Pedestrian, Cyclist) and "harbour" (VLP-16
/// 2 m above the water on a rolling vessel: Boat only, levelled). ConfigError otherwise.
[[nodiscard]] ClassicalDetectorConfig classical_detector_preset(std::string_view name);

/// Seconds spent per stage of one detect() call.
struct DetectionTiming {
  double ground = 0.0;      ///< s, levelling and ground segmentation
  double background = 0.0;  ///< s, memory update and lookup (0 without a pose)
  double clustering = 0.0;  ///< s, candidate selection and clustering
  double boxes = 0.0;       ///< s, box fitting, classification, structure marking
  double total = 0.0;       ///< s
};

struct DetectionResult {
  std::vector<Object3D> objects;          ///< LiDAR frame, id = -1, score in (0, 1]
  std::vector<std::uint8_t> ground;       ///< per input point: 1 ground
  std::vector<std::uint8_t> background;   ///< per input point: 1 static background
  std::size_t num_candidates = 0;         ///< points clustered
  std::size_t num_clusters = 0;
  std::size_t num_structures = 0;         ///< clusters larger than max_object_extent
  std::size_t num_background_clusters = 0;  ///< clusters rejected as background
  std::size_t num_wall_pieces = 0;        ///< classified clusters rejected as continuing a background wall
  std::size_t num_static = 0;             ///< classified clusters rejected as static (max_static_fraction)
  DetectionTiming timing;
};

class ClassicalDetector {
 public:
  /// Validates the config (ConfigError).
  explicit ClassicalDetector(const ClassicalDetectorConfig& config);

  /// Detects the objects of one sweep (LiDAR frame). With T_world_lidar the background memory
  /// is updated and used; without it no point is background. std::invalid_argument for a
  /// non-finite pose.
  [[nodiscard]] DetectionResult detect(const PointCloud& sweep_lidar,
                                       const std::optional<SE3>& T_world_lidar = std::nullopt);

  /// Forgets the background memory and restarts the sweep counter.
  void reset();
  [[nodiscard]] const BackgroundMemory& memory() const { return memory_; }
  [[nodiscard]] const ClassicalDetectorConfig& config() const { return config_; }

 private:
  ClassicalDetectorConfig config_;
  GroundSegmenter ground_;
  BackgroundMemory memory_;
  int frame_ = 0;
};

}  // namespace liotrack
