// Identification against generated first-order streams with known parameters.
#include <Eigen/Dense>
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
  // "a within 2 %" lets 1 − a, the bandwidth, range from 0.0004 to 0.04; the lag-one estimate
  // of a has sd √((1 − a²)/n) = 6.8e-4 here, 3.4 % of 1 − a: within 15 % is 4.4 sd.
  CHECK(std::abs((1 - ar1.a) / (1 - a) - 1.0) < 0.15);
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
  CHECK(std::abs((1 - fit.coloured.a) / 0.02 - 1.0) < 0.10);  // 1 − a, the bandwidth, to 10 %
  CHECK(std::abs(fit.coloured.b / (0.0345 * kDeg) - 1.0) < 0.06);
  CHECK(std::abs(fit.white_std / (0.10 * kDeg) - 1.0) < 0.02);
}

TEST_CASE("coloured plus white: the three estimators of the split, and the model chosen") {
  // The statistical raw attitude's split (a 0.98, b 0.0345 deg, white 0.10 deg), 24 h at 1 s.
  // Bands from the scatter of 20 seeds × 24 h of that source measured with these estimators
  // (sd of 1 − a: 3.7–4.4 %, of b: 0.8–0.9 %, of white: 0.4 %): 1 − a within 15 %, b within
  // 4 % and white within 2 % are each about 4σ.
  auto x = first_order(0.98, 0.0345 * kDeg, 86400, 5);
  std::mt19937_64 rng(6);
  std::normal_distribution<double> e(0.0, 0.10 * kDeg);
  for (double& v : x) v += e(rng);
  for (const auto estimator :
       {gpsatt::GeneratorEstimator::ml, gpsatt::GeneratorEstimator::psd_relative,
        gpsatt::GeneratorEstimator::psd_log}) {
    const auto id = gpsatt::identify_generator(x, 1.0, 4096, estimator);
    INFO("estimator " << static_cast<int>(estimator) << ": a " << id.top.coloured.a << ", b "
                      << id.top.coloured.b / kDeg << " deg, white " << id.top.white_std / kDeg
                      << " deg, BIC difference " << id.bic_difference);
    // A white floor of 0.10 deg beside 0.17 deg of coloured noise is overwhelming evidence.
    CHECK(id.white);
    CHECK(id.bic_difference > 1000.0);
    CHECK(std::abs((1 - id.top.coloured.a) / 0.02 - 1.0) < 0.15);
    CHECK(std::abs(id.top.coloured.b / (0.0345 * kDeg) - 1.0) < 0.04);
    CHECK(std::abs(id.top.white_std / (0.10 * kDeg) - 1.0) < 0.02);
  }
  // The fit without a white floor is badly wrong on such data (1 − a ten times too large):
  // why the model is chosen rather than assumed.
  const auto id = gpsatt::identify_generator(x, 1.0, 4096, gpsatt::GeneratorEstimator::ml);
  CHECK(1 - id.psd_log_first_order.a > 0.2);
}

TEST_CASE("first order alone: BIC keeps the white floor out, the ML fit is the AR(1) one") {
  // No white noise: the likelihood with a floor is at most a little higher (a floor near
  // zero), short of BIC's log n = 11.4 penalty. The ML first-order fit maximises the exact
  // AR(1) likelihood, whose a equals the lag-one autocorrelation to O(1/n).
  const auto x = first_order(0.98, 0.044 * kDeg, 86400, 11);
  const auto id = gpsatt::identify_generator(x, 1.0, 4096, gpsatt::GeneratorEstimator::ml);
  INFO("BIC difference " << id.bic_difference << ", white " << id.ml_white.fit.white_std / kDeg);
  CHECK_FALSE(id.white);
  CHECK(id.top.white_std == 0.0);
  CHECK(std::abs(id.top.coloured.a - id.ar1_lag_one.a) < 2e-4);
  CHECK(std::abs(id.top.coloured.b / (0.044 * kDeg) - 1.0) < 0.02);
}

TEST_CASE("the ML fit's likelihood is the dense Gaussian density of the series") {
  // The filter's prediction-error decomposition against the density formed directly, at the
  // fitted a, b, w on 16 samples (the mean removed): Σ_ij = σ² a^|i−j| + w² δ_ij, σ² =
  // b² / (1 − a²), log L = −½ (log det Σ + yᵀ Σ⁻¹ y + n log 2π).
  std::vector<double> x = {0.3,   -0.1, 0.25, 0.4,   -0.2, 0.05, 0.1,   0.3,
                           -0.35, 0.2,  0.15, -0.05, 0.0,  0.45, -0.25, 0.1};
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(x.size());
  gpsatt::FirstOrderWhiteFit start{{0.5, 0.2, 0.0}, 0.1};
  const auto fit = gpsatt::fit_first_order_plus_white_ml(x, start);
  const auto n = static_cast<Eigen::Index>(x.size());
  const double a = fit.fit.coloured.a, b = fit.fit.coloured.b, w = fit.fit.white_std;
  Eigen::MatrixXd S(n, n);
  Eigen::VectorXd y(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    y(i) = x[static_cast<std::size_t>(i)] - mean;
    for (Eigen::Index j = 0; j < n; ++j)
      S(i, j) = b * b / (1 - a * a) * std::pow(a, std::abs(static_cast<double>(i - j))) +
                (i == j ? w * w : 0.0);
  }
  const Eigen::LLT<Eigen::MatrixXd> llt(S);
  const double log_det = 2.0 * llt.matrixL().toDenseMatrix().diagonal().array().log().sum();
  const double dense = -0.5 * (log_det + y.dot(llt.solve(y)) +
                               static_cast<double>(n) * std::log(2.0 * std::numbers::pi));
  CHECK(fit.log_likelihood == Approx(dense).epsilon(1e-10));
}
