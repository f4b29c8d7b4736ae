// Propagation of the truth dynamics over one sample interval, the control torque held.
//
// Four paths, chosen by the scenario's integrator.method:
//   adams  CVODE, Adams–Moulton with the fixed-point nonlinear solver (default);
//   bdf    CVODE, BDF with Newton and the dense linear solver;
//   erk    ARKODE ERKStep, explicit fixed step (one high-order step per sample by default);
//   exact  the exact discretization (matrix exponential of the plant augmented with the
//          sinusoidal disturbances' oscillators), the reference the others are tested against.
// CVODE and ARKODE are re-initialised at every sample, where the held torque jumps.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

#include "models/rigid_body.hpp"
#include "sim/io/errors.hpp"
#include "sim/scenario/scenario.hpp"

namespace gpsatt {

struct IntegratorCounters {
  std::int64_t steps = 0;
  std::int64_t rhs_evaluations = 0;
};

class PlantPropagator {
 public:
  virtual ~PlantPropagator() = default;
  // Advances `x` from t0 to t1 with `held_torque_nm` (control plus held disturbances)
  // constant over the interval; the plant's sinusoidal torques vary inside it.
  virtual void advance(SingleAxisState& x, double held_torque_nm, TimeNs t0, TimeNs t1) = 0;
  virtual IntegratorCounters counters() const = 0;
};

std::unique_ptr<PlantPropagator> make_propagator(const IntegratorConfig& config,
                                                 const SingleAxisPlant& plant,
                                                 TimeNs sample_time_ns);

}  // namespace gpsatt
