// The attitude filters in the loop: the paper's comparison, feedback through a filter, and
// their scenario keys.
#include <yaml-cpp/yaml.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "../temp_dir.hpp"
#include "run_summary.hpp"
#include "sim/engine/run.hpp"
#include "sim/io/yaml_reader.hpp"
#include "sim/scenario/scenario_loader.hpp"
#include "sim/studies/tune.hpp"

using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

nlohmann::ordered_json summary_of(const std::string& scenario,
                                  const std::vector<std::string>& overrides) {
  return gpsatt::test::summary_of_file(std::string(GPSATT_SOURCE_DIR) + "/scenarios/" + scenario,
                                       overrides);
}

std::string error_of(const std::string& yaml) {
  try {
    gpsatt::load_scenario_text(yaml, "s.yaml");
  } catch (const gpsatt::InputError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST_CASE("kinematic and dynamical filters: the paper's ordering, raw 0.20 deg") {
  // Six hours of the 24 h scenarios, seed 1 (the 24 h, 20-seed figures: results/studies.md). The
  // bands are ±4σ about the mean of 20 seeds × 6 h (`gpsatt run scenarios/paper_<variant>.yaml
  // --seed N --set duration_s=21600`, N = 1 … 20), σ the seed-to-seed standard deviation:
  //   kinematic: raw 0.2011 (sd 0.0054), simple 0.1563 (0.0067), multipath 0.1093 (0.0067),
  //              multipath / simple 0.699 (0.018); seed 1: 0.2003 / 0.1558 / 0.1101 / 0.707;
  //   dynamical: raw the same draws, simple 0.1125 (0.0096), multipath 0.0737 (0.0080),
  //              multipath / simple 0.655 (0.045); seed 1: 0.1140 / 0.0778 / 0.682.
  // The paper: raw 0.20, kinematic 0.16 / 0.10, dynamical 0.12 / 0.09 deg.
  struct Band {
    double mean, sd;
  };
  struct Expected {
    const char* scenario;
    Band raw, simple, multipath, ratio;
  };
  for (const Expected& x : {Expected{"paper_kinematic.yaml",
                                     {0.2011, 0.0054},
                                     {0.1563, 0.0067},
                                     {0.1093, 0.0067},
                                     {0.699, 0.018}},
                            Expected{"paper_dynamical.yaml",
                                     {0.2011, 0.0054},
                                     {0.1125, 0.0096},
                                     {0.0737, 0.0080},
                                     {0.655, 0.045}}}) {
    const auto m =
        summary_of(x.scenario, {"duration_s=21600", "output.timeseries=false"})["metrics"];
    const double raw = m["raw"]["sigma_deg"].get<double>();
    const double simple = m["simple_kf"]["sigma_deg"].get<double>();
    const double multipath = m["multipath_kf"]["sigma_deg"].get<double>();
    INFO(x.scenario << ": raw " << raw << ", simple " << simple << ", multipath " << multipath
                    << ", multipath / simple " << multipath / simple);
    CHECK(std::abs(raw - x.raw.mean) < 4 * x.raw.sd);
    CHECK(std::abs(simple - x.simple.mean) < 4 * x.simple.sd);
    CHECK(std::abs(multipath - x.multipath.mean) < 4 * x.multipath.sd);
    CHECK(std::abs(multipath / simple - x.ratio.mean) < 4 * x.ratio.sd);
    // The paper's ordering (over 20 seeds the largest ratio was 0.73 kinematic, 0.74 dynamical).
    CHECK(simple < raw);
    CHECK(multipath < simple);
    CHECK(m["multipath_kf"]["paper_sigma_deg"].get<double>() > 0.0);
  }
}

TEST_CASE("the loop closes through an estimator") {
  // Six hours of the dynamical scenario, seed 1, fed back by the sensor (truth + 0.1 deg white
  // noise) and by the multipath filter. Bands: ±4σ about the mean of 20 seeds × 6 h (`gpsatt
  // run scenarios/paper_dynamical.yaml --seed N --set duration_s=21600`, with and without
  // `--set controller.feedback.source=multipath_kf`, N = 1 … 20).
  const auto truth_fed =
      summary_of("paper_dynamical.yaml", {"duration_s=21600", "output.timeseries=false"});
  const auto filter_fed = summary_of(
      "paper_dynamical.yaml",
      {"duration_s=21600", "output.timeseries=false", "controller.feedback.source=multipath_kf"});
  const double a = truth_fed["truth"]["pointing_error"]["sigma_deg"].get<double>();
  const double b = filter_fed["truth"]["pointing_error"]["sigma_deg"].get<double>();
  const double filter = filter_fed["metrics"]["multipath_kf"]["sigma_deg"].get<double>();
  INFO("pointing σ: sensor-fed " << a << " deg, filter-fed " << b << " deg (filter " << filter
                                 << " deg)");
  // Sensor-fed: measured 0.01609 (sd 0.00028; seed 1 0.01596). The closed form is the sampled
  // PD loop's response to the 0.1 deg white feedback noise (the discrete Lyapunov equation
  // P = M P Mᵀ + Γ Γᵀ kp² σ², 0.01504 deg) and to the 0.01 N m sinusoid at 0.05 Hz (its
  // frequency response, 0.00828 deg amplitude): √(0.01504² + 0.00828²/2) = 0.01614 deg.
  CHECK(std::abs(a - 0.01609) < 4 * 0.00028);
  CHECK(std::abs(a - 0.01614) < 4 * 0.00028);
  // Filter-fed: measured 0.0768 (sd 0.0078; seed 1 0.0801): the loop follows the filter's
  // estimate, so the pointing error is the filter's error, b / filter 1.0117 (sd 0.0095).
  CHECK(std::abs(b - 0.0768) < 4 * 0.0078);
  CHECK(std::abs(b / filter - 1.0117) < 4 * 0.0095);
  // The "feedback" metric is then the filter's error.
  CHECK(filter_fed["metrics"]["feedback"]["sigma_deg"].get<double>() == filter);
}

TEST_CASE("estimator keys are validated") {
  const std::string base = "name: x\nduration_s: 10\n";
  CHECK_THAT(
      error_of(base + "controller: {feedback: {source: kf}}\nestimators: [{name: k, type: "
                      "simple_kinematic}]\n"),
      Contains("s.yaml:3:33:") && Contains("controller.feedback.source") && Contains("truth, k"));
  CHECK_THAT(
      error_of(
          base +
          "estimators: [{name: k, type: simple_kinematic}, {name: k, type: simple_kinematic}]\n"),
      Contains("another estimator is named 'k'"));
  CHECK_THAT(error_of(base + "estimators: [{name: k, type: kalman}]\n"),
             Contains("estimators[0].type"));
  CHECK_THAT(error_of(base + "raw_attitude: {source: gps}\n"), Contains("needs a gps section"));
  CHECK_THAT(error_of(base + "estimators: [{name: k, type: multipath_kinematic, a_mp: 1}]\n"),
             Contains("estimators[0].a_mp") && Contains("(-1, 1)"));
  CHECK_THAT(
      error_of(base +
               "estimators: [{name: k, type: simple_dynamical, process_noise_std_deg: 1}]\n"),
      Contains("unknown key 'process_noise_std_deg'") && Contains("process_noise_std_nm"));
}

TEST_CASE("the three tuning protocols do what they say") {
  // One hour of the kinematic scenario, seed 1. paper: the simple filter meets its paper figure
  // (the bisection's 40 halvings leave no visible error); best_each: no filter's error above the
  // paper protocol's (a minimum over the range that contains the paper's value); from_data: no
  // filter's innovation likelihood below the paper protocol's. The tuned process noise, where
  // it is a figure of the data: measured over 20 seeds × 1 h (`gpsatt tune
  // scenarios/paper_kinematic.yaml --protocol P --set duration_s=3600 --seed N`, N = 1 … 20):
  //   best_each: both filters at the bottom of the search range, 1e-7 deg, on every seed (the
  //     golden section's last bracket leaves at most 4.7e-5 of it; results/studies.md: with the
  //     true attitude quiet the best is no process noise at all);
  //   from_data: the simple filter 0.0230 deg (sd 0.0015; seed 1 0.02233);
  //   the paper protocol's value (0.0032 … 0.18 deg, ln sd 0.92) and the multipath filter's
  //     from_data value (1e-7 … 0.011 deg) spread over decades in an hour: not asserted.
  const auto loaded = gpsatt::load_scenario_file(
      std::string(GPSATT_SOURCE_DIR) + "/scenarios/paper_kinematic.yaml", {"duration_s=3600"});
  const gpsatt::test::TempDir temp("gpsatt-tune");
  const auto column = [](const std::string& table, const std::string& name, int field) {
    std::istringstream in(table.substr(table.find("  " + name + " ")));
    std::string word;
    for (int i = 0; i <= field; ++i) in >> word;
    return std::stod(word);
  };
  const std::string paper =
      gpsatt::tune_scenario(loaded, gpsatt::TuningProtocol::paper, temp / "paper");
  const std::string best =
      gpsatt::tune_scenario(loaded, gpsatt::TuningProtocol::best_each, temp / "best_each");
  const std::string data =
      gpsatt::tune_scenario(loaded, gpsatt::TuningProtocol::from_data, temp / "from_data");
  INFO(paper << best << data);
  // Fields: name, type, q, unit, sigma, paper, LL.
  CHECK(column(paper, "simple_kf", 4) == Approx(0.16).epsilon(1e-3));
  CHECK(column(paper, "simple_kf", 2) == column(paper, "multipath_kf", 2));  // one, shared
  for (const char* f : {"simple_kf", "multipath_kf"}) {
    CHECK(column(best, f, 4) <= column(paper, f, 4) * (1 + 1e-3));
    CHECK(column(data, f, 6) >= column(paper, f, 6) - 1e-3 * std::abs(column(paper, f, 6)));
  }

  // tuned.yaml: the protocol, scenario, seed and length in its comment, then each estimator
  // with its tuned process noise and error, the figures of the printed table (4 digits).
  struct Tuned {
    double q_deg, sigma_deg;
  };
  const auto read_tuned = [&](const std::string& protocol) {
    const fs::path path = temp / protocol / "tuned.yaml";
    REQUIRE(fs::exists(path));
    std::ifstream in(path);
    std::string first;
    std::getline(in, first);
    CHECK(first == "# Tuned by gpsatt tune --protocol " + protocol +
                       " on paper_kinematic (seed 1, 3600 s).");
    const YAML::Node root = YAML::LoadFile(path.string());
    const YAML::Node list = root["estimators"];
    REQUIRE(list.IsSequence());
    REQUIRE(list.size() == 2);
    CHECK(list[0]["name"].as<std::string>() == "simple_kf");
    CHECK(list[1]["name"].as<std::string>() == "multipath_kf");
    std::vector<Tuned> out;
    for (const auto& e : list) {
      out.push_back({e["process_noise_std_deg"].as<double>(), e["sigma_deg"].as<double>()});
    }
    const std::string& table = protocol == "paper" ? paper : protocol == "best_each" ? best : data;
    for (std::size_t i = 0; i < 2; ++i) {
      const std::string name = i == 0 ? "simple_kf" : "multipath_kf";
      CHECK(out[i].q_deg == Approx(column(table, name, 2)).epsilon(1e-3));
      CHECK(std::abs(out[i].sigma_deg - column(table, name, 4)) <= 5e-5);
    }
    return out;
  };
  const auto tuned_paper = read_tuned("paper");
  const auto tuned_best = read_tuned("best_each");
  const auto tuned_data = read_tuned("from_data");
  CHECK(tuned_paper[0].q_deg == tuned_paper[1].q_deg);
  CHECK(tuned_paper[0].sigma_deg == Approx(0.16).epsilon(1e-6));
  for (const Tuned& t : tuned_best) CHECK(std::abs(t.q_deg / 1e-7 - 1.0) < 1e-4);
  CHECK(std::abs(tuned_data[0].q_deg - 0.0230) < 4 * 0.0015);
  // The file's values are the run's: the scenario with them set gives the errors it states
  // (the filters do not act on the loop, so the one run evaluates both).
  const auto applied = summary_of(
      "paper_kinematic.yaml",
      {"duration_s=3600", "output.timeseries=false",
       "estimators.0.process_noise_std_deg=" + gpsatt::format_double(tuned_data[0].q_deg),
       "estimators.1.process_noise_std_deg=" + gpsatt::format_double(tuned_data[1].q_deg)});
  CHECK(applied["metrics"]["simple_kf"]["sigma_deg"].get<double>() ==
        Approx(tuned_data[0].sigma_deg).epsilon(1e-9));
  CHECK(applied["metrics"]["multipath_kf"]["sigma_deg"].get<double>() ==
        Approx(tuned_data[1].sigma_deg).epsilon(1e-9));
}
