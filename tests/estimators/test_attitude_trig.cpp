// The attitude's kept cosine and sine: the values of std::sin and std::cos to the bit, for the
// angle asked for (a new angle, however near, and the other zero are new angles).
#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>

#include "estimators/attitude_trig.hpp"

namespace {

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

bool exact(gpsatt::SinCos v, double theta) {
  return same_bits(v.sin, std::sin(theta)) && same_bits(v.cos, std::cos(theta));
}

}  // namespace

TEST_CASE("attitude trig: the values of std::sin and std::cos, kept for the angle") {
  gpsatt::AttitudeTrig trig;
  const double theta = 0.3;
  CHECK(exact(trig(theta), theta));
  CHECK(exact(trig(theta), theta));  // kept
  const double next = std::nextafter(theta, 1.0);
  CHECK(exact(trig(next), next));  // one ulp away: computed anew
  CHECK_FALSE(same_bits(trig(next).sin, trig(theta).sin));
  CHECK(exact(trig(0.0), 0.0));
  CHECK(same_bits(trig(-0.0).sin, -0.0));  // sin(−0) = −0: not taken for 0
  CHECK(exact(trig(-2.5), -2.5));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK(std::isnan(trig(nan).sin));
  CHECK(exact(trig(theta), theta));  // after a NaN
}
