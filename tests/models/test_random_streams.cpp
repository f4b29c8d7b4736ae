// Random streams: one per (seed, run index, source), reproducible, independent, N(0, 1).
// Tolerances: 4.5 standard errors for the sample size (a false alarm about once in 150,000).
#include <algorithm>
#include <array>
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

TEST_CASE("the ziggurat's normal draws have the normal's shape, tails included") {
  // n = 1e6 draws. Kurtosis: se √(24/n). Tail beyond the ziggurat's base, |x| > R = 3.654
  // (the rare path): P = erfc(R/√2) = 2.58e-4, binomial se. Kolmogorov–Smirnov distance to Φ:
  // below 2.47/√n, its 1e-5 critical value (√(−ln(α/2)/2)).
  constexpr int n = 1000000;
  auto x = draws({11, 0}, "shape", n);
  double m2 = 0.0, m4 = 0.0;
  int tail = 0;
  for (double v : x) {
    m2 += v * v;
    m4 += v * v * v * v;
    if (std::abs(v) > gpsatt::RandomStream::Ziggurat::kR) ++tail;
  }
  m2 /= n;
  m4 /= n;
  CHECK(std::abs(m4 / (m2 * m2) - 3.0) < 4.5 * std::sqrt(24.0 / n));
  const double p_tail = std::erfc(gpsatt::RandomStream::Ziggurat::kR / std::sqrt(2.0));
  CHECK(std::abs(tail - n * p_tail) < 4.5 * std::sqrt(n * p_tail * (1.0 - p_tail)));
  std::sort(x.begin(), x.end());
  double d = 0.0;
  for (int i = 0; i < n; ++i) {
    const double cdf = 0.5 * std::erfc(-x[static_cast<std::size_t>(i)] / std::sqrt(2.0));
    d = std::max(d, std::max(std::abs(cdf - static_cast<double>(i) / n),
                             std::abs(cdf - static_cast<double>(i + 1) / n)));
  }
  CHECK(d < 2.47 / std::sqrt(static_cast<double>(n)));
}

TEST_CASE("uniform draws cover the unit interval evenly, 1 excluded") {
  // Ten bins of 1e5 draws each expected: χ² with 9 degrees of freedom below 33.7 (p = 1e-4).
  RandomStream stream({5, 0}, "uniform");
  std::array<int, 10> bins{};
  constexpr int n = 1000000;
  int outside = 0;
  for (int i = 0; i < n; ++i) {
    const double u = stream.uniform();
    if (u < 0.0 || u >= 1.0) {
      ++outside;
      continue;
    }
    ++bins[static_cast<std::size_t>(u * 10.0)];
  }
  CHECK(outside == 0);
  double chi2 = 0.0;
  for (int b : bins) chi2 += (b - n / 10.0) * (b - n / 10.0) / (n / 10.0);
  CHECK(chi2 < 33.7);
}
