#pragma once
// Configuration of the joint ego-object optimisation (seed 000, Sec. III-E, Eq. 18) and of the
// hierarchical coupling rule that decides which objects constrain the ego pose.
//
// Coupling modes (the ablation of docs/lio_track.md):
//   none   objects are not in the graph: plain LIO (the tracker still runs on its poses)
//   loose  object states and factors are optimised with the ego poses fixed
//   full   the hierarchical rule below picks the tightly coupled objects; their detection
//          factors touch the ego states x<k>/pose, so static and slowly moving objects act as
//          landmarks; the other objects stay loose
//
// Rule (after LIO-SEGMOT's three tests, Lin et al. 2023): an object is tightly coupled at
// sweep k when (Q1) its track is confirmed, was updated at k and has at least
// `tight_min_hits` hits; (Q2) its detection at k is consistent with the object's motion: the
// detection factor's whitened squared residual at the CLAV prediction from its newest state
// (the same residual the factor and the association use) is at most `tight_detection_gate`;
// (Q3) its velocity is consistent: over its last `tight_velocity_steps` optimised velocities
// the RMS deviation from their mean is at most `tight_velocity_spread` (linear) and
// `tight_angular_spread` (angular). At most `max_tight_objects` objects, nearest first.

#include <cstdint>
#include <vector>

#include "liotrack/core/config.hpp"
#include "liotrack/geometry/types.hpp"

namespace liotrack {

enum class CouplingMode : std::uint8_t { None, Loose, Full };
inline constexpr EnumNames<CouplingMode, 3> kCouplingModeNames{
    {{CouplingMode::None, "none"}, {CouplingMode::Loose, "loose"}, {CouplingMode::Full, "full"}}};

struct JointConfig {
  CouplingMode coupling = CouplingMode::Full;
  // Six values each (std::vector for the fields() protocol; as_vec6() converts).
  std::vector<double> sigma_motion{0.1, 0.1, 0.05, 0.02, 0.02, 0.05};   ///< Sigma_M: [m; rad] per sqrt(s), r_M
  std::vector<double> sigma_velocity{1.5, 0.5, 0.2, 0.05, 0.05, 0.3};   ///< Sigma_V: [m/s; rad/s] per sqrt(s), r_V
  std::vector<double> sigma_fast{0.3, 0.3, 0.2, 0.1, 0.05, 0.05};       ///< Sigma_F: m (x y z LiDAR), rad (yaw, tilt x y)
  double ndd_weight = 4.0;                                              ///< multiplies the NDD of r_S (dimensionless)
  std::vector<double> sigma_velocity_prior{10.0, 3.0, 1.0, 0.1, 0.1, 1.0};  ///< m/s, rad/s: prior on an object's oldest velocity
  double detection_loss = 3.0;     ///< Cauchy scale on whitened detection residuals (0: no robust loss)
  int object_window = 10;          ///< states kept per object (newest observations)
  int tight_min_hits = 6;          ///< Q1
  double tight_detection_gate = 16.0;  ///< Q2, whitened squared residual at the prediction
  int tight_velocity_steps = 4;        ///< Q3, velocities compared
  double tight_velocity_spread = 0.5;  ///< Q3, m/s RMS
  double tight_angular_spread = 0.1;   ///< Q3, rad/s RMS
  int max_tight_objects = 8;           ///< tightly coupled objects per sweep, nearest first
  bool velocity_feedback = true;       ///< optimised velocity -> ESKF after each solve (the paper's form)
  bool report_optimized = true;        ///< reported tracks carry the optimised pose (else the ESKF's)
  /// The same two for pedestrians (Pedestrian, Person_sitting): the window's pedestrian states
  /// localise worse than their ESKF (measured: docs/lio_track.md), so by default pedestrians
  /// are reported with the ESKF's pose.
  bool report_optimized_pedestrians = false;
  bool velocity_feedback_pedestrians = true;
  bool eskf_prior = true;              ///< the oldest state's prior is the ESKF posterior (r_E; else r_P and its detection)

  template <class V>
  void fields(V& v) {
    v("coupling", coupling, "none|loose|full", kCouplingModeNames);
    v("sigma_motion", sigma_motion, "Sigma_M, m and rad per sqrt(s) (6 values)");
    v("sigma_velocity", sigma_velocity, "Sigma_V, m/s and rad/s per sqrt(s) (6 values)");
    v("sigma_fast", sigma_fast, "Sigma_F, m (x y z) and rad (yaw, tilt x, tilt y)");
    v("ndd_weight", ndd_weight, "weight of the NDD in r_S");
    v("sigma_velocity_prior", sigma_velocity_prior, "m/s, rad/s: prior on an object's oldest velocity");
    v("detection_loss", detection_loss, "Cauchy scale of detection residuals (0: none)");
    v("object_window", object_window, "states kept per object");
    v("tight_min_hits", tight_min_hits, "hits before an object may be tightly coupled");
    v("tight_detection_gate", tight_detection_gate, "whitened squared residual at the prediction");
    v("tight_velocity_steps", tight_velocity_steps, "velocities of the consistency test");
    v("tight_velocity_spread", tight_velocity_spread, "m/s, RMS spread of the velocity test");
    v("tight_angular_spread", tight_angular_spread, "rad/s, RMS spread of the velocity test");
    v("max_tight_objects", max_tight_objects, "tightly coupled objects per sweep");
    v("velocity_feedback", velocity_feedback, "feed the optimised velocity to the ESKF");
    v("report_optimized", report_optimized, "report the optimised object poses");
    v("report_optimized_pedestrians", report_optimized_pedestrians, "the same for pedestrians (with report_optimized)");
    v("velocity_feedback_pedestrians", velocity_feedback_pedestrians, "velocity feedback for pedestrians too (with velocity_feedback)");
    v("eskf_prior", eskf_prior, "prior of the oldest object state: the ESKF posterior (else a velocity prior)");
  }
  /// Throws ConfigError naming the field.
  void validate() const;
  /// The six values of a sigma field (std::invalid_argument unless there are six).
  [[nodiscard]] static Vec6 as_vec6(const std::vector<double>& v);
};

}  // namespace liotrack
