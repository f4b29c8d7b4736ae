// gnuplot, through which every figure is drawn (pngcairo).
#pragma once

#include <filesystem>
#include <string>

namespace gpsatt {

// A path quoted for a gnuplot script.
std::string gnuplot_quote(const std::filesystem::path& p);
// Runs gnuplot on a script whose data files are in `data` (removed either way); throws
// std::runtime_error with gnuplot's messages if it fails.
void run_gnuplot(const std::string& script_text, const std::filesystem::path& data);

}  // namespace gpsatt
