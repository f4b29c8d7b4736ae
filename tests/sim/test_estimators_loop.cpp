// The attitude filters in the loop: the paper's comparison, feedback through a filter, and
// their scenario keys.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <random>
#include <sstream>
#include <string>

#include "run_summary.hpp"
#include "sim/run.hpp"
#include "sim/scenario_loader.hpp"
#include "sim/tune.hpp"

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
  // Six hours of the 24 h scenarios (the 24 h, 20-seed figures are in the README). The
  // coloured part (a = 0.98) has ~220 independent samples in 6 h: σ of raw spreads by about
  // 0.007 deg, so ±0.03 is 4 standard errors.
  for (const char* scenario : {"paper_kinematic.yaml", "paper_dynamical.yaml"}) {
    const auto m = summary_of(scenario, {"duration_s=21600", "output.timeseries=false"})["metrics"];
    const double raw = m["raw"]["sigma_deg"].get<double>();
    const double simple = m["simple_kf"]["sigma_deg"].get<double>();
    const double multipath = m["multipath_kf"]["sigma_deg"].get<double>();
    INFO(scenario << ": raw " << raw << ", simple " << simple << ", multipath " << multipath);
    CHECK(std::abs(raw - 0.20) < 0.03);
    CHECK(simple < raw);
    CHECK(multipath < simple);
    CHECK(m["multipath_kf"]["paper_sigma_deg"].get<double>() > 0.0);
  }
}

TEST_CASE("the loop closes through an estimator") {
  const auto truth_fed =
      summary_of("paper_dynamical.yaml", {"duration_s=3600", "output.timeseries=false"});
  const auto filter_fed = summary_of(
      "paper_dynamical.yaml",
      {"duration_s=3600", "output.timeseries=false", "controller.feedback.source=multipath_kf"});
  const double a = truth_fed["truth"]["pointing_error"]["sigma_deg"].get<double>();
  const double b = filter_fed["truth"]["pointing_error"]["sigma_deg"].get<double>();
  INFO("pointing σ: sensor-fed " << a << " deg, filter-fed " << b << " deg");
  CHECK(b != a);
  CHECK(b < 0.5);  // stable: the filter's error (≈ 0.08 deg) drives the loop
  // The "feedback" metric is then the filter's error.
  CHECK(std::abs(filter_fed["metrics"]["feedback"]["sigma_deg"].get<double>() -
                 filter_fed["metrics"]["multipath_kf"]["sigma_deg"].get<double>()) < 0.01);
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
  // One hour of the kinematic scenario. paper: the simple filter meets its paper figure (the
  // bisection's 40 halvings leave no visible error); best_each: no filter's error above the
  // paper protocol's (a minimum over the range that contains the paper's value); from_data:
  // no filter's innovation likelihood below the paper protocol's.
  const auto loaded = gpsatt::load_scenario_file(
      std::string(GPSATT_SOURCE_DIR) + "/scenarios/paper_kinematic.yaml", {"duration_s=3600"});
  const fs::path dir =
      fs::temp_directory_path() / ("gpsatt-tune-" + std::to_string(std::random_device{}()));
  const auto column = [](const std::string& table, const std::string& name, int field) {
    std::istringstream in(table.substr(table.find("  " + name + " ")));
    std::string word;
    for (int i = 0; i <= field; ++i) in >> word;
    return std::stod(word);
  };
  const std::string paper = gpsatt::tune_scenario(loaded, gpsatt::TuningProtocol::paper, dir);
  const std::string best = gpsatt::tune_scenario(loaded, gpsatt::TuningProtocol::best_each, dir);
  const std::string data = gpsatt::tune_scenario(loaded, gpsatt::TuningProtocol::from_data, dir);
  INFO(paper << best << data);
  // Fields: name, type, q, unit, sigma, paper, LL.
  CHECK(column(paper, "simple_kf", 4) == Approx(0.16).epsilon(1e-3));
  for (const char* f : {"simple_kf", "multipath_kf"}) {
    CHECK(column(best, f, 4) <= column(paper, f, 4) * (1 + 1e-3));
    CHECK(column(data, f, 6) >= column(paper, f, 6) - 1e-3 * std::abs(column(paper, f, 6)));
  }
  CHECK(fs::exists(dir / "tuned.yaml"));
  fs::remove_all(dir);
}
