#include "sim/engine/run.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <sstream>

#include "sim/engine/closed_loop.hpp"
#include "sim/engine/filter_scores.hpp"
#include "sim/io/output_files.hpp"
#include "sim/io/statistics.hpp"

namespace gpsatt {
namespace {

constexpr double kToDeg = 180.0 / std::numbers::pi;

// Streams timeseries.csv (and observations.csv) and accumulates the statistics of summary.json.
class RunRecorder final : public EpochObserver {
 public:
  RunRecorder(const Scenario& scenario, std::optional<OutputFile>& timeseries,
              std::optional<OutputFile>& observations)
      : filter_scores(scenario),
        timeseries_(timeseries),
        observations_(observations),
        every_(scenario.output.timeseries_every),
        skip_until_ns_(metrics_start_ns(scenario)),
        gps_(scenario.gps.enabled),
        lut_(scenario.gps.enabled && scenario.gps.software.lut.table != nullptr),
        snr_(scenario.gps.enabled && scenario.gps.software.snr.enabled),
        directions_(lut_ || (scenario.gps.enabled && scenario.gps.software.attitude_known)),
        statistical_raw_(scenario.raw_attitude.source == RawAttitudeConfig::Source::statistical) {
    if (timeseries_) {
      timeseries_->write(
          "t_s,truth_theta_deg,truth_omega_dps,reference_theta_deg,feedback_theta_deg,"
          "feedback_omega_dps,control_torque_nm,disturbance_torque_nm");
      if (gps_) {
        timeseries_->write(
            ",truth_antenna_theta_deg,raw_theta_deg,raw_valid,raw_status,adop,gps_tracked,"
            "gps_used,line_bias_mm");
        if (lut_)
          timeseries_->write(",lut_bound,lut_eigenvalue,lut_passes,lut_iterated,lut_corrected");
        if (snr_) timeseries_->write(",snr_corrected");
      }
      if (statistical_raw_) timeseries_->write(",raw_theta_deg,truth_raw_multipath_deg");
      for (const AttitudeFilterConfig& c : scenario.estimators) {
        timeseries_->write("," + c.name + "_theta_deg," + c.name + "_innovation_deg," + c.name +
                           "_innovation_std_deg");
      }
      timeseries_->write("\n");
    }
    if (observations_) {
      observations_->write(
          "t_s,prn,azimuth_deg,elevation_deg,differential_phase_cycles,cn0_antenna1_dbhz,"
          "cn0_antenna2_dbhz,fixed,software_integer,truth_geometric_cycles,truth_multipath_deg,"
          "truth_noise_deg,truth_integer,truth_phase_error_deg,antenna_azimuth_deg,"
          "antenna_elevation_deg,reference_residual_deg,lut_correction_deg");
      if (snr_) {
        observations_->write(
            ",differential_amplitude,amplitude_rate,snr_region,snr_correlation,snr_k,"
            "snr_offset_deg,snr_correction_deg,truth_direct_amplitude,truth_dominant_coefficient,"
            "truth_fringe_rate_rad_s,snr_residual_deg");
      }
      observations_->write("\n");
    }
  }

  void on_epoch(const EpochRecord& e) override {
    if (timeseries_ && epoch_index_ % every_ == 0) write_row(e);
    if (observations_ && epoch_index_ % every_ == 0) write_observations(e);
    ++epoch_index_;
    if (e.t_ns < skip_until_ns_) return;
    feedback_error_deg.add((e.feedback.theta_rad - e.truth.theta_rad) * kToDeg);
    pointing_error_deg.add((e.truth.theta_rad - e.reference.theta_rad) * kToDeg);
    truth_theta_deg.add(e.truth.theta_rad * kToDeg);
    truth_omega_dps.add(e.truth.omega_rad_s * kToDeg);
    control_torque_nm.add(e.control_torque_nm);
    if (e.has_gps) accumulate_gps(e);
    // The filters against the attitude the antennas had (the truth angle but on a table that
    // follows its reference).
    const double attitude = judged_attitude_rad(e);
    if (statistical_raw_ && e.raw_valid) raw_error_deg.add((e.raw_theta_rad - attitude) * kToDeg);
    filter_scores.on_epoch(e);
  }

  FilterScores filter_scores;  // the estimators' errors, NIS, likelihood, rejections
  RunningStatistics feedback_error_deg;
  RunningStatistics pointing_error_deg;
  RunningStatistics truth_theta_deg;
  RunningStatistics truth_omega_dps;
  RunningStatistics control_torque_nm;
  // GPS chain.
  RunningStatistics raw_error_deg;
  PerPrnStatistics phase_error_deg;
  PerPrnStatistics phase_lut_error_deg;
  RunningStatistics lut_bound;
  RunningStatistics lut_eigenvalue;
  RunningStatistics lut_iterations;
  std::int64_t lut_epochs = 0;
  std::int64_t lut_iterated_epochs = 0;
  std::int64_t lut_bound_below_one = 0;
  std::int64_t lut_corrected_observations = 0;
  // The multipath part of the differential-phase error (truth), before and after the
  // compensation (the table's and the SNR technique's corrections, where enabled), per PRN;
  // with the SNR technique, also by region, and its fitted k against the geometry's.
  PerPrnStatistics multipath_deg;
  PerPrnStatistics multipath_snr_deg;
  std::array<RunningStatistics, 4> multipath_by_region_deg;
  std::array<RunningStatistics, 4> multipath_snr_by_region_deg;
  // The ratio's distribution, for its median and quartiles: a histogram of log10(ratio) over
  // [−3, 3] in steps of 0.01 (the ends collect what lies beyond), and the wrong signs apart.
  static constexpr int kRatioBins = 601;
  std::array<std::int64_t, kRatioBins> snr_k_ratio_bins{};
  std::int64_t snr_k_ratio_samples = 0;
  std::int64_t snr_k_wrong_sign = 0;
  std::int64_t snr_k_within_10_percent = 0;
  double ratio_quantile(double p) const {
    const auto target =
        static_cast<std::int64_t>(std::ceil(p * static_cast<double>(snr_k_ratio_samples)));
    std::int64_t seen = snr_k_wrong_sign;
    if (seen >= target) return 0.0;
    for (int b = 0; b < kRatioBins; ++b) {
      seen += snr_k_ratio_bins[static_cast<std::size_t>(b)];
      if (seen >= target) return std::pow(10.0, -3.0 + 0.01 * b);
    }
    return 1000.0;
  }
  std::int64_t snr_corrected_observations = 0;
  RunningStatistics truth_phase_noise_deg;
  RunningStatistics truth_phase_multipath_deg;
  RunningStatistics adop;
  RunningStatistics tracked;
  RunningStatistics used;
  std::int64_t gps_epochs = 0;
  std::int64_t valid_epochs = 0;
  std::int64_t cold_searches = 0;
  std::int64_t fixed_observations = 0;
  std::int64_t wrong_fixes = 0;
  std::int64_t epochs_with_five = 0;
  std::int64_t epochs_with_five_correct = 0;
  std::array<std::int64_t, 5> status_counts{};

 private:
  void accumulate_gps(const EpochRecord& e) {
    const GpsAttitudeSolution& sol = e.gps_solution;
    const GpsTruth& truth = e.gps_truth;
    ++gps_epochs;
    ++status_counts[static_cast<std::size_t>(sol.status)];
    tracked.add(truth.count);
    cold_searches += sol.cold_search ? 1 : 0;
    // A fix is right when it differs from the truth integer by the same whole number as the
    // bias the software applies differs from the true bias.
    int wrong_here = 0;
    for (int j = 0; j < truth.count; ++j) {
      const auto& tr = truth.observations[static_cast<std::size_t>(j)];
      truth_phase_noise_deg.add(tr.noise_cycles * 360.0);
      truth_phase_multipath_deg.add(tr.multipath_cycles * 360.0);
      if (!sol.fixed[static_cast<std::size_t>(j)]) continue;
      ++fixed_observations;
      const auto offset =
          static_cast<std::int64_t>(std::nearbyint(sol.line_bias_cycles - tr.bias_cycles));
      if (sol.integer[static_cast<std::size_t>(j)] != tr.integer + offset) ++wrong_here;
      const double error =
          (sol.corrected_phase_cycles[static_cast<std::size_t>(j)] - tr.geometric_cycles) * 360.0;
      if (sol.valid) {
        phase_error_deg.add(tr.prn, error);
        accumulate_multipath(sol, tr, static_cast<std::size_t>(j));
        if (lut_) {
          // After compensation: the error less the correction the software subtracted.
          const double after =
              error - sol.lut_correction_cycles[static_cast<std::size_t>(j)] * 360.0;
          phase_lut_error_deg.add(tr.prn, after);
        }
      }
    }
    wrong_fixes += wrong_here;
    if (truth.count >= 5) {
      ++epochs_with_five;
      if (sol.valid && wrong_here == 0 && sol.satellites_used == truth.count)
        ++epochs_with_five_correct;
    }
    if (!sol.valid) return;
    ++valid_epochs;
    if (lut_ && sol.lut_iterations > 0) {
      ++lut_epochs;
      lut_bound.add(sol.lut_bound);
      lut_eigenvalue.add(sol.lut_eigenvalue);
      lut_iterations.add(sol.lut_iterations);
      lut_iterated_epochs += sol.lut_iterated ? 1 : 0;
      lut_bound_below_one += sol.lut_bound < 1.0 ? 1 : 0;
      lut_corrected_observations += sol.lut_corrected;
    }
    raw_error_deg.add(std::remainder(sol.theta_rad - e.antenna_theta_rad, 2 * std::numbers::pi) *
                      kToDeg);
    adop.add(sol.adop);
    used.add(sol.satellites_used);
  }

  void accumulate_multipath(const GpsAttitudeSolution& sol, const GpsTruthObservation& tr,
                            std::size_t j) {
    const double before = tr.multipath_cycles * 360.0;
    multipath_deg.add(tr.prn, before);
    if (!snr_) return;
    const SnrObservation& o = sol.snr[j];
    const double after = before - (sol.lut_correction_cycles[j] + o.correction_cycles) * 360.0;
    multipath_snr_deg.add(tr.prn, after);
    const auto region = static_cast<std::size_t>(o.region);
    multipath_by_region_deg[region].add(before);
    multipath_snr_by_region_deg[region].add(after);
    snr_corrected_observations += o.correction_cycles != 0.0 ? 1 : 0;
    // The fitted k = 1 / (2π slope) against the geometry's −A ω_mp (dΔA/dt = −A ω_mp Δψ).
    if (o.region == SnrRegion::r1 && o.k_slope != 0.0 && std::isfinite(tr.fringe_rate_rad_s) &&
        tr.fringe_rate_rad_s != 0.0) {
      const double ratio = 1.0 / (2.0 * std::numbers::pi * o.k_slope) /
                           (-std::pow(10.0, tr.direct_cn0_dbhz / 20.0) * tr.fringe_rate_rad_s);
      ++snr_k_ratio_samples;
      if (ratio <= 0.0) {
        ++snr_k_wrong_sign;
      } else {
        const int bin =
            static_cast<int>(std::lround(std::clamp(std::log10(ratio), -3.0, 3.0) * 100.0)) + 300;
        ++snr_k_ratio_bins[static_cast<std::size_t>(bin)];
      }
      snr_k_within_10_percent += std::abs(ratio - 1.0) <= 0.1 ? 1 : 0;
    }
  }

  void add(double v) {
    if (!line_.empty() && line_.back() != '\n') line_ += ',';
    line_ += format_double(v);
  }
  void add_text(const char* text) {
    if (!line_.empty() && line_.back() != '\n') line_ += ',';
    line_ += text;
  }

  void write_row(const EpochRecord& e) {
    line_.clear();
    add(to_seconds(e.t_ns));
    add(e.truth.theta_rad * kToDeg);
    add(e.truth.omega_rad_s * kToDeg);
    add(e.reference.theta_rad * kToDeg);
    add(e.feedback.theta_rad * kToDeg);
    add(e.feedback.omega_rad_s * kToDeg);
    add(e.control_torque_nm);
    add(e.disturbance_torque_nm);
    if (gps_) {
      const GpsAttitudeSolution& sol = e.gps_solution;
      add(e.antenna_theta_rad * kToDeg);
      if (sol.valid)
        add(sol.theta_rad * kToDeg);
      else
        add_text("");
      add_text(sol.valid ? "1" : "0");
      add_text(to_string(sol.status));
      if (sol.valid)
        add(sol.adop);
      else
        add_text("");
      add(e.gps_truth.count);
      add(sol.satellites_used);
      add(sol.line_bias_cycles * kL1WavelengthM * 1e3);
      if (lut_) {
        // Per epoch: the bound and gᵀk at the uncompensated attitude, the passes made (0: no
        // compensation this epoch), whether it iterated, the satellites corrected.
        add(sol.lut_bound);
        add(sol.lut_eigenvalue);
        add(static_cast<double>(sol.lut_iterations));
        add_text(sol.lut_iterated ? "1" : "0");
        add(static_cast<double>(sol.lut_corrected));
      }
      if (snr_) add(static_cast<double>(sol.snr_corrected));
    }
    if (statistical_raw_) {
      add(e.raw_theta_rad * kToDeg);
      add(e.raw_multipath_rad * kToDeg);
    }
    for (int i = 0; i < e.estimator_count; ++i) {
      const FilterEstimate& f = e.estimates[static_cast<std::size_t>(i)];
      if (f.valid) {
        add(f.theta_rad * kToDeg);
      } else {
        add_text("");
      }
      if (f.valid && f.innovation_std_rad > 0.0) {
        add(f.innovation_rad * kToDeg);
        add(f.innovation_std_rad * kToDeg);
      } else {
        add_text("");
        add_text("");
      }
    }
    line_ += '\n';
    timeseries_->write(line_);
  }

  void write_observations(const EpochRecord& e) {
    line_.clear();
    const double t = to_seconds(e.t_ns);
    for (int j = 0; j < e.measurements.gps.count; ++j) {
      const auto& o = e.measurements.gps.observations[static_cast<std::size_t>(j)];
      const auto& tr = e.gps_truth.observations[static_cast<std::size_t>(j)];
      const bool fixed = e.gps_solution.fixed[static_cast<std::size_t>(j)];
      add(t);
      add(o.prn);
      add(o.azimuth_rad() * kToDeg);
      add(o.elevation_rad() * kToDeg);
      add(o.differential_phase_cycles);
      add(o.cn0_dbhz[0]);
      add(o.cn0_dbhz[1]);
      add_text(fixed ? "1" : "0");
      if (fixed)
        add(static_cast<double>(e.gps_solution.integer[static_cast<std::size_t>(j)]));
      else
        add_text("");
      add(tr.geometric_cycles);
      add(tr.multipath_cycles * 360.0);
      add(tr.noise_cycles * 360.0);
      add(static_cast<double>(tr.integer));
      if (fixed) {
        add((e.gps_solution.corrected_phase_cycles[static_cast<std::size_t>(j)] -
             tr.geometric_cycles) *
            360.0);
      } else {
        add_text("");
      }
      if (fixed && directions_ && e.gps_solution.valid &&
          !std::isnan(e.gps_solution.antenna_azimuth_rad[static_cast<std::size_t>(j)])) {
        const auto jj = static_cast<std::size_t>(j);
        add(e.gps_solution.antenna_azimuth_rad[jj] * kToDeg);
        add(e.gps_solution.antenna_elevation_rad[jj] * kToDeg);
        add(e.gps_solution.reference_residual_cycles[jj] * 360.0);
        add(e.gps_solution.lut_correction_cycles[jj] * 360.0);
      } else {
        add_text(",,,");
      }
      if (snr_) {
        const SnrObservation& r = e.gps_solution.snr[static_cast<std::size_t>(j)];
        add(r.differential_amplitude);
        if (r.rate_valid)
          add(r.rate);
        else
          add_text("");
        add_text(to_string(r.region));
        if (r.region != SnrRegion::none) {
          add(r.fit.correlation);
          add(r.k_abs);
          add(r.fit.offset * 360.0);
        } else {
          add_text(",,");
        }
        add(r.correction_cycles * 360.0);
        add(std::pow(10.0, tr.direct_cn0_dbhz / 20.0));
        add(tr.dominant_coefficient);
        if (std::isfinite(tr.fringe_rate_rad_s))
          add(tr.fringe_rate_rad_s);
        else
          add_text("");
        if (std::isfinite(r.residual_cycles))
          add(r.residual_cycles * 360.0);
        else
          add_text("");
      }
      line_ += '\n';
    }
    observations_->write(line_);
  }

  std::optional<OutputFile>& timeseries_;
  std::optional<OutputFile>& observations_;
  std::int64_t every_;
  TimeNs skip_until_ns_;
  bool gps_;
  bool lut_;
  bool snr_;
  bool directions_;
  bool statistical_raw_;
  std::int64_t epoch_index_ = 0;
  std::string line_;
};

const char* method_name(IntegratorConfig::Method m) {
  switch (m) {
    case IntegratorConfig::Method::adams:
      return "adams";
    case IntegratorConfig::Method::bdf:
      return "bdf";
    case IntegratorConfig::Method::erk:
      return "erk";
    case IntegratorConfig::Method::exact:
      return "exact";
  }
  return "?";
}

// The SNR technique's block of summary.json: the share of the used observations in each region,
// the multipath before and after overall and by region, and the fitted k against the geometry.
nlohmann::ordered_json snr_summary(const SnrConfig& config, const RunRecorder& r) {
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

// The summary of the output contract, from the finished loop and its recorder.
nlohmann::ordered_json make_summary(const Scenario& s, const LoopResult& loop,
                                    const RunRecorder& recorder) {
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
  summary["integrator"] = {{"method", method_name(s.integrator.method)},
                           {"steps", loop.integrator.steps},
                           {"rhs_evaluations", loop.integrator.rhs_evaluations}};
  summary["metrics"]["feedback"] = recorder.feedback_error_deg.to_json("deg");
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
    summary["metrics"]["phase"] = recorder.phase_error_deg.to_json("deg");
    summary["metrics"]["multipath_phase"] = recorder.multipath_deg.to_json("deg");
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
    gps["constellation"] = s.gps.almanac.source;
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
    gps["wrong_fixes"] = recorder.wrong_fixes;
    gps["epochs_with_5_or_more"] = recorder.epochs_with_five;
    gps["ambiguity_success_rate_5_or_more"] =
        recorder.epochs_with_five > 0 ? static_cast<double>(recorder.epochs_with_five_correct) /
                                            static_cast<double>(recorder.epochs_with_five)
                                      : 0.0;
    summary["gps"] = gps;
    summary["truth"]["phase_noise"] = recorder.truth_phase_noise_deg.to_json("deg");
    summary["truth"]["phase_multipath"] = recorder.truth_phase_multipath_deg.to_json("deg");
  }
  summary["truth"]["pointing_error"] = recorder.pointing_error_deg.to_json("deg");
  summary["truth"]["theta"] = recorder.truth_theta_deg.to_json("deg");
  summary["truth"]["omega"] = recorder.truth_omega_dps.to_json("dps");
  summary["truth"]["control_torque"] = recorder.control_torque_nm.to_json("nm");
  return summary;
}

}  // namespace

nlohmann::ordered_json run_summary(const LoadedScenario& loaded) {
  std::optional<OutputFile> none;
  RunRecorder recorder(loaded.scenario, none, none);
  const LoopResult loop = run_closed_loop(loaded.scenario, loaded.scenario.run_index, recorder);
  return make_summary(loaded.scenario, loop, recorder);
}

RunReport run_scenario(const LoadedScenario& loaded, const std::filesystem::path& folder) {
  const Scenario& s = loaded.scenario;
  OutputFolder output(folder);

  std::optional<OutputFile> timeseries;
  if (s.output.timeseries) timeseries.emplace(folder, "timeseries.csv");
  std::optional<OutputFile> observations;
  if (s.gps.enabled && s.output.observations) observations.emplace(folder, "observations.csv");
  RunRecorder recorder(s, timeseries, observations);

  const auto start = std::chrono::steady_clock::now();
  const LoopResult loop = run_closed_loop(s, s.run_index, recorder);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const nlohmann::ordered_json summary = make_summary(s, loop, recorder);

  // Only now, the run complete and every file written, do the files take their names; the
  // summary last. Files of an earlier run that this one does not write are removed.
  OutputFile summary_file(folder, "summary.json");
  summary_file.write(summary.dump(2) + "\n");
  OutputFile scenario_file(folder, "scenario.yaml");
  scenario_file.write(resolved_scenario_text(loaded.resolved));
  for (OutputFile* f : {&scenario_file, &summary_file}) f->finish();
  if (timeseries) timeseries->finish();
  if (observations) observations->finish();
  for (const char* stale : {"timeseries.csv", "observations.csv"}) {
    const bool written = (std::string(stale) == "timeseries.csv" && timeseries) ||
                         (std::string(stale) == "observations.csv" && observations);
    std::error_code ignored;
    if (!written) std::filesystem::remove(folder / stale, ignored);
  }
  if (timeseries) timeseries->publish();
  if (observations) observations->publish();
  scenario_file.publish();
  summary_file.publish();
  output.keep();
  std::vector<std::string> files = {"scenario.yaml", "summary.json"};
  if (s.output.timeseries) files.emplace_back("timeseries.csv");
  if (observations) files.emplace_back("observations.csv");
  return {folder, summary, wall_s, files};
}

std::string format_run_table(const RunReport& report) {
  const auto& j = report.summary;
  std::ostringstream out;
  char line[256];
  std::snprintf(line, sizeof line, "gpsatt %s: scenario '%s', seed %llu, %g s at %g s, %s\n",
                GPSATT_VERSION, j["scenario"].get<std::string>().c_str(),
                static_cast<unsigned long long>(j["seed"].get<std::uint64_t>()),
                j["duration_s"].get<double>(), j["sample_time_s"].get<double>(),
                j["integrator"]["method"].get<std::string>().c_str());
  out << line;
  std::snprintf(line, sizeof line, "  %-22s %12s %12s %12s %12s  %s\n", "quantity", "sigma", "rms",
                "mean", "max_abs", "unit");
  out << line;
  const auto row = [&](const char* label, const nlohmann::ordered_json& m, const char* unit) {
    const std::string u(unit);
    std::snprintf(line, sizeof line, "  %-22s %12.6g %12.6g %12.6g %12.6g  %s\n", label,
                  m["sigma_" + u].get<double>(), m["rms_" + u].get<double>(),
                  m["mean_" + u].get<double>(), m["max_abs_" + u].get<double>(), unit);
    out << line;
  };
  row("feedback error", j["metrics"]["feedback"], "deg");
  if (j["metrics"].contains("phase")) {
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
    if (!m.contains("type")) continue;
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
  row("pointing error (truth)", j["truth"]["pointing_error"], "deg");
  row("rate (truth)", j["truth"]["omega"], "dps");
  row("control torque", j["truth"]["control_torque"], "nm");
  const double simulated = j["duration_s"].get<double>();
  std::snprintf(line, sizeof line, "wall time %.3f s (%.3g simulated s per wall s)\n",
                report.wall_time_s, report.wall_time_s > 0 ? simulated / report.wall_time_s : 0.0);
  out << line;
  if (j.contains("gps")) {
    const auto& g = j["gps"];
    std::snprintf(line, sizeof line,
                  "GPS: %.1f tracked, %.1f used, ADOP %.2f, availability %.4f, %lld wrong fixes "
                  "of %lld, %lld cold searches\n",
                  g["tracked_mean"].get<double>(), g["used_mean"].get<double>(),
                  g["adop_mean"].get<double>(), g["availability"].get<double>(),
                  static_cast<long long>(g["wrong_fixes"].get<std::int64_t>()),
                  static_cast<long long>(g["fixed_observations"].get<std::int64_t>()),
                  static_cast<long long>(g["cold_searches"].get<std::int64_t>()));
    out << line;
  }
  out << "wrote " << report.folder.string() << "/:";
  for (const auto& file : report.files) out << ' ' << file;
  out << '\n';
  return out.str();
}

}  // namespace gpsatt
