// Scenario files: YAML, plus --set overrides, to a validated Scenario and its resolved form.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "sim/scenario.hpp"
#include "sim/yaml_reader.hpp"

namespace gpsatt {

struct LoadedScenario {
  Scenario scenario;
  YAML::Node resolved;  // every key with its value, defaults and seed filled in
};

// Reads `path`, applies each "path.to.key=value" override, validates. Throws InputError.
LoadedScenario load_scenario_file(const std::string& path,
                                  const std::vector<std::string>& overrides = {});
// The same from text; `origin` names it in messages.
LoadedScenario load_scenario_text(const std::string& text, const std::string& origin,
                                  const std::vector<std::string>& overrides = {});

// The resolved scenario as the text of scenario.yaml.
std::string resolved_scenario_text(const YAML::Node& resolved);

}  // namespace gpsatt
