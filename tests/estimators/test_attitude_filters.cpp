// The Kalman filters: steady state against closed-form Riccati solutions, optimality on the
// model they assume (error variance = the filter's own covariance), and the dynamical input.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <random>

#include "estimators/attitude_filters.hpp"

using gpsatt::AttitudeFilter;
using gpsatt::AttitudeFilterConfig;
using gpsatt::FilterEstimate;
using gpsatt::FilterType;

TEST_CASE("the simple kinematic steady-state gain solves the scalar Riccati equation") {
  // Random walk q, white noise r: P⁻ = (q + √(q² + 4 q r)) / 2, K = P⁻ / (P⁻ + r).
  AttitudeFilterConfig c;
  c.process_noise_std_rad = 3e-4;
  c.measurement_noise_std_rad = 3.5e-3;
  c.steady_state = true;
  AttitudeFilter f(c, 1.0);
  f.step(true, 0.0, 0.0);
  const double q = 9e-8, r = 3.5e-3 * 3.5e-3;
  const double p = (q + std::sqrt(q * q + 4 * q * r)) / 2;
  REQUIRE(f.steady_state_gain().size() == 1);
  CHECK(f.steady_state_gain()(0) == Approx(p / (p + r)).epsilon(1e-9));
}

TEST_CASE("the time-varying filter's gain converges to the steady-state one, every type") {
  for (FilterType type : {FilterType::simple_kinematic, FilterType::multipath_kinematic,
                          FilterType::simple_dynamical, FilterType::multipath_dynamical}) {
    AttitudeFilterConfig c;
    c.type = type;
    c.process_noise_std_nm = 1e-4;
    c.steady_state = true;
    AttitudeFilter steady(c, 1.0);
    steady.step(true, 0.0, 0.0);
    // The Joseph-form recursion run long enough reaches the same gain: K = P Hᵀ / S after an
    // update is P⁺ Hᵀ / R, so compare K·S = P⁻ Hᵀ through the innovation variance.
    c.steady_state = false;
    AttitudeFilter varying(c, 1.0);
    double innovation_std = 0.0;
    for (int k = 0; k < 20000; ++k)
      innovation_std = varying.step(true, 0.0, 0.0).innovation_std_rad;
    const double steady_std = steady.step(true, 0.0, 0.0).innovation_std_rad;
    INFO("type " << static_cast<int>(type));
    CHECK(innovation_std == Approx(steady_std).epsilon(1e-6));
  }
}

TEST_CASE("on the model it assumes, the filter's error variance is its own covariance") {
  // Truth: a random walk of step 2e-4 rad; raw = truth + coloured AR(1) + white. The multipath
  // filter with these very parameters is optimal, so its error σ must equal its own posterior
  // σ of θ. n = 400,000 samples of an error correlated over about a hundred: some 4,000
  // independent ones, a standard error of σ of about 1.1 %; 4.5 of them, 5 %.
  AttitudeFilterConfig c;
  c.type = FilterType::multipath_kinematic;
  c.process_noise_std_rad = 2e-4;
  c.measurement_noise_std_rad = 1e-3;
  c.a_mp = 0.98;
  c.b_mp_rad = 6e-4;
  for (FilterType type : {FilterType::simple_kinematic, FilterType::multipath_kinematic}) {
    c.type = type;
    if (type == FilterType::simple_kinematic) c.b_mp_rad = 0.0;  // its model: no coloured part
    AttitudeFilter filter(c, 1.0);
    std::mt19937_64 rng(7);
    std::normal_distribution<double> n01(0.0, 1.0);
    double truth = 0.0, mp = c.b_mp_rad / std::sqrt(1 - 0.98 * 0.98) * n01(rng);
    double sum_sq = 0.0, reported = 0.0;
    int count = 0;
    for (int k = 0; k < 400000; ++k) {
      truth += c.process_noise_std_rad * n01(rng);
      mp = c.a_mp * mp + c.b_mp_rad * n01(rng);
      const auto& e = filter.step(true, truth + mp + c.measurement_noise_std_rad * n01(rng), 0.0);
      if (k > 1000) {
        sum_sq += (e.theta_rad - truth) * (e.theta_rad - truth);
        reported = e.theta_std_rad;
        ++count;
      }
    }
    const double measured = std::sqrt(sum_sq / count);
    INFO("type " << static_cast<int>(type) << ": measured σ " << measured << ", filter's "
                 << reported);
    CHECK(std::abs(measured / reported - 1.0) < 0.05);
  }
}

TEST_CASE("the dynamical filter follows a torque it knows, with the inertia it assumes") {
  // A constant 0.01 N m on J = 200 kg m² from rest, noise-free measurements: with the right
  // inertia the filter's prediction is exact, so its estimate is the truth to rounding.
  AttitudeFilterConfig c;
  c.type = FilterType::simple_dynamical;
  c.inertia_kgm2 = 200.0;
  c.process_noise_std_nm = 1e-6;
  c.measurement_noise_std_rad = 1e-3;
  AttitudeFilter f(c, 1.0);
  double theta = 0.0, omega = 0.0;
  f.step(true, theta, 0.0);
  for (int k = 0; k < 300; ++k) {
    theta += omega + 0.5 * 0.01 / 200.0;
    omega += 0.01 / 200.0;
    f.step(true, theta, 0.01);
  }
  const auto& e = f.step(true, theta + omega + 0.5 * 0.01 / 200.0, 0.01);
  CHECK(e.has_rate);
  CHECK(std::abs(e.omega_rad_s - (omega + 0.01 / 200.0)) < 1e-6);
}

TEST_CASE("a gate rejects an innovation far outside its covariance") {
  AttitudeFilterConfig c;
  c.gate_sigma = 5.0;
  AttitudeFilter f(c, 1.0);
  for (int k = 0; k < 100; ++k) f.step(true, 0.0, 0.0);
  const auto& e = f.step(true, 1.0, 0.0);  // 1 rad against a σ of a few mrad
  CHECK(e.rejected);
  CHECK_FALSE(e.updated);
  CHECK(std::abs(e.theta_rad) < 1e-9);
}

TEST_CASE("an epoch without a measurement has no innovation, every type") {
  // Before, the last innovation was repeated into epochs without a measurement; now it is
  // zero with zero σ, which the time series writes as empty fields.
  for (FilterType type : {FilterType::simple_kinematic, FilterType::multipath_kinematic,
                          FilterType::simple_dynamical, FilterType::multipath_dynamical}) {
    AttitudeFilterConfig c;
    c.type = type;
    AttitudeFilter f(c, 1.0);
    f.step(true, 0.0, 0.0);
    const FilterEstimate& measured = f.step(true, 1e-3, 0.0);
    INFO("type " << gpsatt::to_string(type));
    CHECK(measured.innovation_rad == Approx(1e-3));
    CHECK(measured.innovation_std_rad > 0.0);
    const FilterEstimate& gap = f.step(false, 0.0, 0.0);
    CHECK(gap.valid);
    CHECK_FALSE(gap.updated);
    CHECK(gap.innovation_rad == 0.0);
    CHECK(gap.innovation_std_rad == 0.0);
    CHECK(f.step(true, 1e-3, 0.0).innovation_std_rad > 0.0);
  }
}
