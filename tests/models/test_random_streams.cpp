// Random streams: one per (seed, run index, source), reproducible, independent, N(0, 1).
// Tolerances: 4.5 standard errors for the sample size (a false alarm about once in 150,000).
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "models/random_streams.hpp"

using gpsatt::RandomStream;
using gpsatt::StreamKey;

namespace {
std::vector<double> draws(StreamKey key, const char* source, int n) {
  RandomStream stream(key, source);
  std::vector<double> out(static_cast<std::size_t>(n));
  for (auto& x : out) x = stream.normal();
  return out;
}
}  // namespace

TEST_CASE("a stream is reproduced by its key and name alone") {
  CHECK(draws({7, 0}, "feedback.attitude_noise", 100) ==
        draws({7, 0}, "feedback.attitude_noise", 100));
}

TEST_CASE("seed, run index and source name each give another stream") {
  const auto base = draws({7, 0}, "a", 10);
  CHECK(base != draws({8, 0}, "a", 10));
  CHECK(base != draws({7, 1}, "a", 10));
  CHECK(base != draws({7, 0}, "b", 10));
  CHECK(gpsatt::derive_stream_seed({7, 0}, "a") != gpsatt::derive_stream_seed({0, 7}, "a"));
}

TEST_CASE(
    "normal draws have mean 0, sigma 1, no lag-one correlation, and streams are uncorrelated") {
  constexpr int n = 200000;
  const auto x = draws({42, 3}, "x", n);
  const auto y = draws({42, 3}, "y", n);
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= n;
  double var = 0.0, lag1 = 0.0, cross = 0.0;
  for (int i = 0; i < n; ++i) {
    var += (x[i] - mean) * (x[i] - mean);
    cross += x[i] * y[i];
    if (i > 0) lag1 += x[i] * x[i - 1];
  }
  var /= n - 1;
  const double se = 1.0 / std::sqrt(static_cast<double>(n));
  CHECK(std::abs(mean) < 4.5 * se);
  CHECK(std::abs(std::sqrt(var) - 1.0) < 4.5 * se / std::sqrt(2.0));  // se of σ: σ/√(2n)
  CHECK(std::abs(lag1 / n) < 4.5 * se);
  CHECK(std::abs(cross / n) < 4.5 * se);
}
