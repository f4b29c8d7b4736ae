// The SNR technique in the receiver software, end to end: the physical multipath moves the
// amplitudes with the phases, the software sees only the record.
#include <catch2/catch.hpp>
#include <filesystem>
#include <random>
#include <string>

#include "sim/run.hpp"
#include "sim/scenario_loader.hpp"

using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

nlohmann::ordered_json summary_of(const std::string& path,
                                  const std::vector<std::string>& overrides) {
  const auto loaded = gpsatt::load_scenario_file(path, overrides);
  const fs::path dir =
      fs::temp_directory_path() / ("gpsatt-snr-" + std::to_string(std::random_device{}()));
  const auto report = gpsatt::run_scenario(loaded, dir);
  fs::remove_all(dir);
  return report.summary;
}

const std::string kSingle = std::string(GPSATT_SOURCE_DIR) + "/scenarios/snr_single_reflector.yaml";

}  // namespace

TEST_CASE("one dominant reflector: the causal SNR compensation removes half the multipath") {
  // Two hours of the 24 h scenario, seed 1. Measured: 55 % over 2 h, 56 % over 6 h, 54 % over
  // 24 h (seeds 2, 3 over 6 h: 55 %, 55 %); the bound 45 % leaves 10 points for the seed.
  // The raw LS attitude error must fall too (measured 0.144 → 0.12 deg over 2 h).
  const std::vector<std::string> base = {"duration_s=7200", "output.timeseries=false",
                                         "output.observations=false"};
  const auto on = summary_of(kSingle, base);
  auto off_set = base;
  off_set.push_back("receiver.software.snr.enabled=false");
  const auto off = summary_of(kSingle, off_set);
  const auto& snr = on["snr"];
  const double before = on["metrics"]["multipath_phase"]["rms_deg"].get<double>();
  const double after = on["metrics"]["multipath_phase_snr"]["rms_deg"].get<double>();
  INFO("multipath " << before << " -> " << after << " deg");
  CHECK(before > 7.0);
  CHECK(after < 0.55 * before);
  CHECK(std::abs(snr["reduction_percent"].get<double>() - 100.0 * (1.0 - after / before)) < 1e-9);
  // The same observations before, with or without the compensation (it changes no truth).
  CHECK(off["metrics"]["multipath_phase"]["rms_deg"].get<double>() == before);
  CHECK_FALSE(off.contains("snr"));
  CHECK(on["metrics"]["raw"]["sigma_deg"].get<double>() <
        0.9 * off["metrics"]["raw"]["sigma_deg"].get<double>());
  // The regions cover every observation once; R1 holds most of the time here (measured 64 %).
  double shares = 0.0;
  for (const auto& [name, region] : snr["regions"].items()) shares += region["share"].get<double>();
  CHECK(std::abs(shares - 1.0) < 1e-12);
  CHECK(snr["regions"]["R1"]["share"].get<double>() > 0.5);
  CHECK(snr["regions"]["R3"]["multipath_after"]["rms_deg"].get<double>() ==
        snr["regions"]["R3"]["multipath_before"]["rms_deg"].get<double>());
  // The fitted k against A ω_mp from the geometry: measured median 1.29 (the fit's slope is
  // attenuated by the derivative's noise and the residuals' other errors; see the README).
  const double median = snr["k_fit_over_geometry_r1"]["median_ratio"].get<double>();
  CHECK(median > 1.0);
  CHECK(median < 1.6);
}

TEST_CASE(
    "the paper's fixed scaling is selectable, and the 3-D solution refuses SNR compensation") {
  const auto fixed = summary_of(
      kSingle, {"duration_s=1800", "output.timeseries=false", "output.observations=false",
                "receiver.software.snr.scaling=fixed", "receiver.software.snr.k_abs=1.5"});
  CHECK(fixed["snr"]["scaling"] == "fixed");
  CHECK(fixed["snr"]["corrected_observations"].get<std::int64_t>() > 0);
  CHECK_FALSE(fixed["snr"].contains("k_fit_over_geometry_r1"));
  CHECK_THROWS_WITH(gpsatt::load_scenario_file(kSingle, {"receiver.software.solution=baseline_3d"}),
                    Contains("single-axis"));
  CHECK_THROWS_WITH(gpsatt::load_scenario_file(kSingle, {"receiver.software.snr.jerk=1"}),
                    Contains("jerk_psd"));
}
