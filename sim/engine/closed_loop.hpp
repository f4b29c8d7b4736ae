// The closed loop of one run: truth dynamics, sensors, flight software, controller.
#pragma once

#include <array>
#include <cstdint>

#include "estimators/attitude_feedback.hpp"
#include "estimators/attitude_filters.hpp"
#include "estimators/gps_attitude.hpp"
#include "models/gps/receiver_model.hpp"
#include "models/measurement_record.hpp"
#include "models/reference_profile.hpp"
#include "models/rigid_body.hpp"
#include "models/rinex/recorded_gps.hpp"
#include "sim/engine/integrators.hpp"
#include "sim/scenario/scenario.hpp"

namespace gpsatt {

// Everything that happened at one epoch, truth and software side, for recording.
struct EpochRecord {
  TimeNs t_ns = 0;
  SingleAxisState truth;
  ReferenceSample reference;
  MeasurementRecord measurements;
  AttitudeEstimate feedback;
  double control_torque_nm = 0.0;
  double disturbance_torque_nm = 0.0;
  // With a GPS chain: the angle the antennas had, the truth behind each observation, and the
  // receiver software's solution.
  bool has_gps = false;
  // False on recorded data: no truth behind the observations (gps_truth is empty), and the
  // antennas' angle is the reference heading the scenario gives, or the first valid solution's.
  bool has_truth = true;
  double antenna_theta_rad = 0.0;
  GpsTruth gps_truth;
  GpsAttitudeSolution gps_solution;
  // The raw attitude the filters are fed (GPS LS or the statistical source), the coloured part
  // of the statistical source (truth), and each filter's estimate.
  bool raw_valid = false;
  double raw_theta_rad = 0.0;
  double raw_multipath_rad = 0.0;
  int estimator_count = 0;
  std::array<FilterEstimate, kMaxEstimators> estimates;
};

// The attitude the estimates are judged against: the antennas' (a tilt table following its
// reference) with a GPS chain, else the truth angle.
inline double judged_attitude_rad(const EpochRecord& e) {
  return e.has_gps ? e.antenna_theta_rad : e.truth.theta_rad;
}

class EpochObserver {
 public:
  virtual ~EpochObserver() = default;
  virtual void on_epoch(const EpochRecord& epoch) = 0;
};

struct LoopResult {
  std::int64_t epochs = 0;
  IntegratorCounters integrator;
  // Recorded data: what the source made of the files, and the angle the estimates were judged
  // against (the reference heading, or the first valid solution's; NaN if none was valid).
  RecordedGpsCounts recorded;
  double judged_against_rad = 0.0;
};

// Runs epochs k = 0 … N (N = duration / sample time), calling `observer` at each.
LoopResult run_closed_loop(const Scenario& scenario, std::uint64_t run_index,
                           EpochObserver& observer);

}  // namespace gpsatt
