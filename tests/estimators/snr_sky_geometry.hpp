// The geometry of a single-axis LS solution for the SNR tests: five satellites (and subsets),
// with the projection P = I − H (HᵀH)⁻¹ Hᵀ formed from H itself (Eigen), not from the code's
// coupling.
#pragma once

#include <Eigen/LU>
#include <array>
#include <cmath>
#include <cstddef>
#include <numbers>

#include "estimators/snr_regression.hpp"

namespace gpsatt_test {

inline constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Five satellites of a single-axis solution with the line bias: H's rows (h_j, 1), h_j the
// phase's partial in cycles per rad (a 1 m baseline, 5.26 cycles per rad, times the sine of
// each line of sight's angle to it).
template <std::size_t N>
struct SkyGeometry {
  static constexpr int kSatellites = static_cast<int>(N);
  std::array<int, N> prn{};
  std::array<std::size_t, N> index{};
  gpsatt::SnrLsGeometry ls;
  // P = I − H (HᵀH)⁻¹ Hᵀ formed here from H itself (Eigen), not from the code's coupling.
  Eigen::Matrix<double, kSatellites, kSatellites> projection;
  SkyGeometry(const std::array<double, N>& angle, const std::array<int, N>& prns, bool with_bias)
      : prn(prns) {
    ls.with_bias = with_bias;
    ls.n11 = with_bias ? kSatellites : 1.0;
    Eigen::Matrix<double, kSatellites, Eigen::Dynamic> h(kSatellites, with_bias ? 2 : 1);
    for (std::size_t j = 0; j < N; ++j) {
      index[j] = j;
      const double hj = 5.26 * std::sin(angle[j]);
      ls.h[j] = hj;
      ls.n00 += hj * hj;
      if (with_bias) ls.n01 += hj;
      h(static_cast<Eigen::Index>(j), 0) = hj;
      if (with_bias) h(static_cast<Eigen::Index>(j), 1) = 1.0;
    }
    const Eigen::MatrixXd n = h.transpose() * h;
    projection = Eigen::Matrix<double, kSatellites, kSatellites>::Identity() -
                 h * n.inverse() * h.transpose();
  }
  // The LS residuals of errors e: P e.
  std::array<double, N> residuals(const std::array<double, N>& e) const {
    const Eigen::Map<const Eigen::Matrix<double, kSatellites, 1>> in(e.data());
    std::array<double, N> r{};
    Eigen::Map<Eigen::Matrix<double, kSatellites, 1>>(r.data()) = projection * in;
    return r;
  }
};

inline constexpr std::array<double, 5> kAngles = {-1.1, -0.35, 0.2, 0.8, 1.3};
struct Geometry : SkyGeometry<5> {
  explicit Geometry(bool with_bias = true)
      : SkyGeometry<5>(kAngles, {3, 7, 12, 21, 30}, with_bias) {}
};

}  // namespace gpsatt_test
