// gpsatt tune: the three tuning protocols for the attitude filters' process noise.
//   paper      one process noise per variant (kinematic, dynamical), shared by its simple and
//              multipath filters, set by bisection so that the simple filter meets its
//              paper_sigma_deg; the multipath filter's figure is then a prediction;
//   best_each  each filter's own process noise minimising its own error (against the truth);
//   from_data  each filter's own process noise maximising its innovation likelihood
//              −½ Σ (ln S + ν²/S): no truth, what a user with flight data can do.
// The filters do not act on the loop (the feedback must come from the sensor), so one run
// evaluates every filter at its own candidate.
#pragma once

#include <filesystem>
#include <string>

#include "sim/scenario/scenario_loader.hpp"

namespace gpsatt {

enum class TuningProtocol { paper, best_each, from_data };

// Tunes, writes DIR/tuned.yaml (the estimators with their process noise) and returns the
// printed table. Throws InputError when the scenario cannot be tuned so.
std::string tune_scenario(const LoadedScenario& loaded, TuningProtocol protocol,
                          const std::filesystem::path& out_dir);

}  // namespace gpsatt
