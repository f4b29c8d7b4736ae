// How well each attitude filter did over a run, scored one way for every user: gpsatt run's
// summary.json, gpsatt tune's objective and tuned.yaml, gpsatt report's process-noise sweep.
// Per filter, from the metrics' start (metrics.skip_initial_s) on:
//   - the error of θ against the attitude the antennas had, wrapped to (−180, 180] deg;
//   - the normalised innovation squared ν²/S at each epoch whose measurement was used
//     (about 1 for a consistent filter), and the innovation log-likelihood −½ Σ (ln S + ν²/S);
//   - the measurements the gate rejected.
#pragma once

#include <cstdint>
#include <vector>

#include "sim/engine/closed_loop.hpp"
#include "sim/io/statistics.hpp"

namespace gpsatt {

class FilterScores final : public EpochObserver {
 public:
  FilterScores(std::size_t filters, TimeNs skip_until_ns);
  // Scores from the scenario's own estimators and metrics start.
  explicit FilterScores(const Scenario& scenario);
  void on_epoch(const EpochRecord& e) override;

  struct Score {
    RunningStatistics error_deg;
    RunningStatistics nis;
    double log_likelihood = 0.0;
    std::int64_t rejected = 0;
  };
  const std::vector<Score>& scores() const { return scores_; }
  const Score& operator[](std::size_t i) const { return scores_[i]; }

 private:
  std::vector<Score> scores_;
  TimeNs skip_until_ns_;
};

// The metrics' start of a scenario, in nanoseconds.
TimeNs metrics_start_ns(const Scenario& scenario);

}  // namespace gpsatt
