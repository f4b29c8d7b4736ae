// The look-up-table commands as a user runs them: a bad table named by file and line, a table
// built, read back and compensated with, a table built from a recorded survey.

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_sandbox.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using gpsatt::test::metric_of;
using gpsatt::test::Result;
using gpsatt::test::Sandbox;
using gpsatt::test::slurp;

TEST_CASE("lut: a table file with an error is named by file and line, exit 2, nothing written") {
  Sandbox box;
  const std::string scenario = std::string(GPSATT_SOURCE_DIR) + "/scenarios/lut_ground.yaml";
  const fs::path bad = box.write("bad.csv",
                                 "# gpsatt multipath look-up table\n# format: 1\n# cell_deg: 1\n"
                                 "azimuth_lo_deg,elevation_lo_deg,samples,value_cycles\n"
                                 "10,20,15,0.01\n10,20.5,15,0.01\n");
  const Result r =
      box.gpsatt("run " + scenario + " --set duration_s=10 --out " + box.path("out").string() +
                 " --set receiver.software.lut.file=" + bad.string());
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Contains("bad.csv:6") && Contains("not on the 1 deg grid"));
  CHECK_FALSE(fs::exists(box.path("out")));
  // A survey that does not know its attitude is refused before any work.
  const Result s =
      box.gpsatt("lut build " + scenario + " --set receiver.software.attitude_known=false --out " +
                 box.path("tables").string());
  CHECK(s.exit_code == 2);
  CHECK_THAT(s.err, Contains("attitude_known"));
  CHECK_FALSE(fs::exists(box.path("tables")));
  // An unknown key of the lut section, with the nearest valid one.
  const Result k = box.gpsatt("validate " + scenario + " --set lut.survey_dayz=2");
  CHECK(k.exit_code == 2);
  CHECK_THAT(k.err, Contains("survey_days"));
}

TEST_CASE("lut build writes a table that a run reads back and compensates with") {
  // One survey day at 2 deg cells (short enough for a test), applied on day 2: the table
  // file reads back, and the run's summary carries phase and phase_lut with phase_lut lower
  // (the study's figure is 10.9 → 5.6 deg at 2 deg from four days). The ratios after/before
  // are held to bands from 6 seeds of these very commands (`--seed 1..6`): phase_lut/phase
  // 0.5430, sd 0.0006; with the SNR compensation on top, the multipath left 0.3267, sd 0.0011;
  // each band about ±5 sd.
  Sandbox box;
  const std::string scenario = std::string(GPSATT_SOURCE_DIR) + "/scenarios/lut_ground.yaml";
  const Result b =
      box.gpsatt("lut build " + scenario + " --set lut.survey_days=1 --cells 2 --out " +
                 box.path("tables").string());
  REQUIRE(b.exit_code == 0);
  REQUIRE(fs::exists(box.path("tables") / "lut_2deg.csv"));
  REQUIRE(fs::exists(box.path("tables") / "build.json"));
  const std::string table = slurp(box.path("tables") / "lut_2deg.csv");
  CHECK_THAT(table, Contains("# cell_deg: 2") && Contains("# provenance: scenario lut_ground"));
  const Result a =
      box.gpsatt("lut apply " + (box.path("tables") / "lut_2deg.csv").string() + " " + scenario +
                 " --day 2 --set lut.survey_days=1 --out " + box.path("apply").string());
  REQUIRE(a.exit_code == 0);
  const std::string summary = slurp(box.path("apply") / "summary.json");
  CHECK_THAT(summary, Contains("\"phase_lut\"") && Contains("\"lut\""));
  const double before = metric_of(summary, "phase", "sigma_deg");
  const double after = metric_of(summary, "phase_lut", "sigma_deg");
  INFO("before " << before << ", after " << after);
  CHECK(std::abs(after / before - 0.5430) < 0.0032);
  // The resolved scenario of the apply run names the table and replays the run.
  CHECK_THAT(slurp(box.path("apply") / "scenario.yaml"), Contains("lut_2deg.csv"));
  // With the SNR compensation on top (estimated from the residuals the table leaves): both
  // corrections are applied, and the multipath left is a third of what was there.
  const Result both =
      box.gpsatt("lut apply " + (box.path("tables") / "lut_2deg.csv").string() + " " + scenario +
                 " --day 2 --set lut.survey_days=1 --set duration_s=21600 --set "
                 "receiver.software.snr.enabled=true "
                 "--set output.observations=false --out " +
                 box.path("both").string());
  REQUIRE(both.exit_code == 0);
  const std::string with_snr = slurp(box.path("both") / "summary.json");
  CHECK_THAT(with_snr, Contains("\"phase_lut\"") && Contains("\"multipath_phase_snr\""));
  const double mp_before = metric_of(with_snr, "multipath_phase", "rms_deg");
  const double mp_after = metric_of(with_snr, "multipath_phase_snr", "rms_deg");
  INFO("multipath " << mp_before << " -> " << mp_after);
  CHECK(std::abs(mp_after / mp_before - 0.3267) < 0.0055);
}

TEST_CASE("lut build from a recorded survey run gives the table of the simulated survey") {
  // The same day, once recorded (observations.csv) and read back, once simulated in place:
  // the same passes and samples, the cells equal to the CSV's round trip (deg → cycles, 1e-15).
  Sandbox box;
  const std::string scenario = std::string(GPSATT_SOURCE_DIR) + "/scenarios/lut_ground.yaml";
  REQUIRE(box.gpsatt("run " + scenario + " --quiet --out " + box.path("rec").string()).exit_code ==
          0);
  REQUIRE(box.gpsatt("lut build " + scenario + " --from " + box.path("rec").string() +
                     " --set lut.survey_days=1 --cells 4 --out " + box.path("from").string())
              .exit_code == 0);
  REQUIRE(box.gpsatt("lut build " + scenario + " --set lut.survey_days=1 --cells 4 --out " +
                     box.path("sim").string())
              .exit_code == 0);
  const auto rows = [](const std::string& text) {
    std::vector<std::array<double, 4>> out;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#' || line[0] == 'a') continue;
      std::array<double, 4> r{};
      std::istringstream f(line);
      std::string x;
      for (double& v : r) {
        std::getline(f, x, ',');
        v = x == "empty" ? 1e9 : std::stod(x);
      }
      out.push_back(r);
    }
    return out;
  };
  const auto a = rows(slurp(box.path("from") / "lut_4deg.csv"));
  const auto b = rows(slurp(box.path("sim") / "lut_4deg.csv"));
  REQUIRE(a.size() == b.size());
  REQUIRE(a.size() > 100);
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    CHECK(a[i][0] == b[i][0]);
    CHECK(a[i][1] == b[i][1]);
    CHECK(a[i][2] == b[i][2]);
    worst = std::max(worst, std::abs(a[i][3] - b[i][3]));
  }
  CHECK(worst < 1e-15);
  // A folder without observations is bad input.
  const Result bad = box.gpsatt("lut build " + scenario + " --from " + box.path("from").string() +
                                " --out " + box.path("never").string());
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.err, Contains("scenario.yaml"));
  CHECK_FALSE(fs::exists(box.path("never")));
  // A run whose software did not know the attitude is no survey.
  REQUIRE(box.gpsatt("run " + scenario + " --quiet --set duration_s=100 " +
                     "--set receiver.software.attitude_known=false --out " +
                     box.path("unknown").string())
              .exit_code == 0);
  const Result unknown =
      box.gpsatt("lut build " + scenario + " --from " + box.path("unknown").string() + " --out " +
                 box.path("never").string());
  CHECK(unknown.exit_code == 2);
  CHECK_THAT(unknown.err, Contains("attitude known"));
  // A malformed row is reported at its line: a NaN azimuth on line 3.
  fs::create_directories(box.path("broken"));
  fs::copy_file(box.path("rec") / "scenario.yaml", box.path("broken") / "scenario.yaml");
  {
    std::ifstream in(box.path("rec") / "observations.csv");
    std::ofstream out(box.path("broken") / "observations.csv");
    std::string line;
    for (int n = 1; n <= 5 && std::getline(in, line); ++n) {
      if (n == 3) {
        // The antenna azimuth is the fourth field from the end.
        std::size_t cut = line.size();
        for (int k = 0; k < 4; ++k) cut = line.rfind(',', cut - 1);
        const std::size_t next = line.find(',', cut + 1);
        line = line.substr(0, cut + 1) + "nan" + line.substr(next);
      }
      out << line << '\n';
    }
  }
  const Result broken =
      box.gpsatt("lut build " + scenario + " --from " + box.path("broken").string() + " --out " +
                 box.path("never").string());
  CHECK(broken.exit_code == 2);
  CHECK_THAT(broken.err, Contains("observations.csv:3:"));
  CHECK_FALSE(fs::exists(box.path("never")));
}
