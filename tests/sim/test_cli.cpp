// The gpsatt command as a user runs it: exit codes, messages, and the files it writes or not.

#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <regex>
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

namespace {

const char* const kGood = "name: cli\nseed: 5\nduration_s: 100\n";

// A top-level `key: number` line of a YAML file written by gpsatt (NaN when absent).
double yaml_number(const std::string& yaml, const std::string& key) {
  const std::regex line("^" + key + ": ([-+0-9.eE]+)$", std::regex::multiline);
  std::smatch m;
  return std::regex_search(yaml, m, line) ? std::stod(m[1]) : std::nan("");
}

}  // namespace

TEST_CASE("bad input exits 2 with file:line:column and the key, and writes nothing") {
  Sandbox box;
  struct Case {
    const char* what;
    std::string yaml;
    std::string args;
    std::vector<std::string> expected;
  };
  const std::vector<Case> cases = {
      {"unknown key",
       "name: x\nduration_s: 10\nspacecraft: {inertia: 200}\n",
       "",
       {"bad.yaml:3:14:", "unknown key 'inertia'", "did you mean 'inertia_kgm2'"}},
      {"wrong type",
       "name: x\nduration_s: 10\ncontroller: {kp_nm_per_rad: stiff}\n",
       "",
       {"bad.yaml:3:29:", "controller.kp_nm_per_rad", "expected a number"}},
      {"negative inertia",
       "name: x\nduration_s: 10\nspacecraft: {inertia_kgm2: -1}\n",
       "",
       {"bad.yaml:3:28:", "spacecraft.inertia_kgm2", "> 0"}},
      {"non-positive sample time",
       "name: x\nduration_s: 10\nsample_time_s: -1\n",
       "",
       {"bad.yaml:3:16:", "sample_time_s", "> 0"}},
      {"missing required key", "name: x\nseed: 1\n", "", {"bad.yaml:1:1:", "duration_s"}},
      {"bad --set",
       kGood,
       "--set controller.kd_nms_per_rad=-3",
       {"--set 'controller.kd_nms_per_rad=-3'", "controller.kd_nms_per_rad", ">= 0"}},
      {"unknown key by --set",
       kGood,
       "--set integrator.rtoll=1e-9",
       {"unknown key 'rtoll'", "did you mean 'rtol'"}},
  };
  for (const auto& c : cases) {
    INFO(c.what);
    const auto file = box.write("bad.yaml", c.yaml);
    const auto out = box.path("out");
    const Result r = box.gpsatt("run " + file.string() + " --out " + out.string() + " " + c.args);
    CHECK(r.exit_code == 2);
    for (const auto& e : c.expected) CHECK_THAT(r.err, Contains(e));
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);  // one message
    CHECK_FALSE(fs::exists(out));
  }
  SECTION("missing file") {
    const Result r = box.gpsatt("run " + box.path("absent.yaml").string() + " --out " +
                                box.path("out").string());
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Contains("absent.yaml") && Contains("cannot open"));
    CHECK_FALSE(fs::exists(box.path("out")));
  }
  SECTION("unknown option") { CHECK(box.gpsatt("run --frobnicate").exit_code == 2); }
}

TEST_CASE("a run writes the output contract, and its resolved scenario replays it byte for byte") {
  Sandbox box;
  const auto file = box.write("good.yaml", kGood);
  const Result r = box.gpsatt("run " + file.string() + " --out " + box.path("a").string());
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("feedback error") && Contains("wrote"));
  for (const char* f : {"scenario.yaml", "summary.json", "timeseries.csv"}) {
    CHECK(fs::exists(box.path("a") / f));
  }
  const std::string summary = slurp(box.path("a") / "summary.json");
  for (const char* key : {"\"schema\"", "\"metrics\"", "\"feedback\"", "\"sigma_deg\"",
                          "\"rms_deg\"", "\"mean_deg\"", "\"max_abs_deg\""}) {
    CHECK_THAT(summary, Contains(key));
  }
  const std::string csv = slurp(box.path("a") / "timeseries.csv");
  CHECK(csv.rfind("t_s,truth_theta_deg,truth_omega_dps,", 0) == 0);
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 102);  // header + epochs 0…100
  // No temporary file is left behind.
  for (const auto& entry : fs::directory_iterator(box.path("a"))) {
    CHECK(entry.path().filename().string()[0] != '.');
  }

  SECTION("same seed: byte-identical files") {
    REQUIRE(box.gpsatt("run " + file.string() + " --out " + box.path("b").string()).exit_code == 0);
    for (const char* f : {"scenario.yaml", "summary.json", "timeseries.csv"}) {
      CHECK(slurp(box.path("a") / f) == slurp(box.path("b") / f));
    }
  }
  SECTION("replaying the resolved scenario.yaml reproduces every file") {
    REQUIRE(box.gpsatt("run " + (box.path("a") / "scenario.yaml").string() + " --out " +
                       box.path("replay").string())
                .exit_code == 0);
    for (const char* f : {"scenario.yaml", "summary.json", "timeseries.csv"}) {
      CHECK(slurp(box.path("a") / f) == slurp(box.path("replay") / f));
    }
  }
  SECTION("another seed: other noise") {
    REQUIRE(box.gpsatt("run " + file.string() + " --seed 6 --out " + box.path("c").string())
                .exit_code == 0);
    CHECK(slurp(box.path("a") / "timeseries.csv") != slurp(box.path("c") / "timeseries.csv"));
  }
}

TEST_CASE("validate prints the resolved scenario and writes nothing") {
  Sandbox box;
  const auto file = box.write("good.yaml", kGood);
  const Result r = box.gpsatt("validate " + file.string() + " --set spacecraft.inertia_kgm2=150");
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("inertia_kgm2: 150") && Contains("kd_nms_per_rad: 226"));
  CHECK_FALSE(fs::exists("results/cli"));
}

TEST_CASE("a numerical failure exits 1 with the simulated time and leaves no files") {
  Sandbox box;
  const auto file = box.write(
      "fail.yaml",
      std::string(kGood) + "integrator: {cvode_formulation: restart, max_steps_per_sample: 2}\n");
  const Result r = box.gpsatt("run " + file.string() + " --out " + box.path("f").string());
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Contains("run failed at t = 0 s") && Contains("CVODE"));
  CHECK_FALSE(fs::exists(box.path("f")));
}

TEST_CASE("a diverging loop exits 1 with the time instead of writing NaN") {
  Sandbox box;
  const auto file =
      box.write("nan.yaml", std::string(kGood) +
                                "spacecraft: {inertia_kgm2: 1.0e-9}\nintegrator: {method: erk}\n");
  const Result r = box.gpsatt("run " + file.string() + " --out " + box.path("n").string());
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Contains("run failed at t = ") && Contains("diverged"));
  CHECK_FALSE(fs::exists(box.path("n")));
}

TEST_CASE("a filter that overflows exits 1 with the time and its name, not a silent NaN") {
  Sandbox box;
  // A process noise of 1e200 deg: its covariance overflows at the first prediction.
  const auto file = box.write(
      "q.yaml", std::string(kGood) +
                    "raw_attitude: {source: statistical}\n"
                    "estimators: [{name: wild, type: simple_kinematic, process_noise_std_deg: "
                    "1e200}]\n");
  const Result r = box.gpsatt("run " + file.string() + " --out " + box.path("q").string());
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Contains("run failed at t = 1 s") && Contains("estimator 'wild' diverged"));
  CHECK_FALSE(fs::exists(box.path("q")));
}

TEST_CASE("a disk that fills during the run: exit 1, a clear message, no file half-written") {
  Sandbox box;
  // 64 KiB of file size stands for the full disk.
  const auto file = box.write("full.yaml", "name: full\nseed: 1\nduration_s: 3600\n");
  const fs::path out = box.path("full");
  const Result r = box.gpsatt_on_small_disk(64, "run " + file.string() + " --out " + out.string());
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err,
             Contains("cannot write") && Contains("timeseries.csv") && Contains("disk full?"));
  CHECK_FALSE(fs::exists(out));  // the folder it made is gone, and with it every temporary
}

TEST_CASE("output options: every n-th epoch, and a rerun without time series leaves none behind") {
  Sandbox box;
  const auto file = box.write("good.yaml", kGood);
  REQUIRE(box.gpsatt("run " + file.string() + " --out " + box.path("o").string() +
                     " --set output.timeseries_every=10")
              .exit_code == 0);
  const std::string csv = slurp(box.path("o") / "timeseries.csv");
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 12);  // header + epochs 0, 10, …, 100
  REQUIRE(box.gpsatt("run " + file.string() + " --out " + box.path("o").string() +
                     " --set output.timeseries=false")
              .exit_code == 0);
  CHECK_FALSE(fs::exists(box.path("o") / "timeseries.csv"));
  CHECK(fs::exists(box.path("o") / "summary.json"));
}

TEST_CASE("a nested output folder that a failed run created is removed whole") {
  Sandbox box;
  const auto file = box.write(
      "fail.yaml",
      std::string(kGood) + "integrator: {cvode_formulation: restart, max_steps_per_sample: 2}\n");
  CHECK(box.gpsatt("run " + file.string() + " --out " + box.path("deep/a/b").string()).exit_code ==
        1);
  CHECK_FALSE(fs::exists(box.path("deep")));
}

TEST_CASE("the version and help options") {
  Sandbox box;
  const Result v = box.gpsatt("--version");
  CHECK(v.exit_code == 0);
  CHECK_THAT(v.out, Contains("gpsatt 0."));
  const Result h = box.gpsatt("run --help");
  CHECK(h.exit_code == 0);
  CHECK_THAT(h.out, Contains("--set") && Contains("--seed") && Contains("--out"));
}

TEST_CASE("identify recovers the statistical source's generator at its top level") {
  // 24 h of the statistical raw attitude of paper_kinematic.yaml (a 0.98, b 0.0345 deg, white
  // 0.10 deg). The bound: a within 2 %, b within 5 %. Tighter bands from the scatter of
  // 20 seeds × 24 h with the default estimator (sd of 1 − a 4.4 %, of b 0.85 %, of white 0.4 %):
  // 1 − a within 15 %, b within 4 %, white within 2 %. Before, the top level was the fit
  // without a white floor: a 0.366, b 0.117 deg.
  Sandbox box;
  const auto file = box.write(
      "id.yaml",
      "name: id\nseed: 1\nduration_s: 86400\n"
      "raw_attitude: {source: statistical, a_mp: 0.98, b_mp_deg: 0.0345, white_noise_std_deg: "
      "0.10}\n");
  REQUIRE(box.gpsatt("run " + file.string() + " --out " + box.path("r").string()).exit_code == 0);
  const Result r = box.gpsatt("identify " + box.path("r").string());
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("model: first order plus a white floor") &&
                        Contains("estimator psd_relative"));
  const std::string yaml = slurp(box.path("r") / "identified.yaml");
  INFO(yaml);
  CHECK_THAT(yaml,
             Contains("model: first_order_plus_white\n") && Contains("estimator: psd_relative\n"));
  const double a = yaml_number(yaml, "a_mp"), b = yaml_number(yaml, "b_mp_deg"),
               w = yaml_number(yaml, "white_noise_std_deg");
  CHECK(std::abs(a / 0.98 - 1.0) < 0.02);
  CHECK(std::abs(b / 0.0345 - 1.0) < 0.05);
  CHECK(std::abs((1.0 - a) / 0.02 - 1.0) < 0.15);
  CHECK(std::abs(b / 0.0345 - 1.0) < 0.04);
  CHECK(std::abs(w / 0.10 - 1.0) < 0.02);
  CHECK(yaml_number(yaml, "samples") == 86401);
  // Every alternative is written beneath, the three estimators of the white-floor model first.
  for (const char* alternative :
       {"  ml_white: {", "  psd_relative_white: {", "  psd_log_white: {", "  ml_first_order: {",
        "  psd_log_first_order: {", "  ar1_lag_one: {"})
    CHECK_THAT(yaml, Contains(alternative));
  // --estimator ml: the same model by maximum likelihood, within the same bands.
  const Result ml = box.gpsatt("identify " + box.path("r").string() + " --estimator ml");
  CHECK(ml.exit_code == 0);
  const std::string ml_yaml = slurp(box.path("r") / "identified.yaml");
  CHECK_THAT(ml_yaml, Contains("estimator: ml\n"));
  CHECK(std::abs((1.0 - yaml_number(ml_yaml, "a_mp")) / 0.02 - 1.0) < 0.15);
  CHECK(std::abs(yaml_number(ml_yaml, "b_mp_deg") / 0.0345 - 1.0) < 0.04);
  // --rescale 14: the top level's a to the 14th power, its σ kept (a' = a^14, b' = σ √(1 − a'²)).
  REQUIRE(box.gpsatt("identify " + box.path("r").string() + " --rescale 14").exit_code == 0);
  const std::string scaled = slurp(box.path("r") / "identified.yaml");
  const std::regex rescaled(
      "rescaled: \\{factor: 14, a_mp: ([0-9.eE+-]+), b_mp_deg: ([0-9.eE+-]+),");
  std::smatch m;
  REQUIRE(std::regex_search(scaled, m, rescaled));
  const double a1 = yaml_number(scaled, "a_mp"), sigma = yaml_number(scaled, "sigma_deg");
  CHECK(std::stod(m[1]) == Approx(std::pow(a1, 14)).epsilon(1e-5));
  CHECK(std::stod(m[2]) == Approx(sigma * std::sqrt(1 - std::pow(a1, 28))).epsilon(1e-5));
  // --segment and --stationarity-s reach the output.
  REQUIRE(
      box.gpsatt("identify " + box.path("r").string() + " --segment 2048 --stationarity-s 43200")
          .exit_code == 0);
  const std::string segmented = slurp(box.path("r") / "identified.yaml");
  CHECK(yaml_number(segmented, "welch_segment") == 2048);
  CHECK(yaml_number(segmented, "welch_segments") == 83);  // ⌊(86401 − 2048) / 1024⌋ + 1
  CHECK_THAT(segmented, Contains("stationarity: {segment_s: 43200, segments: 2,"));
  CHECK(fs::exists(box.path("r") / "psd.csv"));
  // Bad input: no such folder, no such column, no such estimator.
  CHECK(box.gpsatt("identify " + box.path("nothing").string()).exit_code == 2);
  const Result bad = box.gpsatt("identify " + box.path("r").string() + " --column nope_theta_deg");
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.err, Contains("timeseries.csv:1:") && Contains("nope_theta_deg"));
  CHECK(box.gpsatt("identify " + box.path("r").string() + " --estimator psd").exit_code == 2);
}

TEST_CASE("tune: the paper protocol's process noise, written and then replayed by a run") {
  // One hour of paper_kinematic.yaml. The paper protocol bisects one process noise until the
  // simple filter meets its paper figure (0.16 deg): tuned.yaml's σ is that figure to the
  // bisection's resolution, and a run with the tuned value reproduces both filters' σ as
  // tuned.yaml states them (the same seed, the same run: equal to rounding).
  Sandbox box;
  const std::string scenario = std::string(GPSATT_SOURCE_DIR) + "/scenarios/paper_kinematic.yaml";
  const Result t =
      box.gpsatt("tune " + scenario + " --protocol paper --set duration_s=3600 --out " +
                 box.path("t").string());
  REQUIRE(t.exit_code == 0);
  CHECK_THAT(t.out, Contains("tuning protocol 'paper' on 'paper_kinematic' (seed 1, 3600 s)"));
  const std::string tuned = slurp(box.path("t") / "tuned.yaml");
  INFO(tuned);
  const std::regex row(
      "- \\{name: (\\w+), process_noise_std_deg: ([0-9.eE+-]+), sigma_deg: ([0-9.eE+-]+)\\}");
  std::vector<std::array<std::string, 3>> rows;
  for (auto m = std::sregex_iterator(tuned.begin(), tuned.end(), row); m != std::sregex_iterator();
       ++m)
    rows.push_back({(*m)[1], (*m)[2], (*m)[3]});
  REQUIRE(rows.size() == 2);
  CHECK(rows[0][0] == "simple_kf");
  CHECK(rows[1][0] == "multipath_kf");
  CHECK(std::stod(rows[0][2]) == Approx(0.16).epsilon(1e-9));
  CHECK(rows[0][1] == rows[1][1]);  // one process noise for both
  const Result r = box.gpsatt("run " + scenario + " --set duration_s=3600 --set " +
                              "estimators.0.process_noise_std_deg=" + rows[0][1] + " --set " +
                              "estimators.1.process_noise_std_deg=" + rows[1][1] +
                              " --quiet --out " + box.path("r").string());
  REQUIRE(r.exit_code == 0);
  const std::string summary = slurp(box.path("r") / "summary.json");
  CHECK(metric_of(summary, "simple_kf", "sigma_deg") ==
        Approx(std::stod(rows[0][2])).epsilon(1e-12));
  CHECK(metric_of(summary, "multipath_kf", "sigma_deg") ==
        Approx(std::stod(rows[1][2])).epsilon(1e-12));
  // Bad input: an unknown protocol.
  CHECK(box.gpsatt("tune " + scenario + " --protocol nope --out " + box.path("n").string())
            .exit_code == 2);
  CHECK_FALSE(fs::exists(box.path("n")));
}

TEST_CASE("report draws the run's figures as PNG files") {
  Sandbox box;
  const auto file = box.write("rep.yaml",
                              "name: rep\nseed: 3\nduration_s: 3000\n"
                              "estimators: [{name: simple_kf, type: simple_kinematic}, {name: "
                              "mp_kf, type: multipath_kinematic}]\n");
  REQUIRE(box.gpsatt("run " + file.string() + " --out " + box.path("r").string()).exit_code == 0);
  {  // Every row of the time series has the header's number of fields.
    std::istringstream csv(slurp(box.path("r") / "timeseries.csv"));
    std::string line;
    std::getline(csv, line);
    const auto fields = std::count(line.begin(), line.end(), ',');
    CHECK_THAT(line, Contains("mp_kf_innovation_std_deg"));
    int rows = 0, mismatched = 0;
    while (std::getline(csv, line)) {
      ++rows;
      mismatched += std::count(line.begin(), line.end(), ',') != fields ? 1 : 0;
    }
    CHECK(rows == 3001);
    CHECK(mismatched == 0);
  }
  const Result r = box.gpsatt("report " + box.path("r").string());
  REQUIRE(r.exit_code == 0);
  for (const char* f :
       {"fig10_raw_attitude_error.png", "fig11_psd_segments.png", "fig12_psd_fit.png",
        "fig15_estimation_errors.png", "error_vs_process_noise.png"}) {
    const std::string png = slurp(box.path("r") / "figures" / f);
    INFO(f);
    CHECK(png.size() > 1000);
    CHECK(png.rfind("\x89PNG\r\n\x1a\n", 0) == 0);  // the PNG signature
  }
  CHECK(box.gpsatt("report " + box.path("none").string()).exit_code == 2);
}

TEST_CASE("report draws the SNR technique's figures for a run with SNR compensation") {
  Sandbox box;
  const std::string scenario =
      std::string(GPSATT_SOURCE_DIR) + "/scenarios/snr_single_reflector.yaml";
  REQUIRE(box.gpsatt("run " + scenario + " --set duration_s=3600 --quiet --out " +
                     box.path("s").string())
              .exit_code == 0);
  CHECK_THAT(slurp(box.path("s") / "observations.csv"), Contains("snr_region"));
  const Result r = box.gpsatt("report " + box.path("s").string());
  REQUIRE(r.exit_code == 0);
  for (const char* f : {"fig17_snr_derivative.png", "snr_per_satellite.png"}) {
    const std::string png = slurp(box.path("s") / "figures" / f);
    INFO(f);
    CHECK(png.size() > 1000);
    CHECK(png.rfind("\x89PNG\r\n\x1a\n", 0) == 0);
  }
}

TEST_CASE("every scenario of the project validates") {
  Sandbox box;
  int count = 0;
  for (const auto& entry : fs::directory_iterator(std::string(GPSATT_SOURCE_DIR) + "/scenarios")) {
    if (entry.path().extension() != ".yaml") continue;
    INFO(entry.path().string());
    const Result r = box.gpsatt("validate " + entry.path().string());
    CHECK(r.exit_code == 0);
    ++count;
  }
  CHECK(count >= 8);
}
