// GPS broadcast ephemerides: the records of a RINEX 3 navigation file
// (models/rinex/rinex_nav.cpp), the satellite position and clock by IS-GPS-200 Table 20-IV
// and 20.3.3.3.3.1, and the selection of the record to use at a time.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "models/data_file.hpp"
#include "models/gps/almanac.hpp"

namespace gpsatt {

inline constexpr std::uintmax_t kMaxRinexNavBytes = 64 * kMiB;

struct BroadcastEphemeris {
  int prn = 0;
  int week = 0;                      // GPS week of toe (full week)
  double toc_s = 0, toe_s = 0;       // seconds of week (toc within half a week of toe)
  double af0 = 0, af1 = 0, af2 = 0;  // s, s/s, s/s²
  double sqrt_a = 0, e = 0, i0 = 0, idot = 0, omega0 = 0, omega_dot = 0, omega = 0, m0 = 0,
         delta_n = 0;  // √m, -, rad, rad/s, rad, rad/s, rad, rad, rad/s
  double cuc = 0, cus = 0, crc = 0, crs = 0, cic = 0, cis = 0;  // rad, m
  double tgd = 0;                                               // s
  int health = 0;
  int iode = 0;
  int line = 0;  // where the record starts in its file
};

struct RinexNavigation {
  std::string path;
  std::vector<BroadcastEphemeris> gps;  // in file order
};

// RINEX 3.0x navigation files (GPS or mixed); other systems' records are skipped.
// DataFileError "file:line: error: ..." for anything else, or a file with no GPS record.
RinexNavigation read_rinex_nav(const std::string& path);
RinexNavigation parse_rinex_nav(const std::string& text, const std::string& origin);

// IS-GPS-200 Table 20-IV (user algorithm for ephemeris), ECEF at the GPS time (week, tow) —
// the time of transmission; t − toe taken across weeks.
Eigen::Vector3d broadcast_position_ecef(const BroadcastEphemeris& eph, int week, double tow_s);
// Satellite clock offset af0 + af1 dt + af2 dt² + relativistic F e √A sin E (s), dt = t − toc.
double broadcast_clock_offset_s(const BroadcastEphemeris& eph, int week, double tow_s);
// The healthy record of `prn` whose toe is nearest (week, tow) within max_age_s (default
// 4 h = 14400 s), or nullptr; of equally near records, the first in the file.
const BroadcastEphemeris* select_ephemeris(const RinexNavigation& nav, int prn, int week,
                                           double tow_s, double max_age_s = 14400.0);
// The same orbit as the almanac's (IS-GPS-200 almanac form: no harmonic corrections,
// delta_n = 0, idot = 0, toe = toc = toa): for writing an almanac as broadcast records.
BroadcastEphemeris ephemeris_from_almanac(const AlmanacEntry& entry);

}  // namespace gpsatt
