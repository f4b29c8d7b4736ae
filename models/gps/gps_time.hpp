// GPS time from a UTC date: weeks and seconds of week since 1980-01-06, with the leap seconds
// between UTC and GPS time. The C++20 UTC clock (leap seconds from the tz database) is not in
// g++ 12's library, so the table of IERS leap seconds since 1980 is here.
#pragma once

#include <optional>
#include <string>

namespace gpsatt {

struct GpsTime {
  int week = 0;
  double seconds_of_week = 0.0;
};

// "YYYY-MM-DDTHH:MM:SS" (UTC, seconds may have a fraction, optional trailing Z), on or after
// 1980-01-06; nothing if the text is not such a date.
std::optional<GpsTime> gps_time_from_utc(const std::string& date);

// GPS − UTC, s, at a UTC time given as seconds since 1980-01-06T00:00:00 UTC.
int gps_minus_utc_seconds(double utc_seconds_since_gps_epoch);

}  // namespace gpsatt
