// The SNR technique's regressions of the LS phase residuals on the derivative: per satellite,
// a rolling regression whose fit labels each span R1 (proportional), R2 (proportional plus an
// offset) or R3 (no relation); and the joint regression of all satellites' residuals at once,
// which models how the LS solution spreads each satellite's error over the others.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "estimators/enum_names.hpp"
#include "models/measurement_record.hpp"

namespace gpsatt {

// The LS line y = slope · x + offset over the last `capacity` pairs, by running sums over a
// ring buffer (recomputed from the buffer once per turn of the ring, so rounding never
// accumulates). Storage is reserved at construction.
struct RegressionFit {
  int samples = 0;
  double slope = 0.0;
  // The slope with the attenuation by the errors in x taken out, Sxy / (Sxx − Σ var(x_i)),
  // from the variances pushed with the pairs (0 where that leaves less than a fifth of Sxx).
  double slope_deattenuated = 0.0;
  double offset = 0.0;
  double correlation = 0.0;  // Pearson r of the pairs
};

class RollingRegression {
 public:
  explicit RollingRegression(std::size_t capacity);
  void reset();
  // A pair, with the variance of the error in x where it is known.
  void push(double x, double y, double x_variance = 0.0);
  RegressionFit fit() const;
  std::size_t size() const { return count_; }

 private:
  // Σx, Σy, Σx², Σxy, Σy² and Σvar(x) of the pairs in the window.
  struct Sums {
    double sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0, syy = 0.0, sv = 0.0;
    void add(const std::array<double, 3>& pair, double sign);
  };
  std::vector<std::array<double, 3>> pairs_;  // (x, y, var(x))
  std::size_t count_ = 0, next_ = 0, pushes_ = 0;
  Sums sums_;
};

// The span's region, from the fit over the window ending now.
enum class SnrRegion : std::uint8_t {
  none,  // not enough pairs yet (or no derivative): no compensation
  r1,    // proportional: |r| ≥ min_correlation and |offset| ≤ the threshold
  r2,    // proportional plus offset: |r| ≥ min_correlation, |offset| above the threshold
  r3     // no relation
};
inline constexpr std::array<EnumName<SnrRegion>, 4> kSnrRegionNames = {{{SnrRegion::none, "none"},
                                                                        {SnrRegion::r1, "R1"},
                                                                        {SnrRegion::r2, "R2"},
                                                                        {SnrRegion::r3, "R3"}}};
constexpr const char* to_string(SnrRegion region) { return name_of(kSnrRegionNames, region); }

struct SnrClassifier {
  double min_correlation = 0.4;
  double offset_threshold_cycles = 2.0 / 360.0;
  int min_samples = 60;
  SnrRegion classify(const RegressionFit& fit) const;
};

// The LS solution's geometry this epoch, for the joint regression: its residuals are P y with
// P = I − H N⁻¹ Hᵀ, H's row j = (h_j, 1) with the line-bias unknown, (h_j) without, N = HᵀH.
struct SnrLsGeometry {
  std::array<double, kMaxTrackedSatellites> h{};  // ∂(predicted phase)/∂θ, cycles per rad
  bool with_bias = false;
  double n00 = 0.0, n01 = 0.0, n11 = 1.0;
  // (H N⁻¹ Hᵀ)_ik: the share of observation k's error that the solution puts into residual i.
  double coupling(std::size_t i, std::size_t k) const { return Coupling(*this)(i, k); }
  // The same with N⁻¹ formed once, for many pairs.
  struct Coupling {
    const std::array<double, kMaxTrackedSatellites>* h;
    double hh, h1, c;  // (H N⁻¹ Hᵀ)_ik = hh h_i h_k + h1 (h_i + h_k) + c
    explicit Coupling(const SnrLsGeometry& g) : h(&g.h) {
      if (!g.with_bias) {
        hh = 1.0 / g.n00;
        h1 = c = 0.0;
        return;
      }
      const double det = g.n00 * g.n11 - g.n01 * g.n01;
      hh = g.n11 / det;
      h1 = -g.n01 / det;
      c = g.n00 / det;
    }
    double operator()(std::size_t i, std::size_t k) const {
      const double hi = (*h)[i], hk = (*h)[k];
      return hh * hi * hk + h1 * (hi + hk) + c;
    }
  };
};

// The regression of all satellites' LS residuals at once on their derivatives, with the
// solution's projection in the model: r_t = P_t (X_t c + n_t), X_t's row for satellite j
// holding its terms (the rate, the rate's rate where `terms` is 3, and 1 for its offset) in
// j's own columns. Each satellite's multipath leaks into the others' residuals through the
// attitude it pulls (P's off-diagonal), which a per-satellite regression takes for noise in
// its target: slowly varying, so not averaged out over a window (3.8 deg rms on the
// single-reflector scenario, against 9.3 deg of multipath). The normal equations are summed
// with exponential forgetting (memory `memory` calls of add(), the epochs that have pairs)
// over every satellite's columns; a new pass clears its own. Storage is reserved at
// construction.
class JointRegression {
 public:
  static constexpr int kSlots = 33;  // by PRN
  static constexpr int kMaxTerms = 3;
  static constexpr int kMaxSolved = kMaxTrackedSatellites;  // satellites in one solve
  JointRegression(int terms, double memory);
  int terms() const { return terms_; }
  void clear(int slot);
  // One epoch's rows: the satellites (slots), their terms (`terms()` of them, the last 1 for
  // the offset) and their raw LS residuals, with the solution's geometry at the observations'
  // indices `index`.
  void add(std::span<const int> slots, std::span<const std::array<double, kMaxTerms>> terms,
           std::span<const double> residuals, std::span<const std::size_t> index,
           const SnrLsGeometry& geometry);
  // Effective pairs of a satellite (the forgetting's weights summed).
  double weight(int slot) const { return weight_[static_cast<std::size_t>(slot)] / scale_; }
  // The coefficients of the given satellites from their joint normal equations (false when
  // singular); coefficients[i] for slots[i].
  bool solve(std::span<const int> slots,
             std::span<std::array<double, kMaxTerms>> coefficients) const;

 private:
  int terms_;
  double forget_;
  double scale_ = 1.0;  // the entries are stored times scale_ (grows as λ^−t), renormalised
  Eigen::MatrixXd normal_;
  Eigen::VectorXd right_;
  std::array<double, kSlots> weight_{};
  void renormalise();
};

}  // namespace gpsatt
