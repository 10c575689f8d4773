#include "liotrack/sim/gnss_model.hpp"

#include <GeographicLib/UTMUPS.hpp>

#include <cmath>
#include <numbers>
#include <random>

namespace liotrack {

namespace {
}

void GnssConfig::validate() const {
  require(std::isfinite(rate) && rate > 0.0 && rate <= 1000.0, "gnss.rate", "must be in (0, 1000] Hz");
  require(std::isfinite(origin_latitude) && std::abs(origin_latitude) < 84.0, "gnss.origin_latitude",
          "must be in (-84, 84) deg (UTM)");
  require(std::isfinite(origin_longitude) && std::abs(origin_longitude) <= 180.0, "gnss.origin_longitude",
          "must be in [-180, 180] deg");
  require(std::isfinite(origin_altitude), "gnss.origin_altitude", "must be finite");
  require(horizontal_noise >= 0.0 && std::isfinite(horizontal_noise), "gnss.horizontal_noise", "must be >= 0");
  require(vertical_noise >= 0.0 && std::isfinite(vertical_noise), "gnss.vertical_noise", "must be >= 0");
  require(attitude_noise >= 0.0 && std::isfinite(attitude_noise), "gnss.attitude_noise", "must be >= 0");
  require(yaw_noise >= 0.0 && std::isfinite(yaw_noise), "gnss.yaw_noise", "must be >= 0");
  require(velocity_noise >= 0.0 && std::isfinite(velocity_noise), "gnss.velocity_noise", "must be >= 0");
  require(attitude_lag >= 0.0 && attitude_lag < 60.0, "gnss.attitude_lag", "must be in [0, 60) s");
  require(std::isfinite(yaw_tilt_coupling) && std::abs(yaw_tilt_coupling) <= 10.0, "gnss.yaw_tilt_coupling",
          "must be in [-10, 10]");
}

GnssModel::GnssModel(GnssConfig config) : config_(config) {
  config_.validate();
  double k = 1.0;
  double gamma_deg = 0.0;
  GeographicLib::UTMUPS::Forward(config_.origin_latitude, config_.origin_longitude, zone_, north_, e0_, n0_,
                                 gamma_deg, k);
  gamma_ = gamma_deg * kDeg;
}

Vec3 GnssModel::to_lla(const Vec3& p) const {
  double lat = 0.0;
  double lon = 0.0;
  GeographicLib::UTMUPS::Reverse(zone_, north_, e0_ + p.x(), n0_ + p.y(), lat, lon);
  return {lat, lon, config_.origin_altitude + p.z()};
}

Vec3 GnssModel::to_world(double latitude, double longitude, double altitude) const {
  int zone = 0;
  bool north = true;
  double e = 0.0;
  double n = 0.0;
  GeographicLib::UTMUPS::Forward(latitude, longitude, zone, north, e, n, zone_);
  return {e - e0_, n - n0_, altitude - config_.origin_altitude};
}

Vec3 GnssModel::reported_rpy(const SO3& R_world_body) const {
  // Grid ENU -> true ENU: headings measured from true north are gamma larger (clockwise), so
  // the true-ENU yaw (counter-clockwise from east) is the grid yaw - gamma.
  const SO3 R_true_body = SO3::rot_z(-gamma_) * R_world_body;
  if (config_.attitude_convention == AttitudeConvention::EnuFlu) return R_true_body.rpy();
  // NED-FRD: R_ned_frd = R_ned_enu R_enu_flu R_flu_frd; (n, e, d) = (y, x, -z) of ENU and
  // (x, -y, -z) of FLU is FRD.
  Mat3 R_ned_enu;
  R_ned_enu << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  Mat3 R_flu_frd;
  R_flu_frd << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  return SO3::from_matrix(R_ned_enu * R_true_body.matrix() * R_flu_frd).rpy();
}

std::vector<GnssFix> GnssModel::generate(const SplineTrajectory& body, double t0, double t1,
                                         std::uint64_t seed) const {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<GnssFix> out;
  const double dt = 1.0 / config_.rate;
  const auto k0 = static_cast<long long>(std::ceil(t0 * config_.rate - 1e-9));
  const auto k1 = static_cast<long long>(std::floor(t1 * config_.rate + 1e-9));
  Vec3 filtered = Vec3::Zero();
  bool first = true;
  const double alpha = config_.attitude_lag > 0.0 ? dt / (config_.attitude_lag + dt) : 1.0;
  for (long long k = k0; k <= k1; ++k) {
    const double t = static_cast<double>(k) / config_.rate;
    const KinematicState s = body.state(t);
    const Vec3 noise_p(config_.horizontal_noise * n(rng), config_.horizontal_noise * n(rng),
                       config_.vertical_noise * n(rng));
    const Vec3 noise_v = config_.velocity_noise * Vec3(n(rng), n(rng), n(rng));
    const Vec3 noise_a(config_.attitude_noise * kDeg * n(rng), config_.attitude_noise * kDeg * n(rng),
                       config_.yaw_noise * kDeg * n(rng));
    const Vec3 truth = reported_rpy(s.T_world_body.so3());
    // First-order lag on the attitude (angles unwrapped against the filter state).
    if (first) {
      filtered = truth;
      first = false;
    } else {
      for (int a = 0; a < 3; ++a) {
        const double diff = std::remainder(truth[a] - filtered[a], 2.0 * std::numbers::pi);
        filtered[a] += alpha * diff;
      }
    }
    const double roll_error = std::remainder(filtered.x() - truth.x(), 2.0 * std::numbers::pi) + noise_a.x();
    Vec3 rpy = filtered + noise_a;
    rpy.z() += config_.yaw_tilt_coupling * roll_error;
    for (int a = 0; a < 3; ++a) rpy[a] = std::remainder(rpy[a], 2.0 * std::numbers::pi);
    const Vec3 lla = to_lla(s.T_world_body.translation() + noise_p);
    GnssFix f;
    f.t = t;
    f.latitude = lla.x();
    f.longitude = lla.y();
    f.altitude = lla.z();
    f.position_std = Vec3(config_.horizontal_noise, config_.horizontal_noise, config_.vertical_noise);
    f.rpy = rpy;
    f.attitude_convention = config_.attitude_convention;
    f.rpy_std = Vec3(config_.attitude_noise, config_.attitude_noise, config_.yaw_noise) * kDeg;
    // Velocity in true ENU.
    f.velocity_enu = SO3::rot_z(-gamma_) * s.velocity + noise_v;
    out.push_back(f);
  }
  return out;
}

}  // namespace liotrack
