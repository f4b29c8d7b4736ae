// gpsatt report RUN_DIR: the figures of a run, as PNG through gnuplot (pngcairo).
#pragma once

#include <filesystem>
#include <string>

namespace gpsatt {

// Writes RUN_DIR/figures/*.png and returns the list printed. Throws InputError for a folder
// without a run, std::runtime_error when gnuplot fails.
std::string report_run(const std::filesystem::path& run_dir);

}  // namespace gpsatt
