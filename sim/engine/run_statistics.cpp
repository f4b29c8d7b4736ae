#include "sim/engine/run_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace gpsatt {
namespace {

constexpr double kToDeg = 180.0 / std::numbers::pi;

}  // namespace

RunStatistics::RunStatistics(const Scenario& scenario)
    : filter_scores(scenario),
      skip_until_ns_(metrics_start_ns(scenario)),
      lut_(scenario.gps.enabled && scenario.gps.software.lut.table != nullptr),
      snr_(scenario.gps.enabled && scenario.gps.software.snr.enabled),
      statistical_raw_(scenario.raw_attitude.source == RawAttitudeConfig::Source::statistical) {}

void RunStatistics::on_epoch(const EpochRecord& e) {
  if (e.has_gps && e.gps_solution.snr_fits > static_cast<int>(reflector_fits.size())) {
    reflector_fits.push_back(e.gps_solution.snr_fit);
    if (e.gps_solution.snr_fit.published)
      first_publish_s_ = std::min(first_publish_s_, e.gps_solution.snr_fit.t_s);
  }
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

double RunStatistics::ratio_quantile(double p) const {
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

void RunStatistics::accumulate_gps(const EpochRecord& e) {
  const GpsAttitudeSolution& sol = e.gps_solution;
  const GpsTruth& truth = e.gps_truth;
  ++gps_epochs;
  ++status_counts[static_cast<std::size_t>(sol.status)];
  tracked.add(e.measurements.gps.count);
  cold_searches += sol.cold_search ? 1 : 0;
  if (!e.has_truth) {
    // Recorded data: the fixes and the SNR technique's corrections counted, the LS residuals
    // kept; nothing judged against a truth there is not.
    for (int j = 0; j < e.measurements.gps.count; ++j) {
      const auto jj = static_cast<std::size_t>(j);
      fixed_observations += sol.fixed[jj] ? 1 : 0;
      if (snr_ && sol.valid && sol.fixed[jj])
        snr_corrected_observations += sol.snr[jj].correction_cycles != 0.0 ? 1 : 0;
    }
    if (sol.valid) residual_rms_deg.add(sol.residual_rms_cycles * 360.0);
  }
  epoch_t_s_ = to_seconds(e.t_ns);
  for (int j = 0; j < e.measurements.gps.count; ++j) {
    const GpsObservation& o = e.measurements.gps.observations[static_cast<std::size_t>(j)];
    if (o.prn < 0 || o.prn >= 33) continue;
    const auto p = static_cast<std::size_t>(o.prn);
    if (!pass_seen_[p] || pass_[p] != o.pass) {
      pass_seen_[p] = true;
      pass_[p] = o.pass;
      pass_start_s_[p] = epoch_t_s_;
    }
  }
  // A fix is right when it differs from the truth integer by the same whole number as the
  // bias the software applies differs from the true bias.
  int wrong_here = 0;
  for (int j = 0; j < truth.count; ++j) {
    const auto& tr = truth.observations[static_cast<std::size_t>(j)];
    truth_phase_noise_deg.add(tr.noise_cycles * 360.0);
    truth_phase_multipath_deg.add(tr.multipath_cycles * 360.0);
    if (!sol.fixed[static_cast<std::size_t>(j)]) continue;
    ++fixed_observations;
    const auto offset = static_cast<std::int64_t>(
        std::nearbyint(sol.line_bias_cycles - tr.bias_cycles - tr.clock_cycles));
    if (sol.integer[static_cast<std::size_t>(j)] != tr.integer + offset) ++wrong_here;
    const double error =
        (sol.corrected_phase_cycles[static_cast<std::size_t>(j)] - tr.geometric_cycles) * 360.0;
    if (sol.valid) {
      phase_error_deg.add(tr.prn, error);
      accumulate_multipath(sol, tr, static_cast<std::size_t>(j));
      if (lut_) {
        // After compensation: the error less the correction the software subtracted.
        const double after = error - sol.lut_correction_cycles[static_cast<std::size_t>(j)] * 360.0;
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
  if (sol.baseline_m.squaredNorm() > 0.0) {
    baseline_length_m.add(sol.baseline_m.norm());
    for (int k = 0; k < 3; ++k) baseline_m[static_cast<std::size_t>(k)].add(sol.baseline_m[k]);
  }
}

void RunStatistics::accumulate_multipath(const GpsAttitudeSolution& sol,
                                         const GpsTruthObservation& tr, std::size_t j) {
  const double before = tr.multipath_cycles * 360.0;
  multipath_deg.add(tr.prn, before);
  if (!snr_) return;
  const SnrObservation& o = sol.snr[j];
  const double after = before - (sol.lut_correction_cycles[j] + o.correction_cycles) * 360.0;
  multipath_snr_deg.add(tr.prn, after);
  const auto region = static_cast<std::size_t>(o.region);
  multipath_by_region_deg[region].add(before);
  multipath_snr_by_region_deg[region].add(after);
  if (tr.prn >= 0 && tr.prn < 33) {
    const double start = pass_start_s_[static_cast<std::size_t>(tr.prn)];
    if (start > first_publish_s_ && epoch_t_s_ - start < 600.0) {
      rise_multipath_deg.add(before);
      rise_multipath_snr_deg.add(after);
    }
    auto& gate = reflector_gates[static_cast<std::size_t>(tr.prn)];
    ++gate.used;
    gate.modelled += o.reflector.modelled ? 1 : 0;
    gate.abstained += o.reflector.modelled && o.reflector.abstained ? 1 : 0;
  }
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

}  // namespace gpsatt
