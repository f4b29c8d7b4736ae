// What the RINEX output of the synthetic chain needs beyond the differential record: each
// antenna's own pseudorange, carrier phase and Doppler, and the receiver clocks. Computed only
// when a run writes RINEX (or, for the clocks, when the antennas have separate clocks), from
// their own random streams, so that nothing else a run draws or writes changes.
//
// Sign convention. The record's differential phase is antenna 1 minus antenna 2 as carrier
// phase (φ = −ρ/λ + …), so its geometric part is b·s/λ with b = r1 − r2 (AntennaParams). RINEX
// phase has the sense of the pseudorange (L = ρ/λ + …), so the record's differential phase is
// L_rover − L_base: the rover's (antenna 2's) phase is L_base + Δφ, and its range
// ρ_base + b·s. A RINEX reader's single difference rover − base is then exactly the record's.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "models/gps/almanac.hpp"
#include "models/gps/broadcast.hpp"
#include "models/random_streams.hpp"

namespace gpsatt {

enum class ReceiverClocks { shared, separate };

struct ReceiverClockParams {
  ReceiverClocks clocks = ReceiverClocks::shared;
  double offset_s = 1e-4;  // antenna 1's clock at t = 0 (separate: antenna 2's is its negative)
  double drift_s_per_s = 1e-8;              // likewise
  double random_walk_s_per_sqrt_s = 1e-10;  // each clock its own walk
};

// dt_r(t) = offset + drift t + a random walk w, w(t + Δt) = w(t) + q √Δt n.
class ReceiverClockModel {
 public:
  ReceiverClockModel(const ReceiverClockParams& params, StreamKey streams);
  void step(double t_s);  // to scenario time t (the first call starts the walk at 0)
  double offset_s(std::size_t antenna) const { return offset_[antenna]; }
  double drift_s_per_s(std::size_t antenna) const { return drift_[antenna]; }

 private:
  ReceiverClockParams params_;
  std::array<RandomStream, 2> streams_;
  std::array<double, 2> walk_ = {0.0, 0.0};
  std::array<double, 2> offset_ = {0.0, 0.0};
  std::array<double, 2> drift_ = {0.0, 0.0};
  double previous_t_s_ = 0.0;
  bool started_ = false;
};

struct UndifferencedObservation {
  std::array<double, 2> code_m = {0.0, 0.0};        // C1C, base and rover
  std::array<double, 2> phase_cycles = {0.0, 0.0};  // L1C
  std::array<double, 2> doppler_hz = {0.0, 0.0};    // D1C
  double base_range_m = 0.0;  // geometric, with light time and Earth rotation (truth)
  bool slipped = false;       // the receiver model injected a cycle slip here (rover phase)
};

class UndifferencedModel {
 public:
  UndifferencedModel(const Almanac& almanac, int start_week, double start_tow_s,
                     double code_noise_std_m, StreamKey streams);

  // The antennas at this epoch: ECEF positions, the platform's ECEF velocity, the clocks.
  void begin_epoch(double t_s, const std::array<Eigen::Vector3d, 2>& antenna_ecef,
                   const Eigen::Vector3d& velocity_ecef, const ReceiverClockModel& clocks);
  // One tracked satellite: its pass (a new one draws a new base integer), the baseline's
  // geometric range difference b·s (m) and the record's differential phase (cycles).
  UndifferencedObservation observe(int prn, std::uint32_t pass, double baseline_range_m,
                                   double differential_cycles);

 private:
  std::array<BroadcastElements, 33> elements_{};  // by PRN, toe = toa
  std::array<bool, 33> known_{};
  std::array<std::uint32_t, 33> pass_{};
  std::array<std::int64_t, 33> integer_{};
  double code_noise_std_m_;
  std::array<RandomStream, 2> code_streams_;
  RandomStream ambiguity_stream_;
  int start_week_;
  double start_tow_s_;
  double t_s_ = 0.0;
  std::array<Eigen::Vector3d, 2> antenna_ecef_;
  Eigen::Vector3d velocity_ecef_ = Eigen::Vector3d::Zero();
  std::array<double, 2> clock_s_ = {0.0, 0.0};
  std::array<double, 2> clock_drift_ = {0.0, 0.0};
};

}  // namespace gpsatt
