// The SNR technique's regressions on constructed pairs and LS residuals, against the slopes,
// offsets and regions they were built with.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "estimators/snr_regression.hpp"
#include "snr_sky_geometry.hpp"

using gpsatt_test::Geometry;
using gpsatt_test::kAngles;
using gpsatt_test::kTwoPi;
using gpsatt_test::SkyGeometry;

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
