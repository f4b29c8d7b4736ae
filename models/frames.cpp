#include "models/frames.hpp"

#include <cmath>

#include "models/gps/gps_constants.hpp"

namespace gpsatt {

Eigen::Vector3d geodetic_to_ecef(double lat, double lon, double h) {
  const double e2 = kWgs84F * (2.0 - kWgs84F);
  const double n = kWgs84A / std::sqrt(1.0 - e2 * std::sin(lat) * std::sin(lat));
  return {(n + h) * std::cos(lat) * std::cos(lon), (n + h) * std::cos(lat) * std::sin(lon),
          (n * (1.0 - e2) + h) * std::sin(lat)};
}

GroundSiteParams ecef_to_geodetic(const Eigen::Vector3d& r) {
  const double e2 = kWgs84F * (2.0 - kWgs84F);
  const double p = std::hypot(r.x(), r.y());
  GroundSiteParams g;
  g.longitude_rad = std::atan2(r.y(), r.x());
  double lat = std::atan2(r.z(), p * (1.0 - e2));
  for (int i = 0; i < 6; ++i) {
    const double n = kWgs84A / std::sqrt(1.0 - e2 * std::sin(lat) * std::sin(lat));
    g.height_m = p / std::cos(lat) - n;
    lat = std::atan2(r.z(), p * (1.0 - e2 * n / (n + g.height_m)));
  }
  g.latitude_rad = lat;
  return g;
}

Eigen::Matrix3d enu_from_ecef(double lat, double lon) {
  const double sl = std::sin(lat), cl = std::cos(lat), so = std::sin(lon), co = std::cos(lon);
  Eigen::Matrix3d r;
  r << -so, co, 0.0, -sl * co, -sl * so, cl, cl * co, cl * so, sl;
  return r;
}

PlatformState circular_orbit_state(const CircularOrbitParams& o, double t_s) {
  return CircularOrbit(o).state(t_s);
}

CircularOrbit::CircularOrbit(const CircularOrbitParams& o)
    : radius_(kWgs84A + o.altitude_m),
      mean_motion_(std::sqrt(kGpsMu / (radius_ * radius_ * radius_))),
      argument_of_latitude_rad_(o.argument_of_latitude_rad),
      cos_i_(std::cos(o.inclination_rad)),
      sin_i_(std::sin(o.inclination_rad)),
      cos_raan_(std::cos(o.raan_rad)),
      sin_raan_(std::sin(o.raan_rad)) {}

PlatformState CircularOrbit::state(double t_s) const {
  const double u = argument_of_latitude_rad_ + mean_motion_ * t_s;
  const double cu = std::cos(u), su = std::sin(u);
  const double ci = cos_i_, si = sin_i_, co = cos_raan_, so = sin_raan_;
  // Inertial (ECEF at t = 0): radial, along-track and normal unit vectors.
  const Eigen::Vector3d radial(co * cu - so * su * ci, so * cu + co * su * ci, su * si);
  const Eigen::Vector3d along(-co * su - so * cu * ci, -so * su + co * cu * ci, cu * si);
  const Eigen::Vector3d normal(so * si, -co * si, ci);
  // To ECEF: the Earth has turned by Ω̇e t since t = 0.
  const double g = kEarthRotationRate * t_s;
  const double cg = std::cos(g), sg = std::sin(g);
  Eigen::Matrix3d ecef_from_inertial;
  ecef_from_inertial << cg, sg, 0.0, -sg, cg, 0.0, 0.0, 0.0, 1.0;
  PlatformState state;
  state.receiver_ecef = ecef_from_inertial * (radius_ * radial);
  state.reference_from_ecef.row(0) = (ecef_from_inertial * along).transpose();
  state.reference_from_ecef.row(1) = (ecef_from_inertial * normal).transpose();
  state.reference_from_ecef.row(2) = (ecef_from_inertial * radial).transpose();
  return state;
}

bool earth_blocks(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double margin_m) {
  const Eigen::Vector3d d = to - from;
  const double t = std::clamp(-from.dot(d) / d.squaredNorm(), 0.0, 1.0);
  const double radius = kWgs84A + margin_m;
  return (from + t * d).squaredNorm() < radius * radius;
}

}  // namespace gpsatt
