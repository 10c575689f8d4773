#include "liotrack/odometry/imu_buffer.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace liotrack {

std::optional<std::string> ImuBuffer::push(const ImuSample& s) {
  if (!std::isfinite(s.t) || !s.acc.allFinite() || !s.gyro.allFinite()) {
    std::ostringstream os;
    os << "IMU sample at t=" << s.t << " has a non-finite value; dropped";
    return os.str();
  }
  if (!samples_.empty() && !(s.t > samples_.back().t)) {
    std::ostringstream os;
    os.precision(17);
    os << "IMU sample at t=" << s.t << " is not after the previous one (t=" << samples_.back().t
       << "); dropped";
    return os.str();
  }
  samples_.push_back(s);
  return std::nullopt;
}

void ImuBuffer::discard_before(double t) {
  while (samples_.size() >= 2 && samples_[1].t <= t) samples_.pop_front();
}

ImuSample ImuBuffer::at(double t) const {
  if (t <= samples_.front().t) return {t, samples_.front().acc, samples_.front().gyro};
  if (t >= samples_.back().t) return {t, samples_.back().acc, samples_.back().gyro};
  const auto it = std::lower_bound(samples_.begin(), samples_.end(), t,
                                   [](const ImuSample& s, double tt) { return s.t < tt; });
  const ImuSample& b = *it;
  const ImuSample& a = *(it - 1);
  const double s = (t - a.t) / (b.t - a.t);
  return {t, (1.0 - s) * a.acc + s * b.acc, (1.0 - s) * a.gyro + s * b.gyro};
}

double ImuBuffer::max_gap(double t0, double t1) const {
  double last = t0;
  double gap = 0.0;
  bool any = false;
  for (const ImuSample& s : samples_) {
    if (s.t < t0) continue;
    if (s.t > t1) break;
    gap = std::max(gap, s.t - last);
    last = s.t;
    any = true;
  }
  if (!any) return t1 - t0;
  return std::max(gap, t1 - last);
}

void ImuBuffer::integrate(ImuPreintegration& pre, double t0, double t1) const {
  double a = t0;
  auto it = std::upper_bound(samples_.begin(), samples_.end(), t0,
                             [](double tt, const ImuSample& s) { return tt < s.t; });
  while (a < t1) {
    const double b = (it != samples_.end() && it->t < t1) ? it->t : t1;
    if (b > a) {
      const ImuSample m = at(0.5 * (a + b));
      pre.integrate(m.acc, m.gyro, b - a);
    }
    a = b;
    if (it != samples_.end()) ++it;
  }
}

}  // namespace liotrack
