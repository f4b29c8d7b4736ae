// The shipped two-receiver RINEX recording (tests/data/real/static_1m_2024-06-24), cut and
// edited by the tests that need a smaller or a damaged copy of it.
#pragma once

#include <fstream>
#include <sstream>
#include <string>

namespace gpsatt::test {

inline const std::string kRealData =
    std::string(GPSATT_SOURCE_DIR) + "/tests/data/real/static_1m_2024-06-24";

// The header and the epochs [first, first + count) of an observation file, as text; `edit`
// sees each GPS line of those epochs (the epoch's index in the file, the line) and may change it.
template <class Edit>
std::string rinex_epochs(const std::string& path, int first, int count, Edit edit) {
  std::ifstream in(path);
  std::ostringstream out;
  bool header = true;
  int epoch = -1;
  for (std::string line; std::getline(in, line);) {
    if (header) {
      out << line << '\n';
      header = line.find("END OF HEADER") == std::string::npos;
      continue;
    }
    if (!line.empty() && line[0] == '>') ++epoch;
    if (epoch >= first + count) break;
    if (epoch < first) continue;
    if (line.rfind('G', 0) == 0) edit(epoch, line);
    out << line << '\n';
  }
  return out.str();
}

inline std::string rinex_epochs(const std::string& path, int first, int count) {
  return rinex_epochs(path, first, count, [](int, std::string&) {});
}

}  // namespace gpsatt::test
