// The boundary between the truth models and the software under test.
//
// Everything the receiver and flight software learn about the world reaches them through
// MeasurementRecord, the record a real receiver and its sensors would put out at one epoch.
// This is the only models/ header that estimators/ may include (the build checks it).
#pragma once

#include <cstdint>

namespace gpsatt {

// Simulation time: an integer count of nanoseconds since the start of the scenario, so that
// epochs k * T never drift however long the run (86400 s is 8.64e13 ns, far inside int64).
using TimeNs = std::int64_t;
inline constexpr TimeNs kNanosecondsPerSecond = 1'000'000'000;

// Division (correctly rounded) rather than multiplication by 1e-9 (two roundings).
constexpr double to_seconds(TimeNs t) {
  return static_cast<double>(t) / static_cast<double>(kNanosecondsPerSecond);
}

// What the attitude sensor reports: the single-axis angle and, for sensors that have one
// (a rate gyro), the rate. The angle is the paper's "attitude + white noise" feedback.
struct AttitudeSensorSample {
  double theta_rad = 0.0;
  double omega_rad_s = 0.0;
  bool has_rate = false;
};

struct MeasurementRecord {
  TimeNs t_ns = 0;
  AttitudeSensorSample attitude;
};

}  // namespace gpsatt
