// The closed loop of one run: truth dynamics, sensors, flight software, controller.
#pragma once

#include <cstdint>

#include "estimators/attitude_feedback.hpp"
#include "models/measurement_record.hpp"
#include "models/reference_profile.hpp"
#include "models/rigid_body.hpp"
#include "sim/integrators.hpp"
#include "sim/scenario.hpp"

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
};

class EpochObserver {
 public:
  virtual ~EpochObserver() = default;
  virtual void on_epoch(const EpochRecord& epoch) = 0;
};

struct LoopResult {
  std::int64_t epochs = 0;
  IntegratorCounters integrator;
};

// Runs epochs k = 0 … N (N = duration / sample time), calling `observer` at each.
LoopResult run_closed_loop(const Scenario& scenario, std::uint64_t run_index,
                           EpochObserver& observer);

}  // namespace gpsatt
