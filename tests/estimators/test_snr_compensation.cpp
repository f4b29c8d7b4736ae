// The SNR compensator the solver calls, on constructed derivatives and LS residuals.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "estimators/snr_compensation.hpp"
#include "snr_sky_geometry.hpp"

using gpsatt_test::Geometry;
using gpsatt_test::kTwoPi;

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
