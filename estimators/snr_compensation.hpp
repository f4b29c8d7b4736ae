// The SNR technique in the receiver software: the compensator the solver calls. From the
// derivative of the differential amplitude (estimators/snr_derivative.hpp), either the
// paper's fixed scaling to a differential-phase error estimate, or the automatic algorithm
// the paper left as future work: per satellite, the rolling regression of the LS phase
// residual on the derivative labels each span R1, R2 or R3 and the compensation runs in R1 and
// R2 only, the correction's slopes from the joint regression of all satellites' residuals
// (estimators/snr_regression.hpp).
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "estimators/enum_names.hpp"
#include "estimators/snr_derivative.hpp"
#include "estimators/snr_reflector_model.hpp"
#include "estimators/snr_regression.hpp"
#include "models/measurement_record.hpp"

namespace gpsatt {

enum class SnrDerivative { kalman, window };
inline constexpr std::array<EnumName<SnrDerivative>, 2> kSnrDerivativeNames = {
    {{SnrDerivative::kalman, "kalman"}, {SnrDerivative::window, "window"}}};
enum class SnrScaling { automatic, fixed };
inline constexpr std::array<EnumName<SnrScaling>, 2> kSnrScalingNames = {
    {{SnrScaling::automatic, "automatic"}, {SnrScaling::fixed, "fixed"}}};
enum class SnrRegression { joint, per_satellite };
inline constexpr std::array<EnumName<SnrRegression>, 2> kSnrRegressionNames = {
    {{SnrRegression::joint, "joint"}, {SnrRegression::per_satellite, "per_satellite"}}};

struct SnrConfig {
  bool enabled = false;
  // `regions`: the derivative of the differential amplitude, with the paper's fixed scaling or
  // the automatic regions (the keys below); `reflector_model`: a sky-wide model of the
  // reflectors fitted to both antennas' C/N0 (snr_reflector_model.hpp; its keys in `reflector`).
  SnrMethod method = SnrMethod::regions;
  ReflectorModelConfig reflector;
  SnrScaling scaling = SnrScaling::automatic;
  SnrDerivative derivative = SnrDerivative::kalman;
  // The derivative: the Kalman differentiator's order and driving density ((√Hz)² s⁻⁵ for
  // order 2, white jerk; (√Hz)² s⁻⁷ for order 3, white snap), or the causal line fit's window
  // (samples at interval_s; lag (window − 1)/2 samples).
  int kalman_order = 2;
  double jerk_psd = 2e-8;
  // A second, wider differentiator for the estimate of k alone: less lag, so the slope is not
  // shrunk by the filter's response at the fringe's frequency, and its larger noise is taken
  // out of the regression exactly (rate_noise_variance).
  double k_jerk_psd = 2e-5;
  int window_samples = 61;
  double interval_s = 1.0;
  // Samples of a pass before its derivative is used (the filter settling).
  int settle_samples = 20;
  // The C/N0 noise and resolution the software assumes (the receiver's data sheet): the
  // differentiator's measurement noise, σ² = (A₁² + A₂²)(ln 10 / 20)² (σ_dB² + res²/12).
  double cn0_noise_db = 0.3;
  double cn0_resolution_db = 0.25;
  // Fixed scaling (the paper's): Δψ̂ = ±(dΔA/dt) / k_abs, + while the elevation rises.
  double k_abs = 1.0;  // √Hz s⁻¹ per rad
  // Automatic: the rolling regression of the residual on the derivative, per satellite.
  int regression_samples = 900;
  // The derivative and the residual are low-passed alike before the regression, by a
  // first-order filter of this time constant (0: none): y = a x + c holds between the filtered
  // series as between the raw ones, with less of the residual's white noise (the receiver's,
  // several degrees), so that the correlation measures the relation rather than the noise.
  // The correction uses this epoch's raw derivative, times the slope of a third regression of
  // the raw residuals on the raw derivative: the LS predictor from the noisy derivative.
  double smoothing_s = 30.0;
  SnrClassifier classifier;
  // Which regression gives the correction: `joint`, all satellites' raw residuals at once with
  // the LS projection modelled (JointRegression; 61 % of the multipath removed on the
  // single-reflector scenario against 52 %), or `per_satellite`, each satellite's residual
  // (over its redundancy number) on its raw derivative over the window. With `joint`, the
  // per-satellite regressions (the regions, k) learn from residuals with the modelled leak of
  // the other satellites put back, and the regions' regressor is the joint estimate.
  SnrRegression regression = SnrRegression::joint;
  // The joint regression's memory: the time constant of its exponential forgetting, epochs.
  double joint_memory_samples = 300.0;
  // The joint regression also on the derivative's own rate (the differentiator's third state):
  // the causal derivative lags the fringe, and x(t − τ) ≈ x − τ ẋ, so that the regression
  // learns the lead it needs (Kalman derivative only).
  bool lead = true;
  // In R2, subtract the fitted offset too. Off by default: the offset of a residual carries
  // the LS attitude's own slow error (−h_j δθ, over the redundancy number), and subtracting it
  // lowered each satellite's multipath a little further but made the attitude worse
  // (measured on the three SNR scenarios; results/studies.md).
  bool compensate_offset = false;
};

// What the software knows of one observation's SNR pipeline this epoch.
struct SnrObservation {
  double differential_amplitude = 0.0;  // √Hz
  bool rate_valid = false;
  double rate = 0.0;          // dΔA/dt, √Hz/s
  double acceleration = 0.0;  // d²ΔA/dt², √Hz/s² (the Kalman differentiator's)
  // The wider differentiator's rate and its error's variance from the C/N0 noise (for k).
  double k_rate = 0.0;
  double k_rate_noise_variance = 0.0;
  SnrRegion region = SnrRegion::none;
  // The window's fit on the low-passed pairs (automatic scaling): the region and R2's offset.
  RegressionFit fit;
  // The correction's slope on the derivative (cycles per √Hz/s): the joint regression's, or
  // (per_satellite) that of the raw residuals on the raw derivative, the least-squares
  // predictor from the noisy derivative, its attenuation included.
  double correction_slope = 0.0;
  // The joint regression's multipath estimate from this epoch's derivative, whatever the
  // region (0: none): what the LS solution absorbed of it is put back into the residuals that
  // the per-satellite regressions learn from (learn()).
  double model_cycles = 0.0;
  bool modelled = false;  // the joint regression held enough pairs of it to give one
  // k from the raw pairs with the derivative's noise taken out (slope_deattenuated): |k| =
  // 1 / (2π |slope|), √Hz s⁻¹ per rad (0: none), and the signed slope it comes from.
  double k_abs = 0.0;
  double k_slope = 0.0;
  double correction_cycles = 0.0;  // subtracted from the phase (0: none)
  // The residual the regression learned from this epoch (NaN: none), cycles.
  double residual_cycles = std::numeric_limits<double>::quiet_NaN();
  bool elevation_rising = false;
  // method: reflector_model: what the reflector model made of it.
  ReflectorPrediction reflector;
};

// The per-satellite pipeline in the receiver software, by PRN. Each epoch: observe() on every
// observation (the derivative needs every sample); correct() on those the LS solution uses,
// from each satellite's regression over the pairs before this epoch; then learn() with this
// epoch's residuals (NaN: none), which the next epochs' corrections use.
class SnrCompensator {
 public:
  explicit SnrCompensator(const SnrConfig& config);
  void observe(double t_s, const GpsMeasurements& gps,
               std::array<SnrObservation, kMaxTrackedSatellites>& out);
  // Region, fit and correction per used observation; returns the number corrected.
  int correct(const GpsMeasurements& gps, const std::array<bool, kMaxTrackedSatellites>& used,
              std::array<SnrObservation, kMaxTrackedSatellites>& out) const;
  // The LS residuals (raw: NaN where none) and the solution's geometry; the residual the
  // per-satellite regressions learn from (over its redundancy number, with the joint
  // regression's modelled leak put back) goes into out[j].residual_cycles (NaN: none).
  void learn(const GpsMeasurements& gps,
             const std::array<double, kMaxTrackedSatellites>& residual_cycles,
             const SnrLsGeometry& geometry, std::array<SnrObservation, kMaxTrackedSatellites>& out);
  // Whether learn() has anything to learn (the automatic scaling's regressions).
  bool learns() const { return config_.scaling == SnrScaling::automatic; }

 private:
  struct Satellite {
    explicit Satellite(const SnrConfig& c)
        : kalman(c.jerk_psd, c.kalman_order),
          kalman_k(c.k_jerk_psd, c.kalman_order),
          window(static_cast<std::size_t>(c.window_samples), c.interval_s),
          regression(static_cast<std::size_t>(c.regression_samples)),
          raw_regression(static_cast<std::size_t>(c.regression_samples)),
          predictor_regression(static_cast<std::size_t>(c.regression_samples)) {}
    std::uint32_t pass = 0;
    bool tracking = false;
    int samples = 0;
    double last_t_s = 0.0;
    double last_elevation = 0.0;
    bool rising = false;
    bool smoothed = false;  // the filtered pair below holds a value
    double smooth_x = 0.0, smooth_y = 0.0, smooth_t_s = 0.0;
    KalmanDifferentiator kalman;
    KalmanDifferentiator kalman_k;  // the wider one, for k
    CausalSlope window;
    RollingRegression regression;            // low-passed pairs: the regions
    RollingRegression raw_regression;        // raw pairs of the wider derivative: k
    RollingRegression predictor_regression;  // raw pairs of this derivative: the correction
  };
  // The joint regression's terms for an observation (the last, 1, for its offset).
  std::array<double, JointRegression::kMaxTerms> terms(const SnrObservation& r) const;
  SnrConfig config_;
  std::vector<Satellite> satellites_;     // by PRN
  std::optional<JointRegression> joint_;  // automatic scaling with regression: joint only
};

}  // namespace gpsatt
