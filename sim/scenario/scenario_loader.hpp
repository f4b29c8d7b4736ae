// Scenario files: YAML, plus --set overrides, to a validated Scenario and its resolved form.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "sim/io/yaml_reader.hpp"
#include "sim/scenario/scenario.hpp"

namespace gpsatt {

struct LoadedScenario {
  Scenario scenario;
  YAML::Node resolved;  // every key with its value, defaults and seed filled in
};

// A scenario's document before validation: the file parsed, the default sections added and
// every --set applied, with where each node came from. A campaign reads its runs from it.
struct ScenarioDocument {
  YAML::Node document;
  SourceMap sources;
};
ScenarioDocument parse_scenario_document(const std::string& text, const std::string& origin,
                                         const std::vector<std::string>& overrides = {});
// Applies more --set overrides to a parsed document.
void apply_overrides(ScenarioDocument& document, const std::vector<std::string>& overrides);
// Validates a document into a scenario (throws InputError).
LoadedScenario read_scenario_document(const ScenarioDocument& document);
// The whole of a scenario file (throws InputError when it cannot be read).
std::string read_scenario_file_text(const std::string& path);

// Reads `path`, applies each "path.to.key=value" override, validates. Throws InputError.
LoadedScenario load_scenario_file(const std::string& path,
                                  const std::vector<std::string>& overrides = {});
// The same from text; `origin` names it in messages.
LoadedScenario load_scenario_text(const std::string& text, const std::string& origin,
                                  const std::vector<std::string>& overrides = {});

// The resolved scenario as the text of scenario.yaml.
std::string resolved_scenario_text(const YAML::Node& resolved);

}  // namespace gpsatt
