// Frames and platforms: WGS-84 geodetic to ECEF, the local ENU frame, a circular LEO orbit
// with its LVLH frame, and the Earth's shadow on a line of sight.
#pragma once

#include <Eigen/Core>

namespace gpsatt {

struct GroundSiteParams {
  double latitude_rad = 0.0;
  double longitude_rad = 0.0;
  double height_m = 0.0;
};

Eigen::Vector3d geodetic_to_ecef(double latitude_rad, double longitude_rad, double height_m);
// The inverse, to well below a millimetre (Bowring's start and a few fixed-point steps).
GroundSiteParams ecef_to_geodetic(const Eigen::Vector3d& ecef);
// Rows: east, north, up, in ECEF.
Eigen::Matrix3d enu_from_ecef(double latitude_rad, double longitude_rad);

// Where the antennas are and how the reference frame of the record is oriented, at one time.
struct PlatformState {
  Eigen::Vector3d receiver_ecef = Eigen::Vector3d::Zero();
  Eigen::Matrix3d reference_from_ecef = Eigen::Matrix3d::Identity();
};

// Circular orbit: `raan_rad` is the ECEF longitude of the ascending node at scenario time 0
// (the inertial frame is the ECEF frame at t = 0); no J2 precession.
struct CircularOrbitParams {
  double altitude_m = 800e3;
  double inclination_rad = 0.0;
  double raan_rad = 0.0;
  double argument_of_latitude_rad = 0.0;  // at t = 0
};

// LVLH reference frame: x along track, y orbit normal, z zenith (radial out). The body turns
// by θ about y, the orbit normal.
PlatformState circular_orbit_state(const CircularOrbitParams& orbit, double t_s);

// The same orbit with its constants computed once (the radius, the mean motion, the sines and
// cosines of the plane's angles), for a state every epoch: the same values, bit for bit.
class CircularOrbit {
 public:
  explicit CircularOrbit(const CircularOrbitParams& orbit);
  PlatformState state(double t_s) const;

 private:
  double radius_, mean_motion_, argument_of_latitude_rad_;
  double cos_i_, sin_i_, cos_raan_, sin_raan_;
};

// True if the Earth (radius + `margin_m`, a sphere) lies between the two points.
bool earth_blocks(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double margin_m);

}  // namespace gpsatt
