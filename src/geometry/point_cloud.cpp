#include "liotrack/geometry/point_cloud.hpp"

#include <stdexcept>
#include <string>

namespace liotrack {

namespace {

template <class V>
void check_field(const V& v, std::size_t n, const char* name) {
  if (!v.empty() && v.size() != n) {
    throw std::logic_error(std::string("PointCloud: field '") + name + "' has " +
                           std::to_string(v.size()) + " values for " + std::to_string(n) + " points");
  }
}

template <class V>
void select_field(const V& in, V& out, std::span<const std::size_t> idx) {
  if (in.empty()) return;
  out.reserve(idx.size());
  for (std::size_t i : idx) out.push_back(in[i]);
}

template <class V>
void check_same_presence(const V& dst, const V& src, const char* name) {
  if (dst.empty() != src.empty()) {
    throw std::logic_error(std::string("PointCloud::append: field '") + name + "' present in one cloud only");
  }
}

template <class V>
void append_field(V& dst, const V& src) {
  dst.insert(dst.end(), src.begin(), src.end());
}

template <class V>
void compact_field(V& v, const std::vector<char>& keep) {
  if (v.empty()) return;
  std::size_t j = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (keep[i]) v[j++] = v[i];
  }
  v.resize(j);
}

}  // namespace

void PointCloud::reserve(std::size_t n) {
  points.reserve(n);
}

void PointCloud::clear() {
  points.clear();
  intensity.clear();
  time.clear();
  ring.clear();
  label.clear();
  semantic.clear();
}

void PointCloud::check_consistent() const {
  const std::size_t n = points.size();
  check_field(intensity, n, "intensity");
  check_field(time, n, "time");
  check_field(ring, n, "ring");
  check_field(label, n, "label");
  check_field(semantic, n, "semantic");
}

PointCloud PointCloud::select(std::span<const std::size_t> idx) const {
  for (std::size_t i : idx) {
    if (i >= points.size()) {
      throw std::out_of_range("PointCloud::select: index " + std::to_string(i) + " for " +
                              std::to_string(points.size()) + " points");
    }
  }
  PointCloud out;
  select_field(points, out.points, idx);
  select_field(intensity, out.intensity, idx);
  select_field(time, out.time, idx);
  select_field(ring, out.ring, idx);
  select_field(label, out.label, idx);
  select_field(semantic, out.semantic, idx);
  return out;
}

void PointCloud::append(const PointCloud& other) {
  if (other.empty()) return;
  if (points.empty()) {
    *this = other;
    return;
  }
  // Check every field before changing any, so that a throw leaves *this unchanged.
  check_same_presence(intensity, other.intensity, "intensity");
  check_same_presence(time, other.time, "time");
  check_same_presence(ring, other.ring, "ring");
  check_same_presence(label, other.label, "label");
  check_same_presence(semantic, other.semantic, "semantic");
  append_field(intensity, other.intensity);
  append_field(time, other.time);
  append_field(ring, other.ring);
  append_field(label, other.label);
  append_field(semantic, other.semantic);
  append_field(points, other.points);
}

std::size_t PointCloud::remove_non_finite() {
  std::vector<char> keep(points.size());
  std::size_t removed = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    keep[i] = points[i].allFinite() ? 1 : 0;
    removed += keep[i] ? 0 : 1;
  }
  if (removed == 0) return 0;
  compact_field(points, keep);
  compact_field(intensity, keep);
  compact_field(time, keep);
  compact_field(ring, keep);
  compact_field(label, keep);
  compact_field(semantic, keep);
  return removed;
}

}  // namespace liotrack
