#include "estimators/snr_derivative.hpp"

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

KalmanDifferentiator::KalmanDifferentiator(double psd, int order) : q_(psd), states_(order + 1) {
  if (order < 2 || order > 3) throw std::invalid_argument("the differentiator's order is 2 or 3");
}

void KalmanDifferentiator::update(double t_s, double y, double variance) {
  const int n = states_;
  if (samples_ == 0) {
    // Broad priors on the rate and its changes: the data decide within a few samples. A state
    // beyond the order keeps zero value and variance (and so no effect).
    x_.setZero();
    x_(0) = y;
    p_.setZero();
    p_(0, 0) = variance;
    p_(1, 1) = 1e2;
    p_(2, 2) = 1.0;
    if (n == 4) p_(3, 3) = 1e-2;
    n_.setZero();
    n_(0, 0) = variance;
    t_s_ = t_s;
    samples_ = 1;
    return;
  }
  const double dt = t_s - t_s_;
  t_s_ = t_s;
  // Transition: Taylor series to the model's order; process noise of white noise on the last
  // state integrated n − 1 times: Q_ij = q dt^(a+b+1) / (a! b! (a+b+1)), a = n−1−i, b = n−1−j.
  // Both are kept for the last interval (almost always the epoch's).
  if (dt != dt_) {
    constexpr double factorial[4] = {1.0, 1.0, 2.0, 6.0};
    f_.setZero();
    q_matrix_.setZero();
    for (int i = 0; i < n; ++i) {
      for (int j = i; j < n; ++j) f_(i, j) = std::pow(dt, j - i) / factorial[j - i];
      for (int j = 0; j < n; ++j) {
        const int a = n - 1 - i, b = n - 1 - j;
        q_matrix_(i, j) =
            q_ * std::pow(dt, a + b + 1) / (factorial[a] * factorial[b] * (a + b + 1));
      }
    }
    dt_ = dt;
  }
  if (n == 3) {
    step<3>(y, variance);
  } else {
    step<4>(y, variance);
  }
  ++samples_;
}

template <int N>
void KalmanDifferentiator::step(double y, double variance) {
  // On the model's own size (fixed-size blocks of the 4 × 4 storage).
  auto x = x_.head<N>();
  auto p = p_.topLeftCorner<N, N>();
  auto nc = n_.topLeftCorner<N, N>();
  const auto f = f_.topLeftCorner<N, N>();
  x = f * x;
  const Eigen::Matrix<double, N, N> fp = f * p;
  p = fp * f.transpose() + q_matrix_.topLeftCorner<N, N>();
  // Measurement of the first state: the gain is P's first column over its innovation variance.
  const Eigen::Matrix<double, N, 1> k = p.col(0) / (p(0, 0) + variance);
  x += k * (y - x(0));
  const Eigen::Matrix<double, N, 1> p0 = p.col(0);
  p -= k * p0.transpose();
  p = 0.5 * (p + p.transpose()).eval();
  // The noise-only part: (I − K H) F N Fᵀ (I − K H)ᵀ + K r Kᵀ, the outer factors as rank-one
  // updates.
  const Eigen::Matrix<double, N, N> fn = f * nc;
  Eigen::Matrix<double, N, N> m = fn * f.transpose();
  const Eigen::Matrix<double, N, 1> m0 = m.col(0);
  m -= k * m0.transpose() + m0 * k.transpose();
  m += (m0(0) + variance) * k * k.transpose();
  nc = m;
}

}  // namespace gpsatt
