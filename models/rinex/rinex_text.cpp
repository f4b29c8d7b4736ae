#include "models/rinex/rinex_text.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

#include "models/data_file.hpp"

namespace gpsatt::rinex {

bool Lines::next(std::string_view& line) {
  if (pos_ >= text_.size()) return false;
  std::size_t end = text_.find('\n', pos_);
  if (end == std::string_view::npos) end = text_.size();
  line = text_.substr(pos_, end - pos_);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  pos_ = end + 1;
  ++number_;
  return true;
}

void fail(const std::string& origin, int line, const std::string& message) {
  throw DataFileError(origin + ":" + std::to_string(line) + ": error: " + message);
}

std::string_view field(std::string_view line, std::size_t begin, std::size_t width) {
  if (begin >= line.size()) return {};
  return line.substr(begin, width);
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

bool parse_number(std::string_view text, double& value) {
  text = trim(text);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  // A bounded copy, 'D' exponents as 'E'; letters other than an exponent's are refused here
  // (from_chars would read "nan" and "inf").
  char buffer[64];
  if (text.empty() || text.size() >= sizeof buffer) return false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    char c = text[i];
    if (c == 'D' || c == 'd') c = 'E';
    const bool allowed =
        (c >= '0' && c <= '9') || c == '.' || c == '-' || c == '+' || c == 'E' || c == 'e';
    if (!allowed) return false;
    buffer[i] = c;
  }
  const auto r = std::from_chars(buffer, buffer + text.size(), value);
  return r.ec == std::errc() && r.ptr == buffer + text.size() && std::isfinite(value);
}

double number(std::string_view text, const std::string& origin, int line, std::string_view what) {
  double value = 0.0;
  if (!parse_number(text, value))
    fail(origin, line, std::string(what) + ": expected a number, got '" + shown(text) + "'");
  return value;
}

int integer(std::string_view text, const std::string& origin, int line, std::string_view what) {
  const double v = number(text, origin, line, what);
  if (v != std::floor(v) || std::abs(v) > 1e9)
    fail(origin, line, std::string(what) + ": expected a whole number, got '" + shown(text) + "'");
  return static_cast<int>(v);
}

VersionLine read_version_line(std::string_view line, const std::string& origin, char type,
                              std::string_view role) {
  const std::string kind = std::string(role) + " file";
  if (label(line) != "RINEX VERSION / TYPE")
    fail(origin, 1, "not a RINEX " + kind + " (line 1 is not its RINEX VERSION / TYPE line)");
  VersionLine v;
  const std::string_view version_text = trim(field(line, 0, 9));
  v.version = number(version_text, origin, 1, "RINEX version");
  const char file_type = field(line, 20, 1).empty() ? ' ' : line[20];
  if (v.version < 3.0 || v.version >= 4.0) {
    char text[32];
    std::snprintf(text, sizeof text, "%.2f", v.version);
    fail(origin, 1,
         "RINEX " + std::string(text) + " " + kind +
             ": gpsatt reads RINEX 3 (convert it, e.g. with gfzrnx or RTKLIB's convbin)");
  }
  if (file_type != type)
    fail(origin, 1,
         std::string("RINEX file type '") + file_type + "', not '" + type + "' (a " + kind + ")");
  const std::string_view system = trim(field(line, 40, 1));
  v.system = system.empty() ? 'G' : system[0];
  return v;
}

namespace {
// Days from 1970-01-01 of a proleptic Gregorian date (H. Hinnant's days_from_civil).
long days_from_civil(long y, long m, long d) {
  y -= m <= 2 ? 1 : 0;
  const long era = (y >= 0 ? y : y - 399) / 400;
  const long yoe = y - era * 400;
  const long doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const long doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + doe - 719468;
}
bool leap(int y) { return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0; }
}  // namespace

WeekTime gps_week_time(int year, int month, int day, int hour, int minute, double second,
                       const std::string& origin, int line) {
  static constexpr int kDays[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  if (year < 1980 || year > 2200 || month < 1 || month > 12 || day < 1 ||
      day > kDays[month - 1] + (month == 2 && leap(year) ? 1 : 0) || hour < 0 || hour > 23 ||
      minute < 0 || minute > 59 || !(second >= 0.0 && second < 61.0))
    fail(origin, line, "not a valid date and time");
  const long days = days_from_civil(year, month, day) - days_from_civil(1980, 1, 6);
  if (days < 0) fail(origin, line, "a date before the GPS epoch (1980-01-06)");
  WeekTime t;
  t.week = static_cast<int>(days / 7);
  t.tow_s = static_cast<double>(days % 7) * 86400.0 + hour * 3600.0 + minute * 60.0 + second;
  return t;
}

std::string shown(std::string_view s) {
  std::string out(trim(s).substr(0, 40));
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) c = '?';
  return out;
}

}  // namespace gpsatt::rinex
