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

  // ECEF position (m) at scenario time t.
  //
  // Calls at closely spaced times (the receiver's epochs) are cheap: the eccentric anomaly
  // and the node are kept as an anchor, evaluated in full at most every kAnchorSpanS, plus a
  // small offset x = E − E_a (and Ω − Ω_a) whose sine and cosine come from short series,
  // so no sin or cos is called between anchors and nothing accumulates (each call is
  // computed from the anchor afresh). Kepler's equation in x,
  //   x − e (sin E_a (cos x − 1) + cos E_a sin x) = M − M_a,
  // is solved by one Newton step from the previous call's offset advanced by the mean motion
  // (that start is off by about ½ e n² Δt² ≈ 1e-10 rad at 1 s; Newton squares that).
  Eigen::Vector3d position_ecef(double t_s);
  static constexpr double kAnchorSpanS = 64.0;

  int prn() const { return prn_; }
  bool healthy() const { return healthy_; }

 private:
  int prn_;
  bool healthy_;
  double e_, a_, n_, sqrt_one_minus_e2_;
  double cos_i_, sin_i_, cos_w_, sin_w_;
  double tk0_s_;  // t − toa at scenario time 0, s (across weeks)
  double m0_, raan0_, raan_rate_, toa_s_;
  void anchor(double t_s);

  bool anchored_ = false;
  double anchor_t_s_ = 0.0;
  double anchor_e_ = 0.0, anchor_sin_e_ = 0.0, anchor_cos_e_ = 1.0;
  double anchor_residual_ = 0.0;  // M_a − (E_a − e sin E_a), rounding only
  double anchor_sin_node_ = 0.0, anchor_cos_node_ = 1.0;
  double previous_t_s_ = 0.0;
  double previous_x_ = 0.0, previous_cos_e_ = 1.0;
};

// Kepler's equation E − e sin E = M by Newton from M, to machine precision (cold start).
double solve_kepler(double mean_anomaly, double eccentricity);
double solve_kepler_from(double mean_anomaly, double eccentricity, double start);

}  // namespace gpsatt
