#include "liotrack/sim/scene.hpp"

#include <algorithm>
#include <cmath>

namespace liotrack {

namespace {

constexpr double kEps = 1e-9;

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

/// Occupancy of the foliage voxel (ix, iy, iz): a uniform number in [0, 1) from its integer
/// coordinates, so that every viewpoint sees the same holes.
double voxel_uniform(std::int64_t ix, std::int64_t iy, std::int64_t iz, std::uint64_t seed) {
  std::uint64_t h = splitmix64(seed ^ static_cast<std::uint64_t>(ix));
  h = splitmix64(h ^ static_cast<std::uint64_t>(iy));
  h = splitmix64(h ^ static_cast<std::uint64_t>(iz));
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

Semantic face_semantic(const Primitive& p, const Vec3& n_world) {
  if (n_world.z() > 0.7 && p.top_semantic != Semantic::Unknown) return p.top_semantic;
  return p.semantic;
}

std::optional<Hit> intersect_oriented_box(const Primitive& p, const Vec3& o, const Vec3& d, double t_max) {
  const double c = std::cos(p.yaw);
  const double s = std::sin(p.yaw);
  const Vec3 r = o - p.center;
  // Into the box frame: Rz(-yaw).
  const Vec3 ol(c * r.x() + s * r.y(), -s * r.x() + c * r.y(), r.z());
  const Vec3 dl(c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z());
  const auto h = intersect_box(p.half_size, ol, dl, t_max);
  if (!h) return std::nullopt;
  const Vec3& nl = h->second;
  Hit hit;
  hit.t = h->first;
  hit.normal = Vec3(c * nl.x() - s * nl.y(), s * nl.x() + c * nl.y(), nl.z());
  hit.semantic = face_semantic(p, hit.normal);
  hit.reflectivity = p.reflectivity;
  return hit;
}

std::optional<Hit> intersect_cylinder(const Primitive& p, const Vec3& o, const Vec3& d, double t_max) {
  const double r = p.half_size.x();
  const double z_lo = p.center.z() - p.half_size.z();
  const double z_hi = p.center.z() + p.half_size.z();
  const double ox = o.x() - p.center.x();
  const double oy = o.y() - p.center.y();
  double best = t_max;
  Vec3 normal = Vec3::UnitZ();
  bool found = false;
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > kEps) {
    const double b = ox * d.x() + oy * d.y();
    const double cc = ox * ox + oy * oy - r * r;
    const double disc = b * b - a * cc;
    if (disc >= 0.0 && cc > 0.0) {  // origin outside the cylinder
      const double t = (-b - std::sqrt(disc)) / a;
      const double z = o.z() + t * d.z();
      if (t > kEps && t < best && z >= z_lo && z <= z_hi) {
        best = t;
        normal = Vec3(ox + t * d.x(), oy + t * d.y(), 0.0) / r;
        found = true;
      }
    }
  }
  for (const double zc : {z_hi, z_lo}) {
    if (std::abs(d.z()) < kEps) break;
    const double t = (zc - o.z()) / d.z();
    if (t <= kEps || t >= best) continue;
    const double x = ox + t * d.x();
    const double y = oy + t * d.y();
    if (x * x + y * y <= r * r) {
      best = t;
      normal = Vec3(0.0, 0.0, zc == z_hi ? 1.0 : -1.0);
      found = true;
    }
  }
  if (!found) return std::nullopt;
  Hit hit;
  hit.t = best;
  hit.normal = normal;
  hit.semantic = face_semantic(p, normal);
  hit.reflectivity = p.reflectivity;
  return hit;
}

std::optional<Hit> intersect_foliage(const Primitive& p, const Vec3& o, const Vec3& d, double t_max,
                                     std::uint64_t seed) {
  const Aabb box = bounds(p);
  const Vec3 inv_d = d.cwiseInverse();
  double t0 = box.entry(o, inv_d, t_max);
  if (t0 < 0.0) return std::nullopt;
  // Exit of the box.
  double t1 = t_max;
  for (int a = 0; a < 3; ++a) {
    const double ta = (box.lo[a] - o[a]) * inv_d[a];
    const double tb = (box.hi[a] - o[a]) * inv_d[a];
    const double far = std::max(ta, tb);
    if (far < t1) t1 = far;
  }
  const double v = p.voxel;
  const Vec3 start = o + (t0 + 1e-7) * d;
  std::int64_t idx[3];
  int step[3];
  double t_next[3];
  double t_delta[3];
  for (int a = 0; a < 3; ++a) {
    idx[a] = static_cast<std::int64_t>(std::floor(start[a] / v));
    step[a] = d[a] > 0.0 ? 1 : -1;
    if (std::abs(d[a]) < kEps) {
      t_next[a] = std::numeric_limits<double>::infinity();
      t_delta[a] = std::numeric_limits<double>::infinity();
    } else {
      const double boundary = static_cast<double>(idx[a] + (step[a] > 0 ? 1 : 0)) * v;
      t_next[a] = (boundary - o[a]) * inv_d[a];
      t_delta[a] = v * std::abs(inv_d[a]);
    }
  }
  // Entry axis of the first voxel: the slab that was crossed last when entering the box.
  int axis = 0;
  {
    double best = -std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
      if (std::abs(d[a]) < kEps) continue;
      const double ta = ((d[a] > 0.0 ? box.lo[a] : box.hi[a]) - o[a]) * inv_d[a];
      if (ta > best) {
        best = ta;
        axis = a;
      }
    }
  }
  double t = t0;
  const Vec3 inv_semi = p.half_size.cwiseInverse();
  for (int guard = 0; guard < 4096 && t <= t1; ++guard) {
    const Vec3 c((static_cast<double>(idx[0]) + 0.5) * v, (static_cast<double>(idx[1]) + 0.5) * v,
                 (static_cast<double>(idx[2]) + 0.5) * v);
    if ((c - p.center).cwiseProduct(inv_semi).squaredNorm() <= 1.0 &&
        voxel_uniform(idx[0], idx[1], idx[2], seed) < p.fill && t > kEps) {
      Hit hit;
      hit.t = t;
      hit.normal = Vec3::Zero();
      hit.normal[axis] = -static_cast<double>(step[axis]);
      hit.semantic = p.semantic;
      hit.reflectivity = p.reflectivity;
      return hit;
    }
    axis = 0;
    if (t_next[1] < t_next[axis]) axis = 1;
    if (t_next[2] < t_next[axis]) axis = 2;
    t = t_next[axis];
    t_next[axis] += t_delta[axis];
    idx[axis] += step[axis];
  }
  return std::nullopt;
}

}  // namespace

std::optional<std::pair<double, Vec3>> intersect_box(const Vec3& half, const Vec3& o, const Vec3& d,
                                                     double t_max) {
  double t0 = -std::numeric_limits<double>::infinity();
  double t1 = t_max;
  int axis = -1;
  double sign = 1.0;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < kEps) {
      if (o[a] < -half[a] || o[a] > half[a]) return std::nullopt;
      continue;
    }
    const double inv = 1.0 / d[a];
    double ta = (-half[a] - o[a]) * inv;
    double tb = (half[a] - o[a]) * inv;
    double s = -1.0;  // entering through the -half face when d > 0
    if (ta > tb) {
      std::swap(ta, tb);
      s = 1.0;
    }
    if (ta > t0) {
      t0 = ta;
      axis = a;
      sign = s;
    }
    t1 = std::min(t1, tb);
    if (t0 > t1) return std::nullopt;
  }
  if (axis < 0 || t0 <= kEps) return std::nullopt;  // origin inside (or touching): no hit
  Vec3 n = Vec3::Zero();
  n[axis] = sign;
  return std::make_pair(t0, n);
}

Aabb bounds(const Primitive& p) {
  Aabb b;
  if (p.kind == PrimitiveKind::Box) {
    const double c = std::abs(std::cos(p.yaw));
    const double s = std::abs(std::sin(p.yaw));
    const Vec3 e(c * p.half_size.x() + s * p.half_size.y(), s * p.half_size.x() + c * p.half_size.y(),
                 p.half_size.z());
    b.lo = p.center - e;
    b.hi = p.center + e;
  } else {
    b.lo = p.center - p.half_size;
    b.hi = p.center + p.half_size;
  }
  return b;
}

std::optional<Hit> intersect(const Primitive& p, const Vec3& o, const Vec3& d, double t_max,
                             std::uint64_t seed) {
  switch (p.kind) {
    case PrimitiveKind::Box: return intersect_oriented_box(p, o, d, t_max);
    case PrimitiveKind::Cylinder: return intersect_cylinder(p, o, d, t_max);
    case PrimitiveKind::Foliage: return intersect_foliage(p, o, d, t_max, seed);
  }
  return std::nullopt;
}

double GroundModel::height(double x, double y) const {
  double z = z0 + slope.x() * x + slope.y() * y;
  for (const auto& w : waves) z += w.amplitude * std::sin(w.k.x() * x + w.k.y() * y + w.phase);
  return z;
}

Vec2 GroundModel::gradient(double x, double y) const {
  Vec2 g = slope;
  for (const auto& w : waves) g += w.amplitude * std::cos(w.k.x() * x + w.k.y() * y + w.phase) * w.k;
  return g;
}

double GroundModel::bump_bound() const {
  double b = 0.0;
  for (const auto& w : waves) b += std::abs(w.amplitude);
  return b;
}

std::optional<Hit> GroundModel::intersect(const Vec3& o, const Vec3& d, double t_max) const {
  // f(t) = height above ground along the ray; f_plane(t) = A + C t bounds it within +-B.
  const double B = bump_bound() + 1e-6;
  const double A = o.z() - z0 - slope.x() * o.x() - slope.y() * o.y();
  const double C = d.z() - slope.x() * d.x() - slope.y() * d.y();
  if (A < -B) return std::nullopt;  // origin below the ground
  double ta = 0.0;
  double tb = t_max;
  if (C >= -kEps) {
    if (A > B) return std::nullopt;  // moving away from the band
  } else {
    ta = std::max(0.0, (B - A) / C);
    tb = std::min(t_max, (-B - A) / C);
  }
  if (ta >= tb) return std::nullopt;
  auto f = [&](double t) {
    const Vec3 p = o + t * d;
    return p.z() - height(p.x(), p.y());
  };
  const double step = 0.5;
  double t_prev = ta;
  double f_prev = f(ta);
  if (f_prev <= 0.0 && ta > 0.0) f_prev = 1e-9;  // entered the band at its top: above ground
  for (double t = std::min(ta + step, tb);; t = std::min(t + step, tb)) {
    const double ft = f(t);
    if (ft <= 0.0) {
      // Safeguarded Newton (regula falsi start, bisection when a step leaves the bracket):
      // f is smooth, so a few iterations reach 1e-9 m.
      double lo = t_prev;
      double hi = t;
      double f_lo = f_prev;
      double f_hi = ft;
      double x = f_lo - f_hi > 0.0 ? lo + (hi - lo) * f_lo / (f_lo - f_hi) : 0.5 * (lo + hi);
      for (int it = 0; it < 40; ++it) {
        const Vec3 p = o + x * d;
        const double fx = p.z() - height(p.x(), p.y());
        if (fx > 0.0) {
          lo = x;
          f_lo = fx;
        } else {
          hi = x;
          f_hi = fx;
        }
        if (hi - lo < 1e-9 || std::abs(fx) < 1e-10) break;
        const Vec2 g = gradient(p.x(), p.y());
        const double df = d.z() - g.x() * d.x() - g.y() * d.y();
        double next = df != 0.0 ? x - fx / df : 0.5 * (lo + hi);
        if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
        x = next;
      }
      (void)f_hi;
      const double th = x;
      if (th <= kEps) return std::nullopt;
      const Vec3 p = o + th * d;
      const Vec2 g = gradient(p.x(), p.y());
      Hit hit;
      hit.t = th;
      hit.normal = Vec3(-g.x(), -g.y(), 1.0).normalized();
      hit.semantic = Semantic::Ground;
      hit.reflectivity = reflectivity;
      return hit;
    }
    if (t >= tb) break;
    t_prev = t;
    f_prev = ft;
  }
  return std::nullopt;
}

void Scene::build() {
  std::vector<Aabb> boxes;
  boxes.reserve(primitives.size());
  for (const auto& p : primitives) boxes.push_back(bounds(p));
  bvh_.build(boxes);
}

std::optional<Hit> Scene::cast_surfaces(const Vec3& o, const Vec3& d, double t_max) const {
  std::optional<Hit> best;
  if (ground) {
    best = ground->intersect(o, d, t_max);
    if (best) t_max = best->t;
  }
  if (water && d.z() < -kEps) {
    const double t = (water->level - o.z()) / d.z();
    if (t > kEps && t < t_max) {
      Hit hit;
      hit.t = t;
      hit.normal = Vec3::UnitZ();
      hit.semantic = Semantic::Water;
      hit.reflectivity = water->reflectivity;
      best = hit;
    }
  }
  return best;
}

std::optional<Hit> Scene::cast(const Vec3& o, const Vec3& d, double t_max) const {
  std::optional<Hit> best;
  double tm = t_max;
  bvh_.closest(o, d, tm, [&](std::uint32_t i, double& limit) {
    auto h = intersect(primitives[i], o, d, limit, seed);
    if (h && h->t < limit) {
      limit = h->t;
      best = h;
    }
  });
  if (auto s = cast_surfaces(o, d, tm)) best = s;
  return best;
}

std::optional<Hit> Scene::cast_brute_force(const Vec3& o, const Vec3& d, double t_max) const {
  std::optional<Hit> best;
  double tm = t_max;
  for (const auto& p : primitives) {
    auto h = intersect(p, o, d, tm, seed);
    if (h && h->t < tm) {
      tm = h->t;
      best = h;
    }
  }
  if (auto s = cast_surfaces(o, d, tm)) best = s;
  return best;
}

double Scene::surface_height(double x, double y) const {
  if (ground) return ground->height(x, y);
  if (water) return water->level;
  return 0.0;
}

}  // namespace liotrack
