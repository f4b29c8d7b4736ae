// The SNR technique: the differential amplitude of the two antennas from their C/N0, its time
// derivative (the paper's non-causal line fit, a causal line fit and a Kalman differentiator),
// the paper's fixed scaling from that derivative to a differential-phase error estimate, and
// the automatic algorithm the paper left as future work: per satellite, a rolling regression
// of the LS phase residual on the derivative that labels each span R1 (proportional), R2
// (proportional plus an offset) or R3 (no relation), and compensates in R1 and R2 only, the
// correction's slopes from a joint regression of all satellites' residuals that models how
// the LS solution spreads each satellite's error over the others.
//
// Why it works, for one dominant reflection of relative amplitude α whose phase at the two
// antennas is β ± Δ/2: to first order in α the differential phase error is
//   Δψ = α (sin β₁ − sin β₂) = 2α sin(Δ/2) cos β,
// and the differential amplitude (direct amplitude A) is
//   ΔA = A α (cos β₁ − cos β₂) = −2Aα sin(Δ/2) sin β,
// so dΔA/dt = −A β̇ Δψ: the phase error is the amplitude's derivative over k = −A β̇, where
// β̇ = ω_mp is the reflection's fringe rate. Its sign follows the sign of β̇, which for a
// reflector below the antennas follows the satellite's elevation rate: the paper's ±1600,
// + while the elevation rises and − while it falls.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "estimators/enum_names.hpp"
#include "models/measurement_record.hpp"

namespace gpsatt {

// Signal amplitude in √Hz from C/N0 in dB-Hz: √(10^(C/N0 / 10)).
double amplitude_from_cn0(double cn0_dbhz);

// The differential amplitude A₁ − A₂ of the two antennas, √Hz.
inline double differential_amplitude(double cn0_antenna1_dbhz, double cn0_antenna2_dbhz) {
  return amplitude_from_cn0(cn0_antenna1_dbhz) - amplitude_from_cn0(cn0_antenna2_dbhz);
}

// The slope of the least-squares line through (t_i, y_i) for the samples with
// |t_i − t_centre| ≤ half_window_s (the paper's non-causal fit, [t − 100 s, t + 100 s]), at
// index `centre` of the arrays; NaN with fewer than 3 samples in the window or when the
// window reaches past either end of the arrays (an edge would bias it).
double centred_slope(std::span<const double> t_s, std::span<const double> y, std::size_t centre,
                     double half_window_s);

// The causal estimator for real time: the LS slope over the last `window` samples at a uniform
// interval, over a ring buffer (no allocation; recomputed each call, so nothing drifts). It is the
// slope at the window's middle, so it lags by (window − 1)/2 samples: for a derivative varying at
// angular frequency ω, the LS line over ±T also scales it by 3(sin x − x cos x)/x³, x = ωT
// (0.99 for a 2000 s period and T = 100 s).
class CausalSlope {
 public:
  static constexpr std::size_t kMaxWindow = 1024;
  CausalSlope(std::size_t window, double interval_s);

  void reset();
  // Adds the next sample (interval_s after the last); returns true when the window is full.
  bool push(double y);
  double slope() const;  // per second; valid once push() returned true
  double lag_s() const { return 0.5 * static_cast<double>(window_ - 1) * interval_s_; }

 private:
  std::size_t window_;
  double interval_s_;
  std::array<double, kMaxWindow> values_{};
  std::size_t count_ = 0;  // samples in the window
  std::size_t next_ = 0;   // ring index of the next sample
};

// The paper's fixed scaling: Δψ̂ = sign · (dΔA/dt) / |k|, the sign + while the elevation rises
// and − while it falls (radians of phase, for the derivative in √Hz per second).
inline double snr_phase_error_rad(double amplitude_rate, double k_abs, bool elevation_rising) {
  return (elevation_rising ? 1.0 : -1.0) * amplitude_rate / k_abs;
}

// The causal derivative with little lag: a Kalman filter on ΔA with a polynomial model of
// order m (2: constant acceleration, state (ΔA, ΔȦ, ΔÄ) driven by white jerk; 3: constant
// jerk, driven by white snap) of spectral density q. It tracks a polynomial of order m
// without lag, and a fringe of angular frequency ω well below its bandwidth
// ω_b ≈ (q / r)^(1/(2m+2)) (r the sample variance times the interval) with a relative error of
// the order of (ω / ω_b)^(m+1), against the one-sided line fit's lag of half its window. (The
// higher order allows a lower bandwidth for the same lag error; on the single-reflector
// scenario it did not help, see the README.) Any interval between samples (a gap of a few
// epochs is propagated across); fixed-size, no allocation.
class KalmanDifferentiator {
 public:
  explicit KalmanDifferentiator(double psd = 1e-6, int order = 2);
  void reset() { samples_ = 0; }
  // A sample of variance `variance` at time t_s (after the previous one).
  void update(double t_s, double y, double variance);
  int samples() const { return samples_; }
  double value() const { return x_(0); }
  double rate() const { return x_(1); }
  double acceleration() const { return x_(2); }
  double rate_variance() const { return p_(1, 1); }
  // The part of the rate's error that the measurement noise causes, with the gains actually
  // used: N = (I − K H) F N Fᵀ (I − K H)ᵀ + K r Kᵀ, the filter's covariance without the
  // process noise. It is what a regression on the rate is attenuated by (errors in x bias
  // its slope towards 0 by var(x) / (var(x) + N)), without the model's share.
  double rate_noise_variance() const { return n_(1, 1); }

 private:
  double q_;
  int states_;  // m + 1
  int samples_ = 0;
  double t_s_ = 0.0;
  Eigen::Vector4d x_ = Eigen::Vector4d::Zero();
  Eigen::Matrix4d p_ = Eigen::Matrix4d::Zero();
  Eigen::Matrix4d n_ = Eigen::Matrix4d::Zero();
  template <int N>
  void step(double y, double variance);
  double dt_ = -1.0;  // the interval f_ and q_matrix_ are for
  Eigen::Matrix4d f_ = Eigen::Matrix4d::Zero();
  Eigen::Matrix4d q_matrix_ = Eigen::Matrix4d::Zero();
};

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

enum class SnrDerivative { kalman, window };
inline constexpr std::array<EnumName<SnrDerivative>, 2> kSnrDerivativeNames = {
    {{SnrDerivative::kalman, "kalman"}, {SnrDerivative::window, "window"}}};
enum class SnrScaling { automatic, fixed };
inline constexpr std::array<EnumName<SnrScaling>, 2> kSnrScalingNames = {
    {{SnrScaling::automatic, "automatic"}, {SnrScaling::fixed, "fixed"}}};
enum class SnrRegression { joint, per_satellite };
inline constexpr std::array<EnumName<SnrRegression>, 2> kSnrRegressionNames = {
    {{SnrRegression::joint, "joint"}, {SnrRegression::per_satellite, "per_satellite"}}};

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

struct SnrConfig {
  bool enabled = false;
  SnrScaling scaling = SnrScaling::automatic;
  SnrDerivative derivative = SnrDerivative::kalman;
  // The derivative: the Kalman differentiator's order and driving density ((√Hz)² s⁻⁵ for
  // order 2, white jerk; (√Hz)² s⁻⁷ for order 3, white snap), or the causal line fit's window
  // (samples at interval_s; lag (window − 1)/2 samples).
  int kalman_order = 2;
  double jerk_psd = 2e-8;
  // A second, wider differentiator for the estimate of k alone: less lag, so the slope is not
  // shrunk by the filter's response at the fringe's frequency, and its larger noise is taken
  // out of the regression exactly (rate_noise_variance).
  double k_jerk_psd = 2e-5;
  int window_samples = 61;
  double interval_s = 1.0;
  // Samples of a pass before its derivative is used (the filter settling).
  int settle_samples = 20;
  // The C/N0 noise and resolution the software assumes (the receiver's data sheet): the
  // differentiator's measurement noise, σ² = (A₁² + A₂²)(ln 10 / 20)² (σ_dB² + res²/12).
  double cn0_noise_db = 0.3;
  double cn0_resolution_db = 0.25;
  // Fixed scaling (the paper's): Δψ̂ = ±(dΔA/dt) / k_abs, + while the elevation rises.
  double k_abs = 1.0;  // √Hz s⁻¹ per rad
  // Automatic: the rolling regression of the residual on the derivative, per satellite.
  int regression_samples = 900;
  // The derivative and the residual are low-passed alike before the regression, by a
  // first-order filter of this time constant (0: none): y = a x + c holds between the filtered
  // series as between the raw ones, with less of the residual's white noise (the receiver's,
  // several degrees), so that the correlation measures the relation rather than the noise.
  // The correction uses this epoch's raw derivative, times the slope of a third regression of
  // the raw residuals on the raw derivative: the LS predictor from the noisy derivative.
  double smoothing_s = 30.0;
  SnrClassifier classifier;
  // Which regression gives the correction: `joint`, all satellites' raw residuals at once with
  // the LS projection modelled (JointRegression; 61 % of the multipath removed on the
  // single-reflector scenario against 52 %), or `per_satellite`, each satellite's residual
  // (over its redundancy number) on its raw derivative over the window. With `joint`, the
  // per-satellite regressions (the regions, k) learn from residuals with the modelled leak of
  // the other satellites put back, and the regions' regressor is the joint estimate.
  SnrRegression regression = SnrRegression::joint;
  // The joint regression's memory: the time constant of its exponential forgetting, epochs.
  double joint_memory_samples = 300.0;
  // The joint regression also on the derivative's own rate (the differentiator's third state):
  // the causal derivative lags the fringe, and x(t − τ) ≈ x − τ ẋ, so that the regression
  // learns the lead it needs (Kalman derivative only).
  bool lead = true;
  // In R2, subtract the fitted offset too. Off by default: the offset of a residual carries
  // the LS attitude's own slow error (−h_j δθ, over the redundancy number), and subtracting it
  // lowered each satellite's multipath a little further but made the attitude worse
  // (measured on the three SNR scenarios; README).
  bool compensate_offset = false;
};

// What the software knows of one observation's SNR pipeline this epoch.
struct SnrObservation {
  double differential_amplitude = 0.0;  // √Hz
  bool rate_valid = false;
  double rate = 0.0;          // dΔA/dt, √Hz/s
  double acceleration = 0.0;  // d²ΔA/dt², √Hz/s² (the Kalman differentiator's)
  // The wider differentiator's rate and its error's variance from the C/N0 noise (for k).
  double k_rate = 0.0;
  double k_rate_noise_variance = 0.0;
  SnrRegion region = SnrRegion::none;
  // The window's fit on the low-passed pairs (automatic scaling): the region and R2's offset.
  RegressionFit fit;
  // The correction's slope on the derivative (cycles per √Hz/s): the joint regression's, or
  // (per_satellite) that of the raw residuals on the raw derivative, the least-squares
  // predictor from the noisy derivative, its attenuation included.
  double correction_slope = 0.0;
  // The joint regression's multipath estimate from this epoch's derivative, whatever the
  // region (0: none): what the LS solution absorbed of it is put back into the residuals that
  // the per-satellite regressions learn from (learn()).
  double model_cycles = 0.0;
  bool modelled = false;  // the joint regression held enough pairs of it to give one
  // k from the raw pairs with the derivative's noise taken out (slope_deattenuated): |k| =
  // 1 / (2π |slope|), √Hz s⁻¹ per rad (0: none), and the signed slope it comes from.
  double k_abs = 0.0;
  double k_slope = 0.0;
  double correction_cycles = 0.0;  // subtracted from the phase (0: none)
  // The residual the regression learned from this epoch (NaN: none), cycles.
  double residual_cycles = std::numeric_limits<double>::quiet_NaN();
  bool elevation_rising = false;
};

// The per-satellite pipeline in the receiver software, by PRN. Each epoch: observe() on every
// observation (the derivative needs every sample); correct() on those the LS solution uses,
// from each satellite's regression over the pairs before this epoch; then learn() with this
// epoch's residuals (NaN: none), which the next epochs' corrections use.
class SnrCompensator {
 public:
  explicit SnrCompensator(const SnrConfig& config);
  void observe(double t_s, const GpsMeasurements& gps,
               std::array<SnrObservation, kMaxTrackedSatellites>& out);
  // Region, fit and correction per used observation; returns the number corrected.
  int correct(const GpsMeasurements& gps, const std::array<bool, kMaxTrackedSatellites>& used,
              std::array<SnrObservation, kMaxTrackedSatellites>& out) const;
  // The LS residuals (raw: NaN where none) and the solution's geometry; the residual the
  // per-satellite regressions learn from (over its redundancy number, with the joint
  // regression's modelled leak put back) goes into out[j].residual_cycles (NaN: none).
  void learn(const GpsMeasurements& gps,
             const std::array<double, kMaxTrackedSatellites>& residual_cycles,
             const SnrLsGeometry& geometry, std::array<SnrObservation, kMaxTrackedSatellites>& out);
  // Whether learn() has anything to learn (the automatic scaling's regressions).
  bool learns() const { return config_.scaling == SnrScaling::automatic; }

 private:
  struct Satellite {
    explicit Satellite(const SnrConfig& c)
        : kalman(c.jerk_psd, c.kalman_order),
          kalman_k(c.k_jerk_psd, c.kalman_order),
          window(static_cast<std::size_t>(c.window_samples), c.interval_s),
          regression(static_cast<std::size_t>(c.regression_samples)),
          raw_regression(static_cast<std::size_t>(c.regression_samples)),
          predictor_regression(static_cast<std::size_t>(c.regression_samples)) {}
    std::uint32_t pass = 0;
    bool tracking = false;
    int samples = 0;
    double last_t_s = 0.0;
    double last_elevation = 0.0;
    bool rising = false;
    bool smoothed = false;  // the filtered pair below holds a value
    double smooth_x = 0.0, smooth_y = 0.0, smooth_t_s = 0.0;
    KalmanDifferentiator kalman;
    KalmanDifferentiator kalman_k;  // the wider one, for k
    CausalSlope window;
    RollingRegression regression;            // low-passed pairs: the regions
    RollingRegression raw_regression;        // raw pairs of the wider derivative: k
    RollingRegression predictor_regression;  // raw pairs of this derivative: the correction
  };
  // The joint regression's terms for an observation (the last, 1, for its offset).
  std::array<double, JointRegression::kMaxTerms> terms(const SnrObservation& r) const;
  SnrConfig config_;
  std::vector<Satellite> satellites_;     // by PRN
  std::optional<JointRegression> joint_;  // automatic scaling with regression: joint only
};

}  // namespace gpsatt
