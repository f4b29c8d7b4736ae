#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "models/controller.hpp"
#include "models/reference_profile.hpp"

using Catch::Matchers::WithinAbs;
using gpsatt::ReferenceParams;

TEST_CASE("reference profiles: constant, step, ramp, sinusoid") {
  ReferenceParams p;
  p.value_rad = 0.2;
  CHECK(gpsatt::reference_at(p, 100.0).theta_rad == 0.2);

  p.kind = ReferenceParams::Kind::step;
  p.final_rad = 0.5;
  p.time_s = 10.0;
  CHECK(gpsatt::reference_at(p, 9.999).theta_rad == 0.2);
  CHECK(gpsatt::reference_at(p, 10.0).theta_rad == 0.5);

  p.kind = ReferenceParams::Kind::ramp;
  p.rate_rad_s = 0.01;
  p.start_s = 10.0;
  p.stop_s = 30.0;
  CHECK(gpsatt::reference_at(p, 5.0).theta_rad == 0.2);
  CHECK(gpsatt::reference_at(p, 5.0).omega_rad_s == 0.0);
  CHECK_THAT(gpsatt::reference_at(p, 20.0).theta_rad, WithinAbs(0.3, 1e-15));
  CHECK(gpsatt::reference_at(p, 20.0).omega_rad_s == 0.01);
  CHECK_THAT(gpsatt::reference_at(p, 100.0).theta_rad, WithinAbs(0.4, 1e-15));
  CHECK(gpsatt::reference_at(p, 100.0).omega_rad_s == 0.0);

  p.kind = ReferenceParams::Kind::sinusoid;
  p.amplitude_rad = 0.1;
  p.frequency_hz = 0.01;
  p.phase_rad = 0.4;
  const double t = 12.3, h = 1e-5;
  const auto r = gpsatt::reference_at(p, t);
  CHECK_THAT(r.theta_rad,
             WithinAbs(0.2 + 0.1 * std::sin(2 * std::numbers::pi * 0.01 * t + 0.4), 1e-15));
  // The rate is the derivative of the angle (central difference, error O(h²)).
  const double numeric =
      (gpsatt::reference_at(p, t + h).theta_rad - gpsatt::reference_at(p, t - h).theta_rad) /
      (2 * h);
  CHECK_THAT(r.omega_rad_s, WithinAbs(numeric, 1e-10));
}

TEST_CASE("PD torque u = −kp (θ − θr) − kd (ω − ωr), with optional saturation") {
  gpsatt::PdControllerParams c{10.0, 226.0, 0.0};
  const double u = gpsatt::pd_torque_nm(c, {0.01, 0.002}, {0.004, 0.001});
  CHECK_THAT(u, WithinAbs(-10.0 * 0.006 - 226.0 * 0.001, 1e-15));
  c.max_torque_nm = 0.1;
  CHECK(gpsatt::pd_torque_nm(c, {0.01, 0.002}, {0.004, 0.001}) == -0.1);
  CHECK(gpsatt::pd_torque_nm(c, {-0.01, -0.002}, {0.004, 0.001}) == 0.1);
}
