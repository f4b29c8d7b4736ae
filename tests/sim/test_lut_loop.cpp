// The look-up table in the loop (gpsatt lut build, then apply, through the library): a survey
// day at the known attitude builds the 1 deg table, the next day runs with it in the receiver
// software, directions from the LS estimate and iterated where the on-line bound is below 1.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../temp_dir.hpp"
#include "sim/studies/lut.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kScenarios = std::string(GPSATT_SOURCE_DIR) + "/scenarios/";

nlohmann::ordered_json read_json(const fs::path& path) {
  std::ifstream in(path);
  return nlohmann::ordered_json::parse(in);
}

// Per epoch from timeseries.csv: the software's bound, gᵀk, passes, iterated.
struct LutEpochs {
  std::int64_t rows = 0, malformed = 0, compensated = 0, iterated = 0,
               iterated_at_bound_one_or_more = 0, eigenvalue_above_bound = 0;
  double bound_max = 0.0;
};

LutEpochs read_lut_epochs(const fs::path& timeseries) {
  std::ifstream in(timeseries);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  {
    std::istringstream h(line);
    for (std::string c; std::getline(h, c, ',');) header.push_back(c);
  }
  const auto column = [&](const std::string& name) {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    FAIL("no column " << name);
    return std::size_t{0};
  };
  const std::size_t bound = column("lut_bound"), eigenvalue = column("lut_eigenvalue"),
                    passes = column("lut_passes"), iterated = column("lut_iterated");
  LutEpochs out;
  while (std::getline(in, line)) {
    ++out.rows;
    std::vector<std::string> cells(1);  // empty cells kept, the last ones too
    for (const char ch : line) {
      if (ch == ',')
        cells.emplace_back();
      else
        cells.back().push_back(ch);
    }
    if (cells.size() != header.size()) {
      ++out.malformed;
      continue;
    }
    if (std::stoi(cells[passes]) == 0) continue;
    ++out.compensated;
    const double b = std::stod(cells[bound]), g = std::stod(cells[eigenvalue]);
    out.bound_max = std::max(out.bound_max, b);
    // The bound ‖g‖‖k‖ holds the one eigenvalue gᵀk (Cauchy–Schwarz).
    if (std::abs(g) > b * (1 + 1e-12)) ++out.eigenvalue_above_bound;
    if (cells[iterated] == "1") {
      ++out.iterated;
      if (b >= 1.0) ++out.iterated_at_bound_one_or_more;
    }
  }
  return out;
}

struct Applied {
  nlohmann::ordered_json with, without;  // summary.json of the apply day with and without
  LutEpochs epochs;
};

// One survey day (seed s) → a 1 deg table → the first `hours` of day 2 (seed s + 1), with the
// table and without.
Applied survey_and_apply(const std::string& scenario, const gpsatt::test::TempDir& temp, int seed,
                         double hours) {
  gpsatt::LutCommandOptions o;
  o.scenario_path = kScenarios + scenario;
  o.overrides = {"lut.survey_days=1", "seed=" + std::to_string(seed)};
  o.cells_deg = {1.0};
  o.out_dir = temp / "tables";
  gpsatt::lut_build(o);
  const fs::path table = temp / "tables" / "lut_1deg.csv";
  REQUIRE(fs::exists(table));
  o.apply_duration_s = hours * 3600.0;
  o.out_dir = temp / "apply";
  gpsatt::lut_apply(o, table.string(), 2);
  o.out_dir = temp / "none";
  gpsatt::lut_apply(o, "", 2);
  return {read_json(temp / "apply" / "summary.json"), read_json(temp / "none" / "summary.json"),
          read_lut_epochs(temp / "apply" / "timeseries.csv")};
}

struct Band {
  double mean, sd;
  bool holds(double x) const { return std::abs(x - mean) < 4 * sd; }
};

struct Figures {
  double before, after, raw_with, raw_without, iterated_share, bound_max;
};

Figures figures_of(const Applied& a) {
  const auto& m = a.with["metrics"];
  const auto& lut = a.with["lut"];
  return {m["phase"]["sigma_deg"].get<double>(),
          m["phase_lut"]["sigma_deg"].get<double>(),
          m["raw"]["sigma_deg"].get<double>(),
          a.without["metrics"]["raw"]["sigma_deg"].get<double>(),
          lut["epochs_iterated"].get<double>() / lut["epochs"].get<double>(),
          lut["bound_max"].get<double>()};
}

void check_loop(const Applied& a) {
  const auto& lut = a.with["lut"];
  INFO("lut " << lut.dump() << "; from timeseries.csv: " << a.epochs.compensated
              << " compensated epochs, " << a.epochs.iterated << " iterated, bound max "
              << a.epochs.bound_max);
  // The summary's counts are the time series' epochs: the bound below 1 at every compensated
  // epoch, so at every one the software iterated (it iterates only there), and the exact
  // eigenvalue gᵀk never beyond its bound ‖g‖‖k‖.
  CHECK(a.epochs.malformed == 0);
  CHECK(a.epochs.rows == 6 * 3600 + 1);
  CHECK(lut["epochs"].get<std::int64_t>() == a.epochs.compensated);
  CHECK(lut["epochs_bound_below_1"].get<std::int64_t>() == lut["epochs"].get<std::int64_t>());
  CHECK(lut["epochs_iterated"].get<std::int64_t>() == a.epochs.iterated);
  CHECK(a.epochs.iterated > 0);
  CHECK(a.epochs.iterated_at_bound_one_or_more == 0);
  CHECK(a.epochs.eigenvalue_above_bound == 0);
  CHECK(lut["bound_max"].get<double>() < 1.0);
  CHECK(lut["bound_max"].get<double>() == a.epochs.bound_max);
  // Without the table, the same day's phases are the same observations before compensation.
  CHECK(a.with["metrics"]["phase"]["sigma_deg"].get<double>() ==
        a.without["metrics"]["phase"]["sigma_deg"].get<double>());
  CHECK_FALSE(a.without.contains("lut"));
}

// The figures of one scenario against their bands.
struct FigureBands {
  Band before, after, ratio, raw_with, raw_without, raw_ratio, iterated, bound_max;
};

void check_figures(const Applied& a, const FigureBands& b) {
  check_loop(a);
  const Figures f = figures_of(a);
  INFO("phase " << f.before << " → " << f.after << " deg, raw " << f.raw_without << " → "
                << f.raw_with << " deg, iterated " << f.iterated_share << ", bound max "
                << f.bound_max);
  CHECK(b.before.holds(f.before));
  CHECK(b.after.holds(f.after));
  CHECK(b.ratio.holds(f.after / f.before));
  CHECK(b.raw_with.holds(f.raw_with));
  CHECK(b.raw_without.holds(f.raw_without));
  CHECK(b.raw_ratio.holds(f.raw_with / f.raw_without));
  CHECK(b.iterated.holds(f.iterated_share));
  CHECK(b.bound_max.holds(f.bound_max));
}

}  // namespace

TEST_CASE(
    "lut_ground.yaml in the loop: the bound below 1, epochs iterated, the phase error 0.58 of "
    "that without") {
  // One survey day (the scenario's four shortened to one), then the first 6 h of day 2. Bands:
  // ±4σ about the mean of 20 seeds (the hidden test case "[.scatter]" below: the survey's seed
  // N, the apply day's N + 1, N = 1 … 20; mean, sd, seed 1 in brackets): the phase error before
  // 11.238 deg, 0.0125 (11.249), after 6.480 deg, 0.0129 (6.481), after / before 0.5766,
  // 0.00086 (0.5762); the raw LS attitude error with the table 0.10707 deg, 0.00049 (0.10743),
  // without 0.18029, 0.00063 (0.18106), their ratio 0.5939, 0.0023 (0.5933); epochs iterated
  // 0.99946, 0.00019 (0.99922); the largest bound 0.3354, 0.0053 (0.3423). The 4-day study
  // over the whole day: 10.9 → 5.36 deg, every bound below 1, largest 0.34
  // (results/studies.md); the paper 10.8 → 6.1 deg.
  const gpsatt::test::TempDir temp("gpsatt-lut-loop");
  check_figures(survey_and_apply("lut_ground.yaml", temp, 1, 6.0), {{11.238, 0.0125},
                                                                    {6.480, 0.0129},
                                                                    {0.5766, 0.00086},
                                                                    {0.10707, 0.00049},
                                                                    {0.18029, 0.00063},
                                                                    {0.5939, 0.0023},
                                                                    {0.99946, 0.00019},
                                                                    {0.3354, 0.0053}});
}

TEST_CASE(
    "lut_leo.yaml in the loop: the bound below 1, epochs iterated, the phase error 0.74 and the "
    "LS error 0.66 of those without") {
  // One commissioning day at the commanded attitude, then the first 6 h of day 2 in the closed
  // loop. Bands as above (20 seeds; mean, sd, seed 1): the phase error before 12.607 deg,
  // 0.0119 (12.606), after 9.353 deg, 0.0120 (9.355), after / before 0.7419, 0.00069 (0.7421);
  // the raw LS attitude error with the table 0.13182 deg, 0.00063 (0.13139), without 0.20064,
  // 0.00073 (0.20023), their ratio 0.6570, 0.0025 (0.6562); epochs iterated 0.99947, 0.00017
  // (0.99944); the largest bound 0.3953, 0.0129 (0.4202). The study over the whole day: 12.7
  // → 9.42 deg, raw 0.207 → 0.131 deg (results/studies.md).
  const gpsatt::test::TempDir temp("gpsatt-lut-loop");
  check_figures(survey_and_apply("lut_leo.yaml", temp, 1, 6.0), {{12.607, 0.0119},
                                                                 {9.353, 0.0120},
                                                                 {0.7419, 0.00069},
                                                                 {0.13182, 0.00063},
                                                                 {0.20064, 0.00073},
                                                                 {0.6570, 0.0025},
                                                                 {0.99947, 0.00017},
                                                                 {0.3953, 0.0129}});
}

TEST_CASE("the look-up table in the loop: seed-to-seed scatter of the figures above",
          "[.scatter]") {
  // Not run by default: prints the 20-seed mean and standard deviation behind the bands above.
  for (const char* scenario : {"lut_ground.yaml", "lut_leo.yaml"}) {
    std::vector<Figures> all;
    for (int seed = 1; seed <= 20; ++seed) {
      const gpsatt::test::TempDir temp("gpsatt-lut-scatter");
      all.push_back(figures_of(survey_and_apply(scenario, temp, seed, 6.0)));
    }
    const auto stats = [&](const char* name, auto field) {
      double sum = 0, sum_sq = 0;
      for (const Figures& f : all) sum += field(f), sum_sq += field(f) * field(f);
      const double n = static_cast<double>(all.size()), mean = sum / n;
      std::printf("%s %-14s mean %.6g sd %.4g seed1 %.6g\n", scenario, name, mean,
                  std::sqrt((sum_sq - n * mean * mean) / (n - 1)), field(all.front()));
    };
    stats("before", [](const Figures& f) { return f.before; });
    stats("after", [](const Figures& f) { return f.after; });
    stats("ratio", [](const Figures& f) { return f.after / f.before; });
    stats("raw_with", [](const Figures& f) { return f.raw_with; });
    stats("raw_without", [](const Figures& f) { return f.raw_without; });
    stats("raw_ratio", [](const Figures& f) { return f.raw_with / f.raw_without; });
    stats("iterated", [](const Figures& f) { return f.iterated_share; });
    stats("bound_max", [](const Figures& f) { return f.bound_max; });
  }
}
