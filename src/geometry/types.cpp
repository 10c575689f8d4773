#include "liotrack/geometry/types.hpp"

#include <cmath>
#include <numbers>

namespace liotrack {

double wrap_angle(double a) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  double w = std::fmod(a + std::numbers::pi, kTwoPi);
  if (w <= 0.0) w += kTwoPi;  // fmod keeps the sign of its first argument
  return w - std::numbers::pi;
}

double angle_diff_mod_pi(double a, double b) {
  double d = wrap_angle(a - b);
  if (d > 0.5 * std::numbers::pi) d -= std::numbers::pi;
  if (d <= -0.5 * std::numbers::pi) d += std::numbers::pi;
  return d;
}

}  // namespace liotrack
