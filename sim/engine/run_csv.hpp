// A run's CSV files as the run goes: timeseries.csv (one row an epoch, every n-th) and
// observations.csv (one row a satellite and epoch), their columns those of the output
// contract for the scenario's parts (GPS, table, SNR, statistical raw attitude, estimators).
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "sim/engine/closed_loop.hpp"
#include "sim/io/output_files.hpp"
#include "sim/scenario/scenario.hpp"

namespace gpsatt {

// What a run's CSV files would take on disk, about, before it runs.
struct CsvSizeEstimate {
  double timeseries_bytes = 0.0;
  double observations_bytes = 0.0;
};

// The rows are formatted and written on a thread of their own, so that a run's loop spends on
// its files only the copying of each row's fields (a number, or one of the program's own texts).
// The rows reach each file in order, their bytes those of formatting them in the loop.
class RunCsvWriter {
 public:
  // The header lines, and the files' size for the scenario's duration, rows and columns.
  static std::string timeseries_header(const Scenario& scenario);
  static std::string observations_header(const Scenario& scenario);
  static CsvSizeEstimate estimate(const Scenario& scenario);

  // Writes the header lines into the files given (either may be empty: not written).
  RunCsvWriter(const Scenario& scenario, std::optional<OutputFile>& timeseries,
               std::optional<OutputFile>& observations);
  // Stops the writing thread; rows not yet written are dropped (the files are not finished).
  ~RunCsvWriter();
  RunCsvWriter(const RunCsvWriter&) = delete;
  RunCsvWriter& operator=(const RunCsvWriter&) = delete;
  void on_epoch(const EpochRecord& e);
  // Every row written into the files (not finished: their owner does that); rethrows what the
  // writing thread failed with.
  void finish();

 private:
  // A row's field: a number, or text, kept as its pointer and read later by the writing
  // thread, so a literal (or a static table's entry) only; kEndOfRow ends a row.
  struct Field {
    double number = 0.0;
    const char* text = nullptr;
  };
  struct Chunk {
    std::vector<Field> fields;
    OutputFile* file = nullptr;
  };
  void add(double v) { current_->push_back({v, nullptr}); }
  void add_text(const char* text) { current_->push_back({0.0, text}); }
  void end_row();
  void write_row(const EpochRecord& e);
  void write_observations(const EpochRecord& e);
  // The filled chunk of `file` handed to the thread (waiting while the queue is full).
  void hand_over(Chunk& chunk);
  void run_writer();
  static void format(const std::vector<Field>& fields, std::string& text);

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
  // Each file's chunk being filled, the one being filled now, and what the thread shares.
  Chunk timeseries_chunk_, observations_chunk_;
  std::vector<Field>* current_ = nullptr;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Chunk> queue_;
  std::vector<std::vector<Field>> spare_;  // emptied chunks, their storage reused
  bool closing_ = false;
  bool stopping_ = false;
  std::exception_ptr failure_;
  std::thread thread_;
};

}  // namespace gpsatt
