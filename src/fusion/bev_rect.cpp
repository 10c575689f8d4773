#include "liotrack/fusion/bev_rect.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <tuple>

namespace liotrack {

namespace {


void check_prior(const std::vector<double>& p, const char* field) {
  require(p.size() == 2, field, "needs {length, width}");
  require(std::isfinite(p[0]) && std::isfinite(p[1]) && p[0] >= 0.0 && p[1] >= 0.0, field,
          "length and width must be finite and >= 0");
  require(p[0] >= p[1], field, "length must be >= width");
}

// Penalty of a visible extent longer than the reference: strong evidence against the hypothesis.
double over(double e, double E) {
  const double d = std::max(0.0, e - E);
  return 4.0 * d * d;
}

}  // namespace

void SizePriors::validate() const {
  check_prior(car, "car");
  check_prior(van, "van");
  check_prior(truck, "truck");
  check_prior(pedestrian, "pedestrian");
  check_prior(cyclist, "cyclist");
  check_prior(boat, "boat");
  check_prior(other, "other");
}

Vec2 SizePriors::of(ObjectClass cls) const {
  const std::vector<double>* p = &other;
  switch (cls) {
    case ObjectClass::Car: p = &car; break;
    case ObjectClass::Van: p = &van; break;
    case ObjectClass::Truck: p = &truck; break;
    case ObjectClass::Pedestrian:
    case ObjectClass::PersonSitting:
    case ObjectClass::Person: p = &pedestrian; break;
    case ObjectClass::Cyclist: p = &cyclist; break;
    case ObjectClass::Boat: p = &boat; break;
    default: break;
  }
  return p->size() == 2 ? Vec2((*p)[0], (*p)[1]) : Vec2::Zero();
}

BevRect fit_rect(std::span<const Vec2> points, RectFit fit, const LShapeConfig& lshape) {
  OrientedRect r;
  switch (fit) {
    case RectFit::Pca: r = pca_rect(points); break;
    case RectFit::LShape: r = lshape_fit(points, lshape); break;
    case RectFit::MinArea: r = min_area_rect(points); break;
  }
  return {r.center, r.heading, r.length, r.width};
}

BevRect rect_along(std::span<const Vec2> points, double heading) {
  if (points.empty()) throw std::invalid_argument("rect_along: no points");
  const Vec2 u(std::cos(heading), std::sin(heading));
  const Vec2 v(-u.y(), u.x());
  double lo_u = std::numeric_limits<double>::infinity();
  double hi_u = -lo_u;
  double lo_v = lo_u;
  double hi_v = -lo_u;
  for (const Vec2& p : points) {
    lo_u = std::min(lo_u, p.dot(u));
    hi_u = std::max(hi_u, p.dot(u));
    lo_v = std::min(lo_v, p.dot(v));
    hi_v = std::max(hi_v, p.dot(v));
  }
  BevRect r;
  r.center = 0.5 * (lo_u + hi_u) * u + 0.5 * (lo_v + hi_v) * v;
  r.heading = heading;
  r.length = hi_u - lo_u;
  r.width = hi_v - lo_v;
  return r;
}

CompletedRect complete_rect(const BevRect& visible, const Vec2& sensor_xy, const Vec2& reference,
                            std::optional<double> heading_hint, const FaceView& view) {
  if (!(view.grazing_angle >= 0.0 && view.grazing_angle < view.full_angle && view.full_angle <= 90.0)) {
    throw std::invalid_argument("complete_rect: need 0 <= grazing_angle < full_angle <= 90 deg");
  }
  const double sin_grazing = std::sin(view.grazing_angle * kPi / 180.0);
  const double sin_full = std::sin(view.full_angle * kPi / 180.0);
  const double h = visible.heading;
  const Vec2 u(std::cos(h), std::sin(h));
  const Vec2 v(-u.y(), u.x());
  const double L = reference.x();
  const double W = reference.y();
  bool length_along_u = true;
  if (heading_hint) {
    length_along_u = std::abs(angle_diff_mod_pi(*heading_hint, h)) <= 0.25 * kPi;
  } else if (L > 0.0 && W > 0.0) {
    // The side spanning u has normal v: the more squarely it faces the sensor, the more the
    // visible extent along u must match the reference (and likewise for v).
    const Vec2 d = visible.center - sensor_xy;
    const Vec2 s = d.norm() > 1e-9 ? Vec2(d.normalized()) : u;
    const double wu = std::abs(s.dot(v));
    const double wv = std::abs(s.dot(u));
    const double eu = visible.length;
    const double ev = visible.width;
    const double cost_a = wu * (L - eu) * (L - eu) + wv * (W - ev) * (W - ev) + over(eu, L) + over(ev, W);
    const double cost_b = wu * (W - eu) * (W - eu) + wv * (L - ev) * (L - ev) + over(eu, W) + over(ev, L);
    length_along_u = cost_a <= cost_b;
  }
  const Vec2 a_len = length_along_u ? u : v;
  const Vec2 a_wid = length_along_u ? v : Vec2(-u);
  const double e_len = length_along_u ? visible.length : visible.width;
  const double e_wid = length_along_u ? visible.width : visible.length;
  Vec2 c = visible.center;
  const Vec2 d = visible.center - sensor_xy;
  const Vec2 s = d.norm() > 1e-9 ? Vec2(d.normalized()) : a_len;
  // Along each axis the hidden part lies on the far side from the sensor. A sensor within the
  // visible extent along the axis (e.g. straight behind a car, for its width) sees both ends:
  // the hidden part is split evenly and the centre stays. The extent along an axis is seen
  // whole through the faces parallel to it when they face the sensor (normal n, |s . n| >=
  // sin full_angle): then nothing is hidden whatever the reference says; at grazing angles
  // (<= grazing_angle) the extent is hidden; in between the shift is scaled linearly in |s . n|.
  double seen[2] = {1.0, 1.0};
  int axis = 0;
  for (const auto& [a, n, e, E] : {std::tuple{a_len, a_wid, e_len, L}, std::tuple{a_wid, a_len, e_wid, W}}) {
    const int k = axis++;
    const double s_a = a.dot(sensor_xy - visible.center);
    if (std::abs(s_a) <= 0.5 * e) continue;
    const double hidden = 1.0 - std::clamp((std::abs(s.dot(n)) - sin_grazing) / (sin_full - sin_grazing), 0.0, 1.0);
    seen[k] = 1.0 - hidden;
    if (!(E > e)) continue;
    c -= (s_a > 0.0 ? 1.0 : -1.0) * hidden * 0.5 * (E - e) * a;
  }
  CompletedRect out;
  out.seen_length = seen[0];
  out.seen_width = seen[1];
  out.center = c;
  out.heading = std::atan2(a_len.y(), a_len.x());
  out.length = std::max(e_len, L);
  out.width = std::max(e_wid, W);
  out.visible_length = e_len;
  out.visible_width = e_wid;
  return out;
}

CompletedRect complete_cut(const CompletedRect& rect, const BevRect& visible, const Vec2& cut, const Vec2& sensor_xy,
                           const Vec2& reference, double touch) {
  if (!(cut.norm() > 0.5)) return rect;
  const Vec2 n = cut.normalized();
  // The face of the visible rectangle nearest the border line {p : n . (p - sensor) = 0}: the
  // largest signed distance of a face's two corners (inside is negative).
  const Vec2 a_len(std::cos(rect.heading), std::sin(rect.heading));
  const Vec2 a_wid(-a_len.y(), a_len.x());
  const double e_len = rect.visible_length;
  const double e_wid = rect.visible_width;
  // The visible rectangle's extents along rect's axes (rect may have swapped length and width).
  double best = -std::numeric_limits<double>::infinity();
  bool along_length = true;
  double side = 1.0;
  for (const auto& [a, b, ea, eb, is_len] :
       {std::tuple{a_len, a_wid, e_len, e_wid, true}, std::tuple{a_wid, a_len, e_wid, e_len, false}}) {
    for (const double sgn : {1.0, -1.0}) {
      const Vec2 q = visible.center + sgn * 0.5 * ea * a;
      const double d = std::max(n.dot(q + 0.5 * eb * b - sensor_xy), n.dot(q - 0.5 * eb * b - sensor_xy));
      if (d > best) {
        best = d;
        along_length = is_len;
        side = sgn;
      }
    }
  }
  if (best < -touch) return rect;  // the object does not reach the border: nothing is cut
  const Vec2 a = along_length ? a_len : a_wid;
  const double e = along_length ? e_len : e_wid;
  const double E = along_length ? reference.x() : reference.y();
  if (!(E > e)) return rect;
  CompletedRect out = rect;
  const double target = a.dot(visible.center) + side * 0.5 * (E - e);
  out.center += (target - a.dot(rect.center)) * a;
  (along_length ? out.visible_length : out.visible_width) = E;
  (along_length ? out.partial_length : out.partial_width) = E - e;  // E is a guess: uncertain by (E - e)/2
  out.length = std::max(out.length, out.visible_length);
  out.width = std::max(out.width, out.visible_width);
  return out;
}

}  // namespace liotrack
