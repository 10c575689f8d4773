#include "liotrack/tracking/box_size_filter.hpp"

namespace liotrack {

BoxSizeFilter::BoxSizeFilter(const Vec3& size, double obs_sigma)
    : size_(size), var_(Vec3::Constant(obs_sigma * obs_sigma)) {}

void BoxSizeFilter::update(const Vec3& observed, double obs_sigma, double process_sigma) {
  const double r = obs_sigma * obs_sigma;
  for (int i = 0; i < 3; ++i) {
    const double p = var_[i] + process_sigma * process_sigma;
    const double k = p / (p + r);
    size_[i] += k * (observed[i] - size_[i]);
    var_[i] = (1.0 - k) * p;
  }
}

}  // namespace liotrack
