// An almanac orbit as broadcast (IS-GPS-200 20.3.3.4.3) Keplerian elements referred to any
// epoch toe, and the user algorithm that propagates them: what a RINEX navigation file holds
// and what a RINEX reader computes from it. The harmonic corrections, Δn, IDOT and af2 are zero
// (an almanac has none), so the propagation is the almanac's own (models/gps/orbit.hpp); this
// one is stateless and slower, for the RINEX output and its tests.
#pragma once

#include <Eigen/Core>

#include "models/gps/almanac.hpp"

namespace gpsatt {

struct BroadcastElements {
  int prn = 0;
  int health = 0;
  int toe_week = 0;     // full GPS week of toe (= toc)
  double toe_s = 0.0;   // seconds of that week
  double sqrt_a = 0.0;  // √m
  double eccentricity = 0.0;
  double inclination_rad = 0.0;
  double omega0_rad = 0.0;  // Ω0, longitude of the node at the start of week toe_week
  double omega_dot_rad_s = 0.0;
  double arg_perigee_rad = 0.0;
  double m0_rad = 0.0;  // mean anomaly at toe
  double af0_s = 0.0;   // clock at toc
  double af1_s_per_s = 0.0;
};

// The almanac's orbit and clock referred to toe = (week, toe_s): the same motion, M0 advanced by
// n Δt, Ω0 by Ω̇ Δt less Ω̇e × 604800 s a week crossed, af0 by af1 Δt.
BroadcastElements broadcast_from_almanac(const AlmanacEntry& almanac, int week, double toe_s);

// Seconds from toe to GPS time (week, seconds of week).
double seconds_from_toe(const BroadcastElements& e, int week, double seconds_of_week);

struct BroadcastState {
  Eigen::Vector3d position_ecef = Eigen::Vector3d::Zero();  // ECEF of the same instant
  double clock_s = 0.0;                                     // af0 + af1 (t − toc)
  double relativistic_s = 0.0;  // F e √A sin E, part of the transmitted signal's clock error
};

// The user algorithm at tk seconds from toe.
BroadcastState broadcast_state(const BroadcastElements& e, double tk_s);

}  // namespace gpsatt
