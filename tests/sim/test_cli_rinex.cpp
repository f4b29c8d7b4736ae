// Recorded RINEX input given as a user may give it: each bad file is one message with the file
// and line, exit 2, and no output folder (the expected messages are the program's own wording).
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_sandbox.hpp"
#include "real_rinex.hpp"

using gpsatt::test::Result;
using gpsatt::test::Sandbox;
namespace fs = std::filesystem;

namespace {

const std::string& kData = gpsatt::test::kRealData;

std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream f(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(f, line);) lines.push_back(line);
  return lines;
}

using gpsatt::test::rinex_epochs;

// A scenario on the sandbox's base.obs, rover.obs and nav.rnx (copied from the shipped data
// unless written by the test).
std::string scenario(const std::string& extra = "") {
  return "name: rinex_bad\nduration_s: 2\ngps:\n  source: rinex\n  rinex: {base: base.obs, "
         "rover: rover.obs, nav: nav.rnx" +
         extra +
         "}\n  platform: {type: ground, axis: vertical}\n  antennas: {antenna1_m: [0, 0, "
         "0], antenna2_m: [0.98885, 0, 0.0077]}\n";
}

struct Files {
  std::string base, rover, nav;
};

Files good_files() {
  std::ifstream nav(kData + "/base.nav");
  std::stringstream n;
  n << nav.rdbuf();
  return {rinex_epochs(kData + "/base.obs", 0, 5), rinex_epochs(kData + "/rover.obs", 0, 5),
          n.str()};
}

// The shipped nav file's header and the records whose first line `keep` accepts.
template <class Keep>
std::string nav_records_where(Keep keep) {
  std::ostringstream nav;
  bool header = true, kept = false;
  for (const std::string& line : lines_of(kData + "/base.nav")) {
    if (header) {
      nav << line << '\n';
      header = line.find("END OF HEADER") == std::string::npos;
      continue;
    }
    if (line[0] != ' ') kept = keep(line);
    if (kept) nav << line << '\n';
  }
  return nav.str();
}

Result run_with(const Sandbox& box, const Files& f, const std::string& extra = "") {
  box.write("base.obs", f.base);
  box.write("rover.obs", f.rover);
  box.write("nav.rnx", f.nav);
  const auto yaml = box.write("s.yaml", scenario(extra));
  return box.gpsatt("run " + yaml.string() + " --quiet --out " + box.path("out").string());
}

}  // namespace

TEST_CASE("recorded RINEX: a short cut of the real files runs") {
  Sandbox box;
  const Result r = run_with(box, good_files());
  INFO(r.err);
  CHECK(r.exit_code == 0);
  CHECK(fs::exists(box.path("out") / "summary.json"));
}

TEST_CASE(
    "recorded RINEX: each bad input is one message with file and line, exit 2, nothing "
    "written") {
  struct Case {
    const char* what;
    Files files;
    std::string extra;
    std::string said;
  };
  std::vector<Case> cases;
  {
    Files f = good_files();
    f.base.replace(0, 9, "     2.11");
    cases.push_back({"a RINEX 2 file", f, "", "base.obs:1: error: RINEX 2.11 observation file"});
  }
  cases.push_back({"a header without the phase code", good_files(), ", phase_code: L9X",
                   "have no L9X (the carrier phase code)"});
  {
    Files f = good_files();
    f.rover = rinex_epochs(kData + "/rover.obs", 10, 3);
    cases.push_back(
        {"two files with no common epoch", f, "", "rover.obs:42: error: no epoch in common"});
  }
  {
    Files f = good_files();
    f.base = f.base.substr(0, f.base.size() - 2000);
    cases.push_back({"a truncated record", f, "", "base.obs:"});
  }
  {
    Files f = good_files();
    // Only the header and the non-GPS records: no ephemeris for any GPS satellite.
    f.nav = nav_records_where([](const std::string& first) { return first[0] != 'G'; });
    cases.push_back({"a nav file without GPS records", f, "",
                     ": error: the file has no GPS navigation records"});
  }
  {
    Files f = good_files();
    // Only G06's record, a satellite neither receiver observed.
    f.nav = nav_records_where([](const std::string& first) { return first.rfind("G06", 0) == 0; });
    cases.push_back({"a nav file without the satellites observed", f, "",
                     "nav.rnx: error: no healthy GPS ephemeris within 4 h for any satellite"});
  }
  {
    Files f = good_files();
    f.rover =
        "\x7f"
        "ELF garbage\n\x01\x02\x03 not RINEX at all\n";
    cases.push_back({"garbage", f, "", "rover.obs:1: error:"});
  }
  for (const Case& c : cases) {
    Sandbox box;
    const Result r = run_with(box, c.files, c.extra);
    INFO(c.what << ": " << r.err);
    CHECK(r.exit_code == 2);
    CHECK(r.err.find(c.said) != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);  // one message
    CHECK_FALSE(fs::exists(box.path("out")));
  }
}

TEST_CASE("recorded RINEX: a run longer than the files, or off their interval, is refused") {
  for (const auto& [set, said] :
       {std::pair{std::string("duration_s=10"), std::string("the RINEX files hold 4 s")},
        std::pair{std::string("sample_time_s=0.5"),
                  std::string("a whole number of the RINEX files' interval (1 s)")},
        std::pair{std::string("gps.platform.type=leo"), std::string("must be `ground`")},
        std::pair{std::string("output.rinex=true"), std::string("needs `gps.source: model`")},
        std::pair{std::string("raw_attitude.source=statistical"),
                  std::string("must be 'gps' or 'none' on recorded data")},
        std::pair{std::string("gps.platform.heading_deg=30"),
                  std::string("must be 0 with `axis: vertical`")}}) {
    Sandbox box;
    const Files f = good_files();
    box.write("base.obs", f.base);
    box.write("rover.obs", f.rover);
    box.write("nav.rnx", f.nav);
    const auto yaml = box.write("s.yaml", scenario());
    const Result r = box.gpsatt("run " + yaml.string() + " --quiet --set " + set + " --out " +
                                box.path("out").string());
    INFO(set << ": " << r.err);
    CHECK(r.exit_code == 2);
    CHECK(r.err.find(said) != std::string::npos);
    CHECK(r.err.find("--set '" + set + "': error:") != std::string::npos);  // the override named
    CHECK_FALSE(fs::exists(box.path("out")));
  }
}

TEST_CASE("recorded RINEX: a look-up table built from a recorded survey, then applied") {
  // The shipped 5 min with the heading known to the software (RTKLIB's 193.085 deg): its
  // residuals are a survey; the table built from it (5 deg cells, a short FIR for the short
  // passes) is then applied by a run on the same files. (The same data both ways: this checks
  // the path, not the table's worth.)
  Sandbox box;
  const std::string scenario = std::string(GPSATT_SOURCE_DIR) + "/scenarios/real_static_1m.yaml";
  const std::string known =
      " --set receiver.software.attitude_known=true"
      " --set receiver.software.line_bias.survey_attitude_deg=193.085";
  REQUIRE(box.gpsatt("run " + scenario + " -q --out " + box.path("survey").string() + known)
              .exit_code == 0);
  const Result built = box.gpsatt(
      "lut build " + scenario + " --from " + box.path("survey").string() + " --cells 5 --out " +
      box.path("lut").string() + known + " --set lut.fir.order=60 --set lut.min_samples=3");
  INFO(built.err);
  REQUIRE(built.exit_code == 0);
  CHECK(built.out.find("survey: 1 recorded run(s), 9 passes") != std::string::npos);
  const Result applied = box.gpsatt(
      "run " + scenario + " -q --out " + box.path("apply").string() +
      " --set receiver.software.lut.file=" + (box.path("lut") / "lut_5deg.csv").string());
  REQUIRE(applied.exit_code == 0);
  const auto summary =
      nlohmann::json::parse(gpsatt::test::slurp(box.path("apply") / "summary.json"));
  CHECK(summary.at("lut").at("corrected_observations").get<int>() > 1000);
  CHECK(summary.at("gps").at("valid_epochs").get<int>() == 301);
}

TEST_CASE("recorded RINEX: a run leaves a user's own files in rinex/ of its folder alone") {
  Sandbox box;
  const Files f = good_files();
  fs::create_directories(box.path("out") / "rinex");
  std::ofstream(box.path("out") / "rinex" / "mine.obs") << "a user's recording\n";
  const Result r = run_with(box, f);
  REQUIRE(r.exit_code == 0);
  CHECK(fs::exists(box.path("out") / "rinex" / "mine.obs"));
}
