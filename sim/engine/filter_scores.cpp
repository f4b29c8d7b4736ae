#include "sim/engine/filter_scores.hpp"

#include <cmath>
#include <numbers>

namespace gpsatt {

TimeNs metrics_start_ns(const Scenario& scenario) {
  return static_cast<TimeNs>(scenario.metrics_skip_initial_s * 1e9);
}

FilterScores::FilterScores(std::size_t filters, TimeNs skip_until_ns)
    : scores_(filters), skip_until_ns_(skip_until_ns) {}

FilterScores::FilterScores(const Scenario& scenario)
    : FilterScores(scenario.estimators.size(), metrics_start_ns(scenario)) {}

void FilterScores::on_epoch(const EpochRecord& e) {
  if (e.t_ns < skip_until_ns_) return;
  constexpr double kToDeg = 180.0 / std::numbers::pi;
  const double attitude = judged_attitude_rad(e);
  for (int i = 0; i < e.estimator_count; ++i) {
    const FilterEstimate& f = e.estimates[static_cast<std::size_t>(i)];
    Score& s = scores_[static_cast<std::size_t>(i)];
    if (f.valid) {
      s.error_deg.add(std::remainder(f.theta_rad - attitude, 2 * std::numbers::pi) * kToDeg);
    }
    if (f.valid && f.updated && f.innovation_std_rad > 0.0) {
      const double variance = f.innovation_std_rad * f.innovation_std_rad;
      const double nu2 = f.innovation_rad * f.innovation_rad;
      s.nis.add(nu2 / variance);
      s.log_likelihood -= 0.5 * (std::log(variance) + nu2 / variance);
    }
    if (f.rejected) ++s.rejected;
  }
}

}  // namespace gpsatt
