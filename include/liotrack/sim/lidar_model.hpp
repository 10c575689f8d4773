#pragma once
// Spinning multi-beam LiDAR: one column of `beams` rays every 360/azimuth_steps degrees,
// rotating clockwise seen from above and starting behind the sensor (so the forward
// direction is the middle of the sweep, as KITTI triggers its cameras). Every column has its
// own capture time and is cast from the sensor pose at that time against the scene and the
// actors posed at that time: ego and object motion distort the sweep like a real one. Points
// are in the sensor frame at their capture time (a raw, not de-skewed, sweep).
//
// Return model: a hit at range r on a surface of reflectance rho seen at incidence theta is
// detected when r <= max_range * sqrt(rho_eff / reference_reflectivity), with
// rho_eff = rho (0.5 + 0.5 cos theta) (received power ~ rho_eff / r^2), and not dropped
// (probability `dropout`); water returns only with probability water_return_probability.
// Range noise is Gaussian along the ray; intensity = rho_eff plus Gaussian noise, in [0, 1].

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "liotrack/core/config.hpp"
#include "liotrack/geometry/point_cloud.hpp"
#include "liotrack/sim/world.hpp"

namespace liotrack {

struct LidarConfig {
  std::string model = "hdl64";           ///< name written to meta.json
  int beams = 64;                        ///< lasers
  std::vector<double> elevations;        ///< deg, one per laser (any order); empty = HDL-64E table
  int azimuth_steps = 2083;              ///< columns per revolution
  double max_range = 120.0;              ///< m, at reference_reflectivity and normal incidence
  double min_range = 0.9;                ///< m
  double range_noise = 0.02;             ///< m, 1-sigma along the ray
  double dropout = 0.01;                 ///< probability that a detectable return is lost
  double reference_reflectivity = 0.8;   ///< reflectance that is seen up to max_range
  double intensity_noise = 0.03;         ///< 1-sigma added to the intensity
  double water_return_probability = 0.003;  ///< a ray hitting water returns a (spurious) point

  template <class V>
  void fields(V& v) {
    v("model", model, "sensor name");
    v("beams", beams, "number of lasers");
    v("elevations", elevations, "deg, elevation of each laser (empty: HDL-64E table)");
    v("azimuth_steps", azimuth_steps, "columns per revolution");
    v("max_range", max_range, "m, range limit at reference reflectivity");
    v("min_range", min_range, "m, closer returns are dropped");
    v("range_noise", range_noise, "m, 1-sigma range noise");
    v("dropout", dropout, "probability of a lost return");
    v("reference_reflectivity", reference_reflectivity, "reflectance seen up to max_range");
    v("intensity_noise", intensity_noise, "1-sigma intensity noise");
    v("water_return_probability", water_return_probability, "probability of a return from water");
  }
  void validate() const;
  /// Elevations (deg) sorted ascending: ring 0 is the lowest beam.
  [[nodiscard]] std::vector<double> elevation_table() const;
};

/// HDL-64E S2 elevations (deg), ascending: lower block -24.33..-8.83 in 0.5 deg steps, upper
/// block -8.33..+2.0 in 1/3 deg steps (see docs/simulator.md for the source).
[[nodiscard]] std::vector<double> hdl64e_elevations();

/// Where the sensor is during the sweep: T_world_lidar at a time.
using PoseAt = std::function<SE3(double)>;

class LidarModel {
 public:
  explicit LidarModel(LidarConfig config);
  [[nodiscard]] const LidarConfig& config() const { return config_; }

  /// Renders the sweep that starts at t_begin and lasts `duration` seconds. Point times are
  /// relative to `stamp`. `seed` fixes the noise; the result does not depend on the number of
  /// threads (each column has its own generator).
  [[nodiscard]] PointCloud render(const World& world, const PoseAt& T_world_lidar, double t_begin,
                                  double duration, double stamp, std::uint64_t seed) const;

  /// Capture time offset (0..1 of the sweep) and azimuth (rad, lidar frame) of column k.
  [[nodiscard]] double column_fraction(int k) const;
  [[nodiscard]] double column_azimuth(int k) const;

 private:
  LidarConfig config_;
  std::vector<double> elevations_;  ///< rad, ascending
  std::vector<Vec3> directions_;    ///< unit, per beam at azimuth 0
};

}  // namespace liotrack
