// GPS satellite positions from almanac elements (IS-GPS-200 Table 20-IV, almanac form:
// no harmonic corrections, i = i0, no inclination rate).
#pragma once

#include <Eigen/Core>

#include "models/gps/almanac.hpp"

namespace gpsatt {

class GpsSatelliteOrbit {
 public:
  // `start_week`, `start_tow_s`: the GPS time of scenario time 0.
  GpsSatelliteOrbit(const AlmanacEntry& entry, int start_week, double start_tow_s);

  // ECEF position (m) at scenario time t. Kepler's equation is solved by Newton started from
  // the previous call's eccentric anomaly advanced by the mean motion: one iteration suffices
  // at 1 s steps (the start is off by about ½ e n² Δt² ≈ 1e-10 rad; Newton squares that).
  Eigen::Vector3d position_ecef(double t_s);

  int prn() const { return prn_; }
  bool healthy() const { return healthy_; }

 private:
  int prn_;
  bool healthy_;
  double e_, a_, n_, sqrt_one_minus_e2_;
  double cos_i_, sin_i_, cos_w_, sin_w_;
  double tk0_s_;  // t − toa at scenario time 0, s (across weeks)
  double m0_, raan0_, raan_rate_, toa_s_;
  bool have_previous_ = false;
  double previous_t_s_ = 0.0;
  double previous_e_anomaly_ = 0.0;
  double previous_cos_e_ = 1.0;
};

// Kepler's equation E − e sin E = M by Newton from M, to machine precision (cold start).
double solve_kepler(double mean_anomaly, double eccentricity);
double solve_kepler_from(double mean_anomaly, double eccentricity, double start);

}  // namespace gpsatt
