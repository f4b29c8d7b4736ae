// A tiny reader of the RINEX 3.04 files gpsatt writes (fixed columns), for the tests.
#pragma once

#include <cstdlib>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "models/gps/broadcast.hpp"

namespace gpsatt::test {

struct RinexSatellite {
  int prn = 0;
  std::array<double, 4> value{};  // C1C L1C D1C S1C
  std::array<char, 4> lli{};
  std::array<char, 4> ssi{};
};

struct RinexEpoch {
  std::string time;  // "yyyy mm dd hh mm ss.sssssss"
  std::vector<RinexSatellite> satellites;
};

struct RinexObservationFile {
  std::multimap<std::string, std::string> header;  // label → content (60 columns)
  std::vector<RinexEpoch> epochs;
  std::string first(const std::string& label) const {
    const auto it = header.find(label);
    if (it == header.end()) throw std::runtime_error("no header line " + label);
    return it->second;
  }
};

inline std::string rinex_label(const std::string& line) {
  std::string label = line.size() > 60 ? line.substr(60) : "";
  while (!label.empty() && label.back() == ' ') label.pop_back();
  return label;
}

inline RinexObservationFile read_rinex_observations(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  RinexObservationFile f;
  std::string line;
  while (std::getline(in, line)) {
    const std::string label = rinex_label(line);
    f.header.emplace(label, line.substr(0, 60));
    if (label == "END OF HEADER") break;
  }
  while (std::getline(in, line)) {
    if (line.empty() || line[0] != '>') throw std::runtime_error("not an epoch line: " + line);
    RinexEpoch e;
    e.time = line.substr(2, 27);
    const int count = std::atoi(line.substr(32, 3).c_str());
    for (int j = 0; j < count; ++j) {
      std::getline(in, line);
      RinexSatellite s;
      s.prn = std::atoi(line.substr(1, 2).c_str());
      for (std::size_t k = 0; k < 4; ++k) {
        s.value[k] = std::atof(line.substr(3 + 16 * k, 14).c_str());
        s.lli[k] = line[3 + 16 * k + 14];
        s.ssi[k] = line[3 + 16 * k + 15];
      }
      e.satellites.push_back(s);
    }
    f.epochs.push_back(e);
  }
  return f;
}

// The navigation file's records, back into elements.
inline std::vector<BroadcastElements> read_rinex_navigation(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::string line;
  while (std::getline(in, line) && rinex_label(line) != "END OF HEADER") {
  }
  std::vector<BroadcastElements> records;
  while (std::getline(in, line)) {
    std::array<double, 32> v{};
    for (std::size_t k = 0; k < 3; ++k) v[1 + k] = std::atof(line.substr(23 + 19 * k, 19).c_str());
    BroadcastElements e;
    e.prn = std::atoi(line.substr(1, 2).c_str());
    for (std::size_t row = 1; row < 8; ++row) {
      std::getline(in, line);
      for (std::size_t k = 0; k < 4 && 4 + 19 * k < line.size(); ++k)
        v[4 * row + k] = std::atof(line.substr(4 + 19 * k, 19).c_str());
    }
    e.af0_s = v[1];
    e.af1_s_per_s = v[2];
    e.m0_rad = v[7];
    e.eccentricity = v[9];
    e.sqrt_a = v[11];
    e.toe_s = v[12];
    e.omega0_rad = v[14];
    e.inclination_rad = v[16];
    e.arg_perigee_rad = v[18];
    e.omega_dot_rad_s = v[19];
    e.toe_week = static_cast<int>(v[22]);
    e.health = static_cast<int>(v[25]);
    records.push_back(e);
  }
  return records;
}

}  // namespace gpsatt::test
