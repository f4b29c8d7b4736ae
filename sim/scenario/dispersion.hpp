// Dispersions: a scenario key given a distribution instead of a value, for Monte Carlo
// campaigns. Written as a YAML tag on the key's value:
//
//   spacecraft: {inertia_kgm2: !normal {mean: 200, std: 10}}
//   controller: {kd_nms_per_rad: !truncated_normal {mean: 226, std: 30, min: 150, max: 300}}
//   receiver: {phase_noise_std_mm: !uniform {min: 1, max: 4}}
//   estimators: [{..., process_noise_std_deg: !log_uniform {min: 1e-3, max: 1e-1}}]
//   gps: {antennas: {line_bias_mm: !choice [0, 6, 12]}}          (equal weights)
//        or !choice {values: [0, 6, 12], weights: [2, 1, 1]}
//
// Each run draws every dispersed key from its own stream (master seed, run index,
// "dispersion:" + the key's path), so a draw depends on nothing else: not on the thread that
// runs it, the order runs finish in, or which other keys are dispersed. The drawn value
// replaces the distribution in the run's document (keeping its place in the file for
// messages) and is then validated like any other value; a draw outside the key's range fails
// that run only (use truncated_normal for a bounded key).
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "sim/io/yaml_reader.hpp"
#include "sim/scenario/scenario_loader.hpp"

namespace gpsatt {

struct Dispersion {
  enum class Kind { normal, truncated_normal, uniform, log_uniform, choice };
  Kind kind = Kind::normal;
  std::string path;  // "spacecraft.inertia_kgm2", "estimators[0].process_noise_std_deg"
  double mean = 0.0, std = 0.0, min = 0.0, max = 0.0;
  std::vector<std::string> values;  // choice: the values as written
  std::vector<double> weights;      // choice: normalised cumulative weights
  // The value a single run of the scenario stands for (mean, the interval's middle, the
  // geometric middle, the first choice): what the campaign validates before any run.
  std::string nominal() const;
  // The draw for (seed, run index), as the text that replaces the distribution.
  std::string draw(std::uint64_t seed, std::uint64_t run_index) const;
  std::string describe() const;  // "normal(mean 200, std 10)"
};

// Every dispersion in the document, in document order, validated (parameters present, finite
// and consistent; unknown parameters named with the nearest valid one). Throws InputError
// with the file, line and column.
std::vector<Dispersion> find_dispersions(const YAML::Node& document, const SourceMap& sources);

// Replaces each dispersion in `document` (a fresh parse: the nodes are changed in place) by
// the given value texts, in the order find_dispersions returned them.
void substitute_dispersions(YAML::Node& document, const std::vector<std::string>& values);

// A scenario's text (with its --set) and its dispersions.
std::vector<Dispersion> scenario_dispersions(const std::string& text, const std::string& origin,
                                             const std::vector<std::string>& overrides);
// Each dispersion's nominal value, in order.
std::vector<std::string> nominal_values(const std::vector<Dispersion>& dispersions);
// The scenario with its dispersions replaced by `values` (in scenario_dispersions' order),
// validated as a single run's: what a campaign's run, its checks and `validate` load.
LoadedScenario load_scenario_with_values(const std::string& text, const std::string& origin,
                                         const std::vector<std::string>& overrides,
                                         const std::vector<std::string>& values);

// A campaign's scenario, parsed once (with its --set): each run's document is a copy of it
// with the run's own overrides (its index) and drawn values put in, then validated. A copy
// (YAML::Clone) keeps no marks, so a run whose values are refused is loaded again from the
// text for the message with its file, line and column: the same as load_scenario_with_values
// in every case. Safe to share between threads.
class ParsedScenario {
 public:
  ParsedScenario(std::string text, std::string origin, std::vector<std::string> overrides);
  LoadedScenario load(const std::vector<std::string>& run_overrides,
                      const std::vector<std::string>& values) const;

 private:
  std::string text_, origin_;
  std::vector<std::string> overrides_;
  ScenarioDocument parsed_;
  mutable std::mutex mutex_;  // yaml-cpp's const reads are not free of writes (cached sizes)
};

}  // namespace gpsatt
