// The estimators' error against their process noise (gpsatt report's error_vs_process_noise).
#pragma once

#include <vector>

#include "sim/scenario/scenario.hpp"

namespace gpsatt {

struct ProcessNoisePoint {
  double fraction = 0.0;          // of the scenario's own process noise, every filter's
  std::vector<double> sigma_deg;  // each estimator's error, 1σ, in the scenario's order
};

// The scenario run again, 6 h at most, with every filter's process noise scaled by
// 10^(−4 + 5 i / 16), i = 0 … 16 (1e-4 … 10 × the scenario's), each scored as summary.json
// scores a run (FilterScores).
std::vector<ProcessNoisePoint> process_noise_sweep(const Scenario& scenario);

}  // namespace gpsatt
