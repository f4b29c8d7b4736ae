#include "estimators/snr_regression.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gpsatt {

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

SnrRegion SnrClassifier::classify(const RegressionFit& fit) const {
  if (fit.samples < min_samples) return SnrRegion::none;
  if (std::abs(fit.correlation) < min_correlation) return SnrRegion::r3;
  return std::abs(fit.offset) > offset_threshold_cycles ? SnrRegion::r2 : SnrRegion::r1;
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

}  // namespace gpsatt
