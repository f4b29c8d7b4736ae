// GPS almanacs: YUMA and SEM readers, a built-in nominal constellation, and the resolution of
// the 1024-week rollover.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "models/data_file.hpp"

namespace gpsatt {

// One satellite's almanac, in SI units and radians (IS-GPS-200 20.3.3.5.1.2).
struct AlmanacEntry {
  int prn = 0;
  int health = 0;
  double eccentricity = 0.0;
  double toa_s = 0.0;             // time of applicability, seconds of its week
  double inclination_rad = 0.0;   // total inclination i0
  double raan_rate_rad_s = 0.0;   // Ω̇
  double sqrt_a_sqrt_m = 0.0;     // √A
  double raan_at_week_rad = 0.0;  // Ω0, at the start of the GPS week
  double arg_perigee_rad = 0.0;   // ω
  double mean_anomaly_rad = 0.0;  // M0 at toa
  double af0_s = 0.0;
  double af1_s_per_s = 0.0;
  int week = 0;  // as read (often modulo 1024), then the full GPS week
  int line = 0;  // where the entry starts in its file
};

struct Almanac {
  std::string source;  // file name, or "builtin: ..."
  std::vector<AlmanacEntry> satellites;
};

Almanac read_yuma_almanac(const std::string& path);
Almanac read_sem_almanac(const std::string& path);
// The same from text (tests, fuzzing); `origin` names it in messages.
Almanac parse_yuma_almanac(const std::string& text, const std::string& origin);
Almanac parse_sem_almanac(const std::string& text, const std::string& origin);

// Weeks below 1024 are modulo 1024: each becomes the full week nearest `reference_week`.
void resolve_almanac_weeks(Almanac& almanac, int reference_week);

// The built-in nominal constellation: Walker delta 24/6/1 at 55 deg inclination
// (six planes 60 deg apart, four satellites 90 deg apart in each, 15 deg phasing between
// adjacent planes), circular, semi-major axis for a half-sidereal-day period, PRNs 1–24,
// applicable at (week, toa).
Almanac walker_constellation(int week, double toa_s);

}  // namespace gpsatt
