// The receiver software on recorded data: the shipped two-receiver RINEX 3 files
// (tests/data/real/static_1m_2024-06-24, 5 min at 1 Hz) through scenarios/real_static_1m.yaml.
// The reference is independent of this project: RTKLIB 2.4.3 b34 (Debian's rnx2rtkp), moving
// base, GPS L1 only, elevation mask 10 deg, on the same files: 300 of 300 epochs fixed, heading
// base → rover 193.0850 deg, 0.0554 deg (1σ) epoch to epoch, baseline 0.98885 m
// (tests/data/real/README.md; tests/sim/rtklib_real.sh recomputes it live).
#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "run_summary.hpp"

namespace {

const std::string kScenario = std::string(GPSATT_SOURCE_DIR) + "/scenarios/real_static_1m.yaml";
constexpr double kRtklibHeadingDeg = 193.0850;
constexpr double kRtklibSigmaDeg = 0.0554;
constexpr double kRtklibLengthM = 0.98885;

}  // namespace

TEST_CASE("recorded data: the heading agrees with RTKLIB's within 0.05 deg, its σ no worse") {
  const auto s = gpsatt::test::summary_of_file(kScenario, {});
  const auto& r = s.at("recorded");
  CHECK(r.at("epochs_replayed").get<int>() == 301);
  CHECK(s.at("gps").at("valid_epochs").get<int>() == 301);
  // One cold search and nothing lost after: the clock difference (0.54 ms) and the sampling
  // offset it causes are handled.
  CHECK(s.at("gps").at("cold_searches").get<int>() == 1);
  CHECK(r.at("max_clock_difference_s").get<double>() == Approx(5.39e-4).margin(1e-5));
  const double mean = r.at("mean_heading_deg").at("raw").get<double>();
  const double sigma = r.at("heading_sigma_deg").at("raw").get<double>();
  CHECK(mean == Approx(kRtklibHeadingDeg).margin(0.05));
  // The epoch-to-epoch scatter is deterministic (no random stream on recorded data): no worse
  // than RTKLIB's (measured 0.0548 deg) with 1 % for the last digit of the reference.
  CHECK(sigma <= kRtklibSigmaDeg * 1.01);
  // The filters smooth it: every one below the raw scatter.
  for (const char* f : {"simple_kin", "multipath_kin", "simple_dyn", "multipath_dyn"}) {
    INFO(f);
    CHECK(r.at("heading_sigma_deg").at(f).get<double>() < 0.7 * sigma);
    CHECK(r.at("mean_heading_deg").at(f).get<double>() == Approx(kRtklibHeadingDeg).margin(0.06));
  }
}

TEST_CASE("recorded data: the 3-D baseline's length agrees with RTKLIB's within 1 mm") {
  const auto s = gpsatt::test::summary_of_file(
      kScenario, {"receiver.software.solution=baseline_3d", "estimators=[]"});
  const auto& r = s.at("recorded");
  CHECK(r.at("baseline_length_m").at("mean_m").get<double>() ==
        Approx(kRtklibLengthM).margin(1e-3));
  // b = base − rover in ENU; RTKLIB's rover − base is (−0.2239, −0.9631, +0.0078) m.
  const auto b = r.at("baseline_base_minus_rover_enu_m");
  CHECK(b[0].get<double>() == Approx(0.2239).margin(2e-3));
  CHECK(b[1].get<double>() == Approx(0.9631).margin(2e-3));
  CHECK(b[2].get<double>() == Approx(-0.0078).margin(3e-3));
}

TEST_CASE("recorded data: two receivers' clocks treated as one spoil the fixing") {
  // The same files with `clocks: shared`: the 0.54 ms clock difference (about 800,000 cycles,
  // drifting by 145 cycles a second) is left in the single differences: no epoch gets a fix.
  const auto s =
      gpsatt::test::summary_of_file(kScenario, {"gps.rinex.clocks=shared", "estimators=[]"});
  CHECK(s.at("gps").at("valid_epochs").get<int>() == 0);
}

TEST_CASE("recorded data at 30 s: every 30th epoch of the 1 Hz files") {
  const auto s = gpsatt::test::summary_of_file(kScenario, {"sample_time_s=30", "estimators=[]"});
  CHECK(s.at("recorded").at("epochs_replayed").get<int>() == 11);
  CHECK(s.at("gps").at("valid_epochs").get<int>() == 11);
  CHECK(s.at("recorded").at("mean_heading_deg").at("raw").get<double>() ==
        Approx(kRtklibHeadingDeg).margin(0.05));
}

TEST_CASE("recorded data: a reference heading is what the metrics are taken against") {
  const auto s = gpsatt::test::summary_of_file(
      kScenario, {"gps.rinex.reference_heading_deg=193.085", "estimators=[]"});
  const auto& r = s.at("recorded");
  CHECK(r.at("judged_against").get<std::string>() == "reference_heading");
  // The raw metric's mean is the heading's mean less the reference.
  CHECK(s.at("metrics").at("raw").at("mean_deg").get<double>() ==
        Approx(r.at("mean_heading_deg").at("raw").get<double>() - 193.085).margin(1e-9));
}
