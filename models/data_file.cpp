#include "models/data_file.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

namespace gpsatt {

void check_data_file(const std::string& path, std::uintmax_t max_bytes, std::string_view what) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (ec || !fs::exists(status)) return;
  const std::string role(what);
  if (fs::is_directory(status)) throw DataFileError(path + ": error: a folder, not a " + role);
  if (!fs::is_regular_file(status))
    throw DataFileError(path + ": error: not a regular file (a device or a pipe?); a " + role +
                        " must be a file");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (!ec && size > max_bytes)
    throw DataFileError(path + ": error: " + std::to_string((size + kMiB - 1) / kMiB) +
                        " MiB, more than a " + role + " may hold (" +
                        std::to_string(max_bytes / kMiB) + " MiB)");
}

std::string read_data_file(const std::string& path, std::uintmax_t max_bytes,
                           std::string_view what) {
  check_data_file(path, max_bytes, what);
  std::ifstream file(path, std::ios::binary);
  if (!file) throw DataFileError(path + ": error: cannot open the " + std::string(what));
  std::stringstream buffer;
  buffer << file.rdbuf();
  if (file.bad()) throw DataFileError(path + ": error: cannot read the " + std::string(what));
  return buffer.str();
}

}  // namespace gpsatt
