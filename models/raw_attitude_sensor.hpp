// The statistical raw-attitude source for quick filter studies: raw = truth + x_mp + white,
// x_mp from the paper's first-order generator G_mp (and/or a recorded error stream).
#pragma once

#include <optional>

#include "models/measurement_record.hpp"
#include "models/multipath.hpp"
#include "models/random_streams.hpp"

namespace gpsatt {

struct RawAttitudeSensorParams {
  Ar1Params multipath{0.98, 0.0};  // b in rad
  double white_noise_std_rad = 0.0;
  std::optional<RecordedStream> recorded;
};

class RawAttitudeSensor {
 public:
  RawAttitudeSensor(const RawAttitudeSensorParams& params, StreamKey key);
  // The raw attitude at t; `multipath_rad` receives the coloured part (truth, for recording).
  RawAttitudeSample measure(double t_s, double truth_theta_rad, double& multipath_rad);

 private:
  RawAttitudeSensorParams params_;
  Ar1Process process_;
  RandomStream multipath_stream_;
  RandomStream white_stream_;
  bool started_ = false;
};

}  // namespace gpsatt
