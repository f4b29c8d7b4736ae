// RINEX 3.0x navigation files: the GPS broadcast ephemerides (models/gps/ephemeris.hpp).
// A record is "Gnn yyyy mm dd hh mm ss" (toc) with af0 af1 af2 in three 19-column fields, then
// 7 lines of 4 fields each after a 4-column indent (RINEX 3.04 Table A6); GLONASS and SBAS
// records have 3 such lines (GLONASS 4 from version 3.05), the others 7, all skipped. Numbers
// may have 'D' exponents; the spare and informational fields may be blank.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

#include "models/gps/ephemeris.hpp"
#include "models/gps/gps_constants.hpp"
#include "models/rinex/rinex_text.hpp"

namespace gpsatt {
namespace {

using namespace rinex;  // the readers' shared text helpers (rinex_text.hpp)

constexpr std::size_t kFieldWidth = 19;
constexpr int kGpsLines = 7;

int continuation_lines(char system, double version) {
  switch (system) {
    case 'G':
    case 'E':
    case 'C':
    case 'J':
    case 'I':
      return kGpsLines;
    case 'R':
      return version >= 3.05 ? 4 : 3;
    case 'S':
      return 3;
    default:
      return -1;
  }
}

// The GPS record's fields, by line (0: the toc line's af0 af1 af2) and position.
struct GpsFields {
  std::array<std::array<double, 4>, kGpsLines + 1> v{};
};

// Fields that may be blank (read as 0): codes on L2 and the L2 P flag (line 5), accuracy and
// IODC (line 6), transmission time and fit interval (line 7); the spares.
bool optional_field(int line, int k) {
  return (line == 5 && (k == 1 || k == 3)) || (line == 6 && (k == 0 || k == 3)) || line == 7;
}

const char* kNames[kGpsLines + 1][4] = {{"af0", "af1", "af2", ""},
                                        {"IODE", "Crs", "Delta n", "M0"},
                                        {"Cuc", "e", "Cus", "sqrt(A)"},
                                        {"Toe", "Cic", "OMEGA0", "Cis"},
                                        {"i0", "Crc", "omega", "OMEGA DOT"},
                                        {"IDOT", "codes on L2", "GPS week", "L2 P flag"},
                                        {"SV accuracy", "SV health", "TGD", "IODC"},
                                        {"transmission time", "fit interval", "spare", "spare"}};

BroadcastEphemeris gps_record(const GpsFields& f, const std::string& origin, int line, int prn,
                              const rinex::WeekTime& toc) {
  const auto& v = f.v;
  BroadcastEphemeris e;
  e.prn = prn;
  e.line = line;
  e.toc_s = toc.tow_s;
  e.af0 = v[0][0];
  e.af1 = v[0][1];
  e.af2 = v[0][2];
  e.crs = v[1][1];
  e.delta_n = v[1][2];
  e.m0 = v[1][3];
  e.cuc = v[2][0];
  e.e = v[2][1];
  e.cus = v[2][2];
  e.sqrt_a = v[2][3];
  e.toe_s = v[3][0];
  e.cic = v[3][1];
  e.omega0 = v[3][2];
  e.cis = v[3][3];
  e.i0 = v[4][0];
  e.crc = v[4][1];
  e.omega = v[4][2];
  e.omega_dot = v[4][3];
  e.idot = v[5][0];
  e.tgd = v[6][2];
  char name[8];
  std::snprintf(name, sizeof name, "G%02d", prn);
  const std::string sat(name);
  const auto whole = [&](double x, const char* what) {
    if (!(x >= 0.0 && x <= 1e6) || x != std::floor(x))
      fail(origin, line, sat + ": " + what + " is not a whole number in 0..1e6");
    return static_cast<int>(x);
  };
  e.iode = whole(v[1][0], "IODE");
  e.health = whole(v[6][1], "SV health");
  e.week = whole(v[5][2], "GPS week");
  if (!(e.toe_s >= 0.0 && e.toe_s < kSecondsPerWeek))
    fail(origin, line, sat + ": Toe outside the week");
  if (!(e.e >= 0.0 && e.e < 0.5)) fail(origin, line, sat + ": eccentricity outside [0, 0.5)");
  if (!(e.sqrt_a >= 4000.0 && e.sqrt_a <= 6000.0))
    fail(origin, line, sat + ": sqrt(A) outside a GPS orbit (4000..6000 m^1/2)");
  // The week goes with toe; a writer may have given toc's: toe within half a week of toc.
  const double since_toc =
      static_cast<double>(e.week - toc.week) * kSecondsPerWeek + (e.toe_s - e.toc_s);
  if (since_toc > 0.5 * kSecondsPerWeek) --e.week;
  if (since_toc < -0.5 * kSecondsPerWeek) ++e.week;
  if (std::abs(static_cast<double>(e.week - toc.week) * kSecondsPerWeek + (e.toe_s - e.toc_s)) >
      0.5 * kSecondsPerWeek)
    fail(origin, line,
         sat + ": Toe (GPS week " + std::to_string(e.week) + ") more than half a week from Toc");
  return e;
}

}  // namespace

RinexNavigation parse_rinex_nav(const std::string& text, const std::string& origin) {
  rinex::Lines lines(text);
  RinexNavigation nav;
  nav.path = origin;
  std::string_view line;
  if (!lines.next(line)) fail(origin, 1, "an empty file, not a RINEX navigation file");
  const rinex::VersionLine version = rinex::read_version_line(line, origin, 'N', "navigation");
  if (version.system != 'G' && version.system != 'M')
    fail(origin, 1,
         std::string("satellite system '") + version.system +
             "': gpsatt reads GPS (G) or mixed (M) navigation files");
  while (true) {
    if (!lines.next(line)) fail(origin, lines.number(), "the header has no END OF HEADER line");
    if (rinex::label(line) == "END OF HEADER") break;
  }
  nav.gps.reserve(text.size() / 640 + 1);
  while (lines.next(line)) {
    const int n = lines.number();
    if (blank(line)) continue;
    const char system = line[0];
    const int count = continuation_lines(system, version.version);
    if (count < 0)
      fail(origin, n,
           "expected a navigation record (a satellite such as 'G05 2024 ...'), got '" +
               shown(line) + "'");
    const std::string sat = shown(field(line, 0, 3));
    GpsFields f;
    rinex::WeekTime toc;
    int prn = 0;
    if (system == 'G') {
      prn = rinex::integer(field(line, 1, 2), origin, n, "satellite " + sat);
      if (prn < 1 || prn > 32) fail(origin, n, "satellite " + sat + ": PRN outside 1..32");
      if (line.size() < 23 || line[3] != ' ')
        fail(origin, n, sat + ": a record line too short for its date (Gnn yyyy mm dd hh mm ss)");
      const auto part = [&](std::size_t at, std::size_t width, const char* what) {
        return rinex::integer(field(line, at, width), origin, n, sat + " " + what);
      };
      toc = rinex::gps_week_time(part(4, 4, "year"), part(9, 2, "month"), part(12, 2, "day"),
                                 part(15, 2, "hour"), part(18, 2, "minute"), part(21, 2, "second"),
                                 origin, n);
      for (int k = 0; k < 3; ++k)
        f.v[0][static_cast<std::size_t>(k)] =
            rinex::number(field(line, 23 + kFieldWidth * static_cast<std::size_t>(k), kFieldWidth),
                          origin, n, sat + " " + kNames[0][k]);
    }
    for (int c = 1; c <= count; ++c) {
      if (!lines.next(line))
        fail(origin, lines.number(),
             "the file ends inside the record of " + sat + " (line " + std::to_string(n) + "), " +
                 std::to_string(count) + " lines expected after it");
      const int m = lines.number();
      if (!field(line, 0, 4).empty() && !blank(field(line, 0, 4)))
        fail(origin, m,
             "the record of " + sat + " (line " + std::to_string(n) + ") has " +
                 std::to_string(c - 1) + " of its " + std::to_string(count) +
                 " continuation lines (each starts with 4 blanks)");
      if (system != 'G') continue;
      for (int k = 0; k < 4; ++k) {
        const std::string_view text_field =
            field(line, 4 + kFieldWidth * static_cast<std::size_t>(k), kFieldWidth);
        double& value = f.v[static_cast<std::size_t>(c)][static_cast<std::size_t>(k)];
        if (blank(text_field) && optional_field(c, k)) continue;
        value = rinex::number(text_field, origin, m, sat + " " + kNames[c][k]);
      }
    }
    if (system == 'G') nav.gps.push_back(gps_record(f, origin, n, prn, toc));
  }
  if (nav.gps.empty())
    fail(origin, std::max(lines.number(), 1), "the file has no GPS navigation records");
  return nav;
}

RinexNavigation read_rinex_nav(const std::string& path) {
  return parse_rinex_nav(read_data_file(path, kMaxRinexNavBytes, "RINEX navigation file"), path);
}

}  // namespace gpsatt
