// The campaign's statistics and the dispersions (the library); the campaign command's
// reproducibility is in test_cli_campaign.cpp.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "../temp_dir.hpp"
#include "sim/campaign/campaign.hpp"
#include "sim/campaign/journal.hpp"
#include "sim/io/statistics.hpp"
#include "sim/scenario/dispersion.hpp"
#include "sim/scenario/scenario_loader.hpp"

using Catch::Matchers::Contains;

namespace {

std::vector<gpsatt::Dispersion> dispersions_of(const std::string& yaml) {
  const gpsatt::ScenarioDocument doc = gpsatt::parse_scenario_document(yaml, "d.yaml");
  return gpsatt::find_dispersions(doc.document, doc.sources);
}

std::string error_of(const std::string& yaml) {
  try {
    (void)dispersions_of(yaml);
  } catch (const gpsatt::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("Student's t quantile: the table and the expansion beyond it") {
  // Reference values: standard t tables (e.g. NIST/SEMATECH e-Handbook, table 1.3.6.7.2).
  CHECK(gpsatt::student_t_975(1) == Approx(12.706).margin(1e-3));
  CHECK(gpsatt::student_t_975(10) == Approx(2.228).margin(1e-3));
  CHECK(gpsatt::student_t_975(40) == Approx(2.021).margin(1e-3));
  CHECK(gpsatt::student_t_975(60) == Approx(2.000).margin(1e-3));
  CHECK(gpsatt::student_t_975(100) == Approx(1.984).margin(1e-3));
  // The expansion meets the table at its end: at 30 it would give the table's 2.0423.
  CHECK(gpsatt::student_t_975(31) < gpsatt::student_t_975(30));
  CHECK(gpsatt::student_t_975(31) == Approx(2.0395).margin(1e-4));
}

TEST_CASE("sample statistics of 1..20: closed form") {
  std::vector<double> x;
  for (int i = 20; i >= 1; --i) x.push_back(i);  // order must not matter
  const gpsatt::SampleStatistics s = gpsatt::sample_statistics(x);
  CHECK(s.n == 20);
  CHECK(s.mean == Approx(10.5));
  CHECK(s.std == Approx(std::sqrt(35.0)));  // Σ(i − 10.5)² / 19 = 665 / 19 = 35
  CHECK(s.min == 1.0);
  CHECK(s.max == 20.0);
  // Type 7: h = p (n − 1); p5 → 1 + 0.95, p95 → 19 + 0.05.
  CHECK(s.p5 == Approx(1.95));
  CHECK(s.p50 == Approx(10.5));
  CHECK(s.p95 == Approx(19.05));
  const double half = 2.0930241 * std::sqrt(35.0) / std::sqrt(20.0);
  CHECK(s.ci95_low == Approx(10.5 - half));
  CHECK(s.ci95_high == Approx(10.5 + half));
}

TEST_CASE("the 95 % intervals cover their true values 95 % of the time") {
  // 400 trials of n = 30 paired normal samples (seeded): the interval of the mean and of the
  // ratio of means each cover the truth in a share that is binomial(400, 0.95): σ = 1.1 %, so
  // the share lies within 0.95 ± 0.035 (3.2 σ). The ratio's interval is the delta method's,
  // so it is asymptotic; with these variances it is within that band too.
  std::mt19937_64 engine(2026);
  std::normal_distribution<double> normal;
  int mean_covered = 0, ratio_covered = 0;
  const int trials = 400;
  for (int t = 0; t < trials; ++t) {
    std::vector<double> a, b;
    for (int i = 0; i < 30; ++i) {
      const double common = normal(engine);
      b.push_back(1.0 + 0.1 * common + 0.05 * normal(engine));
      a.push_back(0.6 + 0.06 * common + 0.04 * normal(engine));
    }
    const auto s = gpsatt::sample_statistics(a);
    mean_covered += s.ci95_low <= 0.6 && 0.6 <= s.ci95_high ? 1 : 0;
    const auto r = gpsatt::ratio_of_means(a, b);
    ratio_covered += r.ci95_low <= 0.6 && 0.6 <= r.ci95_high ? 1 : 0;
  }
  CHECK(static_cast<double>(mean_covered) / trials == Approx(0.95).margin(0.035));
  CHECK(static_cast<double>(ratio_covered) / trials == Approx(0.95).margin(0.035));
}

TEST_CASE("dispersions are found with their paths and drawn from their own streams") {
  const std::string yaml =
      "name: d\nduration_s: 10\n"
      "spacecraft: {inertia_kgm2: !normal {mean: 200, std: 10}}\n"
      "estimators:\n"
      "  - {name: a, type: simple_kinematic, process_noise_std_deg: !log_uniform {min: 0.001, "
      "max: 0.1}}\n"
      "gps: {antennas: {line_bias_mm: !choice {values: [0, 6, 12], weights: [2, 1, 1]}}}\n"
      "controller: {kd_nms_per_rad: !truncated_normal {mean: 226, std: 30, min: 200, max: 240}}\n"
      "receiver: {phase_noise_std_mm: !uniform {min: 1, max: 4}}\n";
  const auto d = dispersions_of(yaml);
  REQUIRE(d.size() == 5);
  CHECK(d[0].path == "spacecraft.inertia_kgm2");
  CHECK(d[1].path == "estimators[0].process_noise_std_deg");
  CHECK(d[2].path == "gps.antennas.line_bias_mm");
  CHECK(d[0].nominal() == "200");
  CHECK(d[2].nominal() == "0");
  CHECK(d[4].nominal() == "2.5");

  // 4000 draws each (runs 0..3999 of seed 11). Tolerances from the sample size: a mean within
  // 4 standard errors, a share within 4 binomial σ.
  const int n = 4000;
  std::vector<double> normal, log_uniform, truncated, uniform;
  std::map<std::string, int> choices;
  for (int i = 0; i < n; ++i) {
    normal.push_back(std::stod(d[0].draw(11, static_cast<std::uint64_t>(i))));
    log_uniform.push_back(std::log10(std::stod(d[1].draw(11, static_cast<std::uint64_t>(i)))));
    ++choices[d[2].draw(11, static_cast<std::uint64_t>(i))];
    truncated.push_back(std::stod(d[3].draw(11, static_cast<std::uint64_t>(i))));
    uniform.push_back(std::stod(d[4].draw(11, static_cast<std::uint64_t>(i))));
  }
  const auto sn = gpsatt::sample_statistics(normal);
  CHECK(sn.mean == Approx(200.0).margin(4.0 * 10.0 / std::sqrt(n)));
  CHECK(sn.std == Approx(10.0).margin(4.0 * 10.0 / std::sqrt(2.0 * n)));
  const auto sl = gpsatt::sample_statistics(log_uniform);  // uniform in [−3, −1]
  CHECK(sl.min >= -3.0);
  CHECK(sl.max <= -1.0);
  CHECK(sl.mean == Approx(-2.0).margin(4.0 * (2.0 / std::sqrt(12.0)) / std::sqrt(n)));
  const auto st = gpsatt::sample_statistics(truncated);
  CHECK(st.min >= 200.0);
  CHECK(st.max <= 240.0);
  const auto su = gpsatt::sample_statistics(uniform);
  CHECK(su.min >= 1.0);
  CHECK(su.max < 4.0);
  CHECK(su.mean == Approx(2.5).margin(4.0 * (3.0 / std::sqrt(12.0)) / std::sqrt(n)));
  const double sigma_half = std::sqrt(0.5 * 0.5 / n), sigma_quarter = std::sqrt(0.25 * 0.75 / n);
  CHECK(choices["0"] / static_cast<double>(n) == Approx(0.5).margin(4.0 * sigma_half));
  CHECK(choices["6"] / static_cast<double>(n) == Approx(0.25).margin(4.0 * sigma_quarter));
  CHECK(choices["12"] / static_cast<double>(n) == Approx(0.25).margin(4.0 * sigma_quarter));

  // A draw depends on (seed, run, key) alone: the same key in a document with no other
  // dispersion draws the same values; another run or seed draws others.
  const auto alone = dispersions_of(
      "name: d\nduration_s: 10\nspacecraft: {inertia_kgm2: !normal {mean: 200, std: 10}}\n");
  for (std::uint64_t i = 0; i < 20; ++i) CHECK(alone[0].draw(11, i) == d[0].draw(11, i));
  CHECK(d[0].draw(11, 0) != d[0].draw(11, 1));
  CHECK(d[0].draw(11, 0) != d[0].draw(12, 0));
}

TEST_CASE("bad dispersions are refused with file, line, column and the nearest key") {
  const std::string head = "name: d\nduration_s: 10\n";
  CHECK_THAT(error_of(head + "spacecraft: {inertia_kgm2: !gauss {mean: 1}}\n"),
             Contains("d.yaml:3:28:") && Contains("unknown tag '!gauss'"));
  CHECK_THAT(
      error_of(head + "spacecraft: {inertia_kgm2: !normal {mean: 1, sdt: 2}}\n"),
      Contains("d.yaml:3:") && Contains("unknown key 'sdt'") && Contains("did you mean 'std'"));
  CHECK_THAT(error_of(head + "spacecraft: {inertia_kgm2: !normal {mean: 1}}\n"),
             Contains("missing required key 'std'"));
  CHECK_THAT(error_of(head + "spacecraft: {inertia_kgm2: !normal {mean: 1, std: -2}}\n"),
             Contains("std") && Contains("> 0"));
  CHECK_THAT(error_of(head + "spacecraft: {inertia_kgm2: !uniform {min: 3, max: 2}}\n"),
             Contains("must be greater than min"));
  CHECK_THAT(error_of(head + "spacecraft: {inertia_kgm2: !log_uniform {min: 0, max: 2}}\n"),
             Contains("min") && Contains("> 0"));
  CHECK_THAT(error_of(head + "spacecraft: {inertia_kgm2: !uniform {min: 1, max: .inf}}\n"),
             Contains("finite"));
  CHECK_THAT(error_of(head + "spacecraft: {inertia_kgm2: !truncated_normal {mean: 0, std: 1, "
                             "min: 8, max: 9}}\n"),
             Contains("holds only"));
  CHECK_THAT(error_of(head + "spacecraft: {inertia_kgm2: !choice []}\n"),
             Contains("non-empty list"));
  CHECK_THAT(error_of(head + "spacecraft: {inertia_kgm2: !choice {valeus: [1, 2]}}\n"),
             Contains("unknown key 'valeus'") && Contains("did you mean 'values'"));
  CHECK_THAT(error_of(head + "spacecraft: {inertia_kgm2: !choice {values: [1, 2], weights: "
                             "[1]}}\n"),
             Contains("2 values but 1 weights"));
  CHECK_THAT(error_of(head + "spacecraft: {inertia_kgm2: !choice {weights: [1]}}\n"),
             Contains("d.yaml:3:28:") && Contains("!choice needs 'values"));
  // One distribution under two keys through a YAML alias: one draw would land in both.
  CHECK_THAT(error_of(head + "spacecraft: {inertia_kgm2: &j !normal {mean: 200, std: 1}}\n"
                             "controller: {kd_nms_per_rad: *j}\n"),
             Contains("controller.kd_nms_per_rad") && Contains("YAML alias") &&
                 Contains("spacecraft.inertia_kgm2"));
  // A single run of a dispersed scenario: the message says what to do.
  try {
    (void)gpsatt::load_scenario_text(
        head + "spacecraft: {inertia_kgm2: !normal {mean: 1, std: 2}}\n", "d.yaml");
    FAIL("a dispersed scenario ran as a single run");
  } catch (const gpsatt::InputError& e) {
    CHECK_THAT(std::string(e.what()), Contains("d.yaml:3:28:") && Contains("gpsatt mc") &&
                                          Contains("--set spacecraft.inertia_kgm2=VALUE"));
  }
}

namespace {

// 4 runs, master seed 7, one dispersed key, shard 1 of 2.
gpsatt::campaign::Definition journal_campaign() {
  gpsatt::campaign::Definition d;
  d.seed = 7;
  d.runs = 4;
  d.shard_index = 1;
  d.shard_count = 2;
  gpsatt::Dispersion x;
  x.path = "k";
  d.dispersions.push_back(x);
  return d;
}

const std::string kOk =
    R"({"run":1,"seed":7,"drawn":{"k":"2"},"status":"ok","metrics":{"f.sigma_deg":0.1},)"
    R"("types":{"f":"simple_kinematic"}})";

}  // namespace

TEST_CASE("a journal line is one run of its campaign, or the reason it is not") {
  const auto d = journal_campaign();
  const auto problem = [&](const std::string& line) {
    return gpsatt::campaign::journal_line_problem(line, d);
  };
  CHECK(problem(kOk).empty());
  CHECK(problem(R"({"run":3,"seed":7,"drawn":{},"status":"failed","error":"x"})").empty());
  CHECK_THAT(problem("[1]"), Contains("not a JSON object"));
  CHECK_THAT(problem("{\"run\":1"), Contains("not a JSON line"));
  CHECK_THAT(problem(R"({"run":1,"seed":7,"drawn":{},"status":"failed","error":"x","z":1})"),
             Contains("unknown field 'z'"));
  for (const char* run : {"\"1\"", "1.5", "18446744073709551615", "null"})
    CHECK_THAT(problem(std::string(R"({"run":)") + run +
                       R"(,"seed":7,"drawn":{},"status":"failed","error":"x"})"),
               Contains("run: expected a run index"));
  CHECK_THAT(problem(R"({"run":2,"seed":7,"drawn":{},"status":"failed","error":"x"})"),
             Contains("run 2 is not in this shard (1/2)"));
  CHECK_THAT(problem(R"({"run":5,"seed":7,"drawn":{},"status":"failed","error":"x"})"),
             Contains("run 5 is not a run of this campaign (0 to 3)"));
  CHECK_THAT(problem(R"({"run":1,"seed":-7,"drawn":{},"status":"failed","error":"x"})"),
             Contains("seed -7 is not the campaign's master seed 7"));
  CHECK_THAT(problem(R"({"run":1,"seed":7,"drawn":{"k":2},"status":"failed","error":"x"})"),
             Contains("drawn.k: expected a string"));
  CHECK_THAT(problem(R"({"run":1,"seed":7,"drawn":{"q":"2"},"status":"failed","error":"x"})"),
             Contains("drawn.q: not a dispersed key"));
  CHECK_THAT(problem(R"({"run":1,"seed":7,"drawn":{},"status":"failed"})"),
             Contains("needs its error"));
  CHECK_THAT(problem(R"({"run":1,"seed":7,"drawn":{},"status":"ok","metrics":{},"types":{}})"),
             Contains("drawn: expected every dispersed key"));
  CHECK_THAT(problem(R"({"run":1,"seed":7,"drawn":{"k":"2"},"status":"ok","metrics":{}})"),
             Contains("types: expected an object"));
  CHECK_THAT(
      problem(
          R"({"run":1,"seed":7,"drawn":{"k":"2"},"status":"ok","metrics":{"a":true},"types":{}})"),
      Contains("metrics.a: expected a number"));
  CHECK_THAT(
      problem(
          R"({"run":1,"seed":7,"drawn":{"k":"2"},"status":"ok","metrics":{},"types":{"f":"x"}})"),
      Contains("no f.sigma_deg"));
}

TEST_CASE("a journal refused is left as it was, and one accepted loses only its cut last line") {
  const gpsatt::test::TempDir dir;
  const auto d = journal_campaign();
  const std::string good = kOk + "\n" + kOk + "\n";  // the same run twice alike: one run
  const std::string cut = R"({"run":3,"seed":7,"dr)";
  std::ofstream(dir / "runs.jsonl", std::ios::binary) << good << "{}\n" << cut;
  try {
    const gpsatt::campaign::Journal j(dir.path(), "runs.jsonl", d);
    FAIL("accepted");
  } catch (const gpsatt::InputError& e) {
    CHECK_THAT(e.what(),
               Contains((dir / "runs.jsonl").string() + ":3: error: missing field 'run'"));
  }
  CHECK(std::filesystem::file_size(dir / "runs.jsonl") == good.size() + 3 + cut.size());
  std::ofstream(dir / "runs.jsonl", std::ios::binary | std::ios::trunc) << good << cut;
  const gpsatt::campaign::Journal j(dir.path(), "runs.jsonl", d);
  CHECK(j.runs() == std::vector<std::int64_t>{1});
  CHECK(j.place(1) == (dir / "runs.jsonl").string() + ":1");
  CHECK(std::filesystem::file_size(dir / "runs.jsonl") == good.size());
}
