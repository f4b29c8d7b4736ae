// sin and cos of an angle in cycles, against std::sin and std::cos (independent: glibc's
// correctly rounded-to-within-an-ulp implementations), and exactly at the quarter cycles.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "numerics/sincos_cycles.hpp"

TEST_CASE("sincos_cycles agrees with std::sin and std::cos to a few ulp") {
  // 2π f is rounded before std::sin sees it: its error, up to ulp(2π f)/2 ≈ 2.2e-16 · |2π f|
  // at |f| ≤ 3, is the part of the tolerance that grows with f; 4e-16 is the polynomial's own.
  double worst = 0.0;
  for (int i = -300000; i <= 300000; ++i) {
    const double f = i * 1e-5 + 1.234567e-7;
    const double x = 2.0 * std::numbers::pi * f;
    const gpsatt::SinCos e = gpsatt::sincos_cycles(f);
    const double allowed = 4e-16 + 1.2e-16 * std::abs(x);
    worst = std::max(
        worst, std::max(std::abs(e.sin - std::sin(x)), std::abs(e.cos - std::cos(x))) / allowed);
  }
  CHECK(worst < 1.0);
}

TEST_CASE("sincos_cycles is exact at quarter cycles and keeps sin² + cos² = 1") {
  const double quarters[][3] = {{0.0, 0.0, 1.0},   {0.25, 1.0, 0.0},   {0.5, 0.0, -1.0},
                                {0.75, -1.0, 0.0}, {-0.25, -1.0, 0.0}, {7.0, 0.0, 1.0}};
  for (const auto& q : quarters) {
    const gpsatt::SinCos e = gpsatt::sincos_cycles(q[0]);
    CHECK(std::abs(e.sin - q[1]) == 0.0);
    CHECK(std::abs(e.cos - q[2]) == 0.0);
  }
  for (double f = -1.0; f <= 1.0; f += 0.001) {
    const gpsatt::SinCos e = gpsatt::sincos_cycles(f);
    CHECK(std::abs(e.sin * e.sin + e.cos * e.cos - 1.0) < 5e-16);
  }
}
