#include "liotrack/odometry/gnss_reference.hpp"

#include <GeographicLib/LocalCartesian.hpp>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace liotrack {

struct GnssReference::Impl {
  std::optional<GeographicLib::LocalCartesian> enu;
};

GnssReference::GnssReference() : impl_(std::make_unique<Impl>()) {}
GnssReference::~GnssReference() = default;
GnssReference::GnssReference(GnssReference&&) noexcept = default;
GnssReference& GnssReference::operator=(GnssReference&&) noexcept = default;

SO3 fix_attitude_enu(const GnssFix& fix) {
  if (!fix.rpy) throw std::invalid_argument("fix_attitude_enu: the fix has no attitude");
  const Vec3& e = *fix.rpy;
  const SO3 R = SO3::from_rpy(e[0], e[1], e[2]);
  if (fix.attitude_convention == AttitudeConvention::EnuFlu) return R;
  Mat3 enu_ned;
  enu_ned << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  const Mat3 frd_flu = Vec3(1, -1, -1).asDiagonal();
  return SO3::from_matrix(enu_ned * R.matrix() * frd_flu);
}

std::optional<GnssMeasurement> GnssReference::measure(const GnssFix& fix, double std_scale, std::string* why) {
  const bool attitude_ok = !fix.rpy || fix.rpy->allFinite();
  if (!std::isfinite(fix.t) || !std::isfinite(fix.latitude) || !std::isfinite(fix.longitude) ||
      !std::isfinite(fix.altitude) || !fix.position_std.allFinite() || !(fix.position_std.minCoeff() > 0.0) ||
      !attitude_ok || std::abs(fix.latitude) > 90.0) {
    if (why) {
      std::ostringstream os;
      os << "GNSS fix at t=" << fix.t << " has a non-finite, out-of-range or non-positive value; ignored";
      *why = os.str();
    }
    return std::nullopt;
  }
  if (!impl_->enu) impl_->enu.emplace(fix.latitude, fix.longitude, fix.altitude);
  GnssMeasurement m;
  m.t = fix.t;
  impl_->enu->Forward(fix.latitude, fix.longitude, fix.altitude, m.p_enu.x(), m.p_enu.y(), m.p_enu.z());
  const Vec3 s = std_scale * fix.position_std;
  m.covariance = s.array().square().matrix().asDiagonal();
  if (fix.rpy) m.R_enu_imu = fix_attitude_enu(fix);
  return m;
}

bool GnssReference::align(const GnssMeasurement& m, const SE3& T_world_imu, const Vec3& lever_arm_imu) {
  if (!m.R_enu_imu) return false;
  const SE3 T_enu_imu(*m.R_enu_imu, m.p_enu - (*m.R_enu_imu * lever_arm_imu));
  T_world_enu_ = T_world_imu * T_enu_imu.inverse();
  return true;
}

Vec3 GnssReference::position_world(const GnssMeasurement& m) const { return *T_world_enu_ * m.p_enu; }

Mat3 GnssReference::covariance_world(const GnssMeasurement& m) const {
  const Mat3 R = T_world_enu_->rotation();
  return R * m.covariance * R.transpose();
}

}  // namespace liotrack
