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

namespace gpsatt {
namespace {

constexpr double kDaySeconds = 86400.0;

LoadedScenario load(const LutCommandOptions& o, const std::vector<std::string>& extra) {
  std::vector<std::string> overrides = o.overrides;
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  return load_scenario_file(o.scenario_path, overrides);
}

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

void require_survey_scenario(const Scenario& s, const std::string& path) {
  if (!s.gps.enabled) throw InputError(path + ": the look-up table needs a GPS chain (gps:)");
  if (!s.gps.software.attitude_known) {
    throw InputError(path +
                     ": the survey needs the attitude known to the software "
                     "(receiver.software.attitude_known: true, a fixed table)");
  }
  if (s.gps.software.three_dimensional) {
    throw InputError(path + ": look-up-table compensation needs the single-axis solution");
  }
}

// Cuts each satellite's survey samples into passes for the builder: a pass ends where the
// satellite's pass number changes, a sample is missing (the next is not one interval later),
// or at the end.
class PassSplitter {
 public:
  PassSplitter(LutBuilder& builder, double interval_s) : builder_(builder), dt_(interval_s) {}

  void add(int prn, std::uint32_t pass, double t_s, double azimuth_rad, double elevation_rad,
           double residual_cycles) {
    Pass& p = passes_[static_cast<std::size_t>(prn)];
    if (!p.residual.empty() && (pass != p.pass || std::abs(t_s - p.last_t_s - dt_) > 1e-6)) {
      flush(p);
    }
    p.pass = pass;
    p.last_t_s = t_s;
    p.azimuth.push_back(azimuth_rad);
    p.elevation.push_back(elevation_rad);
    p.residual.push_back(residual_cycles);
  }
  // The satellite's pass ends here (it was not seen this epoch).
  void end(int prn) { flush(passes_[static_cast<std::size_t>(prn)]); }
  void finish() {
    for (Pass& p : passes_) flush(p);
  }

 private:
  struct Pass {
    std::uint32_t pass = 0;
    double last_t_s = 0.0;
    std::vector<double> azimuth, elevation, residual;
  };
  void flush(Pass& p) {
    if (p.residual.empty()) return;
    builder_.add_pass(p.azimuth, p.elevation, p.residual);
    p.azimuth.clear();
    p.elevation.clear();
    p.residual.clear();
  }
  LutBuilder& builder_;
  double dt_;
  std::array<Pass, 33> passes_{};
};

// The simulated survey: each epoch's fixed satellites, their residuals against the known
// attitude, into passes.
class SurveyCollector final : public EpochObserver {
 public:
  explicit SurveyCollector(PassSplitter& passes) : passes_(passes) {}

  void on_epoch(const EpochRecord& e) override {
    if (!e.has_gps) return;
    const GpsAttitudeSolution& sol = e.gps_solution;
    std::array<bool, 33> seen{};
    if (sol.valid && sol.status == SolutionStatus::ok) {
      for (int j = 0; j < e.measurements.gps.count; ++j) {
        const auto jj = static_cast<std::size_t>(j);
        if (!sol.fixed[jj]) continue;
        const GpsObservation& o = e.measurements.gps.observations[jj];
        passes_.add(o.prn, o.pass, to_seconds(e.t_ns), sol.antenna_azimuth_rad[jj],
                    sol.antenna_elevation_rad[jj], sol.reference_residual_cycles[jj]);
        seen[static_cast<std::size_t>(o.prn)] = true;
      }
    }
    for (int prn = 1; prn <= 32; ++prn) {
      if (!seen[static_cast<std::size_t>(prn)]) passes_.end(prn);
    }
  }

 private:
  PassSplitter& passes_;
};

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

struct BuiltTables {
  std::vector<double> cells;
  std::vector<MultipathTable> tables;
  long samples = 0, passes = 0, dropped = 0;
};

// A recorded survey: a run folder's observations.csv, read as a stream, with the run's own
// resolved scenario.yaml for what the rows mean (it must have been made with the attitude
// known; its sample time must be the build's, its self-survey span is left out). Each
// satellite's rows at consecutive epochs make a pass; rows without the antenna-frame columns
// (not fixed) are skipped. Anything else malformed is an error at its line.
void add_recorded_run(LutBuilder& builder, const std::filesystem::path& run, double interval_s) {
  const std::filesystem::path file = run / "observations.csv";
  const std::filesystem::path resolved = run / "scenario.yaml";
  if (!std::filesystem::exists(resolved)) {
    throw InputError(resolved.string() + ": missing (a run folder written by gpsatt run)");
  }
  const Scenario recorded = load_scenario_file(resolved.string()).scenario;
  if (!recorded.gps.enabled || !recorded.gps.software.attitude_known) {
    throw InputError(resolved.string() +
                     ": the run was not made with the attitude known "
                     "(receiver.software.attitude_known: true): its residuals are not a survey's");
  }
  if (std::abs(recorded.sample_time_s() - interval_s) > 1e-12) {
    throw InputError(resolved.string() + ": sample time " +
                     format_double(recorded.sample_time_s()) + " s, not the build scenario's " +
                     format_double(interval_s) + " s");
  }
  CsvReader csv(file);
  const std::size_t c_t = csv.column("t_s"), c_prn = csv.column("prn"),
                    c_az = csv.column("antenna_azimuth_deg"),
                    c_el = csv.column("antenna_elevation_deg"),
                    c_r = csv.column("reference_residual_deg");
  const double skip_s = recorded.gps.software.line_bias_mode == LineBiasMode::self_survey
                            ? recorded.gps.software.survey_duration_s
                            : 0.0;
  PassSplitter passes(builder, interval_s);
  std::array<double, 33> last_t{};
  last_t.fill(-1e300);
  constexpr double deg = 3.14159265358979323846 / 180.0;
  while (csv.next()) {
    const auto bad = [&](const std::string& what) {
      throw InputError(file.string() + ":" + std::to_string(csv.line()) + ": " + what);
    };
    const std::vector<std::string>& f = csv.fields();
    double t = 0.0, prn_value = 0.0, az = 0.0, el = 0.0, r = 0.0;
    if (!parse_finite_double(f[c_t], t)) bad("t_s is not a number");
    if (!parse_finite_double(f[c_prn], prn_value) || prn_value != std::floor(prn_value) ||
        prn_value < 1.0 || prn_value > 32.0) {
      bad("prn must be a whole number from 1 to 32, got '" + f[c_prn] + "'");
    }
    const int prn = static_cast<int>(prn_value);
    if (t <= last_t[static_cast<std::size_t>(prn)])
      bad("time does not increase for PRN " + f[c_prn]);
    last_t[static_cast<std::size_t>(prn)] = t;
    if (f[c_az].empty() && f[c_el].empty() && f[c_r].empty()) continue;  // not fixed
    if (!parse_finite_double(f[c_az], az) || !parse_finite_double(f[c_el], el) ||
        !parse_finite_double(f[c_r], r) || az < -360.0 || az > 360.0 || el < -90.0 || el > 90.0) {
      bad("antenna_azimuth_deg, antenna_elevation_deg and reference_residual_deg must be "
          "numbers (azimuth within ±360, elevation within ±90)");
    }
    if (t < skip_s) continue;
    passes.add(prn, 0, t, az * deg, el * deg, r / 360.0);
  }
  passes.finish();
}

BuiltTables build_tables(const LutCommandOptions& o, const LoadedScenario& base,
                         const std::vector<double>& cells) {
  const Scenario& b = base.scenario;
  const LoadedScenario survey =
      load(o, {"duration_s=" + format_double(b.lut.survey_days * kDaySeconds),
               "seed=" + std::to_string(b.seed), "output.observations=false"});
  require_survey_scenario(survey.scenario, o.scenario_path);
  LutBuilder builder(survey.scenario.lut.fir, survey.scenario.sample_time_s());
  if (o.from_runs.empty()) {
    PassSplitter passes(builder, survey.scenario.sample_time_s());
    SurveyCollector collector(passes);
    run_closed_loop(survey.scenario, survey.scenario.run_index, collector);
    passes.finish();
  } else {
    for (const auto& run : o.from_runs) {
      add_recorded_run(builder, run, survey.scenario.sample_time_s());
    }
  }
  if (builder.samples().empty()) {
    throw InputError(std::string("the survey left no samples: no pass reached the FIR's ") +
                     std::to_string(survey.scenario.lut.fir.order + 1) + " epochs");
  }
  BuiltTables out;
  out.cells = cells;
  out.samples = static_cast<long>(builder.samples().size());
  out.passes = builder.passes();
  out.dropped = builder.dropped_samples();
  const FirConfig& fir = survey.scenario.lut.fir;
  for (double c : cells) {
    MultipathTable t = builder.build(c, survey.scenario.lut.min_samples);
    std::string source;
    if (o.from_runs.empty()) {
      source = "scenario " + survey.scenario.name + " (" + o.scenario_path + "), seed " +
               std::to_string(survey.scenario.seed) + ", survey " +
               std::to_string(survey.scenario.lut.survey_days) + " days at the known attitude " +
               format_double(survey.scenario.gps.software.survey_theta_rad * 180.0 /
                             3.14159265358979323846) +
               " deg";
    } else {
      source = "recorded survey runs:";
      for (const auto& run : o.from_runs) {
        source.push_back(' ');  // (appending: " " + s trips g++ 12's false -Wrestrict)
        source.append(run.string());
      }
    }
    t.provenance = {source,
                    "residual against the known attitude, zero-phase FIR low-pass: cut-off " +
                        format_double(fir.cutoff_hz) + " Hz, order " + std::to_string(fir.order) +
                        ", " + to_string(fir.window) + " window; " + std::to_string(out.passes) +
                        " passes, " + std::to_string(out.samples) + " samples (" +
                        std::to_string(out.dropped) + " dropped at pass ends)"};
    out.tables.push_back(std::move(t));
  }
  return out;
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

void write_tables(const BuiltTables& built, int min_samples, const std::filesystem::path& folder) {
  for (std::size_t k = 0; k < built.tables.size(); ++k) {
    write_file_atomically(folder, table_name(built.cells[k]),
                          format_table(built.tables[k], min_samples));
  }
}

}  // namespace

std::string lut_build(const LutCommandOptions& o) {
  const LoadedScenario base = load(o, {});
  require_survey_scenario(base.scenario, o.scenario_path);
  const std::vector<double> cells = cells_of(o, base.scenario);
  OutputFolder folder(folder_of(o, base.scenario, "build"));
  const BuiltTables built = build_tables(o, base, cells);
  write_tables(built, base.scenario.lut.min_samples, folder.path());
  nlohmann::ordered_json j;
  j["schema"] = "gpsatt.lut_build.v1";
  j["scenario"] = base.scenario.name;
  j["seed"] = base.scenario.seed;
  j["survey_days"] = base.scenario.lut.survey_days;
  j["passes"] = built.passes;
  j["samples"] = built.samples;
  j["dropped_samples"] = built.dropped;
  for (const MultipathTable& t : built.tables) j["tables"].push_back(table_json(t));
  write_file_atomically(folder.path(), "build.json", j.dump(2) + "\n");
  folder.keep();
  std::ostringstream text;
  text << "survey: " << base.scenario.lut.survey_days << " days, " << built.passes << " passes, "
       << built.samples << " samples\n";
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
  OutputFolder folder(folder_of(o, b, "study"));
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

}  // namespace gpsatt
