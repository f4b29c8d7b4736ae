// The receiver software on hand-made records: exact phases must give the exact attitude.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <vector>

#include "estimators/gps_attitude.hpp"

using gpsatt::GpsAttitudeConfig;
using gpsatt::GpsAttitudeSolver;
using gpsatt::MeasurementRecord;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Satellites at (azimuth, elevation) in degrees, in the reference frame.
std::vector<Eigen::Vector3d> sky(const std::vector<std::pair<double, double>>& az_el) {
  std::vector<Eigen::Vector3d> s;
  for (auto [az, el] : az_el) {
    s.emplace_back(std::cos(el * kDeg) * std::sin(az * kDeg),
                   std::cos(el * kDeg) * std::cos(az * kDeg), std::sin(el * kDeg));
  }
  return s;
}

// The record a perfect receiver would give: b(θ)·s/λ + bias − N, N arbitrary integers.
MeasurementRecord record(const std::vector<Eigen::Vector3d>& los, double theta,
                         const GpsAttitudeConfig& c, double bias_cycles, std::int64_t t_ns = 0,
                         int slip_prn = 0) {
  MeasurementRecord r;
  r.t_ns = t_ns;
  const Eigen::Vector3d b =
      gpsatt::body_from_reference(theta, c.mount).transpose() * c.baseline_body;
  for (std::size_t j = 0; j < los.size(); ++j) {
    auto& o = r.gps.observations[j];
    o.prn = static_cast<int>(j) + 3;
    o.pass = 1;
    o.line_of_sight = los[j];
    const double integer = static_cast<double>(7 * j % 5) - 2.0 + (o.prn == slip_prn ? 1.0 : 0.0);
    o.differential_phase_cycles = b.dot(los[j]) / gpsatt::kL1WavelengthM + bias_cycles - integer;
  }
  r.gps.count = static_cast<int>(los.size());
  return r;
}

const auto kSky = sky({{10, 60}, {100, 35}, {200, 20}, {290, 45}, {45, 15}, {160, 75}, {250, 30}});

}  // namespace

TEST_CASE("exact phases give the exact attitude from a cold start, single-axis and 3-D") {
  for (bool three_d : {false, true}) {
    for (double theta_deg : {0.0, 7.3, -12.0}) {
      GpsAttitudeConfig c;
      c.three_dimensional = three_d;
      c.mount.heading_rad = 30 * kDeg;
      c.mount.inner_tilt_rad = 5 * kDeg;
      GpsAttitudeSolver solver(c);
      const auto& sol = solver.update(record(kSky, theta_deg * kDeg, c, 0.0));
      INFO("3-D " << three_d << ", θ = " << theta_deg << " deg");
      REQUIRE(sol.valid);
      CHECK(sol.cold_search);
      CHECK(std::abs(sol.theta_rad - theta_deg * kDeg) < 1e-9);
      CHECK(sol.residual_rms_cycles < 1e-9);
      CHECK(sol.satellites_used == 7);
      CHECK(sol.adop > 0.1);
      CHECK(sol.adop < 5.0);
    }
  }
}

TEST_CASE("ADOP is 1 / √Σ (u'·s)² for the single-axis solution") {
  GpsAttitudeConfig c;
  GpsAttitudeSolver solver(c);
  const auto& sol = solver.update(record(kSky, 0.0, c, 0.0));
  REQUIRE(sol.valid);
  // b(θ) = L (cos θ, 0, −sin θ): u' = (−sin θ, 0, −cos θ) = (0, 0, −1) at θ = 0.
  double sum = 0.0;
  for (const auto& s : kSky) sum += s.z() * s.z();
  CHECK(sol.adop == Approx(1.0 / std::sqrt(sum)).epsilon(1e-9));
}

TEST_CASE("a known or estimated line bias is removed") {
  const double bias = 0.137;  // cycles
  GpsAttitudeConfig known;
  known.line_bias_mode = gpsatt::LineBiasMode::known;
  known.known_line_bias_cycles = bias;
  GpsAttitudeSolver a(known);
  CHECK(std::abs(a.update(record(kSky, 3 * kDeg, known, bias)).theta_rad - 3 * kDeg) < 1e-9);
  // A residual bias of 0.02 cycles left to the LS unknown.
  GpsAttitudeConfig estimated = known;
  estimated.estimate_line_bias = true;
  for (bool three_d : {false, true}) {
    estimated.three_dimensional = three_d;
    GpsAttitudeSolver b(estimated);
    const auto& sol = b.update(record(kSky, 3 * kDeg, estimated, bias + 0.02));
    REQUIRE(sol.valid);
    CHECK(std::abs(sol.theta_rad - 3 * kDeg) < 1e-9);
    CHECK(sol.line_bias_cycles == Approx(bias + 0.02).epsilon(1e-9));
  }
}

TEST_CASE("the self-survey finds the line bias at the known attitude") {
  GpsAttitudeConfig c;
  c.line_bias_mode = gpsatt::LineBiasMode::self_survey;
  c.survey_duration_s = 10.0;
  c.survey_theta_rad = 2 * kDeg;
  GpsAttitudeSolver solver(c);
  for (int k = 0; k < 10; ++k) {
    const auto& sol = solver.update(record(kSky, 2 * kDeg, c, 0.3, k * 1'000'000'000LL));
    CHECK(sol.status == gpsatt::SolutionStatus::surveying);
  }
  const auto& sol = solver.update(record(kSky, 2 * kDeg, c, 0.3, 10'000'000'000LL));
  CHECK(sol.status == gpsatt::SolutionStatus::ok);
  CHECK(sol.line_bias_cycles == Approx(0.3).epsilon(1e-9));
}

TEST_CASE("fixes are kept over a pass, and a cycle slip loses its fix and is fixed again") {
  GpsAttitudeConfig c;
  GpsAttitudeSolver solver(c);
  REQUIRE(solver.update(record(kSky, 1 * kDeg, c, 0.0, 0)).cold_search);
  const auto& kept = solver.update(record(kSky, 1.1 * kDeg, c, 0.0, 1'000'000'000));
  CHECK_FALSE(kept.cold_search);
  CHECK(std::abs(kept.theta_rad - 1.1 * kDeg) < 1e-9);
  // PRN 5 slips by one cycle: the attitude stays right, and its new integer is found.
  const auto& slipped = solver.update(record(kSky, 1.2 * kDeg, c, 0.0, 2'000'000'000, 5));
  REQUIRE(slipped.valid);
  CHECK(std::abs(slipped.theta_rad - 1.2 * kDeg) < 1e-9);
  CHECK(slipped.fixed[2]);
  CHECK(slipped.residual_rms_cycles < 1e-9);
}

TEST_CASE("too few satellites, or a search without enough of them, is flagged, not a crash") {
  GpsAttitudeConfig c;
  GpsAttitudeSolver solver(c);
  const auto one = sky({{10, 60}});
  const auto& sol = solver.update(record(one, 0.0, c, 0.0));
  CHECK_FALSE(sol.valid);
  CHECK(sol.status == gpsatt::SolutionStatus::too_few_satellites);
  const auto three = sky({{10, 60}, {100, 35}, {200, 20}});
  const auto& unresolved = solver.update(record(three, 0.0, c, 0.0));
  CHECK_FALSE(unresolved.valid);
  CHECK(unresolved.status == gpsatt::SolutionStatus::ambiguity_unresolved);  // < 4 for a cold fix
  MeasurementRecord empty;
  CHECK(solver.update(empty).status == gpsatt::SolutionStatus::too_few_satellites);
}
