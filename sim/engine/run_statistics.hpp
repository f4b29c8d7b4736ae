// The statistics of a run's summary.json, accumulated epoch by epoch: the attitude errors,
// the GPS chain's (phase errors, fixes, availability, the table's and the SNR technique's
// corrections against the truth multipath), and the filters' scores.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include "models/measurement_record.hpp"
#include "sim/engine/closed_loop.hpp"
#include "sim/engine/filter_scores.hpp"
#include "sim/io/statistics.hpp"
#include "sim/scenario/scenario.hpp"

namespace gpsatt {

class RunStatistics {
 public:
  explicit RunStatistics(const Scenario& scenario);
  // One epoch; those before the metrics' start (metrics.skip_initial_s) are not counted.
  void on_epoch(const EpochRecord& e);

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
  // The ratio's quantile p from the histogram.
  double ratio_quantile(double p) const;
  std::int64_t snr_corrected_observations = 0;
  // method reflector_model: every fit (counted from the run's start), and per PRN the used
  // observations, those a published model predicted, and those its gate abstained on.
  std::vector<ReflectorFitReport> reflector_fits;
  struct ReflectorGateCounts {
    std::int64_t used = 0, modelled = 0, abstained = 0;
  };
  std::array<ReflectorGateCounts, 33> reflector_gates{};
  // The short pass: the multipath before and after over each pass's first 10 min, for the passes
  // that rose after the first published fit.
  RunningStatistics rise_multipath_deg, rise_multipath_snr_deg;
  RunningStatistics truth_phase_noise_deg;
  RunningStatistics truth_phase_multipath_deg;
  RunningStatistics adop;
  RunningStatistics residual_rms_deg;           // recorded data: the LS residuals' RMS per epoch
  RunningStatistics baseline_length_m;          // the 3-D solution's |b|, valid epochs
  std::array<RunningStatistics, 3> baseline_m;  // and its components (reference frame)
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
  void accumulate_gps(const EpochRecord& e);
  void accumulate_multipath(const GpsAttitudeSolution& sol, const GpsTruthObservation& tr,
                            std::size_t j);

  TimeNs skip_until_ns_;
  // Each PRN's pass and when it was first seen; the first published fit's time.
  std::array<std::uint32_t, 33> pass_{};
  std::array<double, 33> pass_start_s_{};
  std::array<bool, 33> pass_seen_{};
  double first_publish_s_ = std::numeric_limits<double>::infinity();
  double epoch_t_s_ = 0.0;
  bool lut_;
  bool snr_;
  bool statistical_raw_;
};

}  // namespace gpsatt
