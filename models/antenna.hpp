// The two GPS antennas: positions in the body frame, mask, gain pattern, line bias.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>

namespace gpsatt {

struct AntennaParams {
  // Positions in the body (table) frame, m; the baseline is antenna 1 minus antenna 2.
  std::array<Eigen::Vector3d, 2> position_body = {Eigen::Vector3d(0.5, 0.0, 0.0),
                                                  Eigen::Vector3d(-0.5, 0.0, 0.0)};
  double elevation_mask_rad = 10.0 * 3.14159265358979323846 / 180.0;  // about the boresight
  double cn0_zenith_dbhz = 50.0;
  // Gain relative to the boresight: G(el) = −roll_off (1 − sin el), el the angle above the
  // antenna plane (negative below it), so −roll_off at the horizon and −2 roll_off at nadir.
  double gain_roll_off_db = 10.0;
  double line_bias_m = 0.0;  // differential line bias, added to antenna 1 − antenna 2

  Eigen::Vector3d baseline_body() const { return position_body[0] - position_body[1]; }
  double gain_db(double sin_elevation) const { return -gain_roll_off_db * (1.0 - sin_elevation); }
  // Amplitude gain (linear), for a direction with the given sine of elevation above the plane.
  double amplitude_gain(double sin_elevation) const {
    return std::exp(gain_db(sin_elevation) * (2.302585092994046 / 20.0));  // 10^(G/20)
  }
};

}  // namespace gpsatt
