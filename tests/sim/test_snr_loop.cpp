// The SNR technique in the receiver software, end to end: the physical multipath moves the
// amplitudes with the phases, the software sees only the record.
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>
#include <string>

#include "run_summary.hpp"
#include "sim/engine/closed_loop.hpp"
#include "sim/engine/run.hpp"
#include "sim/scenario/scenario_loader.hpp"

using Catch::Matchers::Contains;

namespace {

using gpsatt::test::summary_of_file;

const std::string kSingle = std::string(GPSATT_SOURCE_DIR) + "/scenarios/snr_single_reflector.yaml";

}  // namespace

TEST_CASE("one dominant reflector: the causal SNR compensation removes 60 % of the multipath") {
  // Two hours of the 24 h scenario, seed 1. Measured with the joint regression (the default)
  // over 20 seeds × 2 h (`gpsatt run scenarios/snr_single_reflector.yaml --seed N --set
  // duration_s=7200`, N = 1 … 20): 61.50 % of the multipath removed, sd 0.82 (seed 1: 61.19 %;
  // 24 h: 61.1 %, the target 60 %), asserted within ±4σ; R1 0.719 of the observations,
  // sd 0.013 (seed 1: 0.725). The per-satellite regression on the same observations: 54.96 %,
  // sd 0.65 (seed 1: 54.45 %); the joint one gains 6.54 points, sd 0.96 (seed 1: 6.74), so at
  // least 4 here. The raw LS attitude error must fall too (seed 1: 0.144 → 0.104 deg over
  // 2 h, 0.111 with the per-satellite regression).
  const std::vector<std::string> base = {"duration_s=7200", "output.timeseries=false",
                                         "output.observations=false"};
  const auto on = summary_of_file(kSingle, base);
  auto off_set = base;
  off_set.push_back("receiver.software.snr.enabled=false");
  const auto off = summary_of_file(kSingle, off_set);
  auto per_satellite_set = base;
  per_satellite_set.push_back("receiver.software.snr.regression=per_satellite");
  const auto per_satellite = summary_of_file(kSingle, per_satellite_set);
  const auto& snr = on["snr"];
  const double before = on["metrics"]["multipath_phase"]["rms_deg"].get<double>();
  const double after = on["metrics"]["multipath_phase_snr"]["rms_deg"].get<double>();
  INFO("multipath " << before << " -> " << after << " deg");
  CHECK(before > 7.0);
  CHECK(std::abs(100.0 * (1.0 - after / before) - 61.50) < 4 * 0.82);
  CHECK(per_satellite["metrics"]["multipath_phase"]["rms_deg"].get<double>() == before);
  CHECK(snr["reduction_percent"].get<double>() >
        per_satellite["snr"]["reduction_percent"].get<double>() + 4.0);
  CHECK(on["metrics"]["raw"]["sigma_deg"].get<double>() <
        per_satellite["metrics"]["raw"]["sigma_deg"].get<double>());
  CHECK(std::abs(snr["reduction_percent"].get<double>() - 100.0 * (1.0 - after / before)) < 1e-9);
  // The same observations before, with or without the compensation (it changes no truth).
  CHECK(off["metrics"]["multipath_phase"]["rms_deg"].get<double>() == before);
  CHECK_FALSE(off.contains("snr"));
  CHECK(on["metrics"]["raw"]["sigma_deg"].get<double>() <
        0.9 * off["metrics"]["raw"]["sigma_deg"].get<double>());
  // The regions cover every observation once; R1 holds most of the time here (band above).
  double shares = 0.0;
  for (const auto& [name, region] : snr["regions"].items()) shares += region["share"].get<double>();
  CHECK(std::abs(shares - 1.0) < 1e-12);
  CHECK(std::abs(snr["regions"]["R1"]["share"].get<double>() - 0.719) < 4 * 0.013);
  CHECK(snr["regions"]["R3"]["multipath_after"]["rms_deg"].get<double>() ==
        snr["regions"]["R3"]["multipath_before"]["rms_deg"].get<double>());
  // The fitted k (the wider differentiator's, its noise taken out) against A ω_mp from the
  // truth geometry at each R1 epoch: measured median 1.072 over 2 h (seeds 2, 3: 1.096; 24 h:
  // 1.072), within the 10 %; the histogram's step is 2.3 %.
  const double median = snr["k_fit_over_geometry_r1"]["median_ratio"].get<double>();
  CHECK(median > 0.9);
  CHECK(median < 1.1);
}

TEST_CASE("several reflectors, facility and LEO: the SNR reduction and the regions' shares") {
  // Six hours of the 24 h scenarios, seed 1, against ±4σ about the mean of 20 seeds × 6 h
  // (`gpsatt run scenarios/snr_<facility|leo>.yaml --seed N --set duration_s=21600`, N = 1 … 20;
  // mean, sd; seed 1 in brackets). The 24 h figures (results/studies.md): facility 8 % removed,
  // R1 15 %; LEO 24 %, R1 32 %.
  //   facility: removed 8.07 %, 0.31 (7.47); R1 0.1442, 0.0045 (0.1461); R2 0.4890, 0.0062
  //     (0.4876); R3 0.3583, 0.0063 (0.3580); inside R1 28.6 %, 0.65 (28.0);
  //   LEO: removed 25.09 %, 0.14 (25.21); R1 0.3276, 0.0020 (0.3267); R2 0.4699, 0.0031
  //     (0.4697); R3 0.1553, 0.0028 (0.1564); inside R1 43.0 %, 0.33 (42.7).
  // "none" (a pass's first epochs, before the regression has its samples) is set by the
  // geometry: 0.00842 and 0.0472 on every seed (sd 0 and 1e-5), asserted to ±4e-4.
  struct Band {
    double mean, sd;
    bool holds(double x) const { return std::abs(x - mean) < 4 * sd; }
  };
  struct Expected {
    const char* scenario;
    Band removed, r1, r2, r3, none, inside_r1;
  };
  for (const Expected& x : {Expected{"snr_facility.yaml",
                                     {8.07, 0.31},
                                     {0.1442, 0.0045},
                                     {0.4890, 0.0062},
                                     {0.3583, 0.0063},
                                     {0.00842, 0.0001},
                                     {28.6, 0.65}},
                            Expected{"snr_leo.yaml",
                                     {25.09, 0.14},
                                     {0.3276, 0.0020},
                                     {0.4699, 0.0031},
                                     {0.1553, 0.0028},
                                     {0.0472, 0.0001},
                                     {43.0, 0.33}}}) {
    const auto s = summary_of_file(
        std::string(GPSATT_SOURCE_DIR) + "/scenarios/" + x.scenario,
        {"duration_s=21600", "output.timeseries=false", "output.observations=false"});
    const auto& snr = s["snr"];
    const auto share = [&](const char* r) { return snr["regions"][r]["share"].get<double>(); };
    const double removed = snr["reduction_percent"].get<double>();
    INFO(x.scenario << ": removed " << removed << " %, R1 / R2 / R3 / none " << share("R1") << " / "
                    << share("R2") << " / " << share("R3") << " / " << share("none")
                    << ", inside R1 " << snr["regions"]["R1"]["reduction_percent"]);
    CHECK(x.removed.holds(removed));
    CHECK(x.r1.holds(share("R1")));
    CHECK(x.r2.holds(share("R2")));
    CHECK(x.r3.holds(share("R3")));
    CHECK(x.none.holds(share("none")));
    CHECK(x.inside_r1.holds(snr["regions"]["R1"]["reduction_percent"].get<double>()));
    CHECK(std::abs(share("R1") + share("R2") + share("R3") + share("none") - 1.0) < 1e-12);
    if (std::string(x.scenario) == "snr_leo.yaml") {
      // The raw LS attitude error with the compensation: 0.18154 deg, sd 0.00091 (seed 1:
      // 0.18114, against 0.20825 with snr.enabled=false; 20 seeds without it: 0.20887, sd
      // 0.00056, test_gps_chain.cpp).
      CHECK(Band{0.18154, 0.00091}.holds(s["metrics"]["raw"]["sigma_deg"].get<double>()));
    }
    // The reduction is the summary's own before and after.
    const double before = s["metrics"]["multipath_phase"]["rms_deg"].get<double>();
    const double after = s["metrics"]["multipath_phase_snr"]["rms_deg"].get<double>();
    CHECK(std::abs(removed - 100.0 * (1.0 - after / before)) < 1e-9);
  }
}

TEST_CASE(
    "the paper's fixed scaling is selectable, and the 3-D solution refuses SNR compensation") {
  const auto fixed = summary_of_file(
      kSingle, {"duration_s=1800", "output.timeseries=false", "output.observations=false",
                "receiver.software.snr.scaling=fixed", "receiver.software.snr.k_abs=1.5"});
  CHECK(fixed["snr"]["scaling"] == "fixed");
  CHECK(fixed["snr"]["corrected_observations"].get<std::int64_t>() > 0);
  CHECK_FALSE(fixed["snr"].contains("k_fit_over_geometry_r1"));
  CHECK_THROWS_WITH(gpsatt::load_scenario_file(kSingle, {"receiver.software.solution=baseline_3d"}),
                    Contains("single-axis"));
  CHECK_THROWS_WITH(gpsatt::load_scenario_file(kSingle, {"receiver.software.snr.jerk=1"}),
                    Contains("jerk_psd"));
  // A joint memory its weights could never fill to min_samples, and an unknown regression.
  CHECK_THROWS_WITH(
      gpsatt::load_scenario_file(kSingle, {"receiver.software.snr.joint_memory_samples=50"}),
      Contains("must exceed min_samples (60)"));
  CHECK_THROWS_WITH(
      gpsatt::load_scenario_file(kSingle, {"receiver.software.snr.regression=pooled"}),
      Contains("joint"));
}

TEST_CASE("the truth's fringe rate is the ground reflection's, from the geometry") {
  // One horizontal plane 1.3 m below the antennas' mean height: δ = 2 h s_z at both antennas
  // on average, so β̄ = φ − 2π δ̄ / λ turns at −4π h (ds_z/dt) / λ. The truth differences the
  // dominant ray's phase over one epoch; the check differences s_z over the same epoch, so the
  // two agree to rounding (relative to the rate plus 1e-6 rad/s, where it passes through 0).
  struct Observer final : gpsatt::EpochObserver {
    std::array<double, 33> last_z{};
    std::array<bool, 33> seen{};
    double worst = 0.0;
    int checked = 0;
    void on_epoch(const gpsatt::EpochRecord& e) override {
      std::array<bool, 33> now{};
      for (int j = 0; j < e.gps_truth.count; ++j) {
        const auto& tr = e.gps_truth.observations[static_cast<std::size_t>(j)];
        const auto prn = static_cast<std::size_t>(tr.prn);
        const double z =
            e.measurements.gps.observations[static_cast<std::size_t>(j)].line_of_sight.z();
        if (seen[prn] && std::isfinite(tr.fringe_rate_rad_s)) {
          const double expected =
              -4.0 * std::numbers::pi * 1.3 * (z - last_z[prn]) / gpsatt::kL1WavelengthM;
          worst = std::max(worst,
                           std::abs(tr.fringe_rate_rad_s - expected) / (std::abs(expected) + 1e-6));
          ++checked;
        }
        last_z[prn] = z;
        now[prn] = true;
      }
      seen = now;
    }
  } observer;
  const auto loaded = gpsatt::load_scenario_file(kSingle, {"duration_s=600"});
  gpsatt::run_closed_loop(loaded.scenario, 0, observer);
  INFO("worst relative difference " << observer.worst);
  CHECK(observer.checked > 3000);
  CHECK(observer.worst < 1e-6);  // measured 1.1e-8
}
