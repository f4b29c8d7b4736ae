// The data files a user gives the truth models (almanacs, recorded error streams), and the
// check every reader of a user's file makes before it reads (the application's readers too):
// a regular file, of a bounded size, so that a folder, a device such as /dev/zero or a pipe
// is refused with its name rather than read for ever.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace gpsatt {

// A data file that cannot be used: the message starts "file:line: error:" (or "file: error:").
class DataFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr std::uintmax_t kMiB = 1024 * 1024;

// Throws DataFileError when `path` exists and is a folder, is not a regular file, or holds more
// than `max_bytes`; `what` names the file's role ("scenario file"). A path that does not exist
// passes: the reader's own open fails with its own message.
void check_data_file(const std::string& path, std::uintmax_t max_bytes, std::string_view what);

// The whole of a data file, checked as above; DataFileError "cannot open the <what>" when it
// cannot be opened or read.
std::string read_data_file(const std::string& path, std::uintmax_t max_bytes,
                           std::string_view what);

}  // namespace gpsatt
