#include "sim/io/csv_table.hpp"

#include "sim/io/yaml_reader.hpp"

namespace gpsatt {
namespace {

// Fields of one line (no allocation once `fields` has grown); a trailing comma ends with an
// empty field, and a carriage return is dropped.
void split(std::string& line, std::vector<std::string>& fields) {
  if (!line.empty() && line.back() == '\r') line.pop_back();
  fields.clear();
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    fields.emplace_back(line, start,
                        comma == std::string::npos ? std::string::npos : comma - start);
    if (comma == std::string::npos) return;
    start = comma + 1;
  }
}

}  // namespace

int CsvTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return static_cast<int>(i);
  }
  return -1;
}

CsvReader::CsvReader(const std::filesystem::path& path) : path_(path), in_(path) {
  if (!in_) throw InputError(path.string() + ": error: cannot open (not a run folder?)");
  std::getline(in_, text_);
  split(text_, header_);
}

std::size_t CsvReader::column(const std::string& name) const {
  for (std::size_t i = 0; i < header_.size(); ++i) {
    if (header_[i] == name) return i;
  }
  throw InputError(path_.string() + ":1: error: no column '" + name + "'");
}

bool CsvReader::next() {
  if (!std::getline(in_, text_)) return false;
  ++line_;
  split(text_, fields_);
  if (fields_.size() != header_.size()) {
    throw InputError(path_.string() + ":" + std::to_string(line_) +
                     ": error: " + std::to_string(fields_.size()) + " fields, the header has " +
                     std::to_string(header_.size()));
  }
  return true;
}

CsvTable read_csv_table(const std::filesystem::path& path) {
  CsvReader reader(path);
  CsvTable table;
  table.header = reader.header();
  while (reader.next()) table.rows.push_back(reader.fields());
  return table;
}

}  // namespace gpsatt
