// The SNR technique's building blocks on a synthetic two-ray signal, against the closed form:
// Δψ = −(dΔA/dt) / (A β̇) to first order in the reflection's amplitude α.
#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "estimators/snr_compensation.hpp"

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
