#include "models/gps/almanac.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "models/gps/gps_constants.hpp"

namespace gpsatt {
namespace {

std::string read_text(const std::string& path) {
  return read_data_file(path, 16 * kMiB, "almanac file");
}

[[noreturn]] void fail(const std::string& origin, int line, const std::string& message) {
  throw DataFileError(origin + ":" + std::to_string(line) + ": error: " + message);
}

std::string trim(const std::string& s) {
  const auto begin = s.find_first_not_of(" \t\r");
  if (begin == std::string::npos) return "";
  const auto end = s.find_last_not_of(" \t\r");
  return s.substr(begin, end - begin + 1);
}

// A finite number, or an error naming the file, line and field.
double parse_number(const std::string& text, const std::string& origin, int line,
                    const std::string& field) {
  std::string t = trim(text);
  if (!t.empty() && t[0] == '+') t.erase(0, 1);
  double value = 0.0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), value);
  if (r.ec != std::errc() || r.ptr != t.data() + t.size() || t.empty()) {
    fail(origin, line, field + ": expected a number, got '" + trim(text) + "'");
  }
  if (!std::isfinite(value)) fail(origin, line, field + ": not a finite number");
  return value;
}

int parse_int(const std::string& text, const std::string& origin, int line,
              const std::string& field) {
  const double v = parse_number(text, origin, line, field);
  if (v != std::floor(v) || std::abs(v) > 1e6) {
    fail(origin, line, field + ": expected a whole number, got '" + trim(text) + "'");
  }
  return static_cast<int>(v);
}

void check_entry(const AlmanacEntry& e, const std::string& origin) {
  if (e.prn < 1 || e.prn > 32)
    fail(origin, e.line, "PRN " + std::to_string(e.prn) + " outside 1..32");
  if (e.eccentricity < 0.0 || e.eccentricity >= 0.1) {
    fail(origin, e.line, "PRN " + std::to_string(e.prn) + ": eccentricity outside [0, 0.1)");
  }
  if (e.sqrt_a_sqrt_m < 4000.0 || e.sqrt_a_sqrt_m > 6000.0) {
    fail(origin, e.line, "PRN " + std::to_string(e.prn) + ": sqrt(A) outside a GPS orbit");
  }
  if (e.toa_s < 0.0 || e.toa_s >= kSecondsPerWeek) {
    fail(origin, e.line,
         "PRN " + std::to_string(e.prn) + ": time of applicability outside the week");
  }
  if (e.week < 0) fail(origin, e.line, "PRN " + std::to_string(e.prn) + ": negative week");
}

void check_unique_prns(const Almanac& almanac, const std::string& origin) {
  for (std::size_t i = 0; i < almanac.satellites.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (almanac.satellites[i].prn == almanac.satellites[j].prn) {
        fail(origin, almanac.satellites[i].line,
             "PRN " + std::to_string(almanac.satellites[i].prn) + " again (first at line " +
                 std::to_string(almanac.satellites[j].line) + ")");
      }
    }
  }
}

}  // namespace

Almanac parse_yuma_almanac(const std::string& text, const std::string& origin) {
  // Fields by their label before the colon, with whitespace folded.
  enum Field { id, health, ecc, toa, incl, rate, sqrta, raan, argp, mean, af0, af1, week, count };
  const std::map<std::string, Field> labels = {{"ID", id},
                                               {"Health", health},
                                               {"Eccentricity", ecc},
                                               {"Time of Applicability(s)", toa},
                                               {"Orbital Inclination(rad)", incl},
                                               {"Rate of Right Ascen(r/s)", rate},
                                               {"SQRT(A) (m 1/2)", sqrta},
                                               {"Right Ascen at Week(rad)", raan},
                                               {"Argument of Perigee(rad)", argp},
                                               {"Mean Anom(rad)", mean},
                                               {"Af0(s)", af0},
                                               {"Af1(s/s)", af1},
                                               {"week", week}};
  const char* names[count] = {"ID",
                              "Health",
                              "Eccentricity",
                              "Time of Applicability",
                              "Orbital Inclination",
                              "Rate of Right Ascen",
                              "SQRT(A)",
                              "Right Ascen at Week",
                              "Argument of Perigee",
                              "Mean Anom",
                              "Af0",
                              "Af1",
                              "week"};
  Almanac almanac;
  almanac.source = origin;
  std::istringstream in(text);
  std::string raw;
  int line = 0;
  bool in_block = false;
  AlmanacEntry entry;
  bool seen[count] = {};
  const auto close_block = [&]() {
    if (!in_block) return;
    for (int f = 0; f < count; ++f) {
      if (!seen[f])
        fail(origin, entry.line, std::string("missing field '") + names[f] + "' in this block");
    }
    check_entry(entry, origin);
    almanac.satellites.push_back(entry);
    in_block = false;
  };
  while (std::getline(in, raw)) {
    ++line;
    const std::string l = trim(raw);
    if (l.empty()) continue;
    if (l.starts_with("****")) {
      close_block();
      in_block = true;
      entry = AlmanacEntry{};
      entry.line = line;
      std::fill(std::begin(seen), std::end(seen), false);
      continue;
    }
    const auto colon = l.find(':');
    if (colon == std::string::npos) fail(origin, line, "expected 'label: value', got '" + l + "'");
    if (!in_block) fail(origin, line, "a field before the first '****' block header");
    std::string label;
    for (const char c : l.substr(0, colon)) {
      if (c == ' ' || c == '\t') {
        if (!label.empty() && label.back() != ' ') label += ' ';
      } else {
        label += c;
      }
    }
    label = trim(label);
    const auto found = labels.find(label);
    if (found == labels.end()) fail(origin, line, "unknown YUMA field '" + label + "'");
    const std::string value = l.substr(colon + 1);
    const Field f = found->second;
    if (seen[f]) fail(origin, line, "field '" + label + "' given twice in one block");
    seen[f] = true;
    switch (f) {
      case id:
        entry.prn = parse_int(value, origin, line, label);
        break;
      case health:
        entry.health = parse_int(value, origin, line, label);
        break;
      case ecc:
        entry.eccentricity = parse_number(value, origin, line, label);
        break;
      case toa:
        entry.toa_s = parse_number(value, origin, line, label);
        break;
      case incl:
        entry.inclination_rad = parse_number(value, origin, line, label);
        break;
      case rate:
        entry.raan_rate_rad_s = parse_number(value, origin, line, label);
        break;
      case sqrta:
        entry.sqrt_a_sqrt_m = parse_number(value, origin, line, label);
        break;
      case raan:
        entry.raan_at_week_rad = parse_number(value, origin, line, label);
        break;
      case argp:
        entry.arg_perigee_rad = parse_number(value, origin, line, label);
        break;
      case mean:
        entry.mean_anomaly_rad = parse_number(value, origin, line, label);
        break;
      case af0:
        entry.af0_s = parse_number(value, origin, line, label);
        break;
      case af1:
        entry.af1_s_per_s = parse_number(value, origin, line, label);
        break;
      case week:
        entry.week = parse_int(value, origin, line, label);
        break;
      case count:
        break;
    }
  }
  close_block();
  if (almanac.satellites.empty())
    fail(origin, std::max(line, 1), "no almanac entries (not a YUMA file?)");
  check_unique_prns(almanac, origin);
  return almanac;
}

Almanac parse_sem_almanac(const std::string& text, const std::string& origin) {
  // Tokens with their line numbers: the SEM layout is a fixed sequence of numbers.
  std::vector<std::pair<std::string, int>> tokens;
  {
    std::istringstream in(text);
    std::string raw;
    int line = 0;
    bool first = true;
    while (std::getline(in, raw)) {
      ++line;
      std::istringstream words(raw);
      std::string w;
      int taken = 0;
      while (words >> w) {
        // The first line is "<count> <name>": the name is free text.
        if (first && taken == 1) break;
        tokens.emplace_back(w, line);
        ++taken;
      }
      if (taken > 0) first = false;
    }
  }
  std::size_t next = 0;
  const auto take = [&](const char* field) -> std::pair<std::string, int> {
    if (next >= tokens.size()) {
      fail(origin, tokens.empty() ? 1 : tokens.back().second,
           std::string("file ends where '") + field + "' was expected");
    }
    return tokens[next++];
  };
  const auto number = [&](const char* field) {
    const auto [t, l] = take(field);
    return parse_number(t, origin, l, field);
  };
  const auto integer = [&](const char* field) {
    const auto [t, l] = take(field);
    return parse_int(t, origin, l, field);
  };
  constexpr double semicircle = std::numbers::pi;
  Almanac almanac;
  almanac.source = origin;
  const int records = integer("number of records");
  if (records < 1 || records > 32) fail(origin, 1, "number of records outside 1..32");
  const int week = integer("week");
  const double toa = number("time of applicability");
  for (int r = 0; r < records; ++r) {
    AlmanacEntry e;
    e.line = next < tokens.size() ? tokens[next].second : 0;
    e.prn = integer("PRN");
    integer("SVN");
    integer("URA");
    e.eccentricity = number("eccentricity");
    e.inclination_rad = (0.30 + number("inclination offset")) * semicircle;
    e.raan_rate_rad_s = number("rate of right ascension") * semicircle;
    e.sqrt_a_sqrt_m = number("sqrt(A)");
    e.raan_at_week_rad = number("right ascension at week") * semicircle;
    e.arg_perigee_rad = number("argument of perigee") * semicircle;
    e.mean_anomaly_rad = number("mean anomaly") * semicircle;
    e.af0_s = number("af0");
    e.af1_s_per_s = number("af1");
    e.health = integer("health");
    integer("configuration");
    e.week = week;
    e.toa_s = toa;
    check_entry(e, origin);
    almanac.satellites.push_back(e);
  }
  if (next != tokens.size())
    fail(origin, tokens[next].second, "unexpected data after the last record");
  check_unique_prns(almanac, origin);
  return almanac;
}

Almanac read_yuma_almanac(const std::string& path) {
  return parse_yuma_almanac(read_text(path), path);
}
Almanac read_sem_almanac(const std::string& path) {
  return parse_sem_almanac(read_text(path), path);
}

void resolve_almanac_weeks(Almanac& almanac, int reference_week) {
  for (AlmanacEntry& e : almanac.satellites) {
    if (e.week >= 1024) continue;  // already a full week
    const int k = static_cast<int>(std::lround((reference_week - e.week) / 1024.0));
    e.week += 1024 * std::max(k, 0);
  }
}

Almanac walker_constellation(int week, double toa_s) {
  Almanac almanac;
  almanac.source = "builtin: Walker 24/6/1 at 55 deg";
  constexpr double deg = std::numbers::pi / 180.0;
  // Period of half a sidereal day: A = (μ (T / 2π)²)^(1/3).
  constexpr double period_s = 86164.0905 / 2.0;
  const double a = std::cbrt(kGpsMu * std::pow(period_s / (2.0 * std::numbers::pi), 2));
  for (int plane = 0; plane < 6; ++plane) {
    for (int slot = 0; slot < 4; ++slot) {
      AlmanacEntry e;
      e.prn = plane * 4 + slot + 1;
      e.inclination_rad = 55.0 * deg;
      e.sqrt_a_sqrt_m = std::sqrt(a);
      e.raan_at_week_rad = plane * 60.0 * deg;
      e.mean_anomaly_rad = std::remainder((slot * 90.0 + plane * 15.0) * deg, 2 * std::numbers::pi);
      e.week = week;
      e.toa_s = toa_s;
      almanac.satellites.push_back(e);
    }
  }
  return almanac;
}

}  // namespace gpsatt
