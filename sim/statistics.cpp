#include "sim/statistics.hpp"

#include <cmath>
#include <string>

namespace gpsatt {

void RunningStatistics::add(double x) {
  ++count_;
  const double delta = x - mean_;
  mean_ += delta / static_cast<double>(count_);
  m2_ += delta * (x - mean_);
  sum_squares_ += x * x;
  max_abs_ = std::max(max_abs_, std::abs(x));
}

double RunningStatistics::sigma() const {
  return count_ > 1 ? std::sqrt(m2_ / static_cast<double>(count_ - 1)) : 0.0;
}

double RunningStatistics::rms() const {
  return count_ > 0 ? std::sqrt(sum_squares_ / static_cast<double>(count_)) : 0.0;
}

nlohmann::ordered_json RunningStatistics::to_json(const char* unit) const {
  const std::string u(unit);
  nlohmann::ordered_json j;
  j["sigma_" + u] = sigma();
  j["rms_" + u] = rms();
  j["mean_" + u] = mean();
  j["max_abs_" + u] = max_abs();
  j["samples"] = count_;
  return j;
}

nlohmann::ordered_json PerPrnStatistics::to_json(const char* unit) const {
  nlohmann::ordered_json j = all_.to_json(unit);
  for (int p = 1; p <= 32; ++p) {
    if (prn(p).count() > 0) j["per_prn"][std::to_string(p)] = prn(p).to_json(unit);
  }
  return j;
}

}  // namespace gpsatt
