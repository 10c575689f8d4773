#pragma once
// Overlap of boxes: rotated-box IoU in bird's-eye view and in 3D, the generalized IoU (GIoU)
// that AB3DMOT associates with, and the IoU of image boxes; plus the 2D polygon routines they
// are made of.
//
//   IoU  = I / U,            U = V_a + V_b - I
//   GIoU = I / U - (C - U) / C                           (Rezatofighi et al., CVPR 2019)
// In 3D (as AB3DMOT's giou_3d): I = area(footprint_a ^ footprint_b) * z-overlap,
// C = area(convex hull of both footprints) * z-span of the union. In BEV the same with areas.
// IoU is in [0, 1]; GIoU in (-1, 1], equal to IoU when one box contains the other.
//
// Boxes with a zero extent are allowed (their IoU is 0, and 0 when both are empty); a negative
// extent or a non-finite value throws std::invalid_argument. The box functions do not allocate.

#include <span>
#include <vector>

#include "liotrack/geometry/box.hpp"

namespace liotrack {

/// Area of a simple polygon (shoelace formula), either orientation; 0 for fewer than 3 points.
[[nodiscard]] double polygon_area(std::span<const Vec2> polygon);

/// Sutherland-Hodgman: the part of `subject` inside the convex polygon `clip` (either
/// orientation; `subject` must be convex for the result to be a single polygon). Empty when
/// they do not overlap.
[[nodiscard]] std::vector<Vec2> clip_convex_polygon(std::span<const Vec2> subject,
                                                    std::span<const Vec2> clip);

/// Convex hull (Andrew's monotone chain), counter-clockwise, without collinear points.
[[nodiscard]] std::vector<Vec2> convex_hull(std::span<const Vec2> points);

/// The box's footprint in the x-y plane: corners 0-3 of Box3::corners(), counter-clockwise.
[[nodiscard]] std::array<Vec2, 4> footprint(const Box3& box);

/// Bird's-eye IoU of the rotated footprints.
[[nodiscard]] double iou_bev(const Box3& a, const Box3& b);
/// Bird's-eye GIoU: footprints and their convex hull.
[[nodiscard]] double giou_bev(const Box3& a, const Box3& b);
/// 3D IoU of upright boxes: footprint intersection times z-overlap over the union volume.
[[nodiscard]] double iou_3d(const Box3& a, const Box3& b);
/// 3D GIoU as AB3DMOT: the enclosing volume is the footprints' hull times the union z-span.
[[nodiscard]] double giou_3d(const Box3& a, const Box3& b);

/// IoU of image boxes (continuous pixel coordinates, no +1); 0 when the union is empty.
[[nodiscard]] double iou_2d(const Box2& a, const Box2& b);

}  // namespace liotrack
