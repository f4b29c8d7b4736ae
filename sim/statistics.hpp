// Online statistics of a signal (Welford), so long runs keep no history in memory.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>

namespace gpsatt {

class RunningStatistics {
 public:
  void add(double x);
  std::int64_t count() const { return count_; }
  double mean() const { return mean_; }
  double sigma() const;  // sample standard deviation (n − 1)
  double rms() const;
  double max_abs() const { return max_abs_; }
  // The metric object of the output contract: sigma, rms, mean, max_abs (with `unit`), samples.
  nlohmann::ordered_json to_json(const char* unit) const;

 private:
  std::int64_t count_ = 0;
  double mean_ = 0.0;
  double m2_ = 0.0;
  double sum_squares_ = 0.0;
  double max_abs_ = 0.0;
};

}  // namespace gpsatt
