// A scenario as typed configuration: what the YAML file says, in SI units and radians.
// Every key with its unit, default and range: the key table, sim/scenario/keys.cpp (printed by
// `gpsatt keys` into scenarios/REFERENCE.md).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "estimators/attitude_feedback.hpp"
#include "estimators/attitude_filters.hpp"
#include "estimators/enum_names.hpp"
#include "estimators/gps_attitude.hpp"
#include "estimators/lut_builder.hpp"
#include "models/antenna.hpp"
#include "models/attitude_sensor.hpp"
#include "models/controller.hpp"
#include "models/disturbances.hpp"
#include "models/gps/almanac.hpp"
#include "models/gps/receiver_model.hpp"
#include "models/measurement_record.hpp"
#include "models/multipath.hpp"
#include "models/raw_attitude_sensor.hpp"
#include "models/reference_profile.hpp"
#include "models/rigid_body.hpp"
#include "models/rinex/recorded_gps.hpp"

namespace gpsatt {

struct IntegratorConfig {
  enum class Method { adams, bdf, erk, exact };
  enum class Formulation { deviation, restart };
  Method method = Method::adams;
  Formulation cvode_formulation = Formulation::deviation;
  double rtol = 1e-10;
  double atol = 1e-12;
  bool initial_step_from_previous = false;  // CVODE restart: first step = the last interval's
  long max_steps_per_sample = 5000;
  double cvode_max_step_samples = 0.5;  // CVODE's largest step, in samples; 0: no limit
  std::string erk_table = "verner_8_5_6";
  int erk_steps_per_sample = 1;
};

inline constexpr std::array<EnumName<IntegratorConfig::Method>, 4> kIntegratorMethodNames = {
    {{IntegratorConfig::Method::adams, "adams"},
     {IntegratorConfig::Method::bdf, "bdf"},
     {IntegratorConfig::Method::erk, "erk"},
     {IntegratorConfig::Method::exact, "exact"}}};
inline constexpr std::array<EnumName<IntegratorConfig::Formulation>, 2> kFormulationNames = {
    {{IntegratorConfig::Formulation::deviation, "deviation"},
     {IntegratorConfig::Formulation::restart, "restart"}}};

struct FeedbackConfig {
  AttitudeSensorParams sensor;
  RateSource rate_source = RateSource::sensor;
  int estimator = -1;  // index into Scenario::estimators, or −1: the attitude sensor
};

inline constexpr int kMaxEstimators = 8;

// Where the attitude filters' raw attitude comes from.
struct RawAttitudeConfig {
  enum class Source { none, gps, statistical };
  Source source = Source::none;
  RawAttitudeSensorParams statistical;
};

inline constexpr std::array<EnumName<RawAttitudeConfig::Source>, 3> kRawAttitudeSourceNames = {
    {{RawAttitudeConfig::Source::none, "none"},
     {RawAttitudeConfig::Source::gps, "gps"},
     {RawAttitudeConfig::Source::statistical, "statistical"}}};
inline constexpr std::array<EnumName<ReflectorFrame>, 2> kReflectorFrameNames = {
    {{ReflectorFrame::site, "site"}, {ReflectorFrame::body, "body"}}};

struct OutputConfig {
  bool timeseries = true;
  int timeseries_every = 1;  // write every n-th epoch
  bool observations = true;  // observations.csv, with a GPS chain
  double max_size_gb = 2.0;  // a run whose files would take more is refused before it starts
  bool rinex = false;        // rinex/: base.obs, rover.obs, nav.rnx, with a GPS chain
};

// The GPS world (truth side) and the receiver software's configuration.
struct GpsConfig {
  bool enabled = false;
  // The measurements: from the receiver model (the truth chain), or from recorded RINEX files
  // (no truth: the estimates are judged against a reference heading, or their own mean).
  enum class Source { model, rinex };
  Source source = Source::model;
  std::shared_ptr<const RecordedGpsData> recorded;
  bool has_reference_heading = false;
  double reference_heading_rad = 0.0;
  Almanac almanac;
  int start_week = 0;
  double start_tow_s = 0.0;
  PlatformParams platform;
  // The antennas turn with the truth angle (a spacecraft), or follow the reference profile
  // exactly (a position-controlled tilt table).
  bool antennas_follow_reference = false;
  AntennaParams antennas;
  AntennaMount mount;
  MultipathParams multipath;
  ReceiverModelParams receiver;
  GpsAttitudeConfig software;
};

// The look-up-table survey and study (`gpsatt lut build`, `gpsatt lut study`).
struct LutStudyConfig {
  int survey_days = 4;  // the table is built from these days, one run
  int apply_day = 5;    // and applied on this day (its own seed: seed + apply_day − 1)
  double cell_deg = 1.0;
  int min_samples = 10;  // a cell with fewer is empty
  FirConfig fir;
  double stress_mask_deg = 30.0;  // the study's poorer geometry, for the bound beyond 1
  double budget_average_s = 4.0;  // the error budget's white-noise filter: a mean over this span
};

struct Scenario {
  std::string name;
  std::uint64_t seed = 0;
  std::uint64_t run_index = 0;  // in its campaign; with the seed, the streams' key
  // Times are kept once, in whole nanoseconds; seconds are derived (correctly rounded).
  TimeNs duration_ns = 0;
  TimeNs sample_time_ns = kNanosecondsPerSecond;
  double metrics_skip_initial_s = 0.0;

  double inertia_kgm2 = 200.0;
  SingleAxisState initial_state;
  PdControllerParams controller;
  ReferenceParams reference;
  FeedbackConfig feedback;
  DisturbanceParams disturbances;
  IntegratorConfig integrator;
  GpsConfig gps;
  RawAttitudeConfig raw_attitude;
  std::vector<AttitudeFilterConfig> estimators;
  OutputConfig output;
  LutStudyConfig lut;

  std::int64_t epochs() const { return duration_ns / sample_time_ns; }
  double duration_s() const { return to_seconds(duration_ns); }
  double sample_time_s() const { return to_seconds(sample_time_ns); }
};

}  // namespace gpsatt
