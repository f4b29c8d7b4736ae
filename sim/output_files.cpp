#include "sim/output_files.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>

namespace gpsatt {

OutputFile::OutputFile(const std::filesystem::path& folder, const std::string& name)
    : final_path_(folder / name), temporary_path_(folder / ("." + name + ".partial")) {
  file_ = std::fopen(temporary_path_.c_str(), "wb");
  if (file_ == nullptr) {
    throw std::runtime_error("cannot write " + temporary_path_.string() + ": " +
                             std::strerror(errno));
  }
  static_cast<void>(std::setvbuf(file_, nullptr, _IOFBF, 1 << 16));
}

OutputFile::~OutputFile() {
  if (file_ != nullptr) {
    std::fclose(file_);
    std::error_code ignored;
    std::filesystem::remove(temporary_path_, ignored);
  }
}

void OutputFile::write(std::string_view text) {
  if (std::fwrite(text.data(), 1, text.size(), file_) != text.size()) failed_ = true;
}

void OutputFile::commit() {
  const bool flushed = std::fflush(file_) == 0 && !std::ferror(file_);
  const int close_status = std::fclose(file_);
  file_ = nullptr;
  if (failed_ || !flushed || close_status != 0) {
    std::error_code ignored;
    std::filesystem::remove(temporary_path_, ignored);
    throw std::runtime_error("cannot write " + final_path_.string() + " (disk full?)");
  }
  std::error_code error;
  std::filesystem::rename(temporary_path_, final_path_, error);
  if (error) {
    std::filesystem::remove(temporary_path_, error);
    throw std::runtime_error("cannot rename into " + final_path_.string());
  }
}

void write_file_atomically(const std::filesystem::path& folder, const std::string& name,
                           std::string_view text) {
  OutputFile file(folder, name);
  file.write(text);
  file.commit();
}

void prepare_output_folder(const std::filesystem::path& folder) {
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error) {
    throw std::runtime_error("cannot create the output folder " + folder.string() + ": " +
                             error.message());
  }
  if (!std::filesystem::is_directory(folder)) {
    throw std::runtime_error("the output path " + folder.string() + " is not a folder");
  }
  // Probe: a folder that exists but cannot be written fails here, before any work.
  write_file_atomically(folder, ".write-test", "");
  std::filesystem::remove(folder / ".write-test", error);
}

}  // namespace gpsatt
