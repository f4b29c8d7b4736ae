#include "models/rinex/rinex_obs.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "models/rinex/rinex_text.hpp"

namespace gpsatt {
namespace {

using namespace rinex;  // the readers' shared text helpers (rinex_text.hpp)

constexpr std::size_t kObsStart = 3;   // after the satellite's "G05"
constexpr std::size_t kObsWidth = 16;  // F14.3, LLI, SSI
constexpr std::size_t kValueWidth = 14;

// The header, and the number of observation types of each system ('A'..'Z', -1: none).
struct Header {
  RinexObsHeader h;
  std::array<int, 26> counts;
  int gps_types_line = 0;
  Header() { counts.fill(-1); }
};

int& count_of(Header& header, char system) {
  return header.counts[static_cast<std::size_t>(system - 'A')];
}

bool is_system(char c) { return c >= 'A' && c <= 'Z'; }

Eigen::Vector3d three_numbers(std::string_view line, const std::string& origin, int n,
                              std::string_view what) {
  Eigen::Vector3d v;
  for (int k = 0; k < 3; ++k)
    v[k] = rinex::number(field(line, static_cast<std::size_t>(14 * k), 14), origin, n, what);
  return v;
}

// Reads the header; `lines` is left after END OF HEADER.
Header read_header(rinex::Lines& lines, const std::string& origin) {
  Header header;
  RinexObsHeader& h = header.h;
  h.time_system = "GPS";
  std::string_view line;
  if (!lines.next(line)) fail(origin, 1, "an empty file, not a RINEX observation file");
  const rinex::VersionLine version = rinex::read_version_line(line, origin, 'O', "observation");
  h.version = version.version;
  if (version.system != 'G' && version.system != 'M')
    fail(origin, 1,
         std::string("satellite system '") + version.system +
             "': gpsatt reads GPS (G) or mixed (M) observation files");
  char pending_system = 0;
  int pending = 0;  // types still to come on continuation lines
  std::vector<std::string>* pending_list = nullptr;
  std::vector<std::string> ignored;
  while (true) {
    if (!lines.next(line)) fail(origin, lines.number(), "the header has no END OF HEADER line");
    const int n = lines.number();
    const std::string_view label = rinex::label(line);
    const bool continuation = label == "SYS / # / OBS TYPES" && blank(field(line, 0, 1));
    if (pending > 0 && !continuation)
      fail(origin, n,
           std::string("the SYS / # / OBS TYPES of system ") + pending_system + " end " +
               std::to_string(pending) + " types short");
    if (label == "END OF HEADER") {
      h.header_lines = n;
      break;
    }
    if (label == "MARKER NAME") {
      h.marker_name = std::string(trim(field(line, 0, 60)));
    } else if (label == "REC # / TYPE / VERS") {
      h.receiver_type = std::string(trim(field(line, 20, 20)));
    } else if (label == "ANT # / TYPE") {
      h.antenna_type = std::string(trim(field(line, 20, 20)));
    } else if (label == "APPROX POSITION XYZ") {
      h.approx_position_ecef_m = three_numbers(line, origin, n, "APPROX POSITION XYZ");
    } else if (label == "ANTENNA: DELTA H/E/N") {
      h.antenna_delta_hen_m = three_numbers(line, origin, n, "ANTENNA: DELTA H/E/N");
    } else if (label == "INTERVAL") {
      h.interval_s = rinex::number(field(line, 0, 10), origin, n, "INTERVAL");
      if (h.interval_s < 0.0) fail(origin, n, "a negative INTERVAL");
    } else if (label == "SIGNAL STRENGTH UNIT") {
      h.snr_unit = std::string(trim(field(line, 0, 20)));
    } else if (label == "TIME OF FIRST OBS") {
      const std::string system(trim(field(line, 48, 3)));
      if (system == "GAL") {
        h.time_system = system;
      } else if (!system.empty() && system != "GPS") {
        fail(origin, n,
             "time system '" + shown(system) +
                 "' (TIME OF FIRST OBS): gpsatt reads epochs in GPS time (GPS, or GAL)");
      }
    } else if (label == "SYS / # / OBS TYPES") {
      if (!continuation) {
        pending_system = line[0];
        if (!is_system(pending_system))
          fail(origin, n, "SYS / # / OBS TYPES: '" + shown(field(line, 0, 1)) + "' is no system");
        if (count_of(header, pending_system) >= 0)
          fail(origin, n,
               std::string("SYS / # / OBS TYPES of system ") + pending_system + " given twice");
        pending = rinex::integer(field(line, 3, 3), origin, n, "number of observation types");
        if (pending < 1 || pending > 999)
          fail(origin, n, "number of observation types outside 1..999");
        count_of(header, pending_system) = pending;
        pending_list = &ignored;
        ignored.clear();
        if (pending_system == 'G') {
          pending_list = &h.gps_types;
          header.gps_types_line = n;
        }
      } else if (pending == 0) {
        fail(origin, n, "a SYS / # / OBS TYPES continuation line with no system before it");
      }
      for (int k = 0; k < 13 && pending > 0; ++k, --pending) {
        const std::string_view type = trim(field(line, 7 + 4 * static_cast<std::size_t>(k), 3));
        if (type.empty())
          fail(origin, n,
               std::string("SYS / # / OBS TYPES of system ") + pending_system + ": a blank type");
        pending_list->emplace_back(type);
      }
    }
  }
  if (count_of(header, 'G') < 0)
    fail(origin, h.header_lines, "no GPS observation types (no SYS / # / OBS TYPES line for G)");
  return header;
}

// Position of `code` among the GPS types, or -1.
int index_of(const std::vector<std::string>& types, const std::string& code) {
  const auto it = std::find(types.begin(), types.end(), code);
  return it == types.end() ? -1 : static_cast<int>(it - types.begin());
}

int required_index(const Header& header, const std::string& code, const char* role,
                   const std::string& origin) {
  const int i = index_of(header.h.gps_types, code);
  if (i < 0) {
    std::string list;
    for (const std::string& t : header.h.gps_types) list += (list.empty() ? "" : " ") + t;
    fail(origin, header.gps_types_line,
         "the GPS observation types (" + list + ") have no " + shown(code) + " (the " + role +
             " code); choose another code by key");
  }
  return i;
}

struct Wanted {
  int pseudorange, phase, snr, doppler;
};

// The value of observation `index` on a satellite line: NaN when blank or past its end. (The
// message is built only on a fault: this runs for every observation read.)
double value_at(std::string_view line, int index, const Header& header, const std::string& origin,
                int n) {
  if (index < 0) return std::numeric_limits<double>::quiet_NaN();
  const std::string_view text =
      field(line, kObsStart + kObsWidth * static_cast<std::size_t>(index), kValueWidth);
  if (blank(text)) return std::numeric_limits<double>::quiet_NaN();
  double value = 0.0;
  if (!rinex::parse_number(text, value))
    fail(origin, n,
         shown(field(line, 0, 3)) + " " + header.h.gps_types[static_cast<std::size_t>(index)] +
             ": expected a number, got '" + shown(text) + "'");
  return value;
}

// One satellite line: checked for its length, and read into `out` when it is GPS's.
bool read_satellite(std::string_view line, const Header& header, const Wanted& wanted,
                    const std::string& origin, int n, RinexSatelliteObs& out) {
  const char system = line.empty() ? ' ' : line[0];
  if (!is_system(system) || line.size() < 3)
    fail(origin, n,
         "expected a satellite's observations (such as 'G05 ...'), got '" + shown(line) + "'");
  const int types = header.counts[static_cast<std::size_t>(system - 'A')];
  if (types < 0)
    fail(origin, n,
         std::string("satellite ") + shown(field(line, 0, 3)) + ": system " + system +
             " has no observation types in the header");
  const std::size_t end = kObsStart + kObsWidth * static_cast<std::size_t>(types);
  if (line.size() > end && !blank(line.substr(end)))
    fail(origin, n,
         std::string("satellite ") + shown(field(line, 0, 3)) + ": more than the " +
             std::to_string(types) + " observations of system " + system);
  if (line.size() > kObsStart && line.size() < end) {
    // A line cut inside a value (not in its flags) is cut short, not blank.
    const std::size_t offset = (line.size() - kObsStart) % kObsWidth;
    const std::size_t start = line.size() - offset;
    if (offset > 0 && offset < kValueWidth && !blank(line.substr(start)))
      fail(origin, n,
           std::string("satellite ") + shown(field(line, 0, 3)) +
               ": the line ends inside an observation's value (cut short?)");
  }
  if (system != 'G') return false;
  out = RinexSatelliteObs{};
  const std::string_view prn = field(line, 1, 2);
  const bool digits =
      (prn[0] == ' ' || (prn[0] >= '0' && prn[0] <= '9')) && prn[1] >= '0' && prn[1] <= '9';
  out.prn = digits ? (prn[0] == ' ' ? 0 : 10 * (prn[0] - '0')) + (prn[1] - '0') : 0;
  if (out.prn < 1 || out.prn > 32)
    fail(origin, n, "satellite " + shown(field(line, 0, 3)) + ": not a GPS PRN 1..32");
  out.pseudorange_m = value_at(line, wanted.pseudorange, header, origin, n);
  out.phase_cycles = value_at(line, wanted.phase, header, origin, n);
  out.snr_dbhz = value_at(line, wanted.snr, header, origin, n);
  out.doppler_hz = value_at(line, wanted.doppler, header, origin, n);
  const std::string_view lli =
      field(line, kObsStart + kObsWidth * static_cast<std::size_t>(wanted.phase) + kValueWidth, 1);
  if (!lli.empty() && lli[0] != ' ') {
    if (lli[0] < '0' || lli[0] > '9')
      fail(origin, n,
           shown(field(line, 0, 3)) + " " +
               header.h.gps_types[static_cast<std::size_t>(wanted.phase)] +
               ": loss-of-lock indicator '" + shown(lli) + "' is not a digit");
    out.phase_lli = lli[0] - '0';
  }
  return true;
}

int two_digits(std::string_view line, std::size_t at, const std::string& origin, int n,
               const char* what) {
  return rinex::integer(field(line, at, 2), origin, n, what);
}

}  // namespace

RinexObservations parse_rinex_obs(const std::string& text, const std::string& origin,
                                  const RinexCodes& codes) {
  rinex::Lines lines(text);
  RinexObservations obs;
  obs.path = origin;
  const Header header = read_header(lines, origin);
  obs.header = header.h;
  const Wanted wanted{required_index(header, codes.pseudorange, "pseudorange", origin),
                      required_index(header, codes.phase, "carrier phase", origin),
                      index_of(header.h.gps_types, codes.snr),
                      index_of(header.h.gps_types, codes.doppler)};
  std::size_t records = 0;
  for (std::size_t p = text.find("\n>"); p != std::string::npos; p = text.find("\n>", p + 2))
    ++records;
  obs.epochs.reserve(records);

  std::string_view line;
  int previous_line = 0;
  while (lines.next(line)) {
    const int n = lines.number();
    if (blank(line)) continue;
    if (line[0] != '>')
      fail(origin, n, "expected an epoch record starting with '>', got '" + shown(line) + "'");
    const std::string_view flag_text = trim(field(line, 31, 1));
    const int flag = rinex::integer(flag_text, origin, n, "epoch flag");
    if (flag < 0 || flag > 6)
      fail(origin, n, "epoch flag " + std::to_string(flag) + " outside 0..6");
    const int count = rinex::integer(field(line, 32, 3), origin, n, "number of satellites");
    if (count < 0) fail(origin, n, "a negative number of satellites");
    if (flag >= 2) {
      // Event records: their count of special lines (2..5) or of satellites (6), skipped.
      for (int k = 0; k < count; ++k)
        if (!lines.next(line))
          fail(origin, lines.number(),
               "the file ends inside the event record of line " + std::to_string(n));
      continue;
    }
    RinexObsEpoch epoch;
    epoch.line = n;
    epoch.flag = flag;
    if (line.size() < 29 || line[1] != ' ')
      fail(origin, n, "an epoch record too short for its date (> yyyy mm dd hh mm ss.sssssss)");
    const int year = rinex::integer(field(line, 2, 4), origin, n, "epoch year");
    const int month = two_digits(line, 7, origin, n, "epoch month");
    const int day = two_digits(line, 10, origin, n, "epoch day");
    const int hour = two_digits(line, 13, origin, n, "epoch hour");
    const int minute = two_digits(line, 16, origin, n, "epoch minute");
    const double second = rinex::number(field(line, 18, 11), origin, n, "epoch second");
    const rinex::WeekTime t =
        rinex::gps_week_time(year, month, day, hour, minute, second, origin, n);
    epoch.week = t.week;
    epoch.tow_s = t.tow_s;
    if (!obs.epochs.empty()) {
      const RinexObsEpoch& last = obs.epochs.back();
      if (epoch.week < last.week || (epoch.week == last.week && epoch.tow_s <= last.tow_s)) {
        char when[64];
        std::snprintf(when, sizeof when, "week %d %.7f s", epoch.week, epoch.tow_s);
        fail(origin, n,
             std::string("epoch time ") + when + " is not after the previous epoch's (line " +
                 std::to_string(previous_line) + ")");
      }
    }
    const std::string_view clock = field(line, 41, 15);
    if (!blank(clock))
      epoch.clock_offset_s = rinex::number(clock, origin, n, "receiver clock offset");
    epoch.gps.reserve(static_cast<std::size_t>(std::min(count, 64)));
    std::uint64_t seen = 0;
    for (int k = 0; k < count; ++k) {
      if (!lines.next(line))
        fail(origin, lines.number(),
             "the file ends inside the epoch of line " + std::to_string(n) + " (" +
                 std::to_string(count) + " satellites listed, " + std::to_string(k) + " given)");
      const int m = lines.number();
      if (!line.empty() && line[0] == '>')
        fail(origin, m,
             "a new epoch record, but the epoch of line " + std::to_string(n) + " listed " +
                 std::to_string(count) + " satellites and gave " + std::to_string(k));
      RinexSatelliteObs sat;
      if (!read_satellite(line, header, wanted, origin, m, sat)) continue;
      const std::uint64_t bit = std::uint64_t{1} << sat.prn;
      if (seen & bit)
        fail(origin, m, "satellite " + shown(field(line, 0, 3)) + " twice in an epoch");
      seen |= bit;
      epoch.gps.push_back(sat);
    }
    previous_line = n;
    obs.epochs.push_back(std::move(epoch));
  }
  return obs;
}

RinexObservations read_rinex_obs(const std::string& path, const RinexCodes& codes) {
  return parse_rinex_obs(read_data_file(path, kMaxRinexObsBytes, "RINEX observation file"), path,
                         codes);
}

}  // namespace gpsatt
