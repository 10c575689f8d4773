#include "liotrack/fusion/telemetry.hpp"

#include <GeographicLib/Constants.hpp>
#include <GeographicLib/UTMUPS.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace liotrack {

namespace {


// Unit vector of a vessel direction letter in the vessel frame (x forward, y right, z down).
std::optional<Vec3> direction(char c) {
  switch (c) {
    case 'F': case 'f': return Vec3(1, 0, 0);
    case 'B': case 'b': return Vec3(-1, 0, 0);
    case 'R': case 'r': return Vec3(0, 1, 0);
    case 'L': case 'l': return Vec3(0, -1, 0);
    case 'D': case 'd': return Vec3(0, 0, 1);
    case 'U': case 'u': return Vec3(0, 0, -1);
    default: return std::nullopt;
  }
}

// R_ned_enu: swaps x and y and inverts z (seed 001, Sec. IV-C1). Its own inverse.
Mat3 ned_from_enu() {
  Mat3 R;
  R << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  return R;
}

std::string describe(const GnssFix& fix) {
  std::ostringstream os;
  os.precision(10);
  os << "telemetry fix at t=" << fix.t << " s";
  return os.str();
}

}  // namespace

void TelemetryConfig::validate() const {
  (void)axes_rotation(lidar_axes);
  require(mount_rpy.allFinite(), "mount_rpy", "must be finite");
  require(lever_arm.allFinite(), "lever_arm", "must be finite");
  if (!origin_from_first_fix) {
    require(std::isfinite(origin_latitude) && std::abs(origin_latitude) <= 84.0, "origin_latitude",
            "must be finite and within the UTM latitudes [-84, 84] deg");
    require(std::isfinite(origin_longitude) && std::abs(origin_longitude) <= 180.0,
            "origin_longitude", "must be finite and within [-180, 180] deg");
    require(std::isfinite(origin_altitude), "origin_altitude", "must be finite");
  }
  require(std::isfinite(max_gap) && max_gap > 0.0, "max_gap", "must be finite and > 0");
  require(std::isfinite(max_extrapolation) && max_extrapolation >= 0.0, "max_extrapolation",
          "must be finite and >= 0");
  attitude.validate();
  require(std::isfinite(position_sigma_acc) && position_sigma_acc >= 0.0, "position_sigma_acc",
          "must be finite and >= 0");
  require(std::isfinite(position_sigma) && position_sigma >= 0.0, "position_sigma", "must be finite and >= 0");
  require(std::isfinite(velocity_sigma) && velocity_sigma >= 0.0, "velocity_sigma", "must be finite and >= 0");
  require(std::isfinite(position_gate_chi2) && position_gate_chi2 >= 0.0, "position_gate_chi2",
          "must be finite and >= 0");
  require(position_max_rejections >= 1, "position_max_rejections", "must be >= 1");
}

SO3 axes_rotation(const std::string& axes) {
  if (axes.size() != 3) throw ConfigError("lidar_axes", "needs three letters of F B R L D U, got '" + axes + "'");
  Mat3 R;
  for (int i = 0; i < 3; ++i) {
    const auto d = direction(axes[static_cast<std::size_t>(i)]);
    if (!d) throw ConfigError("lidar_axes", "unknown direction letter in '" + axes + "' (use F B R L D U)");
    R.col(i) = *d;
  }
  if (std::abs(R.determinant() - 1.0) > 1e-9) {
    throw ConfigError("lidar_axes", "'" + axes + "' is not a right-handed frame");
  }
  return SO3::from_matrix(R);
}

UtmPoint to_utm(double latitude_deg, double longitude_deg, int zone) {
  if (!std::isfinite(latitude_deg) || !std::isfinite(longitude_deg) || std::abs(latitude_deg) > 90.0 ||
      std::abs(longitude_deg) > 540.0) {
    throw std::invalid_argument("to_utm: latitude/longitude non-finite or out of range");
  }
  UtmPoint out;
  double gamma_deg = 0.0;
  double k = 1.0;
  try {
    GeographicLib::UTMUPS::Forward(latitude_deg, longitude_deg, out.zone, out.north, out.easting,
                                   out.northing, gamma_deg, k,
                                   zone >= 0 ? zone : GeographicLib::UTMUPS::STANDARD);
  } catch (const GeographicLib::GeographicErr& e) {
    throw std::invalid_argument(std::string("to_utm: ") + e.what());
  }
  out.convergence = gamma_deg * kDeg;
  return out;
}

TelemetryProjector::TelemetryProjector(const TelemetryConfig& config)
    : config_(config), filter_(config.attitude) {
  config_.validate();
  const SO3 R_vessel_lidar =
      axes_rotation(config_.lidar_axes) *
      SO3::from_rpy(config_.mount_rpy.x(), config_.mount_rpy.y(), config_.mount_rpy.z());
  T_vessel_lidar_ = SE3(R_vessel_lidar, config_.lever_arm);
  if (!config_.origin_from_first_fix) {
    origin_ = to_utm(config_.origin_latitude, config_.origin_longitude);
    origin_altitude_ = config_.origin_altitude;
  }
  if (config_.position_sigma_acc > 0.0) {
    PositionFilterConfig pf;
    pf.sigma_acc = config_.position_sigma_acc;
    pf.sigma_velocity = config_.velocity_sigma;
    pf.gate_chi2 = config_.position_gate_chi2;
    pf.max_rejections = config_.position_max_rejections;
    pf.max_gap = config_.max_gap;
    position_filter_.emplace(pf);
  }
}

std::optional<TelemetryProjector::Projected> TelemetryProjector::project(const GnssFix& fix, const WarningSink& sink) {
  if (!std::isfinite(fix.t) || !std::isfinite(fix.latitude) || !std::isfinite(fix.longitude) ||
      !std::isfinite(fix.altitude)) {
    warn(sink, describe(fix) + ": non-finite time, latitude, longitude or altitude; fix skipped");
    return std::nullopt;
  }
  if (std::abs(fix.latitude) > 84.0 || std::abs(fix.longitude) > 180.0) {
    warn(sink, describe(fix) + ": latitude/longitude outside the UTM range; fix skipped");
    return std::nullopt;
  }
  if (!fix.rpy || !fix.rpy->allFinite()) {
    warn(sink, describe(fix) + ": no finite attitude (roll, pitch, yaw); fix skipped");
    return std::nullopt;
  }
  UtmPoint p;
  try {
    p = to_utm(fix.latitude, fix.longitude, origin_ ? origin_->zone : -1);
  } catch (const std::invalid_argument& e) {
    warn(sink, describe(fix) + ": " + e.what() + "; fix skipped");
    return std::nullopt;
  }
  if (!origin_) {
    origin_ = p;
    origin_altitude_ = fix.altitude;
  }
  const Vec3 t_ned(p.northing - origin_->northing, p.easting - origin_->easting,
                   -(fix.altitude - origin_altitude_));
  const Vec3& rpy = *fix.rpy;
  const SO3 R_att = SO3::from_rpy(rpy.x(), rpy.y(), rpy.z());
  Mat3 R_ned_vessel;
  if (fix.attitude_convention == AttitudeConvention::NedFrd) {
    R_ned_vessel = R_att.matrix();
  } else {
    const Mat3 R_flu_frd = Vec3(1, -1, -1).asDiagonal();
    R_ned_vessel = ned_from_enu() * R_att.matrix() * R_flu_frd;
  }
  SO3 R = SO3::from_matrix(R_ned_vessel);
  // A bearing clockwise from true north becomes one from grid north: yaw_grid = yaw - gamma.
  if (config_.grid_yaw) R = SO3::rot_z(-p.convergence) * R;
  return Projected{SE3(R, t_ned), p.convergence};
}

std::optional<SE3> TelemetryProjector::T_ned_vessel(const GnssFix& fix, const WarningSink& sink) {
  const auto P = project(fix, sink);
  if (!P) return std::nullopt;
  return P->T_ned_vessel;
}

bool TelemetryProjector::add(const GnssFix& fix, const WarningSink& sink) {
  if (!trajectory_.empty() && !(fix.t > trajectory_.poses().back().t)) {
    warn(sink, describe(fix) + ": not after the previous fix; skipped");
    return false;
  }
  const auto P = project(fix, sink);
  if (!P) return false;
  const SO3 R = filter_.update(fix.t, P->T_ned_vessel.so3());
  Vec3 p = P->T_ned_vessel.translation();
  if (position_filter_) {
    // NED axes from the fix's east/north/up standard deviations.
    const Vec3 sigma = config_.position_sigma > 0.0
                           ? Vec3::Constant(config_.position_sigma)
                           : Vec3(fix.position_std.y(), fix.position_std.x(), fix.position_std.z());
    // The fix velocity is in true ENU (Doppler); the positions are on the UTM grid, whose north
    // is gamma clockwise from true north: v_grid_ned = Rz(-gamma) R_ned_enu v_enu.
    std::optional<Vec3> v_ned;
    if (fix.velocity_enu && fix.velocity_enu->allFinite()) {
      v_ned = SO3::rot_z(-P->convergence) * (ned_from_enu() * *fix.velocity_enu);
    }
    if (position_filter_->update(fix.t, p, sigma, v_ned) == PositionFixUse::Rejected) {
      warn(sink, describe(fix) + ": position fails the telemetry filter's gate; its velocity used, its position not");
    }
    p = position_filter_->position();
  }
  trajectory_.push_back(fix.t, SE3(R, p));
  return true;
}

std::optional<SE3> TelemetryProjector::T_ned_vessel_at(double t, const WarningSink& sink) const {
  const auto& poses = trajectory_.poses();
  std::ostringstream what;
  what.precision(10);
  if (poses.empty() || !std::isfinite(t)) {
    what << "telemetry: no pose at t=" << t << " s (no valid fix yet)";
    warn(sink, what.str());
    return std::nullopt;
  }
  if (t <= poses.front().t) {
    if (poses.front().t - t <= config_.max_extrapolation) return poses.front().T_world_body;
    what << "telemetry: t=" << t << " s is " << poses.front().t - t << " s before the first fix";
    warn(sink, what.str());
    return std::nullopt;
  }
  if (t >= poses.back().t) {
    if (t - poses.back().t <= config_.max_extrapolation) return poses.back().T_world_body;
    what << "telemetry: gap of " << t - poses.back().t << " s after the last fix at t=" << poses.back().t;
    warn(sink, what.str());
    return std::nullopt;
  }
  // First stored pose at or after t (exists: t < back().t); a stamp hit exactly is returned.
  const auto it = std::lower_bound(poses.begin(), poses.end(), t,
                                   [](const StampedPose& p, double v) { return p.t < v; });
  if (it->t == t) return it->T_world_body;
  const StampedPose& b = *it;
  const StampedPose& a = *(it - 1);
  if (b.t - a.t > config_.max_gap) {
    what << "telemetry: gap of " << b.t - a.t << " s between fixes at t=" << a.t << " and " << b.t
         << " s; no pose at t=" << t;
    warn(sink, what.str());
    return std::nullopt;
  }
  return a.T_world_body.interpolate_decoupled(b.T_world_body, (t - a.t) / (b.t - a.t));
}

std::optional<SE3> TelemetryProjector::T_ned_lidar_at(double t, const WarningSink& sink) const {
  const auto T = T_ned_vessel_at(t, sink);
  if (!T) return std::nullopt;
  return *T * T_vessel_lidar_;
}

}  // namespace liotrack
