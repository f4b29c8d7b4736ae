// The receiver software on recorded data: the shipped two-receiver RINEX 3 files
// (tests/data/real/static_1m_2024-06-24, 5 min at 1 Hz) through scenarios/real_static_1m.yaml.
// The reference is independent of this project: RTKLIB 2.4.3 b34 (Debian's rnx2rtkp), moving
// base, GPS L1 only, elevation mask 10 deg, on the same files: 300 of 300 epochs fixed, heading
// base → rover 193.0850 deg, 0.0554 deg (1σ) epoch to epoch, baseline 0.98885 m
// (tests/data/real/README.md; tests/sim/rtklib_real.sh recomputes it live).
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "../temp_dir.hpp"
#include "real_rinex.hpp"
#include "run_summary.hpp"
#include "sim/engine/run.hpp"
#include "sim/scenario/scenario_loader.hpp"

namespace {

const std::string kScenario = std::string(GPSATT_SOURCE_DIR) + "/scenarios/real_static_1m.yaml";
constexpr double kRtklibHeadingDeg = 193.0850;
constexpr double kRtklibSigmaDeg = 0.0554;
constexpr double kRtklibLengthM = 0.98885;

}  // namespace

TEST_CASE("recorded data: the heading agrees with RTKLIB's within 0.005 deg, its σ no worse") {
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
  // The target is 0.05 deg; held to 0.005 (measured 0.0004) so that a partial regression of
  // the clock or sampling handling fails.
  CHECK(mean == Approx(kRtklibHeadingDeg).margin(0.005));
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

TEST_CASE("recorded data: RTKLIB run now on the same files agrees with gpsatt") {
  // rnx2rtkp (Debian's rtklib, installed by scripts/setup; missing, the test fails) in moving-
  // base mode prints the rover's position relative to the base, E N U (m), per epoch.
  const gpsatt::test::TempDir dir("gpsatt-rtklib");
  const std::string& data = gpsatt::test::kRealData;
  const std::string pos = (dir.path() / "mb.pos").string();
  const std::string command = "rnx2rtkp -k " + std::string(GPSATT_SOURCE_DIR) +
                              "/tests/reference/rtklib_gps_l1.conf -p 4 -f 1 -a -t " + data +
                              "/rover.obs " + data + "/base.obs " + data + "/base.nav -o " + pos +
                              " 2>/dev/null";
  REQUIRE(std::system(command.c_str()) == 0);
  std::ifstream in(pos);
  std::vector<double> headings;
  int fixed = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '%') continue;
    std::istringstream f(line);
    std::string date, time;
    double e = 0, n = 0, u = 0;
    int q = 0;
    f >> date >> time >> e >> n >> u >> q;
    double h = std::atan2(e, n) * 180.0 / std::numbers::pi;
    headings.push_back(h < 0 ? h + 360.0 : h);
    fixed += q == 1 ? 1 : 0;
  }
  REQUIRE(headings.size() == 300);
  CHECK(fixed == 300);
  double mean = 0.0;
  for (double h : headings) mean += h / static_cast<double>(headings.size());
  double var = 0.0;
  for (double h : headings)
    var += (h - mean) * (h - mean) / static_cast<double>(headings.size() - 1);
  const auto s = gpsatt::test::summary_of_file(kScenario, {"estimators=[]"});
  const auto& r = s.at("recorded");
  // Target: the mean within 0.05 deg of RTKLIB's, the epoch-to-epoch σ no worse (1 %: the two
  // use different epochs' sets, 300 against 301).
  CHECK(r.at("mean_heading_deg").at("raw").get<double>() == Approx(mean).margin(0.005));
  CHECK(r.at("heading_sigma_deg").at("raw").get<double>() <= 1.01 * std::sqrt(var));
  // And what this test's constants say RTKLIB gives.
  CHECK(mean == Approx(kRtklibHeadingDeg).margin(5e-4));
  CHECK(std::sqrt(var) == Approx(kRtklibSigmaDeg).margin(5e-4));
}

namespace {

// The shipped files' first `epochs` epochs, with `edit` applied to each GPS line of the rover's
// (its epoch index and the line), written into `dir` with a scenario on them.
template <class Edit>
std::string edited_copy(const std::filesystem::path& dir, int epochs, Edit edit) {
  const std::string& data = gpsatt::test::kRealData;
  std::ofstream(dir / "base.obs") << gpsatt::test::rinex_epochs(data + "/base.obs", 0, epochs);
  std::ofstream(dir / "rover.obs")
      << gpsatt::test::rinex_epochs(data + "/rover.obs", 0, epochs, edit);
  std::filesystem::copy_file(data + "/base.nav", dir / "base.nav");
  std::ifstream in(kScenario);
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  for (const char* name : {"base.obs", "rover.obs", "base.nav"}) {
    const std::string from = "../tests/data/real/static_1m_2024-06-24/" + std::string(name);
    yaml.replace(yaml.find(from), from.size(), name);
  }
  yaml.replace(yaml.find("duration_s: 300"), 15, "duration_s: " + std::to_string(epochs - 1));
  std::ofstream(dir / "s.yaml") << yaml;
  return (dir / "s.yaml").string();
}

// The L1C field of a GPS line of these files (types X1 C1C L1C ...): 16 characters each after
// the satellite's 3, value F14.3 then LLI and signal strength digits.
constexpr std::size_t kL1cColumn = 3 + 2 * 16;

}  // namespace

TEST_CASE("recorded data: an LLI flag restarts the satellite's pass, which fixes again") {
  const gpsatt::test::TempDir dir("gpsatt-lli");
  const std::string yaml = edited_copy(dir.path(), 60, [](int epoch, std::string& line) {
    if (epoch == 30 && line.rfind("G05", 0) == 0) line[kL1cColumn + 14] = '1';
  });
  const auto s = gpsatt::test::summary_of_file(yaml, {"estimators=[]"});
  CHECK(s.at("recorded").at("lli_restarts").get<int>() == 1);
  CHECK(s.at("gps").at("valid_epochs").get<int>() == 60);
  // G05 joins again at once: every observation of every epoch fixed (9 satellites × 60).
  CHECK(s.at("gps").at("fixed_observations").get<int>() == 540);
}

TEST_CASE("recorded data: an unflagged cycle slip is found by the software and refixed") {
  // One cycle added to G05's rover phase from epoch 30 on, with no LLI: the heading must not
  // follow it (a 1-cycle error on one satellite would move it by about a degree).
  const gpsatt::test::TempDir dir("gpsatt-slip");
  const std::string yaml = edited_copy(dir.path(), 60, [](int epoch, std::string& line) {
    if (epoch < 30 || line.rfind("G05", 0) != 0) return;
    const double value = std::stod(line.substr(kL1cColumn, 14)) + 1.0;
    char field[32];
    std::snprintf(field, sizeof field, "%14.3f", value);
    line.replace(kL1cColumn, 14, field);
  });
  const auto slipped = gpsatt::test::summary_of_file(yaml, {"estimators=[]"});
  const gpsatt::test::TempDir clean_dir("gpsatt-noslip");
  const std::string clean = edited_copy(clean_dir.path(), 60, [](int, std::string&) {});
  const auto reference = gpsatt::test::summary_of_file(clean, {"estimators=[]"});
  CHECK(slipped.at("gps").at("valid_epochs").get<int>() == 60);
  const auto& a = slipped.at("metrics").at("raw");
  const auto& b = reference.at("metrics").at("raw");
  // Against the same first epoch: the slip moves the largest error by under 0.01 deg.
  CHECK(a.at("max_abs_deg").get<double>() ==
        Approx(b.at("max_abs_deg").get<double>()).margin(0.01));
}

TEST_CASE("gpsatt's own RINEX read back: a static pair's heading as the synthetic run had it") {
  // A synthetic static pair (the vertical axis, heading 193 deg, 1 m, 2.5 mm noise, no
  // multipath) written to RINEX, then replayed through gps.source: rinex. Both receivers'
  // clocks separate (0.2 ms apart and drifting): the replay must take out their common offset
  // and their sampling offset, whose ρ̇ Δt / λ reaches 0.8 cycles here. The reference is the
  // synthetic run itself: the same phases to the files' 1e-3 cycles, so the same headings to
  // well under the noise (ADOP ≈ 1: 1e-3 cycles is 0.01 deg at most, 0.003 deg typically).
  const gpsatt::test::TempDir dir("gpsatt-roundtrip");
  const std::string almanac = std::string(GPSATT_SOURCE_DIR) + "/tests/data/yuma_2020-01-01.alm";
  const std::string synthetic =
      "name: pair\nseed: 2\nduration_s: 120\n"
      "controller: {reference: {type: constant, value_deg: 193}}\n"
      "gps:\n  start: {date: \"2020-01-01T06:00:00\"}\n  constellation: {source: yuma, file: " +
      almanac +
      "}\n  platform: {type: ground, attitude: reference, axis: vertical}\n"
      "  antennas: {antenna1_m: [0, 0, 0], antenna2_m: [1, 0, 0]}\n"
      "receiver: {clocks: separate, channels: 16, software: {line_bias: {mode: none}}}\n"
      "output: {rinex: true}\n";
  const auto first = gpsatt::run_scenario(gpsatt::load_scenario_text(synthetic, "<synthetic>", {}),
                                          dir.path() / "synthetic");
  std::ofstream(dir.path() / "replay.yaml")
      << "name: replay\nduration_s: 120\ngps:\n  source: rinex\n  rinex: {base: "
         "synthetic/rinex/base.obs, rover: synthetic/rinex/rover.obs, nav: "
         "synthetic/rinex/nav.rnx, reference_heading_deg: 193}\n"
         "  platform: {type: ground, axis: vertical}\n"
         "  antennas: {antenna1_m: [0, 0, 0], antenna2_m: [1, 0, 0]}\n"
         "receiver: {channels: 16}\n";
  const auto replay = gpsatt::test::summary_of_file((dir.path() / "replay.yaml").string(), {});
  const auto& a = first.summary.at("metrics").at("raw");
  const auto& b = replay.at("metrics").at("raw");
  CHECK(replay.at("gps").at("valid_epochs").get<int>() ==
        first.summary.at("gps").at("valid_epochs").get<int>());
  CHECK(replay.at("gps").at("valid_epochs").get<int>() == 121);
  CHECK(b.at("mean_deg").get<double>() == Approx(a.at("mean_deg").get<double>()).margin(0.003));
  CHECK(b.at("sigma_deg").get<double>() == Approx(a.at("sigma_deg").get<double>()).margin(0.003));
  // The model's own fixes judged right with the clock term in the bias (no wrong fix).
  CHECK(first.summary.at("gps").at("wrong_fixes").get<int>() == 0);
  CHECK(replay.at("recorded").at("max_clock_difference_s").get<double>() ==
        Approx(2e-4).margin(1e-5));
}

TEST_CASE("recorded data at 30 s: an LLI flag in an epoch passed over still restarts the pass") {
  const gpsatt::test::TempDir dir("gpsatt-lli30");
  const std::string yaml = edited_copy(dir.path(), 61, [](int epoch, std::string& line) {
    if (epoch == 31 && line.rfind("G05", 0) == 0) line[kL1cColumn + 14] = '1';
  });
  const auto s = gpsatt::test::summary_of_file(yaml, {"estimators=[]", "sample_time_s=30"});
  CHECK(s.at("recorded").at("epochs_replayed").get<int>() == 3);
  CHECK(s.at("recorded").at("lli_restarts").get<int>() == 1);
}
