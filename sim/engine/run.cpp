#include "sim/engine/run.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>

#include "sim/engine/closed_loop.hpp"
#include "sim/engine/filter_scores.hpp"
#include "sim/engine/run_csv.hpp"
#include "sim/engine/run_rinex.hpp"
#include "sim/engine/run_statistics.hpp"
#include "sim/io/output_files.hpp"
#include "sim/io/statistics.hpp"

namespace gpsatt {
namespace {

// Streams timeseries.csv (and observations.csv) and accumulates the statistics of summary.json.
class RunRecorder final : public EpochObserver {
 public:
  RunRecorder(const Scenario& scenario, std::optional<OutputFile>& timeseries,
              std::optional<OutputFile>& observations, RinexWriter* rinex = nullptr)
      : statistics(scenario), csv_(scenario, timeseries, observations), rinex_(rinex) {}
  void on_epoch(const EpochRecord& e) override {
    csv_.on_epoch(e);
    if (rinex_ != nullptr) rinex_->on_epoch(e);
    statistics.on_epoch(e);
  }

  // The CSV rows all written (the files still to be finished).
  void finish() { csv_.finish(); }

  RunStatistics statistics;

 private:
  RunCsvWriter csv_;
  RinexWriter* rinex_;
};

// The SNR technique's block of summary.json: the share of the used observations in each region,
// the multipath before and after overall and by region, and the fitted k against the geometry.
nlohmann::ordered_json snr_summary(const SnrConfig& config, const RunStatistics& r) {
  nlohmann::ordered_json j;
  j["scaling"] = config.scaling == SnrScaling::fixed ? "fixed" : "automatic";
  j["derivative"] = config.derivative == SnrDerivative::kalman ? "kalman" : "window";
  const double total = static_cast<double>(r.multipath_deg.all().count());
  const auto reduction = [](const RunningStatistics& before, const RunningStatistics& after) {
    return before.rms() > 0.0 ? 100.0 * (1.0 - after.rms() / before.rms()) : 0.0;
  };
  j["observations"] = r.multipath_deg.all().count();
  j["corrected_observations"] = r.snr_corrected_observations;
  j["reduction_percent"] = reduction(r.multipath_deg.all(), r.multipath_snr_deg.all());
  for (const SnrRegion region : {SnrRegion::none, SnrRegion::r1, SnrRegion::r2, SnrRegion::r3}) {
    const auto k = static_cast<std::size_t>(region);
    nlohmann::ordered_json m;
    m["share"] =
        total > 0.0 ? static_cast<double>(r.multipath_by_region_deg[k].count()) / total : 0.0;
    m["multipath_before"] = r.multipath_by_region_deg[k].to_json("deg");
    m["multipath_after"] = r.multipath_snr_by_region_deg[k].to_json("deg");
    m["reduction_percent"] =
        reduction(r.multipath_by_region_deg[k], r.multipath_snr_by_region_deg[k]);
    j["regions"][to_string(region)] = m;
  }
  if (config.method == SnrMethod::reflector_model) {
    // The reflector model's fits (each: when, its samples, the reflectors kept, the share of
    // the de-trended C/N0 explained in training and held out, published or not, searched for one
    // more or not; or a check that kept the model, with its new samples and their share) and,
    // per PRN, the share of its used observations a published model covered and its gate
    // abstained on.
    nlohmann::ordered_json m;
    m["method"] = "reflector_model";
    nlohmann::ordered_json fits = nlohmann::ordered_json::array();
    for (const ReflectorFitReport& f : r.reflector_fits) {
      fits.push_back({{"t_s", f.t_s},
                      {"samples", f.samples},
                      {"reflectors", f.reflectors},
                      {"training_explained", f.training_explained},
                      {"validation_explained", f.validation_explained},
                      {"published", f.published},
                      {"confirmed", f.confirmed},
                      {"searched", f.searched}});
      nlohmann::ordered_json model = nlohmann::ordered_json::array();
      for (int i = 0; i < f.model_reflectors; ++i) {
        const Reflector& x = f.model[static_cast<std::size_t>(i)];
        model.push_back({{"kind", to_string(x.kind)},
                         {x.kind == Reflector::Kind::point ? "position_m" : "image_m",
                          {x.vector.x(), x.vector.y(), x.vector.z()}},
                         {"coefficient", std::abs(x.coefficient)},
                         {"phase_deg", std::arg(x.coefficient) * 180.0 / std::numbers::pi}});
      }
      fits.back()["model"] = model;
    }
    m["fits"] = fits;
    std::int64_t used = 0, modelled = 0, abstained = 0;
    nlohmann::ordered_json per_prn = nlohmann::ordered_json::object();
    for (std::size_t prn = 0; prn < r.reflector_gates.size(); ++prn) {
      const auto& g = r.reflector_gates[prn];
      if (g.used == 0) continue;
      used += g.used;
      modelled += g.modelled;
      abstained += g.abstained;
      const auto share = [&](std::int64_t x) {
        return static_cast<double>(x) / static_cast<double>(g.used);
      };
      per_prn[std::to_string(prn)] = {{"modelled_share", share(g.modelled)},
                                      {"abstained_share", share(g.abstained)},
                                      {"corrected_share", share(g.modelled - g.abstained)}};
    }
    const double u = static_cast<double>(std::max<std::int64_t>(used, 1));
    m["modelled_share"] = static_cast<double>(modelled) / u;
    m["abstained_share"] = static_cast<double>(abstained) / u;
    m["per_prn"] = per_prn;
    // The short pass: the first 10 min of each pass that rose after the first published fit.
    nlohmann::ordered_json rise;
    rise["observations"] = r.rise_multipath_deg.count();
    rise["multipath_before"] = r.rise_multipath_deg.to_json("deg");
    rise["multipath_after"] = r.rise_multipath_snr_deg.to_json("deg");
    rise["reduction_percent"] = reduction(r.rise_multipath_deg, r.rise_multipath_snr_deg);
    m["first_10_min_after_rise"] = rise;
    j["reflector_model"] = m;
    return j;
  }
  if (config.scaling == SnrScaling::automatic) {
    nlohmann::ordered_json k;
    // Per R1 observation, the fitted k over the geometry's −A ω_mp at that epoch: its median and
    // quartiles (to 2.3 %, the histogram's step), the share within 10 % and of the wrong sign.
    const auto samples = static_cast<double>(std::max<std::int64_t>(r.snr_k_ratio_samples, 1));
    k["samples"] = r.snr_k_ratio_samples;
    k["median_ratio"] = r.ratio_quantile(0.5);
    k["quartile_ratios"] = {r.ratio_quantile(0.25), r.ratio_quantile(0.75)};
    k["share_within_10_percent"] = static_cast<double>(r.snr_k_within_10_percent) / samples;
    k["share_wrong_sign"] = static_cast<double>(r.snr_k_wrong_sign) / samples;
    j["k_fit_over_geometry_r1"] = k;
  }
  return j;
}

}  // namespace

std::filesystem::path default_output_folder(const Scenario& scenario) {
  return std::filesystem::path("results") / scenario.name;
}

namespace {

// A run whose files would take more than output.max_size_gb is refused before it starts.
void refuse_runaway_output(const Scenario& s) {
  const CsvSizeEstimate size = RunCsvWriter::estimate(s);
  const double rinex = RinexWriter::estimate_bytes(s);
  const double total = size.timeseries_bytes + size.observations_bytes + rinex;
  if (total <= s.output.max_size_gb * 1e9) return;
  char text[480];
  std::string rinex_part;
  if (rinex > 0.0) {
    char part[64];
    std::snprintf(part, sizeof part, ", rinex/ %.3g GB", rinex / 1e9);
    rinex_part = part;
  }
  std::snprintf(text, sizeof text,
                "error: the run would write about %.3g GB (timeseries.csv %.3g GB, "
                "observations.csv %.3g GB%s), more than output.max_size_gb = %s: raise it, write "
                "every n-th epoch (output.timeseries_every), or turn a file off "
                "(output.timeseries, output.observations, output.rinex: false)",
                total / 1e9, size.timeseries_bytes / 1e9, size.observations_bytes / 1e9,
                rinex_part.c_str(), format_double(s.output.max_size_gb).c_str());
  throw InputError(s.name + ": " + text);
}

// Recorded data: the files, what the source made of them, the angle the metrics are taken
// against, and the mean heading of the LS solution and of each filter (0 to 360 deg).
nlohmann::ordered_json recorded_summary(const Scenario& s, const LoopResult& loop,
                                        const RunStatistics& recorder) {
  const RecordedGpsData& d = *s.gps.recorded;
  const RecordedGpsCounts& c = loop.recorded;
  nlohmann::ordered_json r;
  r["base"] = d.params.base_path;
  r["rover"] = d.params.rover_path;
  r["nav"] = d.params.nav_path;
  r["codes"] = {{"phase", d.params.codes.phase},
                {"pseudorange", d.params.codes.pseudorange},
                {"snr", d.has_snr ? d.params.codes.snr : ""}};
  r["clocks"] = d.params.separate_clocks ? "separate" : "shared";
  r["start"] = {{"week", d.start_week}, {"tow_s", d.start_tow_s}};
  r["common_epochs"] = d.common.size();
  r["epochs_replayed"] = c.epochs;
  r["epochs_missing"] = c.missing_epochs;
  r["observations"] = c.observations;
  r["skipped"] = {{"below_mask", c.below_mask},
                  {"without_ephemeris", c.without_ephemeris},
                  {"without_phase", c.without_phase},
                  {"over_channels", c.over_channels}};
  r["lli_restarts"] = c.lli_restarts;
  r["power_failure_restarts"] = c.power_failures;
  r["skipped"]["without_snr"] = c.without_snr;
  r["epochs_without_clock_alignment"] = c.without_clock_difference;
  r["max_clock_difference_s"] = c.max_clock_difference_s;
  const bool valid = std::isfinite(loop.judged_against_rad);
  r["judged_against"] = s.gps.has_reference_heading ? "reference_heading"
                        : valid                     ? "first_valid_solution (sigma: about the mean)"
                                                    : "none (no valid solution)";
  const auto heading_deg = [](double rad) {
    const double deg = std::fmod(rad * 180.0 / std::numbers::pi, 360.0);
    return deg < 0.0 ? deg + 360.0 : deg;
  };
  if (valid) {
    r["judged_against_deg"] = heading_deg(loop.judged_against_rad);
    const auto mean_of = [&](const RunningStatistics& error_deg) {
      return error_deg.count() > 0 ? heading_deg(loop.judged_against_rad +
                                                 error_deg.mean() * std::numbers::pi / 180.0)
                                   : std::numeric_limits<double>::quiet_NaN();
    };
    // Only what has samples (a filter that never had a measurement after the metrics' start
    // is left out, not written as NaN).
    if (recorder.raw_error_deg.count() > 0) {
      r["mean_heading_deg"]["raw"] = mean_of(recorder.raw_error_deg);
      r["heading_sigma_deg"]["raw"] = recorder.raw_error_deg.sigma();
    }
    r["residual_rms_deg"] = recorder.residual_rms_deg.mean();  // the LS's, after compensation
    if (s.gps.software.snr.enabled)
      r["snr_corrected_observations"] = recorder.snr_corrected_observations;
    if (recorder.baseline_length_m.count() > 0) {
      // b = r₁ − r₂ in ENU (the record's convention): base − rover.
      r["baseline_length_m"] = recorder.baseline_length_m.to_json("m");
      r["baseline_base_minus_rover_enu_m"] = {recorder.baseline_m[0].mean(),
                                              recorder.baseline_m[1].mean(),
                                              recorder.baseline_m[2].mean()};
    }
    for (std::size_t i = 0; i < s.estimators.size(); ++i) {
      const RunningStatistics& e = recorder.filter_scores[i].error_deg;
      if (e.count() == 0) continue;
      r["mean_heading_deg"][s.estimators[i].name] = mean_of(e);
      r["heading_sigma_deg"][s.estimators[i].name] = e.sigma();
    }
  }
  return r;
}

// The summary of the output contract, from the finished loop and its recorder.
nlohmann::ordered_json make_summary(const Scenario& s, const LoopResult& loop,
                                    const RunStatistics& recorder) {
  nlohmann::ordered_json summary;
  summary["schema"] = kSummarySchema;
  summary["gpsatt_version"] = GPSATT_VERSION;
  summary["scenario"] = s.name;
  summary["seed"] = s.seed;
  summary["run_index"] = s.run_index;
  summary["duration_s"] = s.duration_s();
  summary["sample_time_s"] = s.sample_time_s();
  summary["epochs"] = loop.epochs;
  summary["metrics_skip_initial_s"] = s.metrics_skip_initial_s;
  summary["integrator"] = {{"method", name_of(kIntegratorMethodNames, s.integrator.method)},
                           {"steps", loop.integrator.steps},
                           {"rhs_evaluations", loop.integrator.rhs_evaluations}};
  // Recorded data has no truth: what only a truth can judge is left out.
  const bool recorded = s.gps.recorded != nullptr;
  if (!recorded) summary["metrics"]["feedback"] = recorder.feedback_error_deg.to_json("deg");
  if (s.raw_attitude.source == RawAttitudeConfig::Source::statistical) {
    summary["metrics"]["raw"] = recorder.raw_error_deg.to_json("deg");
  }
  for (std::size_t i = 0; i < s.estimators.size(); ++i) {
    const FilterScores::Score& score = recorder.filter_scores[i];
    nlohmann::ordered_json m = score.error_deg.to_json("deg");
    m["type"] = to_string(s.estimators[i].type);
    m["nis_mean"] = score.nis.mean();
    m["innovation_log_likelihood"] = score.log_likelihood;
    m["rejected_measurements"] = score.rejected;
    if (s.estimators[i].paper_sigma_deg > 0.0)
      m["paper_sigma_deg"] = s.estimators[i].paper_sigma_deg;
    summary["metrics"][s.estimators[i].name] = m;
  }
  if (s.gps.enabled) {
    summary["metrics"]["raw"] = recorder.raw_error_deg.to_json("deg");
    if (!recorded) {
      summary["metrics"]["phase"] = recorder.phase_error_deg.to_json("deg");
      summary["metrics"]["multipath_phase"] = recorder.multipath_deg.to_json("deg");
    }
    if (s.gps.software.snr.enabled) {
      summary["metrics"]["multipath_phase_snr"] = recorder.multipath_snr_deg.to_json("deg");
      summary["snr"] = snr_summary(s.gps.software.snr, recorder);
    }
    if (s.gps.software.lut.table) {
      summary["metrics"]["phase_lut"] = recorder.phase_lut_error_deg.to_json("deg");
      nlohmann::ordered_json lut;
      lut["cell_deg"] = s.gps.software.lut.table->cell_deg();
      lut["filled_cells"] = s.gps.software.lut.table->filled_cells();
      lut["mean_adjacent_difference_deg"] =
          s.gps.software.lut.table->mean_adjacent_difference_cycles() * 360.0;
      lut["epochs"] = recorder.lut_epochs;
      lut["corrected_observations"] = recorder.lut_corrected_observations;
      lut["epochs_bound_below_1"] = recorder.lut_bound_below_one;
      lut["epochs_iterated"] = recorder.lut_iterated_epochs;
      lut["iterations_mean"] = recorder.lut_iterations.mean();
      lut["bound_mean"] = recorder.lut_bound.mean();
      lut["bound_max"] = recorder.lut_bound.max_abs();
      lut["eigenvalue_max_abs"] = recorder.lut_eigenvalue.max_abs();
      summary["lut"] = lut;
    }
    nlohmann::ordered_json gps;
    gps["constellation"] =
        s.gps.recorded ? "rinex: " + s.gps.recorded->params.nav_path : s.gps.almanac.source;
    gps["satellites_in_almanac"] = s.gps.almanac.satellites.size();
    gps["epochs"] = recorder.gps_epochs;
    gps["valid_epochs"] = recorder.valid_epochs;
    gps["availability"] = recorder.gps_epochs > 0 ? static_cast<double>(recorder.valid_epochs) /
                                                        static_cast<double>(recorder.gps_epochs)
                                                  : 0.0;
    for (std::size_t k = 0; k < recorder.status_counts.size(); ++k) {
      gps["status_epochs"][to_string(static_cast<SolutionStatus>(k))] = recorder.status_counts[k];
    }
    gps["tracked_mean"] = recorder.tracked.mean();
    gps["used_mean"] = recorder.used.mean();
    gps["adop_mean"] = recorder.adop.mean();
    gps["adop_max"] = recorder.adop.max_abs();
    gps["cold_searches"] = recorder.cold_searches;
    gps["fixed_observations"] = recorder.fixed_observations;
    if (!recorded) {
      gps["wrong_fixes"] = recorder.wrong_fixes;
      gps["epochs_with_5_or_more"] = recorder.epochs_with_five;
    }
    if (!recorded)
      gps["ambiguity_success_rate_5_or_more"] =
          recorder.epochs_with_five > 0 ? static_cast<double>(recorder.epochs_with_five_correct) /
                                              static_cast<double>(recorder.epochs_with_five)
                                        : 0.0;
    summary["gps"] = gps;
    if (s.gps.recorded) summary["recorded"] = recorded_summary(s, loop, recorder);
    if (!recorded) {
      summary["truth"]["phase_noise"] = recorder.truth_phase_noise_deg.to_json("deg");
      summary["truth"]["phase_multipath"] = recorder.truth_phase_multipath_deg.to_json("deg");
    }
  }
  if (recorded) return summary;
  summary["truth"]["pointing_error"] = recorder.pointing_error_deg.to_json("deg");
  summary["truth"]["theta"] = recorder.truth_theta_deg.to_json("deg");
  summary["truth"]["omega"] = recorder.truth_omega_dps.to_json("dps");
  summary["truth"]["control_torque"] = recorder.control_torque_nm.to_json("nm");
  return summary;
}

}  // namespace

nlohmann::ordered_json run_summary(const LoadedScenario& loaded) {
  std::optional<OutputFile> none;
  // No files here: the undifferenced observables are not computed (they change nothing else).
  Scenario scenario = loaded.scenario;
  scenario.output.rinex = false;
  RunRecorder recorder(scenario, none, none);
  const LoopResult loop = run_closed_loop(scenario, scenario.run_index, recorder);
  return make_summary(scenario, loop, recorder.statistics);
}

RunReport run_scenario(const LoadedScenario& loaded, const std::filesystem::path& folder) {
  const Scenario& s = loaded.scenario;
  refuse_runaway_output(s);
  OutputFolder output(folder, FolderKind::run);

  std::optional<OutputFile> timeseries;
  if (s.output.timeseries) timeseries.emplace(folder, "timeseries.csv");
  std::optional<OutputFile> observations;
  if (s.gps.enabled && s.output.observations) observations.emplace(folder, "observations.csv");
  // rinex/ is made now and removed with its files if the run fails.
  std::optional<OutputFolder> rinex_folder;
  std::optional<RinexWriter> rinex;
  if (s.gps.enabled && s.output.rinex) {
    rinex_folder.emplace(folder / "rinex");
    rinex.emplace(s, folder / "rinex");
  }
  RunRecorder recorder(s, timeseries, observations, rinex ? &*rinex : nullptr);

  const auto start = std::chrono::steady_clock::now();
  const LoopResult loop = run_closed_loop(s, s.run_index, recorder);
  recorder.finish();
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const nlohmann::ordered_json summary = make_summary(s, loop, recorder.statistics);

  // Only now, the run complete and every file written, do the files take their names; the
  // summary last. Files of an earlier run that this one does not write are removed, and what
  // was derived from its data (identify's, report's).
  OutputFile summary_file(folder, "summary.json");
  summary_file.write(summary.dump(2) + "\n");
  OutputFile scenario_file(folder, "scenario.yaml");
  scenario_file.write(resolved_scenario_text(loaded.resolved));
  for (OutputFile* f : {&scenario_file, &summary_file}) f->finish();
  if (timeseries) timeseries->finish();
  if (observations) observations->finish();
  if (rinex) rinex->finish();
  if (!rinex) {
    // An earlier run's RINEX files, and their folder if nothing else is in it (a user's own
    // files there are left alone).
    std::error_code ignored;
    for (const char* name : {"base.obs", "rover.obs", "nav.rnx"})
      std::filesystem::remove(folder / "rinex" / name, ignored);
    std::filesystem::remove(folder / "rinex", ignored);  // only if empty
  }
  for (const char* stale : {"timeseries.csv", "observations.csv"}) {
    const bool written = (std::string(stale) == "timeseries.csv" && timeseries) ||
                         (std::string(stale) == "observations.csv" && observations);
    std::error_code ignored;
    if (!written) std::filesystem::remove(folder / stale, ignored);
  }
  for (const char* derived : {"identified.yaml", "psd.csv", "figures"}) {
    std::error_code ignored;
    std::filesystem::remove_all(folder / derived, ignored);
  }
  if (timeseries) timeseries->publish();
  if (observations) observations->publish();
  if (rinex) {
    rinex->publish();
    rinex_folder->keep();
  }
  scenario_file.publish();
  summary_file.publish();
  output.keep();
  std::vector<std::string> files = {"scenario.yaml", "summary.json"};
  if (s.output.timeseries) files.emplace_back("timeseries.csv");
  if (observations) files.emplace_back("observations.csv");
  if (rinex) files.emplace_back("rinex/");
  return {folder, summary, wall_s, files};
}

namespace {

// Recorded data: the headings (no truth to print), then the GPS line and the files.
std::string format_recorded_table(const RunReport& report) {
  const auto& j = report.summary;
  const auto& r = j["recorded"];
  std::ostringstream out;
  char line[256];
  std::snprintf(line, sizeof line,
                "gpsatt %s: scenario '%s', recorded RINEX (clocks %s), %g s at %g s, %lld epochs "
                "replayed\n",
                GPSATT_VERSION, j["scenario"].get<std::string>().c_str(),
                r["clocks"].get<std::string>().c_str(), j["duration_s"].get<double>(),
                j["sample_time_s"].get<double>(),
                static_cast<long long>(r["epochs_replayed"].get<std::int64_t>()));
  out << line;
  if (r.contains("mean_heading_deg")) {
    std::snprintf(line, sizeof line, "  %-22s %14s %12s   (judged against: %s)\n", "heading (deg)",
                  "mean", "sigma", r["judged_against"].get<std::string>().c_str());
    out << line;
    for (const auto& [name, mean] : r["mean_heading_deg"].items()) {
      std::snprintf(line, sizeof line, "  %-22s %14.4f %12.4f\n",
                    name == "raw" ? "raw LS" : name.c_str(), mean.get<double>(),
                    r["heading_sigma_deg"][name].get<double>());
      out << line;
    }
    if (r.contains("baseline_length_m")) {
      std::snprintf(line, sizeof line, "  %-22s %14.5f %12.5f  m\n", "baseline length",
                    r["baseline_length_m"]["mean_m"].get<double>(),
                    r["baseline_length_m"]["sigma_m"].get<double>());
      out << line;
    }
  } else {
    out << "  no valid solution\n";
  }
  return out.str();
}

}  // namespace

std::string format_run_table(const RunReport& report) {
  const auto& j = report.summary;
  std::ostringstream out;
  char line[256];
  const bool recorded = j.contains("recorded");
  if (recorded) {
    out << format_recorded_table(report);
  } else {
    std::snprintf(line, sizeof line, "gpsatt %s: scenario '%s', seed %llu, %g s at %g s, %s\n",
                  GPSATT_VERSION, j["scenario"].get<std::string>().c_str(),
                  static_cast<unsigned long long>(j["seed"].get<std::uint64_t>()),
                  j["duration_s"].get<double>(), j["sample_time_s"].get<double>(),
                  j["integrator"]["method"].get<std::string>().c_str());
    out << line;
    std::snprintf(line, sizeof line, "  %-22s %12s %12s %12s %12s  %s\n", "quantity", "sigma",
                  "rms", "mean", "max_abs", "unit");
    out << line;
  }
  const auto row = [&](const char* label, const nlohmann::ordered_json& m, const char* unit) {
    const std::string u(unit);
    std::snprintf(line, sizeof line, "  %-22s %12.6g %12.6g %12.6g %12.6g  %s\n", label,
                  m["sigma_" + u].get<double>(), m["rms_" + u].get<double>(),
                  m["mean_" + u].get<double>(), m["max_abs_" + u].get<double>(), unit);
    out << line;
  };
  if (!recorded) row("feedback error", j["metrics"]["feedback"], "deg");
  if (recorded) {
    // The headings above; no truth to judge the rest by.
  } else if (j["metrics"].contains("phase")) {
    row("raw LS attitude error", j["metrics"]["raw"], "deg");
    row("diff. phase error", j["metrics"]["phase"], "deg");
    row("  of which noise", j["truth"]["phase_noise"], "deg");
    row("  of which multipath", j["truth"]["phase_multipath"], "deg");
    if (j["metrics"].contains("phase_lut")) {
      row("diff. phase error, table", j["metrics"]["phase_lut"], "deg");
    }
    if (j["metrics"].contains("multipath_phase_snr")) {
      row("multipath", j["metrics"]["multipath_phase"], "deg");
      row("multipath after SNR", j["metrics"]["multipath_phase_snr"], "deg");
    }
  } else if (j["metrics"].contains("raw")) {
    row("raw attitude error", j["metrics"]["raw"], "deg");
  }
  bool any_paper = false;
  for (const auto& [name, m] : j["metrics"].items()) {
    if (!m.contains("type") || recorded) continue;
    row(name.c_str(), m, "deg");
    any_paper = any_paper || m.contains("paper_sigma_deg");
  }
  if (any_paper) {
    // Laid out like the paper's table: 1σ attitude estimation error, ours beside the paper's.
    std::snprintf(line, sizeof line, "  %-22s %10s %10s %10s\n", "1-sigma error (deg)", "ours",
                  "paper", "ours-paper");
    out << line;
    if (j["metrics"].contains("raw") && !j["metrics"].contains("phase")) {
      std::snprintf(line, sizeof line, "  %-22s %10.4f %10.2f %+10.4f\n", "raw",
                    j["metrics"]["raw"]["sigma_deg"].get<double>(), 0.20,
                    j["metrics"]["raw"]["sigma_deg"].get<double>() - 0.20);
      out << line;
    }
    for (const auto& [name, m] : j["metrics"].items()) {
      if (!m.contains("paper_sigma_deg")) continue;
      const double ours = m["sigma_deg"].get<double>(), paper = m["paper_sigma_deg"].get<double>();
      std::snprintf(line, sizeof line, "  %-22s %10.4f %10.2f %+10.4f\n", name.c_str(), ours, paper,
                    ours - paper);
      out << line;
    }
  }
  if (!recorded) {
    row("pointing error (truth)", j["truth"]["pointing_error"], "deg");
    row("rate (truth)", j["truth"]["omega"], "dps");
    row("control torque", j["truth"]["control_torque"], "nm");
  }
  const double simulated = j["duration_s"].get<double>();
  std::snprintf(line, sizeof line, "wall time %.3f s (%.3g simulated s per wall s)\n",
                report.wall_time_s, report.wall_time_s > 0 ? simulated / report.wall_time_s : 0.0);
  out << line;
  if (j.contains("gps")) {
    const auto& g = j["gps"];
    // Wrong fixes need the truth: on recorded data, the fixes alone.
    char fixes[96];
    if (g.contains("wrong_fixes")) {
      std::snprintf(fixes, sizeof fixes, "%lld wrong fixes of %lld",
                    static_cast<long long>(g["wrong_fixes"].get<std::int64_t>()),
                    static_cast<long long>(g["fixed_observations"].get<std::int64_t>()));
    } else {
      std::snprintf(fixes, sizeof fixes, "%lld observations fixed",
                    static_cast<long long>(g["fixed_observations"].get<std::int64_t>()));
    }
    std::snprintf(line, sizeof line,
                  "GPS: %.1f tracked, %.1f used, ADOP %.2f, availability %.4f, %s, %lld cold "
                  "searches\n",
                  g["tracked_mean"].get<double>(), g["used_mean"].get<double>(),
                  g["adop_mean"].get<double>(), g["availability"].get<double>(), fixes,
                  static_cast<long long>(g["cold_searches"].get<std::int64_t>()));
    out << line;
  }
  out << "wrote " << report.folder.string() << "/:";
  for (const auto& file : report.files) out << ' ' << file;
  out << '\n';
  return out.str();
}

}  // namespace gpsatt
