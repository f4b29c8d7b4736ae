#include "models/gps/ephemeris.hpp"

#include <cmath>
#include <numbers>

#include "models/gps/gps_constants.hpp"
#include "models/gps/orbit.hpp"

namespace gpsatt {
namespace {

constexpr double kRelativisticF = -4.442807633e-10;  // s/√m, IS-GPS-200 20.3.3.3.3.1
constexpr double kHalfWeek = 0.5 * kSecondsPerWeek;

// t − toe, s, across weeks.
double since_toe(const BroadcastEphemeris& eph, int week, double tow_s) {
  return static_cast<double>(week - eph.week) * kSecondsPerWeek + (tow_s - eph.toe_s);
}

// The eccentric anomaly at t − toe = tk.
double eccentric_anomaly(const BroadcastEphemeris& eph, double tk) {
  const double a = eph.sqrt_a * eph.sqrt_a;
  const double n = std::sqrt(kGpsMu / (a * a * a)) + eph.delta_n;
  const double mean_anomaly = std::remainder(eph.m0 + n * tk, 2.0 * std::numbers::pi);
  return solve_kepler(mean_anomaly, eph.e);
}

}  // namespace

Eigen::Vector3d broadcast_position_ecef(const BroadcastEphemeris& eph, int week, double tow_s) {
  const double tk = since_toe(eph, week, tow_s);
  const double a = eph.sqrt_a * eph.sqrt_a;
  const double big_e = eccentric_anomaly(eph, tk);
  const double nu =
      std::atan2(std::sqrt(1.0 - eph.e * eph.e) * std::sin(big_e), std::cos(big_e) - eph.e);
  const double phi = nu + eph.omega;
  const double sin_2phi = std::sin(2.0 * phi), cos_2phi = std::cos(2.0 * phi);
  const double u = phi + eph.cus * sin_2phi + eph.cuc * cos_2phi;
  const double r = a * (1.0 - eph.e * std::cos(big_e)) + eph.crs * sin_2phi + eph.crc * cos_2phi;
  const double i = eph.i0 + eph.idot * tk + eph.cis * sin_2phi + eph.cic * cos_2phi;
  const double x_orbit = r * std::cos(u), y_orbit = r * std::sin(u);
  const double node =
      eph.omega0 + (eph.omega_dot - kEarthRotationRate) * tk - kEarthRotationRate * eph.toe_s;
  const double cos_o = std::cos(node), sin_o = std::sin(node);
  const double cos_i = std::cos(i), sin_i = std::sin(i);
  return {x_orbit * cos_o - y_orbit * cos_i * sin_o, x_orbit * sin_o + y_orbit * cos_i * cos_o,
          y_orbit * sin_i};
}

double broadcast_clock_offset_s(const BroadcastEphemeris& eph, int week, double tow_s) {
  // toc's week: that of toe, or the one before or after when toc is across a week's end.
  int toc_week = eph.week;
  if (eph.toc_s - eph.toe_s > kHalfWeek) --toc_week;
  if (eph.toe_s - eph.toc_s > kHalfWeek) ++toc_week;
  const double dt = static_cast<double>(week - toc_week) * kSecondsPerWeek + (tow_s - eph.toc_s);
  const double big_e = eccentric_anomaly(eph, since_toe(eph, week, tow_s));
  return eph.af0 + eph.af1 * dt + eph.af2 * dt * dt +
         kRelativisticF * eph.e * eph.sqrt_a * std::sin(big_e);
}

const BroadcastEphemeris* select_ephemeris(const RinexNavigation& nav, int prn, int week,
                                           double tow_s, double max_age_s) {
  const BroadcastEphemeris* best = nullptr;
  double best_age = 0.0;
  for (const BroadcastEphemeris& eph : nav.gps) {
    if (eph.prn != prn || eph.health != 0) continue;
    const double age = std::abs(since_toe(eph, week, tow_s));
    if (age <= max_age_s && (best == nullptr || age < best_age)) {
      best = &eph;
      best_age = age;
    }
  }
  return best;
}

BroadcastEphemeris ephemeris_from_almanac(const AlmanacEntry& entry) {
  BroadcastEphemeris eph;
  eph.prn = entry.prn;
  eph.week = entry.week;
  eph.toc_s = entry.toa_s;
  eph.toe_s = entry.toa_s;
  eph.af0 = entry.af0_s;
  eph.af1 = entry.af1_s_per_s;
  eph.sqrt_a = entry.sqrt_a_sqrt_m;
  eph.e = entry.eccentricity;
  eph.i0 = entry.inclination_rad;
  eph.omega0 = entry.raan_at_week_rad;
  eph.omega_dot = entry.raan_rate_rad_s;
  eph.omega = entry.arg_perigee_rad;
  eph.m0 = entry.mean_anomaly_rad;
  eph.health = entry.health;
  eph.line = entry.line;
  return eph;
}

}  // namespace gpsatt
