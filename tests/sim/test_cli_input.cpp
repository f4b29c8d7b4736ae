// The files gpsatt reads, given as a hostile user gives them: a folder, a device, a pipe, a
// file too large, a table cut short, a number that is not one. Each is exit 2 with the file
// named and nothing written (the expected messages are the program's own wording).
#include <sys/stat.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>

#include "cli_sandbox.hpp"

using gpsatt::test::Result;
using gpsatt::test::Sandbox;
namespace fs = std::filesystem;

namespace {

const std::string kScenarios = std::string(GPSATT_SOURCE_DIR) + "/scenarios";

// A short run of the kinematic filters (statistical raw attitude), for identify and report.
fs::path short_run(const Sandbox& box, const std::string& name, int seconds) {
  const Result r =
      box.gpsatt("run " + kScenarios + "/paper_kinematic.yaml --quiet --set duration_s=" +
                 std::to_string(seconds) + " --out " + box.path(name).string());
  REQUIRE(r.exit_code == 0);
  return box.path(name);
}

}  // namespace

TEST_CASE("a scenario that is a folder, a device or a pipe is refused by every command") {
  Sandbox box;
  REQUIRE(::mkfifo(box.path("pipe.yaml").c_str(), 0600) == 0);
  for (const std::string command :
       {"validate", "run", "mc --runs 2", "sweep --runs 2", "tune --protocol paper", "lut build"}) {
    for (const auto& [file, said] :
         {std::pair{std::string("/dev/zero"), std::string("not a regular file")},
          std::pair{box.path("pipe.yaml").string(), std::string("not a regular file")},
          std::pair{box.path("").string(), std::string("a folder, not a scenario file")}}) {
      CAPTURE(command, file);
      const std::string out = command == "validate" ? "" : " --out " + box.path("out").string();
      const Result r = box.gpsatt(command + " " + file + out);
      CHECK(r.exit_code == 2);
      CHECK(r.err.find(said) != std::string::npos);
      CHECK_FALSE(fs::exists(box.path("out")));
    }
  }
}

TEST_CASE("a file larger than its kind may be is refused with its size, before it is read") {
  Sandbox box;
  // Sparse: 65 MiB of nothing on disk, above the scenario's 64 MiB.
  { std::ofstream(box.path("big.yaml")) << "name: big\n"; }
  fs::resize_file(box.path("big.yaml"), 65ull * 1024 * 1024);
  const Result r = box.gpsatt("validate " + box.path("big.yaml").string());
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("65 MiB, more than a scenario file may hold (64 MiB)") != std::string::npos);
}

TEST_CASE("a run folder whose files are devices is refused by identify, report and lut --from") {
  Sandbox box;
  const fs::path run = short_run(box, "run", 600);
  fs::remove(run / "timeseries.csv");
  fs::create_symlink("/dev/zero", run / "timeseries.csv");
  const Result identify = box.gpsatt("identify " + run.string());
  CHECK(identify.exit_code == 2);
  CHECK(identify.err.find("timeseries.csv: error: not a regular file") != std::string::npos);
  CHECK_FALSE(fs::exists(run / "identified.yaml"));
  const Result report = box.gpsatt("report " + run.string());
  CHECK(report.exit_code == 2);
  CHECK(report.err.find("not a regular file") != std::string::npos);
  CHECK_FALSE(fs::exists(run / "figures"));

  fs::remove(run / "summary.json");
  fs::create_directory(run / "summary.json");
  const Result folder = box.gpsatt("report " + run.string());
  CHECK(folder.exit_code == 2);
  CHECK(folder.err.find("summary.json: error: a folder, not a run's summary.json") !=
        std::string::npos);
}

TEST_CASE("a look-up table or an almanac that is not a regular file is refused") {
  Sandbox box;
  const Result table = box.gpsatt("lut apply /dev/zero " + kScenarios + "/lut_ground.yaml --out " +
                                  box.path("apply").string());
  CHECK(table.exit_code == 2);
  CHECK(table.err.find("/dev/zero") != std::string::npos);
  CHECK_FALSE(fs::exists(box.path("apply")));
  for (const std::string source : {"yuma", "sem"}) {
    const Result almanac =
        box.gpsatt("validate " + kScenarios +
                   "/ground_facility.yaml --set 'gps.constellation={source: " + source +
                   ", file: " + box.path("").string() + "}'");
    CAPTURE(source);
    CHECK(almanac.exit_code == 2);
    CHECK(almanac.err.find("gps.constellation.file") != std::string::npos);
  }
}

TEST_CASE("identify refuses what it cannot fit: exit 2 with the place, no identified.yaml") {
  Sandbox box;
  const fs::path run = short_run(box, "run", 9000);
  SECTION("a number that is not finite, at its line and column") {
    const fs::path bad = box.path("bad");
    fs::copy(run, bad, fs::copy_options::recursive);
    const std::string original = gpsatt::test::slurp(run / "timeseries.csv");
    for (const std::string value : {"nan", "inf", "-inf", "1e999", "0.1x"}) {
      CAPTURE(value);
      // Line 102's 9th field, the raw attitude of this run.
      std::size_t at = 0;
      for (int line = 1; line < 102; ++line) at = original.find('\n', at) + 1;
      for (int c = 1; c < 9; ++c) at = original.find(',', at) + 1;
      const std::size_t end = original.find(',', at);
      std::ofstream(bad / "timeseries.csv", std::ios::trunc)
          << original.substr(0, at) + value + original.substr(end);
      const Result r = box.gpsatt("identify " + bad.string());
      CHECK(r.exit_code == 2);
      CHECK(r.err.find("timeseries.csv:102:9: error: raw_theta_deg: '" + value +
                       "' is not a finite number") != std::string::npos);
      CHECK_FALSE(fs::exists(bad / "identified.yaml"));
    }
  }
  SECTION("options and columns it cannot fit with") {
    for (const auto& [options, said] :
         {std::pair{std::string("--stationarity-s 1"), std::string("at least 32 samples")},
          std::pair{std::string("--stationarity-s 31"), std::string("at least 32 samples")},
          std::pair{std::string("--column truth_theta_deg"), std::string("cannot be fitted")},
          std::pair{std::string("--column no_such"), std::string("no column 'no_such'")}}) {
      CAPTURE(options);
      const Result r = box.gpsatt("identify " + run.string() + " " + options);
      CHECK(r.exit_code == 2);
      CHECK(r.err.find(said) != std::string::npos);
      CHECK_FALSE(fs::exists(run / "identified.yaml"));
    }
  }
}

TEST_CASE("a look-up table cut short, or a scenario without a GPS chain, is refused by lut apply") {
  Sandbox box;
  const std::string header =
      "# gpsatt multipath look-up table\n# format: 1\n# cell_deg: 90\n# min_samples: 1\n"
      "# filled_cells: 3\nazimuth_lo_deg,elevation_lo_deg,samples,value_cycles\n";
  const std::string rows = "0,0,5,0.01\n90,0,5,-0.02\n180,0,5,0.03\n";
  const std::string apply = " " + kScenarios + "/lut_ground.yaml --set duration_s=60 --out ";
  {
    const fs::path whole = box.write("whole.csv", header + rows);
    const Result r = box.gpsatt("lut apply " + whole.string() + apply + box.path("ok").string());
    REQUIRE(r.exit_code == 0);  // the whole table is applied
  }
  for (const auto& [name, text, said] :
       {std::tuple{"rows.csv", header + "0,0,5,0.01\n90,0,5,-0.02\n",
                   "the header says 3 filled cells, the rows hold 2: a table cut short?"},
        std::tuple{"line.csv", header + rows.substr(0, rows.size() - 3),
                   "the file ends within a line: a table cut short?"},
        std::tuple{"header.csv", header.substr(0, header.find("azimuth_lo")),
                   "no column line: not a look-up table file"}}) {
    CAPTURE(name);
    const fs::path table = box.write(name, text);
    const Result r = box.gpsatt("lut apply " + table.string() + apply + box.path("out").string());
    CHECK(r.exit_code == 2);
    CHECK(r.err.find(said) != std::string::npos);
    CHECK_FALSE(fs::exists(box.path("out")));
  }
  const fs::path whole = box.path("whole.csv");
  for (const std::string scenario : {"paper_kinematic.yaml", "paper_closed_loop.yaml"}) {
    CAPTURE(scenario);
    const Result r = box.gpsatt("lut apply " + whole.string() + " " + kScenarios + "/" + scenario +
                                " --out " + box.path("nogps").string());
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("the look-up table needs a GPS chain (gps:)") != std::string::npos);
    CHECK_FALSE(fs::exists(box.path("nogps")));
  }
}

TEST_CASE("a run whose files would be too large is refused before it starts, with its estimate") {
  Sandbox box;
  const std::string ground = "run " + kScenarios + "/ground_facility.yaml --set duration_s=600 ";
  // Estimated 0.15 MB of time series and 1.1 MB of observations (16 and 10 bytes a field).
  for (const std::string files :
       {"", "--set output.observations=false ", "--set output.timeseries=false "}) {
    CAPTURE(files);
    const Result r = box.gpsatt(ground + files + "--set output.max_size_gb=1e-4 --out " +
                                box.path("out").string());
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("more than output.max_size_gb = 1e-04: raise it") != std::string::npos);
    CHECK_FALSE(fs::exists(box.path("out")));
  }
  const Result none = box.gpsatt(ground +
                                 "--set output.observations=false --set output.timeseries=false "
                                 "--set output.max_size_gb=1e-4 --quiet --out " +
                                 box.path("out").string());
  CHECK(none.exit_code == 0);  // nothing but the summary to write
  // A month at the facility: about 5 GB, over the default 2 GB.
  const Result month =
      box.gpsatt("run " + kScenarios + "/ground_facility.yaml --set duration_s=2592000 --out " +
                 box.path("month").string());
  CHECK(month.exit_code == 2);
  CHECK(month.err.find("more than output.max_size_gb = 2") != std::string::npos);
  CHECK_FALSE(fs::exists(box.path("month")));
}

TEST_CASE("lists a scenario may hold are bounded, and a duration rounds to no less than 1 ns") {
  Sandbox box;
  std::string disturbances = "disturbances:\n";
  for (int k = 0; k < 1001; ++k) disturbances += "  - {type: constant, torque_nm: 0}\n";
  const fs::path many = box.write("many.yaml", "name: many\nduration_s: 10\n" + disturbances);
  const Result r = box.gpsatt("validate " + many.string());
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("at most 1000 disturbances in one scenario, got 1001") != std::string::npos);
  for (const std::string duration : {"1e-300", "1e-15"}) {
    CAPTURE(duration);
    const Result tiny =
        box.gpsatt("validate " + kScenarios + "/paper_kinematic.yaml --set duration_s=" + duration);
    CHECK(tiny.exit_code == 2);
    CHECK(tiny.err.find("duration_s: must be at least 1 ns") != std::string::npos);
  }
}

TEST_CASE("options' ranges are stated plainly") {
  Sandbox box;
  for (const auto& [args, said] : {std::pair{std::string("identify . --rescale 0"),
                                             std::string("must be a number > 0, got 0")},
                                   std::pair{std::string("identify . --stationarity-s -1"),
                                             std::string("must be a number > 0, got -1")},
                                   std::pair{std::string("mc x.yaml --runs 2 --max-runs -1"),
                                             std::string("must be a number >= 0, got -1")}}) {
    CAPTURE(args);
    const Result r = box.gpsatt(args);
    CHECK(r.exit_code == 2);
    CHECK(r.err.find(said) != std::string::npos);
    CHECK(r.err.size() < 200);  // no range written out in 300 digits
  }
}

TEST_CASE("a campaign folder whose journal or definition is a device is refused by --resume") {
  Sandbox box;
  const fs::path campaign = box.path("mc");
  box.gpsatt("mc " + kScenarios +
             "/paper_kinematic.yaml --runs 2 --max-runs 1 -q "
             "--set duration_s=60 --out " +
             campaign.string());
  REQUIRE(fs::exists(campaign / "runs.jsonl"));
  for (const std::string file : {"runs.jsonl", "campaign.json", "campaign.yaml"}) {
    CAPTURE(file);
    const fs::path kept = box.path("kept");
    fs::rename(campaign / file, kept);
    fs::create_symlink("/dev/zero", campaign / file);
    const Result r = box.gpsatt("mc --resume " + campaign.string());
    CHECK(r.exit_code == 2);
    CHECK(r.err.find(file + ": error: not a regular file") != std::string::npos);
    fs::remove(campaign / file);
    fs::rename(kept, campaign / file);
  }
  CHECK(box.gpsatt("mc --resume " + campaign.string() + " -q").exit_code == 0);
}
