// The GPS sections' keys: gps, multipath and receiver.
#include "sim/scenario/keys.hpp"
#include "sim/scenario/scenario.hpp"

namespace gpsatt {
namespace {

using key::allowing;
using key::range_computed;
constexpr KeyDefault kRequired = KeyDefault::required;
constexpr KeyDefault kFixed = KeyDefault::fixed;

std::vector<KeySpec> world_keys() {
  const AntennaParams antennas;
  return {
      key::section("gps", "runs the GPS chain; `multipath` and `receiver` need it"),
      key::choice(
          "gps.source", kFixed, "model", {"model", "rinex"},
          "the measurements: the receiver model (truth chain), or recorded RINEX 3 files "
          "(`gps.rinex`; then no `start`, `constellation` or `multipath`, the platform "
          "is the ground, and `duration_s`, `sample_time_s` must fit the files; the "
          "receiver model's keys, its noise, clocks, C/N0, line bias and the site, are unknown "
          "keys there)"),
      key::section("gps.rinex",
                   "`source: rinex`: two antennas' observation files and a "
                   "navigation file (RINEX 3; GPS L1 by default, other systems "
                   "skipped)"),
      key::file("gps.rinex.base", kRequired, "", "antenna 1's observations (the base)"),
      key::file("gps.rinex.rover", kRequired, "", "antenna 2's observations (the rover)"),
      key::file("gps.rinex.nav", kRequired, "", "broadcast ephemerides (GPS records used)"),
      key::text("gps.rinex.phase_code", kFixed, "L1C", "an observation type of the files",
                "carrier phase (cycles)"),
      key::text("gps.rinex.pseudorange_code", kFixed, "C1C", "an observation type of the files",
                "pseudorange (m): the travel time for the satellite's position"),
      key::text("gps.rinex.snr_code", kFixed, "S1C", "an observation type, or absent",
                "signal strength (dB-Hz), for the SNR technique"),
      key::choice("gps.rinex.clocks", kFixed, "separate", {"separate", "shared"},
                  "two receivers (their clock difference is an unknown each epoch, in the "
                  "search and the LS), or one receiver's clock for both antennas"),
      key::computed_vector3("gps.rinex.base_position_ecef_m", "m (ECEF)",
                            "the base file's APPROX POSITION XYZ",
                            "where the lines of sight start"),
      key::computed_number("gps.rinex.reference_heading_deg", "deg",
                           "none: the first valid solution's", Bounds::any(),
                           "the heading the estimates are judged against (without it, σ is about "
                           "the mean and summary.json's recorded.mean_heading_deg the mean)"),
      key::section("gps.start", "GPS time of t = 0: `date`, or `week` and `tow_s`"),
      allowing(key::text("gps.start.date", KeyDefault::none, "none: `week`, `tow_s`", "",
                         "GPS time of t = 0 as a UTC date (leap seconds applied)"),
               "`YYYY-MM-DDTHH:MM:SS[Z]`, from 1980-01-06"),
      key::integer("gps.start.week", "week", 2086, Bounds::closed(0, 1e5),
                   "full GPS week of t = 0 (without `date`)"),
      key::number("gps.start.tow_s", "s", 0.0, Bounds{0.0, 604800.0, false, true},
                  "time of week of t = 0 (without `date`)"),
      key::section("gps.constellation", "the satellites"),
      key::choice("gps.constellation.source", kFixed, "builtin", {"builtin", "yuma", "sem"},
                  "`builtin`: Walker 24/6/1 at 55 deg, circular, half-sidereal-day period, PRNs "
                  "1–24, applicable at the start; `yuma`/`sem`: an almanac file"),
      key::computed_integer("gps.constellation.week", "week", "`gps.start.week`",
                            Bounds::closed(0, 1e5),
                            "built-in constellation only: its reference epoch (a later day of "
                            "the same sky, as the look-up-table study's apply day, keeps the "
                            "survey's)"),
      key::computed_number("gps.constellation.toa_s", "s", "`gps.start.tow_s`",
                           Bounds{0.0, 604800.0, false, true},
                           "built-in constellation only: the time of week of its epoch"),
      key::file("gps.constellation.file", kRequired, "",
                "`yuma`, `sem`: relative to the scenario's folder; written absolute in the "
                "resolved scenario. Weeks below 1024 are taken modulo 1024 and resolved to the "
                "full week nearest `gps.start`; more than 26 weeks from the start is an error"),
      key::section("gps.platform", "where the antennas are"),
      key::choice("gps.platform.type", kFixed, "leo", {"leo", "ground"},
                  "a spacecraft in a circular orbit, or a tilt table on the ground"),
      key::choice("gps.platform.attitude", KeyDefault::computed,
                  "`truth` (LEO), `reference` (ground)", {"truth", "reference"},
                  "the antennas turn with the closed loop's truth angle, or follow the reference "
                  "profile exactly (a position-controlled tilt table)"),
      key::number("gps.platform[type=ground].latitude_deg", "deg", 52.2183, Bounds::closed(-90, 90),
                  "the site (ESTEC, Noordwijk); reference frame ENU"),
      key::number("gps.platform[type=ground].longitude_deg", "deg", 4.4203,
                  Bounds::closed(-180, 360), "the site's longitude"),
      key::number("gps.platform[type=ground].height_m", "m", 45.0, Bounds::closed(-500, 1e5),
                  "the site's height"),
      key::number("gps.platform[type=ground].table_height_m", "m", PlatformParams{}.table_height_m,
                  Bounds::closed(0, 1000),
                  "the antenna plane above the site origin (for site-frame reflectors)"),
      key::choice("gps.platform[type=ground].axis", kFixed, "table", {"table", "vertical"},
                  "θ about the tilt table's horizontal axis, or about the local vertical (θ the "
                  "baseline's heading, clockwise from north: a static ground pair)"),
      key::number("gps.platform[type=ground].heading_deg", "deg", 0.0, Bounds::any(),
                  "the table's fixed axes: body = R_x(inner tilt) R_y(θ) R_z(heading) · "
                  "reference"),
      key::number("gps.platform[type=ground].inner_tilt_deg", "deg", 0.0, Bounds::any(),
                  "the inner tilt of the above"),
      key::number("gps.platform[type=leo].altitude_km", "km", 800.0, Bounds::closed(150, 20000),
                  "circular orbit; reference frame LVLH (x along track, y orbit normal, z "
                  "zenith); θ turns the body about y"),
      key::number("gps.platform[type=leo].inclination_deg", "deg", 98.6, Bounds::closed(0, 180),
                  "the orbit's inclination"),
      key::number("gps.platform[type=leo].raan_deg", "deg", 0.0, Bounds::any(),
                  "the node, as an ECEF longitude at t = 0"),
      key::number("gps.platform[type=leo].argument_of_latitude_deg", "deg", 0.0, Bounds::any(),
                  "the argument of latitude at t = 0"),
      key::number("gps.platform[type=leo].earth_margin_km", "km", 100.0, Bounds::non_negative(),
                  "rays passing lower above the Earth are blocked"),
      key::section("gps.antennas", "the two antennas"),
      key::vector3("gps.antennas.antenna1_m", "m (body)", {0.5, 0.0, 0.0},
                   "the baseline is antenna 1 − antenna 2; boresight is body +z"),
      allowing(key::vector3("gps.antennas.antenna2_m", "m (body)", {-0.5, 0.0, 0.0},
                            "the second antenna"),
               "baseline > 1 mm"),
      key::number("gps.antennas.elevation_mask_deg", "deg", 10.0, Bounds::closed(-10, 89),
                  "about the boresight"),
      key::number("gps.antennas.cn0_zenith_dbhz", "dB-Hz", antennas.cn0_zenith_dbhz,
                  Bounds::closed(20, 70), "C/N0 at the boresight"),
      key::number("gps.antennas.gain_roll_off_db", "dB", antennas.gain_roll_off_db,
                  Bounds::closed(0, 40),
                  "gain G(el) = −roll_off (1 − sin el): −roll_off at the horizon, −2 roll_off at "
                  "nadir"),
      key::number("gps.antennas.line_bias_mm", "mm", 0.0, Bounds::any(),
                  "differential line bias added to every phase"),
  };
}

std::vector<KeySpec> multipath_keys() {
  const PlaneReflector plane;
  return {
      key::list("multipath", "none", "list of maps", "generators, summed"),
      key::choice("multipath[].type", kRequired, "",
                  {"preset", "plane", "point", "phase_ar1", "attitude_ar1", "recorded"},
                  "the generator's kind"),
      key::choice("multipath[type=preset].name", kRequired, "",
                  {"estec_facility", "leo_spacecraft"},
                  "the facility's wall (7.5 m east, 0.08: plastic-covered, see the look-up "
                  "table), the top edge of the parapet (2.2 m south, 0.95 m high, a scatterer, "
                  "0.12: its face is below the antenna plane, where a vertical plane has no "
                  "specular point), the motor casing (body frame, 0.35 m below, 0.38) and the "
                  "lightning rod (0.17); or a solar panel (body frame, beside and 0.3 m below "
                  "the antennas, 0.25) and a boom tip (0.15)"),
      key::choice("multipath[].frame", kFixed, "site", names_of(kReflectorFrameNames),
                  "plane, point: the frame of its coordinates"),
      key::vector3("multipath[type=plane].center_m", "m", {0, 0, 0},
                   "a finite plane (rectangle centre ± half_u·u ± half_v·(n × u)), specular "
                   "reflection by the image method: δ = 2 h (n·s) where the specular point lies "
                   "on it"),
      key::vector3("multipath[type=plane].normal", "", {0, 0, 1}, "n, not the zero vector"),
      allowing(key::vector3("multipath[type=plane].axis_u", "", {1, 0, 0}, "u"),
               "perpendicular to `normal`"),
      key::number("multipath[type=plane].half_u_m", "m", plane.half_u_m, Bounds::positive(),
                  "half its extent along u"),
      key::number("multipath[type=plane].half_v_m", "m", plane.half_v_m, Bounds::positive(),
                  "half its extent along n × u"),
      key::number("multipath[type=plane].coefficient", "", plane.coefficient,
                  Bounds::closed(0.0, 1.0), "reflected amplitude over incident"),
      key::number("multipath[type=plane].phase_deg", "deg", 180.0, Bounds::any(),
                  "phase of the reflection"),
      key::vector3("multipath[type=point].position_m", "m", {1, 0, 0},
                   "a point scatterer: δ = |p − r| − (r − p)·s"),
      key::number("multipath[type=point].coefficient", "", PointScatterer{}.coefficient,
                  Bounds::closed(0.0, 1.0), "scattered amplitude over incident"),
      key::number("multipath[type=point].phase_deg", "deg", 0.0, Bounds::any(),
                  "phase of the scattering"),
      key::number("multipath[type=phase_ar1].a_mp", "", 0.98, Bounds::open(-1.0, 1.0),
                  "the paper's G_mp(z) = b/(z − a) on each satellite's differential phase, "
                  "started stationary at each pass"),
      key::number("multipath[type=phase_ar1].b_mp_deg", "deg of phase", 1.0, Bounds::non_negative(),
                  "b of the above"),
      key::number("multipath[type=attitude_ar1].a_mp", "", 0.98, Bounds::open(-1.0, 1.0),
                  "the same on the attitude: the phase error a rotation x_mp of the baseline "
                  "causes (the paper's fit: σ = 0.22 deg)"),
      key::number("multipath[type=attitude_ar1].b_mp_deg", "deg", 0.044, Bounds::non_negative(),
                  "b of the above"),
      key::file("multipath[type=recorded].file", kRequired, "",
                "a CSV `t_s,error_deg` on the attitude, linearly interpolated"),
      key::number("multipath[type=recorded].time_scale", "", 1.0, Bounds::positive(),
                  "played at `time_scale` × speed"),
      key::flag("multipath[type=recorded].wrap", true, "wrapped at its end, or held"),
  };
}

std::vector<KeySpec> receiver_keys() {
  const ReceiverModelParams receiver;
  return {
      key::section("receiver", "the receiver (truth side) and its software"),
      key::number("receiver.phase_noise_std_mm", "mm", 2.5, Bounds::non_negative(),
                  "white noise on the differential phase (1σ)"),
      key::number("receiver.cn0_noise_std_db", "dB", receiver.cn0_noise_std_db,
                  Bounds::non_negative(), "C/N0 noise (0: none)"),
      key::number("receiver.cn0_resolution_db", "dB", receiver.cn0_resolution_db,
                  Bounds::non_negative(), "C/N0 rounding (0: none)"),
      key::number("receiver.cn0_jump_probability", "per epoch, satellite and antenna",
                  receiver.cn0_jump_probability, Bounds::closed(0, 1),
                  "a step in the reported C/N0 (the receiver's estimator), kept for the pass"),
      key::number("receiver.cn0_jump_std_db", "dB", receiver.cn0_jump_std_db,
                  Bounds::non_negative(), "the steps' size (1σ, normal)"),
      key::number("receiver.cycle_slip_probability", "per epoch and satellite",
                  receiver.cycle_slip_probability, Bounds::closed(0, 1), "±1 cycle, not flagged"),
      key::integer("receiver.channels", "", receiver.channels,
                   Bounds::closed(1, kMaxTrackedSatellites), "satellites tracked at most"),
      key::number("receiver.code_noise_std_m", "m", receiver.code_noise_std_m,
                  Bounds::non_negative(),
                  "white noise on each antenna's pseudorange (1σ; RINEX output only)"),
      key::choice("receiver.clocks", kFixed, "shared", {"shared", "separate"},
                  "one receiver clock for both antennas (it cancels in the differential phase), "
                  "or one per antenna (separate receivers): the differential phase then carries "
                  "c (dt_r2 − dt_r1) / λ and the sampling offset −ρ̇ (dt_r2 − dt_r1) / λ, and the "
                  "software takes their common part as an unknown each epoch"),
      key::number("receiver.clock_offset_s", "s", receiver.clock.offset_s,
                  Bounds::closed(-1e-3, 1e-3),
                  "antenna 1's clock at t = 0 (separate clocks: antenna 2's is its negative); "
                  "within a millisecond, as receivers steer their clocks (the files' epochs are "
                  "tagged at true time, the offset's sampling effect linear in it)"),
      key::number("receiver.clock_drift_s_per_s", "s/s", receiver.clock.drift_s_per_s,
                  Bounds::closed(-1e-3, 1e-3),
                  "antenna 1's clock drift (separate clocks: antenna 2's is its negative)"),
      key::number("receiver.clock_random_walk_s_per_sqrt_s", "s/√s",
                  receiver.clock.random_walk_s_per_sqrt_s, Bounds::non_negative(),
                  "each clock's random walk, q √Δt per epoch (1σ)"),
      key::section("receiver.software", "the receiver software under test"),
      allowing(key::computed_vector3("receiver.software.baseline_m", "m (body)", "the antennas'",
                                     "the software's nominal baseline (configuration, not truth)"),
               "longer than 1 mm"),
      key::choice("receiver.software.solution", kFixed, "single_axis",
                  {"single_axis", "baseline_3d"},
                  "θ by Gauss–Newton with |b| known, or b by linear LS and θ from it"),
      key::flag("receiver.software.estimate_line_bias", false,
                "a residual line bias as an LS unknown"),
      key::flag("receiver.software.elevation_weighting", false,
                "LS weights 2 / (1 + 1/sin²(el)) (RTKLIB's model with equal terms; 1 at the "
                "zenith, the ADOP in its units); the SNR technique's regression assumes equal "
                "weights"),
      key::number("receiver.software.max_adop", "", 20.0, Bounds::positive(),
                  "above it the solution is `singular_geometry` (invalid)"),
      key::section("receiver.software.line_bias", "the line bias the software removes"),
      key::choice("receiver.software.line_bias.mode", KeyDefault::computed,
                  "`none` (LEO), `self_survey` (ground)", names_of(kLineBiasModeNames),
                  "none, a known one, or surveyed"),
      key::number("receiver.software.line_bias.known_mm", "mm", 0.0, Bounds::any(),
                  "`known`: its value"),
      key::number("receiver.software.line_bias.survey_duration_s", "s", 3600.0,
                  Bounds::non_negative(),
                  "`self_survey`: the circular mean of the phase residuals at the known "
                  "attitude over this first span; then frozen"),
      key::number("receiver.software.line_bias.survey_attitude_deg", "deg", 0.0, Bounds::any(),
                  "`self_survey`: the known attitude"),
      key::flag("receiver.software.attitude_known", false,
                "the software knows the attitude stays at `survey_attitude_deg` (a fixed "
                "table): directions and residuals for a look-up-table survey are taken there"),
  };
}

std::vector<KeySpec> software_lut_keys() {
  return {
      key::section("receiver.software.lut", "look-up-table compensation"),
      key::file("receiver.software.lut.file", KeyDefault::none, "none",
                "the look-up table (from `gpsatt lut build`); absent: no compensation. "
                "Single-axis solution only"),
      key::choice("receiver.software.lut.interpolation", kFixed,
                  name_of(kLutInterpolationNames, LutInterpolation::bilinear),
                  names_of(kLutInterpolationNames),
                  "bilinear over the corners that hold a value, weights renormalised"),
      key::choice("receiver.software.lut.lookup", kFixed, "estimate", {"estimate", "known"},
                  "directions from the LS estimate (iterated) or from the known attitude"),
      key::flag("receiver.software.lut.iterate", true,
                "iterate attitude → directions → corrections where the bound is below 1"),
      key::integer("receiver.software.lut.max_iterations", "", 10, Bounds::closed(1, 100),
                   "passes at most"),
      key::number("receiver.software.lut.tolerance_deg", "deg", 1e-4, Bounds::positive(),
                  "stop when the attitude changes by less"),
  };
}

std::vector<KeySpec> snr_keys() {
  const SnrConfig snr;
  const ReflectorModelConfig& r = snr.reflector;
  const std::string p = "receiver.software.snr.";
  const std::string q = p + "reflector.";
  return {
      key::section("receiver.software.snr", "SNR compensation (see its section in the README)"),
      key::flag(p + "enabled", snr.enabled,
                "SNR compensation before the LS attitude (after the table where there is one). "
                "Single-axis solution only"),
      key::choice(p + "method", kFixed, name_of(kSnrMethodNames, snr.method),
                  names_of(kSnrMethodNames),
                  "the derivative of the differential amplitude (the paper's, with the keys "
                  "below), or a model of the reflectors fitted to both antennas' C/N0 "
                  "(`reflector.*`)"),
      key::choice(p + "scaling", kFixed, name_of(kSnrScalingNames, snr.scaling),
                  names_of(kSnrScalingNames),
                  "the per-satellite regression with regions, or the paper's ±`k_abs` "
                  "everywhere"),
      key::choice(p + "derivative", kFixed, name_of(kSnrDerivativeNames, snr.derivative),
                  names_of(kSnrDerivativeNames), "the causal derivative of ΔA"),
      key::integer(p + "kalman_order", "", snr.kalman_order, Bounds::closed(2, 3),
                   "the differentiator's polynomial order: 2 constant acceleration (white "
                   "jerk), 3 constant jerk (white snap)"),
      key::number(p + "jerk_psd", "√Hz² s⁻⁵ (order 3: s⁻⁷)", snr.jerk_psd, Bounds::positive(),
                  "the differentiator's driving density (for the correction)"),
      key::number(p + "k_jerk_psd", "as `jerk_psd`", snr.k_jerk_psd, Bounds::positive(),
                  "the wider differentiator's, for the estimate of k"),
      key::integer(p + "window_samples", "samples", snr.window_samples, Bounds::closed(3, 1024),
                   "`derivative: window`: the one-sided line fit (lag (N − 1)/2 samples)"),
      key::integer(p + "settle_samples", "samples", snr.settle_samples, Bounds::closed(1, 100000),
                   "samples of a pass before its derivative is used"),
      key::computed_number(p + "cn0_noise_db", "dB", "`receiver.cn0_noise_std_db`",
                           Bounds::non_negative(),
                           "the C/N0 noise the software assumes (the differentiator's "
                           "measurement noise); not 0 with `cn0_resolution_db` 0"),
      key::computed_number(p + "cn0_resolution_db", "dB", "`receiver.cn0_resolution_db`",
                           Bounds::non_negative(), "the C/N0 rounding the software assumes"),
      key::number(p + "k_abs", "√Hz s⁻¹ / rad", snr.k_abs, Bounds::positive(),
                  "`scaling: fixed`: |k|"),
      key::integer(p + "regression_samples", "epochs", snr.regression_samples,
                   Bounds::closed(10, 10000),
                   "the per-satellite regressions' window (the regions, k, and the slope with "
                   "`regression: per_satellite`)"),
      key::number(p + "smoothing_s", "s", snr.smoothing_s, Bounds::non_negative(),
                  "the first-order low-pass applied alike to both series of the regression (0: "
                  "none)"),
      key::choice(p + "regression", kFixed, name_of(kSnrRegressionNames, snr.regression),
                  names_of(kSnrRegressionNames),
                  "where the correction's slope comes from: all satellites' LS residuals at once "
                  "with the LS projection modelled, or each satellite's alone"),
      key::flag(p + "lead", snr.lead,
                "`joint`: the derivative's own rate as a second term (learns the "
                "differentiator's lag; Kalman derivative only)"),
      allowing(key::number(p + "joint_memory_samples", "epochs", snr.joint_memory_samples,
                           Bounds::closed(10.0, 100000.0),
                           "`joint`: the time constant of its exponential forgetting (counted "
                           "in epochs that add pairs; its weights grow towards it, so it must "
                           "exceed `min_samples`)"),
               "above `min_samples`"),
      key::number(p + "min_correlation", "", snr.classifier.min_correlation,
                  Bounds::closed(0.0, 1.0), "|r| below it: R3"),
      key::number(p + "offset_threshold_deg", "deg", 2.0, Bounds::non_negative(),
                  "|offset| above it: R2"),
      range_computed(
          key::computed_integer(p + "min_samples", "pairs",
                                "the smaller of " + std::to_string(snr.classifier.min_samples) +
                                    " and `regression_samples`",
                                Bounds::any(),
                                "fewer (in the window, or in the joint regression's weights): "
                                "no region, no compensation"),
          "3 … `regression_samples`"),
      key::flag(p + "compensate_offset", snr.compensate_offset,
                "in R2, subtract the fitted offset too (lowers each satellite's multipath a "
                "little more, but worsens the LS attitude)"),
      key::section("receiver.software.snr.reflector", "`method: reflector_model`"),
      key::computed_number(q + "gain_roll_off_db", "dB", "`gps.antennas.gain_roll_off_db`",
                           Bounds::non_negative(),
                           "the antenna's gain roll-off the software assumes (its data sheet)"),
      key::number(q + "decimation_s", "s", r.decimation_s, Bounds::positive(),
                  "each satellite's C/N0 and direction averaged over this for the fit"),
      key::number(q + "window_s", "s", r.window_s, Bounds::positive(),
                  "the fit's window: the samples of the last so many seconds"),
      key::number(q + "first_fit_s", "s", r.first_fit_s, Bounds::positive(),
                  "the first fit, after the first epoch; the next at 2, 4, 8, … times it "
                  "(the interval doubling) until the interval reaches `refit_interval_s`"),
      key::number(q + "refit_interval_s", "s", r.refit_interval_s, Bounds::positive(),
                  "the longest interval between refits"),
      key::number(q + "confirm_margin", "", r.confirm_margin, Bounds::closed(0.0, 1.0),
                  "after a fit on a full window, a refit is replaced by a check: the model in "
                  "use kept when it explains of the samples since the last fit or check at "
                  "least its fit's held-out share less this, and `min_validation`"),
      key::integer(q + "max_confirmations", "", r.max_confirmations, Bounds::closed(0, 1000),
                   "checks in a row at most before a refit (0: every refit done)"),
      key::number(q + "search_margin", "", r.search_margin, Bounds::closed(-1.0, 1.0),
                  "after a search for one more reflector found none (with one or more), the "
                  "later fits with as many search again only when the model "
                  "explains less than (1 − this) of its share of the training C/N0 then: a new "
                  "reflector explaining more than this share of it (negative: a search at "
                  "every fit)"),
      key::number(q + "extent_m", "m", r.extent_m, Bounds::closed(0.5, 20.0),
                  "the search grid for a new reflector: ± this about each antenna"),
      key::number(q + "grid_step_m", "m", r.grid_step_m, Bounds::closed(0.02, 1.0),
                  "its step (the cells, (2 extent / step + 1)³, are at most 101³)"),
      key::integer(q + "discovery_samples", "samples", r.discovery_samples,
                   Bounds::closed(100, 100000),
                   "the search's samples at most (spread over the window)"),
      key::integer(q + "refine_samples", "samples", r.refine_samples, Bounds::closed(100, 100000),
                   "a reflector's position is refined on at most so many samples (spread "
                   "over the window; its coefficients are then fitted on the fit's samples)"),
      key::integer(q + "fit_samples", "samples", r.fit_samples, Bounds::closed(500, 100000),
                   "a fit uses at most so many of its window's samples, a check of its new "
                   "ones (spread)"),
      key::integer(q + "segment_samples", "samples", r.segment_samples, Bounds::closed(5, 10000),
                   "the search's coarse stage sums a satellite pass coherently over at most so "
                   "many consecutive samples"),
      key::integer(q + "candidates", "", r.candidates, Bounds::closed(1, 20),
                   "the coarse stage's best peaks of each kind the fine stage searches around"),
      key::integer(q + "max_reflectors", "", r.max_reflectors, Bounds::closed(1, 8),
                   "reflectors in the model at most"),
      key::number(q + "min_gain", "", r.min_gain, Bounds::closed(0.0, 1.0),
                  "a new reflector is kept when it explains this share of the de-trended C/N0 "
                  "variance"),
      key::number(q + "holdout_share", "", r.holdout_share, Bounds::closed(0.05, 0.5),
                  "the window's last share, held out to validate the model"),
      key::number(q + "min_validation", "", r.min_validation, Bounds::closed(0.0, 1.0),
                  "published only if it explains this share of the held-out de-trended C/N0 "
                  "variance"),
      key::number(q + "max_coefficient", "", r.max_coefficient, Bounds::open(0.0, 1.0),
                  "a model with a larger reflection coefficient is not published"),
      key::number(q + "attitude_smoothing_s", "s", r.attitude_smoothing_s, Bounds::non_negative(),
                  "the lines of sight are turned into the body frame at the LS attitude through a "
                  "fading-memory tracker of this memory (0: the epoch's own)"),
      key::number(q + "gate_time_constant_s", "s", r.gate_time_constant_s, Bounds::positive(),
                  "the per-satellite gate's memory"),
      key::number(q + "gate_min_explained", "", r.gate_min_explained, Bounds::closed(-1.0, 1.0),
                  "a satellite is corrected while the share of its predicted C/N0 deviation "
                  "that the measured one bears out is above this"),
      key::number(q + "gate_floor_db", "dB", r.gate_floor_db, Bounds::non_negative(),
                  "added to the predicted deviation in the gate's share (per antenna): weaker "
                  "predictions are not corrected"),
      key::integer(q + "gate_min_samples", "epochs", r.gate_min_samples, Bounds::closed(1, 100000),
                   "epochs of a pass before it is corrected"),
  };
}

std::vector<KeySpec> ambiguity_keys() {
  const AmbiguityConfig a;
  const std::string p = "receiver.software.ambiguity.";
  return {
      key::section("receiver.software.ambiguity", "the single-axis ambiguity search"),
      key::flag(p + "search_every_epoch", a.search_every_epoch,
                "a cold search at every epoch (to measure single-epoch success) instead of "
                "keeping fixes over a pass"),
      key::number(p + "grid_step_deg", "deg", 0.25, Bounds::closed(0.01, 5.0),
                  "grid of the single-axis search"),
      key::number(p + "search_center_deg", "deg", 0.0, Bounds::any(),
                  "an a-priori attitude (nadir pointing, the commanded table angle)"),
      key::number(p + "search_half_width_deg", "deg", 180.0, Bounds::closed(0.5, 180.0),
                  "a window about it, a prior that may only choose among near-equal "
                  "candidates: the best minimum inside must also be the best of the whole "
                  "circle, or the search refuses; 180 = no prior"),
      key::number(p + "max_residual_rms_cycles", "cycles", a.max_residual_rms_cycles,
                  Bounds::closed(0.001, 0.5), "a cold fix needs residuals below this"),
      key::number(p + "ratio_threshold", "", a.ratio_threshold, Bounds::at_least(1.0),
                  "and the second-best minimum's cost at least this times the best's"),
      key::integer(p + "min_satellites", "", a.min_satellites,
                   Bounds::closed(2, kMaxTrackedSatellites), "satellites for a cold fix"),
      key::number(p + "slip_threshold_cycles", "cycles", a.slip_threshold_cycles,
                  Bounds::closed(0.01, 0.5), "a fixed residual beyond it loses its fix (a slip)"),
      key::number(p + "new_fix_threshold_cycles", "cycles", a.new_fix_threshold_cycles,
                  Bounds::closed(0.01, 0.5),
                  "a new satellite is fixed from the current attitude when its residual is "
                  "below it"),
  };
}

std::vector<KeySpec> join(std::vector<std::vector<KeySpec>> parts) {
  std::vector<KeySpec> out;
  for (auto& part : parts)
    for (KeySpec& k : part) out.push_back(std::move(k));
  return out;
}

}  // namespace

std::vector<KeyGroup> gps_key_groups() {
  KeyGroup world{"GPS sections",
                 "A scenario with a `gps` section runs the GPS chain; `multipath` and `receiver` "
                 "need it. models/gps/MEASUREMENTS.md describes the receiver's measurement model.",
                 join({world_keys(), multipath_keys()})};
  KeyGroup receiver{"Receiver",
                    "The receiver and the software under test; estimators/GPS_ATTITUDE.md "
                    "describes the software.",
                    join({receiver_keys(), software_lut_keys(), snr_keys(), ambiguity_keys()})};
  return {world, receiver};
}

}  // namespace gpsatt
