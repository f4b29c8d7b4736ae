// Identification against generated first-order streams with known parameters.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "estimators/identification.hpp"

namespace {

std::vector<double> first_order(double a, double b, int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> e(0.0, 1.0);
  std::vector<double> x(static_cast<std::size_t>(n));
  x[0] = b / std::sqrt(1 - a * a) * e(rng);
  for (int k = 1; k < n; ++k)
    x[static_cast<std::size_t>(k)] = a * x[static_cast<std::size_t>(k - 1)] + b * e(rng);
  return x;
}

constexpr double kDeg = std::numbers::pi / 180.0;

}  // namespace

TEST_CASE("the first-order PSD integrates to the variance (Parseval)") {
  // ∫₀^{1/2T} S df = σ² = b² / (1 − a²); midpoint rule on 200,000 bins.
  const double a = 0.98, b = 0.044 * kDeg, T = 1.0;
  const int n = 200000;
  double integral = 0.0;
  for (int k = 0; k < n; ++k)
    integral += gpsatt::first_order_psd(a, b, (k + 0.5) / (2.0 * T * n), T) / (2.0 * T * n);
  CHECK(integral == Approx(b * b / (1 - a * a)).epsilon(1e-6));
}

TEST_CASE("24 h at 1 s of a first-order stream: the fits recover a_mp and b_mp within 2 %") {
  // The paper's generator: a = 0.98, b = 0.044 deg.
  const double a = 0.98, b = 0.044 * kDeg;
  const auto x = first_order(a, b, 86400, 11);
  const auto psd = gpsatt::welch_psd(x, 1.0, 4096);
  CHECK(psd.segments == 41);
  const auto fit = gpsatt::fit_first_order_psd(psd, 1.0);
  INFO("PSD fit a " << fit.a << ", b " << fit.b / kDeg << " deg");
  CHECK(std::abs(fit.a / a - 1.0) < 0.02);
  CHECK(std::abs(fit.b / b - 1.0) < 0.02);
  // The fit's pole is also close in the sense that matters, 1 − a (the bandwidth).
  CHECK(std::abs((1 - fit.a) / (1 - a) - 1.0) < 0.15);
  const auto ar1 = gpsatt::fit_ar1(x);
  INFO("AR(1) fit a " << ar1.a << ", b " << ar1.b / kDeg << " deg");
  CHECK(std::abs(ar1.a / a - 1.0) < 0.02);
  CHECK(std::abs(ar1.b / b - 1.0) < 0.02);
}

TEST_CASE("rescaling the frequency by 14 keeps σ and takes a to a^14") {
  gpsatt::FirstOrderFit f{0.998, 0.0, 0.0};
  f.b = 0.01 * std::sqrt(1 - f.a * f.a);
  f.sigma = 0.01;
  const auto leo = gpsatt::rescale_frequency(f, 14.0);
  CHECK(leo.a == Approx(std::pow(0.998, 14)));
  CHECK(leo.b / std::sqrt(1 - leo.a * leo.a) == Approx(0.01));
}

TEST_CASE("stationary data spread little between segments, a changed process much") {
  auto x = first_order(0.98, 0.044 * kDeg, 86400, 3);
  const auto steady = gpsatt::stationarity(x, 1.0, 21600, 2048);
  CHECK(steady.segments.size() == 4);
  // Four segments of ten Welch averages each: octave bands hold many bins; a few dB at most.
  CHECK(steady.max_band_spread_db < 4.0);
  for (std::size_t k = 43200; k < x.size(); ++k) x[k] *= 3.0;  // the second half 9.5 dB up
  CHECK(gpsatt::stationarity(x, 1.0, 21600, 2048).max_band_spread_db > 8.0);
}

TEST_CASE("coloured plus white: the fit with a white floor recovers the split") {
  // The statistical raw attitude's split: a = 0.98, b = 0.0345 deg, white 0.10 deg, 24 h.
  // The coloured part has about 870 independent samples (n (1 − a) / (1 + a)): b to ~3 %, so
  // 6 % allowed; a to 0.2 %; the white floor, averaged over 43,000 bins, to 2 %.
  auto x = first_order(0.98, 0.0345 * kDeg, 86400, 5);
  std::mt19937_64 rng(6);
  std::normal_distribution<double> e(0.0, 0.10 * kDeg);
  for (double& v : x) v += e(rng);
  const auto fit = gpsatt::fit_first_order_plus_white_psd(gpsatt::welch_psd(x, 1.0, 4096), 1.0);
  INFO("a " << fit.coloured.a << ", b " << fit.coloured.b / kDeg << " deg, white "
            << fit.white_std / kDeg << " deg");
  CHECK(std::abs(fit.coloured.a - 0.98) < 0.002);
  CHECK(std::abs(fit.coloured.b / (0.0345 * kDeg) - 1.0) < 0.06);
  CHECK(std::abs(fit.white_std / (0.10 * kDeg) - 1.0) < 0.02);
}
