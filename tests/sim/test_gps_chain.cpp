// The GPS chain end to end: truth → receiver model → record → receiver software.
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <string>

#include "../temp_dir.hpp"
#include "run_summary.hpp"
#include "sim/engine/closed_loop.hpp"
#include "sim/engine/run.hpp"
#include "sim/scenario/scenario_loader.hpp"

using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct WorstError final : gpsatt::EpochObserver {
  double worst = 0.0;
  int invalid = 0;
  int epochs = 0;
  void on_epoch(const gpsatt::EpochRecord& e) override {
    ++epochs;
    if (!e.gps_solution.valid) {
      ++invalid;
      return;
    }
    worst = std::max(worst, std::abs(std::remainder(e.gps_solution.theta_rad - e.antenna_theta_rad,
                                                    2 * std::numbers::pi)));
  }
};

WorstError run_observed(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  const auto loaded = gpsatt::load_scenario_text(yaml, "<test>", overrides);
  WorstError observer;
  gpsatt::run_closed_loop(loaded.scenario, 0, observer);
  return observer;
}

using gpsatt::test::summary_of_file;

const std::string kScenarios = std::string(GPSATT_SOURCE_DIR) + "/scenarios/";

const char* const kNoiseFree =
    "name: t\nseed: 2\nduration_s: 3600\n"
    "gps: {start: {week: 2086, tow_s: 259218}}\n"
    "multipath: []\n"
    "receiver: {phase_noise_std_mm: 0}\n";

}  // namespace

TEST_CASE("noise-free and multipath-free, the LS attitude is the truth at every epoch") {
  SECTION("LEO, closed loop, single-axis and 3-D") {
    for (const char* solution : {"single_axis", "baseline_3d"}) {
      const auto r =
          run_observed(kNoiseFree, {std::string("receiver.software.solution=") + solution});
      INFO(solution << ": worst " << r.worst << " rad, " << r.invalid << " invalid epochs");
      CHECK(r.invalid == 0);
      CHECK(r.worst < 1e-9);
    }
  }
  SECTION("ground facility, a tilted and turned table slewing through 30 deg") {
    const auto r = run_observed(
        kNoiseFree,
        {"gps.platform={type: ground, heading_deg: 30, inner_tilt_deg: 5}",
         "controller.reference={type: ramp, rate_dps: 0.01, start_s: 100, stop_s: 3100}",
         "receiver.software.line_bias.mode=none",
         "receiver.software.ambiguity.search_half_width_deg=180"});
    INFO("worst " << r.worst << " rad, " << r.invalid << " invalid epochs");
    CHECK(r.invalid == 0);
    CHECK(r.worst < 1e-9);
  }
}

TEST_CASE("visibility scheduling changes no output but rounding, on both platforms") {
  // Skipped satellites restart Kepler's iteration from another point: results agree to
  // rounding (1e-12 relative), and the tracked set is the same at every epoch.
  struct Record final : gpsatt::EpochObserver {
    std::vector<double> values;
    void on_epoch(const gpsatt::EpochRecord& e) override {
      for (int j = 0; j < e.measurements.gps.count; ++j) {
        const auto& o = e.measurements.gps.observations[static_cast<std::size_t>(j)];
        values.push_back(o.prn);
        values.push_back(o.differential_phase_cycles);
      }
      values.push_back(e.gps_solution.theta_rad);
    }
  };
  // The real 31-satellite almanac shipped with the tests.
  const std::string yuma = std::string(GPSATT_SOURCE_DIR) + "/tests/data/yuma_2020-01-01.alm";
  REQUIRE(fs::exists(yuma));
  for (const char* platform : {"{type: leo}", "{type: ground}"}) {
    std::vector<std::string> o = {
        "duration_s=7200", std::string("gps.platform=") + platform,
        "controller.reference={type: sinusoid, amplitude_deg: 30, frequency_hz: 0.0005}"};
    o.push_back("gps.constellation={source: yuma, file: " + yuma + "}");
    auto loaded = gpsatt::load_scenario_file(
        std::string(GPSATT_SOURCE_DIR) + "/scenarios/leo_closed_loop.yaml", o);
    Record on, off;
    gpsatt::run_closed_loop(loaded.scenario, 0, on);
    loaded.scenario.gps.receiver.schedule_visibility = false;
    gpsatt::run_closed_loop(loaded.scenario, 0, off);
    INFO(platform);
    REQUIRE(on.values.size() == off.values.size());
    CHECK(on.values.size() > 7200 * 10);
    double worst = 0.0;
    for (std::size_t i = 0; i < on.values.size(); ++i) {
      worst = std::max(
          worst, std::abs(on.values[i] - off.values[i]) / std::max(1.0, std::abs(off.values[i])));
    }
    CHECK(worst < 1e-12);
  }
}

TEST_CASE("an attitude-level generator moves the LS attitude by its own error") {
  // With only the attitude-level AR(1), the phases are those of a baseline turned by x_mp to
  // first order (b + b′ x_mp): the LS attitude error is x_mp but for the second-order term
  // ½ x_mp² Σp′p″ / Σp′², whose geometric factor stays below 1 in this geometry (0.24 seen).
  struct Check final : gpsatt::EpochObserver {
    double worst = 0.0;
    double largest = 0.0;
    double ratio = 0.0;
    void on_epoch(const gpsatt::EpochRecord& e) override {
      if (!e.gps_solution.valid) return;
      const double error = e.gps_solution.theta_rad - e.antenna_theta_rad;
      worst = std::max(worst, std::abs(error - e.gps_truth.attitude_multipath_rad));
      const double x = e.gps_truth.attitude_multipath_rad;
      if (std::abs(x) > 1e-3) ratio = std::max(ratio, std::abs(error - x) / (0.5 * x * x));
      largest = std::max(largest, std::abs(e.gps_truth.attitude_multipath_rad));
    }
  } check;
  const auto loaded = gpsatt::load_scenario_text(
      kNoiseFree, "<test>", {"multipath=[{type: attitude_ar1, a_mp: 0.98, b_mp_deg: 0.044}]"});
  gpsatt::run_closed_loop(loaded.scenario, 0, check);
  CHECK(check.largest > 0.2 * kDeg);
  CHECK(check.ratio > 0.0);
  CHECK(check.ratio < 1.0);
  CHECK(check.worst < 0.5 * check.largest * check.largest);
}

TEST_CASE("ambiguity success per epoch at 3 mm with multipath, five or more satellites") {
  // Two hours of the LEO scenario with 3 mm noise. Counted per epoch with ≥ 5 satellites: every
  // satellite fixed, and fixed right (against the truth integers).
  const std::string leo = kScenarios + "leo_closed_loop.yaml";
  const std::vector<std::string> base = {"duration_s=7200", "receiver.phase_noise_std_mm=3",
                                         "output.timeseries=false"};
  const auto rate = [](const nlohmann::ordered_json& s) {
    return s["gps"]["ambiguity_success_rate_5_or_more"].get<double>();
  };
  SECTION("in operation: fixes kept over each pass") {
    const auto s = summary_of_file(leo, base);
    CHECK(s["gps"]["epochs_with_5_or_more"].get<int>() > 7000);
    CHECK(rate(s) >= 0.999);
    CHECK(s["gps"]["wrong_fixes"].get<int>() == 0);
  }
  SECTION("a cold search at every epoch, with the prior of a nadir-pointing craft (±15 deg)") {
    auto o = base;
    o.push_back("receiver.software.ambiguity.search_every_epoch=true");
    o.push_back("receiver.software.ambiguity.search_half_width_deg=15");
    const auto s = summary_of_file(leo, o);
    INFO("success " << rate(s) << ", wrong fixes " << s["gps"]["wrong_fixes"]);
    CHECK(s["gps"]["cold_searches"].get<int>() == 7201);
    CHECK(rate(s) >= 0.999);
    CHECK(s["gps"]["wrong_fixes"].get<int>() == 0);
  }
  SECTION("a cold search at every epoch over the whole circle: refusals, not wrong fixes") {
    auto o = base;
    o.push_back("receiver.software.ambiguity.search_every_epoch=true");
    const auto s = summary_of_file(leo, o);
    INFO("success " << rate(s) << ", wrong fixes " << s["gps"]["wrong_fixes"]);
    CHECK(rate(s) >= 0.97);  // measured 0.989: the ratio test refuses the near-ambiguous epochs
    CHECK(s["gps"]["wrong_fixes"].get<int>() == 0);
  }
}

TEST_CASE("a prior window that misses the truth refuses rather than fixing wrong") {
  // The table at 20 deg, the search centred on 0 ± 15 deg: the true minimum is outside, so the
  // best minimum inside the window is not the best of the whole circle and the search refuses.
  // Refusing means: a cold search at every epoch (3601), each ending `ambiguity_unresolved`, no
  // observation fixed, no solution (measured, seed 1: exactly that). The same hour with the
  // window centred on the truth (20 ± 15 deg) fixes at the first epoch and keeps every tracked
  // satellite fixed (measured: 1 cold search, 24,852 fixed observations = all tracked, every
  // epoch valid, the first hour `surveying` the line bias as the scenario says, none wrong).
  const std::vector<std::string> base = {"duration_s=3600",
                                         "output.timeseries=false",
                                         "output.observations=false",
                                         "controller.reference.value_deg=20",
                                         "receiver.software.line_bias.survey_attitude_deg=20",
                                         "receiver.software.ambiguity.search_half_width_deg=15"};
  const auto s = summary_of_file(kScenarios + "ground_facility.yaml", base);
  const auto& g = s["gps"];
  INFO(g.dump());
  CHECK(g["epochs"].get<int>() == 3601);
  CHECK(g["status_epochs"]["ambiguity_unresolved"].get<int>() == 3601);
  CHECK(g["cold_searches"].get<int>() == 3601);
  CHECK(g["fixed_observations"].get<int>() == 0);
  CHECK(g["valid_epochs"].get<int>() == 0);
  CHECK(g["wrong_fixes"].get<int>() == 0);
  CHECK(g["tracked_mean"].get<double>() > 6.0);  // satellites were there to fix (6.9)

  auto centred = base;
  centred.push_back("receiver.software.ambiguity.search_center_deg=20");
  const auto h = summary_of_file(kScenarios + "ground_facility.yaml", centred)["gps"];
  INFO(h.dump());
  CHECK(h["status_epochs"]["ambiguity_unresolved"].get<int>() == 0);
  CHECK(h["cold_searches"].get<int>() == 1);
  CHECK(h["valid_epochs"].get<int>() == 3601);
  CHECK(h["fixed_observations"].get<double>() ==
        Approx(h["tracked_mean"].get<double>() * 3601).epsilon(1e-12));
  CHECK(h["fixed_observations"].get<int>() > 20000);
  CHECK(h["wrong_fixes"].get<int>() == 0);
}

TEST_CASE("cycle slips are injected and caught: fixes stay right and the attitude is unchanged") {
  // One slip per thousand satellite-epochs (receiver.cycle_slip_probability), an hour of the
  // LEO scenario, for every solution form. summary.json counts no slips, so an observer counts
  // them from the truth: a satellite whose true integer changed since the previous epoch of the
  // same pass slipped (a draw per tracked satellite and epoch; at a pass's first epoch the slip
  // cannot be seen). Expected: p × the satellite-epochs that follow one of the same pass
  // (~24,500: 24.5 slips), within 4.5 binomial σ. Caught: at the slip's epoch the software's
  // integer moved by the same cycle, or the satellite was left unfixed; the software compares
  // each fixed residual at the last attitude with the others' median before solving and fixes
  // the satellite again from the attitude in the same epoch, so the corrected phases are the
  // clean run's to rounding and the raw σ is too (measured identical to 1e-15 in all four
  // forms).
  struct Slips final : gpsatt::EpochObserver {
    struct Last {
      std::uint32_t pass = 0;
      std::int64_t truth = 0, software = 0;
      bool tracked = false, fixed = false;
    };
    std::array<Last, 33> last{};
    std::int64_t eligible = 0, injected = 0, refixed = 0, unfixed = 0, missed = 0;
    void on_epoch(const gpsatt::EpochRecord& e) override {
      std::array<Last, 33> now{};
      for (int j = 0; j < e.gps_truth.count; ++j) {
        const auto jj = static_cast<std::size_t>(j);
        const auto& tr = e.gps_truth.observations[jj];
        const auto& o = e.measurements.gps.observations[jj];
        const auto prn = static_cast<std::size_t>(tr.prn);
        now[prn] = {o.pass, tr.integer, e.gps_solution.integer[jj], true, e.gps_solution.fixed[jj]};
        const Last& l = last[prn];
        if (!l.tracked || l.pass != o.pass) continue;
        ++eligible;
        const std::int64_t slip = tr.integer - l.truth;
        if (slip == 0) continue;
        ++injected;
        if (!e.gps_solution.fixed[jj]) {
          ++unfixed;
        } else if (l.fixed && e.gps_solution.integer[jj] - l.software == slip) {
          ++refixed;
        } else if (l.fixed) {
          ++missed;
        }
      }
      last = now;
    }
  };
  constexpr double p = 0.001;
  for (const std::vector<std::string>& form :
       {std::vector<std::string>{},
        {"receiver.software.estimate_line_bias=true"},
        {"receiver.software.solution=baseline_3d"},
        {"receiver.software.solution=baseline_3d", "receiver.software.estimate_line_bias=true"}}) {
    auto clean = form;
    clean.insert(clean.end(), {"duration_s=3600", "output.timeseries=false"});
    auto slipping = clean;
    slipping.push_back("receiver.cycle_slip_probability=" + std::to_string(p));
    const auto a = summary_of_file(kScenarios + "leo_closed_loop.yaml", clean);
    const auto s = summary_of_file(kScenarios + "leo_closed_loop.yaml", slipping);
    Slips slips;
    gpsatt::run_closed_loop(
        gpsatt::load_scenario_file(kScenarios + "leo_closed_loop.yaml", slipping).scenario, 0,
        slips);
    const double sigma_clean = a["metrics"]["raw"]["sigma_deg"].get<double>();
    const double sigma_slips = s["metrics"]["raw"]["sigma_deg"].get<double>();
    const double expected = p * static_cast<double>(slips.eligible);
    INFO((form.empty() ? "single_axis" : form.back())
         << ": " << slips.injected << " slips injected (expected " << expected << ") of "
         << slips.eligible << " satellite-epochs, " << slips.refixed << " fixed again at once, "
         << slips.unfixed << " left unfixed, " << slips.missed << " missed; wrong fixes "
         << s["gps"]["wrong_fixes"] << " of " << s["gps"]["fixed_observations"] << ", raw σ "
         << sigma_clean << " → " << sigma_slips);
    CHECK(slips.eligible > 20000);
    CHECK(slips.injected > 0);
    CHECK(std::abs(static_cast<double>(slips.injected) - expected) <
          4.5 * std::sqrt(expected * (1 - p)));
    CHECK(slips.missed == 0);
    CHECK(slips.refixed + slips.unfixed == slips.injected);
    CHECK(s["gps"]["wrong_fixes"].get<int>() == 0);
    CHECK(std::abs(sigma_slips / sigma_clean - 1.0) < 1e-12);
  }
}

TEST_CASE("on the ground, nothing below the local horizon is tracked") {
  struct Lowest final : gpsatt::EpochObserver {
    double lowest = 1.0;
    void on_epoch(const gpsatt::EpochRecord& e) override {
      for (int j = 0; j < e.measurements.gps.count; ++j) {
        lowest = std::min(
            lowest, e.measurements.gps.observations[static_cast<std::size_t>(j)].elevation_rad());
      }
    }
  } lowest;
  const auto loaded = gpsatt::load_scenario_file(
      kScenarios + "ground_facility.yaml", {"duration_s=7200", "controller.reference.value_deg=40",
                                            "gps.antennas.elevation_mask_deg=-10"});
  gpsatt::run_closed_loop(loaded.scenario, 0, lowest);
  CHECK(lowest.lowest >= 0.0);
}

TEST_CASE(
    "ground facility: differential-phase error 11.19 deg over 6 h, of which receiver noise the "
    "closed form 4.73 deg") {
  // Six hours of the 24 h scenario, seed 1 (24 h: 10.89 deg; the paper: 10.8 deg).
  const auto s =
      summary_of_file(kScenarios + "ground_facility.yaml",
                      {"duration_s=21600", "output.timeseries=false", "output.observations=false"});
  const double total = s["metrics"]["phase"]["sigma_deg"].get<double>();
  const double noise = s["truth"]["phase_noise"]["sigma_deg"].get<double>();
  const auto n = s["truth"]["phase_noise"]["samples"].get<double>();
  // The receiver noise: 2.5 mm of differential phase, 2.5e-3 / λ_L1 × 360 deg with λ_L1 =
  // c / 1575.42 MHz = 0.1903 m: 4.7295 deg. Its sample σ over n white samples has the standard
  // error σ / √(2n) (n = 150,150 here: 0.0086 deg); 4.5 of them allowed (measured over 20
  // seeds × 6 h: mean 4.7312, sd 0.0116).
  const double lambda = 299792458.0 / 1575.42e6;
  const double closed_form = 2.5e-3 / lambda * 360.0;
  // The total: ±4σ about the mean of 20 seeds × 6 h (`gpsatt run scenarios/ground_facility.yaml
  // --seed N --set duration_s=21600`, N = 1 … 20): 11.189 deg, sd 0.0142 (seed 1: 11.181). The
  // multipath is the facility's geometry, the same every seed: only the noise varies.
  INFO("total " << total << " deg, noise " << noise << " deg (closed form " << closed_form << ", "
                << n << " samples)");
  CHECK(closed_form == Approx(4.7295).epsilon(1e-4));
  CHECK(n > 100000);
  CHECK(std::abs(noise - closed_form) < 4.5 * closed_form / std::sqrt(2 * n));
  CHECK(std::abs(total - 11.189) < 4 * 0.0142);
  CHECK(s["gps"]["wrong_fixes"].get<int>() == 0);
  CHECK(s["metrics"]["phase"]["per_prn"].size() > 10);
}

TEST_CASE("LEO: the raw LS attitude error is the paper's 0.20 deg") {
  // Six hours of the 24 h scenario, seed 1 (24 h: 0.205 deg; the paper: 0.20 deg). Band: ±4σ
  // about the mean of 20 seeds × 6 h (`gpsatt run scenarios/leo_closed_loop.yaml --seed N --set
  // duration_s=21600`, N = 1 … 20): 0.20887 deg, sd 0.00056 (seed 1: 0.20825); the multipath
  // (the spacecraft's panel and boom, turning with the orbit) is the same every seed.
  const auto s = summary_of_file(kScenarios + "leo_closed_loop.yaml",
                                 {"duration_s=21600", "output.timeseries=false"});
  const double raw = s["metrics"]["raw"]["sigma_deg"].get<double>();
  INFO("raw " << raw << " deg");
  CHECK(std::abs(raw - 0.20887) < 4 * 0.00056);
  CHECK(std::abs(raw - 0.20) < 0.01);
  CHECK(s["gps"]["availability"].get<double>() > 0.999);  // measured ≥ 0.99995 on 20 seeds
}

TEST_CASE("too few satellites leave the attitude flagged invalid, never a crash") {
  // An 80 deg mask about the boresight leaves at most a satellite or two.
  const auto r = run_observed(kNoiseFree, {"gps.antennas.elevation_mask_deg=80"});
  CHECK(r.invalid > r.epochs / 2);
}

TEST_CASE("a bad almanac in a scenario is bad input with its file and line") {
  const gpsatt::test::TempDir dir("gpsatt-alm");
  std::ofstream(dir / "bad.alm")
      << "******** Week 38 almanac for PRN-01 ********\nID: 01\nHealth: x\n";
  const std::string yaml = "name: t\nduration_s: 10\ngps:\n  constellation: {source: yuma, file: " +
                           (dir / "bad.alm").string() + "}\n  start: {week: 2086}\n";
  try {
    gpsatt::load_scenario_text(yaml, "s.yaml");
    FAIL("expected an error");
  } catch (const gpsatt::InputError& e) {
    CHECK_THAT(std::string(e.what()), Contains("bad.alm:3:") && Contains("Health"));
  }
  try {
    gpsatt::load_scenario_text(
        "name: t\nduration_s: 10\ngps:\n  constellation: {source: yuma, file: nothere.alm}\n",
        "s.yaml");
    FAIL("expected an error");
  } catch (const gpsatt::InputError& e) {
    CHECK_THAT(std::string(e.what()), Contains("s.yaml:4:") && Contains("no such file"));
  }
}
