#include "estimators/snr_compensation.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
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

namespace gpsatt {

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

RollingRegression::RollingRegression(std::size_t capacity) : pairs_(capacity) {
  if (capacity < 3) throw std::invalid_argument("the regression window must hold 3 pairs or more");
}

void RollingRegression::reset() {
  count_ = next_ = pushes_ = 0;
  sums_ = {};
}

void RollingRegression::Sums::add(const std::array<double, 3>& pair, double sign) {
  const auto& [x, y, v] = pair;
  sv += sign * v;
  sx += sign * x;
  sy += sign * y;
  sxx += sign * x * x;
  sxy += sign * x * y;
  syy += sign * y * y;
}

void RollingRegression::push(double x, double y, double x_variance) {
  if (count_ == pairs_.size()) {
    sums_.add(pairs_[next_], -1.0);
  } else {
    ++count_;
  }
  pairs_[next_] = {x, y, x_variance};
  sums_.add(pairs_[next_], 1.0);
  next_ = (next_ + 1) % pairs_.size();
  // Once per turn of the ring, the sums afresh from the pairs, so rounding never accumulates.
  if (++pushes_ % pairs_.size() == 0) {
    sums_ = {};
    for (std::size_t i = 0; i < count_; ++i) sums_.add(pairs_[i], 1.0);
  }
}

RegressionFit RollingRegression::fit() const {
  RegressionFit f;
  f.samples = static_cast<int>(count_);
  if (count_ < 3) return f;
  const double n = static_cast<double>(count_);
  const double mx = sums_.sx / n, my = sums_.sy / n;
  const double sxx = std::max(sums_.sxx - n * mx * mx, 0.0);
  const double syy = std::max(sums_.syy - n * my * my, 0.0);
  const double sxy = sums_.sxy - n * mx * my;
  if (sxx <= 0.0) {
    f.offset = my;
    return f;
  }
  f.slope = sxy / sxx;
  f.slope_deattenuated = sxx - sums_.sv > 0.2 * sxx ? sxy / (sxx - sums_.sv) : 0.0;
  f.offset = my - f.slope * mx;
  f.correlation = syy > 0.0 ? sxy / std::sqrt(sxx * syy) : 0.0;
  return f;
}

JointRegression::JointRegression(int terms, double memory)
    : terms_(terms),
      forget_(std::exp(-1.0 / memory)),
      normal_(Eigen::MatrixXd::Zero(kSlots * terms, kSlots * terms)),
      right_(Eigen::VectorXd::Zero(kSlots * terms)) {
  if (terms < 1 || terms > kMaxTerms)
    throw std::invalid_argument("the joint regression has 1 to 3 terms");
  if (!(memory >= 1.0))
    throw std::invalid_argument("the joint regression's memory must be 1 epoch or more");
}

void JointRegression::clear(int slot) {
  const Eigen::Index c = static_cast<Eigen::Index>(slot) * terms_;
  normal_.middleRows(c, terms_).setZero();
  normal_.middleCols(c, terms_).setZero();
  right_.segment(c, terms_).setZero();
  weight_[static_cast<std::size_t>(slot)] = 0.0;
}

void JointRegression::renormalise() {
  const double inverse = 1.0 / scale_;
  normal_ *= inverse;
  right_ *= inverse;
  for (double& w : weight_) w *= inverse;
  scale_ = 1.0;
}

void JointRegression::add(std::span<const int> slots,
                          std::span<const std::array<double, kMaxTerms>> terms,
                          std::span<const double> residuals, std::span<const std::size_t> index,
                          const SnrLsGeometry& geometry) {
  // Forgetting by a growing scale on what is added rather than decaying every entry.
  scale_ /= forget_;
  if (scale_ > 1e100) renormalise();
  // Xᵀ P X and Xᵀ r (P r = r for LS residuals), block by block; plain loops over the three
  // terms at most, where Eigen's outer product of run-time sized maps may allocate.
  const int p = terms_;
  const SnrLsGeometry::Coupling coupling(geometry);
  for (std::size_t a = 0; a < slots.size(); ++a) {
    const Eigen::Index ca = static_cast<Eigen::Index>(slots[a]) * p;
    const auto& fa = terms[a];
    weight_[static_cast<std::size_t>(slots[a])] += scale_;
    for (int u = 0; u < p; ++u)
      right_(ca + u) += scale_ * residuals[a] * fa[static_cast<std::size_t>(u)];
    for (std::size_t b = 0; b < slots.size(); ++b) {
      const Eigen::Index cb = static_cast<Eigen::Index>(slots[b]) * p;
      const auto& fb = terms[b];
      const double g = scale_ * ((a == b ? 1.0 : 0.0) - coupling(index[a], index[b]));
      for (int u = 0; u < p; ++u)
        for (int v = 0; v < p; ++v)
          normal_(ca + u, cb + v) +=
              g * fa[static_cast<std::size_t>(u)] * fb[static_cast<std::size_t>(v)];
    }
  }
}

bool JointRegression::solve(std::span<const int> slots,
                            std::span<std::array<double, kMaxTerms>> coefficients) const {
  constexpr int kMax = kMaxSolved * kMaxTerms;
  using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMax, kMax>;
  using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMax, 1>;
  const int p = terms_;
  const auto n = static_cast<Eigen::Index>(slots.size());
  if (n == 0 || n > kMaxSolved) return false;
  Matrix a(n * p, n * p);
  Vector rhs(n * p);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index ci = static_cast<Eigen::Index>(slots[static_cast<std::size_t>(i)]) * p;
    rhs.segment(i * p, p) = right_.segment(ci, p);
    for (Eigen::Index k = 0; k < n; ++k) {
      const Eigen::Index ck = static_cast<Eigen::Index>(slots[static_cast<std::size_t>(k)]) * p;
      a.block(i * p, k * p, p, p) = normal_.block(ci, ck, p, p);
    }
  }
  // The offsets are not all determined: those the solution's unknowns absorb (a common offset
  // with the line bias, one along h with θ) leave P's null space. A ridge of 10⁻³ of each
  // offset's own weight holds them at zero there and costs the slopes nothing measurable.
  // And 10⁻⁹ of every diagonal entry: it bounds the condition number near 10⁹, so that terms
  // the pairs hardly tell apart give bounded coefficients rather than rounding's.
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index o = i * p + p - 1;
    a(o, o) += 1e-3 * a(o, o) + 1e-12 * scale_;
  }
  a.diagonal() *= 1.0 + 1e-9;
  // Positive definite with the ridge (a sum of X_tᵀ P_t X_t, P_t a projection): Cholesky.
  const Eigen::LLT<Matrix> llt(a);
  if (llt.info() != Eigen::Success) return false;
  const Vector x = llt.solve(rhs);
  if (!x.allFinite()) return false;
  for (Eigen::Index i = 0; i < n; ++i) {
    auto& c = coefficients[static_cast<std::size_t>(i)];
    c.fill(0.0);
    for (int t = 0; t < p; ++t) c[static_cast<std::size_t>(t)] = x(i * p + t);
  }
  return true;
}

SnrRegion SnrClassifier::classify(const RegressionFit& fit) const {
  if (fit.samples < min_samples) return SnrRegion::none;
  if (std::abs(fit.correlation) < min_correlation) return SnrRegion::r3;
  return std::abs(fit.offset) > offset_threshold_cycles ? SnrRegion::r2 : SnrRegion::r1;
}

SnrCompensator::SnrCompensator(const SnrConfig& config) : config_(config) {
  if (config.scaling == SnrScaling::automatic && config.regression == SnrRegression::joint)
    joint_.emplace(config.lead && config.derivative == SnrDerivative::kalman ? 3 : 2,
                   config.joint_memory_samples);
  satellites_.reserve(33);
  for (int prn = 0; prn < 33; ++prn) satellites_.emplace_back(config);
}

std::array<double, JointRegression::kMaxTerms> SnrCompensator::terms(
    const SnrObservation& r) const {
  if (joint_->terms() == 3) return {r.rate, r.acceleration, 1.0};
  return {r.rate, 1.0, 0.0};
}

void SnrCompensator::observe(double t_s, const GpsMeasurements& gps,
                             std::array<SnrObservation, kMaxTrackedSatellites>& out) {
  // ln 10 / 20: the relative amplitude change per dB.
  constexpr double kPerDb = 0.11512925464970229;
  const double sigma_db2 = config_.cn0_noise_db * config_.cn0_noise_db +
                           config_.cn0_resolution_db * config_.cn0_resolution_db / 12.0;
  for (int j = 0; j < gps.count; ++j) {
    const GpsObservation& o = gps.observations[static_cast<std::size_t>(j)];
    Satellite& sat = satellites_[static_cast<std::size_t>(o.prn)];
    // A new pass, or a gap of more than ten intervals: start again.
    if (!sat.tracking || sat.pass != o.pass || t_s - sat.last_t_s > 10.0 * config_.interval_s) {
      sat.tracking = true;
      sat.pass = o.pass;
      sat.samples = 0;
      sat.kalman.reset();
      sat.kalman_k.reset();
      sat.window.reset();
      sat.regression.reset();
      sat.raw_regression.reset();
      sat.predictor_regression.reset();
      if (joint_) joint_->clear(o.prn);
      sat.smoothed = false;
    }
    const double a1 = amplitude_from_cn0(o.cn0_dbhz[0]), a2 = amplitude_from_cn0(o.cn0_dbhz[1]);
    const double da = a1 - a2;
    const double elevation = o.elevation_rad();
    if (sat.samples > 0 && elevation != sat.last_elevation)
      sat.rising = elevation > sat.last_elevation;
    sat.last_elevation = elevation;
    sat.last_t_s = t_s;
    ++sat.samples;
    SnrObservation& r = out[static_cast<std::size_t>(j)];
    r = SnrObservation{};
    r.differential_amplitude = da;
    r.elevation_rising = sat.rising;
    const double variance = (a1 * a1 + a2 * a2) * kPerDb * kPerDb * sigma_db2;
    if (learns()) {  // k's own differentiator, for the regression only
      sat.kalman_k.update(t_s, da, variance);
      r.k_rate = sat.kalman_k.rate();
      r.k_rate_noise_variance = sat.kalman_k.rate_noise_variance();
    }
    if (config_.derivative == SnrDerivative::kalman) {
      sat.kalman.update(t_s, da, variance);
      r.rate_valid = sat.samples >= config_.settle_samples;
      r.rate = sat.kalman.rate();
      r.acceleration = sat.kalman.acceleration();
    } else {
      r.rate_valid = sat.window.push(da) && sat.samples >= config_.settle_samples;
      r.rate = r.rate_valid ? sat.window.slope() : 0.0;
    }
    if (!r.rate_valid) r.rate = r.acceleration = 0.0;
  }
}

int SnrCompensator::correct(const GpsMeasurements& gps,
                            const std::array<bool, kMaxTrackedSatellites>& used,
                            std::array<SnrObservation, kMaxTrackedSatellites>& out) const {
  constexpr double kTwoPi = 2.0 * 3.14159265358979323846;
  const bool joint = joint_.has_value();
  // The joint regression's coefficients, once for the satellites it holds enough pairs of.
  std::array<int, JointRegression::kMaxSolved> slots{};
  std::array<std::size_t, JointRegression::kMaxSolved> index{};
  std::array<std::array<double, JointRegression::kMaxTerms>, JointRegression::kMaxSolved>
      coefficients{};
  std::size_t solved = 0;
  if (joint) {
    for (int j = 0; j < gps.count && solved < slots.size(); ++j) {
      const auto jj = static_cast<std::size_t>(j);
      const int prn = gps.observations[jj].prn;
      if (!out[jj].rate_valid || !used[jj] || joint_->weight(prn) < config_.classifier.min_samples)
        continue;
      slots[solved] = prn;
      index[solved] = jj;
      ++solved;
    }
    if (!joint_->solve(std::span(slots.data(), solved), std::span(coefficients.data(), solved)))
      solved = 0;
  }
  int corrected = 0;
  for (int j = 0; j < gps.count; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    SnrObservation& r = out[jj];
    if (!r.rate_valid || !used[jj]) continue;
    if (config_.scaling == SnrScaling::fixed) {
      r.k_abs = config_.k_abs;
      r.correction_cycles = (r.elevation_rising ? 1.0 : -1.0) * r.rate / config_.k_abs / kTwoPi;
      ++corrected;
      continue;
    }
    const Satellite& sat = satellites_[static_cast<std::size_t>(gps.observations[jj].prn)];
    r.fit = sat.regression.fit();
    r.region = config_.classifier.classify(r.fit);
    r.k_slope = sat.raw_regression.fit().slope_deattenuated;
    r.k_abs = r.k_slope != 0.0 ? 1.0 / (kTwoPi * std::abs(r.k_slope)) : 0.0;
    const auto* hit =
        std::find(index.begin(), index.begin() + static_cast<std::ptrdiff_t>(solved), jj);
    const bool modelled = hit != index.begin() + static_cast<std::ptrdiff_t>(solved);
    if (modelled) {
      const auto& c = coefficients[static_cast<std::size_t>(hit - index.begin())];
      const auto t = terms(r);
      r.modelled = true;
      r.model_cycles = 0.0;
      for (int i = 0; i + 1 < joint_->terms(); ++i)
        r.model_cycles += c[static_cast<std::size_t>(i)] * t[static_cast<std::size_t>(i)];
      r.correction_slope = c[0];
    }
    if (r.region != SnrRegion::r1 && r.region != SnrRegion::r2) continue;
    if (joint) {
      if (!modelled) continue;
      r.correction_cycles = r.model_cycles;
    } else {
      // The raw pairs' slope, not the low-passed pairs': the latter, applied to the raw
      // derivative, over-corrects by the derivative's noise (1 to 2 points less reduction on
      // the three SNR scenarios).
      r.correction_slope = sat.predictor_regression.fit().slope;
      r.correction_cycles = r.correction_slope * r.rate;
    }
    if (r.region == SnrRegion::r2 && config_.compensate_offset) r.correction_cycles += r.fit.offset;
    ++corrected;
  }
  return corrected;
}

void SnrCompensator::learn(const GpsMeasurements& gps,
                           const std::array<double, kMaxTrackedSatellites>& residual_cycles,
                           const SnrLsGeometry& geometry,
                           std::array<SnrObservation, kMaxTrackedSatellites>& out) {
  if (!learns()) return;
  const bool joint = joint_.has_value();
  std::array<int, kMaxTrackedSatellites> slots{};
  std::array<std::size_t, kMaxTrackedSatellites> index{};
  std::array<std::array<double, JointRegression::kMaxTerms>, kMaxTrackedSatellites> rows_terms{};
  std::array<double, kMaxTrackedSatellites> raw{};
  std::size_t rows = 0;
  const SnrLsGeometry::Coupling coupling(geometry);
  for (int j = 0; j < gps.count; ++j) {
    const auto jj = static_cast<std::size_t>(j);
    SnrObservation& r = out[jj];
    r.residual_cycles = std::numeric_limits<double>::quiet_NaN();
    if (std::isnan(residual_cycles[jj])) continue;
    // Over the redundancy number 1 − (H N⁻¹ Hᵀ)_jj: the LS solution absorbs that share of a
    // satellite's own error, so that the residual alone would understate its multipath (by
    // about 1/n for n satellites). The per-satellite regressions learn from that.
    const double redundancy = 1.0 - coupling(jj, jj);
    if (!(redundancy > 0.2)) continue;
    // With the joint model, what the solution absorbed of the other satellites' modelled
    // multipath put back: r_j = (1 − C_jj) m_j − Σ_k≠j C_jk m_k + noise, so that this leaves
    // m_j with only the unmodelled part of the others' leaking in.
    double leaked = 0.0;
    for (int k = 0; k < gps.count; ++k) {
      const auto kk = static_cast<std::size_t>(k);
      if (k != j && !std::isnan(residual_cycles[kk]))
        leaked += coupling(jj, kk) * out[kk].model_cycles;
    }
    const double residual = (residual_cycles[jj] + leaked) / redundancy;
    r.residual_cycles = residual;
    if (!r.rate_valid) continue;
    Satellite& sat = satellites_[static_cast<std::size_t>(gps.observations[jj].prn)];
    // A non-finite pair would spoil the joint normal equations of every satellite until this
    // one's next pass: it is left out (and so are its per-satellite pairs).
    if (!std::isfinite(residual)) continue;
    if (joint) {
      const auto row = terms(r);
      if (!std::all_of(row.begin(), row.end(), [](double v) { return std::isfinite(v); })) continue;
      slots[rows] = gps.observations[jj].prn;
      index[rows] = jj;
      raw[rows] = residual_cycles[jj];
      rows_terms[rows] = row;
      ++rows;
    }
    sat.raw_regression.push(r.k_rate, residual, r.k_rate_noise_variance);
    // The correction's own slope, which the joint regression replaces.
    if (!joint) sat.predictor_regression.push(r.rate, residual);
    // The regions: with the joint regression, from the residual against its multipath
    // estimate (which has the derivative's lag taken out), from the first epoch it has one.
    if (joint && !r.modelled) continue;
    const double x = joint ? r.model_cycles : r.rate;
    const double t_s = sat.last_t_s;
    if (!sat.smoothed || config_.smoothing_s <= 0.0) {
      sat.smooth_x = x;
      sat.smooth_y = residual;
      sat.smoothed = true;
    } else {
      const double w = -std::expm1(-(t_s - sat.smooth_t_s) / config_.smoothing_s);
      sat.smooth_x += w * (x - sat.smooth_x);
      sat.smooth_y += w * (residual - sat.smooth_y);
    }
    sat.smooth_t_s = t_s;
    sat.regression.push(sat.smooth_x, sat.smooth_y);
  }
  if (rows > 0) {
    joint_->add(std::span(slots.data(), rows), std::span(rows_terms.data(), rows),
                std::span(raw.data(), rows), std::span(index.data(), rows), geometry);
  }
}

}  // namespace gpsatt
