#include "sim/io/csv_table.hpp"

#include <istream>

#include "sim/io/input_file.hpp"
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

// One line into `text`, without its '\n'; false at the end of the file. A line is bounded
// (a CSV of ours has lines of a few hundred bytes): a longer one is an error at its line.
constexpr std::size_t kMaxLineBytes = 1 << 20;
bool read_line(std::istream& in, std::string& text, const std::filesystem::path& path, long line) {
  text.clear();
  std::streambuf* buffer = in.rdbuf();
  int c = buffer->sbumpc();
  if (c == std::char_traits<char>::eof()) return false;
  while (c != std::char_traits<char>::eof() && c != '\n') {
    if (text.size() >= kMaxLineBytes)
      throw InputError(path.string() + ":" + std::to_string(line) +
                       ": error: a line of more than 1 MiB: not a CSV file of gpsatt's");
    text.push_back(static_cast<char>(c));
    c = buffer->sbumpc();
  }
  return true;
}

}  // namespace

int CsvTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return static_cast<int>(i);
  }
  return -1;
}

CsvReader::CsvReader(const std::filesystem::path& path, std::uintmax_t max_bytes) : path_(path) {
  check_input_file(path, max_bytes, "CSV file");
  in_.open(path, std::ios::binary);
  if (!in_) throw InputError(path.string() + ": error: cannot open (not a run folder?)");
  read_line(in_, text_, path_, 1);
  split(text_, header_);
}

std::size_t CsvReader::column(const std::string& name) const {
  for (std::size_t i = 0; i < header_.size(); ++i) {
    if (header_[i] == name) return i;
  }
  throw InputError(path_.string() + ":1: error: no column '" + name + "'");
}

bool CsvReader::next() {
  if (!read_line(in_, text_, path_, line_ + 1)) return false;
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
  CsvReader reader(path, kMaxCsvTableBytes);  // held whole in memory: bounded
  CsvTable table;
  table.header = reader.header();
  while (reader.next()) table.rows.push_back(reader.fields());
  return table;
}

}  // namespace gpsatt
