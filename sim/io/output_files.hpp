// Output files that never exist half-written: each is written under a temporary name in the
// output folder and renamed into place only when complete. A file abandoned (an exception,
// a failed run) is removed, so the folder holds only finished files.
#pragma once

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "sim/io/errors.hpp"

namespace gpsatt {

class OutputFile {
 public:
  OutputFile(const std::filesystem::path& folder, const std::string& name);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  void write(std::string_view text);
  // Flushes, closes and checks every write succeeded (throws std::runtime_error otherwise).
  void finish();
  // Renames the finished file to its final name.
  void publish();
  void commit() {
    finish();
    publish();
  }

 private:
  std::filesystem::path final_path_;
  std::filesystem::path temporary_path_;
  std::FILE* file_ = nullptr;
  bool failed_ = false;
  bool finished_ = false;
};

// Writes a whole file atomically.
void write_file_atomically(const std::filesystem::path& folder, const std::string& name,
                           std::string_view text);

// Creates the folder (and parents) and checks it is writable; throws OutputError. On a failed
// run, release() is not called and the destructor removes every folder it created, if empty.
class OutputFolder {
 public:
  explicit OutputFolder(const std::filesystem::path& folder);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;
  const std::filesystem::path& path() const { return folder_; }
  void keep() { keep_ = true; }

 private:
  std::filesystem::path folder_;
  std::vector<std::filesystem::path> created_;  // deepest last
  bool keep_ = false;
};

}  // namespace gpsatt
