#pragma once
// From the points of one detection's frustum to a bird's-eye measurement [x y w l psi]
// (seed 001, Sec. IV-B4/5), for every box instead of the nearest obstacle only:
//
// 1. thin the frustum points on a 3D voxel grid (cloud/voxel_downsample.hpp, first point of a
//    voxel, newest sweep first) and drop water/ground (fusion/ground_removal.hpp);
// 2. Euclidean clusters in bird's-eye view (cloud/clustering.hpp, the seed's tolerance and
//    min/max sizes);
// 3. choose the box's cluster by a stated rule (ClusterChoice); BestFit projects each cluster
//    into the image and takes the highest IoU of its pixel bounds with the box, the rows grown
//    by half the scanner's beam spacing on each side (a sparse scanner samples a far object's
//    height with one or two beams), the nearer cluster among those within `fit_iou_margin` of
//    the best; with merge_gap > 0, the box's other clusters within merge_gap (closest points,
//    bird's-eye) of the chosen one join it, transitively (a far object seen by one or two beams
//    of a rolling sensor falls apart where the beam passes over its gunwale);
// 4. thin the chosen cluster on a bird's-eye grid (fit_cell) and fit a rectangle to it (PCA as
//    Eq. 2, or L-shape / minimum-area rectangle, cloud/cluster_geometry.hpp): the visible
//    rectangle;
// 5. complete the hidden extent with the class prior (fusion/bev_rect.hpp, complete_rect; the
//    tracker redoes it with the matched track's heading and size), and for a box cut by the
//    image's left or right border the part beyond the border (complete_cut);
// 6. optionally (box_bearing) centre the rectangle's silhouette on the box (centre_on_box).

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "liotrack/cloud/clustering.hpp"
#include "liotrack/core/config.hpp"
#include "liotrack/fusion/bev_rect.hpp"
#include "liotrack/fusion/ground_removal.hpp"
#include "liotrack/io/calibration.hpp"
#include "liotrack/io/object.hpp"

namespace liotrack {

enum class ClusterChoice { MostPoints, Nearest, BestFit };
inline constexpr EnumNames<ClusterChoice, 3> kClusterChoiceNames{{
    {ClusterChoice::MostPoints, "most_points"},
    {ClusterChoice::Nearest, "nearest"},
    {ClusterChoice::BestFit, "best_fit"},
}};

struct ObstacleMeasurementConfig {
  double voxel_size = 0.2;          ///< m, 3D thinning of frustum points (0 = off)
  ClusteringConfig clustering = default_clustering();
  ClusterChoice choice = ClusterChoice::BestFit;
  double fit_iou_margin = 0.1;      ///< BestFit: clusters this close to the best IoU compete by range
  double vertical_resolution = 0.4; ///< deg, scanner beam spacing (HDL-64E 0.4, VLP-16 2.0), BestFit
  double merge_gap = 0.0;           ///< m, clusters of the box this close to the chosen one join it (0 = off)
  bool box_bearing = false;         ///< centre the rectangle's silhouette on the box (uncut boxes)
  double box_bearing_slack = 1.0;   ///< m, largest shift by box_bearing beyond half the unexplained extent
  RectFit fit = RectFit::LShape;
  LShapeConfig lshape = default_lshape();
  double fit_cell = 0.1;            ///< m, bird's-eye thinning of the chosen cluster before the fit (0 = off)
  bool complete_hidden_extent = true;
  SizePriors priors;
  FaceView face_view;               ///< which extents a view shows whole (completion)
  double max_length = 30.0;         ///< m, a longer visible cluster is structure, not an obstacle
  double border_px = 2.0;           ///< px, a box this close to the left/right border is truncated

  static LShapeConfig default_lshape() {
    LShapeConfig c;
    c.angle_step = 0.034906585039886591;  // 2 degrees: half the cost of 1, same centres on KITTI
    return c;
  }
  static ClusteringConfig default_clustering() {
    ClusteringConfig c;
    c.tolerance = 0.5;
    c.min_cluster_size = 4;
    c.max_cluster_size = 20000;
    c.space = ClusterSpace::Xy;
    return c;
  }
  template <class V>
  void fields(V& v) {
    v("voxel_size", voxel_size, "m, voxel thinning of frustum points, 0 = off");
    v("clustering", clustering, "bird's-eye Euclidean clustering (seed's tolerance, min/max size)");
    v("choice", choice, "most_points|nearest|best_fit", kClusterChoiceNames);
    v("fit_iou_margin", fit_iou_margin, "best_fit: IoU margin within which the nearer cluster wins");
    v("vertical_resolution", vertical_resolution, "deg, beam spacing of the scanner (best_fit rows)");
    v("merge_gap", merge_gap, "m, clusters of the box this close (bird's-eye) to the chosen one join it, 0 = off");
    v("box_bearing", box_bearing, "centre the rectangle's silhouette on the box's centre column (uncut boxes)");
    v("box_bearing_slack", box_bearing_slack, "m, largest box_bearing shift beyond half the unexplained extent");
    v("fit", fit, "pca|l_shape|min_area", kRectFitNames);
    v("lshape", lshape, "L-shape fit");
    v("fit_cell", fit_cell, "m, bird's-eye thinning of the cluster before the fit, 0 = off");
    v("complete_hidden_extent", complete_hidden_extent, "shift the centre by the hidden extent");
    v("priors", priors, "class footprints for the hidden extent");
    v("face_view", face_view, "view angles at which a face shows its whole extent");
    v("max_length", max_length, "m, longer clusters are structure and give no measurement");
    v("border_px", border_px, "px, boxes this close to the left/right image border are truncated");
  }
  void validate() const;
};

/// What one detection box yields.
struct ObstacleMeasurement {
  int detection_index = -1;        ///< into the frame's detections_2d
  ObjectClass cls = ObjectClass::Unknown;
  double score = 1.0;
  int label_track_id = -1;         ///< Detection2D::track_id (ground truth, when from labels)
  BevRect visible;                 ///< rectangle fitted to the chosen cluster (heading mod pi)
  CompletedRect completed;         ///< after complete_rect without a track (association)
  Vec2 prior = Vec2::Zero();       ///< m, the class footprint (length, width) used
  FaceView face_view;              ///< the view angles of its completion (config.face_view)
  Vec2 sensor_xy = Vec2::Zero();   ///< m, the LiDAR origin in the bird's-eye plane
  std::size_t num_points = 0;      ///< points of the chosen cluster (after thinning)
  std::size_t num_clusters = 0;    ///< clusters found in the frustum
  double range = 0.0;              ///< m, sensor to visible centre
  double fit_iou = 0.0;            ///< IoU of the cluster's (row-grown) pixel bounds with the box
  bool truncated = false;          ///< the box touches the image's left or right border
  Vec2 cut = Vec2::Zero();         ///< unit, bird's-eye direction out of the view through the border
                                   ///< cutting the box (zero: no cut, or both borders); see complete_cut
  /// With box_bearing and an uncut box: the projection of inertial points to pixels,
  /// G = P T_cam_inertial (zero: none), the box's centre column and the camera's inertial
  /// height, so that centre_on_box can move a rectangle across the line of sight until its
  /// silhouette is centred on the box.
  Eigen::Matrix<double, 3, 4> G_inertial = Eigen::Matrix<double, 3, 4>::Zero();
  double box_centre_u = 0.0;        ///< px
  double camera_z = 0.0;            ///< m, inertial height of the camera centre
  double bearing_slack = 1.0;       ///< m, config.box_bearing_slack
  std::vector<Vec2> points;        ///< the chosen cluster (bird's-eye, inertial, thinned by fit_cell)
  std::vector<float> age;          ///< s, sweep age of each point (merged sweeps)
};

/// The rectangle moved across the line of sight until the midpoint of the image columns of its
/// corners (at the camera's height) is the box's centre column (two Newton steps). A far object
/// seen by one beam yields a cluster covering part of its silhouette; the camera box covers all
/// of it. Unchanged without box_bearing, for a cut box, behind the camera, and when the shift
/// exceeds half the rectangle's unexplained extent (length - visible_length, likewise width)
/// plus m.bearing_slack: then the cluster is not the box's object (e.g. a pier in front of a hidden
/// boat), and pulling it towards the box would fake motion as the view changes.
[[nodiscard]] CompletedRect centre_on_box(const ObstacleMeasurement& m, const CompletedRect& rect);

/// Steps 1-6 for one box of class `cls` (step 5 with the class prior and no track; the tracker
/// redoes it with the track's heading and size). `points_lidar` are the (merged) points in the
/// current LiDAR frame with their sweep ages (empty: all 0), `indices` the frustum's. nullopt
/// when no cluster survives (no points, all ground, too small) or the chosen one is longer
/// than max_length. Sets everything but detection_index, score and label_track_id.
[[nodiscard]] std::optional<ObstacleMeasurement> measure_box(
    std::span<const Vec3> points_lidar, std::span<const float> ages,
    std::span<const std::uint32_t> indices, const Box2& box, ObjectClass cls, const Camera& camera,
    const SE3& T_inertial_lidar, const Vec3& up, const GroundRemovalConfig& ground,
    const ObstacleMeasurementConfig& config);

}  // namespace liotrack
