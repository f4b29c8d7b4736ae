// Identification of the multipath generator G_mp(z) = b / (z − a) from an attitude-error (or
// phase-error) series: Welch PSD (FFTW), a fit of the first-order model to it, the AR(1) fit
// by the lag-one autocorrelation for comparison, the frequency rescaling of the paper (ground
// data reused in orbit, × 14), and the stationarity check of the paper's Fig. 11.
#pragma once

#include <span>
#include <vector>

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
FirstOrderWhiteFit fit_first_order_plus_white_psd(const PowerSpectrum& psd, double sample_time_s);
FirstOrderFit fit_ar1(std::span<const double> x);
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
