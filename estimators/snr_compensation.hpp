// The SNR technique's building blocks (issue 6, in progress): the differential amplitude of
// the two antennas from their C/N0, its time derivative by least-squares line fits, and the
// paper's fixed scaling from that derivative to a differential-phase error estimate.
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

}  // namespace gpsatt
