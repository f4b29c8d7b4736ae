#include "sim/scenario/scenario_gps.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>

#include "models/gps/gps_time.hpp"
#include "sim/io/lut_file.hpp"

namespace gpsatt {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Eigen::Vector3d to_vector(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

Eigen::Vector3d unit_vector(MapReader& r, const char* key) {
  const Eigen::Vector3d v = to_vector(r.vector3(key));
  if (v.norm() < 1e-9) r.fail(key, "must not be the zero vector");
  return v.normalized();
}

void read_multipath(MapReader& top, MultipathParams& m) {
  // Each reflector is traced for every satellite and epoch: a bounded list.
  std::vector<MapReader> items = top.list("multipath", 1000, "multipath entries");
  for (MapReader& item : items) {
    const std::string type = item.required_choice("type");
    item.variant(type);
    if (type == "preset") {
      const std::string name = item.required_choice("name");
      const MultipathParams preset =
          name == "estec_facility" ? estec_facility_reflectors() : leo_spacecraft_reflectors();
      m.planes.insert(m.planes.end(), preset.planes.begin(), preset.planes.end());
      m.points.insert(m.points.end(), preset.points.begin(), preset.points.end());
    } else if (type == "plane") {
      PlaneReflector p;
      p.frame = item.enum_choice("frame", kReflectorFrameNames);
      p.center = to_vector(item.vector3("center_m"));
      p.normal = unit_vector(item, "normal");
      const Eigen::Vector3d u = unit_vector(item, "axis_u");
      if (std::abs(u.dot(p.normal)) > 1e-6) item.fail("axis_u", "must be perpendicular to normal");
      p.axis_u = u;
      p.half_u_m = item.number("half_u_m");
      p.half_v_m = item.number("half_v_m");
      p.coefficient = item.number("coefficient");
      p.phase_rad = item.number("phase_deg") * kDeg;
      m.planes.push_back(p);
    } else if (type == "point") {
      PointScatterer p;
      p.frame = item.enum_choice("frame", kReflectorFrameNames);
      p.position = to_vector(item.vector3("position_m"));
      p.coefficient = item.number("coefficient");
      p.phase_rad = item.number("phase_deg") * kDeg;
      m.points.push_back(p);
    } else if (type == "phase_ar1") {
      // b in degrees of differential phase; the model works in cycles.
      Ar1Params p;
      p.a = item.number("a_mp");
      p.b = item.number("b_mp_deg") / 360.0;
      m.phase_ar1.push_back(p);
    } else if (type == "attitude_ar1") {
      Ar1Params p;
      p.a = item.number("a_mp");
      p.b = item.number("b_mp_deg") * kDeg;
      m.attitude_ar1.push_back(p);
    } else {
      const std::string path = item.required_path("file");
      const double scale = item.number("time_scale");
      const bool wrap = item.flag("wrap");
      try {
        m.recorded.push_back(read_recorded_stream(path, scale, wrap));
      } catch (const DataFileError& e) {
        throw InputError(e.what());
      }
    }
    item.finish();
  }
}

}  // namespace

// The paper's facility (ENU site frame, origin on the roof below the table, antennas 1.3 m up):
// a wall 7.5 m to the east, the parapet 2.2 m to the south and 0.95 m high (below the antenna
// plane: its top edge scatters), a lightning rod about 0.6 m outside the radome, and the metallic
// motor casing under the antenna support (body frame). The paper gives no coefficients. They
// are chosen for its two facts: a differential-phase error of about 10.8 deg (1σ) with 2.5 mm
// receiver noise, and a residual near the receiver noise after a 1 deg look-up table (6.1
// deg). The second needs the wall weak (it is covered in plastic sheets): its reflection,
// 7.5 m away, fringes with a period of minutes, faster than 1 deg cells can follow, and at
// 0.25 it left 7.0 deg after the table.
MultipathParams estec_facility_reflectors() {
  MultipathParams m;
  m.planes.push_back({.center = {7.5, 0.0, 3.0},  // the wall
                      .normal = {-1.0, 0.0, 0.0},
                      .axis_u = {0.0, 1.0, 0.0},
                      .half_u_m = 15.0,
                      .half_v_m = 3.0,
                      .coefficient = 0.08});
  // The parapet's face is below the antenna plane, where a vertical plane cannot give a
  // specular point (the reflected ray keeps its elevation, so it would meet the face above its
  // top): what reaches the antennas comes from its top edge, modelled as a scatterer there.
  m.points.push_back({.position = {0.0, -2.2, 0.95}, .coefficient = 0.12});
  m.planes.push_back({.frame = ReflectorFrame::body,  // the motor casing
                      .center = {0.0, 0.0, -0.35},
                      .normal = {0.0, 0.0, 1.0},
                      .axis_u = {1.0, 0.0, 0.0},
                      .half_u_m = 0.3,
                      .half_v_m = 0.3,
                      .coefficient = 0.38});
  m.points.push_back({.position = {-1.4, 0.3, 1.9}, .coefficient = 0.17});  // the lightning rod
  return m;
}

// A spacecraft (body frame, antennas on the zenith face at z = 0): a solar-panel plane beside
// the antennas, a little below them, and a boom tip above and to the side.
MultipathParams leo_spacecraft_reflectors() {
  MultipathParams m;
  m.planes.push_back({.frame = ReflectorFrame::body,  // the solar panel
                      .center = {0.0, 1.6, -0.3},
                      .normal = {0.0, 0.0, 1.0},
                      .axis_u = {1.0, 0.0, 0.0},
                      .half_u_m = 0.8,
                      .half_v_m = 1.0,
                      .coefficient = 0.25});
  m.points.push_back(
      {.frame = ReflectorFrame::body, .position = {0.3, -0.9, 1.2}, .coefficient = 0.15});
  return m;
}

// `gps.source: rinex`: the files read and matched now, so that their errors come before a run.
void read_rinex_section(MapReader& gps, GpsConfig& g) {
  MapReader r = gps.map("rinex");
  RecordedGpsParams p;
  p.base_path = r.required_path("base");
  p.rover_path = r.required_path("rover");
  p.nav_path = r.required_path("nav");
  p.codes.phase = r.text("phase_code");
  p.codes.pseudorange = r.text("pseudorange_code");
  p.codes.snr = r.text("snr_code");
  const bool separate = r.choice("clocks") == "separate";
  p.separate_clocks = separate;
  if (r.has("base_position_ecef_m")) {
    p.base_position_ecef_m = to_vector(r.vector3("base_position_ecef_m", std::array<double, 3>{}));
    const double radius = p.base_position_ecef_m.norm();
    if (!(radius > 6.0e6 && radius < 7.0e6))
      r.fail("base_position_ecef_m",
             "must be near the Earth's surface (6000 to 7000 km from "
             "its centre)");
  }
  g.has_reference_heading = r.has("reference_heading_deg");
  if (g.has_reference_heading)
    g.reference_heading_rad = r.number("reference_heading_deg", 0.0) * kDeg;
  r.finish();
  try {
    g.recorded = load_recorded_gps(p);
  } catch (const DataFileError& e) {
    throw InputError(e.what());
  }
  g.start_week = g.recorded->start_week;
  g.start_tow_s = g.recorded->start_tow_s;
  g.software.ambiguity.common_offset = separate;
  g.software.estimate_line_bias = separate;
}

void read_gps_sections(MapReader& top, GpsConfig& g) {
  if (!top.has("gps")) {
    for (const char* key : {"multipath", "receiver"}) {
      if (top.has(key)) top.fail(key, "needs a 'gps' section (the GPS chain is off without it)");
    }
    return;
  }
  g.enabled = true;
  MapReader gps = top.map("gps");
  g.source = gps.choice("source") == "rinex" ? GpsConfig::Source::rinex : GpsConfig::Source::model;
  const bool recorded = g.source == GpsConfig::Source::rinex;
  if (recorded) {
    for (const char* key : {"start", "constellation"}) {
      if (gps.has(key)) gps.fail(key, "comes from the RINEX files with `source: rinex`");
    }
    read_rinex_section(gps, g);
  } else if (gps.has("rinex")) {
    gps.fail("rinex", "needs `source: rinex`");
  }

  // Time of scenario t = 0.
  if (!recorded) {
    MapReader start = gps.map("start");
    if (start.has("date")) {
      const std::string date = start.text("date");
      const auto t = gps_time_from_utc(date);
      if (!t) start.fail("date", "expected a UTC date YYYY-MM-DDTHH:MM:SS from 1980-01-06 on");
      g.start_week = t->week;
      g.start_tow_s = t->seconds_of_week;
    } else {
      g.start_week = static_cast<int>(start.integer("week"));
      g.start_tow_s = start.number("tow_s");
    }
    start.finish();
  }
  if (!recorded) {
    MapReader c = gps.map("constellation");
    const std::string source = c.choice("source");
    if (source == "builtin") {
      // Its reference epoch: gps.start unless given (a later day of the same sky, as the
      // look-up-table study's apply day, keeps the survey's).
      const int week = static_cast<int>(c.integer("week", g.start_week));
      const double toa = c.number("toa_s", g.start_tow_s);
      g.almanac = walker_constellation(week, toa);
    } else {
      const std::string path = c.required_path("file");
      try {
        g.almanac = source == "yuma" ? read_yuma_almanac(path) : read_sem_almanac(path);
      } catch (const DataFileError& e) {
        throw InputError(e.what());
      }
      resolve_almanac_weeks(g.almanac, g.start_week);
      for (const AlmanacEntry& e : g.almanac.satellites) {
        const double weeks = (g.start_week - e.week) + (g.start_tow_s - e.toa_s) / 604800.0;
        if (std::abs(weeks) > 26.0) {
          throw InputError(path + ":" + std::to_string(e.line) + ": error: the almanac (PRN " +
                           std::to_string(e.prn) + ", week " + std::to_string(e.week) + ") is " +
                           format_double(std::round(weeks)) +
                           " weeks from gps.start: cannot resolve its week; check gps.start");
        }
      }
    }
    c.finish();
  }
  {
    MapReader p = gps.map("platform");
    const std::string type = p.choice("type");
    g.antennas_follow_reference =
        p.choice("attitude", type == "ground" ? "reference" : "truth") == "reference";
    p.variant(type);
    if (recorded && type != "ground") {
      p.fail("type", "must be `ground` with `gps.source: rinex` (recorded data of a static pair)");
    }
    if (type == "ground") {
      g.platform.kind = PlatformParams::Kind::ground;
      // The ESTEC GPS test facility, Noordwijk.
      if (!recorded) {  // recorded: the site is the base antenna's (below)
        g.platform.site.latitude_rad = p.number("latitude_deg") * kDeg;
        g.platform.site.longitude_rad = p.number("longitude_deg") * kDeg;
        g.platform.site.height_m = p.number("height_m");
        g.platform.table_height_m = p.number("table_height_m");
      }
      g.mount.heading_rad = p.number("heading_deg") * kDeg;
      g.mount.inner_tilt_rad = p.number("inner_tilt_deg") * kDeg;
      g.mount.axis =
          p.choice("axis") == "vertical" ? AntennaMount::Axis::vertical : AntennaMount::Axis::table;
      if (g.mount.axis == AntennaMount::Axis::vertical && g.mount.heading_rad != 0.0) {
        p.fail("heading_deg", "must be 0 with `axis: vertical` (θ is the heading itself)");
      }
      if (recorded) {
        // The site is the base antenna's.
        const GroundSiteParams site = ecef_to_geodetic(g.recorded->base_position_ecef_m);
        g.platform.site = site;
      }
    } else {
      g.platform.kind = PlatformParams::Kind::leo;
      g.platform.orbit.altitude_m = p.number("altitude_km") * 1e3;
      g.platform.orbit.inclination_rad = p.number("inclination_deg") * kDeg;
      g.platform.orbit.raan_rad = p.number("raan_deg") * kDeg;
      g.platform.orbit.argument_of_latitude_rad = p.number("argument_of_latitude_deg") * kDeg;
      g.platform.earth_margin_m = p.number("earth_margin_km") * 1e3;
    }
    p.finish();
  }
  {
    MapReader a = gps.map("antennas");
    g.antennas.position_body[0] = to_vector(a.vector3("antenna1_m"));
    g.antennas.position_body[1] = to_vector(a.vector3("antenna2_m"));
    if (g.antennas.baseline_body().norm() < 1e-3)
      a.fail("antenna2_m", "the baseline must be longer than 1 mm");
    g.antennas.elevation_mask_rad = a.number("elevation_mask_deg") * kDeg;
    if (!recorded) {  // the receiver model's (recorded data: in the files)
      g.antennas.cn0_zenith_dbhz = a.number("cn0_zenith_dbhz");
      g.antennas.gain_roll_off_db = a.number("gain_roll_off_db");
      g.antennas.line_bias_m = a.number("line_bias_mm") * 1e-3;
    }
    a.finish();
  }
  gps.finish();

  read_multipath(top, g.multipath);
  const MultipathParams& mp = g.multipath;
  if (recorded && !(mp.planes.empty() && mp.points.empty() && mp.phase_ar1.empty() &&
                    mp.attitude_ar1.empty() && mp.recorded.empty())) {
    top.fail("multipath", "is in the recorded data (`gps.source: rinex`): no generator there");
  }

  MapReader r = top.map("receiver");
  g.receiver.channels = static_cast<int>(r.integer("channels"));
  if (!recorded) {  // the receiver model's own keys (recorded data: unknown keys there)
    g.receiver.phase_noise_std_m = r.number("phase_noise_std_mm") * 1e-3;
    g.receiver.cn0_noise_std_db = r.number("cn0_noise_std_db");
    g.receiver.cn0_resolution_db = r.number("cn0_resolution_db");
    g.receiver.cn0_jump_probability = r.number("cn0_jump_probability");
    g.receiver.cn0_jump_std_db = r.number("cn0_jump_std_db");
    g.receiver.cycle_slip_probability = r.number("cycle_slip_probability");
    g.receiver.code_noise_std_m = r.number("code_noise_std_m");
    g.receiver.clock.clocks =
        r.choice("clocks") == "shared" ? ReceiverClocks::shared : ReceiverClocks::separate;
    g.receiver.clock.offset_s = r.number("clock_offset_s");
    g.receiver.clock.drift_s_per_s = r.number("clock_drift_s_per_s");
    g.receiver.clock.random_walk_s_per_sqrt_s = r.number("clock_random_walk_s_per_sqrt_s");
  }
  // The software is configured for the receivers it runs on (configuration, not truth): with
  // two clocks, their difference is its unknown each epoch, as on recorded data.
  if (!recorded && g.receiver.clock.clocks == ReceiverClocks::separate)
    g.software.ambiguity.common_offset = true;
  {
    MapReader s = r.map("software");
    GpsAttitudeConfig& c = g.software;
    // The software's nominal geometry: by default the antennas' and the platform's.
    c.baseline_body =
        to_vector(s.vector3("baseline_m", std::array<double, 3>{g.antennas.baseline_body().x(),
                                                                g.antennas.baseline_body().y(),
                                                                g.antennas.baseline_body().z()}));
    if (c.baseline_body.norm() < 1e-3) s.fail("baseline_m", "must be longer than 1 mm");
    c.mount = g.mount;
    c.three_dimensional = s.choice("solution") == "baseline_3d";
    // Two receivers' clock difference is an LS unknown each epoch, whatever the key says.
    c.estimate_line_bias = s.flag("estimate_line_bias") || c.ambiguity.common_offset;
    c.max_adop = s.number("max_adop");
    c.elevation_weighting = s.flag("elevation_weighting");
    {
      MapReader b = s.map("line_bias");
      c.line_bias_mode = b.enum_choice("mode", kLineBiasModeNames,
                                       g.platform.kind == PlatformParams::Kind::ground && !recorded
                                           ? LineBiasMode::self_survey
                                           : LineBiasMode::none);
      c.known_line_bias_cycles = b.number("known_mm") * 1e-3 / kL1WavelengthM;
      c.survey_duration_s = b.number("survey_duration_s");
      c.survey_theta_rad = b.number("survey_attitude_deg") * kDeg;
      b.finish();
    }
    c.attitude_known = s.flag("attitude_known");
    {
      MapReader l = s.map("lut");
      LutConfig& t = c.lut;
      if (l.has("file")) {
        t.table = std::make_shared<const MultipathTable>(read_table(l.required_path("file")));
      }
      t.interpolation = l.enum_choice("interpolation", kLutInterpolationNames);
      t.lookup_at_known_attitude = l.choice("lookup") == "known";
      t.iterate = l.flag("iterate");
      t.max_iterations = static_cast<int>(l.integer("max_iterations"));
      t.tolerance_rad = l.number("tolerance_deg") * kDeg;
      if (t.table && c.three_dimensional) {
        l.fail("file", "look-up-table compensation needs the single-axis solution");
      }
      l.finish();
    }
    {
      MapReader m = s.map("snr");
      // Each key's default is SnrConfig's own, through the key table.
      SnrConfig& t = c.snr;
      t.enabled = m.flag("enabled");
      t.method = m.enum_choice("method", kSnrMethodNames);
      {
        MapReader rm = m.map("reflector");
        ReflectorModelConfig& f = t.reflector;
        f.gain_roll_off_db = rm.number("gain_roll_off_db", g.antennas.gain_roll_off_db);
        f.decimation_s = rm.number("decimation_s");
        f.window_s = rm.number("window_s");
        f.first_fit_s = rm.number("first_fit_s");
        f.refit_interval_s = rm.number("refit_interval_s");
        f.confirm_margin = rm.number("confirm_margin");
        f.max_confirmations = static_cast<int>(rm.integer("max_confirmations"));
        f.search_margin = rm.number("search_margin");
        f.extent_m = rm.number("extent_m");
        f.grid_step_m = rm.number("grid_step_m");
        if (2.0 * f.extent_m / f.grid_step_m + 1.0 > 101.0)
          rm.fail("grid_step_m",
                  "the grid would have more than 101 cells a side (2 extent_m / "
                  "grid_step_m + 1)");
        f.discovery_samples = static_cast<int>(rm.integer("discovery_samples"));
        f.refine_samples = static_cast<int>(rm.integer("refine_samples"));
        f.fit_samples = static_cast<int>(rm.integer("fit_samples"));
        f.segment_samples = static_cast<int>(rm.integer("segment_samples"));
        f.candidates = static_cast<int>(rm.integer("candidates"));
        f.attitude_smoothing_s = rm.number("attitude_smoothing_s");
        f.max_reflectors = static_cast<int>(rm.integer("max_reflectors"));
        f.min_gain = rm.number("min_gain");
        f.holdout_share = rm.number("holdout_share");
        f.min_validation = rm.number("min_validation");
        f.max_coefficient = rm.number("max_coefficient");
        f.gate_time_constant_s = rm.number("gate_time_constant_s");
        f.gate_floor_db = rm.number("gate_floor_db");
        if (f.window_s / f.decimation_s > 1.0e5)
          rm.fail("window_s",
                  "holds more than 100000 samples a satellite (window_s / "
                  "decimation_s); lengthen decimation_s or shorten the window");
        f.gate_min_explained = rm.number("gate_min_explained");
        f.gate_min_samples = static_cast<int>(rm.integer("gate_min_samples"));
        if (f.window_s < 4.0 * f.decimation_s)
          rm.fail("window_s", "must hold at least four samples (4 decimation_s)");
        rm.finish();
      }
      t.scaling = m.enum_choice("scaling", kSnrScalingNames);
      t.derivative = m.enum_choice("derivative", kSnrDerivativeNames);
      t.kalman_order = static_cast<int>(m.integer("kalman_order"));
      t.jerk_psd = m.number("jerk_psd");
      t.k_jerk_psd = m.number("k_jerk_psd");
      t.window_samples = static_cast<int>(m.integer("window_samples"));
      t.settle_samples = static_cast<int>(m.integer("settle_samples"));
      t.cn0_noise_db = m.number("cn0_noise_db", g.receiver.cn0_noise_std_db);
      t.cn0_resolution_db = m.number("cn0_resolution_db", g.receiver.cn0_resolution_db);
      if (t.cn0_noise_db == 0.0 && t.cn0_resolution_db == 0.0) {
        m.fail("cn0_noise_db", "the differentiator needs a non-zero C/N0 noise or resolution");
      }
      t.k_abs = m.number("k_abs");
      t.regression_samples = static_cast<int>(m.integer("regression_samples"));
      t.smoothing_s = m.number("smoothing_s");
      t.regression = m.enum_choice("regression", kSnrRegressionNames);
      t.lead = m.flag("lead");
      t.joint_memory_samples = m.number("joint_memory_samples");
      t.classifier.min_correlation = m.number("min_correlation");
      t.classifier.offset_threshold_cycles = m.number("offset_threshold_deg") / 360.0;
      t.classifier.min_samples = static_cast<int>(
          m.integer("min_samples", std::min(t.classifier.min_samples, t.regression_samples),
                    Bounds::closed(3, t.regression_samples)));
      if (t.regression == SnrRegression::joint &&
          t.joint_memory_samples <= t.classifier.min_samples) {
        // Its weights grow towards the memory and would never reach min_samples.
        m.fail("joint_memory_samples",
               "must exceed min_samples (" + std::to_string(t.classifier.min_samples) + ")");
      }
      t.compensate_offset = m.flag("compensate_offset");
      if (t.enabled && c.three_dimensional) {
        m.fail("enabled", "SNR compensation needs the single-axis solution");
      }
      if (t.enabled && recorded && !g.recorded->has_snr) {
        m.fail("enabled", "the RINEX files have no " + g.recorded->params.codes.snr +
                              " (gps.rinex.snr_code): SNR compensation needs it");
      }
      m.finish();
    }
    {
      MapReader a = s.map("ambiguity");
      AmbiguityConfig& m = c.ambiguity;
      m.search_every_epoch = a.flag("search_every_epoch");
      m.grid_step_rad = a.number("grid_step_deg") * kDeg;
      m.search_center_rad = a.number("search_center_deg") * kDeg;
      m.search_half_width_rad = a.number("search_half_width_deg") * kDeg;
      m.max_residual_rms_cycles = a.number("max_residual_rms_cycles");
      m.ratio_threshold = a.number("ratio_threshold");
      m.min_satellites = static_cast<int>(a.integer("min_satellites"));
      m.slip_threshold_cycles = a.number("slip_threshold_cycles");
      m.new_fix_threshold_cycles = a.number("new_fix_threshold_cycles");
      a.finish();
    }
    s.finish();
  }
  r.finish();
}

}  // namespace gpsatt
