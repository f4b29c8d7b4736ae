// Identification of the multipath generator G_mp(z) = b / (z − a) from an attitude-error (or
// phase-error) series: Welch PSD (FFTW), a fit of the first-order model to it, the AR(1) fit
// by the lag-one autocorrelation for comparison, the frequency rescaling of the paper (ground
// data reused in orbit, × 14), and the stationarity check of the paper's Fig. 11.
#pragma once

#include <array>
#include <span>
#include <string_view>
#include <vector>

#include "estimators/enum_names.hpp"

namespace gpsatt {

struct PowerSpectrum {
  std::vector<double> frequency_hz;
  std::vector<double> density;  // one-sided, units² / Hz
  int segments = 0;
};

// Hann window, 50 % overlap, each segment's mean removed; the DC bin is left out.
PowerSpectrum welch_psd(std::span<const double> x, double sample_time_s, int segment_length);

// One-sided PSD of x(k+1) = a x(k) + b e(k): S(f) = 2 T b² / (1 − 2 a cos 2πfT + a²).
double first_order_psd(double a, double b, double frequency_hz, double sample_time_s);

struct FirstOrderFit {
  double a = 0.0;
  double b = 0.0;
  double sigma = 0.0;  // b / √(1 − a²)
};

// Least squares on log S over the bins up to `max_frequency_hz` (0: all).
FirstOrderFit fit_first_order_psd(const PowerSpectrum& psd, double sample_time_s,
                                  double max_frequency_hz = 0.0);
// The first-order model plus a white floor, S = 2T b² / (1 − 2a cos 2πfT + a²) + 2T w²: for each
// a the two powers follow by least squares on the relative misfit, then a by a 1-D search.
struct FirstOrderWhiteFit {
  FirstOrderFit coloured;
  double white_std = 0.0;
};
// Two misfits: `relative`, least squares on (S_model − S) / S_model, linear in the powers for
// a given a; `log`, least squares on log S_model − log S, as fit_first_order_psd does.
enum class PsdMisfit { relative, log };
FirstOrderWhiteFit fit_first_order_plus_white_psd(const PowerSpectrum& psd, double sample_time_s,
                                                  PsdMisfit misfit = PsdMisfit::relative);

// The same model fitted in the time domain by exact maximum likelihood: x(k+1) = a x(k) + b e(k),
// y(k) = x(k) + w v(k) (an ARMA(1,1) process), its Gaussian likelihood from a scalar Kalman
// filter started at the stationary variance, the series' mean removed, the scale concentrated
// out, (a, w²/b²) by nested golden-section searches about `start` (a PSD fit). `with_white`
// false fits w = 0, the AR(1) maximum likelihood. log_likelihood is the maximised one.
struct FirstOrderWhiteMlFit {
  FirstOrderWhiteFit fit;
  double log_likelihood = 0.0;
};
FirstOrderWhiteMlFit fit_first_order_plus_white_ml(std::span<const double> x,
                                                   const FirstOrderWhiteFit& start,
                                                   bool with_white = true);
FirstOrderFit fit_ar1(std::span<const double> x);

// Every fit of both models to one error series, and the model the data support: first order
// plus a white floor where BIC on the exact likelihood favours it (2 Δlog L > log n, one
// parameter more), first order alone otherwise; `top` is that model as fitted by `estimator`
// (for first order alone the PSD estimators give the log-misfit fit).
enum class GeneratorEstimator { ml, psd_relative, psd_log };
inline constexpr std::array<EnumName<GeneratorEstimator>, 3> kGeneratorEstimatorNames = {
    {{GeneratorEstimator::ml, "ml"},
     {GeneratorEstimator::psd_relative, "psd_relative"},
     {GeneratorEstimator::psd_log, "psd_log"}}};
// The estimator of that name, or std::invalid_argument listing the names.
GeneratorEstimator generator_estimator_named(std::string_view name);
struct GeneratorIdentification {
  PowerSpectrum psd;
  FirstOrderFit psd_log_first_order;
  FirstOrderFit ar1_lag_one;
  FirstOrderWhiteFit psd_relative_white;
  FirstOrderWhiteFit psd_log_white;
  FirstOrderWhiteMlFit ml_white;
  FirstOrderWhiteMlFit ml_first_order;
  double bic_difference = 0.0;  // BIC(first order) − BIC(with white): > 0 favours the white floor
  bool white = false;
  FirstOrderWhiteFit top;
};
GeneratorIdentification identify_generator(std::span<const double> x, double sample_time_s,
                                           int welch_segment, GeneratorEstimator estimator);
// The same process with its frequencies scaled by `factor`: a' = a^factor, σ kept.
FirstOrderFit rescale_frequency(const FirstOrderFit& fit, double factor);

struct StationarityCheck {
  std::vector<PowerSpectrum> segments;
  // Largest spread between segments of the PSD averaged over each octave band, dB.
  double max_band_spread_db = 0.0;
};
StationarityCheck stationarity(std::span<const double> x, double sample_time_s,
                               int samples_per_segment, int fft_length);

}  // namespace gpsatt
