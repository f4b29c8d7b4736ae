// Building the multipath look-up table from a survey: per satellite pass, the residual of the
// differential phase against the attitude the software knows (the fixed survey attitude),
// low-passed by a zero-phase FIR to remove the receiver noise, then averaged per cell of the
// direction of arrival in the antenna frame.
//
// Zero phase: the FIR is a symmetric windowed sinc applied centred (y[n] = Σ h[k] x[n + k −
// M/2]), so its phase is exactly zero at every frequency; the first and last M/2 samples of a
// pass, where the kernel would reach outside it, are dropped. Written here rather than with
// FFTW: the passes are short (hours at 1 Hz), the direct sum costs about a second for four
// days, and dropping the edges is simpler to state than an FFT's padding.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "estimators/enum_names.hpp"
#include "estimators/multipath_table.hpp"

namespace gpsatt {

enum class FirWindow { rectangular, hann, hamming, blackman };
inline constexpr std::array<EnumName<FirWindow>, 4> kFirWindowNames = {
    {{FirWindow::rectangular, "rectangular"},
     {FirWindow::hann, "hann"},
     {FirWindow::hamming, "hamming"},
     {FirWindow::blackman, "blackman"}}};
constexpr const char* to_string(FirWindow window) { return name_of(kFirWindowNames, window); }

struct FirConfig {
  double cutoff_hz = 0.01;
  int order = 600;  // taps − 1, even
  FirWindow window = FirWindow::hamming;
};

// The low-pass taps for samples every interval_s, summing to 1 (unit gain at 0 Hz).
std::vector<double> fir_lowpass(const FirConfig& config, double interval_s);

// Centred convolution: out[n] for n in [M/2, size − M/2), the rest NaN. out.size() == in.size().
void zero_phase_filter(std::span<const double> taps, std::span<const double> in,
                       std::span<double> out);

// One filtered sample: a direction in the antenna frame and its low-passed residual.
struct LutSample {
  double azimuth_rad = 0.0;
  double elevation_rad = 0.0;
  double value_cycles = 0.0;
};

class LutBuilder {
 public:
  LutBuilder(const FirConfig& fir, double interval_s);

  // One pass of one satellite: samples at a uniform interval, index for index.
  void add_pass(std::span<const double> azimuth_rad, std::span<const double> elevation_rad,
                std::span<const double> residual_cycles);

  // The table at one cell size: each cell with at least min_samples samples holds their mean.
  MultipathTable build(double cell_deg, int min_samples) const;

  const std::vector<LutSample>& samples() const { return samples_; }
  long passes() const { return passes_; }
  long dropped_samples() const { return dropped_; }

 private:
  std::vector<double> taps_;
  std::vector<LutSample> samples_;
  std::vector<double> filtered_;  // scratch
  long passes_ = 0;
  long dropped_ = 0;
};

}  // namespace gpsatt
