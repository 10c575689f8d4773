#include "liotrack/pcl/conversions.hpp"

namespace liotrack {

namespace {

template <class PointT>
void set_position(PointT& q, const Vec3& p) {
  q.x = static_cast<float>(p.x());
  q.y = static_cast<float>(p.y());
  q.z = static_cast<float>(p.z());
}

template <class PointT>
void finish(pcl::PointCloud<PointT>& out, bool dense) {
  out.width = static_cast<std::uint32_t>(out.size());
  out.height = 1;
  out.is_dense = dense;
}

}  // namespace

pcl::PointCloud<pcl::PointXYZI> to_pcl(const PointCloud& cloud) {
  cloud.check_consistent();
  pcl::PointCloud<pcl::PointXYZI> out;
  out.resize(cloud.size());
  bool dense = true;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    set_position(out[i], cloud.points[i]);
    out[i].intensity = cloud.has_intensity() ? cloud.intensity[i] : 0.0F;
    dense = dense && cloud.points[i].allFinite();
  }
  finish(out, dense);
  return out;
}

pcl::PointCloud<pcl::PointXYZ> to_pcl_xyz(std::span<const Vec3> points) {
  pcl::PointCloud<pcl::PointXYZ> out;
  out.resize(points.size());
  bool dense = true;
  for (std::size_t i = 0; i < points.size(); ++i) {
    set_position(out[i], points[i]);
    dense = dense && points[i].allFinite();
  }
  finish(out, dense);
  return out;
}

pcl::PointCloud<pcl::PointXYZ> to_pcl_xyz(const PointCloud& cloud) { return to_pcl_xyz(cloud.points); }

PointCloud from_pcl(const pcl::PointCloud<pcl::PointXYZI>& cloud) {
  PointCloud out;
  out.points.reserve(cloud.size());
  out.intensity.reserve(cloud.size());
  for (const auto& p : cloud) {
    out.points.emplace_back(p.x, p.y, p.z);
    out.intensity.push_back(p.intensity);
  }
  return out;
}

PointCloud from_pcl(const pcl::PointCloud<pcl::PointXYZ>& cloud) {
  PointCloud out;
  out.points.reserve(cloud.size());
  for (const auto& p : cloud) out.points.emplace_back(p.x, p.y, p.z);
  return out;
}

}  // namespace liotrack
