#include "sim/io/output_files.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>

namespace gpsatt {

OutputFile::OutputFile(const std::filesystem::path& folder, const std::string& name)
    : final_path_(folder / name),
      // Unique per process, so two runs writing into one folder do not share a temporary.
      temporary_path_(folder / ("." + name + "." + std::to_string(::getpid()) + ".partial")) {
  file_ = std::fopen(temporary_path_.c_str(), "wb");
  if (file_ == nullptr) {
    throw std::runtime_error("cannot write " + final_path_.string() + ": " + std::strerror(errno));
  }
  static_cast<void>(std::setvbuf(file_, nullptr, _IOFBF, 1 << 16));
}

OutputFile::~OutputFile() {
  if (file_ != nullptr) std::fclose(file_);
  std::error_code ignored;
  std::filesystem::remove(temporary_path_, ignored);  // nothing left if published
}

void OutputFile::write(std::string_view text) {
  if (std::fwrite(text.data(), 1, text.size(), file_) != text.size()) failed_ = true;
}

void OutputFile::finish() {
  if (finished_) return;
  const bool flushed = std::fflush(file_) == 0 && !std::ferror(file_);
  const int close_status = std::fclose(file_);
  file_ = nullptr;
  if (failed_ || !flushed || close_status != 0) {
    throw std::runtime_error("cannot write " + final_path_.string() + " (disk full?)");
  }
  finished_ = true;
}

void OutputFile::publish() {
  if (!finished_) finish();
  std::error_code error;
  std::filesystem::rename(temporary_path_, final_path_, error);
  if (error) throw std::runtime_error("cannot rename into " + final_path_.string());
}

void write_file_atomically(const std::filesystem::path& folder, const std::string& name,
                           std::string_view text) {
  OutputFile file(folder, name);
  file.write(text);
  file.commit();
}

OutputFolder::OutputFolder(const std::filesystem::path& folder) : folder_(folder) {
  std::error_code error;
  for (std::filesystem::path p = std::filesystem::absolute(folder, error).lexically_normal();
       !p.empty() && !std::filesystem::exists(p, error); p = p.parent_path()) {
    created_.insert(created_.begin(), p);
    if (p == p.parent_path()) break;
  }
  std::filesystem::create_directories(folder, error);
  if (error || !std::filesystem::is_directory(folder)) {
    throw OutputError("cannot use the output folder " + folder.string() + ": " +
                      (error ? error.message() : "it is not a folder"));
  }
  // Probe: a folder that exists but cannot be written fails here, before any work.
  const std::filesystem::path probe = folder / (".gpsatt-write-test." + std::to_string(::getpid()));
  std::FILE* f = std::fopen(probe.c_str(), "wb");
  if (f == nullptr) {
    const std::string why = std::strerror(errno);
    throw OutputError("cannot write into the output folder " + folder.string() + ": " + why);
  }
  std::fclose(f);
  std::filesystem::remove(probe, error);
}

OutputFolder::~OutputFolder() {
  if (keep_) return;
  std::error_code ignored;
  for (auto it = created_.rbegin(); it != created_.rend(); ++it) {
    if (!std::filesystem::is_empty(*it, ignored)) break;
    std::filesystem::remove(*it, ignored);
  }
}

}  // namespace gpsatt
