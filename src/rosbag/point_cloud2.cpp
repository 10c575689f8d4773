#include "liotrack/rosbag/point_cloud2.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <stdexcept>

#include "bytes.hpp"

namespace liotrack {

using rosbag_detail::ByteReader;
using rosbag_detail::ByteWriter;

void PointCloud2Config::validate() const {
  require(std::isfinite(min_range) && min_range >= 0.0, "min_range", "must be finite and >= 0 (m)");
}

namespace {

enum Datatype : std::uint8_t { INT8 = 1, UINT8, INT16, UINT16, INT32, UINT32, FLOAT32, FLOAT64 };

std::size_t datatype_size(std::uint8_t d) {
  switch (d) {
    case INT8: case UINT8: return 1;
    case INT16: case UINT16: return 2;
    case INT32: case UINT32: case FLOAT32: return 4;
    case FLOAT64: return 8;
    default: return 0;
  }
}

template <class T>
T load(const std::uint8_t* p, bool swap) {
  std::array<std::uint8_t, sizeof(T)> b;
  std::memcpy(b.data(), p, sizeof(T));
  if (swap) std::reverse(b.begin(), b.end());
  T v;
  std::memcpy(&v, b.data(), sizeof(T));
  return v;
}

double load_value(const std::uint8_t* p, std::uint8_t d, bool swap) {
  switch (d) {
    case INT8: return load<std::int8_t>(p, swap);
    case UINT8: return load<std::uint8_t>(p, swap);
    case INT16: return load<std::int16_t>(p, swap);
    case UINT16: return load<std::uint16_t>(p, swap);
    case INT32: return load<std::int32_t>(p, swap);
    case UINT32: return load<std::uint32_t>(p, swap);
    case FLOAT32: return load<float>(p, swap);
    default: return load<double>(p, swap);
  }
}

const PointField2* find(const std::vector<PointField2>& fields, std::string_view name) {
  for (const auto& f : fields) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

std::string layout_name(const std::vector<PointField2>& f) {
  const auto has = [&](std::string_view n) { return find(f, n) != nullptr; };
  if (has("tag") && has("line") && has("timestamp")) return "livox";
  if (has("t") && has("reflectivity")) return "ouster";
  if (has("timestamp") && has("ring")) return "hesai";
  if (has("time") && has("ring")) return "velodyne";
  if (f.size() == 3) return "xyz";
  if (f.size() == 4 && has("intensity")) return "xyzi";
  return "other";
}

double unit_scale(PointTimeUnit u) {
  switch (u) {
    case PointTimeUnit::Milliseconds: return 1e-3;
    case PointTimeUnit::Microseconds: return 1e-6;
    case PointTimeUnit::Nanoseconds: return 1e-9;
    default: return 1.0;
  }
}

// Unit of a per-point time field from the span of its values: the first of s, ms, us, ns in
// which the sweep lasts at most 1 s. A constant field falls back to the datatype (floats are
// seconds, integers nanoseconds: the Velodyne/Hesai and Ouster conventions).
PointTimeUnit detect_unit(double span, std::uint8_t datatype) {
  if (!(span > 0.0)) return datatype == FLOAT32 || datatype == FLOAT64 ? PointTimeUnit::Seconds : PointTimeUnit::Nanoseconds;
  for (const auto u : {PointTimeUnit::Seconds, PointTimeUnit::Milliseconds, PointTimeUnit::Microseconds}) {
    if (span * unit_scale(u) <= 1.0) return u;
  }
  return PointTimeUnit::Nanoseconds;
}

}  // namespace

PointCloud2View parse_point_cloud2(std::span<const std::uint8_t> message) {
  PointCloud2View m;
  try {
    ByteReader r(message);
    r.u32("header.seq");
    m.stamp_ns = r.time_ns("header.stamp");
    m.frame_id = std::string(r.string("header.frame_id"));
    m.height = r.u32("height");
    m.width = r.u32("width");
    const std::uint32_t n_fields = r.u32("fields");
    if (n_fields > r.left() / 13) throw std::invalid_argument("field count " + std::to_string(n_fields) + " exceeds the message");
    for (std::uint32_t i = 0; i < n_fields; ++i) {
      PointField2 f;
      f.name = std::string(r.string("fields.name"));
      f.offset = r.u32("fields.offset");
      f.datatype = r.u8("fields.datatype");
      f.count = r.u32("fields.count");
      m.fields.push_back(std::move(f));
    }
    m.is_bigendian = r.u8("is_bigendian") != 0;
    m.point_step = r.u32("point_step");
    m.row_step = r.u32("row_step");
    const std::uint32_t n = r.u32("data");
    m.data = r.bytes(n, "data");
    m.is_dense = r.u8("is_dense") != 0;
  } catch (const rosbag_detail::Overrun& e) {
    throw std::invalid_argument(std::string("PointCloud2 cut short: ") + e.what());
  }
  for (const auto& f : m.fields) {
    const std::size_t s = datatype_size(f.datatype);
    if (s == 0) throw std::invalid_argument("field '" + f.name + "' has unknown datatype " + std::to_string(f.datatype));
    if (static_cast<std::uint64_t>(f.offset) + static_cast<std::uint64_t>(s) * std::max<std::uint32_t>(f.count, 1) >
        m.point_step) {
      throw std::invalid_argument("field '" + f.name + "' (offset " + std::to_string(f.offset) +
                                  ") does not fit in point_step " + std::to_string(m.point_step));
    }
  }
  const std::uint64_t points = static_cast<std::uint64_t>(m.height) * m.width;
  if (points > 0) {
    if (m.point_step == 0) throw std::invalid_argument("point_step is 0");
    if (static_cast<std::uint64_t>(m.width) * m.point_step > m.row_step) {
      throw std::invalid_argument("row_step " + std::to_string(m.row_step) + " < width * point_step");
    }
    const std::uint64_t need = static_cast<std::uint64_t>(m.height - 1) * m.row_step +
                               static_cast<std::uint64_t>(m.width) * m.point_step;
    if (m.data.size() < need) {
      throw std::invalid_argument("data has " + std::to_string(m.data.size()) + " bytes, height " +
                                  std::to_string(m.height) + " x row_step " + std::to_string(m.row_step) +
                                  " needs " + std::to_string(need));
    }
  }
  return m;
}

DecodedCloud decode_point_cloud2(const PointCloud2View& m, const PointCloud2Config& config) {
  DecodedCloud out;
  out.layout = layout_name(m.fields);
  const PointField2* fx = find(m.fields, "x");
  const PointField2* fy = find(m.fields, "y");
  const PointField2* fz = find(m.fields, "z");
  if (!fx || !fy || !fz) throw std::invalid_argument("PointCloud2 has no x, y and z fields");
  for (const PointField2* f : {fx, fy, fz}) {
    if (f->datatype != FLOAT32 && f->datatype != FLOAT64) {
      throw std::invalid_argument("field '" + f->name + "' is not float32/float64");
    }
  }
  const PointField2* fi = find(m.fields, "intensity");
  const PointField2* fr = find(m.fields, "ring");
  if (!fr) fr = find(m.fields, "line");  // Livox: the scan line is the laser index
  const PointField2* fl = find(m.fields, "label");
  const PointField2* fs = find(m.fields, "semantic");
  const PointField2* ft = nullptr;
  if (config.time_reference != PointTimeReference::Ignore) {
    for (const char* name : {"time", "t", "timestamp", "time_stamp", "offset_time"}) {
      if ((ft = find(m.fields, name))) break;
    }
  }
  const bool swap = m.is_bigendian;
  const bool fast_xyz = !swap && fx->datatype == FLOAT32 && fy->datatype == FLOAT32 && fz->datatype == FLOAT32;
  const double min_r2 = config.min_range * config.min_range;

  PointCloud& c = out.cloud;
  const std::size_t n = static_cast<std::size_t>(m.height) * m.width;
  c.points.reserve(n);
  if (fi) c.intensity.reserve(n);
  if (fr) c.ring.reserve(n);
  if (fl) c.label.reserve(n);
  if (fs) c.semantic.reserve(n);
  std::vector<double> raw_time;
  if (ft) raw_time.reserve(n);
  for (std::uint32_t row = 0; row < m.height; ++row) {
    const std::uint8_t* base = m.data.data() + static_cast<std::size_t>(row) * m.row_step;
    for (std::uint32_t col = 0; col < m.width; ++col) {
      const std::uint8_t* p = base + static_cast<std::size_t>(col) * m.point_step;
      Vec3 xyz;
      if (fast_xyz) {
        float v[3];
        std::memcpy(&v[0], p + fx->offset, 4);
        std::memcpy(&v[1], p + fy->offset, 4);
        std::memcpy(&v[2], p + fz->offset, 4);
        xyz = {v[0], v[1], v[2]};
      } else {
        xyz = {load_value(p + fx->offset, fx->datatype, swap), load_value(p + fy->offset, fy->datatype, swap),
               load_value(p + fz->offset, fz->datatype, swap)};
      }
      if (!xyz.allFinite()) {
        ++out.dropped_non_finite;
        continue;
      }
      if (min_r2 > 0.0 && xyz.squaredNorm() < min_r2) {
        ++out.dropped_near;
        continue;
      }
      c.points.push_back(xyz);
      if (fi) c.intensity.push_back(static_cast<float>(load_value(p + fi->offset, fi->datatype, swap)));
      if (fr) {
        const double ring = load_value(p + fr->offset, fr->datatype, swap);
        c.ring.push_back(static_cast<std::uint16_t>(std::clamp(ring, 0.0, 65535.0)));
      }
      if (fl) c.label.push_back(static_cast<std::int32_t>(load_value(p + fl->offset, fl->datatype, swap)));
      if (fs) {
        const double s = load_value(p + fs->offset, fs->datatype, swap);
        c.semantic.push_back(s >= 0 && s <= 12 ? static_cast<Semantic>(static_cast<int>(s)) : Semantic::Unknown);
      }
      if (ft) raw_time.push_back(load_value(p + ft->offset, ft->datatype, swap));
    }
  }
  if (!ft) return out;

  out.time_field = ft->name;
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (const double t : raw_time) {
    if (std::isfinite(t)) {
      lo = std::min(lo, t);
      hi = std::max(hi, t);
    }
  }
  if (raw_time.empty() || !std::isfinite(lo)) {
    out.time_field.clear();  // no usable time: leave cloud.time empty
    return out;
  }
  out.time_unit = config.time_unit != PointTimeUnit::Auto ? config.time_unit : detect_unit(hi - lo, ft->datatype);
  const double scale = unit_scale(out.time_unit);
  const double stamp = static_cast<double>(m.stamp_ns) * 1e-9;
  out.time_reference = config.time_reference;
  if (out.time_reference == PointTimeReference::Auto) {
    // Absolute when the values are closer to the header stamp than to zero.
    const double mid = 0.5 * (lo + hi) * scale;
    out.time_reference = std::abs(mid - stamp) < std::abs(mid) ? PointTimeReference::Absolute : PointTimeReference::Relative;
  }
  c.time.resize(raw_time.size());
  if (out.time_reference == PointTimeReference::Absolute) {
    const double stamp_raw = static_cast<double>(m.stamp_ns) * (1e-9 / scale);
    for (std::size_t i = 0; i < raw_time.size(); ++i) {
      c.time[i] = std::isfinite(raw_time[i]) ? static_cast<float>((raw_time[i] - stamp_raw) * scale) : 0.0f;
    }
  } else {
    for (std::size_t i = 0; i < raw_time.size(); ++i) {
      c.time[i] = std::isfinite(raw_time[i]) ? static_cast<float>(raw_time[i] * scale) : 0.0f;
    }
  }
  return out;
}

std::vector<std::uint8_t> encode_point_cloud2(const PointCloud& cloud, std::int64_t stamp_ns,
                                              const std::string& frame_id) {
  cloud.check_consistent();
  struct Out {
    const char* name;
    std::uint8_t datatype;
    std::uint32_t size;
  };
  std::vector<Out> fields = {{"x", FLOAT32, 4}, {"y", FLOAT32, 4}, {"z", FLOAT32, 4}};
  if (cloud.has_intensity()) fields.push_back({"intensity", FLOAT32, 4});
  if (cloud.has_time()) fields.push_back({"time", FLOAT32, 4});
  if (cloud.has_ring()) fields.push_back({"ring", UINT16, 2});
  if (cloud.has_label()) fields.push_back({"label", INT32, 4});
  if (cloud.has_semantic()) fields.push_back({"semantic", UINT8, 1});
  std::uint32_t step = 0;
  std::vector<std::uint32_t> offsets;
  for (const auto& f : fields) {
    offsets.push_back(step);
    step += f.size;
  }
  const std::size_t n = cloud.size();
  if (static_cast<std::uint64_t>(n) * step > std::numeric_limits<std::uint32_t>::max()) {
    throw std::invalid_argument("encode_point_cloud2: cloud too large for one message");
  }
  ByteWriter w;
  w.buffer().reserve(64 + frame_id.size() + n * step + fields.size() * 24);
  w.u32(0);
  w.time_ns(stamp_ns);
  w.string(frame_id);
  w.u32(1);
  w.u32(static_cast<std::uint32_t>(n));
  w.u32(static_cast<std::uint32_t>(fields.size()));
  for (std::size_t i = 0; i < fields.size(); ++i) {
    w.string(fields[i].name);
    w.u32(offsets[i]);
    w.u8(fields[i].datatype);
    w.u32(1);
  }
  w.u8(0);  // little-endian
  w.u32(step);
  w.u32(static_cast<std::uint32_t>(n * step));
  w.u32(static_cast<std::uint32_t>(n * step));
  auto& buf = w.buffer();
  const std::size_t at = buf.size();
  buf.resize(at + n * step);
  std::uint8_t* p = buf.data() + at;
  for (std::size_t i = 0; i < n; ++i, p += step) {
    const float xyz[3] = {static_cast<float>(cloud.points[i].x()), static_cast<float>(cloud.points[i].y()),
                          static_cast<float>(cloud.points[i].z())};
    std::memcpy(p, xyz, 12);
    std::size_t k = 3;
    if (cloud.has_intensity()) std::memcpy(p + offsets[k++], &cloud.intensity[i], 4);
    if (cloud.has_time()) std::memcpy(p + offsets[k++], &cloud.time[i], 4);
    if (cloud.has_ring()) std::memcpy(p + offsets[k++], &cloud.ring[i], 2);
    if (cloud.has_label()) std::memcpy(p + offsets[k++], &cloud.label[i], 4);
    if (cloud.has_semantic()) {
      const auto s = static_cast<std::uint8_t>(cloud.semantic[i]);
      std::memcpy(p + offsets[k++], &s, 1);
    }
  }
  bool dense = true;
  for (const Vec3& q : cloud.points) dense = dense && q.allFinite();
  w.u8(dense ? 1 : 0);
  return w.take();
}

}  // namespace liotrack
