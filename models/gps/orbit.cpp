#include "models/gps/orbit.hpp"

#include <cmath>

#include "models/gps/gps_constants.hpp"

namespace gpsatt {

double solve_kepler_from(double mean_anomaly, double e, double start) {
  double E = start;
  for (int i = 0; i < 30; ++i) {
    const double step = (E - e * std::sin(E) - mean_anomaly) / (1.0 - e * std::cos(E));
    E -= step;
    if (std::abs(step) < 1e-15) break;
  }
  return E;
}

double solve_kepler(double mean_anomaly, double e) {
  return solve_kepler_from(mean_anomaly, e, mean_anomaly);
}

GpsSatelliteOrbit::GpsSatelliteOrbit(const AlmanacEntry& entry, int start_week, double start_tow_s)
    : prn_(entry.prn),
      healthy_(entry.health == 0),
      e_(entry.eccentricity),
      a_(entry.sqrt_a_sqrt_m * entry.sqrt_a_sqrt_m),
      n_(std::sqrt(kGpsMu / (a_ * a_ * a_))),
      sqrt_one_minus_e2_(std::sqrt(1.0 - e_ * e_)),
      cos_i_(std::cos(entry.inclination_rad)),
      sin_i_(std::sin(entry.inclination_rad)),
      cos_w_(std::cos(entry.arg_perigee_rad)),
      sin_w_(std::sin(entry.arg_perigee_rad)),
      tk0_s_(static_cast<double>(start_week - entry.week) * kSecondsPerWeek +
             (start_tow_s - entry.toa_s)),
      m0_(entry.mean_anomaly_rad),
      raan0_(entry.raan_at_week_rad),
      raan_rate_(entry.raan_rate_rad_s),
      toa_s_(entry.toa_s) {}

Eigen::Vector3d GpsSatelliteOrbit::position_ecef(double t_s) {
  const double tk = tk0_s_ + t_s;
  const double mean_anomaly = m0_ + n_ * tk;
  double E, sin_e, cos_e;
  if (have_previous_) {
    // Advance the previous anomaly by dE = n dt / (1 − e cos E), then one Newton step.
    const double guess =
        previous_e_anomaly_ + n_ * (t_s - previous_t_s_) / (1.0 - e_ * previous_cos_e_);
    const double s = std::sin(guess), c = std::cos(guess);
    const double delta = -(guess - e_ * s - mean_anomaly) / (1.0 - e_ * c);
    E = guess + delta;
    if (std::abs(delta) < 1e-6) {
      // sin, cos of E from those of the guess: |δ| < 1e-6, the δ³ terms are below 1e-19.
      sin_e = s + delta * c - 0.5 * delta * delta * s;
      cos_e = c - delta * s - 0.5 * delta * delta * c;
    } else {
      // A long jump in time: the start was poor, so Newton goes on to convergence.
      E = solve_kepler_from(mean_anomaly, e_, E);
      sin_e = std::sin(E);
      cos_e = std::cos(E);
    }
  } else {
    E = solve_kepler(mean_anomaly, e_);
    sin_e = std::sin(E);
    cos_e = std::cos(E);
  }
  have_previous_ = true;
  previous_t_s_ = t_s;
  previous_e_anomaly_ = E;
  previous_cos_e_ = cos_e;

  const double denominator = 1.0 - e_ * cos_e;
  // True anomaly ν without atan2: sin ν and cos ν directly.
  const double sin_nu = sqrt_one_minus_e2_ * sin_e / denominator;
  const double cos_nu = (cos_e - e_) / denominator;
  // Argument of latitude Φ = ν + ω.
  const double cos_phi = cos_nu * cos_w_ - sin_nu * sin_w_;
  const double sin_phi = sin_nu * cos_w_ + cos_nu * sin_w_;
  const double r = a_ * denominator;
  const double x_orbit = r * cos_phi, y_orbit = r * sin_phi;
  const double raan = raan0_ + (raan_rate_ - kEarthRotationRate) * tk - kEarthRotationRate * toa_s_;
  const double cos_o = std::cos(raan), sin_o = std::sin(raan);
  return {x_orbit * cos_o - y_orbit * cos_i_ * sin_o, x_orbit * sin_o + y_orbit * cos_i_ * cos_o,
          y_orbit * sin_i_};
}

}  // namespace gpsatt
