// The whole closed loop in one place, as the paper's block diagram draws it:
//
//   truth (θ, ω) ─┬─► attitude sensor ─────────────────┐
//        ▲        └─► GPS receiver model (constellation, │
//        │            antennas, multipath) ──────────────┴─► MeasurementRecord
//        │                                                        │
//        │                                  receiver software (ambiguities, LS attitude)
//        │                                  flight software (feedback)
//        │ u + d, held over the sample (zero-order hold)          ▼
//   plant propagator (CVODE / ARKODE / exact) ◄────── PD controller ◄── reference
//
// On recorded data (gps.source: rinex) the record comes from the files instead of the receiver
// model, and no loop is closed: the antennas are static, the plant is not propagated.
//
// The truth side (models/) and the software under test (estimators/) meet only through the
// MeasurementRecord. Control is a periodic discrete update at the sample epochs over the
// continuous dynamics, which the propagator integrates between them.
#include "sim/engine/closed_loop.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "models/attitude_sensor.hpp"
#include "models/controller.hpp"
#include "models/disturbances.hpp"
#include "models/raw_attitude_sensor.hpp"
#include "sim/io/interrupt.hpp"

namespace gpsatt {

LoopResult run_closed_loop(const Scenario& scenario, std::uint64_t run_index,
                           EpochObserver& observer) {
  const StreamKey streams{scenario.seed, run_index};
  const TimeNs T = scenario.sample_time_ns;
  const std::int64_t N = scenario.epochs();

  // Truth side.
  const SingleAxisPlant plant{scenario.inertia_kgm2, scenario.disturbances.sinusoids};
  const auto propagator = make_propagator(scenario.integrator, plant, T);
  HeldDisturbances held_disturbances(scenario.disturbances, streams, scenario.sample_time_s());
  AttitudeSensor attitude_sensor(scenario.feedback.sensor, streams);
  SingleAxisState truth = scenario.initial_state;

  std::optional<GpsReceiverModel> gps_receiver;
  // Or recorded data: the files' epochs replayed, the antennas static, no loop closed.
  std::optional<RecordedGpsSource> recorded_gps;
  const bool replay = scenario.gps.enabled && scenario.gps.recorded != nullptr;
  double judged_rad = scenario.gps.has_reference_heading ? scenario.gps.reference_heading_rad
                                                         : std::numeric_limits<double>::quiet_NaN();
  if (replay) {
    recorded_gps.emplace(scenario.gps.recorded, scenario.gps.antennas.elevation_mask_rad,
                         scenario.gps.receiver.channels);
  } else if (scenario.gps.enabled) {
    const GpsConfig& g = scenario.gps;
    // The undifferenced observables only when a run writes them (their cost, their streams).
    ReceiverModelParams receiver = g.receiver;
    receiver.undifferenced = scenario.output.rinex;
    // The truth's dominant reflections only for the SNR compensation's check of k.
    receiver.dominant_reflection = g.software.snr.enabled;
    gps_receiver.emplace(g.almanac, g.start_week, g.start_tow_s, g.platform, g.antennas, g.mount,
                         g.multipath, receiver, streams);
  }

  // Software under test.
  AttitudeFeedback feedback(scenario.feedback.rate_source, scenario.sample_time_s());
  std::optional<GpsAttitudeSolver> gps_software;
  if (scenario.gps.enabled) gps_software.emplace(scenario.gps.software);
  std::optional<RawAttitudeSensor> raw_attitude_sensor;
  if (scenario.raw_attitude.source == RawAttitudeConfig::Source::statistical) {
    raw_attitude_sensor.emplace(scenario.raw_attitude.statistical, streams);
  }
  std::vector<AttitudeFilter> filters;
  for (const AttitudeFilterConfig& c : scenario.estimators)
    filters.emplace_back(c, scenario.sample_time_s());
  double previous_torque_nm = 0.0;  // commanded over the last interval: the filters know it
  double previous_feedback_theta = 0.0;

  EpochRecord epoch;
  for (std::int64_t k = 0; k <= N; ++k) {
    const TimeNs t = k * T;
    const double t_s = to_seconds(t);
    // SIGINT, SIGTERM, SIGHUP: the run stops here, its files unfinished (removed as it unwinds).
    if (interrupted()) {
      char at[64];
      std::snprintf(at, sizeof at, " at t = %.9g s of a run", t_s);
      stop_if_interrupted(at);
    }

    epoch.reference = reference_at(scenario.reference, t_s);
    // Sensors: the record is all the software sees.
    epoch.measurements.t_ns = t;
    epoch.measurements.attitude = attitude_sensor.measure(truth);
    if (gps_receiver) {
      epoch.has_gps = true;
      epoch.antenna_theta_rad =
          scenario.gps.antennas_follow_reference ? epoch.reference.theta_rad : truth.theta_rad;
      gps_receiver->measure(t_s, epoch.antenna_theta_rad, epoch.measurements.gps, epoch.gps_truth);
      // Receiver software: ambiguities and the raw LS attitude.
      epoch.gps_solution = gps_software->update(epoch.measurements);
    } else if (recorded_gps) {
      epoch.has_gps = true;
      epoch.has_truth = false;
      recorded_gps->measure(t, epoch.measurements.gps);
      epoch.gps_truth.count = 0;
      epoch.gps_solution = gps_software->update(epoch.measurements);
      if (std::isnan(judged_rad) && epoch.gps_solution.valid)
        judged_rad = epoch.gps_solution.theta_rad;
      epoch.antenna_theta_rad = std::isnan(judged_rad) ? 0.0 : judged_rad;
    }
    if (raw_attitude_sensor) {
      epoch.measurements.raw_attitude =
          raw_attitude_sensor->measure(t_s, truth.theta_rad, epoch.raw_multipath_rad);
    }
    // Attitude filters, all fed the same raw attitude.
    switch (scenario.raw_attitude.source) {
      case RawAttitudeConfig::Source::none:
        epoch.raw_valid = false;
        break;
      case RawAttitudeConfig::Source::gps:
        epoch.raw_valid = epoch.gps_solution.valid;
        epoch.raw_theta_rad = epoch.gps_solution.theta_rad;
        break;
      case RawAttitudeConfig::Source::statistical:
        epoch.raw_valid = epoch.measurements.raw_attitude.valid;
        epoch.raw_theta_rad = epoch.measurements.raw_attitude.theta_rad;
        break;
    }
    epoch.estimator_count = static_cast<int>(filters.size());
    for (std::size_t i = 0; i < filters.size(); ++i) {
      epoch.estimates[i] =
          filters[i].step(epoch.raw_valid, epoch.raw_theta_rad, previous_torque_nm);
      // A filter whose state or covariance overflowed (absurd process noise, inertia) ends
      // the run as failed, with the time, rather than writing NaN into every later output.
      const FilterEstimate& e = epoch.estimates[i];
      if (e.valid && !(std::isfinite(e.theta_rad) && std::isfinite(e.theta_std_rad) &&
                       std::isfinite(e.omega_rad_s))) {
        throw NumericalError(t_s, "estimator '" + scenario.estimators[i].name +
                                      "' diverged (a non-finite state or covariance): its "
                                      "process noise or assumed inertia is out of range");
      }
    }
    // Flight software: the feedback, from the attitude sensor or from an estimator.
    epoch.feedback = feedback.update(epoch.measurements);
    if (scenario.feedback.estimator >= 0) {
      const FilterEstimate& e =
          epoch.estimates[static_cast<std::size_t>(scenario.feedback.estimator)];
      if (e.valid) {
        epoch.feedback.theta_rad = e.theta_rad;
        if (e.has_rate) {
          epoch.feedback.omega_rad_s = e.omega_rad_s;
        } else if (scenario.feedback.rate_source == RateSource::finite_difference) {
          epoch.feedback.omega_rad_s =
              k > 0 ? (e.theta_rad - previous_feedback_theta) / scenario.sample_time_s() : 0.0;
        }
      }
      previous_feedback_theta = epoch.feedback.theta_rad;
    }
    // Controller, against the reference.
    epoch.control_torque_nm =
        pd_torque_nm(scenario.controller, {epoch.feedback.theta_rad, epoch.feedback.omega_rad_s},
                     epoch.reference);
    if (replay) epoch.control_torque_nm = 0.0;  // static antennas: nothing to control
    previous_torque_nm = epoch.control_torque_nm;
    // Disturbances held over the next interval (constants, random walks).
    const double held_disturbance_nm = held_disturbances.next_interval_nm();

    epoch.t_ns = t;
    epoch.truth = truth;
    epoch.disturbance_torque_nm = held_disturbance_nm + plant.continuous_torque_nm(t_s);
    observer.on_epoch(epoch);

    // Truth dynamics to the next epoch, the torque held.
    if (k == N) break;
    if (replay) continue;
    propagator->advance(truth, epoch.control_torque_nm + held_disturbance_nm, t, t + T);
    // A fixed-step or exact path does not fail by itself when the loop diverges: stop here,
    // with the time, rather than write NaN.
    if (!std::isfinite(truth.theta_rad) || !std::isfinite(truth.omega_rad_s) ||
        std::abs(truth.theta_rad) > 1e6) {
      throw NumericalError(t_s, "the truth state diverged (θ = " + std::to_string(truth.theta_rad) +
                                    " rad) in the step from this time; the loop is unstable for "
                                    "these parameters");
    }
  }
  LoopResult result{N + 1, propagator->counters(), {}, judged_rad};
  if (recorded_gps) result.recorded = recorded_gps->counts();
  return result;
}

}  // namespace gpsatt
