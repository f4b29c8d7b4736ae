// Receiver software: least-squares attitude from the differential carrier phases of the
// measurement record, their integer ambiguities resolved by the AmbiguityResolver
// (estimators/ambiguity_resolver.hpp).
//
// Each epoch, update() runs its steps in turn: the epoch's phase models and the line bias
// (known, or self-surveyed at a known attitude); the fixes (those kept over each pass less the
// cycle slips, a cold search where too few remain, new satellites joining) with the solution
// they give; the ADOP check; the multipath compensations, by the look-up table and by SNR.
//
// Least squares: the single-axis solution (θ, optionally a residual line bias) by
// Gauss–Newton with |b| known, or the 3-D baseline (b, optionally the bias) by linear LS
// with θ taken from b. ADOP per epoch: σ_θ ≈ ADOP · σ_phase(length) / |b|.
#pragma once

#include <Eigen/Core>
#include <array>
#include <complex>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "estimators/ambiguity_resolver.hpp"
#include "estimators/attitude_trig.hpp"
#include "estimators/enum_names.hpp"
#include "estimators/multipath_table.hpp"
#include "estimators/snr_compensation.hpp"
#include "models/measurement_record.hpp"

namespace gpsatt {

enum class LineBiasMode { none, known, self_survey };
inline constexpr std::array<EnumName<LineBiasMode>, 3> kLineBiasModeNames = {
    {{LineBiasMode::none, "none"},
     {LineBiasMode::known, "known"},
     {LineBiasMode::self_survey, "self_survey"}}};

// Multipath bias compensation by the look-up table (single-axis solution only). Each fixed
// satellite's correction is looked up at its direction in the antenna frame, computed from
// an attitude: the current LS estimate (iterated: attitude → directions → corrections → LS
// again), or the known fixed attitude (the paper's compensation with the attitude known).
// The iteration runs only where the on-line bound on the largest eigenvalue of the Jacobian
// of δΔφ = f(Δφ) is below 1; elsewhere one pass is made from the uncompensated attitude.
//
// The bound: f is Δφ → θ(Δφ) (LS) → directions → table values, so its Jacobian is
// J = k gᵀ, with g = ∂θ/∂Δφ, the θ row of the LS solution (HᵀH)⁻¹Hᵀ, and k_j = ∂c_j/∂θ,
// the table's local gradient along the direction's motion as θ turns. J has rank one, and
// its one non-zero eigenvalue is gᵀk, bounded by |gᵀk| ≤ ‖g‖ ‖k‖ (g from the Newton matrix
// of the solution, HᵀH plus the residuals' curvature; with HᵀH alone ‖g‖ is σ_θ, what the
// ADOP computes). The map θ ↦ θ_LS(Δφ − c(θ)) has the derivative −gᵀk, so the iteration
// converges locally where the bound is below 1.
struct LutConfig {
  std::shared_ptr<const MultipathTable> table;  // none: no compensation
  LutInterpolation interpolation = LutInterpolation::bilinear;
  bool lookup_at_known_attitude = false;  // the survey attitude, not the estimate
  bool iterate = true;
  int max_iterations = 10;
  double tolerance_rad = 1e-6;  // stop when the attitude changes by less
};

struct GpsAttitudeConfig {
  Eigen::Vector3d baseline_body = Eigen::Vector3d(1.0, 0.0, 0.0);  // nominal, m
  AntennaMount mount;
  bool three_dimensional = false;   // false: single-axis solution with |b| known
  bool estimate_line_bias = false;  // an extra LS unknown
  LineBiasMode line_bias_mode = LineBiasMode::none;
  double known_line_bias_cycles = 0.0;
  double survey_duration_s = 3600.0;
  double survey_theta_rad = 0.0;  // the known attitude during the self-survey
  // The attitude is known to stay at survey_theta_rad (a fixed table): the directions and
  // residuals reported for a look-up-table survey are taken at it rather than at the estimate.
  bool attitude_known = false;
  double max_adop = 20.0;
  // Elevation weighting of the LS (RTKLIB's model with equal terms): σ² ∝ 1 + 1/sin²(el), the
  // weight 2 / (1 + 1/sin²(el)), 1 at the zenith. The ADOP is then in units of the zenith's σ.
  // (The SNR technique's regression keeps its projection for equal weights.)
  bool elevation_weighting = false;
  AmbiguityConfig ambiguity;
  LutConfig lut;
  // SNR compensation (single-axis solution only): after the table where both are enabled,
  // estimated from the residuals the table leaves, then the LS solution once more.
  SnrConfig snr;
};

enum class SolutionStatus {
  ok,
  surveying,  // valid, during the line-bias self-survey
  too_few_satellites,
  ambiguity_unresolved,
  singular_geometry
};
inline constexpr std::array<EnumName<SolutionStatus>, 5> kSolutionStatusNames = {
    {{SolutionStatus::ok, "ok"},
     {SolutionStatus::surveying, "surveying"},
     {SolutionStatus::too_few_satellites, "too_few_satellites"},
     {SolutionStatus::ambiguity_unresolved, "ambiguity_unresolved"},
     {SolutionStatus::singular_geometry, "singular_geometry"}}};
constexpr const char* to_string(SolutionStatus status) {
  return name_of(kSolutionStatusNames, status);
}

struct GpsAttitudeSolution {
  bool valid = false;
  SolutionStatus status = SolutionStatus::too_few_satellites;
  double theta_rad = 0.0;
  double adop = 0.0;
  int satellites_used = 0;
  double residual_rms_cycles = 0.0;
  double line_bias_cycles = 0.0;  // the bias the software applies (survey + LS)
  bool cold_search = false;       // this epoch ran the full search
  // The 3-D solution's baseline b = r1 − r2 (antenna 1 − antenna 2) in the reference frame (m; zero
  // otherwise).
  Eigen::Vector3d baseline_m = Eigen::Vector3d::Zero();
  // Per observation of the record, index for index: fixed or not, the integer the software
  // adds, and its corrected phase Δφ + m − bias (cycles).
  std::array<bool, kMaxTrackedSatellites> fixed{};
  std::array<std::int64_t, kMaxTrackedSatellites> integer{};
  std::array<double, kMaxTrackedSatellites> corrected_phase_cycles{};

  // With a look-up table, or with the attitude known (else not computed): per fixed
  // observation, its direction of arrival in the antenna frame at the reference attitude (the
  // known one, else the uncompensated solution) and its residual there, Δφ + m − bias −
  // b(θ)·s/λ, before any compensation (what a look-up-table survey tabulates).
  std::array<double, kMaxTrackedSatellites> antenna_azimuth_rad{};
  std::array<double, kMaxTrackedSatellites> antenna_elevation_rad{};
  std::array<double, kMaxTrackedSatellites> reference_residual_cycles{};
  // The compensation: the correction subtracted from each observation (0: none or an empty
  // cell), the bound and the exact eigenvalue gᵀk at the uncompensated attitude, the passes
  // made (1: no iteration) and whether it iterated.
  std::array<double, kMaxTrackedSatellites> lut_correction_cycles{};
  int lut_corrected = 0;
  double lut_bound = 0.0;
  double lut_eigenvalue = 0.0;
  int lut_iterations = 0;
  bool lut_iterated = false;

  // With SNR compensation (else not computed): per observation, the differential amplitude,
  // its derivative, the region, the fit and the correction subtracted; the number corrected.
  std::array<SnrObservation, kMaxTrackedSatellites> snr{};
  int snr_corrected = 0;
  // method reflector_model: the fits so far and the last one's report.
  int snr_fits = 0;
  ReflectorFitReport snr_fit;
};

class GpsAttitudeSolver {
 public:
  explicit GpsAttitudeSolver(const GpsAttitudeConfig& config);
  const GpsAttitudeSolution& update(const MeasurementRecord& record);

 private:
  // The steps of update(), in their order.
  void begin_epoch(const GpsMeasurements& gps, double t_s);
  double line_bias(const MeasurementRecord& record, bool surveying);
  // The fixes and the solution with them, from θ the previous attitude: ok,
  // ambiguity_unresolved or singular_geometry.
  SolutionStatus resolve(const GpsMeasurements& gps, double bias, double& theta);
  bool acceptable_adop() const;
  void reference_directions(const GpsMeasurements& gps, double theta);
  void compensate_multipath(const GpsMeasurements& gps, double bias, bool surveying, double& theta);
  const GpsAttitudeSolution& accept(double theta, bool surveying);
  const GpsAttitudeSolution& reject(SolutionStatus status);

  // Satellites the solution needs: its unknowns.
  int needed_satellites() const;
  // The resolver's fixes into the solution's per-observation fields; the number fixed.
  int load_fixes(const GpsMeasurements& gps, double bias);
  SolutionStatus cold_start(const GpsMeasurements& gps, double bias, double& theta);
  bool solve(const GpsMeasurements& gps, double bias, double& theta);
  // Newton iterations from theta, at most max_iterations (≥ 1; see the .cpp).
  bool solve_single_axis(const GpsMeasurements& gps, double bias, double& theta,
                         int max_iterations = 10);
  bool solve_three_dimensional(const GpsMeasurements& gps, double bias, double& theta);
  void survey(const MeasurementRecord& record);
  void compensate_lut(const GpsMeasurements& gps, double bias, double& theta);
  // Also during the line-bias survey: the SNR corrections do not depend on the bias.
  void compensate_snr(const GpsMeasurements& gps, double bias, double first_bias, double& theta);
  // Azimuth and elevation in the antenna frame at θ, and their rates ∂/∂θ.
  void direction(const Eigen::Vector3d& s_reference, double theta, double& azimuth,
                 double& elevation, double& d_azimuth, double& d_elevation) const;

  GpsAttitudeConfig config_;
  std::optional<SnrCompensator> snr_;              // method: regions
  std::optional<ReflectorCompensator> reflector_;  // method: reflector_model
  AngleTracker reflector_attitude_{0.0};           // its attitude
  std::array<ReflectorPrediction, kMaxTrackedSatellites> reflector_out_{};
  std::size_t snr_filled_ = 0;  // solution_.snr's entries the last epoch may have filled
  double t_s_ = 0.0;            // this epoch's
  double baseline_length_;
  Eigen::Matrix3d heading_;  // R_z(heading) · A (table_from_reference)
  Eigen::Vector3d w_;        // body_from_tableᵀ b_body
  Eigen::Matrix3d tilt_;     // body_from_table
  std::array<PhaseModel, kMaxTrackedSatellites> models_{};  // this epoch's, index for index
  AmbiguityResolver resolver_;
  AttitudeTrig trig_;  // cos θ, sin θ of the last attitude they were taken at
  GpsAttitudeSolution solution_;
  bool have_theta_ = false;
  double last_theta_ = 0.0;
  // HᵀWH of the last solution's last iteration (after the SNR correction's single Newton step,
  // at the attitude before it).
  double normal_00_ = 0.0, normal_01_ = 0.0, normal_11_ = 1.0;
  std::array<double, kMaxTrackedSatellites> weights_{};  // W, this epoch's, index for index
  double newton_00_ = 0.0;  // its θθ entry with the residuals' curvature
  // The reference block's attitude and direction rates, reused by the compensation.
  double reference_theta_ = 0.0;
  std::array<double, kMaxTrackedSatellites> reference_d_azimuth_{};
  std::array<double, kMaxTrackedSatellites> reference_d_elevation_{};
  std::complex<double> survey_sum_{0.0, 0.0};
  std::int64_t survey_samples_ = 0;
  double surveyed_bias_cycles_ = 0.0;
};

}  // namespace gpsatt
