#pragma once
// The object half of the joint window (seed 000, Eq. 18): per tracked object its states
// {T_world_obj, xi_obj} at the sweeps it was detected in (at most JointConfig::object_window,
// the newest), with the motion (r_M), constant-velocity (r_V) and detection (r_F / r_S)
// factors, added to the odometry's Smoother inside its window hook and taken off again after
// the solve. Blocks: "obj<id>/pose@<k>", "obj<id>/vel@<k>".
//
// Initial values: the ESKF (the track's posterior pose and velocity); the fast/slow class of
// the track at the sweep picks r_F or r_S (the criterion its association used). A detection
// factor touches the ego state x<k>/pose only when the object is tightly coupled (the rule of
// joint_config.hpp) and x<k> is still in the odometry's window; otherwise it holds the ego
// fixed at its latest estimate. Because the object factors never stay in the smoother between
// sweeps, the odometry's marginalisation never folds them into its prior: an object state
// that leaves the object window is dropped with its factors (the ego prior holds no object
// information, so nothing is counted twice). What the dropped detections knew is kept by the
// prior on the oldest state (JointConfig::eskf_prior): the ESKF's posterior at that sweep,
// which summarises every detection up to it, replaces that state's own detection factor.
// Objects whose track is deleted are forgotten; a track seen again after misses keeps its id
// and continues its chain (the motion factor spans the gap).

#include <cstdint>
#include <deque>
#include <map>
#include <vector>

#include "liotrack/geometry/box_gaussian.hpp"
#include "liotrack/odometry/smoother.hpp"
#include "liotrack/pipeline/joint_config.hpp"
#include "liotrack/tracking/tracker.hpp"

namespace liotrack {

/// One object state of the window and the detection it was seen with.
struct ObjectState {
  std::size_t frame = 0;
  double t = 0.0;                ///< s
  Box3 detection;                ///< LiDAR frame
  Vec3 size = Vec3::Ones();      ///< m, the track's box size
  bool fast = false;             ///< r_F (else r_S)
  SE3 T_world_lidar;             ///< latest ego estimate of that sweep
  SE3 T_world_obj;               ///< estimate
  Vec6 xi = Vec6::Zero();        ///< estimate, [R^T v; omega]
  Vec6 xi_eskf = Vec6::Zero();   ///< the ESKF's velocity at that sweep
  SE3 T_world_obj_eskf;          ///< the ESKF's posterior pose at that sweep
  Mat12 P_eskf = Mat12::Zero();  ///< its covariance, [dp; dtheta; dxi] (object_eskf.hpp)
};

/// R <- R Rz(pi) with the same motion: the estimate, the ESKF's pose and both velocities turned,
/// and P_eskf re-expressed (dtheta and dxi change sign in x and y; dp, in the world, stays).
/// For when the tracker turns a track's heading by pi.
void turn_heading(ObjectState& s);

struct WindowObject {
  int id = -1;
  ObjectClass cls = ObjectClass::Unknown;
  std::deque<ObjectState> states;  ///< time-ordered
  bool tight = false;              ///< tightly coupled at the newest sweep
  bool in_smoother = false;
};

class ObjectWindow {
 public:
  /// T_lidar_imu: the calibration (an ego state is the IMU pose in LIO, the LiDAR pose else).
  ObjectWindow(const JointConfig& config, const BoxGaussianConfig& ndd, const SE3& T_lidar_imu);

  /// In the odometry's window hook at sweep k (stamp t): adds the states of the tracks the
  /// tracker updated (step.detection_track_ids) and every factor of those objects to the
  /// smoother. Returns the ids of the tightly coupled objects.
  std::vector<int> add_sweep(Smoother& smoother, std::size_t k, double t, const std::vector<Track>& tracks,
                             const TrackerStep& step, const std::vector<Object3D>& detections_lidar);

  /// After the solve: reads the object states back and takes the object blocks off.
  void read_back(Smoother& smoother);

  /// Forgets the objects whose id is not among the live tracks.
  void forget_dead(const std::vector<Track>& tracks);

  [[nodiscard]] const std::map<int, WindowObject>& objects() const { return objects_; }
  /// Objects with a state at sweep k.
  [[nodiscard]] std::vector<const WindowObject*> observed_at(std::size_t k) const;

  /// T_body_lidar of the ego state of sweep k in this smoother (identity in LiDAR-only mode).
  [[nodiscard]] SE3 body_lidar(const Smoother& smoother, std::size_t k) const;

 private:
  [[nodiscard]] std::shared_ptr<const Factor> state_prior(const ObjectState& s) const;
  [[nodiscard]] std::shared_ptr<const Factor> detection_factor(const ObjectState& s, bool tight,
                                                               const SE3& T_body_lidar) const;
  [[nodiscard]] bool coupling_test(const WindowObject& o, const Track& track, const ObjectState& next) const;

  JointConfig config_;
  BoxGaussianConfig ndd_;
  SE3 T_imu_lidar_;
  std::map<int, WindowObject> objects_;
};

}  // namespace liotrack
