// A run's CSV output read back (identify, report, lut build --from): the header and the rows
// as text fields, whole or streamed row by row (a day's observations are too many to hold).
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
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

class CsvReader {
 public:
  // Opens the file and reads its header; throws InputError when it cannot be opened, is not a
  // regular file or holds more than max_bytes (streamed: by default no bound but its lines').
  explicit CsvReader(const std::filesystem::path& path,
                     std::uintmax_t max_bytes = std::numeric_limits<std::uintmax_t>::max());
  const std::vector<std::string>& header() const { return header_; }
  // The column's index; throws InputError naming the file when it is absent.
  std::size_t column(const std::string& name) const;
  // The next row into fields(); false at the end. Throws InputError (file:line) for a row
  // with another number of fields than the header.
  bool next();
  const std::vector<std::string>& fields() const { return fields_; }
  long line() const { return line_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  std::ifstream in_;
  std::vector<std::string> header_;
  std::vector<std::string> fields_;
  std::string text_;
  long line_ = 1;
};

}  // namespace gpsatt
