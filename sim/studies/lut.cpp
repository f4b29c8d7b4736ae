#include "sim/studies/lut.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "estimators/lut_builder.hpp"
#include "sim/engine/closed_loop.hpp"
#include "sim/engine/run.hpp"
#include "sim/io/csv_table.hpp"
#include "sim/io/lut_file.hpp"
#include "sim/io/output_files.hpp"
#include "sim/io/statistics.hpp"
#include "sim/io/yaml_reader.hpp"
#include "sim/scenario/scenario_loader.hpp"
#include "sim/studies/lut_survey.hpp"

namespace gpsatt {
namespace {

using namespace lut;

std::string table_name(double cell_deg) { return "lut_" + format_double(cell_deg) + "deg.csv"; }

std::vector<double> cells_of(const LutCommandOptions& o, const Scenario& s) {
  if (o.cells_deg.empty()) return {s.lut.cell_deg};
  for (double c : o.cells_deg) {
    if (!MultipathTable::valid_cell_deg(c)) {
      throw InputError("--cells: a cell size must lie in [0.1, 90] deg and divide 180, got " +
                       format_double(c));
    }
  }
  return o.cells_deg;
}

// The apply day's differential-phase error before and after compensation, overall and per
// satellite, and after a mean over blocks of `block` consecutive samples of a pass (the error
// budget's white-noise filtering).
class StudyObserver final : public EpochObserver {
 public:
  StudyObserver(int block, TimeNs sample_ns) : block_(block), dt_(sample_ns) {}

  void on_epoch(const EpochRecord& e) override {
    if (!e.has_gps) return;
    const GpsAttitudeSolution& sol = e.gps_solution;
    if (!sol.valid || sol.status != SolutionStatus::ok) return;
    for (int j = 0; j < e.gps_truth.count; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      if (!sol.fixed[jj]) continue;
      const auto& tr = e.gps_truth.observations[jj];
      const double error_before = (sol.corrected_phase_cycles[jj] - tr.geometric_cycles) * 360.0;
      const double error_after = error_before - sol.lut_correction_cycles[jj] * 360.0;
      before.add(tr.prn, error_before);
      after.add(tr.prn, error_after);
      Block& b = blocks_[static_cast<std::size_t>(tr.prn)];
      if (b.count > 0 && e.t_ns - b.last_ns != dt_) b = Block{};
      b.sum += error_after;
      b.last_ns = e.t_ns;
      if (++b.count == block_) {
        after_block_mean.add(b.sum / block_);
        b = Block{};
      }
    }
    if (sol.lut_iterations > 0) {
      bound.add(sol.lut_bound);
      iterations.add(sol.lut_iterations);
      iterated += sol.lut_iterated ? 1 : 0;
      below_one += sol.lut_bound < 1.0 ? 1 : 0;
      eigenvalue_above_one += std::abs(sol.lut_eigenvalue) >= 1.0 ? 1 : 0;
      ++epochs;
    }
  }

  PerPrnStatistics before, after;
  RunningStatistics after_block_mean, bound, iterations;
  std::int64_t iterated = 0, below_one = 0, eigenvalue_above_one = 0, epochs = 0;

 private:
  struct Block {
    int count = 0;
    double sum = 0.0;
    TimeNs last_ns = 0;
  };
  int block_;
  TimeNs dt_;
  std::array<Block, 33> blocks_{};
};

// The apply day's length: a day, or its first seconds (LutCommandOptions::apply_duration_s).
double day_length(const LutCommandOptions& o) {
  return o.apply_duration_s > 0.0 ? o.apply_duration_s : kDaySeconds;
}

// The overrides that make one apply day of the scenario: its start moved on by whole days,
// one day long, its own seed, and the table (if any) with its lookup.
std::vector<std::string> apply_day_overrides(const Scenario& base, int day,
                                             const std::string& table_path,
                                             const std::string& lookup, bool iterate,
                                             double day_s) {
  int week = base.gps.start_week;
  double tow = base.gps.start_tow_s + (day - 1) * kDaySeconds;
  while (tow >= 604800.0) {
    tow -= 604800.0;
    ++week;
  }
  std::vector<std::string> o = {
      "duration_s=" + format_double(day_s),
      "gps.start={week: " + std::to_string(week) + ", tow_s: " + format_double(tow) + "}",
      "seed=" + std::to_string(base.seed + static_cast<std::uint64_t>(day - 1))};
  if (base.gps.almanac.source.rfind("builtin", 0) == 0) {
    // The built-in constellation stays the survey's: the same orbits, days later.
    o.push_back("gps.constellation.week=" + std::to_string(base.gps.start_week));
    o.push_back("gps.constellation.toa_s=" + format_double(base.gps.start_tow_s));
  }
  if (!table_path.empty()) {
    const std::string absolute = std::filesystem::absolute(table_path).lexically_normal().string();
    o.push_back("receiver.software.lut.file=\"" + absolute + "\"");
    o.push_back("receiver.software.lut.lookup=" + lookup);
    o.push_back(std::string("receiver.software.lut.iterate=") + (iterate ? "true" : "false"));
  }
  return o;
}

std::filesystem::path folder_of(const LutCommandOptions& o, const Scenario& s,
                                const char* command) {
  return o.out_dir.empty() ? std::filesystem::path("results") / (s.name + "-lut-" + command)
                           : o.out_dir;
}

nlohmann::ordered_json table_json(const MultipathTable& t) {
  nlohmann::ordered_json j;
  j["cell_deg"] = t.cell_deg();
  j["filled_cells"] = t.filled_cells();
  long pairs = 0;
  j["mean_adjacent_difference_deg"] = t.mean_adjacent_difference_cycles(&pairs) * 360.0;
  j["adjacent_pairs"] = pairs;
  return j;
}

// Removes what a build or study wrote into `folder`: its tables and, of a study, its files and
// folders (the figures of gpsatt report too). Before a new one (a folder's tables replaced
// whole, none of another cell size left beside), and after one that failed or was interrupted.
void remove_tables_and_study(const std::filesystem::path& folder, bool study) {
  std::error_code ignored;
  std::vector<std::filesystem::path> old;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ignored)) {
    const std::string name = entry.path().filename().string();
    if (name.starts_with("lut_") && name.ends_with("deg.csv")) old.push_back(entry.path());
  }
  if (study)
    for (const char* name : {"summary.json", "study.md", "apply", "apply_none", "figures"})
      old.push_back(folder / name);
  for (const auto& p : old) std::filesystem::remove_all(p, ignored);
}

void write_tables(const BuiltTables& built, int min_samples, const std::filesystem::path& folder) {
  for (std::size_t k = 0; k < built.tables.size(); ++k) {
    write_file_atomically(folder, table_name(built.cells[k]),
                          format_table(built.tables[k], min_samples));
  }
}

std::string study_into(const LutCommandOptions& o, const LoadedScenario& base,
                       const std::vector<double>& cells, OutputFolder& folder);

}  // namespace

std::string lut_build(const LutCommandOptions& o) {
  const LoadedScenario base = load(o, {});
  require_survey_scenario(base.scenario, o.scenario_path);
  const std::vector<double> cells = cells_of(o, base.scenario);
  OutputFolder folder(folder_of(o, base.scenario, "build"), FolderKind::lut_build);
  const BuiltTables built = build_tables(o, base, cells);
  nlohmann::ordered_json j;
  j["schema"] = "gpsatt.lut_build.v1";
  j["scenario"] = base.scenario.name;
  j["seed"] = base.scenario.seed;
  if (o.from_runs.empty()) {
    j["survey_days"] = base.scenario.lut.survey_days;
  } else {
    j["survey_runs"] = o.from_runs.size();
  }
  j["passes"] = built.passes;
  j["samples"] = built.samples;
  j["dropped_samples"] = built.dropped;
  for (const MultipathTable& t : built.tables) j["tables"].push_back(table_json(t));
  try {
    remove_tables_and_study(folder.path(), false);
    write_tables(built, base.scenario.lut.min_samples, folder.path());
    write_file_atomically(folder.path(), "build.json", j.dump(2) + "\n");
  } catch (...) {
    remove_tables_and_study(folder.path(), false);
    throw;
  }
  folder.keep();
  std::ostringstream text;
  if (o.from_runs.empty()) {
    text << "survey: " << base.scenario.lut.survey_days << " days, ";
  } else {
    text << "survey: " << o.from_runs.size() << " recorded run(s), ";
  }
  text << built.passes << " passes, " << built.samples << " samples\n";
  for (std::size_t k = 0; k < cells.size(); ++k) {
    text << (folder.path() / table_name(cells[k])).string() << ": "
         << built.tables[k].filled_cells() << " cells, mean adjacent difference "
         << format_double(std::round(built.tables[k].mean_adjacent_difference_cycles() * 3600.0) /
                          10.0)
         << " deg\n";
  }
  return text.str();
}

std::string lut_apply(const LutCommandOptions& o, const std::string& table_path, int day) {
  const LoadedScenario base = load(o, {});
  require_table_scenario(base.scenario, o.scenario_path);
  const int d = day > 0 ? day : base.scenario.lut.apply_day;
  const LoadedScenario loaded =
      load(o, apply_day_overrides(
                  base.scenario, d, table_path,
                  base.scenario.gps.software.lut.lookup_at_known_attitude ? "known" : "estimate",
                  base.scenario.gps.software.lut.iterate, day_length(o)));
  const RunReport report = run_scenario(loaded, folder_of(o, base.scenario, "apply"));
  return format_run_table(report);
}

std::string lut_study(const LutCommandOptions& o) {
  const LoadedScenario base = load(o, {});
  require_survey_scenario(base.scenario, o.scenario_path);
  const Scenario& b = base.scenario;
  std::vector<double> cells = cells_of(o, b);
  if (o.cells_deg.empty()) {
    // c, 2c and 4c, as far as they make a grid.
    cells = {b.lut.cell_deg};
    for (double m : {2.0, 4.0}) {
      if (MultipathTable::valid_cell_deg(m * b.lut.cell_deg)) cells.push_back(m * b.lut.cell_deg);
    }
  }
  OutputFolder folder(folder_of(o, b, "study"), FolderKind::lut_study);
  remove_tables_and_study(folder.path(), true);  // an earlier study, replaced whole
  try {
    return study_into(o, base, cells, folder);
  } catch (...) {
    remove_tables_and_study(folder.path(), true);  // failed or interrupted: nothing half done
    throw;
  }
}

namespace {

std::string study_into(const LutCommandOptions& o, const LoadedScenario& base,
                       const std::vector<double>& cells, OutputFolder& folder) {
  const Scenario& b = base.scenario;
  const BuiltTables built = build_tables(o, base, cells);
  write_tables(built, b.lut.min_samples, folder.path());

  const int block =
      std::max(1, static_cast<int>(std::lround(b.lut.budget_average_s / b.sample_time_s())));
  const auto run_day = [&](const std::string& table, const std::string& lookup, bool iterate) {
    const LoadedScenario day =
        load(o, apply_day_overrides(b, b.lut.apply_day, table, lookup, iterate, day_length(o)));
    StudyObserver observer(block, day.scenario.sample_time_ns);
    run_closed_loop(day.scenario, day.scenario.run_index, observer);
    return observer;
  };
  const auto path_of = [&](double c) { return (folder.path() / table_name(c)).string(); };
  const StudyObserver none = run_day("", "estimate", false);
  std::vector<StudyObserver> known;
  for (double c : cells) known.push_back(run_day(path_of(c), "known", false));
  const StudyObserver estimate = run_day(path_of(cells[0]), "estimate", false);
  const StudyObserver iterated = run_day(path_of(cells[0]), "estimate", true);
  // Where the geometry is poorer (a higher mask), the bound can exceed 1: those epochs are
  // compensated in one pass; the exact eigenvalue shows whether iterating would have diverged.
  StudyObserver stress = [&] {
    std::vector<std::string> extra =
        apply_day_overrides(b, b.lut.apply_day, path_of(cells[0]), "estimate", true, day_length(o));
    extra.push_back("gps.antennas.elevation_mask_deg=" + format_double(b.lut.stress_mask_deg));
    const LoadedScenario day = load(o, extra);
    StudyObserver observer(block, day.scenario.sample_time_ns);
    run_closed_loop(day.scenario, day.scenario.run_index, observer);
    return observer;
  }();
  // The standard output folders of the apply day: without a table, and with the finest
  // table under the scenario's own lookup and iteration settings.
  const LutConfig& own = b.gps.software.lut;
  run_scenario(
      load(o, apply_day_overrides(b, b.lut.apply_day, "", "estimate", false, day_length(o))),
      folder.path() / "apply_none");
  run_scenario(load(o, apply_day_overrides(b, b.lut.apply_day, path_of(cells[0]),
                                           own.lookup_at_known_attitude ? "known" : "estimate",
                                           own.iterate, day_length(o))),
               folder.path() / "apply");

  if (none.before.all().count() == 0 || known[0].after.all().count() == 0) {
    throw std::runtime_error("the apply day has no valid solution to compare: nothing to study");
  }
  // One satellite for the grid study: the one observed longest on the apply day.
  int prn = 0;
  std::int64_t most = -1;
  for (int p = 1; p <= 32; ++p) {
    if (none.before.prn(p).count() > most) most = none.before.prn(p).count(), prn = p;
  }
  const StudyObserver& main = known[0];
  const double before = main.before.all().sigma();
  const double after = main.after.all().sigma();
  const double filtered = main.after_block_mean.sigma();
  const double attitude_term = std::sqrt(
      std::max(estimate.after.all().sigma() * estimate.after.all().sigma() - after * after, 0.0));
  const double adjacent = built.tables[0].mean_adjacent_difference_cycles() * 360.0;

  nlohmann::ordered_json j;
  j["schema"] = "gpsatt.lut_study.v1";
  j["scenario"] = b.name;
  j["seed"] = b.seed;
  j["survey_days"] = b.lut.survey_days;
  j["apply_day"] = b.lut.apply_day;
  j["metrics"]["phase"] = main.before.to_json("deg");
  j["metrics"]["phase_lut"] = main.after.to_json("deg");
  j["metrics"]["phase_lut_estimate"] = estimate.after.all().to_json("deg");
  j["metrics"]["phase_lut_iterated"] = iterated.after.all().to_json("deg");
  nlohmann::ordered_json grid;
  grid["prn"] = prn;
  for (std::size_t k = 0; k < cells.size(); ++k) {
    nlohmann::ordered_json row = table_json(built.tables[k]);
    row["sigma_deg"] = known[k].after.all().sigma();
    row["prn_sigma_deg"] = known[k].after.prn(prn).sigma();
    grid["tables"].push_back(row);
  }
  grid["none"] = {{"sigma_deg", none.before.all().sigma()},
                  {"prn_sigma_deg", none.before.prn(prn).sigma()}};
  j["grid"] = grid;
  j["budget_deg"] = {
      {"before", before},
      {"after", after},
      {"after_white_noise_filtering", filtered},
      {"white_noise_filter", "mean over " + std::to_string(block) + " samples of a pass"},
      {"initial_attitude_uncertainty", attitude_term},
      {"initial_attitude_uncertainty_paper_rule", 0.5 * adjacent},
      {"total", std::sqrt(filtered * filtered + attitude_term * attitude_term)}};
  j["iteration"] = {{"epochs", iterated.epochs},
                    {"epochs_bound_below_1", iterated.below_one},
                    {"epochs_iterated", iterated.iterated},
                    {"iterations_mean", iterated.iterations.mean()},
                    {"bound_mean", iterated.bound.mean()},
                    {"bound_max", iterated.bound.max_abs()},
                    {"sigma_one_pass_deg", estimate.after.all().sigma()},
                    {"sigma_iterated_deg", iterated.after.all().sigma()},
                    {"sigma_known_attitude_deg", after}};
  j["iteration_poor_geometry"] = {{"elevation_mask_deg", b.lut.stress_mask_deg},
                                  {"epochs", stress.epochs},
                                  {"epochs_bound_below_1", stress.below_one},
                                  {"epochs_eigenvalue_above_1", stress.eigenvalue_above_one},
                                  {"epochs_iterated", stress.iterated},
                                  {"bound_max", stress.bound.max_abs()},
                                  {"sigma_before_deg", stress.before.all().sigma()},
                                  {"sigma_after_deg", stress.after.all().sigma()}};
  write_file_atomically(folder.path(), "summary.json", j.dump(2) + "\n");

  const auto f = [](double x) {
    std::ostringstream s;
    s.precision(3);
    s << x;
    return s.str();
  };
  std::ostringstream md;
  md << "# Look-up-table study: " << b.name << "\n\n"
     << "Built from " << b.lut.survey_days << " days (" << built.passes << " passes, "
     << built.samples << " samples), applied on day " << b.lut.apply_day
     << ". Differential-phase error, 1σ, deg.\n\n"
     << "| | all satellites | PRN " << prn << " | mean adjacent-cell difference |\n"
     << "|---|---|---|---|\n";
  for (std::size_t k = 0; k < cells.size(); ++k) {
    md << "| " << format_double(cells[k]) << " × " << format_double(cells[k]) << " deg | "
       << f(known[k].after.all().sigma()) << " | " << f(known[k].after.prn(prn).sigma()) << " | "
       << f(built.tables[k].mean_adjacent_difference_cycles() * 360.0) << " |\n";
  }
  md << "| none | " << f(none.before.all().sigma()) << " | " << f(none.before.prn(prn).sigma())
     << " | |\n\n"
     << "Error budget (" << format_double(cells[0]) << " deg cells):\n\n"
     << "| item | deg |\n|---|---|\n"
     << "| 1 before compensation | " << f(before) << " |\n"
     << "| 2 after compensation (attitude known) | " << f(after) << " |\n"
     << "| 3 after white-noise filtering (mean of " << block << " samples) | " << f(filtered)
     << " |\n"
     << "| 4 from the initial-attitude uncertainty (one pass from the LS attitude) | "
     << f(attitude_term) << " (paper's rule, ½ × adjacent difference: " << f(0.5 * adjacent)
     << ") |\n"
     << "| 5 total (3 ⊕ 4) | " << f(std::sqrt(filtered * filtered + attitude_term * attitude_term))
     << " |\n\n"
     << "Iterated from the LS attitude: " << f(iterated.after.all().sigma()) << " deg (one pass "
     << f(estimate.after.all().sigma()) << ", attitude known " << f(after) << "); bound below 1 in "
     << iterated.below_one << " of " << iterated.epochs << " epochs, iterated in "
     << iterated.iterated << ", " << f(iterated.iterations.mean()) << " passes on average.\n"
     << "With the mask at " << format_double(b.lut.stress_mask_deg) << " deg (fewer satellites): "
     << "the bound is 1 or more in " << stress.epochs - stress.below_one << " of " << stress.epochs
     << " epochs (largest " << f(stress.bound.max_abs())
     << "), where one pass is made; |gᵀk| ≥ 1, where iterating would diverge, in "
     << stress.eigenvalue_above_one << "; error " << f(stress.before.all().sigma()) << " → "
     << f(stress.after.all().sigma()) << " deg.\n\n"
     << "Per satellite (" << format_double(cells[0]) << " deg cells, attitude known):\n\n"
     << "| PRN | before | after | samples |\n|---|---|---|---|\n";
  for (int p = 1; p <= 32; ++p) {
    const RunningStatistics& stats = main.before.prn(p);
    if (stats.count() == 0) continue;
    md << "| " << p << " | " << f(stats.sigma()) << " | " << f(main.after.prn(p).sigma()) << " | "
       << stats.count() << " |\n";
  }
  write_file_atomically(folder.path(), "study.md", md.str());
  folder.keep();
  return md.str();
}

}  // namespace

}  // namespace gpsatt
