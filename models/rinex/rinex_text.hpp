// Pieces shared by the RINEX 3 readers (models/rinex/rinex_obs.cpp, rinex_nav.cpp): lines as
// views of the file's text, fixed-column fields, numbers (a 'D' exponent accepted, NaN and
// infinity refused), the version line, and calendar dates in GPS time.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace gpsatt::rinex {

// Lines of a text without copying: '\n' or "\r\n" ends a line; numbered from 1.
class Lines {
 public:
  explicit Lines(std::string_view text) : text_(text) {}
  bool next(std::string_view& line);
  int number() const { return number_; }  // of the line last returned
 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  int number_ = 0;
};

[[noreturn]] void fail(const std::string& origin, int line, const std::string& message);

// Columns [begin, begin + width) of a line (0-based), cut at its end: "" past it.
std::string_view field(std::string_view line, std::size_t begin, std::size_t width);
std::string_view trim(std::string_view s);
inline bool blank(std::string_view s) { return trim(s).empty(); }
// A piece of a line for a message: trimmed, at most 40 characters, the unprintable as '?'.
std::string shown(std::string_view s);
// The header label, columns 61-80, trimmed.
inline std::string_view label(std::string_view line) { return trim(field(line, 60, 20)); }

// A finite number ("1.5", "-2.0D-03", "+3"); false for anything else.
bool parse_number(std::string_view text, double& value);
// The same, or DataFileError "origin:line: error: <what>: expected a number, got '...'".
double number(std::string_view text, const std::string& origin, int line, std::string_view what);
// A whole number within ±1e9.
int integer(std::string_view text, const std::string& origin, int line, std::string_view what);

// "RINEX VERSION / TYPE" on line 1: the version (columns 1-9), the file type (column 21) and
// the satellite system (column 41, blank read as 'G'). A RINEX 2 (or 4) file is refused, as
// is a file of another type: `type` 'O' or 'N', `role` "observation" or "navigation".
struct VersionLine {
  double version = 0.0;
  char system = 'G';
};
VersionLine read_version_line(std::string_view line, const std::string& origin, char type,
                              std::string_view role);

// GPS week and seconds of week of a calendar date and time in GPS time (no leap seconds).
// Refuses dates outside 1980-01-06 .. 2200 and fields out of range.
struct WeekTime {
  int week = 0;
  double tow_s = 0.0;
};
WeekTime gps_week_time(int year, int month, int day, int hour, int minute, double second,
                       const std::string& origin, int line);

}  // namespace gpsatt::rinex
