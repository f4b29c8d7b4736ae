// Receiver software: integer ambiguity resolution and least-squares attitude from the
// differential carrier phases of the measurement record.
//
// Ambiguities: the single-axis search. The attitude has one degree of freedom (θ about the
// mount's y axis) and the baseline length is known, so a one-dimensional search over θ is
// exhaustive: for each θ on a grid, the phases predicted by b(θ)·s/λ are compared with the
// measured ones modulo one cycle; the best minimum is refined by Gauss–Newton and accepted
// only if its residuals are small and the second-best minimum is clearly worse (ratio test).
// It needs no prior (a cold start every epoch is possible); a window about an a-priori attitude
// is an option, trusted as a prior (a best minimum on its edge is rejected). Fixes are kept
// across a pass: before each solution, a fixed residual against the previous attitude that
// jumps away from the others (a cycle slip) loses its fix;
// a satellite whose fixed residual jumps (a cycle slip) loses its fix; a new satellite is
// fixed from the current attitude. LAMBDA would solve the general 3-D problem but needs a
// float solution from several epochs; the length-constrained 3-D search is larger than needed.
//
// Least squares: the single-axis solution (θ, optionally a residual line bias) by
// Gauss–Newton with |b| known, or the 3-D baseline (b, optionally the bias) by linear LS
// with θ taken from b. ADOP per epoch: σ_θ ≈ ADOP · σ_phase(length) / |b|.
#pragma once

#include <Eigen/Core>
#include <array>
#include <complex>
#include <cstdint>
#include <vector>

#include "models/measurement_record.hpp"

namespace gpsatt {

struct AmbiguityConfig {
  bool search_every_epoch = false;  // true: cold start each epoch (to measure success rates)
  // The a-priori attitude and the half width of the search about it (π: the whole circle).
  double search_center_rad = 0.0;
  double search_half_width_rad = 3.14159265358979323846;
  double grid_step_rad = 0.25 * 3.14159265358979323846 / 180.0;
  double max_residual_rms_cycles = 0.1;
  double ratio_threshold = 3.0;  // second-best cost over best cost
  int min_satellites = 4;        // for a cold fix
  double slip_threshold_cycles = 0.25;
  double new_fix_threshold_cycles = 0.15;
};

enum class LineBiasMode { none, known, self_survey };

struct GpsAttitudeConfig {
  Eigen::Vector3d baseline_body = Eigen::Vector3d(1.0, 0.0, 0.0);  // nominal, m
  AntennaMount mount;
  bool three_dimensional = false;   // false: single-axis solution with |b| known
  bool estimate_line_bias = false;  // an extra LS unknown
  LineBiasMode line_bias_mode = LineBiasMode::none;
  double known_line_bias_cycles = 0.0;
  double survey_duration_s = 3600.0;
  double survey_theta_rad = 0.0;  // the known attitude during the self-survey
  double max_adop = 20.0;
  AmbiguityConfig ambiguity;
};

enum class SolutionStatus {
  ok,
  surveying,  // valid, during the line-bias self-survey
  too_few_satellites,
  ambiguity_unresolved,
  singular_geometry
};
const char* to_string(SolutionStatus status);

struct GpsAttitudeSolution {
  bool valid = false;
  SolutionStatus status = SolutionStatus::too_few_satellites;
  double theta_rad = 0.0;
  double adop = 0.0;
  int satellites_used = 0;
  double residual_rms_cycles = 0.0;
  double line_bias_cycles = 0.0;  // the bias the software applies (survey + LS)
  bool cold_search = false;       // this epoch ran the full search
  // Per observation of the record, index for index: fixed or not, the integer the software
  // adds, and its corrected phase Δφ + m − bias (cycles).
  std::array<bool, kMaxTrackedSatellites> fixed{};
  std::array<std::int64_t, kMaxTrackedSatellites> integer{};
  std::array<double, kMaxTrackedSatellites> corrected_phase_cycles{};
};

class GpsAttitudeSolver {
 public:
  explicit GpsAttitudeSolver(const GpsAttitudeConfig& config);
  const GpsAttitudeSolution& update(const MeasurementRecord& record);

  // The predicted phase of one satellite as a function of θ: a cos θ + b sin θ + c (cycles).
  struct PhaseModel {
    double a = 0.0, b = 0.0, c = 0.0;
    double at(double cos_t, double sin_t) const { return a * cos_t + b * sin_t + c; }
    double rate(double cos_t, double sin_t) const { return -a * sin_t + b * cos_t; }
  };

 private:
  struct Fix {
    bool fixed = false;
    std::uint32_t pass = 0;
    std::int64_t integer = 0;
  };
  bool cold_search(const GpsMeasurements& gps, double bias, double& theta);
  bool solve_single_axis(const GpsMeasurements& gps, double bias, double& theta);
  bool solve_three_dimensional(const GpsMeasurements& gps, double bias, double& theta);
  void survey(const MeasurementRecord& record);

  GpsAttitudeConfig config_;
  double baseline_length_;
  Eigen::Matrix3d heading_;                                 // R_z(heading)
  Eigen::Vector3d w_;                                       // R_x(inner tilt)ᵀ b_body
  std::array<PhaseModel, kMaxTrackedSatellites> models_{};  // this epoch's, index for index
  std::array<Fix, 33> fixes_{};                             // by PRN
  GpsAttitudeSolution solution_;
  bool have_theta_ = false;
  double last_theta_ = 0.0;
  std::complex<double> survey_sum_{0.0, 0.0};
  std::int64_t survey_samples_ = 0;
  double surveyed_bias_cycles_ = 0.0;
};

}  // namespace gpsatt
