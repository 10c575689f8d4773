#pragma once
// Bird's-eye rectangles of a cluster and the completion of their hidden extent (the near-side
// bias of a surface cluster, seed 001 Sec. IV-B5 measures the cluster as seen).
//
// A LiDAR sees the sensor-side faces of an object, so a cluster's rectangle is the visible
// part. complete_rect moves its centre by (E - e) / 2 away from the sensor along each object
// axis whose visible extent e is shorter than the reference extent E (class prior, or a
// confirmed track's filtered size when larger):
// - not when the sensor lies within the visible extent along that axis (e.g. straight behind
//   a car, for its width): both ends are seen, the hidden part splits evenly;
// - scaled by how hidden the extent is: the faces parallel to an axis show its whole extent
//   when the line of sight meets them at >= FaceView::full_angle, nothing at <=
//   grazing_angle, linearly in between (a smaller prior than the object then does no harm
//   in a side view).
// Which rectangle axis is the object's length: the track's heading when known, else the
// hypothesis whose reference extents better match the visible ones on the faces that face the
// sensor (a visible extent longer than the reference counts strongly against).

#include <optional>
#include <span>
#include <vector>

#include "liotrack/cloud/cluster_geometry.hpp"
#include "liotrack/core/config.hpp"
#include "liotrack/io/object.hpp"

namespace liotrack {

enum class RectFit { Pca, LShape, MinArea };
inline constexpr EnumNames<RectFit, 3> kRectFitNames{{
    {RectFit::Pca, "pca"}, {RectFit::LShape, "l_shape"}, {RectFit::MinArea, "min_area"}}};

/// Typical footprints {length, width} (m) used as the reference extent of partially seen
/// objects (the larger of the prior and a confirmed track's filtered size); {0, 0} = none.
struct SizePriors {
  // Vehicles and people: medians over the tracks of the ten KITTI label_02 files here
  // (Car 389 tracks 3.91 x 1.62, Van 37: 4.65 x 1.85, Truck 6: 11.3 x 2.47, Pedestrian 25:
  // 0.67 x 0.52, Cyclist 9: 1.65 x 0.48), rounded.
  std::vector<double> car{3.9, 1.6};
  std::vector<double> van{4.65, 1.85};
  std::vector<double> truck{11.0, 2.5};
  std::vector<double> pedestrian{0.7, 0.55};
  std::vector<double> cyclist{1.65, 0.5};
  std::vector<double> boat{7.0, 2.5};  ///< a harbour craft (RIBs 5-7 m, yachts 8-12 m)
  std::vector<double> other{0.0, 0.0};

  template <class V>
  void fields(V& v) {
    v("car", car, "m, {length, width}");
    v("van", van, "m, {length, width}");
    v("truck", truck, "m, {length, width}");
    v("pedestrian", pedestrian, "m, {length, width}");
    v("cyclist", cyclist, "m, {length, width}");
    v("boat", boat, "m, {length, width}");
    v("other", other, "m, {length, width} of the other classes");
  }
  void validate() const;
  /// (length, width) of a class; zeros when there is no prior.
  [[nodiscard]] Vec2 of(ObjectClass cls) const;
};

/// When a face counts as seen: at a view angle (between the line of sight and the face) of at
/// least full_angle its extent is seen whole, at most grazing_angle not at all, linear between.
/// grazing_angle 89, full_angle 90 completes every hidden-looking axis fully (no view test).
struct FaceView {
  double grazing_angle = 10.0;  ///< deg
  double full_angle = 30.0;     ///< deg

  template <class V>
  void fields(V& v) {
    v("grazing_angle", grazing_angle, "deg, a face seen at most this obliquely shows nothing");
    v("full_angle", full_angle, "deg, a face seen at least this squarely shows its whole extent");
  }
};

/// A rectangle in the bird's-eye plane of the inertial frame.
struct BevRect {
  Vec2 center = Vec2::Zero();  ///< m
  double heading = 0.0;        ///< rad, direction of the length axis
  double length = 0.0;         ///< m
  double width = 0.0;          ///< m
};

/// A completed rectangle: centre moved over the hidden extent, heading of the object's length
/// axis, length/width = max(visible, reference); plus the visible extents along those axes
/// (what the Kalman filter's w and l filter, as in the seed).
struct CompletedRect : BevRect {
  double visible_length = 0.0;  ///< m
  double visible_width = 0.0;   ///< m
  /// How squarely the faces show the length / width extent: 1 - the hidden fraction of
  /// complete_rect (1 also when the sensor lies within the visible extent along that axis).
  double seen_length = 1.0;
  double seen_width = 1.0;
  /// m, extent a partial view leaves unexplained along the length / width axis (a face seen
  /// squarely but shorter than the track's size: split by gaps in the scan lines, or partly
  /// occluded), or the guessed hidden part of a cut one (complete_cut); the centre is then
  /// uncertain by half of it along that axis. Set by complete_cut and the tracker's refiner.
  double partial_length = 0.0;
  double partial_width = 0.0;
};

/// Completion of the hidden extent (step 5). `reference` is (length, width) of the object
/// (zeros: no completion along that axis); `heading_hint` the track's heading (mod pi is
/// enough) when known. The result's heading is the object's length axis (mod pi).
[[nodiscard]] CompletedRect complete_rect(const BevRect& visible, const Vec2& sensor_xy, const Vec2& reference,
                                          std::optional<double> heading_hint, const FaceView& view = {});

/// Completion across the side of the camera's view (a box touching the image border, seed 001
/// Fig. 10: "the obstacle appears partially in the camera"): the frustum cuts the cluster at
/// the border line through the sensor, {p : cut . (p - sensor_xy) = 0}, with `cut` the unit
/// bird's-eye direction out of the view (zero: no cut). The face of the visible rectangle
/// nearest that line is the cut one (none when it lies farther than `touch` inside: the object
/// does not reach the border); along the axis across that face the centre's component becomes
/// the visible rectangle's plus (E - e)/2 towards the cut, with E the reference extent, the
/// visible extent is reported as E (a cut extent says nothing about the size) and the partial
/// extent along it as E - e (E is a guess: the Kalman update hardly moves the track along the
/// cut axis, so a wrong E gives no spurious motion). The other axis
/// keeps `rect` (complete_rect's result for `visible`). Nothing changes when E <= e.
[[nodiscard]] CompletedRect complete_cut(const CompletedRect& rect, const BevRect& visible, const Vec2& cut,
                                         const Vec2& sensor_xy, const Vec2& reference, double touch = 1.0);

/// The rectangle of a bird's-eye point set by `fit` (length >= width, heading mod pi).
[[nodiscard]] BevRect fit_rect(std::span<const Vec2> points, RectFit fit, const LShapeConfig& lshape = {});

/// The rectangle with the given heading spanning the points (length along heading, width
/// across; no swap). Throws std::invalid_argument for no points.
[[nodiscard]] BevRect rect_along(std::span<const Vec2> points, double heading);

}  // namespace liotrack
