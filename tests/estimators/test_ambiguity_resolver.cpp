// The ambiguity resolver on constructed phases: a 1 m baseline b(θ) = L (cos θ, 0, −sin θ)
// (no mount rotation), so each satellite's predicted phase is b(θ)·s/λ = a cos θ + b sin θ with
// a = L s_x / λ and b = −L s_z / λ, and its measured phase Δφ = b(θ)·s/λ + bias − N with N an
// integer the test chooses. The expected integers and attitudes are those of the construction.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "estimators/ambiguity_resolver.hpp"

using gpsatt::AmbiguityConfig;
using gpsatt::AmbiguityResolver;
using gpsatt::GpsMeasurements;
using gpsatt::PerObservation;
using gpsatt::PhaseModel;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr int kSatellites = 7;
constexpr double kTheta = 0.3;  // rad
constexpr double kBias = 0.1;   // cycles

// The attitude as the resolver's checks take it, by its cosine and sine.
gpsatt::SinCos trig(double theta) { return {std::sin(theta), std::cos(theta)}; }
// The integers the phases are built with, per observation.
constexpr std::array<std::int64_t, kSatellites> kIntegers = {-2, 0, 3, 1, -1, 5, 2};

// Lines of sight at (azimuth, elevation) in degrees.
Eigen::Vector3d line_of_sight(double az_deg, double el_deg) {
  return {std::cos(el_deg * kDeg) * std::sin(az_deg * kDeg),
          std::cos(el_deg * kDeg) * std::cos(az_deg * kDeg), std::sin(el_deg * kDeg)};
}

struct Sky {
  GpsMeasurements gps;
  PerObservation<PhaseModel> models{};

  // Phases at θ with the bias, each observation's integer, plus `extra` cycles on observation
  // `at` (none: −1).
  explicit Sky(double theta = kTheta, int at = -1, double extra = 0.0) {
    const std::array<std::array<double, 2>, kSatellites> az_el = {
        {{10, 60}, {100, 35}, {200, 20}, {290, 45}, {45, 15}, {160, 75}, {250, 30}}};
    gps.count = kSatellites;
    for (std::size_t j = 0; j < kSatellites; ++j) {
      auto& o = gps.observations[j];
      o.prn = static_cast<int>(j) + 3;
      o.pass = 1;
      o.line_of_sight = line_of_sight(az_el[j][0], az_el[j][1]);
      models[j] = {o.line_of_sight.x() / gpsatt::kL1WavelengthM,
                   -o.line_of_sight.z() / gpsatt::kL1WavelengthM, 0.0};
      o.differential_phase_cycles = predicted(j, theta) + kBias -
                                    static_cast<double>(kIntegers[j]) +
                                    (static_cast<int>(j) == at ? extra : 0.0);
    }
  }
  double predicted(std::size_t j, double theta) const {
    return models[j].at(std::cos(theta), std::sin(theta));
  }
};

// What load() gives.
struct Loaded {
  PerObservation<bool> fixed{};
  PerObservation<std::int64_t> integer{};
  PerObservation<double> phase{};
  int count = 0;
  Loaded(const AmbiguityResolver& resolver, const GpsMeasurements& gps) {
    count = resolver.load(gps, kBias, fixed, integer, phase);
  }
};

// A resolver with every satellite of the sky fixed by the cold search.
AmbiguityResolver fixed_resolver(const AmbiguityConfig& config = {}) {
  AmbiguityResolver resolver(config);
  double theta = 0.0;
  const Sky sky;
  REQUIRE(resolver.cold_search(sky.gps, sky.models, kBias, theta));
  return resolver;
}

}  // namespace

TEST_CASE("the cold search fixes each satellite to the integer its phase was built with") {
  AmbiguityResolver resolver{AmbiguityConfig{}};
  const Sky sky;
  double theta = 0.0;
  REQUIRE(resolver.cold_search(sky.gps, sky.models, kBias, theta));
  CHECK(std::abs(theta - kTheta) < 1e-9);
  const Loaded loaded(resolver, sky.gps);
  CHECK(loaded.count == kSatellites);
  for (std::size_t j = 0; j < kSatellites; ++j) {
    INFO("observation " << j);
    CHECK(loaded.fixed[j]);
    CHECK(loaded.integer[j] == kIntegers[j]);
    // Δφ + N − bias is the predicted phase b(θ)·s/λ.
    CHECK(std::abs(loaded.phase[j] - sky.predicted(j, kTheta)) < 1e-9);
  }
}

TEST_CASE("the cold search refuses too few satellites and a window that excludes the truth") {
  const Sky sky;
  double theta = 0.0;
  // Three satellites, the default minimum being four.
  GpsMeasurements three = sky.gps;
  three.count = 3;
  AmbiguityResolver resolver{AmbiguityConfig{}};
  CHECK_FALSE(resolver.cold_search(three, sky.models, kBias, theta));
  CHECK(Loaded(resolver, sky.gps).count == 0);
  // A window of ±5 deg about θ + 60 deg: the whole circle's best minimum (cost 0, at θ) lies
  // outside it, which contradicts the prior.
  AmbiguityConfig away;
  away.search_center_rad = kTheta + 60 * kDeg;
  away.search_half_width_rad = 5 * kDeg;
  AmbiguityResolver windowed(away);
  CHECK_FALSE(windowed.cold_search(sky.gps, sky.models, kBias, theta));
  // The same window about θ itself finds it.
  AmbiguityConfig about = away;
  about.search_center_rad = kTheta;
  AmbiguityResolver centred(about);
  REQUIRE(centred.cold_search(sky.gps, sky.models, kBias, theta));
  CHECK(std::abs(theta - kTheta) < 1e-9);
}

TEST_CASE("a slip beyond the threshold loses its fix, a residual within it keeps it") {
  AmbiguityResolver resolver = fixed_resolver();
  // Observation 2 slips by one cycle; observation 4 carries 0.2 cycles of error, below the
  // default threshold of 0.25.
  Sky sky(kTheta, 2, 1.0);
  sky.gps.observations[4].differential_phase_cycles += 0.2;
  const Loaded before(resolver, sky.gps);
  REQUIRE(before.count == kSatellites);
  CHECK(resolver.forget_slips(sky.gps, sky.models, trig(kTheta), before.fixed, before.phase));
  const Loaded after(resolver, sky.gps);
  CHECK(after.count == kSatellites - 1);
  CHECK_FALSE(after.fixed[2]);
  CHECK(after.integer[2] == 0);
  CHECK(after.fixed[4]);
  CHECK(after.integer[4] == kIntegers[4]);
  // Nothing left beyond the threshold: nothing lost.
  CHECK_FALSE(resolver.forget_slips(sky.gps, sky.models, trig(kTheta), after.fixed, after.phase));
}

TEST_CASE("against the previous attitude, a change common to all is no slip, a lone jump is") {
  // Every phase 0.4 cycles higher (a bias change, beyond the threshold itself) and observation
  // 5 a further 0.3: their median is 0.4, so only observation 5 departs from it by more than
  // 0.25; the plain check at the attitude would drop all seven.
  AmbiguityResolver resolver = fixed_resolver();
  Sky sky(kTheta, 5, 0.3);
  for (int j = 0; j < kSatellites; ++j)
    sky.gps.observations[static_cast<std::size_t>(j)].differential_phase_cycles += 0.4;
  const Loaded before(resolver, sky.gps);
  CHECK(resolver.forget_jumps(sky.gps, sky.models, trig(kTheta), before.fixed, before.phase));
  const Loaded after(resolver, sky.gps);
  CHECK(after.count == kSatellites - 1);
  CHECK_FALSE(after.fixed[5]);
  AmbiguityResolver plain = fixed_resolver();
  CHECK(plain.forget_slips(sky.gps, sky.models, trig(kTheta), before.fixed, before.phase));
  CHECK(Loaded(plain, sky.gps).count == 0);
}

TEST_CASE("a new satellite is fixed to the nearest integer only when it fits the attitude") {
  // No fixes yet; observation 1 is 0.1 cycles off its construction (within the default 0.15),
  // observation 3 is 0.3 off (beyond it); the others are exact.
  AmbiguityResolver resolver{AmbiguityConfig{}};
  Sky sky(kTheta, 1, 0.1);
  sky.gps.observations[3].differential_phase_cycles += 0.3;
  const PerObservation<bool> none{};
  CHECK(resolver.fix_new(sky.gps, sky.models, kBias, trig(kTheta), none));
  const Loaded loaded(resolver, sky.gps);
  CHECK(loaded.count == kSatellites - 1);
  CHECK(loaded.fixed[1]);
  CHECK(loaded.integer[1] == kIntegers[1]);
  CHECK_FALSE(loaded.fixed[3]);
  CHECK(loaded.integer[6] == kIntegers[6]);
  // Fixed observations are left as they are: nothing new to add.
  CHECK_FALSE(resolver.fix_new(sky.gps, sky.models, kBias, trig(kTheta), loaded.fixed));
}

TEST_CASE("a fix lasts its pass: a new pass or a satellite lost has none") {
  AmbiguityResolver resolver = fixed_resolver();
  Sky sky;
  sky.gps.observations[0].pass = 2;  // tracking restarted
  const Loaded new_pass(resolver, sky.gps);
  CHECK(new_pass.count == kSatellites - 1);
  CHECK_FALSE(new_pass.fixed[0]);
  CHECK(new_pass.integer[0] == 0);
  // The last satellite leaves for an epoch and comes back in the same pass: no fix.
  GpsMeasurements without = Sky().gps;
  without.count = kSatellites - 1;
  resolver.forget_absent(without);
  const Loaded back(resolver, Sky().gps);
  CHECK(back.count == kSatellites - 1);
  CHECK_FALSE(back.fixed[kSatellites - 1]);
  CHECK(back.fixed[0]);
  resolver.forget_all();
  CHECK(Loaded(resolver, Sky().gps).count == 0);
}
