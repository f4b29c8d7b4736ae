// gpsatt report RUN_DIR: the figures of a run, as PNG through gnuplot (pngcairo).
#pragma once

#include <filesystem>
#include <string>

namespace gpsatt {

// Writes RUN_DIR/figures/*.png and returns the list printed. Throws InputError for a folder
// without a run, std::runtime_error when gnuplot fails.
// process_noise_sweep: also error_vs_process_noise.png, which reruns the scenario 17 times
// (6 h at most each).
std::string report_run(const std::filesystem::path& run_dir, bool process_noise_sweep = true);

}  // namespace gpsatt
