// The multipath look-up table of the receiver software: the expected differential-phase error
// (cycles) as a function of the direction of arrival in the antenna frame, on a uniform
// azimuth × elevation grid (the paper's "hemisphere with latitude and longitude lines").
//
// Cells: azimuth [0, 360) deg from the antenna frame's y axis towards x, elevation [−90, 90]
// deg above its x–y plane, both in steps of cell_deg. A cell is empty (NaN) when the survey
// gave it too few samples. Lookups are nearest-cell or bilinear between cell centres (azimuth
// wraps around, elevation is clamped at the ends); either returns the bilinear surface's
// gradient too, which the convergence bound of the iterative compensation needs.
#pragma once

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "estimators/enum_names.hpp"

namespace gpsatt {

enum class LutInterpolation { nearest, bilinear };
inline constexpr std::array<EnumName<LutInterpolation>, 2> kLutInterpolationNames = {
    {{LutInterpolation::nearest, "nearest"}, {LutInterpolation::bilinear, "bilinear"}}};

struct LutLookup {
  bool found = false;  // false: the direction's cell (or all its neighbours) is empty
  double value_cycles = 0.0;
  // ∂value/∂azimuth and ∂value/∂elevation, cycles per rad (zero where a neighbour is empty).
  double d_azimuth = 0.0;
  double d_elevation = 0.0;
};

class MultipathTable {
 public:
  // cell_deg in [0.1, 90] deg and dividing 180 (so the grid is uniform all round); else
  // std::invalid_argument.
  explicit MultipathTable(double cell_deg);
  static bool valid_cell_deg(double cell_deg);

  double cell_deg() const { return cell_deg_; }
  int azimuth_cells() const { return n_azimuth_; }
  int elevation_cells() const { return n_elevation_; }

  // Cell indices of a direction (azimuth wrapped, elevation clamped).
  int azimuth_index(double azimuth_rad) const;
  int elevation_index(double elevation_rad) const;

  bool has(int i_azimuth, int i_elevation) const {
    return !std::isnan(values_[flat(i_azimuth, i_elevation)]);
  }
  double value(int i_azimuth, int i_elevation) const {
    return values_[flat(i_azimuth, i_elevation)];
  }
  int samples(int i_azimuth, int i_elevation) const {
    return samples_[flat(i_azimuth, i_elevation)];
  }
  void set(int i_azimuth, int i_elevation, double value_cycles, int samples);

  LutLookup lookup(double azimuth_rad, double elevation_rad, LutInterpolation mode) const;

  // Mean |difference| between the values of cells that share a side (both non-empty), and the
  // number of such pairs: the paper's measure of how fast the table varies.
  double mean_adjacent_difference_cycles(long* pairs = nullptr) const;
  int filled_cells() const;

  // Free text about where the table came from (written into the file's header).
  std::vector<std::string> provenance;

 private:
  std::size_t flat(int i_azimuth, int i_elevation) const {
    return static_cast<std::size_t>(i_elevation) * static_cast<std::size_t>(n_azimuth_) +
           static_cast<std::size_t>(i_azimuth);
  }
  double cell_deg_;
  int n_azimuth_;
  int n_elevation_;
  std::vector<double> values_;  // NaN: empty
  std::vector<int> samples_;
};

}  // namespace gpsatt
