// One run of a scenario, from a loaded scenario to the files of the output contract.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/scenario/scenario_loader.hpp"

namespace gpsatt {

inline constexpr const char* kSummarySchema = "gpsatt.summary.v1";

struct RunReport {
  std::filesystem::path folder;
  nlohmann::ordered_json summary;
  double wall_time_s = 0.0;
  std::vector<std::string> files;  // written into `folder`
};

std::filesystem::path default_output_folder(const Scenario& scenario);

// Runs the scenario and writes scenario.yaml, summary.json and timeseries.csv into `folder`
// (created if needed; checked writable before the run). Throws NumericalError if the truth
// integration fails, std::runtime_error for files; nothing half-written remains either way.
RunReport run_scenario(const LoadedScenario& loaded, const std::filesystem::path& folder);

// The same run in memory, writing no file whatever its output section says: its summary.
nlohmann::ordered_json run_summary(const LoadedScenario& loaded);

// The table printed after a run.
std::string format_run_table(const RunReport& report);

}  // namespace gpsatt
