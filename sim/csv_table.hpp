// A run's CSV output read back (identify, report): the header and the rows as text fields.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace gpsatt {

struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int column(const std::string& name) const;  // −1 when absent
};

// Throws InputError when the file cannot be opened or a row has the wrong number of fields.
CsvTable read_csv_table(const std::filesystem::path& path);

}  // namespace gpsatt
