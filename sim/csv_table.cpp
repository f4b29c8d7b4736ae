#include "sim/csv_table.hpp"

#include <fstream>
#include <sstream>

#include "sim/yaml_reader.hpp"

namespace gpsatt {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

}  // namespace

int CsvTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return static_cast<int>(i);
  }
  return -1;
}

CsvTable read_csv_table(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in)
    throw InputError(path.string() + ": error: cannot open (not a run folder with a time series?)");
  CsvTable table;
  std::string line;
  std::getline(in, line);
  table.header = split(line);
  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    table.rows.push_back(split(line));
    if (table.rows.back().size() != table.header.size()) {
      throw InputError(path.string() + ":" + std::to_string(number) +
                       ": error: " + std::to_string(table.rows.back().size()) +
                       " fields, the header has " + std::to_string(table.header.size()));
    }
  }
  return table;
}

}  // namespace gpsatt
