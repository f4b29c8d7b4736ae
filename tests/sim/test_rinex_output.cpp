// output.rinex: the RINEX files of the synthetic chain read back against the run's own
// observations.csv, the almanac orbit and the receiver model's noise.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>

#include "../temp_dir.hpp"
#include "models/frames.hpp"
#include "models/gps/gps_constants.hpp"
#include "models/gps/orbit.hpp"
#include "models/measurement_record.hpp"
#include "rinex_files.hpp"
#include "sim/engine/run.hpp"
#include "sim/io/csv_table.hpp"
#include "sim/io/errors.hpp"
#include "sim/io/statistics.hpp"
#include "sim/scenario/scenario_loader.hpp"

namespace fs = std::filesystem;
using gpsatt::test::read_rinex_navigation;
using gpsatt::test::read_rinex_observations;

namespace {

const std::string kAlmanac = std::string(GPSATT_SOURCE_DIR) + "/tests/data/yuma_2020-01-01.alm";

// Five minutes at the facility, the real almanac (satellite clocks, eccentric orbits), the
// clocks' random walk off so that the test knows the receiver clock exactly.
std::string facility_yaml(const std::string& extra = "") {
  return "name: rinex_facility\nseed: 3\nduration_s: 300\n"
         "controller: {reference: {type: constant, value_deg: 0}}\n"
         "gps:\n  start: {date: \"2020-01-01T00:00:00\"}\n"
         "  constellation: {source: yuma, file: " +
         kAlmanac +
         "}\n"
         "  platform: {type: ground, attitude: reference}\n  antennas: {line_bias_mm: 12}\n"
         "multipath: [{type: preset, name: estec_facility}]\n"
         "receiver: {cycle_slip_probability: 0.003, clock_random_walk_s_per_sqrt_s: 0" +
         extra + "}\noutput: {rinex: true}\n";
}

gpsatt::RunReport run(const std::string& yaml, const fs::path& folder,
                      const std::vector<std::string>& overrides = {}) {
  return gpsatt::run_scenario(gpsatt::load_scenario_text(yaml, "<test>", overrides), folder);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

Eigen::Vector3d approx_position(const gpsatt::test::RinexObservationFile& f) {
  const std::string p = f.first("APPROX POSITION XYZ");
  return {std::stod(p.substr(0, 14)), std::stod(p.substr(14, 14)), std::stod(p.substr(28, 14))};
}

}  // namespace

TEST_CASE("the almanac as broadcast records every 2 h propagates the almanac's own orbit",
          "[rinex]") {
  const gpsatt::Almanac almanac = gpsatt::read_yuma_almanac(kAlmanac);
  gpsatt::Almanac resolved = almanac;
  gpsatt::resolve_almanac_weeks(resolved, 2086);
  // From late in week 2086 across into 2087 (toe re-referenced over the week's end).
  const int start_week = 2086;
  const double start_tow = 604800.0 - 5000.0;
  for (const gpsatt::AlmanacEntry& a : resolved.satellites) {
    gpsatt::GpsSatelliteOrbit orbit(a, start_week, start_tow);
    for (double t = 0.0; t <= 10000.0; t += 250.0) {
      const double gps = start_week * gpsatt::kSecondsPerWeek + start_tow + t;
      const double toe_abs = 7200.0 * std::round(gps / 7200.0);
      const int week = static_cast<int>(std::floor(toe_abs / gpsatt::kSecondsPerWeek));
      const auto e =
          gpsatt::broadcast_from_almanac(a, week, toe_abs - week * gpsatt::kSecondsPerWeek);
      const double tk = gpsatt::seconds_from_toe(e, start_week, start_tow + t);
      CHECK(std::abs(tk) <= 3600.0);
      const Eigen::Vector3d broadcast = gpsatt::broadcast_state(e, tk).position_ecef;
      CHECK((broadcast - orbit.position_ecef(t)).norm() < 1e-3);
      // The clock too: af0 + af1 (t − toc) is the same line whatever toc.
      const double clock = a.af0_s + a.af1_s_per_s * (gps - (a.week * 604800.0 + a.toa_s));
      CHECK(std::abs(gpsatt::broadcast_state(e, tk).clock_s - clock) < 1e-15);
    }
  }
}

TEST_CASE("output.rinex writes base.obs, rover.obs and nav.rnx, consistent with the record",
          "[rinex]") {
  gpsatt::test::TempDir dir("gpsatt-rinex");
  const auto report = run(facility_yaml(), dir.path());
  REQUIRE(fs::exists(dir / "rinex/base.obs"));
  REQUIRE(fs::exists(dir / "rinex/rover.obs"));
  REQUIRE(fs::exists(dir / "rinex/nav.rnx"));
  const auto base = read_rinex_observations((dir / "rinex/base.obs").string());
  const auto rover = read_rinex_observations((dir / "rinex/rover.obs").string());
  const auto nav = read_rinex_navigation((dir / "rinex/nav.rnx").string());

  // The header.
  CHECK(base.first("RINEX VERSION / TYPE").substr(0, 41) ==
        "     3.04           OBSERVATION DATA    G");
  CHECK(base.first("SYS / # / OBS TYPES").substr(0, 22) == "G    4 C1C L1C D1C S1C");
  CHECK(base.first("MARKER NAME").substr(0, 4) == "base");
  CHECK(rover.first("MARKER NAME").substr(0, 5) == "rover");
  CHECK(base.first("SIGNAL STRENGTH UNIT").substr(0, 4) == "DBHZ");
  CHECK(std::stod(base.first("INTERVAL")) == 1.0);
  // GPS time of 2020-01-01 00:00:00 UTC is 18 s later.
  CHECK(base.first("TIME OF FIRST OBS").substr(0, 43) ==
        "  2020     1     1     0     0   18.0000000");
  CHECK(base.first("TIME OF LAST OBS").substr(0, 43) ==
        "  2020     1     1     0     5   18.0000000");
  CHECK(base.first("PGM / RUN BY / DATE").substr(40, 19) == "20200101 000018 GPS");
  for (const char* label :
       {"MARKER TYPE", "OBSERVER / AGENCY", "REC # / TYPE / VERS", "ANT # / TYPE",
        "ANTENNA: DELTA H/E/N", "SYS / PHASE SHIFT", "END OF HEADER"}) {
    CHECK(base.header.count(label) == 1);
  }
  // The antennas: 0.5 m either side of the table centre, 1.3 m above the site (the defaults).
  const Eigen::Vector3d centre = gpsatt::geodetic_to_ecef(
      52.2183 * std::numbers::pi / 180, 4.4203 * std::numbers::pi / 180, 45.0 + 1.3);
  CHECK((approx_position(base) - centre).norm() == Approx(0.5).margin(1e-3));
  CHECK((approx_position(rover) - approx_position(base)).norm() == Approx(1.0).margin(1e-3));

  // Every epoch, every satellite, against observations.csv (the same order).
  REQUIRE(base.epochs.size() == 301);
  REQUIRE(rover.epochs.size() == 301);
  const gpsatt::CsvTable csv = gpsatt::read_csv_table(dir / "observations.csv");
  const int c_t = csv.column("t_s"), c_prn = csv.column("prn"),
            c_phase = csv.column("differential_phase_cycles"),
            c_cn1 = csv.column("cn0_antenna1_dbhz"), c_cn2 = csv.column("cn0_antenna2_dbhz"),
            c_integer = csv.column("truth_integer");
  std::size_t row = 0;
  std::map<int, double> previous_integer;  // PRN → truth integer at the previous epoch
  int slips = 0, new_passes = 0;
  gpsatt::RunningStatistics code_residual[2];
  const double c = gpsatt::kSpeedOfLightMps;
  for (std::size_t k = 0; k < base.epochs.size(); ++k) {
    const auto& b = base.epochs[k];
    const auto& r = rover.epochs[k];
    REQUIRE(b.time == r.time);
    REQUIRE(b.satellites.size() == r.satellites.size());
    std::map<int, double> integers;
    for (std::size_t j = 0; j < b.satellites.size(); ++j, ++row) {
      REQUIRE(row < csv.rows.size());
      const auto& fields = csv.rows[row];
      const double t = std::stod(fields[static_cast<std::size_t>(c_t)]);
      REQUIRE(t == Approx(static_cast<double>(k)));
      const int prn = std::stoi(fields[static_cast<std::size_t>(c_prn)]);
      REQUIRE(b.satellites[j].prn == prn);
      REQUIRE(r.satellites[j].prn == prn);
      // L_rover − L_base is the record's differential phase (RINEX phase has the sense of the
      // range; the record's is carrier phase, antenna 1 − antenna 2): two F14.3 roundings.
      const double phase = std::stod(fields[static_cast<std::size_t>(c_phase)]);
      CHECK(std::abs(r.satellites[j].value[1] - b.satellites[j].value[1] - phase) < 1.01e-3);
      CHECK(b.satellites[j].value[3] ==
            Approx(std::stod(fields[static_cast<std::size_t>(c_cn1)])).margin(5e-4));
      CHECK(r.satellites[j].value[3] ==
            Approx(std::stod(fields[static_cast<std::size_t>(c_cn2)])).margin(5e-4));
      // LLI: a new pass on both, an injected slip (the truth integer changed) on the rover.
      const double integer = std::stod(fields[static_cast<std::size_t>(c_integer)]);
      integers[prn] = integer;
      const bool new_pass = previous_integer.count(prn) == 0;
      const bool slipped = !new_pass && previous_integer[prn] != integer;
      new_passes += new_pass ? 1 : 0;
      slips += slipped ? 1 : 0;
      CHECK((b.satellites[j].lli[1] == '1') == new_pass);
      CHECK((r.satellites[j].lli[1] == '1') == (new_pass || slipped));
      // Pseudorange minus the geometric range from the navigation file, the satellite clock
      // and the (shared, walk-free) receiver clock 1e-4 s + 1e-8 t: the code noise alone.
      const gpsatt::BroadcastElements* e = nullptr;
      const double tow = 259218.0 + t;
      for (const auto& n : nav) {
        if (n.prn == prn && (e == nullptr || std::abs(gpsatt::seconds_from_toe(n, 2086, tow)) <
                                                 std::abs(gpsatt::seconds_from_toe(*e, 2086, tow))))
          e = &n;
      }
      REQUIRE(e != nullptr);
      const std::array<Eigen::Vector3d, 2> antenna = {approx_position(base),
                                                      approx_position(rover)};
      for (std::size_t a = 0; a < 2; ++a) {
        double tau = 0.07;
        gpsatt::BroadcastState s;
        Eigen::Vector3d x;
        for (int i = 0; i < 4; ++i) {
          s = gpsatt::broadcast_state(*e, gpsatt::seconds_from_toe(*e, 2086, tow) - tau);
          const double g = gpsatt::kEarthRotationRate * tau;
          x = {std::cos(g) * s.position_ecef.x() + std::sin(g) * s.position_ecef.y(),
               -std::sin(g) * s.position_ecef.x() + std::cos(g) * s.position_ecef.y(),
               s.position_ecef.z()};
          tau = (x - antenna[a]).norm() / c;
        }
        const double receiver_clock = 1e-4 + 1e-8 * t;
        const double code = (a == 0 ? b : r).satellites[j].value[0];
        code_residual[a].add(code - tau * c - c * (receiver_clock - s.clock_s - s.relativistic_s));
      }
    }
    previous_integer = integers;
  }
  CHECK(row == csv.rows.size());
  CHECK(slips > 0);
  CHECK(new_passes > 0);
  // Code noise 0.3 m: over n ≈ 2500 residuals the mean is within 4σ/√n (≈ 0.024 m) of zero,
  // and the sample σ within 4/√(2n) (≈ 5.7 %) of 0.3 m; 2 mm more for the range the test
  // recomputes (the rover's range is ρ_base − b·s, the far-field form, not its own).
  for (const auto& s : code_residual) {
    const double n = static_cast<double>(s.count());
    REQUIRE(n > 1500);
    CHECK(std::abs(s.mean()) < 4.0 * 0.3 / std::sqrt(n) + 2e-3);
    CHECK(std::abs(s.sigma() / 0.3 - 1.0) < 4.0 / std::sqrt(2.0 * n));
  }

  // Writing RINEX changes nothing else: the same run without it, file for file.
  gpsatt::test::TempDir plain("gpsatt-rinex-off");
  run(facility_yaml(), plain.path(), {"output.rinex=false"});
  for (const char* f : {"timeseries.csv", "observations.csv", "summary.json"}) {
    CHECK(slurp(dir / f) == slurp(plain / f));
  }
  // A later run without RINEX into the same folder removes the earlier run's rinex/.
  run(facility_yaml(), dir.path(), {"output.rinex=false"});
  CHECK_FALSE(fs::exists(dir / "rinex"));
}

TEST_CASE("separate receiver clocks: the single difference carries their difference", "[rinex]") {
  gpsatt::test::TempDir dir("gpsatt-rinex-clocks");
  run(facility_yaml(", clocks: separate"), dir.path(), {"receiver.cycle_slip_probability=0"});
  const auto base = read_rinex_observations((dir / "rinex/base.obs").string());
  const auto rover = read_rinex_observations((dir / "rinex/rover.obs").string());
  const gpsatt::CsvTable csv = gpsatt::read_csv_table(dir / "observations.csv");
  const int c_t = csv.column("t_s"), c_phase = csv.column("differential_phase_cycles"),
            c_geometric = csv.column("truth_geometric_cycles"),
            c_integer = csv.column("truth_integer");
  const double bias = 12e-3 / gpsatt::kL1WavelengthM;
  std::size_t row = 0;
  for (std::size_t k = 0; k < base.epochs.size(); ++k) {
    for (std::size_t j = 0; j < base.epochs[k].satellites.size(); ++j, ++row) {
      const auto& f = csv.rows[row];
      const double t = std::stod(f[static_cast<std::size_t>(c_t)]);
      double sd = rover.epochs[k].satellites[j].value[1] - base.epochs[k].satellites[j].value[1];
      // The files' SD is the record's differential phase less the sampling offset ρ̇ Δt / λ
      // (antenna 2 samples Δt = dt2 − dt1 later; the record has it taken out): ρ̇ from the
      // base's Doppler, D = −(ρ̇ + c (1e-8 − af1)) / λ, af1 below 1e-11 (1e-6 cycles here).
      const double dt = -2.0 * (1e-4 + 1e-8 * t);
      const double range_rate = -gpsatt::kL1WavelengthM * base.epochs[k].satellites[j].value[2] -
                                gpsatt::kSpeedOfLightMps * 1e-8;
      const double sampling = -range_rate * dt / gpsatt::kL1WavelengthM;
      CHECK(std::abs(sd - sampling - std::stod(f[static_cast<std::size_t>(c_phase)])) < 1.01e-3);
      // The record's SD − b·s/λ + N − bias is the clocks' c Δt / λ (antenna 2's clock the
      // negative of antenna 1's: 31.5 cycles more every second), plus multipath and noise
      // (about 11 deg of phase at the facility: 0.2 cycles is 6σ).
      const double clock = gpsatt::kSpeedOfLightMps * dt / gpsatt::kL1WavelengthM;
      sd -= sampling;
      const double left = sd - std::stod(f[static_cast<std::size_t>(c_geometric)]) +
                          std::stod(f[static_cast<std::size_t>(c_integer)]) - bias;
      CHECK(std::abs(left - clock) < 0.2);
    }
  }
  CHECK(row == csv.rows.size());
}

TEST_CASE("a run that fails leaves no RINEX file, half written or not", "[rinex]") {
  gpsatt::test::TempDir dir("gpsatt-rinex-fail");
  // A filter whose covariance overflows at t = 1 s, after the RINEX headers and the first
  // epoch were written to their temporaries.
  const std::string yaml = facility_yaml() +
                           "estimators: [{name: wild, type: simple_kinematic, "
                           "process_noise_std_deg: 1e200}]\n";
  CHECK_THROWS(run(yaml, dir / "out"));
  CHECK_FALSE(fs::exists(dir / "out"));
  // And in a folder that exists: nothing is left in it.
  fs::create_directories(dir / "kept");
  CHECK_THROWS(run(yaml, dir / "kept"));
  CHECK(fs::is_empty(dir / "kept"));
}

TEST_CASE("the output-size estimate counts the RINEX files", "[rinex]") {
  gpsatt::test::TempDir dir("gpsatt-rinex-size");
  // 864001 epochs × 2 files × (36 + 10 × 68) bytes: 1.24 GB, over a 1 GB bound.
  try {
    gpsatt::run_scenario(
        gpsatt::load_scenario_text(facility_yaml(), "<test>",
                                   {"duration_s=864000", "output.max_size_gb=1",
                                    "output.observations=false", "output.timeseries=false"}),
        dir / "out");
    FAIL("the run was not refused");
  } catch (const gpsatt::InputError& e) {
    CHECK_THAT(e.what(), Catch::Matchers::Contains("rinex/ 1.24 GB"));
  }
  CHECK_FALSE(fs::exists(dir / "out"));
}
