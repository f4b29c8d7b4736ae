// Output files that never exist half-written: each is written under a temporary name in the
// output folder and renamed into place only when complete. A file abandoned (an exception,
// a failed run) is removed, so the folder holds only finished files.
#pragma once

#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>

namespace gpsatt {

class OutputFile {
 public:
  OutputFile(const std::filesystem::path& folder, const std::string& name);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  void write(std::string_view text);
  // Flushes, checks every write succeeded, renames to the final name. Throws on failure.
  void commit();

 private:
  std::filesystem::path final_path_;
  std::filesystem::path temporary_path_;
  std::FILE* file_ = nullptr;
  bool failed_ = false;
};

// Writes a whole file atomically.
void write_file_atomically(const std::filesystem::path& folder, const std::string& name,
                           std::string_view text);

// Creates the folder (and parents) and checks it is writable; throws with a clear message.
void prepare_output_folder(const std::filesystem::path& folder);

}  // namespace gpsatt
