#include "estimators/multipath_table.hpp"

#include <algorithm>
#include <numbers>
#include <stdexcept>

namespace gpsatt {
namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}  // namespace

bool MultipathTable::valid_cell_deg(double cell_deg) {
  if (!(cell_deg >= 0.1) || cell_deg > 90.0) return false;
  const double cells = 180.0 / cell_deg;
  return std::abs(cells - std::round(cells)) < 1e-9 * cells;
}

namespace {
int cells_over(double cell_deg, double span_deg) {
  if (!MultipathTable::valid_cell_deg(cell_deg)) {
    throw std::invalid_argument("look-up table cell size must lie in [0.1, 90] deg and divide 180");
  }
  return static_cast<int>(std::lround(span_deg / cell_deg));
}
}  // namespace

MultipathTable::MultipathTable(double cell_deg)
    : cell_deg_(cell_deg),
      n_azimuth_(cells_over(cell_deg, 360.0)),
      n_elevation_(cells_over(cell_deg, 180.0)),
      values_(static_cast<std::size_t>(n_azimuth_) * static_cast<std::size_t>(n_elevation_),
              std::numeric_limits<double>::quiet_NaN()),
      samples_(values_.size(), 0) {}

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
  // track fills a band of cells, so a corner across it is often empty). The gradient: the
  // bilinear one where all four corners hold a value; else each direction's differences over
  // the edges whose two ends hold one, weighted as bilinear weights them (the quotient rule's
  // gradient of the renormalised surface grows without bound next to an empty corner).
  const int ci[4] = {i0, i1, i0, i1}, cj[4] = {j0, j0, j1, j1};
  const double w[4] = {(1.0 - fu) * (1.0 - fv), fu * (1.0 - fv), (1.0 - fu) * fv, fu * fv};
  bool present[4];
  double x[4];
  double num = 0.0, den = 0.0;
  for (int k = 0; k < 4; ++k) {
    present[k] = has(ci[k], cj[k]);
    x[k] = present[k] ? value(ci[k], cj[k]) : 0.0;
    if (!present[k]) continue;
    num += w[k] * x[k];
    den += w[k];
  }
  if (den > 1e-12) {
    // Azimuth edges (0,1) at weight 1 − fv and (2,3) at fv; elevation edges (0,2), (1,3).
    const auto edges = [&](int a0, int a1, double wa, int b0, int b1, double wb) {
      double sum = 0.0, weight = 0.0;
      if (present[a0] && present[a1]) sum += wa * (x[a1] - x[a0]), weight += wa;
      if (present[b0] && present[b1]) sum += wb * (x[b1] - x[b0]), weight += wb;
      return weight > 0.0 ? sum / weight : 0.0;
    };
    // With all four present the weights sum to 1 and this is the bilinear gradient exactly.
    out.d_azimuth = edges(0, 1, 1.0 - fv, 2, 3, fv) / cell_rad;
    out.d_elevation = clamped ? 0.0 : edges(0, 2, 1.0 - fu, 1, 3, fu) / cell_rad;
    if (mode == LutInterpolation::bilinear) {
      out.found = true;
      out.value_cycles = num / den;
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
