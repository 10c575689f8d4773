#include "liotrack/pipeline/object_window.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "liotrack/odometry/lio_odometry.hpp"
#include "liotrack/pipeline/detection_factors.hpp"
#include "liotrack/pipeline/object_factors.hpp"
#include "liotrack/tracking/association.hpp"

namespace liotrack {

void JointConfig::validate() const {
  const auto positive6 = [](const std::vector<double>& v) {
    return v.size() == 6 && std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x) && x > 0.0; });
  };
  require(positive6(sigma_motion), "sigma_motion", "six values, each finite and > 0");
  require(positive6(sigma_velocity), "sigma_velocity", "six values, each finite and > 0");
  require(positive6(sigma_fast), "sigma_fast", "six values, each finite and > 0");
  require(positive6(sigma_velocity_prior), "sigma_velocity_prior", "six values, each finite and > 0");
  require(std::isfinite(ndd_weight) && ndd_weight > 0.0, "ndd_weight", "must be > 0");
  require(std::isfinite(detection_loss) && detection_loss >= 0.0, "detection_loss", "must be >= 0");
  require(object_window >= 1 && object_window <= 1000, "object_window", "must be in [1, 1000]");
  require(tight_min_hits >= 1, "tight_min_hits", "must be >= 1");
  require(std::isfinite(tight_detection_gate) && tight_detection_gate > 0.0, "tight_detection_gate", "must be > 0");
  require(tight_velocity_steps >= 2, "tight_velocity_steps", "must be >= 2");
  require(std::isfinite(tight_velocity_spread) && tight_velocity_spread > 0.0, "tight_velocity_spread", "must be > 0");
  require(std::isfinite(tight_angular_spread) && tight_angular_spread > 0.0, "tight_angular_spread", "must be > 0");
  require(max_tight_objects >= 0, "max_tight_objects", "must be >= 0");
}

Vec6 JointConfig::as_vec6(const std::vector<double>& v) {
  if (v.size() != 6) throw std::invalid_argument("JointConfig: a sigma needs six values");
  return Vec6(v.data());
}

namespace {

std::string pose_name(int id, std::size_t k) { return "obj" + std::to_string(id) + "/pose@" + std::to_string(k); }
std::string vel_name(int id, std::size_t k) { return "obj" + std::to_string(id) + "/vel@" + std::to_string(k); }

}  // namespace

void turn_heading(ObjectState& s) {
  s.T_world_obj = s.T_world_obj * SE3(SO3::rot_z(std::numbers::pi), Vec3::Zero());
  const Vec6 flip = (Vec6() << -1, -1, 1, -1, -1, 1).finished();
  s.xi = s.xi.cwiseProduct(flip);
  s.xi_eskf = s.xi_eskf.cwiseProduct(flip);
  // The ESKF posterior turned alike: dp (world) stays, dtheta (body) and dxi change sign in x, y.
  s.T_world_obj_eskf = s.T_world_obj_eskf * SE3(SO3::rot_z(std::numbers::pi), Vec3::Zero());
  Mat12 J = Mat12::Identity();
  J.block<6, 6>(6, 6) = flip.asDiagonal();
  J.block<3, 3>(3, 3) = flip.head<3>().asDiagonal();
  s.P_eskf = J * s.P_eskf * J.transpose();
}

namespace {

const Track* find_track(const std::vector<Track>& tracks, int id) {
  for (const Track& t : tracks) {
    if (t.id == id) return &t;
  }
  return nullptr;
}

}  // namespace

ObjectWindow::ObjectWindow(const JointConfig& config, const BoxGaussianConfig& ndd, const SE3& T_lidar_imu)
    : config_(config), ndd_(ndd), T_imu_lidar_(T_lidar_imu.inverse()) {
  config_.validate();
  ndd_.validate();
}

SE3 ObjectWindow::body_lidar(const Smoother& smoother, std::size_t k) const {
  return smoother.has_block(LioOdometry::state_block(k, "vel")) ? T_imu_lidar_ : SE3();
}

std::shared_ptr<const Factor> ObjectWindow::detection_factor(const ObjectState& s, bool tight,
                                                             const SE3& T_body_lidar) const {
  // Loose: the ego is held at its estimate, expressed directly as T_world_lidar.
  const std::optional<SE3> fixed = tight ? std::nullopt : std::optional<SE3>(s.T_world_lidar);
  const SE3 T_bl = tight ? T_body_lidar : SE3();
  if (s.fast) return std::make_shared<FastDetectionFactor>(s.detection, T_bl, JointConfig::as_vec6(config_.sigma_fast), fixed);
  return std::make_shared<SlowDetectionFactor>(s.detection, s.size, T_bl, ndd_, config_.ndd_weight, fixed);
}

// r_E at the ESKF's posterior, or null (eskf_prior off, or no usable covariance). In the
// External velocity mode the ESKF holds no velocity covariance: r_P's sigmas stand in for it.
std::shared_ptr<const Factor> ObjectWindow::state_prior(const ObjectState& s) const {
  if (!config_.eskf_prior) return nullptr;
  Mat12 P = s.P_eskf;
  if (!(P.block<6, 6>(6, 6).diagonal().minCoeff() > 0.0)) {
    P.block<6, 6>(0, 6).setZero();
    P.block<6, 6>(6, 0).setZero();
    P.block<6, 6>(6, 6) = JointConfig::as_vec6(config_.sigma_velocity_prior).cwiseAbs2().asDiagonal();
  }
  P = 0.5 * (P + P.transpose());
  try {
    return std::make_shared<ObjectStatePrior>(s.T_world_obj_eskf, s.xi_eskf, P);
  } catch (const std::invalid_argument&) {
    return nullptr;  // not positive definite: r_P and the detection instead
  }
}

// The hierarchical criterion (joint_config.hpp): Q1 confirmed with enough hits, Q2 the detection
// consistent with the CLAV prediction, Q3 a consistent velocity.
bool ObjectWindow::coupling_test(const WindowObject& o, const Track& track, const ObjectState& next) const {
  if (config_.coupling != CouplingMode::Full) return false;
  if (track.status != TrackStatus::Confirmed || track.hits < config_.tight_min_hits || o.states.empty()) return false;
  const ObjectState& last = o.states.back();
  const double dt = next.t - last.t;
  if (!(dt > 0.0)) return false;
  ObjectState predicted = next;
  predicted.T_world_obj = last.T_world_obj * SE3::exp(last.xi * dt);  // Eq. 1
  const auto f = detection_factor(predicted, false, SE3());
  std::vector<double> x(7);
  write_pose(predicted.T_world_obj, x.data());
  const double* blocks[] = {x.data()};
  Eigen::VectorXd r(f->residual_size());
  if (!f->evaluate(blocks, r.data(), nullptr) || !(r.squaredNorm() <= config_.tight_detection_gate)) return false;
  const int n = config_.tight_velocity_steps;
  if (static_cast<int>(o.states.size()) < n) return false;
  Vec6 mean = Vec6::Zero();
  for (int i = 0; i < n; ++i) mean += o.states[o.states.size() - 1 - i].xi;
  mean /= n;
  double lin = 0.0;
  double ang = 0.0;
  for (int i = 0; i < n; ++i) {
    const Vec6 d = o.states[o.states.size() - 1 - i].xi - mean;
    lin += d.head<3>().squaredNorm();
    ang += d.tail<3>().squaredNorm();
  }
  return std::sqrt(lin / n) <= config_.tight_velocity_spread && std::sqrt(ang / n) <= config_.tight_angular_spread;
}

std::vector<int> ObjectWindow::add_sweep(Smoother& smoother, std::size_t k, double t, const std::vector<Track>& tracks,
                                         const TrackerStep& step, const std::vector<Object3D>& detections_lidar) {
  forget_dead(tracks);
  // The latest ego estimates of the sweeps still in the odometry's window.
  for (auto& [id, o] : objects_) {
    o.tight = false;
    for (ObjectState& s : o.states) {
      const std::string ego = LioOdometry::state_block(s.frame, "pose");
      if (smoother.has_block(ego)) s.T_world_lidar = smoother.pose(ego) * body_lidar(smoother, s.frame);
    }
  }
  const std::string ego_k = LioOdometry::state_block(k, "pose");
  if (!smoother.has_block(ego_k)) return {};
  const SE3 T_bl_k = body_lidar(smoother, k);
  const SE3 T_wl_k = smoother.pose(ego_k) * T_bl_k;

  std::vector<std::pair<double, int>> candidates;  // (range, id) of objects that pass the rule
  std::vector<int> observed;
  for (std::size_t d = 0; d < step.detection_track_ids.size() && d < detections_lidar.size(); ++d) {
    const int id = step.detection_track_ids[d];
    if (id < 0) continue;
    const Track* track = find_track(tracks, id);
    if (!track || !track->eskf() || track->hits < 2) continue;  // no velocity yet: not in the graph
    WindowObject& o = objects_[id];
    o.id = id;
    o.cls = track->cls;
    ObjectState s;
    s.frame = k;
    s.t = t;
    s.detection = detections_lidar[d].box;
    s.size = track->box().size;
    s.fast = track->fast();
    s.T_world_lidar = T_wl_k;
    s.T_world_obj = track->pose();
    s.xi_eskf = track->eskf()->velocity();
    s.T_world_obj_eskf = track->eskf()->pose();
    s.P_eskf = track->eskf()->covariance();
    s.xi = o.states.empty() ? s.xi_eskf : o.states.back().xi;
    if (!o.states.empty() &&
        std::abs(angle_diff(heading(s.T_world_obj.so3()), heading(o.states.back().T_world_obj.so3()))) >
            0.5 * std::numbers::pi) {
      for (ObjectState& old : o.states) turn_heading(old);  // the tracker turned the track's heading
      s.xi = o.states.back().xi;
    }
    if (coupling_test(o, *track, s)) candidates.emplace_back(s.detection.center.norm(), id);
    if (!o.states.empty() && o.states.back().frame == k) o.states.pop_back();
    o.states.push_back(s);
    while (static_cast<int>(o.states.size()) > config_.object_window) o.states.pop_front();
    observed.push_back(id);
  }
  std::sort(candidates.begin(), candidates.end());
  std::vector<int> tight;
  for (const auto& [range, id] : candidates) {
    if (static_cast<int>(tight.size()) >= config_.max_tight_objects) break;
    objects_[id].tight = true;
    tight.push_back(id);
  }

  const Loss loss = config_.detection_loss > 0.0 ? Loss{LossKind::Cauchy, config_.detection_loss} : Loss{};
  for (const int id : observed) {
    WindowObject& o = objects_[id];
    o.in_smoother = true;
    for (std::size_t j = 0; j < o.states.size(); ++j) {
      const ObjectState& s = o.states[j];
      const std::string p = pose_name(id, s.frame);
      const std::string v = vel_name(id, s.frame);
      smoother.add_pose_block(p, s.T_world_obj);
      smoother.add_vector_block(v, s.xi);
      if (j == 0) {
        if (const auto prior = state_prior(s)) {
          smoother.add_factor(prior, {p, v});  // the detections up to this one, as the ESKF saw them
          continue;
        }
      }
      const std::string ego = LioOdometry::state_block(s.frame, "pose");
      const bool coupled = o.tight && smoother.has_block(ego);
      if (coupled) {
        smoother.add_factor(detection_factor(s, true, body_lidar(smoother, s.frame)), {ego, p}, loss);
      } else {
        smoother.add_factor(detection_factor(s, false, SE3()), {p}, loss);
      }
      if (j == 0) {
        smoother.add_factor(std::make_shared<ObjectVelocityPrior>(s.xi_eskf, JointConfig::as_vec6(config_.sigma_velocity_prior)), {v});
        continue;
      }
      const ObjectState& prev = o.states[j - 1];
      const double dt = s.t - prev.t;
      const std::string pp = pose_name(id, prev.frame);
      const std::string pv = vel_name(id, prev.frame);
      smoother.add_factor(std::make_shared<ObjectMotionFactor>(dt, JointConfig::as_vec6(config_.sigma_motion)), {pp, p, pv});
      smoother.add_factor(std::make_shared<ObjectVelocityFactor>(dt, JointConfig::as_vec6(config_.sigma_velocity)), {pv, v});
    }
  }
  return tight;
}

void ObjectWindow::read_back(Smoother& smoother) {
  for (auto& [id, o] : objects_) {
    if (!o.in_smoother) continue;
    for (ObjectState& s : o.states) {
      const std::string p = pose_name(id, s.frame);
      const std::string v = vel_name(id, s.frame);
      if (smoother.has_block(p)) {
        const SE3 T = smoother.pose(p);
        if (T.translation().allFinite()) s.T_world_obj = T;
        smoother.remove_block(p);
      }
      if (smoother.has_block(v)) {
        const Eigen::VectorXd xi = smoother.vector(v);
        if (xi.allFinite()) s.xi = xi;
        smoother.remove_block(v);
      }
    }
    o.in_smoother = false;
  }
}

void ObjectWindow::forget_dead(const std::vector<Track>& tracks) {
  std::erase_if(objects_, [&](const auto& kv) { return find_track(tracks, kv.first) == nullptr; });
}

std::vector<const WindowObject*> ObjectWindow::observed_at(std::size_t k) const {
  std::vector<const WindowObject*> out;
  for (const auto& [id, o] : objects_) {
    if (!o.states.empty() && o.states.back().frame == k) out.push_back(&o);
  }
  return out;
}

}  // namespace liotrack
