#include "liotrack/geometry/overlap.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace liotrack {

namespace {

// A polygon in a fixed buffer, so that the box functions never allocate. Capacity 64 is never
// exceeded: each half-plane clip emits at most two points per input point, and the footprint
// intersection starts from 4 points and clips 4 times (4 * 2^4 = 64).
template <std::size_t N>
struct FixedPolygon {
  std::array<Vec2, N> v;
  std::size_t n = 0;
  void clear() { n = 0; }
  void push_back(const Vec2& p) { v[n++] = p; }
  [[nodiscard]] std::size_t size() const { return n; }
  const Vec2& operator[](std::size_t i) const { return v[i]; }
};
using ClipBuffer = FixedPolygon<64>;

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Shoelace formula, positive for counter-clockwise polygons.
template <class Poly>
double signed_area(const Poly& p) {
  const std::size_t n = p.size();
  if (n < 3) return 0.0;
  double twice = 0.0;
  for (std::size_t i = 0; i < n; ++i) twice += cross(p[i], p[(i + 1) % n]);
  return 0.5 * twice;
}

// One Sutherland-Hodgman step: keeps the part of `in` on the inner side of the directed line
// a -> b (the left side when orientation = +1, the right side when -1).
template <class In, class Out>
void clip_half_plane(const In& in, const Vec2& a, const Vec2& b, double orientation, Out& out) {
  out.clear();
  const std::size_t n = in.size();
  const Vec2 e = b - a;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& p = in[i];
    const Vec2& q = in[(i + 1) % n];
    const double sp = orientation * cross(e, p - a);
    const double sq = orientation * cross(e, q - a);
    if (sp >= 0.0) out.push_back(p);
    // The signs differ, so sp - sq != 0 and the crossing lies on the segment.
    if ((sp >= 0.0) != (sq >= 0.0)) out.push_back(p + (sp / (sp - sq)) * (q - p));
  }
}

// Sutherland-Hodgman over every edge of the convex `clip`; ping-pongs between two buffers and
// returns the one holding the result.
template <class Buf, class Subject, class Clip>
const Buf& clip_polygon(const Subject& subject, const Clip& clip, Buf& b0, Buf& b1) {
  b0.clear();
  for (std::size_t i = 0; i < subject.size(); ++i) b0.push_back(subject[i]);
  const double area = signed_area(clip);
  if (area == 0.0 || clip.size() < 3) {
    b0.clear();
    return b0;
  }
  const double orientation = area > 0.0 ? 1.0 : -1.0;
  Buf* in = &b0;
  Buf* out = &b1;
  for (std::size_t i = 0; i < clip.size() && in->size() > 0; ++i) {
    clip_half_plane(*in, clip[i], clip[(i + 1) % clip.size()], orientation, *out);
    std::swap(in, out);
  }
  return *in;
}

// Andrew's monotone chain over pts[0, n) (sorted and deduplicated in place) into `hull`,
// counter-clockwise, dropping points on hull edges; returns the hull's size. `hull` needs room
// for 2 n points.
template <class Pts, class Hull>
std::size_t monotone_chain(Pts& pts, std::size_t n, Hull& hull) {
  if (n == 0) return 0;
  const auto first = pts.begin();
  const auto last = pts.begin() + static_cast<std::ptrdiff_t>(n);
  std::sort(first, last, [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  // Repeated points (shared corners of identical boxes) would survive as a 2-point "hull".
  n = static_cast<std::size_t>(std::unique(first, last) - first);
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {  // lower hull, left to right
    while (k >= 2 && cross(hull[k - 1] - hull[k - 2], pts[i] - hull[k - 2]) <= 0.0) --k;
    hull[k++] = pts[i];
  }
  const std::size_t lower = k + 1;
  for (std::size_t i = n - 1; i-- > 0;) {  // upper hull, right to left
    while (k >= lower && cross(hull[k - 1] - hull[k - 2], pts[i] - hull[k - 2]) <= 0.0) --k;
    hull[k++] = pts[i];
  }
  return k > 1 ? k - 1 : k;  // the last point repeats the first
}

void check_overlap_box(const Box3& b, const char* where) {
  if (!b.center.allFinite() || !b.size.allFinite() || !std::isfinite(b.yaw)) {
    throw std::invalid_argument(std::string(where) + ": box has a non-finite value");
  }
  if (b.size.minCoeff() < 0.0) {
    throw std::invalid_argument(std::string(where) + ": box size is negative");
  }
}

// Area of the intersection of the two footprints; 0 without clipping when the circumcircles
// are apart (most track-detection pairs in a tracker).
double footprint_intersection(const Box3& a, const Box3& b) {
  const double ra = 0.5 * std::hypot(a.size.x(), a.size.y());
  const double rb = 0.5 * std::hypot(b.size.x(), b.size.y());
  if ((a.center.head<2>() - b.center.head<2>()).squaredNorm() > (ra + rb) * (ra + rb)) return 0.0;
  const std::array<Vec2, 4> fa = footprint(a);
  const std::array<Vec2, 4> fb = footprint(b);
  ClipBuffer b0;
  ClipBuffer b1;
  return std::abs(signed_area(clip_polygon(fa, fb, b0, b1)));
}

// Area of the convex hull of both footprints (GIoU's enclosing shape in BEV).
double hull_area(const Box3& a, const Box3& b) {
  const std::array<Vec2, 4> fa = footprint(a);
  const std::array<Vec2, 4> fb = footprint(b);
  std::array<Vec2, 8> pts;
  std::copy(fa.begin(), fa.end(), pts.begin());
  std::copy(fb.begin(), fb.end(), pts.begin() + 4);
  FixedPolygon<16> hull;
  hull.n = monotone_chain(pts, pts.size(), hull.v);
  return signed_area(hull);
}

double z_overlap(const Box3& a, const Box3& b) {
  const double top = std::min(a.center.z() + 0.5 * a.size.z(), b.center.z() + 0.5 * b.size.z());
  const double bottom = std::max(a.center.z() - 0.5 * a.size.z(), b.center.z() - 0.5 * b.size.z());
  return std::max(0.0, top - bottom);
}

double z_span(const Box3& a, const Box3& b) {
  const double top = std::max(a.center.z() + 0.5 * a.size.z(), b.center.z() + 0.5 * b.size.z());
  const double bottom = std::min(a.center.z() - 0.5 * a.size.z(), b.center.z() - 0.5 * b.size.z());
  return top - bottom;
}

// IoU - (C - U) / C, with the conventions of the header for empty boxes.
double giou_from(double inter, double uni, double hull) {
  if (!(uni > 0.0) || !(hull > 0.0)) return 0.0;
  return inter / uni - (hull - uni) / hull;
}

}  // namespace

double polygon_area(std::span<const Vec2> polygon) { return std::abs(signed_area(polygon)); }

std::vector<Vec2> clip_convex_polygon(std::span<const Vec2> subject, std::span<const Vec2> clip) {
  std::vector<Vec2> b0;
  std::vector<Vec2> b1;
  return clip_polygon(subject, clip, b0, b1);
}

std::vector<Vec2> convex_hull(std::span<const Vec2> points) {
  std::vector<Vec2> pts(points.begin(), points.end());
  std::vector<Vec2> hull(2 * pts.size());
  hull.resize(monotone_chain(pts, pts.size(), hull));
  return hull;
}

std::array<Vec2, 4> footprint(const Box3& box) {
  const double c = std::cos(box.yaw);
  const double s = std::sin(box.yaw);
  const double hl = 0.5 * box.size.x();
  const double hw = 0.5 * box.size.y();
  const Vec2 ctr = box.center.head<2>();
  const Vec2 ex(c * hl, s * hl);   // half the length along the heading
  const Vec2 ey(-s * hw, c * hw);  // half the width to the left
  return {ctr + ex + ey, ctr - ex + ey, ctr - ex - ey, ctr + ex - ey};
}

double iou_bev(const Box3& a, const Box3& b) {
  check_overlap_box(a, "iou_bev");
  check_overlap_box(b, "iou_bev");
  const double inter = footprint_intersection(a, b);
  const double uni = a.size.x() * a.size.y() + b.size.x() * b.size.y() - inter;
  return uni > 0.0 ? inter / uni : 0.0;
}

double giou_bev(const Box3& a, const Box3& b) {
  check_overlap_box(a, "giou_bev");
  check_overlap_box(b, "giou_bev");
  const double inter = footprint_intersection(a, b);
  const double uni = a.size.x() * a.size.y() + b.size.x() * b.size.y() - inter;
  return giou_from(inter, uni, hull_area(a, b));
}

double iou_3d(const Box3& a, const Box3& b) {
  check_overlap_box(a, "iou_3d");
  check_overlap_box(b, "iou_3d");
  const double dz = z_overlap(a, b);
  const double inter = dz > 0.0 ? footprint_intersection(a, b) * dz : 0.0;
  const double uni = a.volume() + b.volume() - inter;
  return uni > 0.0 ? inter / uni : 0.0;
}

double giou_3d(const Box3& a, const Box3& b) {
  check_overlap_box(a, "giou_3d");
  check_overlap_box(b, "giou_3d");
  const double dz = z_overlap(a, b);
  const double inter = dz > 0.0 ? footprint_intersection(a, b) * dz : 0.0;
  const double uni = a.volume() + b.volume() - inter;
  return giou_from(inter, uni, hull_area(a, b) * z_span(a, b));
}

double iou_2d(const Box2& a, const Box2& b) {
  if (!std::isfinite(a.x1) || !std::isfinite(a.y1) || !std::isfinite(a.x2) || !std::isfinite(a.y2) ||
      !std::isfinite(b.x1) || !std::isfinite(b.y1) || !std::isfinite(b.x2) || !std::isfinite(b.y2)) {
    throw std::invalid_argument("iou_2d: box has a non-finite value");
  }
  const double ix = std::max(0.0, std::min(a.x2, b.x2) - std::max(a.x1, b.x1));
  const double iy = std::max(0.0, std::min(a.y2, b.y2) - std::max(a.y1, b.y1));
  const double inter = a.empty() || b.empty() ? 0.0 : ix * iy;
  const double uni = a.area() + b.area() - inter;
  return uni > 0.0 ? inter / uni : 0.0;
}

}  // namespace liotrack
