// The boundary between the truth models and the software under test.
//
// Everything the receiver and flight software learn about the world reaches them through
// MeasurementRecord, the record a real receiver and its sensors would put out at one epoch.
// This is the only models/ header that estimators/ may include (the build checks it).
// Fixed capacity, so that filling it allocates nothing.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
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

// GPS L1: c / 1575.42 MHz. The record's phases are in cycles of this wavelength.
inline constexpr double kSpeedOfLightMps = 299792458.0;
inline constexpr double kL1FrequencyHz = 1575.42e6;
inline constexpr double kL1WavelengthM = kSpeedOfLightMps / kL1FrequencyHz;

// The record's C/N0 is in dB-Hz; an amplitude's relative change per dB is ln 10 / 20.
inline constexpr double kLnAmplitudePerDb = 0.11512925464970229;

// What the attitude sensor reports: the single-axis angle and, for sensors that have one
// (a rate gyro), the rate. The angle is the paper's "attitude + white noise" feedback.
struct AttitudeSensorSample {
  double theta_rad = 0.0;
  double omega_rad_s = 0.0;
  bool has_rate = false;
};

// Azimuth (from the frame's y axis, north on the ground, towards x) and elevation (above its
// x–y plane) of a unit direction.
inline double azimuth_of(const Eigen::Vector3d& u) { return std::atan2(u.x(), u.y()); }
inline double elevation_of(const Eigen::Vector3d& u) {
  return std::asin(std::clamp(u.z(), -1.0, 1.0));
}

// One tracked satellite, as the two-antenna receiver reports it.
struct GpsObservation {
  int prn = 0;
  // Counts the passes of this PRN: a new value means tracking restarted (new ambiguity).
  std::uint32_t pass = 0;
  // Line of sight (unit vector towards the satellite) in the reference frame (ENU on the
  // ground facility, LVLH in orbit), as the receiver computes it from the almanac and its
  // own position.
  Eigen::Vector3d line_of_sight = Eigen::Vector3d::Zero();
  // Differential carrier phase, antenna 1 minus antenna 2, cycles: its fractional part is
  // measured, its integer part arbitrary but constant over the pass (but for cycle slips).
  double differential_phase_cycles = 0.0;
  // C/N0 at each antenna, dB-Hz, with the receiver's noise and resolution.
  std::array<double, 2> cn0_dbhz = {0.0, 0.0};

  // The line of sight's azimuth and elevation, derived where they are wanted rather than
  // every epoch.
  double azimuth_rad() const { return azimuth_of(line_of_sight); }
  double elevation_rad() const { return elevation_of(line_of_sight); }
};

inline constexpr int kMaxTrackedSatellites = 16;

struct GpsMeasurements {
  int count = 0;
  std::array<GpsObservation, kMaxTrackedSatellites> observations;
};

// A raw attitude measurement from a source other than the GPS chain (the statistical
// attitude-level generator, or a recorded error stream), for the attitude filters.
struct RawAttitudeSample {
  bool valid = false;
  double theta_rad = 0.0;
};

struct MeasurementRecord {
  TimeNs t_ns = 0;
  AttitudeSensorSample attitude;
  GpsMeasurements gps;
  RawAttitudeSample raw_attitude;
};

}  // namespace gpsatt

namespace gpsatt {

// The frame convention shared by the truth and the software (a property of the record, like
// its units): the body (antenna) frame is the reference frame turned by the outer axis angle
// θ about y after a fixed heading about z, then a fixed inner tilt about x:
//   C_body_from_reference(θ) = R_x(inner_tilt) · R_y(θ) · R_z(heading) · A,
// with R_a(α) the passive (frame) rotation about axis a. Antenna boresight is body +z.
// A is the identity for a tilt table (θ about a horizontal axis: the table's y). For a pair of
// antennas turning about the local vertical (a static ground pair, θ its heading), A takes
// ENU to (north, down, −east) and the inner tilt gains 90 deg, so that at θ the body x axis
// points at the heading θ clockwise from north, body z up: b_ENU = R_z(π/2 − θ)ᵀ b_body.
struct AntennaMount {
  enum class Axis { table, vertical };
  double heading_rad = 0.0;  // the table's fixed heading (0 with the vertical axis)
  double inner_tilt_rad = 0.0;
  Axis axis = Axis::table;
};

inline Eigen::Matrix3d frame_rotation_x(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d r;
  r << 1, 0, 0, 0, c, s, 0, -s, c;
  return r;
}
inline Eigen::Matrix3d frame_rotation_y(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d r;
  r << c, 0, -s, 0, 1, 0, s, 0, c;
  return r;
}
inline Eigen::Matrix3d frame_rotation_z(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d r;
  r << c, s, 0, -s, c, 0, 0, 0, 1;
  return r;
}

// The fixed factors of the convention: R_z(heading) · A, and R_x(inner tilt [+ 90 deg]).
inline Eigen::Matrix3d table_from_reference(const AntennaMount& mount) {
  if (mount.axis == AntennaMount::Axis::table) return frame_rotation_z(mount.heading_rad);
  Eigen::Matrix3d a;  // rows: north, down, −east, in ENU coordinates
  a << 0, 1, 0, 0, 0, -1, -1, 0, 0;
  return frame_rotation_z(mount.heading_rad) * a;
}
inline Eigen::Matrix3d body_from_table(const AntennaMount& mount) {
  constexpr double kQuarterTurn = 1.57079632679489661923;
  return frame_rotation_x(mount.inner_tilt_rad +
                          (mount.axis == AntennaMount::Axis::vertical ? kQuarterTurn : 0.0));
}

inline Eigen::Matrix3d body_from_reference(double theta_rad, const AntennaMount& mount) {
  return body_from_table(mount) * frame_rotation_y(theta_rad) * table_from_reference(mount);
}

}  // namespace gpsatt
