#include <catch2/catch.hpp>

#include "estimators/attitude_feedback.hpp"

using gpsatt::AttitudeFeedback;
using gpsatt::MeasurementRecord;

namespace {
MeasurementRecord record(gpsatt::TimeNs t, double theta, double omega, bool has_rate) {
  MeasurementRecord r;
  r.t_ns = t;
  r.attitude = {theta, omega, has_rate};
  return r;
}
}  // namespace

TEST_CASE("gyro feedback passes the sensor's angle and rate through") {
  AttitudeFeedback f(gpsatt::RateSource::sensor, 1.0);
  const auto e = f.update(record(0, 0.3, -0.01, true));
  CHECK(e.theta_rad == 0.3);
  CHECK(e.omega_rad_s == -0.01);
}

TEST_CASE("finite-difference feedback: ω(k) = (θ(k) − θ(k−1)) / T, 0 at the first epoch") {
  AttitudeFeedback f(gpsatt::RateSource::finite_difference, 0.5);
  CHECK(f.update(record(0, 0.3, 9.0, false)).omega_rad_s == 0.0);
  const auto e = f.update(record(500'000'000, 0.4, 9.0, false));
  CHECK(e.theta_rad == 0.4);
  CHECK(e.omega_rad_s == Approx((0.4 - 0.3) / 0.5).epsilon(1e-15));
}
