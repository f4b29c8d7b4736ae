// The SNR technique's building blocks on a synthetic two-ray signal, against the closed form:
// Δψ = −(dΔA/dt) / (A β̇) to first order in the reflection's amplitude α.
#include <Eigen/LU>
#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <numbers>
#include <random>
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

TEST_CASE("the rolling regression keeps exactly the last pairs of its window") {
  gpsatt::RollingRegression r(50);
  for (int i = 0; i < 50; ++i) r.push(i * 0.1, 2.0 * i * 0.1 + 3.0);
  auto f = r.fit();
  CHECK(f.samples == 50);
  CHECK(std::abs(f.slope - 2.0) < 1e-12);
  CHECK(std::abs(f.offset - 3.0) < 1e-12);
  CHECK(std::abs(f.correlation - 1.0) < 1e-12);
  // 120 pairs of another line (the ring turns twice, so the sums are recomputed): only it is
  // left, to rounding.
  for (int i = 0; i < 120; ++i) r.push(std::sin(i), -0.5 * std::sin(i) + 0.25);
  f = r.fit();
  CHECK(std::abs(f.slope + 0.5) < 1e-12);
  CHECK(std::abs(f.offset - 0.25) < 1e-12);
  CHECK(std::abs(f.correlation + 1.0) < 1e-12);
}

TEST_CASE("the region classifier labels constructed R1, R2 and R3 spans") {
  // A derivative x (a fringe's), a residual y with the receiver's white noise of 4.7 deg (0.013
  // cycles): R1 y = a x, R2 y = a x + 0.02 cycles (7.2 deg, above the 2 deg threshold), R3 y
  // unrelated to x. Over 900 pairs the correlation of R1/R2 is about 0.78 (signal 0.02 cycles
  // rms against the noise) and that of R3 within ±3/√900 = ±0.1 of 0: the default threshold
  // 0.4 separates them with a wide margin, and the offset's standard error is 0.0004 cycles.
  gpsatt::SnrClassifier classifier;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.013);
  const auto span = [&](double slope, double offset, bool related) {
    gpsatt::RollingRegression r(900);
    for (int i = 0; i < 900; ++i) {
      const double x = 0.3 * std::cos(kTwoPi * i / 700.0);
      const double y = related ? slope * x + offset : 0.02 * std::sin(kTwoPi * i / 333.0 + 1.0);
      r.push(x, y + noise(rng));
    }
    return r.fit();
  };
  const double slope = 0.1;  // cycles per √Hz/s
  const auto r1 = span(slope, 0.0, true), r2 = span(slope, 0.02, true), r3 = span(0, 0, false);
  CHECK(classifier.classify(r1) == gpsatt::SnrRegion::r1);
  CHECK(classifier.classify(r2) == gpsatt::SnrRegion::r2);
  CHECK(classifier.classify(r3) == gpsatt::SnrRegion::r3);
  CHECK(std::abs(r1.slope - slope) < 0.01);
  CHECK(std::abs(r2.offset - 0.02) < 0.002);
  // Too few pairs: no label, no compensation.
  gpsatt::RollingRegression few(900);
  for (int i = 0; i < 30; ++i) few.push(i, i);
  CHECK(classifier.classify(few.fit()) == gpsatt::SnrRegion::none);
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

namespace {

// Five satellites of a single-axis solution with the line bias: H's rows (h_j, 1), h_j the
// phase's partial in cycles per rad (a 1 m baseline, 5.26 cycles per rad, times the sine of
// each line of sight's angle to it).
template <std::size_t N>
struct SkyGeometry {
  static constexpr int kSatellites = static_cast<int>(N);
  std::array<int, N> prn{};
  std::array<std::size_t, N> index{};
  gpsatt::SnrLsGeometry ls;
  // P = I − H (HᵀH)⁻¹ Hᵀ formed here from H itself (Eigen), not from the code's coupling.
  Eigen::Matrix<double, kSatellites, kSatellites> projection;
  SkyGeometry(const std::array<double, N>& angle, const std::array<int, N>& prns, bool with_bias)
      : prn(prns) {
    ls.with_bias = with_bias;
    ls.n11 = with_bias ? kSatellites : 1.0;
    Eigen::Matrix<double, kSatellites, Eigen::Dynamic> h(kSatellites, with_bias ? 2 : 1);
    for (std::size_t j = 0; j < N; ++j) {
      index[j] = j;
      const double hj = 5.26 * std::sin(angle[j]);
      ls.h[j] = hj;
      ls.n00 += hj * hj;
      if (with_bias) ls.n01 += hj;
      h(static_cast<Eigen::Index>(j), 0) = hj;
      if (with_bias) h(static_cast<Eigen::Index>(j), 1) = 1.0;
    }
    const Eigen::MatrixXd n = h.transpose() * h;
    projection = Eigen::Matrix<double, kSatellites, kSatellites>::Identity() -
                 h * n.inverse() * h.transpose();
  }
  // The LS residuals of errors e: P e.
  std::array<double, N> residuals(const std::array<double, N>& e) const {
    const Eigen::Map<const Eigen::Matrix<double, kSatellites, 1>> in(e.data());
    std::array<double, N> r{};
    Eigen::Map<Eigen::Matrix<double, kSatellites, 1>>(r.data()) = projection * in;
    return r;
  }
};

constexpr std::array<double, 5> kAngles = {-1.1, -0.35, 0.2, 0.8, 1.3};
struct Geometry : SkyGeometry<5> {
  explicit Geometry(bool with_bias = true)
      : SkyGeometry<5>(kAngles, {3, 7, 12, 21, 30}, with_bias) {}
};

}  // namespace

TEST_CASE("the joint regression recovers each satellite's slope from the LS residuals") {
  // Multipath m_j = c_j x_j + o_j with x_j fringes of different periods, no noise: the LS
  // residuals are P m, in which each satellite's multipath leaks into the others' through
  // the attitude it pulls. The joint regression models P and recovers c_j; the only error
  // is the ridge that holds the offsets P cannot see (10⁻³ of their weight), which moves the
  // slopes by less than 10⁻³ of themselves. The per-satellite regression of the residual over
  // its redundancy number on x_j, over 600 epochs (its window's mean age that of the joint
  // memory 300), takes the leakage for noise: off by 39 % to 184 % here (measured, with the
  // bias unknown).
  const bool with_bias = GENERATE(true, false);
  INFO((with_bias ? "with" : "without") << " the line-bias unknown");
  const Geometry g(with_bias);
  // The code's coupling against H (HᵀH)⁻¹ Hᵀ formed directly.
  for (std::size_t i = 0; i < Geometry::kSatellites; ++i)
    for (std::size_t k = 0; k < Geometry::kSatellites; ++k)
      CHECK(std::abs(g.ls.coupling(i, k) -
                     ((i == k ? 1.0 : 0.0) - g.projection(static_cast<Eigen::Index>(i),
                                                          static_cast<Eigen::Index>(k)))) < 1e-14);
  const std::array<double, Geometry::kSatellites> slope = {0.05, -0.08, 0.1, 0.06, -0.04},
                                                  offset = {0.01, -0.02, 0.0, 0.015, 0.005},
                                                  period = {610, 730, 890, 1070, 1300},
                                                  phase = {0.3, 2.0, 4.1, 1.2, 5.5};
  gpsatt::JointRegression joint(2, 300.0);
  std::vector<gpsatt::RollingRegression> single(Geometry::kSatellites,
                                                gpsatt::RollingRegression(600));
  std::array<std::array<double, gpsatt::JointRegression::kMaxTerms>, Geometry::kSatellites> terms{};
  for (int t = 0; t < 3000; ++t) {
    std::array<double, Geometry::kSatellites> m{};
    for (std::size_t j = 0; j < Geometry::kSatellites; ++j) {
      const double x = std::sin(kTwoPi * t / period[j] + phase[j]);
      terms[j] = {x, 1.0, 0.0};
      m[j] = slope[j] * x + offset[j];
    }
    const auto r = g.residuals(m);
    joint.add(g.prn, terms, r, g.index, g.ls);
    for (std::size_t j = 0; j < Geometry::kSatellites; ++j)
      single[j].push(terms[j][0], r[j] / (1.0 - g.ls.coupling(j, j)));
  }
  std::array<std::array<double, gpsatt::JointRegression::kMaxTerms>, Geometry::kSatellites>
      fitted{};
  REQUIRE(joint.solve(g.prn, fitted));
  double worst_single = 0.0;
  for (std::size_t j = 0; j < Geometry::kSatellites; ++j) {
    INFO("satellite " << j << ": joint " << fitted[j][0] << ", single " << single[j].fit().slope
                      << ", true " << slope[j]);
    CHECK(std::abs(fitted[j][0] / slope[j] - 1.0) < 1e-3);
    worst_single = std::max(worst_single, std::abs(single[j].fit().slope / slope[j] - 1.0));
  }
  CHECK(worst_single > 0.5);
  // 300 epochs' memory: the weights summed are Σ λ^k over the 3000 epochs, λ = e^(−1/300).
  const double lambda = std::exp(-1.0 / 300.0);
  CHECK(std::abs(joint.weight(12) - (1.0 - std::pow(lambda, 3000)) / (1.0 - lambda)) < 1e-6);
  // A new pass clears a satellite's columns: no weight. The others' pairs from before still
  // hold its leakage, unexplained now, until the memory has forgotten them: 3000 epochs later
  // (e^−10) the four left give their slopes again.
  joint.clear(12);
  CHECK(joint.weight(12) == 0.0);
  const std::array<std::size_t, 4> at = {0, 1, 3, 4};
  const SkyGeometry<4> four({kAngles[0], kAngles[1], kAngles[3], kAngles[4]}, {3, 7, 21, 30},
                            with_bias);
  std::array<std::array<double, gpsatt::JointRegression::kMaxTerms>, 4> rest{}, rest_terms{};
  for (int t = 3000; t < 6000; ++t) {
    std::array<double, 4> m{};
    for (std::size_t i = 0; i < 4; ++i) {
      const std::size_t j = at[i];
      const double x = std::sin(kTwoPi * t / period[j] + phase[j]);
      rest_terms[i] = {x, 1.0, 0.0};
      m[i] = slope[j] * x + offset[j];
    }
    joint.add(four.prn, rest_terms, four.residuals(m), four.index, four.ls);
  }
  REQUIRE(joint.solve(four.prn, rest));
  for (std::size_t i = 0; i < 4; ++i) CHECK(std::abs(rest[i][0] / slope[at[i]] - 1.0) < 1e-3);
}

TEST_CASE("the joint regression's lead term takes out the derivative's lag, in closed form") {
  // The software's derivative lags: it sees s(t − τ) and its rate ṡ(t − τ), where the
  // multipath is c s(t), s = sin ωt. Exactly, sin ωt = cos ωτ s(t − τ) + (sin ωτ / ω) ṡ(t − τ):
  // the two coefficients are c cos ωτ and c sin ωτ / ω (τ = 25 s, ω = 2π/700 s: a lag of
  // 0.22 rad, which the slope alone would leave as 22 % of the multipath). Noise-free, so only
  // the offsets' ridge (below 10⁻³) separates the fit from the closed form.
  const Geometry g;
  const double tau = 25.0, omega = kTwoPi / 700.0;
  const std::array<double, Geometry::kSatellites> slope = {0.05, -0.08, 0.1, 0.06, -0.04},
                                                  phase = {0.3, 2.0, 4.1, 1.2, 5.5};
  gpsatt::JointRegression joint(3, 300.0);
  std::array<std::array<double, gpsatt::JointRegression::kMaxTerms>, Geometry::kSatellites> terms{};
  for (int t = 0; t < 3000; ++t) {
    std::array<double, Geometry::kSatellites> m{};
    for (std::size_t j = 0; j < Geometry::kSatellites; ++j) {
      // Each satellite's fringe at its own rate (ω times 0.8 to 1.2), so that they differ.
      const double w = omega * (0.8 + 0.1 * static_cast<double>(j));
      const double late = w * (t - tau) + phase[j];
      terms[j] = {std::sin(late), w * std::cos(late), 1.0};
      m[j] = slope[j] * std::sin(w * t + phase[j]);
    }
    joint.add(g.prn, terms, g.residuals(m), g.index, g.ls);
  }
  std::array<std::array<double, gpsatt::JointRegression::kMaxTerms>, Geometry::kSatellites>
      fitted{};
  REQUIRE(joint.solve(g.prn, fitted));
  for (std::size_t j = 0; j < Geometry::kSatellites; ++j) {
    const double w = omega * (0.8 + 0.1 * static_cast<double>(j));
    INFO("satellite " << j);
    CHECK(std::abs(fitted[j][0] / (slope[j] * std::cos(w * tau)) - 1.0) < 1e-3);
    CHECK(std::abs(fitted[j][1] / (slope[j] * std::sin(w * tau) / w) - 1.0) < 1e-3);
  }
}

TEST_CASE("the joint regression forgets with its memory") {
  // A slope that steps from c₀ to c₁ at epoch 3000, on fast fringes (periods 37 to 49 s, so
  // that their power is even over the memory): T epochs later the exponentially weighted fit
  // is c₁ + (c₀ − c₁) e^(−T/300) for one satellite alone. With five, the window that mixes
  // both slopes couples them through P: at T = 300 each keeps 0.29 to 0.58 of the old slope
  // (e^−1 = 0.37; measured, not checked); at T = 900 and 1800 each is within 2 % of the step
  // of the single-satellite value.
  const Geometry g;
  gpsatt::JointRegression joint(2, 300.0);
  std::array<std::array<double, gpsatt::JointRegression::kMaxTerms>, Geometry::kSatellites> terms{};
  const double c0 = 0.05, c1 = 0.15;
  std::array<std::array<double, gpsatt::JointRegression::kMaxTerms>, Geometry::kSatellites>
      fitted{};
  for (int t = 0; t < 4800; ++t) {
    std::array<double, Geometry::kSatellites> m{};
    for (std::size_t j = 0; j < Geometry::kSatellites; ++j) {
      const double x = std::sin(kTwoPi * t / (37.0 + 3.0 * static_cast<double>(j)) +
                                1.1 * static_cast<double>(j));
      terms[j] = {x, 1.0, 0.0};
      m[j] = (t < 3000 ? c0 : c1) * x;
    }
    joint.add(g.prn, terms, g.residuals(m), g.index, g.ls);
    if (t + 1 == 3900 || t + 1 == 4800) {
      REQUIRE(joint.solve(g.prn, fitted));
      const double expected = c1 + (c0 - c1) * std::exp(-(t + 1 - 3000) / 300.0);
      for (std::size_t j = 0; j < Geometry::kSatellites; ++j) {
        INFO("T " << t + 1 - 3000 << " satellite " << j << ": share of the old slope "
                  << (fitted[j][0] - c1) / (c0 - c1) << ", e^(-T/300) "
                  << (expected - c1) / (c0 - c1));
        CHECK(std::abs(fitted[j][0] - expected) < 0.02 * (c1 - c0));
      }
    }
  }
}

TEST_CASE("the joint regression's storage renormalises without changing the fit") {
  // Memory 10 epochs: the stored scale passes 10¹⁰⁰ after about 2300 epochs and is brought back
  // twice over 6000; the weights still sum to 1 / (1 − λ) and the slopes are exact to the
  // offsets' ridge, as in the first case.
  const Geometry g;
  const std::array<double, Geometry::kSatellites> slope = {0.05, -0.08, 0.1, 0.06, -0.04};
  gpsatt::JointRegression joint(2, 10.0);
  std::array<std::array<double, gpsatt::JointRegression::kMaxTerms>, Geometry::kSatellites> terms{};
  for (int t = 0; t < 6000; ++t) {
    std::array<double, Geometry::kSatellites> m{};
    for (std::size_t j = 0; j < Geometry::kSatellites; ++j) {
      const double x =
          std::sin(kTwoPi * t / (7.0 + static_cast<double>(j)) + 0.7 * static_cast<double>(j));
      terms[j] = {x, 1.0, 0.0};
      m[j] = slope[j] * x;
    }
    joint.add(g.prn, terms, g.residuals(m), g.index, g.ls);
  }
  CHECK(std::abs(joint.weight(7) * (1.0 - std::exp(-0.1)) - 1.0) < 1e-12);
  std::array<std::array<double, gpsatt::JointRegression::kMaxTerms>, Geometry::kSatellites>
      fitted{};
  REQUIRE(joint.solve(g.prn, fitted));
  for (std::size_t j = 0; j < Geometry::kSatellites; ++j)
    CHECK(std::abs(fitted[j][0] / slope[j] - 1.0) < 1e-3);
}

TEST_CASE("the compensator's joint path: its estimate, the correction, and the leak put back") {
  // The SnrCompensator on five satellites whose derivative and its rate the test sets after
  // observe() (the C/N0 only start the passes), with multipath m_j = c_j x_j + d_j ẋ_j and LS
  // residuals P m, no noise. After 1500 epochs: each satellite's estimate (model_cycles) is
  // c_j x_j + d_j ẋ_j to 10⁻³ of the largest m (the offsets' ridge), the span is R1 and the
  // correction is the estimate; the residual the per-satellite regressions learn from is m_j
  // to the same 10⁻³, where the residual over its redundancy number alone is off by more than
  // a tenth of it (the other satellites' leak, which the put-back removes).
  const Geometry g;
  gpsatt::SnrConfig config;
  config.enabled = true;
  gpsatt::SnrCompensator compensator(config);
  gpsatt::GpsMeasurements gps;
  gps.count = Geometry::kSatellites;
  for (std::size_t j = 0; j < Geometry::kSatellites; ++j) {
    auto& o = gps.observations[j];
    o.prn = g.prn[j];
    o.pass = 1;
    o.line_of_sight = Eigen::Vector3d(0.6, 0.0, 0.8);
    o.cn0_dbhz = {45.0, 45.0};
  }
  const std::array<double, Geometry::kSatellites> slope = {0.05, -0.08, 0.1, 0.06, -0.04},
                                                  lead = {2.0, -1.0, 0.5, 3.0, -2.5},
                                                  period = {610, 730, 890, 1070, 1300};
  std::array<bool, gpsatt::kMaxTrackedSatellites> used{};
  used.fill(true);
  std::array<gpsatt::SnrObservation, gpsatt::kMaxTrackedSatellites> out{};
  std::array<double, gpsatt::kMaxTrackedSatellites> residual{};
  residual.fill(std::numeric_limits<double>::quiet_NaN());
  std::array<double, Geometry::kSatellites> m{};
  double largest = 0.0;
  for (int t = 0; t < 1500; ++t) {
    compensator.observe(t, gps, out);
    for (std::size_t j = 0; j < Geometry::kSatellites; ++j) {
      const double w = kTwoPi / period[j];
      out[j].rate_valid = true;
      out[j].rate = std::sin(w * t + static_cast<double>(j));
      out[j].acceleration = w * std::cos(w * t + static_cast<double>(j));
      m[j] = slope[j] * out[j].rate + lead[j] * out[j].acceleration;
      largest = std::max(largest, std::abs(m[j]));
    }
    compensator.correct(gps, used, out);
    const auto r = g.residuals(m);
    std::copy(r.begin(), r.end(), residual.begin());
    compensator.learn(gps, residual, g.ls, out);
  }
  double plain_worst = 0.0;
  for (std::size_t j = 0; j < Geometry::kSatellites; ++j) {
    INFO("satellite " << j);
    REQUIRE(out[j].modelled);
    CHECK(std::abs(out[j].model_cycles - m[j]) < 1e-3 * largest);
    CHECK(out[j].region == gpsatt::SnrRegion::r1);
    CHECK(out[j].correction_cycles == out[j].model_cycles);
    CHECK(std::abs(out[j].residual_cycles - m[j]) < 1e-3 * largest);
    plain_worst = std::max(plain_worst, std::abs(residual[j] / (1.0 - g.ls.coupling(j, j)) - m[j]));
  }
  CHECK(plain_worst > 0.1 * largest);
}
