// atan2 over arrays against atan2l (x87 extended precision, 11 more bits than a double: its
// rounding is a two-thousandth of the double's ulp, so it stands for the exact value) and
// glibc's atan2; the array form as the reflector model calls it (cloned for AVX-512 and AVX2)
// against one pair at a time, bit for bit; exactly on the axes; NaN and infinities.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "numerics/arctangent.hpp"

namespace {

// The array form as the reflector model calls it: cloned for the wider vectors where the
// processor has them (the lanes' operations are the same, so are the bits).
__attribute__((target_clones("avx512f", "avx2", "default"))) void arctangent2_cloned(
    const double* y, const double* x, double* out, std::size_t n) {
  gpsatt::arctangent2(y, x, out, n);
}

// The ulp of a double at |v|.
double ulp(double v) {
  const double a = std::fabs(v);
  return std::nextafter(a, std::numeric_limits<double>::infinity()) - a;
}

// Fixed seed: the whole plane; near the real axis (the reflector model's products z_1 z̄_2 lie
// there); tiny ratios; both large (past 2¹⁰⁰⁰, where the function scales), both tiny, both
// subnormal; and the reduction's interval edges 7/16, 11/16 and 1, each side, both octants.
void points(std::vector<double>& y, std::vector<double>& x) {
  std::mt19937_64 engine(20261225);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int i = 0; i < 400000; ++i) {
    double a = uniform(engine), b = uniform(engine);
    if (i % 4 == 0) b = 1.0 + 0.6 * b, a *= 0.6;
    if (i % 7 == 0) {
      a *= 1e-7;
    } else if (i % 11 == 0) {
      a *= 1e200, b *= 1e200;
    } else if (i % 13 == 0) {
      a *= 1e308, b *= 1e308;
    } else if (i % 17 == 0) {
      a *= 1e-200, b *= 1e-200;
    } else if (i % 19 == 0) {
      a *= 1e-310, b *= 1e-310;
    }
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
}

}  // namespace

TEST_CASE("arctangent2: 1.5 ulp from the exact value, within an ulp of glibc's") {
  std::vector<double> y, x;
  points(y, x);
  std::vector<double> out(y.size()), cloned(y.size());
  gpsatt::arctangent2(y.data(), x.data(), out.data(), y.size());
  arctangent2_cloned(y.data(), x.data(), cloned.data(), y.size());
  double worst = 0.0, sum = 0.0, from_glibc = 0.0;
  int counted = 0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    // The array forms give the bits of one pair at a time.
    REQUIRE(std::isfinite(out[i]));
    REQUIRE(out[i] == gpsatt::arctangent2(y[i], x[i]));
    REQUIRE(cloned[i] == out[i]);
    const long double exact = atan2l(y[i], x[i]);
    const double u = ulp(static_cast<double>(exact));
    const auto error = static_cast<double>(std::fabs(static_cast<long double>(out[i]) - exact) / u);
    worst = std::max(worst, error);
    sum += error;
    ++counted;
    from_glibc = std::max(from_glibc, std::fabs(out[i] - std::atan2(y[i], x[i])) / u);
  }
  // Measured: 1.451 ulp at most, 0.317 on average (the same points every time); the
  // polynomial's error, within an ulp, and the ratio's rounding, half an ulp of t, bound it by
  // 1.5. Each lo part left out (of π, π/2, π/4 or atan ½) was measured to raise the average to
  // 0.327–0.349, or the worst to 1.58.
  CHECK(worst <= 1.5);
  CHECK(sum / counted <= 0.325);
  CHECK(from_glibc <= 1.0);
}

TEST_CASE("arctangent2 is exact on the axes, keeps the sign of y, propagates NaN") {
  using gpsatt::arctangent2;
  constexpr double inf = std::numeric_limits<double>::infinity();
  CHECK(arctangent2(0.0, 1.0) == 0.0);
  CHECK(std::signbit(arctangent2(-0.0, 1.0)));
  CHECK(arctangent2(0.0, -1.0) == std::numbers::pi);
  CHECK(arctangent2(-0.0, -1.0) == -std::numbers::pi);
  CHECK(arctangent2(1.0, 0.0) == std::numbers::pi / 2);
  CHECK(arctangent2(-2.5, 0.0) == -std::numbers::pi / 2);
  CHECK(arctangent2(0.0, 0.0) == 0.0);
  CHECK(arctangent2(1.0, 1.0) == std::atan2(1.0, 1.0));
  CHECK(arctangent2(-1.0, -1.0) == std::atan2(-1.0, -1.0));
  // One infinite operand: the axes' values; NaN in, NaN out.
  CHECK(arctangent2(1.0, inf) == 0.0);
  CHECK(arctangent2(1.0, -inf) == std::numbers::pi);
  CHECK(arctangent2(-inf, 3.0) == -std::numbers::pi / 2);
  CHECK(std::isnan(arctangent2(0.3, std::nan(""))));
  CHECK(std::isnan(arctangent2(std::nan(""), 2.0)));
  CHECK(std::isnan(arctangent2(inf, inf)));
}
