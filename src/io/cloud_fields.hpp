#pragma once
// Private helpers shared by the PCD and PLY readers/writers: scalar types of binary point
// records and the mapping of named fields onto PointCloud.

#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>

#include "liotrack/geometry/point_cloud.hpp"

namespace liotrack::io_detail {

enum class Scalar { I8, U8, I16, U16, I32, U32, I64, U64, F32, F64 };

inline std::size_t scalar_size(Scalar s) {
  switch (s) {
    case Scalar::I8: case Scalar::U8: return 1;
    case Scalar::I16: case Scalar::U16: return 2;
    case Scalar::I32: case Scalar::U32: case Scalar::F32: return 4;
    default: return 8;
  }
}

/// Reads one little-endian (or, with `swap`, big-endian) scalar as a double.
inline double read_scalar(const char* p, Scalar s, bool swap = false) {
  char b[8];
  const std::size_t n = scalar_size(s);
  for (std::size_t i = 0; i < n; ++i) b[i] = swap ? p[n - 1 - i] : p[i];
  switch (s) {
    case Scalar::I8: { std::int8_t v; std::memcpy(&v, b, 1); return v; }
    case Scalar::U8: { std::uint8_t v; std::memcpy(&v, b, 1); return v; }
    case Scalar::I16: { std::int16_t v; std::memcpy(&v, b, 2); return v; }
    case Scalar::U16: { std::uint16_t v; std::memcpy(&v, b, 2); return v; }
    case Scalar::I32: { std::int32_t v; std::memcpy(&v, b, 4); return v; }
    case Scalar::U32: { std::uint32_t v; std::memcpy(&v, b, 4); return v; }
    case Scalar::I64: { std::int64_t v; std::memcpy(&v, b, 8); return static_cast<double>(v); }
    case Scalar::U64: { std::uint64_t v; std::memcpy(&v, b, 8); return static_cast<double>(v); }
    case Scalar::F32: { float v; std::memcpy(&v, b, 4); return v; }
    case Scalar::F64: { double v; std::memcpy(&v, b, 8); return v; }
  }
  return 0.0;
}

/// Appends the little-endian bytes of a value of type T.
template <class T>
void append_le(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out.append(b, sizeof(T));
}

/// Appends point i as one little-endian binary record: x y z (float32, or float64 with
/// double_xyz), then intensity, time, ring, label, semantic when present (the field order of
/// both the PCD and the PLY writer).
inline void append_point_record(std::string& out, const PointCloud& cloud, std::size_t i, bool double_xyz) {
  const Vec3& q = cloud.points[i];
  if (double_xyz) {
    append_le(out, q.x());
    append_le(out, q.y());
    append_le(out, q.z());
  } else {
    append_le(out, static_cast<float>(q.x()));
    append_le(out, static_cast<float>(q.y()));
    append_le(out, static_cast<float>(q.z()));
  }
  if (cloud.has_intensity()) append_le(out, cloud.intensity[i]);
  if (cloud.has_time()) append_le(out, cloud.time[i]);
  if (cloud.has_ring()) append_le(out, cloud.ring[i]);
  if (cloud.has_label()) append_le(out, cloud.label[i]);
  if (cloud.has_semantic()) append_le(out, static_cast<std::uint8_t>(cloud.semantic[i]));
}

/// PointCloud fields by their file name.
enum class CloudField { X, Y, Z, Intensity, Time, Ring, Label, Semantic, Other };

inline CloudField cloud_field(std::string_view name) {
  if (name == "x") return CloudField::X;
  if (name == "y") return CloudField::Y;
  if (name == "z") return CloudField::Z;
  if (name == "intensity") return CloudField::Intensity;
  if (name == "time") return CloudField::Time;
  if (name == "ring") return CloudField::Ring;
  if (name == "label") return CloudField::Label;
  if (name == "semantic") return CloudField::Semantic;
  return CloudField::Other;
}

/// Sizes the fields of `cloud` that the file has (`present[f]` for each CloudField).
inline void allocate(PointCloud& cloud, std::size_t n, const bool present[8]) {
  cloud.points.assign(n, Vec3::Zero());
  if (present[3]) cloud.intensity.assign(n, 0.0f);
  if (present[4]) cloud.time.assign(n, 0.0f);
  if (present[5]) cloud.ring.assign(n, 0);
  if (present[6]) cloud.label.assign(n, 0);
  if (present[7]) cloud.semantic.assign(n, Semantic::Unknown);
}

/// Stores value v of field f for point i; returns an error text when v does not fit the field
/// (ring 0..65535, label int32, semantic 0..255, all integers), nullopt when stored.
inline std::optional<std::string> store(PointCloud& cloud, std::size_t i, CloudField f, double v) {
  const auto integral = [&](double lo, double hi) -> bool {
    return std::isfinite(v) && v == std::floor(v) && v >= lo && v <= hi;
  };
  switch (f) {
    case CloudField::X: cloud.points[i].x() = v; break;
    case CloudField::Y: cloud.points[i].y() = v; break;
    case CloudField::Z: cloud.points[i].z() = v; break;
    case CloudField::Intensity: cloud.intensity[i] = static_cast<float>(v); break;
    case CloudField::Time: cloud.time[i] = static_cast<float>(v); break;
    case CloudField::Ring:
      if (!integral(0.0, 65535.0)) return "ring value " + std::to_string(v) + " is not an integer in [0, 65535]";
      cloud.ring[i] = static_cast<std::uint16_t>(v);
      break;
    case CloudField::Label:
      if (!integral(-2147483648.0, 2147483647.0)) return "label value " + std::to_string(v) + " is not an int32";
      cloud.label[i] = static_cast<std::int32_t>(v);
      break;
    case CloudField::Semantic:
      if (!integral(0.0, 255.0)) return "semantic value " + std::to_string(v) + " is not an integer in [0, 255]";
      cloud.semantic[i] = static_cast<Semantic>(static_cast<std::uint8_t>(v));
      break;
    case CloudField::Other: break;
  }
  return std::nullopt;
}

}  // namespace liotrack::io_detail
