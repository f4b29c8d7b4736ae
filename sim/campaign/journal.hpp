// A campaign's journal: one JSON line per finished run, appended as runs end, in any order.
#pragma once

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "sim/campaign/definition.hpp"
#include "sim/io/output_files.hpp"

namespace gpsatt::campaign {

// The journal file of MPI rank `rank` (> 0) while it runs.
inline std::string rank_journal_name(int rank) {
  return "runs.rank" + std::to_string(rank) + ".jsonl";
}

// The journal as an index into its files (runs.jsonl, and the MPI ranks' own journals of an
// execution that did not end): where each run's line is, so that a campaign of any size is
// read back one line at a time and memory does not grow with the journal's text. A run in
// two places (a rank's journal folded into runs.jsonl) reads the same line from either.
class Journal {
 public:
  // In the file named `repair` (the one this process appends to; empty: none), a last line cut
  // by a crash is cut off, so that appends start on a fresh line (that run is then done
  // again). Other files are only read: another MPI rank may be writing its own.
  Journal(const std::filesystem::path& folder, const std::string& repair) {
    std::vector<std::string> names;
    std::error_code ignored;
    for (const auto& entry : std::filesystem::directory_iterator(folder, ignored)) {
      const std::string name = entry.path().filename().string();
      if (name.starts_with("runs.rank") && name.ends_with(".jsonl")) names.push_back(name);
    }
    std::sort(names.begin(), names.end());
    names.emplace_back("runs.jsonl");
    for (const auto& name : names) scan(folder / name, name == repair);
  }
  bool contains(std::int64_t run) const { return where_.contains(run); }
  std::size_t size() const { return where_.size(); }
  // The runs in index order.
  std::vector<std::int64_t> runs() const {
    std::vector<std::int64_t> out;
    out.reserve(where_.size());
    for (const auto& [i, at] : where_) out.push_back(i);
    return out;
  }
  Json line(std::int64_t run) const {
    const Location& at = where_.at(run);
    std::ifstream f(files_[at.file], std::ios::binary);
    f.seekg(static_cast<std::streamoff>(at.offset));
    std::string text(at.length, '\0');
    f.read(text.data(), static_cast<std::streamsize>(at.length));
    if (!f) throw OutputError("cannot read " + files_[at.file].string());
    return Json::parse(text);
  }

 private:
  struct Location {
    std::size_t file = 0;
    std::uint64_t offset = 0;
    std::size_t length = 0;
  };
  void scan(const std::filesystem::path& path, bool repair) {
    std::ifstream f(path, std::ios::binary);
    if (!f) return;
    const std::size_t id = files_.size();
    files_.push_back(path);
    std::uint64_t offset = 0, good_end = 0;
    std::string text;
    while (std::getline(f, text)) {
      if (f.eof()) break;  // no newline: a cut line
      try {
        const auto index = Json::parse(text)["run"].get<std::int64_t>();
        where_[index] = {id, offset, text.size()};
        good_end = offset + text.size() + 1;
      } catch (const Json::exception&) {
        break;
      }
      offset += text.size() + 1;
    }
    f.close();
    std::error_code ignored;
    if (repair && good_end != std::filesystem::file_size(path, ignored))
      std::filesystem::resize_file(path, good_end);
  }
  std::vector<std::filesystem::path> files_;
  std::map<std::int64_t, Location> where_;
};

}  // namespace gpsatt::campaign
