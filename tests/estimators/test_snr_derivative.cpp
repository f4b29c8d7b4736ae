// The SNR technique's derivative on a synthetic two-ray signal, against the closed form:
// Δψ = −(dΔA/dt) / (A β̇) to first order in the reflection's amplitude α.
#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <vector>

#include "estimators/snr_derivative.hpp"
#include "estimators/snr_regression.hpp"

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// One dominant reflection, relative amplitude α, phase β(t) = β0 + β̇ t at the middle of the
// baseline and β ± Δ/2 at the antennas; direct signal at 45 dB-Hz. No noise, no resolution.
struct TwoRay {
  double alpha = 0.05, beta_rate = -kTwoPi / 2000.0, split = 1.0, beta0 = 0.3;
  double direct_dbhz = 45.0;
  std::complex<double> z(double t, double side) const {
    return 1.0 + std::polar(alpha, beta0 + beta_rate * t + side * 0.5 * split);
  }
  double phase_error(double t) const { return std::arg(z(t, 1.0)) - std::arg(z(t, -1.0)); }
  double cn0(double t, double side) const {
    return direct_dbhz + 20.0 * std::log10(std::abs(z(t, side)));
  }
};

// The LS line over ±T scales a sinusoid's derivative by 3(sin x − x cos x)/x³, x = ωT.
double window_factor(double omega, double half_window) {
  const double x = omega * half_window;
  return 3.0 * (std::sin(x) - x * std::cos(x)) / (x * x * x);
}

}  // namespace

TEST_CASE("the differential amplitude's derivative, scaled, gives the differential phase error") {
  // Rising elevation (β̇ < 0 for a reflector below the antennas): Δψ̂ = +(dΔA/dt)/|k| with
  // |k| = A |β̇|. Second-order terms in α bound the error by 2α² (rad), and the ±100 s window
  // scales the first-order term by its factor (0.9901 here), which the check applies.
  const TwoRay ray;
  const double a = gpsatt::amplitude_from_cn0(ray.direct_dbhz);
  const double k_abs = a * std::abs(ray.beta_rate);
  const double factor = window_factor(std::abs(ray.beta_rate), 100.0);
  REQUIRE(std::abs(factor - 0.99015) < 1e-4);
  std::vector<double> t, da;
  for (int n = 0; n <= 20000; ++n) {
    t.push_back(n);
    da.push_back(gpsatt::differential_amplitude(ray.cn0(n, 1.0), ray.cn0(n, -1.0)));
  }
  const double allowed = 2.0 * ray.alpha * ray.alpha;
  double worst = 0.0, largest = 0.0;
  int checked = 0;
  for (std::size_t i = 0; i < t.size(); i += 37) {
    const double slope = gpsatt::centred_slope(t, da, i, 100.0);
    if (std::isnan(slope)) continue;
    ++checked;
    const double estimate = gpsatt::snr_phase_error_rad(slope, k_abs, true);
    const double truth = ray.phase_error(t[i]);
    largest = std::max(largest, std::abs(truth));
    worst = std::max(worst, std::abs(estimate - factor * truth));
  }
  CHECK(checked > 500);
  CHECK(largest > 0.04);  // 2α sin(Δ/2) = 0.048 rad: the signal is there
  CHECK(worst < allowed);
  // The window must not run past the series' ends.
  CHECK(std::isnan(gpsatt::centred_slope(t, da, 50, 100.0)));
  // Falling elevation: the sign turns.
  CHECK(gpsatt::snr_phase_error_rad(2.0, 4.0, false) == -0.5);
}

TEST_CASE("the causal slope gives the same estimate, late by half its window") {
  // A 201-sample window at 1 Hz: the slope at t is the centred one at t − 100 s, exactly (the
  // same samples), so the estimate there matches the closed form as above.
  const TwoRay ray;
  const double a = gpsatt::amplitude_from_cn0(ray.direct_dbhz);
  const double k_abs = a * std::abs(ray.beta_rate);
  const double factor = window_factor(std::abs(ray.beta_rate), 100.0);
  gpsatt::CausalSlope slope(201, 1.0);
  CHECK(slope.lag_s() == 100.0);
  std::vector<double> t, da;
  double worst = 0.0, against_centred = 0.0;
  for (int n = 0; n <= 6000; ++n) {
    t.push_back(n);
    da.push_back(gpsatt::differential_amplitude(ray.cn0(n, 1.0), ray.cn0(n, -1.0)));
    if (!slope.push(da.back())) {
      CHECK(std::isnan(slope.slope()));
      continue;
    }
    const double estimate = gpsatt::snr_phase_error_rad(slope.slope(), k_abs, true);
    worst = std::max(worst, std::abs(estimate - factor * ray.phase_error(n - 100.0)));
    const double centred = gpsatt::centred_slope(t, da, static_cast<std::size_t>(n - 100), 100.0);
    if (!std::isnan(centred)) {
      against_centred = std::max(against_centred, std::abs(slope.slope() - centred));
    }
  }
  CHECK(worst < 2.0 * ray.alpha * ray.alpha);
  CHECK(against_centred < 1e-9 * a * std::abs(ray.beta_rate));
  CHECK_THROWS(gpsatt::CausalSlope(2, 1.0));
}

TEST_CASE("the Kalman differentiator follows a quadratic without lag") {
  // The constant-acceleration model holds a quadratic exactly: once its broad priors have
  // gone, the rate is the quadratic's derivative however small the jerk density (the
  // closed form 2 c t + b), to the rounding of a few thousand updates.
  gpsatt::KalmanDifferentiator k(1e-12);
  const double a = 3.0, b = -0.4, c = 2e-4;
  double worst = 0.0;
  for (int n = 0; n <= 4000; ++n) {
    const double t = n;
    k.update(t, a + b * t + c * t * t, 25.0);
    if (n >= 1000) worst = std::max(worst, std::abs(k.rate() - (b + 2.0 * c * t)));
  }
  CHECK(worst < 1e-6);
  CHECK(k.samples() == 4001);
  CHECK(k.rate_variance() > 0.0);
  // Order 3 (white snap) holds a cubic likewise: the rate is 3 d t² + 2 c t + b.
  gpsatt::KalmanDifferentiator cubic(1e-16, 3);
  const double d = -3e-8;
  worst = 0.0;
  for (int n = 0; n <= 4000; ++n) {
    const double t = n;
    cubic.update(t, a + b * t + c * t * t + d * t * t * t, 25.0);
    if (n >= 2000)
      worst = std::max(worst, std::abs(cubic.rate() - (b + 2.0 * c * t + 3.0 * d * t * t)));
  }
  CHECK(worst < 1e-5);
  CHECK_THROWS(gpsatt::KalmanDifferentiator(1e-6, 4));
}

TEST_CASE("the Kalman differentiator's rate of a noisy fringe, against the line fit's lag") {
  // A fringe of period 900 s and amplitude 40 (√Hz) in white noise of σ 6 (r = 36), the
  // single-reflector scenario's sizes. With q = 2e-8 the bandwidth (q/r)^(1/6) is 0.017 rad/s,
  // 2.4 times the fringe's 0.007, so the relative lag error is about 2.4⁻³ ≈ 7 % and the noise
  // about 20 % of the rate's amplitude: the rms error must stay below 30 % of the rate's rms.
  // The one-sided 201-sample line fit, read as the rate now, lags 100 s (40 deg of the fringe)
  // and errs by 2 sin(20 deg) ≈ 68 %. Measured (seed 11): 0.22 and 0.67.
  const double omega = kTwoPi / 900.0, amplitude = 40.0;
  gpsatt::KalmanDifferentiator kalman(2e-8);
  gpsatt::CausalSlope window(201, 1.0);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, 6.0);
  double e_kalman = 0.0, e_window = 0.0, signal = 0.0;
  for (int n = 0; n < 20000; ++n) {
    const double t = n;
    const double y = amplitude * std::sin(omega * t) + noise(rng);
    kalman.update(t, y, 36.0);
    const bool full = window.push(y);
    if (n < 2000 || !full) continue;
    const double rate = amplitude * omega * std::cos(omega * t);
    e_kalman += std::pow(kalman.rate() - rate, 2);
    e_window += std::pow(window.slope() - rate, 2);
    signal += rate * rate;
  }
  const double kalman_relative = std::sqrt(e_kalman / signal);
  const double window_relative = std::sqrt(e_window / signal);
  INFO("Kalman " << kalman_relative << ", window " << window_relative);
  CHECK(kalman_relative < 0.3);
  CHECK(window_relative > 0.6);
  CHECK(window_relative < 0.8);
}

TEST_CASE("k from the wider differentiator with its noise taken out matches A ω_mp") {
  // The two-ray signal of the single-reflector scenario's sizes: α 0.2, a fringe of 900 s,
  // 45 dB-Hz, C/N0 noise 0.3 dB and 0.25 dB resolution. Regressing the phase error on the
  // narrow differentiator's rate (q = 2e-8) overstates k = A |ω_mp| by 17 % (measured: its
  // lag at the fringe shrinks the slope, and its noise attenuates it); the wider one
  // (q = 2e-5) lags less, and Sxy / (Sxx − Σ N) takes its noise out, with N its noise-only
  // covariance: within 10 % (measured 0.93).
  const double omega = -kTwoPi / 900.0, alpha = 0.2, split = 1.5;
  const double a = gpsatt::amplitude_from_cn0(45.0);
  const double kp = std::log(10.0) / 20.0, sigma_db2 = 0.09 + 0.0625 / 12.0;
  gpsatt::KalmanDifferentiator narrow(2e-8), wide(2e-5);
  gpsatt::RollingRegression r_narrow(10000), r_wide(10000);
  std::mt19937_64 rng(1);
  std::normal_distribution<double> noise(0.0, 0.3);
  for (int i = 0; i < 12000; ++i) {
    const auto z1 = 1.0 + std::polar(alpha, omega * i + split / 2);
    const auto z2 = 1.0 + std::polar(alpha, omega * i - split / 2);
    const double c1 =
        std::nearbyint((45.0 + 20.0 * std::log10(std::abs(z1)) + noise(rng)) / 0.25) * 0.25;
    const double c2 =
        std::nearbyint((45.0 + 20.0 * std::log10(std::abs(z2)) + noise(rng)) / 0.25) * 0.25;
    const double a1 = gpsatt::amplitude_from_cn0(c1), a2 = gpsatt::amplitude_from_cn0(c2);
    const double variance = (a1 * a1 + a2 * a2) * kp * kp * sigma_db2;
    narrow.update(i, a1 - a2, variance);
    wide.update(i, a1 - a2, variance);
    if (i < 2000) continue;
    const double phase = std::arg(z1) - std::arg(z2);
    r_narrow.push(narrow.rate(), phase, narrow.rate_noise_variance());
    r_wide.push(wide.rate(), phase, wide.rate_noise_variance());
  }
  const double k_true = -a * omega;  // dΔA/dt = −A ω Δψ
  const double narrow_ratio = 1.0 / r_narrow.fit().slope / k_true;
  const double wide_ratio = 1.0 / r_wide.fit().slope_deattenuated / k_true;
  INFO("narrow " << narrow_ratio << ", wide deattenuated " << wide_ratio);
  CHECK(narrow_ratio > 1.1);
  CHECK(std::abs(wide_ratio - 1.0) < 0.1);
}
