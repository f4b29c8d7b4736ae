// The check every reader of a user's file makes first (models/data_file.hpp), as the
// application's bad input: InputError, exit 2.
#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <string_view>

#include "models/data_file.hpp"
#include "sim/io/errors.hpp"

namespace gpsatt {

// InputError when `path` exists and is a folder, not a regular file, or over `max_bytes`.
inline void check_input_file(const std::filesystem::path& path, std::uintmax_t max_bytes,
                             std::string_view what) {
  try {
    check_data_file(path.string(), max_bytes, what);
  } catch (const DataFileError& e) {
    throw InputError(e.what());
  }
}

// The whole of a file, checked as above; InputError "PATH: error: cannot open the <what>" when
// it cannot be opened or read.
inline std::string read_input_file(const std::filesystem::path& path, std::uintmax_t max_bytes,
                                   std::string_view what) {
  try {
    return read_data_file(path.string(), max_bytes, what);
  } catch (const DataFileError& e) {
    throw InputError(e.what());
  }
}

// The bounds of the files gpsatt reads whole (a streamed file has no bound but its lines').
inline constexpr std::uintmax_t kMaxScenarioBytes = 64 * kMiB;
inline constexpr std::uintmax_t kMaxTableBytes = 256 * kMiB;
inline constexpr std::uintmax_t kMaxJsonBytes = 256 * kMiB;
inline constexpr std::uintmax_t kMaxCsvTableBytes = 2048 * kMiB;
inline constexpr std::uintmax_t kUnbounded = std::numeric_limits<std::uintmax_t>::max();

}  // namespace gpsatt
