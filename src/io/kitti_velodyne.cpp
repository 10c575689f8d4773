#include "liotrack/io/kitti_velodyne.hpp"

#include <bit>
#include <cmath>
#include <cstring>
#include <numbers>
#include <string>

#include "liotrack/core/config.hpp"
#include "liotrack/core/errors.hpp"
#include "text_io.hpp"

namespace liotrack {

static_assert(std::endian::native == std::endian::little,
              "the KITTI .bin reader assumes a little-endian host");

namespace {
constexpr std::size_t kRecordBytes = 16;  // 4 x float32
constexpr double kWrapDropDeg = 20.0;     // a larger backward azimuth step starts a new laser block
}  // namespace

PointCloud read_kitti_bin(const std::filesystem::path& path, const WarningSink& warnings) {
  const std::string bytes = io_detail::read_file(path);
  if (bytes.size() % kRecordBytes != 0) {
    throw InputError(path.string(), "truncated: " + std::to_string(bytes.size()) +
                                        " bytes is not a multiple of 16 (x y z reflectance as float32)");
  }
  const std::size_t n = bytes.size() / kRecordBytes;
  PointCloud cloud;
  cloud.points.reserve(n);
  cloud.intensity.reserve(n);
  std::size_t dropped = 0;
  const char* p = bytes.data();
  for (std::size_t i = 0; i < n; ++i, p += kRecordBytes) {
    float v[4];
    std::memcpy(v, p, sizeof(v));
    if (!(std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]) && std::isfinite(v[3]))) {
      ++dropped;
      continue;
    }
    cloud.points.emplace_back(v[0], v[1], v[2]);
    cloud.intensity.push_back(v[3]);
  }
  if (dropped > 0) {
    warn(warnings, path.string() + ": dropped " + std::to_string(dropped) + " of " + std::to_string(n) +
                       " points with a non-finite coordinate or reflectance");
  }
  return cloud;
}

void write_kitti_bin(const std::filesystem::path& path, const PointCloud& cloud) {
  cloud.check_consistent();
  std::string bytes(cloud.size() * kRecordBytes, '\0');
  char* p = bytes.data();
  for (std::size_t i = 0; i < cloud.size(); ++i, p += kRecordBytes) {
    const float v[4] = {static_cast<float>(cloud.points[i].x()), static_cast<float>(cloud.points[i].y()),
                        static_cast<float>(cloud.points[i].z()),
                        cloud.has_intensity() ? cloud.intensity[i] : 0.0f};
    std::memcpy(p, v, sizeof(v));
  }
  io_detail::write_file(path, bytes);
}

void KittiSweepConfig::validate() const {
  require(std::isfinite(sweep_period) && sweep_period > 0.0, "sweep_period", "must be > 0 s");
  require(num_rings >= 1 && num_rings <= 65535, "num_rings", "must be in [1, 65535]");
  require(min_ring_points >= 1, "min_ring_points", "must be >= 1");
}

KittiSweepTiming derive_kitti_time_ring(PointCloud& cloud, const KittiSweepConfig& config) {
  config.validate();
  const std::size_t n = cloud.size();
  KittiSweepTiming result;
  cloud.time.assign(n, 0.0f);
  cloud.ring.assign(n, 0);
  if (n == 0) return result;

  // Time from the azimuth: the scanner faces forward (azimuth 0) at the frame stamp and turns
  // by 2 pi per sweep_period; clockwise means the azimuth decreases with time.
  const double sign = config.clockwise ? -1.0 : 1.0;
  const double scale = sign * config.sweep_period / (2.0 * std::numbers::pi);

  // Laser blocks: start index of each block in file order.
  std::vector<std::size_t> starts{0};
  double prev_deg = -1.0;  // azimuth in [0, 360) of the previous point with a return
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& q = cloud.points[i];
    if (q.x() == 0.0 && q.y() == 0.0 && q.z() == 0.0) {
      ++result.origin_points;
      continue;
    }
    const double az = std::atan2(q.y(), q.x());
    cloud.time[i] = static_cast<float>(scale * az);
    double deg = az * 180.0 / std::numbers::pi;
    if (deg < 0.0) deg += 360.0;
    if (prev_deg >= 0.0 && deg < prev_deg - kWrapDropDeg) {
      if (starts.size() > 1 && i - starts.back() < static_cast<std::size_t>(config.min_ring_points)) {
        starts.back() = i;  // too few points for a laser: the previous block continues here
      } else {
        starts.push_back(i);
      }
    }
    prev_deg = deg;
  }
  // A short block at the end (e.g. a ring overrunning 360 deg by a point) joins the previous one.
  if (starts.size() > 1 && n - starts.back() < static_cast<std::size_t>(config.min_ring_points)) {
    starts.pop_back();
  }
  result.rings_found = starts.size();
  const auto top = static_cast<long>(config.num_rings) - 1;
  for (std::size_t k = 0; k < starts.size(); ++k) {
    const std::size_t end = k + 1 < starts.size() ? starts[k + 1] : n;
    const long ring = std::max(0L, top - static_cast<long>(k));
    for (std::size_t i = starts[k]; i < end; ++i) cloud.ring[i] = static_cast<std::uint16_t>(ring);
  }
  return result;
}

}  // namespace liotrack
