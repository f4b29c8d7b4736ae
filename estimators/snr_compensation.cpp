#include "estimators/snr_compensation.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace gpsatt {

double amplitude_from_cn0(double cn0_dbhz) { return std::pow(10.0, cn0_dbhz / 20.0); }

double centred_slope(std::span<const double> t_s, std::span<const double> y, std::size_t centre,
                     double half_window_s) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double tc = t_s[centre];
  std::size_t lo = centre, hi = centre;
  while (lo > 0 && tc - t_s[lo - 1] <= half_window_s) --lo;
  while (hi + 1 < t_s.size() && t_s[hi + 1] - tc <= half_window_s) ++hi;
  // The window must not be cut by the ends of the series.
  if (lo == 0 && tc - t_s[0] < half_window_s) return nan;
  if (hi + 1 == t_s.size() && t_s[hi] - tc < half_window_s) return nan;
  const std::size_t n = hi - lo + 1;
  if (n < 3) return nan;
  double mt = 0.0, my = 0.0;
  for (std::size_t i = lo; i <= hi; ++i) {
    mt += t_s[i] - tc;
    my += y[i];
  }
  mt /= static_cast<double>(n);
  my /= static_cast<double>(n);
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t i = lo; i <= hi; ++i) {
    const double dt = t_s[i] - tc - mt;
    sxy += dt * (y[i] - my);
    sxx += dt * dt;
  }
  return sxx > 0.0 ? sxy / sxx : nan;
}

CausalSlope::CausalSlope(std::size_t window, double interval_s)
    : window_(window), interval_s_(interval_s) {
  if (window < 3 || window > kMaxWindow) {
    throw std::invalid_argument("causal slope window must hold 3 to 1024 samples");
  }
  if (!(interval_s > 0.0)) throw std::invalid_argument("causal slope interval must be positive");
}

void CausalSlope::reset() {
  count_ = 0;
  next_ = 0;
}

bool CausalSlope::push(double y) {
  values_[next_] = y;
  next_ = (next_ + 1) % window_;
  if (count_ < window_) ++count_;
  return count_ == window_;
}

double CausalSlope::slope() const {
  if (count_ < window_) return std::numeric_limits<double>::quiet_NaN();
  // Oldest sample at next_; abscissae x_i = i − (N − 1)/2 sum to zero, so the slope is
  // Σ x_i y_i / Σ x_i², over the interval.
  const double middle = 0.5 * static_cast<double>(window_ - 1);
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t i = 0; i < window_; ++i) {
    const double x = static_cast<double>(i) - middle;
    sxy += x * values_[(next_ + i) % window_];
    sxx += x * x;
  }
  return sxy / sxx / interval_s_;
}

}  // namespace gpsatt
