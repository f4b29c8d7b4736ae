#include "sim/io/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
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

double student_t_975(std::size_t dof) {
  // Exact to the digits shown for 1–30 degrees of freedom (standard tables); above, the
  // Cornish–Fisher expansion about the normal quantile (Abramowitz & Stegun 26.7.5), within
  // 1e-5 of the table at 30.
  static constexpr double kTable[30] = {
      12.7062047, 4.3026527, 3.1824463, 2.7764451, 2.5705818, 2.4469119, 2.3646243, 2.3060041,
      2.2621572,  2.2281389, 2.2009852, 2.1788128, 2.1603687, 2.1447867, 2.1314495, 2.1199053,
      2.1098155,  2.1009220, 2.0930241, 2.0859634, 2.0796138, 2.0738731, 2.0686576, 2.0638986,
      2.0595386,  2.0555294, 2.0518305, 2.0484071, 2.0452296, 2.0422725};
  if (dof == 0) return std::numeric_limits<double>::infinity();
  if (dof <= 30) return kTable[dof - 1];
  const double z = 1.959963984540054, v = static_cast<double>(dof);
  const double z2 = z * z;
  return z + z * (z2 + 1.0) / (4.0 * v) + z * ((5.0 * z2 + 16.0) * z2 + 3.0) / (96.0 * v * v) +
         z * (((3.0 * z2 + 19.0) * z2 + 17.0) * z2 - 15.0) / (384.0 * v * v * v) +
         z * ((((79.0 * z2 + 776.0) * z2 + 1482.0) * z2 - 1920.0) * z2 - 945.0) /
             (92160.0 * v * v * v * v);
}

SampleStatistics sample_statistics(std::vector<double> values) {
  SampleStatistics s;
  s.n = values.size();
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  double sum = 0.0;
  for (double x : values) sum += x;
  s.mean = sum / static_cast<double>(s.n);
  double m2 = 0.0;
  for (double x : values) m2 += (x - s.mean) * (x - s.mean);
  s.std = s.n > 1 ? std::sqrt(m2 / static_cast<double>(s.n - 1)) : 0.0;
  s.min = values.front();
  s.max = values.back();
  // Percentiles by linear interpolation between order statistics (Hyndman & Fan type 7).
  const auto percentile = [&](double p) {
    const double h = p * static_cast<double>(s.n - 1);
    const auto lo = static_cast<std::size_t>(std::floor(h));
    const std::size_t hi = std::min(lo + 1, s.n - 1);
    return values[lo] + (h - static_cast<double>(lo)) * (values[hi] - values[lo]);
  };
  s.p5 = percentile(0.05);
  s.p50 = percentile(0.5);
  s.p95 = percentile(0.95);
  const double half =
      s.n > 1 ? student_t_975(s.n - 1) * s.std / std::sqrt(static_cast<double>(s.n)) : 0.0;
  s.ci95_low = s.mean - half;
  s.ci95_high = s.mean + half;
  return s;
}

RatioEstimate ratio_of_means(const std::vector<double>& a, const std::vector<double>& b) {
  RatioEstimate r;
  r.n = std::min(a.size(), b.size());
  if (r.n == 0) return r;
  const double n = static_cast<double>(r.n);
  double ma = 0.0, mb = 0.0;
  for (std::size_t i = 0; i < r.n; ++i) {
    ma += a[i];
    mb += b[i];
  }
  ma /= n;
  mb /= n;
  r.ratio = ma / mb;
  if (r.n < 2) {
    r.ci95_low = r.ci95_high = r.ratio;
    return r;
  }
  double saa = 0.0, sbb = 0.0, sab = 0.0;
  for (std::size_t i = 0; i < r.n; ++i) {
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
    sab += (a[i] - ma) * (b[i] - mb);
  }
  saa /= n - 1.0;
  sbb /= n - 1.0;
  sab /= n - 1.0;
  const double var =
      std::max(saa - 2.0 * r.ratio * sab + r.ratio * r.ratio * sbb, 0.0) / (n * mb * mb);
  const double half = student_t_975(r.n - 1) * std::sqrt(var);
  r.ci95_low = r.ratio - half;
  r.ci95_high = r.ratio + half;
  return r;
}

}  // namespace gpsatt
