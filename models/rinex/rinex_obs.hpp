// RINEX 3.0x observation files (GPS-only or mixed): the header and, for each epoch, the GPS
// satellites' pseudorange, carrier phase, signal strength and Doppler of the chosen codes.
// Other systems' satellites are read for their lengths and dropped.
//
// Layout (RINEX 3.04 §5, Table A2-A3): header labels in columns 61-80; an epoch record
// "> yyyy mm dd hh mm ss.sssssss  f nnn      clock-offset" then one line per satellite,
// "Gnn" followed by 16 columns per observation type of the satellite's system (F14.3 value,
// the loss-of-lock digit, the signal-strength digit); a line cut short is blank to its end.
// Event records (flags 2-5) and cycle-slip records (6) are skipped with their lines.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "models/data_file.hpp"

namespace gpsatt {

inline constexpr std::uintmax_t kMaxRinexObsBytes = 512 * kMiB;

// The GPS observation codes to read (RINEX 3 three-character codes).
struct RinexCodes {
  std::string pseudorange = "C1C", phase = "L1C", snr = "S1C", doppler = "D1C";
};

struct RinexSatelliteObs {
  int prn = 0;  // GPS PRN 1..32 (only GPS 'G' satellites are kept)
  double pseudorange_m = std::numeric_limits<double>::quiet_NaN();  // NaN where blank or absent
  double phase_cycles = std::numeric_limits<double>::quiet_NaN();
  double snr_dbhz = std::numeric_limits<double>::quiet_NaN();
  double doppler_hz = std::numeric_limits<double>::quiet_NaN();
  int phase_lli = 0;  // the LLI digit of the phase (bit 0: possible slip), 0 if blank
};

struct RinexObsEpoch {
  int week = 0;  // GPS time of the epoch (time system GPS; GAL read as GPS; others refused)
  double tow_s = 0.0;
  int flag = 0;  // 0 ok, 1 power failure before the epoch (flags 2..6 are skipped)
  double clock_offset_s = std::numeric_limits<double>::quiet_NaN();  // receiver clock offset
  int line = 0;                        // line of the epoch's '>' record
  std::vector<RinexSatelliteObs> gps;  // GPS satellites only, in file order
};

struct RinexObsHeader {
  double version = 0.0;
  std::string marker_name, receiver_type, antenna_type;
  Eigen::Vector3d approx_position_ecef_m = Eigen::Vector3d::Zero();  // zero if absent
  Eigen::Vector3d antenna_delta_hen_m = Eigen::Vector3d::Zero();
  double interval_s = 0.0;             // 0 if absent
  std::vector<std::string> gps_types;  // GPS "SYS / # / OBS TYPES", continuation lines joined
  std::string snr_unit;                // "DBHZ" or "" (SIGNAL STRENGTH UNIT)
  std::string time_system;             // of TIME OF FIRST OBS: "GPS" (also when blank) or "GAL"
  int header_lines = 0;                // the line of END OF HEADER
};

struct RinexObservations {
  std::string path;
  RinexObsHeader header;
  std::vector<RinexObsEpoch> epochs;
};

// DataFileError "file:line: error: ..." for a file that is not RINEX 3 observations, lacks the
// GPS pseudorange or phase code asked for, is cut short, or has epochs out of time order.
RinexObservations read_rinex_obs(const std::string& path, const RinexCodes& codes);
// The same from text (tests, fuzzing); `origin` names it in messages.
RinexObservations parse_rinex_obs(const std::string& text, const std::string& origin,
                                  const RinexCodes& codes);

}  // namespace gpsatt
