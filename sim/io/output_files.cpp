#include "sim/io/output_files.hpp"

#include <signal.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <system_error>

#include "estimators/enum_names.hpp"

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

namespace {

// The schema of a folder's summary.json ("" if none or unreadable).
std::string summary_schema(const std::filesystem::path& folder) {
  std::ifstream in(folder / "summary.json");
  if (!in) return "";
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  return j.is_object() && j.contains("schema") && j["schema"].is_string()
             ? j["schema"].get<std::string>()
             : "";
}

// The process that a temporary's name holds, or 0: .NAME.PID.partial, .gpsatt-write-test.PID,
// .data.PID.
int temporary_pid(std::string name) {
  if (!name.starts_with(".")) return 0;
  const bool partial = name.ends_with(".partial");
  if (partial) name.resize(name.size() - std::string(".partial").size());
  const auto dot = name.rfind('.');
  if (dot == 0 || dot == std::string::npos) return 0;
  const std::string stem = name.substr(0, dot);
  if (!partial && stem != ".gpsatt-write-test" && stem != ".data") return 0;
  int pid = 0;
  const char* end = name.data() + name.size();
  const auto [at, error] = std::from_chars(name.data() + dot + 1, end, pid);
  return error == std::errc() && at == end && pid > 0 ? pid : 0;
}

}  // namespace

FolderKind folder_kind(const std::filesystem::path& folder) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return FolderKind::none;
  const auto has = [&](const char* name) { return fs::exists(folder / name, ec); };
  if (has(".gpsatt-paper")) return FolderKind::paper;
  if (has("campaign.json")) return FolderKind::campaign;
  if (has("sweep.csv") || fs::is_directory(folder / "points", ec)) return FolderKind::sweep;
  if (has("build.json")) return FolderKind::lut_build;
  if (has("tuned.yaml")) return FolderKind::tune;
  const std::string schema = summary_schema(folder);
  if (schema == "gpsatt.summary.v1") return FolderKind::run;
  if (schema == "gpsatt.lut_study.v1" || has("study.md")) return FolderKind::lut_study;
  if (schema == "gpsatt.campaign_summary.v1") return FolderKind::campaign;
  if (has("scenario.yaml")) return FolderKind::run;
  return FolderKind::none;
}

namespace {

constexpr std::array<EnumName<FolderKind>, 8> kFolderKindDescriptions = {{
    {FolderKind::none, "no result"},
    {FolderKind::run, "a run's results (summary.json of gpsatt run)"},
    {FolderKind::campaign, "a campaign (campaign.json of gpsatt mc)"},
    {FolderKind::sweep, "a sweep (sweep.csv, points/ of gpsatt sweep)"},
    {FolderKind::lut_build, "look-up tables (build.json of gpsatt lut build)"},
    {FolderKind::lut_study, "a look-up-table study (summary.json of gpsatt lut study)"},
    {FolderKind::tune, "a tuning (tuned.yaml of gpsatt tune)"},
    {FolderKind::paper, "a reproduction of the paper (.gpsatt-paper of gpsatt paper)"},
}};

}  // namespace

std::string describe(FolderKind kind) { return name_of(kFolderKindDescriptions, kind); }

void check_folder_kind(const std::filesystem::path& folder, FolderKind kind) {
  const FolderKind found = folder_kind(folder);
  if (found == FolderKind::none || found == kind) return;
  const std::string wanted = describe(kind);
  throw OutputError(folder.string() + " holds " + describe(found) + ", not " +
                    wanted.substr(0, wanted.find(" (")) +
                    "; it is left as it is (give another folder)");
}

void remove_stale_temporaries(const std::filesystem::path& folder) {
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    const int pid = temporary_pid(entry.path().filename().string());
    if (pid == 0 || ::kill(pid, 0) == 0 || errno != ESRCH) continue;  // alive, or not ours
    std::error_code ignored;
    std::filesystem::remove_all(entry.path(), ignored);
  }
}

namespace {
const std::filesystem::path& checked(const std::filesystem::path& folder, FolderKind kind) {
  check_folder_kind(folder, kind);
  return folder;
}
}  // namespace

OutputFolder::OutputFolder(const std::filesystem::path& folder, FolderKind kind)
    : OutputFolder(checked(folder, kind)) {}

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
  remove_stale_temporaries(folder);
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
