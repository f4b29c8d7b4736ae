// Shared by the end-to-end tests: a scenario file run through run_scenario (the files in a
// temporary folder, removed afterwards), and its summary.json.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "sim/engine/run.hpp"
#include "sim/scenario/scenario_loader.hpp"

namespace gpsatt::test {

inline nlohmann::ordered_json summary_of_file(const std::string& path,
                                              const std::vector<std::string>& overrides) {
  const auto loaded = load_scenario_file(path, overrides);
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("gpsatt-test-" + std::to_string(std::random_device{}()));
  const auto report = run_scenario(loaded, dir);
  std::filesystem::remove_all(dir);
  return report.summary;
}

}  // namespace gpsatt::test
