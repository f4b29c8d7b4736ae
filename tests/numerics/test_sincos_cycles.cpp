// sin and cos of an angle in cycles, against std::sin and std::cos (independent: glibc's
// correctly rounded-to-within-an-ulp implementations), and exactly at the quarter cycles.
#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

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

namespace {
// The array form as the reflector model calls it: cloned for the wider vectors where the
// processor has them (the lanes' operations are the same, so are the bits).
__attribute__((target_clones("avx512f", "avx2", "default"))) void sincos_cycles_cloned(
    const double* cycles, double* sin_out, double* cos_out, std::size_t n) {
  gpsatt::sincos_cycles(cycles, sin_out, cos_out, n);
}
}  // namespace

TEST_CASE("sincos_cycles over an array gives the bits of one angle at a time") {
  // Every quarter and eighth of a cycle (where the reduction's roundings tie) and their
  // neighbours an ulp away, zeros of both signs, large and negative angles, and a fine sweep.
  std::vector<double> f;
  for (int k = -64; k <= 64; ++k) {
    const double x = k / 8.0;
    f.insert(f.end(), {x, std::nextafter(x, -1e9), std::nextafter(x, 1e9)});
  }
  f.insert(f.end(), {0.0, -0.0, 1e9 + 0.3, -12345.678, 0.5 - 1e-17, 1e-300});
  for (int i = -20000; i <= 20000; ++i) f.push_back(i * 1.37e-4 + 3.1e-9);
  std::vector<double> s(f.size()), c(f.size());
  sincos_cycles_cloned(f.data(), s.data(), c.data(), f.size());
  std::size_t differing = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const gpsatt::SinCos e = gpsatt::sincos_cycles(f[i]);
    // Bit patterns: the sign of a zero counts.
    differing += std::bit_cast<std::uint64_t>(e.sin) != std::bit_cast<std::uint64_t>(s[i]) ||
                 std::bit_cast<std::uint64_t>(e.cos) != std::bit_cast<std::uint64_t>(c[i]);
  }
  CHECK(differing == 0);
}
