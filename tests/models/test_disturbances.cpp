#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "models/disturbances.hpp"
#include "models/rigid_body.hpp"

using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

TEST_CASE("the plant derivative is (ω, (held + Σ sinusoids) / J)") {
  gpsatt::SingleAxisPlant plant{200.0, {{0.01, 1.0, 0.0}, {0.02, 2.0, 0.5}}};
  const double x[2] = {0.1, -0.2};
  double f[2];
  plant.derivative(1.5, 0.3, x, f);
  CHECK(f[0] == -0.2);
  CHECK_THAT(f[1],
             WithinAbs((0.3 + 0.01 * std::sin(1.5) + 0.02 * std::sin(3.0 + 0.5)) / 200.0, 1e-17));
}

TEST_CASE("held disturbances: constants add, a random walk steps by σ√T") {
  gpsatt::DisturbanceParams params;
  params.constants_nm = {0.001, 0.002};
  CHECK_THAT(gpsatt::HeldDisturbances(params, {1, 0}, 1.0).next_interval_nm(),
             WithinAbs(0.003, 1e-18));

  params.constants_nm.clear();
  params.random_walks = {{0.5, 2.0e-3}};
  constexpr double T = 0.25;
  gpsatt::HeldDisturbances walk(params, {1, 0}, T);
  constexpr int n = 40000;
  double previous = walk.next_interval_nm();
  CHECK(previous == 0.5);  // the first interval holds the initial value
  double sum_sq = 0.0;
  for (int i = 0; i < n; ++i) {
    const double now = walk.next_interval_nm();
    sum_sq += (now - previous) * (now - previous);
    previous = now;
  }
  // Increment σ = 2e-3·√0.25 = 1e-3; the standard error of the estimate is σ/√(2n).
  CHECK_THAT(std::sqrt(sum_sq / n), WithinRel(1.0e-3, 4.5 / std::sqrt(2.0 * n)));
}
