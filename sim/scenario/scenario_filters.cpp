#include "sim/scenario/scenario_filters.hpp"

#include <algorithm>
#include <numbers>

#include "sim/scenario/keys.hpp"

namespace gpsatt {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

}  // namespace

void read_estimators(MapReader& top, Scenario& s) {
  const bool any = top.has("estimators");
  {
    const bool explicit_source = top.has("raw_attitude");
    MapReader r = top.map("raw_attitude");
    using Source = RawAttitudeConfig::Source;
    const Source fallback = !any && !explicit_source ? Source::none
                            : s.gps.enabled          ? Source::gps
                                                     : Source::statistical;
    s.raw_attitude.source = r.enum_choice("source", kRawAttitudeSourceNames, fallback);
    if (s.raw_attitude.source == Source::gps && !s.gps.enabled)
      r.fail("source", "'gps' needs a gps section");
    if (s.raw_attitude.source == Source::statistical && s.gps.recorded)
      r.fail("source", "must be 'gps' or 'none' on recorded data (`gps.source: rinex`)");
    if (s.raw_attitude.source == Source::statistical) {
      // Default split of the paper's 0.20 deg raw error: 0.10 deg white and 0.173 deg coloured
      // (b = 0.173 · √(1 − 0.98²) = 0.0345 deg), so that √(0.10² + 0.173²) = 0.20.
      RawAttitudeSensorParams& p = s.raw_attitude.statistical;
      p.multipath.a = r.number("a_mp");
      p.multipath.b = r.number("b_mp_deg") * kDeg;
      p.white_noise_std_rad = r.number("white_noise_std_deg") * kDeg;
      if (r.has("recorded_file")) {
        const std::string path = r.required_path("recorded_file");
        const double scale = r.number("time_scale");
        const bool wrap = r.flag("wrap");
        try {
          p.recorded = read_recorded_stream(path, scale, wrap);
        } catch (const DataFileError& e) {
          throw InputError(e.what());
        }
      }
    }
    r.finish();
  }
  std::vector<std::string> names;
  for (MapReader& item : top.list("estimators")) {
    AttitudeFilterConfig c;
    c.name = item.required_text("name");
    if (c.name == "truth" || c.name == "raw" || c.name == "feedback" || c.name == "phase" ||
        c.name.find_first_not_of(
            "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_") !=
            std::string::npos) {
      item.fail("name", "must be letters, digits and '_', and not truth, raw, feedback or phase");
    }
    if (std::find(names.begin(), names.end(), c.name) != names.end()) {
      item.fail("name", "another estimator is named '" + c.name + "'");
    }
    names.push_back(c.name);
    c.type = item.required_enum("type", kFilterTypeNames);
    const bool multipath = is_multipath(c.type);
    const bool dynamical = is_dynamical(c.type);
    const KeySpec& noise = process_noise_key(c.type);
    c.process_noise() = item.number(noise.name()) * noise.scale;
    if (dynamical) {
      const double error = item.number("inertia_error_percent");
      c.inertia_kgm2 = s.inertia_kgm2 * (1.0 + error / 100.0);
    }
    c.measurement_noise_std_rad =
        item.number("measurement_noise_std_deg",
                    AttitudeFilterDefaults::measurement_noise_std_deg(c.type)) *
        kDeg;
    if (multipath) {
      c.a_mp = item.number("a_mp");
      c.b_mp_rad = item.number("b_mp_deg") * kDeg;
    }
    c.steady_state = item.flag("steady_state");
    c.gate_sigma = item.number("gate_sigma");
    c.paper_sigma_deg = item.number("paper_sigma_deg");
    if (c.steady_state) {  // the gain is solved once: a failure is the scenario's, found here
      try {
        const AttitudeFilter probe(c, s.sample_time_s());
      } catch (const RiccatiError& e) {
        item.fail("steady_state", e.what());
      }
    }
    item.finish();
    s.estimators.push_back(c);
  }
  if (s.estimators.size() > static_cast<std::size_t>(kMaxEstimators)) {
    top.fail("estimators", "at most " + std::to_string(kMaxEstimators) + " estimators in one run");
  }
  if (!s.estimators.empty() && s.raw_attitude.source == RawAttitudeConfig::Source::none) {
    top.fail("raw_attitude", "the estimators need a raw attitude: source gps or statistical");
  }
}

}  // namespace gpsatt
