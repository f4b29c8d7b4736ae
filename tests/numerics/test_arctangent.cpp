// atan2 over arrays against std::atan2 (independent: glibc's correctly rounded one), at the
// quadrants' edges and exactly where it is exact.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "numerics/arctangent.hpp"

namespace {
// |a − b| in units of the last place of b.
double ulps(double a, double b) {
  const double ulp = std::abs(std::nextafter(b, 2.0 * b + 1.0) - b);
  return std::abs(a - b) / ulp;
}
}  // namespace

TEST_CASE("arctangent2 agrees with std::atan2 within an ulp") {
  // Fixed seed; the whole plane at several scales, near the real axis (the reflector model's
  // products z_1 z̄_2 lie there), and the reduction's interval edges 7/16 and 11/16.
  std::mt19937_64 engine(20261225);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<double> y, x;
  for (int i = 0; i < 400000; ++i) {
    double a = uniform(engine), b = uniform(engine);
    if (i % 4 == 0) b = 1.0 + 0.6 * b, a *= 0.6;
    if (i % 7 == 0) a *= 1e-7;
    if (i % 11 == 0) a *= 1e200, b *= 1e200;
    if (i % 13 == 0) a *= 1e-200, b *= 1e-200;
    y.push_back(a);
    x.push_back(b);
  }
  for (const double t : {7.0 / 16.0, 11.0 / 16.0, 1.0}) {
    for (int k = -3; k <= 3; ++k) {
      const double r = t + k * 1e-16;
      for (const double sx : {1.0, -1.0}) {
        for (const double sy : {1.0, -1.0}) {
          y.push_back(sy * r), x.push_back(sx * 1.0);  // |y/x| at the edge
          y.push_back(sy * 1.0), x.push_back(sx * r);  // and swapped
        }
      }
    }
  }
  std::vector<double> out(y.size());
  gpsatt::arctangent2(y.data(), x.data(), out.data(), y.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    worst = std::max(worst, ulps(out[i], std::atan2(y[i], x[i])));
    REQUIRE(out[i] == gpsatt::arctangent2(y[i], x[i]));  // the array form, the same bits
  }
  CHECK(worst <= 1.0);
}

TEST_CASE("arctangent2 is exact on the axes and keeps the sign of y") {
  using gpsatt::arctangent2;
  CHECK(arctangent2(0.0, 1.0) == 0.0);
  CHECK(std::signbit(arctangent2(-0.0, 1.0)));
  CHECK(arctangent2(0.0, -1.0) == std::numbers::pi);
  CHECK(arctangent2(-0.0, -1.0) == -std::numbers::pi);
  CHECK(arctangent2(1.0, 0.0) == std::numbers::pi / 2);
  CHECK(arctangent2(-2.5, 0.0) == -std::numbers::pi / 2);
  CHECK(arctangent2(0.0, 0.0) == 0.0);
  CHECK(arctangent2(1.0, 1.0) == std::atan2(1.0, 1.0));
  CHECK(arctangent2(-1.0, -1.0) == std::atan2(-1.0, -1.0));
}
