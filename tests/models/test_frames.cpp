#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "models/frames.hpp"
#include "models/gps/gps_constants.hpp"

using Catch::Matchers::WithinAbs;

TEST_CASE("WGS-84 geodetic to ECEF and the ENU frame") {
  // The equator at the prime meridian, and the pole: closed forms.
  CHECK(
      (gpsatt::geodetic_to_ecef(0, 0, 100) - Eigen::Vector3d(gpsatt::kWgs84A + 100, 0, 0)).norm() <
      1e-9);
  const double b = gpsatt::kWgs84A * (1 - gpsatt::kWgs84F);
  CHECK(gpsatt::geodetic_to_ecef(std::numbers::pi / 2, 0, 0).z() == Approx(b).epsilon(1e-12));
  const double lat = 52.2183 * std::numbers::pi / 180, lon = 4.4203 * std::numbers::pi / 180;
  const Eigen::Matrix3d enu = gpsatt::enu_from_ecef(lat, lon);
  CHECK((enu * enu.transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-15);
  CHECK(enu.determinant() == Approx(1.0));
  // Up is the ellipsoid normal: the direction of a height change.
  const Eigen::Vector3d up =
      (gpsatt::geodetic_to_ecef(lat, lon, 1.0) - gpsatt::geodetic_to_ecef(lat, lon, 0.0));
  CHECK((enu * up - Eigen::Vector3d::UnitZ()).norm() < 1e-9);
}

TEST_CASE("the circular orbit's LVLH frame: orthonormal, right-handed, z up, x along track") {
  gpsatt::CircularOrbitParams orbit;
  orbit.altitude_m = 800e3;
  orbit.inclination_rad = 98.6 * std::numbers::pi / 180;
  orbit.raan_rad = 0.3;
  const auto a = gpsatt::circular_orbit_state(orbit, 100.0);
  const auto b = gpsatt::circular_orbit_state(orbit, 101.0);
  const Eigen::Matrix3d& r = a.reference_from_ecef;
  CHECK((r * r.transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-14);
  CHECK(r.determinant() == Approx(1.0));
  CHECK(a.receiver_ecef.norm() == Approx(gpsatt::kWgs84A + 800e3).epsilon(1e-14));
  CHECK((r.row(2).transpose() - a.receiver_ecef.normalized()).norm() < 1e-14);
  // In ECEF the motion is along track less the Earth's rotation (a few per cent).
  const Eigen::Vector3d motion = (b.receiver_ecef - a.receiver_ecef).normalized();
  CHECK(r.row(0).dot(motion) > 0.99);
}

TEST_CASE("the Earth blocks a line of sight below the limb") {
  const Eigen::Vector3d leo(gpsatt::kWgs84A + 800e3, 0, 0);
  CHECK(gpsatt::earth_blocks(leo, Eigen::Vector3d(-2.6e7, 0, 0), 100e3));       // opposite side
  CHECK_FALSE(gpsatt::earth_blocks(leo, Eigen::Vector3d(2.6e7, 0, 0), 100e3));  // overhead
  // Grazing: the tangent height of a ray along y from the LEO is its own altitude.
  CHECK_FALSE(gpsatt::earth_blocks(leo, leo + Eigen::Vector3d(0, 3e7, 0), 700e3));
  CHECK(gpsatt::earth_blocks(leo, leo + Eigen::Vector3d(0, 3e7, 0), 900e3));
}
