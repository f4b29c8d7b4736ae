#include "models/gps/gps_time.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "models/gps/gps_constants.hpp"

namespace gpsatt {
namespace {

using std::chrono::day;
using std::chrono::month;
using std::chrono::sys_days;
using std::chrono::year;

double seconds_since_gps_epoch(int y, unsigned m, unsigned d) {
  const sys_days epoch = year{1980} / month{1} / day{6};
  const sys_days date = year{y} / month{m} / day{d};
  return static_cast<double>((date - epoch).count()) * 86400.0;
}

}  // namespace

int gps_minus_utc_seconds(double utc) {
  // Dates (UTC) from which GPS − UTC took each value.
  static const struct {
    int y;
    unsigned m;
    int offset;
  } steps[] = {{1981, 7, 1},  {1982, 7, 2},  {1983, 7, 3},  {1985, 7, 4},  {1988, 1, 5},
               {1990, 1, 6},  {1991, 1, 7},  {1992, 7, 8},  {1993, 7, 9},  {1994, 7, 10},
               {1996, 1, 11}, {1997, 7, 12}, {1999, 1, 13}, {2006, 1, 14}, {2009, 1, 15},
               {2012, 7, 16}, {2015, 7, 17}, {2017, 1, 18}};
  int offset = 0;
  for (const auto& s : steps) {
    if (utc >= seconds_since_gps_epoch(s.y, s.m, 1)) offset = s.offset;
  }
  return offset;
}

std::optional<GpsTime> gps_time_from_utc(const std::string& date) {
  int y = 0, mo = 0, d = 0, h = 0, mi = 0, consumed = 0;
  double s = 0.0;
  if (std::sscanf(date.c_str(), "%4d-%2d-%2dT%2d:%2d:%lf%n", &y, &mo, &d, &h, &mi, &s, &consumed) !=
      6) {
    return std::nullopt;
  }
  const std::string rest = date.substr(static_cast<std::size_t>(consumed));
  if (!(rest.empty() || rest == "Z")) return std::nullopt;
  const std::chrono::year_month_day ymd{year{y}, month{static_cast<unsigned>(mo)},
                                        day{static_cast<unsigned>(d)}};
  if (!ymd.ok() || h < 0 || h > 23 || mi < 0 || mi > 59 || s < 0.0 || s >= 60.0)
    return std::nullopt;
  const double utc =
      seconds_since_gps_epoch(y, static_cast<unsigned>(mo), static_cast<unsigned>(d)) + h * 3600.0 +
      mi * 60.0 + s;
  if (utc < 0.0) return std::nullopt;
  const double gps = utc + gps_minus_utc_seconds(utc);
  GpsTime t;
  t.week = static_cast<int>(std::floor(gps / kSecondsPerWeek));
  t.seconds_of_week = gps - t.week * kSecondsPerWeek;
  return t;
}

}  // namespace gpsatt
