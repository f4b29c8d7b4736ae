// gpsatt identify RUN_DIR: fits the multipath generator to a run's attitude error.
#pragma once

#include <filesystem>
#include <string>

namespace gpsatt {

struct IdentifyOptions {
  std::string column = "raw_theta_deg";  // the estimate whose error is identified
  int segment_length = 4096;             // Welch segment, samples
  double rescale_factor = 14.0;          // the paper's ground-to-LEO frequency factor
  double stationarity_segment_s = 21600.0;
  // The fit written at the top level: ml (time-domain maximum likelihood), psd_relative or
  // psd_log (Welch PSD, relative or log misfit). All are written beneath it.
  std::string estimator = "psd_relative";
};

// Reads RUN_DIR/timeseries.csv, writes RUN_DIR/identified.yaml and RUN_DIR/psd.csv, returns
// the printed summary. Throws InputError (a missing folder, file or column) or runtime_error.
std::string identify_run(const std::filesystem::path& run_dir, const IdentifyOptions& options);

}  // namespace gpsatt
