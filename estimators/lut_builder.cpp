#include "estimators/lut_builder.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace gpsatt {

std::vector<double> fir_lowpass(const FirConfig& config, double interval_s) {
  if (config.order < 2 || config.order % 2 != 0) {
    throw std::invalid_argument("FIR order must be even and at least 2");
  }
  const double fc = config.cutoff_hz * interval_s;  // cycles per sample
  if (!(fc > 0.0) || fc >= 0.5) {
    throw std::invalid_argument("FIR cut-off must lie between 0 and the Nyquist frequency");
  }
  const int m = config.order;
  std::vector<double> taps(static_cast<std::size_t>(m + 1));
  constexpr double pi = std::numbers::pi;
  double sum = 0.0;
  for (int n = 0; n <= m; ++n) {
    const double k = n - 0.5 * m;
    const double sinc = k == 0.0 ? 2.0 * fc : std::sin(2.0 * pi * fc * k) / (pi * k);
    const double phase = 2.0 * pi * n / m;
    double w = 1.0;
    switch (config.window) {
      case FirWindow::rectangular:
        break;
      case FirWindow::hann:
        w = 0.5 - 0.5 * std::cos(phase);
        break;
      case FirWindow::hamming:
        w = 0.54 - 0.46 * std::cos(phase);
        break;
      case FirWindow::blackman:
        w = 0.42 - 0.5 * std::cos(phase) + 0.08 * std::cos(2.0 * phase);
        break;
    }
    taps[static_cast<std::size_t>(n)] = sinc * w;
    sum += sinc * w;
  }
  for (double& t : taps) t /= sum;
  return taps;
}

void zero_phase_filter(std::span<const double> taps, std::span<const double> in,
                       std::span<double> out) {
  const std::size_t m = taps.size() - 1, half = m / 2, n = in.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (i < half || i + half >= n) {
      out[i] = std::numeric_limits<double>::quiet_NaN();
      continue;
    }
    double y = 0.0;
    const double* x = in.data() + (i - half);
    for (std::size_t k = 0; k <= m; ++k) y += taps[k] * x[k];
    out[i] = y;
  }
}

LutBuilder::LutBuilder(const FirConfig& fir, double interval_s)
    : taps_(fir_lowpass(fir, interval_s)) {}

void LutBuilder::add_pass(std::span<const double> azimuth_rad,
                          std::span<const double> elevation_rad,
                          std::span<const double> residual_cycles) {
  const std::size_t n = residual_cycles.size();
  filtered_.resize(n);
  zero_phase_filter(taps_, residual_cycles, filtered_);
  ++passes_;
  for (std::size_t i = 0; i < n; ++i) {
    if (std::isnan(filtered_[i])) {
      ++dropped_;
      continue;
    }
    samples_.push_back({azimuth_rad[i], elevation_rad[i], filtered_[i]});
  }
}

MultipathTable LutBuilder::build(double cell_deg, int min_samples) const {
  MultipathTable table(cell_deg);
  const std::size_t cells = static_cast<std::size_t>(table.azimuth_cells()) *
                            static_cast<std::size_t>(table.elevation_cells());
  std::vector<double> sum(cells, 0.0);
  std::vector<int> count(cells, 0);
  for (const LutSample& s : samples_) {
    const std::size_t k = static_cast<std::size_t>(table.elevation_index(s.elevation_rad)) *
                              static_cast<std::size_t>(table.azimuth_cells()) +
                          static_cast<std::size_t>(table.azimuth_index(s.azimuth_rad));
    sum[k] += s.value_cycles;
    ++count[k];
  }
  for (int j = 0; j < table.elevation_cells(); ++j) {
    for (int i = 0; i < table.azimuth_cells(); ++i) {
      const std::size_t k =
          static_cast<std::size_t>(j) * static_cast<std::size_t>(table.azimuth_cells()) +
          static_cast<std::size_t>(i);
      if (count[k] >= min_samples && count[k] > 0) {
        table.set(i, j, sum[k] / count[k], count[k]);
      } else {
        table.set(i, j, std::numeric_limits<double>::quiet_NaN(), count[k]);
      }
    }
  }
  return table;
}

}  // namespace gpsatt
