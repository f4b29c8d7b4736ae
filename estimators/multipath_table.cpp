#include "estimators/multipath_table.hpp"

#include <algorithm>
#include <numbers>
#include <stdexcept>

namespace gpsatt {
namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}  // namespace

MultipathTable::MultipathTable(double cell_deg)
    : cell_deg_(cell_deg),
      n_azimuth_(static_cast<int>(std::ceil(360.0 / cell_deg - 1e-9))),
      n_elevation_(static_cast<int>(std::ceil(180.0 / cell_deg - 1e-9))),
      values_(static_cast<std::size_t>(n_azimuth_) * static_cast<std::size_t>(n_elevation_),
              std::numeric_limits<double>::quiet_NaN()),
      samples_(values_.size(), 0) {
  if (!(cell_deg > 0.0) || cell_deg > 90.0) {
    throw std::invalid_argument("look-up table cell size must be in (0, 90] deg");
  }
}

int MultipathTable::azimuth_index(double azimuth_rad) const {
  double a = std::fmod(azimuth_rad / kDeg, 360.0);
  if (a < 0.0) a += 360.0;
  return std::min(static_cast<int>(a / cell_deg_), n_azimuth_ - 1);
}

int MultipathTable::elevation_index(double elevation_rad) const {
  const double e = std::clamp(elevation_rad / kDeg + 90.0, 0.0, 180.0);
  return std::min(static_cast<int>(e / cell_deg_), n_elevation_ - 1);
}

void MultipathTable::set(int i_azimuth, int i_elevation, double value_cycles, int samples) {
  values_[flat(i_azimuth, i_elevation)] = value_cycles;
  samples_[flat(i_azimuth, i_elevation)] = samples;
}

LutLookup MultipathTable::lookup(double azimuth_rad, double elevation_rad,
                                 LutInterpolation mode) const {
  LutLookup out;
  // Coordinates in cells, with cell centres at integers.
  double a = std::fmod(azimuth_rad / kDeg, 360.0);
  if (a < 0.0) a += 360.0;
  const double u = a / cell_deg_ - 0.5;
  const double v = std::clamp(elevation_rad / kDeg + 90.0, 0.0, 180.0) / cell_deg_ - 0.5;
  const int i0_raw = static_cast<int>(std::floor(u));
  const double fu = u - i0_raw;
  const int i0 = (i0_raw % n_azimuth_ + n_azimuth_) % n_azimuth_;
  const int i1 = (i0 + 1) % n_azimuth_;
  int j0 = static_cast<int>(std::floor(v));
  double fv = v - j0;
  int j1 = j0 + 1;
  bool clamped = false;
  if (j0 < 0) {
    j0 = j1 = 0;
    fv = 0.0;
    clamped = true;
  } else if (j1 > n_elevation_ - 1) {
    j0 = j1 = n_elevation_ - 1;
    fv = 0.0;
    clamped = true;
  }
  const double cell_rad = cell_deg_ * kDeg;
  // Bilinear over the corners that hold a value, the weights renormalised over them (a survey
  // track fills a band of cells, so a corner across it is often empty): V = Σ w v / Σ w, and
  // its gradient by the quotient rule, ∂V = (∂N − V ∂D) / D.
  const int ci[4] = {i0, i1, i0, i1}, cj[4] = {j0, j0, j1, j1};
  const double w[4] = {(1.0 - fu) * (1.0 - fv), fu * (1.0 - fv), (1.0 - fu) * fv, fu * fv};
  const double w_u[4] = {-(1.0 - fv), 1.0 - fv, -fv, fv};
  const double w_v[4] = {-(1.0 - fu), -fu, 1.0 - fu, fu};
  double num = 0.0, den = 0.0, num_u = 0.0, den_u = 0.0, num_v = 0.0, den_v = 0.0;
  for (int k = 0; k < 4; ++k) {
    if (!has(ci[k], cj[k])) continue;
    const double x = value(ci[k], cj[k]);
    num += w[k] * x;
    den += w[k];
    num_u += w_u[k] * x;
    den_u += w_u[k];
    num_v += w_v[k] * x;
    den_v += w_v[k];
  }
  if (den > 1e-12) {
    const double v_hat = num / den;
    out.d_azimuth = (num_u - v_hat * den_u) / den / cell_rad;
    out.d_elevation = clamped ? 0.0 : (num_v - v_hat * den_v) / den / cell_rad;
    if (mode == LutInterpolation::bilinear) {
      out.found = true;
      out.value_cycles = v_hat;
      return out;
    }
  }
  // The direction's own cell (nearest mode, or bilinear with no corner filled).
  const int i = azimuth_index(azimuth_rad), j = elevation_index(elevation_rad);
  if (!has(i, j)) return LutLookup{};
  out.found = true;
  out.value_cycles = value(i, j);
  return out;
}

double MultipathTable::mean_adjacent_difference_cycles(long* pairs) const {
  double sum = 0.0;
  long n = 0;
  for (int j = 0; j < n_elevation_; ++j) {
    for (int i = 0; i < n_azimuth_; ++i) {
      if (!has(i, j)) continue;
      const int right = (i + 1) % n_azimuth_;
      if (right != i && has(right, j)) {
        sum += std::abs(value(right, j) - value(i, j));
        ++n;
      }
      if (j + 1 < n_elevation_ && has(i, j + 1)) {
        sum += std::abs(value(i, j + 1) - value(i, j));
        ++n;
      }
    }
  }
  if (pairs != nullptr) *pairs = n;
  return n > 0 ? sum / static_cast<double>(n) : std::numeric_limits<double>::quiet_NaN();
}

int MultipathTable::filled_cells() const {
  return static_cast<int>(
      std::count_if(values_.begin(), values_.end(), [](double x) { return !std::isnan(x); }));
}

}  // namespace gpsatt
