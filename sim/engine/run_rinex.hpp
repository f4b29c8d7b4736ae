// A run's RINEX 3.04 files (`output.rinex`): rinex/base.obs (antenna 1), rinex/rover.obs
// (antenna 2) and rinex/nav.rnx (the almanac as GPS broadcast records), for outside software
// (RTKLIB) to process the synthetic chain. Written through OutputFile like every other file:
// nothing is left half written if the run fails.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <set>
#include <string>

#include "sim/engine/closed_loop.hpp"
#include "sim/io/output_files.hpp"
#include "sim/scenario/scenario.hpp"

namespace gpsatt {

class RinexWriter {
 public:
  // What the three files would take, about, for the scenario (0 without `output.rinex`).
  static double estimate_bytes(const Scenario& scenario);

  // `folder` is the rinex/ folder (made by the caller).
  RinexWriter(const Scenario& scenario, const std::filesystem::path& folder);
  void on_epoch(const EpochRecord& e);
  // Writes the navigation file (the satellites the run used) and finishes the three files.
  void finish();
  void publish();

 private:
  void write_headers(const EpochRecord& first);

  const Scenario& scenario_;
  std::array<OutputFile, 2> observations_;
  OutputFile navigation_;
  std::set<int> used_prns_;
  std::array<std::uint32_t, 33> last_pass_{};
  bool header_written_ = false;
  std::string line_;
};

}  // namespace gpsatt
