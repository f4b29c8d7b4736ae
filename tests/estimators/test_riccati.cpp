// The steady-state Kalman gain: the doubling solution of the discrete algebraic Riccati
// equation against a closed form and against an independent 60-digit solution
// (tests/reference/dare_reference.py, mpmath), over the whole admissible range of process
// noise; and a clear error, never an unconverged gain, where no stabilising solution exists.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "estimators/attitude_filters.hpp"
#include "estimators/riccati.hpp"

using gpsatt::AttitudeFilter;
using gpsatt::AttitudeFilterConfig;
using gpsatt::FilterType;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct DareCase {
  const char* type;
  double noise;  // deg per step (kinematic) or N m (dynamical)
  std::vector<double> P;
  std::vector<double> K;
};

const std::vector<DareCase> kDareCases = {
#include "dare_reference.inc"
};

// The reference script's models: T = 1 s, J' = 220 kg m², a_mp 0.98, b_mp 0.0345 deg,
// measurement noise 0.20 deg (simple) or 0.10 deg (multipath).
AttitudeFilterConfig reference_config(const std::string& type, double noise) {
  AttitudeFilterConfig c;
  c.name = type;
  c.type = type == "simple_kinematic"      ? FilterType::simple_kinematic
           : type == "multipath_kinematic" ? FilterType::multipath_kinematic
           : type == "simple_dynamical"    ? FilterType::simple_dynamical
                                           : FilterType::multipath_dynamical;
  c.process_noise() = gpsatt::is_dynamical(c.type) ? noise : noise * kDeg;
  c.measurement_noise_std_rad = (gpsatt::is_multipath(c.type) ? 0.10 : 0.20) * kDeg;
  c.a_mp = 0.98;
  c.b_mp_rad = 0.0345 * kDeg;
  c.inertia_kgm2 = 220.0;
  c.steady_state = true;
  return c;
}

}  // namespace

TEST_CASE("the scalar steady-state gain is the closed form from 1e-9 to 1 deg of process noise") {
  // Random walk q², white r²: P⁻ = (q² + √(q⁴ + 4 q² r²)) / 2, K = P⁻ / (P⁻ + r²). The old
  // fixed-point iteration returned 1.298e-7 at q = 1e-7 deg, where this is 5.0e-7.
  const double r = 0.20 * kDeg;
  for (double q_deg = 1e-9; q_deg <= 1.0 + 1e-12; q_deg *= 10.0) {
    AttitudeFilterConfig c = reference_config("simple_kinematic", q_deg);
    const double q2 = std::pow(q_deg * kDeg, 2), r2 = r * r;
    const double p = (q2 + std::sqrt(q2 * q2 + 4 * q2 * r2)) / 2;
    const AttitudeFilter f(c, 1.0);
    INFO("q = " << q_deg << " deg");
    CHECK(f.steady_state_gain()(0) == Approx(p / (p + r2)).epsilon(1e-10));
  }
}

TEST_CASE("every filter's steady-state gain matches the 60-digit DARE solution to 1e-8") {
  REQUIRE(kDareCases.size() == 42);  // 10 kinematic and 11 dynamical noises, two types each
  for (const DareCase& d : kDareCases) {
    const AttitudeFilter f(reference_config(d.type, d.noise), 1.0);
    const Eigen::VectorXd K = f.steady_state_gain();
    REQUIRE(static_cast<std::size_t>(K.size()) == d.K.size());
    for (std::size_t i = 0; i < d.K.size(); ++i) {
      INFO(d.type << " at " << d.noise << ": K[" << i << "] " << K(static_cast<Eigen::Index>(i))
                  << " against " << d.K[i]);
      CHECK(std::abs(K(static_cast<Eigen::Index>(i)) - d.K[i]) <= 1e-8 * std::abs(d.K[i]));
    }
  }
}

TEST_CASE("the doubling solver's prior covariance matches the 60-digit solution to 1e-8") {
  // The multipath dynamical model written out, as the reference script builds it.
  const double T = 1.0, J = 220.0, a = 0.98, b = 0.0345 * kDeg, r = 0.10 * kDeg;
  const Eigen::Vector2d g(T * T / (2 * J), T / J);
  for (const DareCase& d : kDareCases) {
    if (std::string(d.type) != "multipath_dynamical") continue;
    Eigen::Matrix3d F = Eigen::Matrix3d::Identity(), Q = Eigen::Matrix3d::Zero();
    F(0, 1) = T;
    F(2, 2) = a;
    Q.topLeftCorner<2, 2>() = g * g.transpose() * d.noise * d.noise;
    Q(2, 2) = b * b;
    const Eigen::RowVector3d H(1.0, 0.0, 1.0);
    const auto s = gpsatt::solve_filter_dare<3>(F, H, Q, r * r);
    for (int i = 0; i < 9; ++i) {
      const double expected = d.P[static_cast<std::size_t>(i)];
      INFO("s = " << d.noise << " N m, P(" << i / 3 << "," << i % 3 << ")");
      // Each entry against its own scale √(P_ii P_jj), so the tiny rate terms count too.
      const double scale = std::sqrt(d.P[static_cast<std::size_t>(4 * (i / 3))] *
                                     d.P[static_cast<std::size_t>(4 * (i % 3))]);
      CHECK(std::abs(s.P(i / 3, i % 3) - expected) <= 1e-8 * scale);
    }
    CHECK(s.relative_residual < 1e-14);
    CHECK(s.closed_loop_radius < 1.0);
  }
}

TEST_CASE("no stabilising solution is an error naming the filter, never a gain") {
  SECTION("the coloured state indistinguishable from a random walk (a_mp = 1)") {
    // y = θ + x_mp with both random walks: the difference θ − x_mp is unobservable and
    // unstable, so the DARE has no stabilising solution.
    AttitudeFilterConfig c = reference_config("multipath_kinematic", 1e-3);
    c.name = "mp";
    c.a_mp = 1.0;
    try {
      const AttitudeFilter f(c, 1.0);
      FAIL("a gain was returned");
    } catch (const gpsatt::RiccatiError& e) {
      const std::string m = e.what();
      INFO(m);
      CHECK(m.find("estimator 'mp' (multipath_kinematic, steady_state)") != std::string::npos);
      CHECK(m.find("process noise 0.001 deg") != std::string::npos);
      CHECK(m.find("a_mp 1,") != std::string::npos);
    }
  }
  SECTION("a process noise that underflows to zero") {
    // q² = 0: the estimate never moves (K = 0), the closed loop has a pole on the unit circle.
    AttitudeFilterConfig c = reference_config("simple_kinematic", 1e-170);
    CHECK_THROWS_AS(AttitudeFilter(c, 1.0), gpsatt::RiccatiError);
  }
  SECTION("the time-varying filter needs no Riccati solution") {
    AttitudeFilterConfig c = reference_config("multipath_kinematic", 1e-3);
    c.a_mp = 1.0;
    c.steady_state = false;
    CHECK_NOTHROW(AttitudeFilter(c, 1.0));
  }
}
