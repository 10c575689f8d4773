#pragma once
// sensor_msgs/PointCloud2 <-> PointCloud, for the field layouts real drivers write:
//   Velodyne  x y z intensity ring time          time float32, s, relative to the header stamp
//   Ouster    x y z intensity t reflectivity ring ambient range   t uint32, ns, relative
//   Hesai     x y z intensity timestamp ring     timestamp float64, s, absolute
//   Livox     x y z intensity tag line timestamp timestamp float64, ns, absolute; line -> ring
//   plain     x y z [intensity]                  no per-point time
// Per-point time: the first present of the fields "time", "t", "timestamp", "time_stamp",
// "offset_time". Its unit and whether it is absolute or relative are detected per cloud unless
// set (see docs/rosbag.md, "Per-point time"): the unit from the span of the values (a sweep lasts
// 1 ms .. 1 s), the reference by comparing the values with the header stamp. liotrack's
// cloud.time is always seconds relative to the header stamp (Frame::stamp).
// Organised clouds (height > 1, row padding) and big-endian data are read; points with a NaN or
// infinite coordinate are dropped and counted; intensity is kept as the driver wrote it.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "liotrack/core/config.hpp"
#include "liotrack/geometry/point_cloud.hpp"

namespace liotrack {

enum class PointTimeUnit : std::uint8_t { Auto, Seconds, Milliseconds, Microseconds, Nanoseconds };
inline constexpr EnumNames<PointTimeUnit, 5> kPointTimeUnitNames{{{PointTimeUnit::Auto, "auto"},
                                                                   {PointTimeUnit::Seconds, "s"},
                                                                   {PointTimeUnit::Milliseconds, "ms"},
                                                                   {PointTimeUnit::Microseconds, "us"},
                                                                   {PointTimeUnit::Nanoseconds, "ns"}}};
enum class PointTimeReference : std::uint8_t { Auto, Relative, Absolute, Ignore };
inline constexpr EnumNames<PointTimeReference, 4> kPointTimeReferenceNames{{{PointTimeReference::Auto, "auto"},
                                                                             {PointTimeReference::Relative, "relative"},
                                                                             {PointTimeReference::Absolute, "absolute"},
                                                                             {PointTimeReference::Ignore, "ignore"}}};

struct PointCloud2Config {
  PointTimeUnit time_unit = PointTimeUnit::Auto;
  PointTimeReference time_reference = PointTimeReference::Auto;
  double min_range = 0.0;  ///< m; points closer to the sensor are dropped (0 keeps all finite points)

  template <class V>
  void fields(V& v) {
    v("time_unit", time_unit, "auto|s|ms|us|ns, unit of the per-point time field", kPointTimeUnitNames);
    v("time_reference", time_reference, "auto|relative|absolute|ignore, per-point time reference",
      kPointTimeReferenceNames);
    v("min_range", min_range, "m, points closer to the sensor are dropped");
  }
  void validate() const;
};

/// One PointField: datatype 1..8 = INT8 UINT8 INT16 UINT16 INT32 UINT32 FLOAT32 FLOAT64.
struct PointField2 {
  std::string name;
  std::uint32_t offset = 0;
  std::uint8_t datatype = 7;
  std::uint32_t count = 1;
};

/// A parsed PointCloud2 whose `data` points into the serialised message.
struct PointCloud2View {
  std::int64_t stamp_ns = 0;
  std::string frame_id;
  std::uint32_t height = 0, width = 0;
  std::vector<PointField2> fields;
  bool is_bigendian = false;
  std::uint32_t point_step = 0, row_step = 0;
  std::span<const std::uint8_t> data;
  bool is_dense = false;
};

/// Parses the serialised message. Throws std::invalid_argument naming what is wrong (cut short,
/// data shorter than height * row_step, a field past point_step, an unknown datatype).
PointCloud2View parse_point_cloud2(std::span<const std::uint8_t> message);

struct DecodedCloud {
  PointCloud cloud;                  ///< x y z, and intensity/time/ring/label when present
  std::size_t dropped_non_finite = 0;
  std::size_t dropped_near = 0;      ///< closer than min_range
  std::string layout;                ///< "velodyne", "ouster", "hesai", "livox", "xyz", "xyzi" or "other"
  std::string time_field;            ///< the per-point time field used, empty when none
  PointTimeUnit time_unit = PointTimeUnit::Auto;            ///< as detected or configured
  PointTimeReference time_reference = PointTimeReference::Auto;
};

/// Decodes the points. Throws std::invalid_argument when x, y or z is missing or not a float.
DecodedCloud decode_point_cloud2(const PointCloud2View& msg, const PointCloud2Config& config = {});

/// Serialises a cloud as an unorganised, little-endian, dense PointCloud2 with float32 x y z
/// and, when present, float32 intensity, float32 time (s, relative to the stamp), uint16 ring,
/// int32 label, uint8 semantic.
std::vector<std::uint8_t> encode_point_cloud2(const PointCloud& cloud, std::int64_t stamp_ns,
                                              const std::string& frame_id);

}  // namespace liotrack
