// Online statistics of a signal (Welford), so long runs keep no history in memory.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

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

// A signal's statistics over all satellites and per PRN (1 … 32).
class PerPrnStatistics {
 public:
  void add(int prn, double x) {
    all_.add(x);
    by_prn_[static_cast<std::size_t>(prn)].add(x);
  }
  const RunningStatistics& all() const { return all_; }
  const RunningStatistics& prn(int prn) const { return by_prn_[static_cast<std::size_t>(prn)]; }
  // The metric object of all(), with "per_prn": one for each PRN seen, in PRN order.
  nlohmann::ordered_json to_json(const char* unit) const;

 private:
  RunningStatistics all_;
  std::array<RunningStatistics, 33> by_prn_;
};

// The statistics of a sample (a campaign's metric over its runs).
struct SampleStatistics {
  std::size_t n = 0;
  double mean = 0.0, std = 0.0, min = 0.0, max = 0.0, p5 = 0.0, p50 = 0.0, p95 = 0.0;
  double ci95_low = 0.0, ci95_high = 0.0;  // of the mean: mean ± t(0.975, n − 1) std / √n
};
SampleStatistics sample_statistics(std::vector<double> values);
// Student's t quantile at 0.975 with `dof` degrees of freedom.
double student_t_975(std::size_t dof);
// The ratio of the means of paired samples, mean(a) / mean(b), with its 95 % interval by the
// delta method: var ≈ (s_a² − 2 R s_ab + R² s_b²) / (n b̄²).
struct RatioEstimate {
  std::size_t n = 0;
  double ratio = 0.0, ci95_low = 0.0, ci95_high = 0.0;
};
RatioEstimate ratio_of_means(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace gpsatt
