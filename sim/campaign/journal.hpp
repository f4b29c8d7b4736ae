// A campaign's journal: one JSON line per finished run, appended as runs end, in any order.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "sim/campaign/definition.hpp"

namespace gpsatt::campaign {

// The journal file of MPI rank `rank` (> 0) while it runs.
inline std::string rank_journal_name(int rank) {
  return "runs.rank" + std::to_string(rank) + ".jsonl";
}

// Why `text` (one line, without its newline) is not a journal line of campaign `d`; empty if it
// is one. A line is one JSON object with the fields run (an integer in [0, runs) and in d's
// shard), seed (the master seed), drawn (the dispersed keys' drawn values, as strings), status
// (ok or failed) and, as the status says, metrics (numbers, one `NAME.sigma_deg` for each
// estimator in types) and types (strings), or error (a string); nothing else.
std::string journal_line_problem(const std::string& text, const Definition& d);

// The journal as an index into its files (runs.jsonl, and the MPI ranks' own journals of an
// execution that did not end): where each run's line is, so that a campaign of any size is
// read back one line at a time and memory does not grow with the journal's text. A run in
// two places (a rank's journal folded into runs.jsonl) reads the same line from either.
//
// Every line is checked against the campaign `d` as it is indexed (journal_line_problem); one
// that is not a line of it, or a run twice with two different lines, is an InputError naming
// the file and line and why, and nothing is changed.
class Journal {
 public:
  // In the file named `repair` (the one this process appends to; empty: none), a last line cut
  // by a crash (no newline) is cut off once every line is checked, so that appends start on a
  // fresh line (that run is then done again). Other files are only read: another MPI rank may
  // be writing its own; a cut last line there is not indexed.
  Journal(const std::filesystem::path& folder, const std::string& repair, const Definition& d);
  bool contains(std::int64_t run) const { return where_.contains(run); }
  std::size_t size() const { return where_.size(); }
  // The runs in index order.
  std::vector<std::int64_t> runs() const;
  Json line(std::int64_t run) const;
  // Where run's line is: "FILE:LINE".
  std::string place(std::int64_t run) const;

 private:
  struct Location {
    std::size_t file = 0;
    std::uint64_t offset = 0;
    std::size_t length = 0;
    std::size_t line = 0;  // from 1
  };
  std::string text_at(const Location& at) const;
  std::string place_of(const Location& at) const;
  // Indexes one file; returns where its last whole line ends (the size to cut it to).
  std::uint64_t scan(const std::filesystem::path& path, const Definition& d);
  std::vector<std::filesystem::path> files_;
  std::map<std::int64_t, Location> where_;
};

}  // namespace gpsatt::campaign
