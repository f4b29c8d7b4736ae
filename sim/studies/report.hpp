// gpsatt report RUN_DIR: the figures of a run, as PNG through gnuplot (pngcairo).
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "sim/studies/process_noise_sweep.hpp"

namespace gpsatt {

// Writes RUN_DIR/figures/*.png and returns the list printed. Throws InputError for a folder
// without a run, std::runtime_error when gnuplot fails.
// The figures are drawn from the run's files alone; error_vs_process_noise.png is drawn too
// where `process_noise_sweep` is given (e.g. gpsatt::process_noise_sweep, which reruns the
// scenario 17 times) and the run has filters and no filter in the loop.
using ProcessNoiseSweep = std::function<std::vector<ProcessNoisePoint>(const Scenario&)>;
std::string report_run(const std::filesystem::path& run_dir,
                       const ProcessNoiseSweep& process_noise_sweep = {});

}  // namespace gpsatt
