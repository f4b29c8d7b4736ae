// The SNR technique's derivative: the differential amplitude of the two antennas from their
// C/N0, its time derivative (the paper's non-causal line fit, a causal line fit and a Kalman
// differentiator), and the paper's fixed scaling from that derivative to a differential-phase
// error estimate.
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
#include <span>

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
// scenario it did not help, see results/studies.md.) Any interval between samples (a gap of a few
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

}  // namespace gpsatt
