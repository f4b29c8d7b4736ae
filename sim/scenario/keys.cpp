#include "sim/scenario/keys.hpp"

#include "sim/scenario/scenario.hpp"

namespace gpsatt {
namespace {

using key::allowing;
using key::range_computed;
constexpr KeyDefault kRequired = KeyDefault::required;

KeyGroup general_keys() {
  const PdControllerParams controller;
  const SinusoidalTorque sinusoid;
  const IntegratorConfig integrator;
  const OutputConfig output;
  KeyGroup g;
  g.title = "Scenario";
  g.intro =
      "Every key carries its unit in its name; inside the code everything is SI and radians. "
      "Keys not listed are errors. \"—\" means required. `a[]` is a key of every entry of the "
      "list `a`, `a[type=t]` one of its entries of type `t`. Any number may instead be a "
      "distribution (`!normal`, `!truncated_normal`, `!uniform`, `!log_uniform`, `!choice`): a "
      "dispersion, for `gpsatt mc` and `gpsatt sweep`.";
  g.keys = {
      key::text("name", kRequired, "", "letters, digits, `.`, `_`, `-` (not `.` or `..`)",
                "names the run and its default output folder `results/<name>`"),
      key::computed_integer("seed", "", "drawn at random, then recorded", Bounds::non_negative(),
                            "master seed; every random source has its own stream from (seed, "
                            "run index, source name)"),
      key::integer("run_index", "", 0, Bounds::non_negative(),
                   "the run's index in its campaign: with `seed`, the key of every random stream "
                   "(set by `gpsatt mc` in each run's `scenario.yaml`)"),
      key::list("sweep", "none", "see `gpsatt sweep`",
                "the grid of a parameter study; ignored by a single run"),
      allowing(key::required_number("duration_s", "s", Bounds::positive(),
                                    "simulated time; epochs 0 … duration/T are recorded"),
               "at most 9e9, a whole number of samples"),
      allowing(key::number("sample_time_s", "s", 1.0, Bounds::positive(),
                           "controller and measurement period T"),
               "a whole number of ns"),
      key::section("spacecraft", "the rigid body"),
      key::number("spacecraft.inertia_kgm2", "kg m²", 200.0, Bounds::positive(),
                  "J of J θ̈ = u + d(t)"),
      key::number("spacecraft.initial_theta_deg", "deg", 0.0, Bounds::any(), "θ(0)"),
      key::number("spacecraft.initial_omega_dps", "deg/s", 0.0, Bounds::any(), "ω(0)"),
      key::section("controller", "the PD controller, its reference and its feedback"),
      key::number("controller.kp_nm_per_rad", "N m/rad", controller.kp_nm_per_rad,
                  Bounds::non_negative(), "u = −kp (θ_fb − θ_ref) − kd (ω_fb − ω_ref)"),
      key::number("controller.kd_nms_per_rad", "N m s/rad", controller.kd_nms_per_rad,
                  Bounds::non_negative(), "kd of the above"),
      key::number("controller.max_torque_nm", "N m", controller.max_torque_nm,
                  Bounds::non_negative(), "torque limit; 0 = none"),
      key::section("controller.reference", "the reference profile θ_ref(t)"),
      key::choice("controller.reference.type", KeyDefault::fixed, "constant",
                  {"constant", "step", "ramp", "sinusoid"}, "reference profile"),
      key::number("controller.reference[type=constant].value_deg", "deg", 0.0, Bounds::any(),
                  "the value"),
      key::number("controller.reference.initial_deg", "deg", 0.0, Bounds::any(),
                  "step, ramp: value before"),
      key::required_number("controller.reference[type=step].final_deg", "deg", Bounds::any(),
                           "value from `time_s` on"),
      key::required_number("controller.reference[type=step].time_s", "s", Bounds::non_negative(),
                           "when it steps"),
      key::required_number("controller.reference[type=ramp].rate_dps", "deg/s", Bounds::any(),
                           "slew rate (also fed forward as ω_ref)"),
      key::number("controller.reference[type=ramp].start_s", "s", 0.0, Bounds::non_negative(),
                  "start of the slew"),
      allowing(key::required_number("controller.reference[type=ramp].stop_s", "s",
                                    Bounds::non_negative(), "end of the slew; holds after"),
               "later than `start_s`"),
      key::number("controller.reference[type=sinusoid].offset_deg", "deg", 0.0, Bounds::any(),
                  "offset + amplitude sin(2π f t + phase), rate fed forward"),
      key::required_number("controller.reference[type=sinusoid].amplitude_deg", "deg",
                           Bounds::any(), "amplitude"),
      key::required_number("controller.reference[type=sinusoid].frequency_hz", "Hz",
                           Bounds::positive(), "f"),
      key::number("controller.reference[type=sinusoid].phase_deg", "deg", 0.0, Bounds::any(),
                  "phase"),
      key::section("controller.feedback", "what the controller is fed"),
      key::text("controller.feedback.source", KeyDefault::fixed, "truth",
                "`truth` or an estimator's name",
                "`truth`: the attitude sensor (truth + white noise); an estimator's name: feed "
                "the controller from that estimator (its rate if dynamical, else the rate "
                "source)"),
      key::number("controller.feedback.noise_std_deg", "deg", 0.1, Bounds::non_negative(),
                  "the attitude sensor's white noise on the angle (1σ)"),
      key::choice("controller.feedback.rate_source", KeyDefault::fixed,
                  name_of(kRateSourceNames, RateSource::sensor), names_of(kRateSourceNames),
                  "gyro: truth rate + `rate_noise_std_dps`; finite_difference: (θ_fb(k) − "
                  "θ_fb(k−1)) / T, 0 at the first epoch"),
      key::number("controller.feedback.rate_noise_std_dps", "deg/s", 0.0, Bounds::non_negative(),
                  "gyro white noise (1σ)"),
      key::list("disturbances", "one paper sinusoid", "list of maps; `[]` for none",
                "composable torques, summed"),
      key::choice("disturbances[].type", kRequired, "", {"sinusoid", "constant", "random_walk"},
                  "the torque's kind"),
      key::number("disturbances[type=sinusoid].amplitude_nm", "N m", sinusoid.amplitude_nm,
                  Bounds::any(), "a of a sin(2π f t + φ), continuous in time"),
      key::number("disturbances[type=sinusoid].frequency_hz", "Hz", 0.05, Bounds::positive(), "f"),
      key::number("disturbances[type=sinusoid].phase_deg", "deg", 0.0, Bounds::any(), "φ"),
      key::required_number("disturbances[type=constant].torque_nm", "N m", Bounds::any(),
                           "the torque"),
      key::number("disturbances[type=random_walk].initial_nm", "N m", 0.0, Bounds::any(), "d(0)"),
      key::required_number("disturbances[type=random_walk].std_nm_per_sqrt_s", "N m/√s",
                           Bounds::non_negative(),
                           "σ of d(k+1) = d(k) + σ√T n(k), held over each sample"),
      key::section("integrator", "how the plant is integrated (sim/engine/INTEGRATORS.md)"),
      key::choice("integrator.method", KeyDefault::fixed,
                  name_of(kIntegratorMethodNames, integrator.method),
                  names_of(kIntegratorMethodNames),
                  "CVODE Adams or BDF, ARKODE explicit Runge–Kutta, or the exact "
                  "discretization"),
      key::number("integrator.rtol", "", integrator.rtol, Bounds::open(0.0, 1.0),
                  "CVODE relative tolerance"),
      key::number("integrator.atol", "rad, rad/s", integrator.atol, Bounds::positive(),
                  "CVODE absolute tolerance"),
      key::choice("integrator.cvode_formulation", KeyDefault::fixed,
                  name_of(kFormulationNames, integrator.cvode_formulation),
                  names_of(kFormulationNames),
                  "CVODE integrates the deviation from the held torque's closed-form motion, or "
                  "(θ, ω) restarted at every sample"),
      key::choice("integrator.initial_step", KeyDefault::fixed, "auto", {"auto", "previous"},
                  "restart formulation: CVODE's own first-step estimate, or the previous "
                  "interval's first step"),
      key::integer("integrator.max_steps_per_sample", "",
                   static_cast<double>(integrator.max_steps_per_sample), Bounds::closed(1, 1e9),
                   "CVODE step budget per sample; exceeding it fails the run"),
      allowing(key::number("integrator.cvode_max_step_samples", "samples",
                           integrator.cvode_max_step_samples, Bounds::closed(0.0, 1e6),
                           "CVODE's largest step, in samples"),
               "0 = no limit"),
      key::choice("integrator.erk_table", KeyDefault::fixed, integrator.erk_table,
                  {"verner_8_5_6", "fehlberg_13_7_8", "dormand_prince_7_4_5", "fehlberg_6_4_5",
                   "cash_karp_6_4_5", "zonneveld_5_3_4"},
                  "ARKODE Butcher table"),
      key::integer("integrator.erk_steps_per_sample", "", integrator.erk_steps_per_sample,
                   Bounds::closed(1, 1e6), "fixed ERK steps per sample"),
      key::section("metrics", "the statistics of the run"),
      range_computed(key::number("metrics.skip_initial_s", "s", 0.0, Bounds::any(),
                                 "statistics start at this time (transients)"),
                     "in [0, duration_s)"),
      key::section("output", "the files a run writes"),
      key::flag("output.timeseries", output.timeseries, "write `timeseries.csv`"),
      key::integer("output.timeseries_every", "", output.timeseries_every, Bounds::closed(1, 1e9),
                   "write every n-th epoch"),
      key::flag("output.observations", output.observations,
                "write `observations.csv` (with a `gps` section)"),
      key::flag("output.rinex", output.rinex,
                "with a `gps` section: write `rinex/base.obs` (antenna 1), `rinex/rover.obs` "
                "(antenna 2) and `rinex/nav.rnx` (the almanac as GPS broadcast records), RINEX "
                "3.04, for outside software (RTKLIB)"),
      key::number("output.max_size_gb", "GB", output.max_size_gb, Bounds::positive(),
                  "a run whose files would take more (estimated before it starts) is refused"),
  };
  return g;
}

KeyGroup filter_keys() {
  using D = AttitudeFilterDefaults;
  KeyGroup g;
  g.title = "Attitude filters";
  g.intro =
      "Named filters, all fed the same raw attitude; estimators/FILTERS.md describes them and "
      "what they add to the outputs.";
  const std::string measurement_default =
      format_double(D::measurement_noise_std_deg(FilterType::simple_kinematic)) + " (simple), " +
      format_double(D::measurement_noise_std_deg(FilterType::multipath_kinematic)) + " (multipath)";
  KeySpec process_noise_deg =
      key::number("estimators[].process_noise_std_deg", "deg per sample", D::process_noise_std_deg,
                  Bounds::positive(), "kinematic: the random-walk step of θ (1σ)");
  process_noise_deg.scale = kRadPerDeg;
  g.keys = {
      key::section("raw_attitude", "the raw attitude the filters are fed"),
      key::choice("raw_attitude.source", KeyDefault::computed,
                  "`gps` with a gps section, else `statistical` (with estimators), else `none`",
                  names_of(kRawAttitudeSourceNames),
                  "what the filters are fed: the LS attitude (`gps`), or truth + x_mp + white "
                  "noise (`statistical`)"),
      key::number("raw_attitude.a_mp", "", D::a_mp, Bounds::open(-1.0, 1.0),
                  "statistical: the coloured part x_mp(k+1) = a x_mp + b e (σ = 0.173 deg)"),
      key::number("raw_attitude.b_mp_deg", "deg", D::b_mp_deg, Bounds::non_negative(),
                  "statistical: b of the above"),
      key::number("raw_attitude.white_noise_std_deg", "deg", 0.10, Bounds::non_negative(),
                  "statistical: the white part (with the above, 0.20 deg in all)"),
      key::file("raw_attitude.recorded_file", KeyDefault::none, "none",
                "statistical: a recorded `t_s,error_deg` stream added to x_mp (relative to the "
                "scenario's folder)"),
      key::number("raw_attitude.time_scale", "", 1.0, Bounds::positive(),
                  "with `recorded_file`: played at `time_scale` × speed"),
      key::flag("raw_attitude.wrap", true,
                "with `recorded_file`: wrapped at its end, or held (linearly interpolated)"),
      key::list("estimators", "none", "up to 8", "named filters, all fed the same raw attitude"),
      key::text("estimators[].name", kRequired, "",
                "letters, digits, `_`; unique; not truth, raw, feedback, phase",
                "names its metric and its `<name>_theta_deg` column"),
      key::choice("estimators[].type", kRequired, "", names_of(kFilterTypeNames),
                  "the paper's four"),
      process_noise_deg,
      key::number("estimators[].process_noise_std_nm", "N m", D::process_noise_std_nm,
                  Bounds::positive(), "dynamical: white torque held over each sample (1σ)"),
      key::number("estimators[].inertia_error_percent", "%", 0.0, Bounds::open(-100.0, 1000.0),
                  "dynamical: the filter's inertia J' = J (1 + e/100); it knows the commanded "
                  "torque"),
      key::computed_number("estimators[].measurement_noise_std_deg", "deg", measurement_default,
                           Bounds::positive(),
                           "simple: the whole raw error; multipath: its white part"),
      key::number("estimators[].a_mp", "", D::a_mp, Bounds::open(-1.0, 1.0),
                  "multipath: a of the filter's model of x_mp"),
      key::number("estimators[].b_mp_deg", "deg", D::b_mp_deg, Bounds::positive(),
                  "multipath: b of the filter's model of x_mp"),
      key::flag("estimators[].steady_state", false,
                "one gain from the Riccati equation, solved once (checked; no solution: exit 2), "
                "instead of P(k)"),
      key::number("estimators[].gate_sigma", "", 0.0, Bounds::non_negative(),
                  "reject innovations beyond gate·√S (0: none)"),
      key::number("estimators[].paper_sigma_deg", "deg", 0.0, Bounds::non_negative(),
                  "the paper's figure, printed beside ours (0: none)"),
  };
  return g;
}

KeyGroup lut_keys() {
  const LutStudyConfig lut;
  KeyGroup g;
  g.title = "Look-up-table study";
  g.intro = "Read by `gpsatt lut build`, `apply` and `study`.";
  g.keys = {
      key::section("lut", "the look-up-table survey and study"),
      key::integer("lut.survey_days", "days", lut.survey_days, Bounds::closed(1, 60),
                   "the survey, one run"),
      key::computed_integer("lut.apply_day", "day", "survey_days + 1", Bounds::closed(1, 366),
                            "the day the table is applied on (seed + day − 1)"),
      allowing(key::number("lut.cell_deg", "deg", lut.cell_deg, Bounds::closed(0.1, 90.0),
                           "cell size (azimuth and elevation); `--cells` likewise"),
               "dividing 180"),
      key::integer("lut.min_samples", "", lut.min_samples, Bounds::closed(1, 1e9),
                   "a cell with fewer samples is empty"),
      key::section("lut.fir", "the zero-phase low-pass that removes receiver noise"),
      allowing(key::number("lut.fir.cutoff_hz", "Hz", lut.fir.cutoff_hz, Bounds::positive(),
                           "its cutoff"),
               "below the Nyquist frequency of `sample_time_s`"),
      allowing(key::integer("lut.fir.order", "", lut.fir.order, Bounds::closed(2, 100000),
                            "its order (taps − 1)"),
               "even"),
      key::choice("lut.fir.window", KeyDefault::fixed, name_of(kFirWindowNames, lut.fir.window),
                  names_of(kFirWindowNames), "its window"),
      key::number("lut.budget_average_s", "s", lut.budget_average_s, Bounds::positive(),
                  "the error budget's white-noise filter: a mean over this span of a pass"),
      key::number("lut.stress_mask_deg", "deg", lut.stress_mask_deg, Bounds::closed(-10, 89),
                  "the study's poorer geometry (an elevation mask), for the bound beyond 1"),
  };
  return g;
}

}  // namespace

const KeyTable& scenario_keys() {
  static const KeyTable table = [] {
    std::vector<KeyGroup> groups = {general_keys()};
    for (KeyGroup& g : gps_key_groups()) groups.push_back(std::move(g));
    groups.push_back(filter_keys());
    groups.push_back(lut_keys());
    return KeyTable(std::move(groups));
  }();
  return table;
}

const KeySpec& process_noise_key(FilterType type) {
  return scenario_keys().at(is_dynamical(type) ? "estimators[].process_noise_std_nm"
                                               : "estimators[].process_noise_std_deg");
}

std::string scenario_reference_markdown() {
  return "# Scenario reference\n\n"
         "Every key a scenario file may hold, generated from the loader's key table "
         "(sim/scenario/keys.cpp) by `gpsatt keys > scenarios/REFERENCE.md`; a test fails when "
         "this file differs from it.\n" +
         scenario_keys().markdown();
}

}  // namespace gpsatt
