// Output files that never exist half-written: each is written under a temporary name in the
// output folder and renamed into place only when complete. A file abandoned (an exception,
// a failed or interrupted run) is removed, so the folder holds only finished files; the
// temporaries of a process that is gone (killed) are removed by the next command writing there.
// An output folder holds one kind of result, recognised from its files: a command refuses a
// folder holding another kind.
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

// What a folder holds, from its files: summary.json's schema (a run, a table study, a
// campaign's), campaign.json, sweep.csv or points/, build.json, tuned.yaml, .gpsatt-paper.
enum class FolderKind { none, run, campaign, sweep, lut_build, lut_study, tune, paper };
FolderKind folder_kind(const std::filesystem::path& folder);
// "a run's results (summary.json)", for messages.
std::string describe(FolderKind kind);
// Throws OutputError, naming what it holds, if the folder holds a result of another kind than
// `kind` (none: any kind is refused).
void check_folder_kind(const std::filesystem::path& folder, FolderKind kind);
// Removes the temporaries (.NAME.PID.partial, .gpsatt-write-test.PID, .data.PID) that a process
// no longer running left in the folder.
void remove_stale_temporaries(const std::filesystem::path& folder);

// Creates the folder (and parents) and checks it is writable; throws OutputError. With a kind,
// refuses a folder holding another kind of result first. Removes stale temporaries. On a failed
// run, keep() is not called and the destructor removes every folder it created, if empty.
class OutputFolder {
 public:
  explicit OutputFolder(const std::filesystem::path& folder);
  OutputFolder(const std::filesystem::path& folder, FolderKind kind);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;
  const std::filesystem::path& path() const { return folder_; }
  void keep() { keep_ = true; }
  // Whether this command made the folder.
  bool created() const { return !created_.empty(); }

 private:
  std::filesystem::path folder_;
  std::vector<std::filesystem::path> created_;  // deepest last
  bool keep_ = false;
};

}  // namespace gpsatt
