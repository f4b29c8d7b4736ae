#include "sim/studies/process_noise_sweep.hpp"

#include <algorithm>
#include <cmath>

#include "sim/engine/closed_loop.hpp"
#include "sim/engine/filter_scores.hpp"

namespace gpsatt {

std::vector<ProcessNoisePoint> process_noise_sweep(const Scenario& scenario) {
  std::vector<ProcessNoisePoint> points;
  for (int i = 0; i <= 16; ++i) {
    const double fraction = std::pow(10.0, -4.0 + 5.0 * i / 16.0);  // 1e-4 … 10 × the run's
    Scenario s = scenario;
    for (auto& c : s.estimators) {
      c.process_noise() *= fraction;
    }
    s.duration_ns = std::min<TimeNs>(
        s.duration_ns, 21600LL * kNanosecondsPerSecond / s.sample_time_ns * s.sample_time_ns);
    FilterScores scores(s);  // as summary.json scores the run
    run_closed_loop(s, s.run_index, scores);
    ProcessNoisePoint& p = points.emplace_back();
    p.fraction = fraction;
    for (const auto& e : scores.scores()) p.sigma_deg.push_back(e.error_deg.sigma());
  }
  return points;
}

}  // namespace gpsatt
