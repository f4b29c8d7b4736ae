// A run's CSV files as the run goes: timeseries.csv (one row an epoch, every n-th) and
// observations.csv (one row a satellite and epoch), their columns those of the output
// contract for the scenario's parts (GPS, table, SNR, statistical raw attitude, estimators).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "sim/engine/closed_loop.hpp"
#include "sim/io/output_files.hpp"
#include "sim/scenario/scenario.hpp"

namespace gpsatt {

// What a run's CSV files would take on disk, about, before it runs.
struct CsvSizeEstimate {
  double timeseries_bytes = 0.0;
  double observations_bytes = 0.0;
};

class RunCsvWriter {
 public:
  // The header lines, and the files' size for the scenario's duration, rows and columns.
  static std::string timeseries_header(const Scenario& scenario);
  static std::string observations_header(const Scenario& scenario);
  static CsvSizeEstimate estimate(const Scenario& scenario);

  // Writes the header lines into the files given (either may be empty: not written).
  RunCsvWriter(const Scenario& scenario, std::optional<OutputFile>& timeseries,
               std::optional<OutputFile>& observations);
  void on_epoch(const EpochRecord& e);

 private:
  void add(double v);
  void add_text(const char* text);
  void write_row(const EpochRecord& e);
  void write_observations(const EpochRecord& e);

  std::optional<OutputFile>& timeseries_;
  std::optional<OutputFile>& observations_;
  std::int64_t every_;
  bool gps_;
  bool lut_;
  bool snr_;
  bool reflector_;  // snr.method: reflector_model
  bool directions_;
  bool statistical_raw_;
  std::int64_t epoch_index_ = 0;
  std::string line_;
};

}  // namespace gpsatt
