#include "models/gps/undifferenced.hpp"

#include <cmath>

#include "models/gps/gps_constants.hpp"
#include "models/measurement_record.hpp"

namespace gpsatt {

ReceiverClockModel::ReceiverClockModel(const ReceiverClockParams& params, StreamKey streams)
    : params_(params),
      streams_{RandomStream(streams, "receiver.clock.antenna1"),
               RandomStream(streams, "receiver.clock.antenna2")} {}

void ReceiverClockModel::step(double t_s) {
  const bool separate = params_.clocks == ReceiverClocks::separate;
  const std::size_t clocks = separate ? 2 : 1;
  if (started_ && t_s > previous_t_s_) {
    const double sigma = params_.random_walk_s_per_sqrt_s * std::sqrt(t_s - previous_t_s_);
    for (std::size_t a = 0; a < clocks; ++a) walk_[a] += sigma * streams_[a].normal();
  }
  started_ = true;
  previous_t_s_ = t_s;
  for (std::size_t a = 0; a < clocks; ++a) {
    const double sign = a == 0 ? 1.0 : -1.0;
    drift_[a] = sign * params_.drift_s_per_s;
    offset_[a] = sign * (params_.offset_s + params_.drift_s_per_s * t_s) + walk_[a];
  }
  if (!separate) {
    offset_[1] = offset_[0];
    drift_[1] = drift_[0];
  }
}

UndifferencedModel::UndifferencedModel(const Almanac& almanac, int start_week, double start_tow_s,
                                       double code_noise_std_m, StreamKey streams)
    : code_noise_std_m_(code_noise_std_m),
      code_streams_{RandomStream(streams, "receiver.code_noise.antenna1"),
                    RandomStream(streams, "receiver.code_noise.antenna2")},
      ambiguity_stream_(streams, "receiver.rinex_ambiguity"),
      start_week_(start_week),
      start_tow_s_(start_tow_s) {
  for (const AlmanacEntry& a : almanac.satellites) {
    if (a.prn < 1 || a.prn > 32) continue;
    elements_[static_cast<std::size_t>(a.prn)] = broadcast_from_almanac(a, a.week, a.toa_s);
    known_[static_cast<std::size_t>(a.prn)] = true;
  }
}

void UndifferencedModel::begin_epoch(double t_s, const std::array<Eigen::Vector3d, 2>& antenna_ecef,
                                     const Eigen::Vector3d& velocity_ecef,
                                     const ReceiverClockModel& clocks) {
  t_s_ = t_s;
  antenna_ecef_ = antenna_ecef;
  velocity_ecef_ = velocity_ecef;
  for (std::size_t a = 0; a < 2; ++a) {
    clock_s_[a] = clocks.offset_s(a);
    clock_drift_[a] = clocks.drift_s_per_s(a);
  }
}

UndifferencedObservation UndifferencedModel::observe(int prn, std::uint32_t pass,
                                                     double baseline_range_m,
                                                     double differential_cycles) {
  UndifferencedObservation u;
  const auto p = static_cast<std::size_t>(prn);
  if (p > 32 || !known_[p]) return u;
  const BroadcastElements& e = elements_[p];
  const double tk = seconds_from_toe(e, start_week_, start_tow_s_) + t_s_;
  // The signal left the satellite τ earlier, from where it was then in the ECEF frame of
  // that instant: turned by the Earth's rotation over τ into the frame of reception.
  const Eigen::Vector3d& r = antenna_ecef_[0];
  double tau = 0.075;
  BroadcastState s;
  Eigen::Vector3d satellite;
  for (int i = 0; i < 4; ++i) {
    s = broadcast_state(e, tk - tau);
    const double g = kEarthRotationRate * tau;
    const double c = std::cos(g), sn = std::sin(g);
    satellite = {c * s.position_ecef.x() + sn * s.position_ecef.y(),
                 -sn * s.position_ecef.x() + c * s.position_ecef.y(), s.position_ecef.z()};
    tau = (satellite - r).norm() / kSpeedOfLightMps;
  }
  const double range = tau * kSpeedOfLightMps;
  const double satellite_clock_s = s.clock_s + s.relativistic_s;
  const Eigen::Vector3d velocity = broadcast_state(e, tk - tau + 0.5).position_ecef -
                                   broadcast_state(e, tk - tau - 0.5).position_ecef;
  const double range_rate = (velocity - velocity_ecef_).dot((satellite - r) / range);

  if (pass != pass_[p]) {
    // A new pass: the base phase starts near its pseudorange in cycles, plus an arbitrary
    // integer (what a receiver's tracking loop would start with).
    pass_[p] = pass;
    const double start =
        (range + kSpeedOfLightMps * (clock_s_[0] - satellite_clock_s)) / kL1WavelengthM;
    integer_[p] = -static_cast<std::int64_t>(std::floor(start)) +
                  static_cast<std::int64_t>(std::floor(2000.0 * ambiguity_stream_.uniform()));
  }
  u.base_range_m = range;
  const double base_phase =
      (range + kSpeedOfLightMps * (clock_s_[0] - satellite_clock_s)) / kL1WavelengthM +
      static_cast<double>(integer_[p]);
  u.phase_cycles = {base_phase, base_phase + differential_cycles};
  const std::array<double, 2> ranges = {range, range + baseline_range_m};
  for (std::size_t a = 0; a < 2; ++a) {
    u.code_m[a] = ranges[a] + kSpeedOfLightMps * (clock_s_[a] - satellite_clock_s) +
                  code_noise_std_m_ * code_streams_[a].normal();
    u.doppler_hz[a] =
        -(range_rate + kSpeedOfLightMps * (clock_drift_[a] - e.af1_s_per_s)) / kL1WavelengthM;
  }
  return u;
}

}  // namespace gpsatt
