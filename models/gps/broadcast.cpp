#include "models/gps/broadcast.hpp"

#include <cmath>
#include <numbers>

#include "models/gps/gps_constants.hpp"
#include "models/gps/orbit.hpp"

namespace gpsatt {

BroadcastElements broadcast_from_almanac(const AlmanacEntry& a, int week, double toe_s) {
  BroadcastElements e;
  e.prn = a.prn;
  e.health = a.health;
  e.toe_week = week;
  e.toe_s = toe_s;
  e.sqrt_a = a.sqrt_a_sqrt_m;
  e.eccentricity = a.eccentricity;
  e.inclination_rad = a.inclination_rad;
  e.arg_perigee_rad = a.arg_perigee_rad;
  e.omega_dot_rad_s = a.raan_rate_rad_s;
  const double weeks = static_cast<double>(week - a.week);
  const double dt = weeks * kSecondsPerWeek + (toe_s - a.toa_s);
  const double semi_major = a.sqrt_a_sqrt_m * a.sqrt_a_sqrt_m;
  const double n = std::sqrt(kGpsMu / (semi_major * semi_major * semi_major));
  constexpr double two_pi = 2.0 * std::numbers::pi;
  // Ω = Ω0 + (Ω̇ − Ω̇e) tk − Ω̇e toe must stay the same function of absolute time.
  e.m0_rad = std::remainder(a.mean_anomaly_rad + n * dt, two_pi);
  e.omega0_rad = std::remainder(
      a.raan_at_week_rad + a.raan_rate_rad_s * dt - kEarthRotationRate * kSecondsPerWeek * weeks,
      two_pi);
  e.af0_s = a.af0_s + a.af1_s_per_s * dt;
  e.af1_s_per_s = a.af1_s_per_s;
  return e;
}

double seconds_from_toe(const BroadcastElements& e, int week, double seconds_of_week) {
  return static_cast<double>(week - e.toe_week) * kSecondsPerWeek + (seconds_of_week - e.toe_s);
}

BroadcastState broadcast_state(const BroadcastElements& e, double tk) {
  const double a = e.sqrt_a * e.sqrt_a;
  const double n = std::sqrt(kGpsMu / (a * a * a));
  const double E = solve_kepler(e.m0_rad + n * tk, e.eccentricity);
  const double sin_e = std::sin(E), cos_e = std::cos(E);
  const double denominator = 1.0 - e.eccentricity * cos_e;
  const double nu =
      std::atan2(std::sqrt(1.0 - e.eccentricity * e.eccentricity) * sin_e, cos_e - e.eccentricity);
  const double phi = nu + e.arg_perigee_rad;
  const double r = a * denominator;
  const double x = r * std::cos(phi), y = r * std::sin(phi);
  const double node =
      e.omega0_rad + (e.omega_dot_rad_s - kEarthRotationRate) * tk - kEarthRotationRate * e.toe_s;
  const double cos_o = std::cos(node), sin_o = std::sin(node);
  const double cos_i = std::cos(e.inclination_rad), sin_i = std::sin(e.inclination_rad);
  BroadcastState s;
  s.position_ecef = {x * cos_o - y * cos_i * sin_o, x * sin_o + y * cos_i * cos_o, y * sin_i};
  s.clock_s = e.af0_s + e.af1_s_per_s * tk;
  constexpr double kRelativityF = -4.442807633e-10;  // s/√m, IS-GPS-200 20.3.3.3.3.1
  s.relativistic_s = kRelativityF * e.eccentricity * e.sqrt_a * sin_e;
  return s;
}

}  // namespace gpsatt
