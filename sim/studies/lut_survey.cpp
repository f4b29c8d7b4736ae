#include "sim/studies/lut_survey.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "estimators/lut_builder.hpp"
#include "sim/engine/closed_loop.hpp"
#include "sim/io/csv_table.hpp"
#include "sim/io/lut_file.hpp"
#include "sim/io/yaml_reader.hpp"

namespace gpsatt::lut {

LoadedScenario load(const LutCommandOptions& o, const std::vector<std::string>& extra) {
  std::vector<std::string> overrides = o.overrides;
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  return load_scenario_file(o.scenario_path, overrides);
}

void require_table_scenario(const Scenario& s, const std::string& path) {
  if (!s.gps.enabled) throw InputError(path + ": the look-up table needs a GPS chain (gps:)");
  if (s.gps.software.three_dimensional) {
    throw InputError(path + ": look-up-table compensation needs the single-axis solution");
  }
}

void require_survey_scenario(const Scenario& s, const std::string& path) {
  if (s.gps.enabled && !s.gps.software.attitude_known) {
    throw InputError(path +
                     ": the survey needs the attitude known to the software "
                     "(receiver.software.attitude_known: true, a fixed table)");
  }
  require_table_scenario(s, path);
}

namespace {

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

}  // namespace

BuiltTables build_tables(const LutCommandOptions& o, const LoadedScenario& base,
                         const std::vector<double>& cells) {
  const Scenario& b = base.scenario;
  // Surveyed here: lut.survey_days of the scenario; from recorded runs (--from), the scenario
  // as it is (recorded RINEX data is as long as its files).
  std::vector<std::string> overrides = {"seed=" + std::to_string(b.seed),
                                        "output.observations=false"};
  if (o.from_runs.empty())
    overrides.push_back("duration_s=" + format_double(b.lut.survey_days * kDaySeconds));
  const LoadedScenario survey = load(o, overrides);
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

}  // namespace gpsatt::lut
