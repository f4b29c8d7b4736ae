#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "sim/io/statistics.hpp"

TEST_CASE("running statistics agree with the two-pass formulas") {
  const std::vector<double> x = {1.5, -2.0, 3.25, 0.0, 7.0, -1.0, 2.5};
  gpsatt::RunningStatistics s;
  for (double v : x) s.add(v);
  double mean = 0.0, sq = 0.0, max_abs = 0.0;
  for (double v : x) {
    mean += v;
    sq += v * v;
    max_abs = std::max(max_abs, std::abs(v));
  }
  mean /= static_cast<double>(x.size());
  double var = 0.0;
  for (double v : x) var += (v - mean) * (v - mean);
  var /= static_cast<double>(x.size() - 1);
  CHECK(s.count() == 7);
  CHECK(s.mean() == Approx(mean).epsilon(1e-14));
  CHECK(s.sigma() == Approx(std::sqrt(var)).epsilon(1e-14));
  CHECK(s.rms() == Approx(std::sqrt(sq / 7.0)).epsilon(1e-14));
  CHECK(s.max_abs() == 7.0);
  const auto j = s.to_json("deg");
  CHECK(j.contains("sigma_deg"));
  CHECK(j.contains("rms_deg"));
  CHECK(j.contains("mean_deg"));
  CHECK(j.contains("max_abs_deg"));
}
