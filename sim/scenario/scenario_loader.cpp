#include "sim/scenario/scenario_loader.hpp"

#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>
#include <random>
#include <sstream>

#include "sim/io/input_file.hpp"
#include "sim/scenario/keys.hpp"
#include "sim/scenario/scenario_filters.hpp"
#include "sim/scenario/scenario_gps.hpp"

namespace gpsatt {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// The first control character of a text, if any, and where: YAML holds printable text only
// (YAML 1.2, 5.1), so one is refused before parsing, with its place (yaml-cpp's own messages
// for them are unhelpful; the first input fuzzing hung on had NULs next to a stray ',').
struct ControlCharacter {
  int line = 1, column = 1;
  std::string code;
};
std::optional<ControlCharacter> control_character(const std::string& text) {
  ControlCharacter at;
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7F) {
      char code[8];
      std::snprintf(code, sizeof code, "0x%02X", c);
      at.code = code;
      return at;
    }
    if (c == '\n') {
      ++at.line;
      at.column = 1;
    } else if ((c & 0xC0) != 0x80) {
      ++at.column;  // a character, not a UTF-8 continuation byte
    }
  }
  return std::nullopt;
}

// An index in a --set's dotted path: a plain decimal number, "0" or without leading zeros (no
// sign, space, exponent or anything after it).
std::optional<std::size_t> path_index(const std::string& part) {
  if (part.empty() || part.find_first_not_of("0123456789") != std::string::npos) return {};
  if (part.size() > 1 && part.front() == '0') return {};
  std::size_t index = 0;
  const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), index);
  if (ec == std::errc::result_out_of_range) return std::numeric_limits<std::size_t>::max();
  return index;
}

// Where an alias of a map or list in a scenario is refused (see find_collection_alias).
std::string collection_alias_message(const CollectionAlias& a) {
  return (a.name.empty() ? std::string("an alias") : "*" + a.name) + " is an alias of " + a.kind +
         ": a scenario takes aliases (*name) of single values only; write the " +
         a.kind.substr(a.kind.find(' ') + 1) + " out where it is used";
}

// Applies one --set: walks (and creates) the maps along the dotted path, indexes lists by a
// number, and puts the value (parsed as YAML, so lists and maps work too) at the end.
void apply_override(YAML::Node& root, const std::string& argument, SourceMap& sources) {
  const auto fail = [&](const std::string& why) {
    throw InputError("--set '" + argument + "': error: " + why);
  };
  const auto equals = argument.find('=');
  if (equals == std::string::npos || equals == 0) fail("expected path.to.key=value");
  const std::string dotted = argument.substr(0, equals);
  const std::string text = argument.substr(equals + 1);
  if (const auto bad = control_character(argument))
    fail("a control character (" + bad->code + "): a value is printable text");
  YAML::Node value;
  try {
    value = YAML::Load(text);
    if (const auto alias = find_collection_alias(text)) fail(collection_alias_message(*alias));
  } catch (const YAML::Exception& e) {
    fail("the value is not valid YAML: " + e.msg);
  }
  if (!value.IsDefined() || (value.IsNull() && text.empty())) fail("missing value after '='");

  std::vector<std::string> parts;
  std::stringstream stream(dotted);
  for (std::string part; std::getline(stream, part, '.');) {
    if (part.empty()) fail("empty key in '" + dotted + "'");
    parts.push_back(part);
  }
  // yaml-cpp nodes are handles: reassigning one would rebind it, so walk with reset().
  YAML::Node current;
  current.reset(root);
  std::string canonical;
  std::vector<std::string> created;  // the maps this --set makes on its way
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const std::string& part = parts[i];
    const bool last = i + 1 == parts.size();
    YAML::Node next;
    if (current.IsSequence()) {
      const std::optional<std::size_t> index = path_index(part);
      if (!index) fail("'" + canonical + "' is a list: expected an index, got '" + part + "'");
      if (*index >= current.size()) {
        fail("'" + canonical + "' has " + std::to_string(current.size()) + " entries, no [" + part +
             "]");
      }
      canonical += "[" + part + "]";
      if (last) {
        current[*index] = value;
        break;
      }
      next.reset(current[*index]);
    } else {
      if (current.IsDefined() && !current.IsNull() && !current.IsMap()) {
        fail("'" + canonical + "' is a single value, it has no key '" + part + "'");
      }
      canonical += (canonical.empty() ? "" : ".") + part;
      if (last) {
        current[part] = value;
        break;
      }
      if (!current[part].IsDefined() || current[part].IsNull()) {
        // A list is given whole: an index into one that is not there makes no map of it.
        if (path_index(parts[i + 1])) {
          std::string written;
          for (std::size_t k = 0; k <= i; ++k) written += (k ? "." : "") + parts[k];
          fail("'" + canonical + "' is not given, so it has no entry [" + parts[i + 1] +
               "]; give the whole list (--set '" + written + "=[...]')");
        }
        current[part] = YAML::Node(YAML::NodeType::Map);
        created.push_back(canonical);
      }
      next.reset(current[part]);
    }
    current.reset(next);
  }
  sources.add_override(canonical, argument, created);
}

ReferenceParams read_reference(MapReader r) {
  ReferenceParams p;
  const std::string type = r.choice("type");
  r.variant(type);
  if (type == "constant") {
    p.kind = ReferenceParams::Kind::constant;
    p.value_rad = r.number("value_deg") * kDeg;
  } else if (type == "step") {
    p.kind = ReferenceParams::Kind::step;
    p.value_rad = r.number("initial_deg") * kDeg;
    p.final_rad = r.required_number("final_deg") * kDeg;
    p.time_s = r.required_number("time_s");
  } else if (type == "ramp") {
    p.kind = ReferenceParams::Kind::ramp;
    p.value_rad = r.number("initial_deg") * kDeg;
    p.rate_rad_s = r.required_number("rate_dps") * kDeg;
    p.start_s = r.number("start_s");
    p.stop_s = r.required_number("stop_s");
    if (p.stop_s <= p.start_s) r.fail("stop_s", "must be later than start_s");
  } else {
    p.kind = ReferenceParams::Kind::sinusoid;
    p.value_rad = r.number("offset_deg") * kDeg;
    p.amplitude_rad = r.required_number("amplitude_deg") * kDeg;
    p.frequency_hz = r.required_number("frequency_hz");
    p.phase_rad = r.number("phase_deg") * kDeg;
  }
  r.finish();
  return p;
}

FeedbackConfig read_feedback(MapReader& r, std::string& source) {
  FeedbackConfig f;
  // 'truth': the attitude sensor (truth plus noise); or the name of an estimator (resolved
  // once the estimators are read).
  source = r.text("source");
  f.sensor.noise_std_rad = r.number("noise_std_deg") * kDeg;
  f.rate_source = r.enum_choice("rate_source", kRateSourceNames);
  f.sensor.has_rate = f.rate_source == RateSource::sensor;
  f.sensor.rate_noise_std_rad_s = r.number("rate_noise_std_dps") * kDeg;
  r.finish();
  return f;
}

DisturbanceParams read_disturbances(MapReader& top) {
  DisturbanceParams d;
  // Each torque is summed at every right-hand-side evaluation: a bounded list.
  std::vector<MapReader> items = top.list("disturbances", 1000, "disturbances");
  for (MapReader& item : items) {
    const std::string type = item.required_choice("type");
    item.variant(type);
    if (type == "sinusoid") {
      SinusoidalTorque s;
      s.amplitude_nm = item.number("amplitude_nm");
      s.angular_frequency_rad_s = 2.0 * std::numbers::pi * item.number("frequency_hz");
      s.phase_rad = item.number("phase_deg") * kDeg;
      d.sinusoids.push_back(s);
    } else if (type == "constant") {
      d.constants_nm.push_back(item.required_number("torque_nm"));
    } else {
      RandomWalkTorqueParams w;
      w.initial_nm = item.number("initial_nm");
      w.std_nm_per_sqrt_s = item.required_number("std_nm_per_sqrt_s");
      d.random_walks.push_back(w);
    }
    item.finish();
  }
  return d;
}

IntegratorConfig read_integrator(MapReader r) {
  IntegratorConfig c;
  c.method = r.enum_choice("method", kIntegratorMethodNames);
  c.rtol = r.number("rtol");
  c.atol = r.number("atol");
  c.cvode_formulation = r.enum_choice("cvode_formulation", kFormulationNames);
  c.initial_step_from_previous = r.choice("initial_step") == "previous";
  c.max_steps_per_sample = r.integer("max_steps_per_sample");
  c.cvode_max_step_samples = r.number("cvode_max_step_samples");
  c.erk_table = r.choice("erk_table");
  c.erk_steps_per_sample = static_cast<int>(r.integer("erk_steps_per_sample"));
  r.finish();
  return c;
}

TimeNs whole_nanoseconds(MapReader& r, const char* key, double seconds) {
  const double ns = seconds * 1e9;
  const double rounded = std::round(ns);
  if (rounded > 9.0e18) r.fail(key, "must be at most 9e9 s (time is kept in int64 nanoseconds)");
  if (std::abs(ns - rounded) > 1e-3 * std::max(1.0, std::abs(rounded) * 1e-12)) {
    r.fail(key, "must be a whole number of nanoseconds, got " + format_double(seconds));
  }
  return static_cast<TimeNs>(rounded);
}

LoadedScenario read_scenario(const YAML::Node& document, const SourceMap& sources) {
  LoadedScenario out;
  out.resolved = YAML::Node(YAML::NodeType::Map);
  Scenario& s = out.scenario;
  MapReader top(document, "", sources, out.resolved, &scenario_keys());

  s.name = top.required_text("name");
  // The name becomes the default output folder under results/: a plain file name only.
  if (s.name == "." || s.name == ".." ||
      s.name.find_first_not_of(
          "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789._-") !=
          std::string::npos) {
    top.fail("name",
             "must be a plain name of letters, digits, '.', '_' and '-', got '" + s.name + "'");
  }
  const std::optional<std::uint64_t> seed = top.optional_unsigned("seed");
  s.seed = seed ? *seed : std::random_device{}();
  out.resolved["seed"] = std::to_string(s.seed);
  // The run's index in its campaign (0 for a single run): with the seed, the key of every
  // random stream, so that a campaign's run is replayed by its scenario.yaml alone.
  s.run_index = static_cast<std::uint64_t>(top.integer("run_index"));
  // The grid of `gpsatt sweep` (read there); a single run is the scenario as written.
  top.skip("sweep");
  const double duration_s = top.required_number("duration_s");
  const double sample_time_s = top.number("sample_time_s");
  s.duration_ns = whole_nanoseconds(top, "duration_s", duration_s);
  s.sample_time_ns = whole_nanoseconds(top, "sample_time_s", sample_time_s);
  if (s.sample_time_ns == 0) top.fail("sample_time_s", "must be at least 1 ns");
  if (s.duration_ns == 0) top.fail("duration_s", "must be at least 1 ns");
  if (s.duration_ns % s.sample_time_ns != 0) {
    top.fail("duration_s", "must be a whole number of samples (sample_time_s = " +
                               format_double(sample_time_s) + ")");
  }

  {
    MapReader r = top.map("spacecraft");
    s.inertia_kgm2 = r.number("inertia_kgm2");
    s.initial_state.theta_rad = r.number("initial_theta_deg") * kDeg;
    s.initial_state.omega_rad_s = r.number("initial_omega_dps") * kDeg;
    r.finish();
  }
  std::optional<MapReader> feedback_reader;
  std::string feedback_source;
  {
    MapReader r = top.map("controller");
    s.controller.kp_nm_per_rad = r.number("kp_nm_per_rad");
    s.controller.kd_nms_per_rad = r.number("kd_nms_per_rad");
    s.controller.max_torque_nm = r.number("max_torque_nm");
    s.reference = read_reference(r.map("reference"));
    feedback_reader.emplace(r.map("feedback"));
    s.feedback = read_feedback(*feedback_reader, feedback_source);
    r.finish();
  }
  s.disturbances = read_disturbances(top);
  s.integrator = read_integrator(top.map("integrator"));
  read_gps_sections(top, s.gps);
  s.gps.software.snr.interval_s = s.sample_time_s();
  if (s.gps.recorded) {
    // The run replays the files' epochs: its sample time a whole number of their interval, its
    // duration within their span.
    const RecordedGpsData& d = *s.gps.recorded;
    const double samples = std::round(s.sample_time_s() / d.interval_s);
    if (d.interval_s > 0.0 &&
        (samples < 1.0 || std::abs(s.sample_time_s() - samples * d.interval_s) > 1e-6)) {
      top.fail("sample_time_s", "must be a whole number of the RINEX files' interval (" +
                                    format_double(d.interval_s) + " s)");
    }
    if (s.duration_s() > d.span_s + 1e-6) {
      top.fail("duration_s", "the RINEX files hold " + format_double(d.span_s) +
                                 " s of common epochs: at most that");
    }
  }
  read_estimators(top, s);
  if (feedback_source != "truth") {
    std::string names;
    for (std::size_t i = 0; i < s.estimators.size(); ++i) {
      if (s.estimators[i].name == feedback_source) s.feedback.estimator = static_cast<int>(i);
      names += ", " + s.estimators[i].name;
    }
    if (s.feedback.estimator < 0) {
      feedback_reader->fail("source", "must be 'truth' or the name of an estimator (truth" + names +
                                          "), got '" + feedback_source + "'");
    }
  }
  {
    MapReader r = top.map("metrics");
    s.metrics_skip_initial_s =
        r.number("skip_initial_s", std::nullopt, Bounds{0.0, s.duration_s(), false, true});
    r.finish();
  }
  {
    MapReader r = top.map("lut");
    LutStudyConfig& l = s.lut;
    l.survey_days = static_cast<int>(r.integer("survey_days"));
    l.apply_day = static_cast<int>(r.integer("apply_day", l.survey_days + 1));
    l.cell_deg = r.number("cell_deg");
    if (!MultipathTable::valid_cell_deg(l.cell_deg)) r.fail("cell_deg", "must divide 180");
    l.min_samples = static_cast<int>(r.integer("min_samples"));
    {
      MapReader f = r.map("fir");
      l.fir.cutoff_hz = f.number("cutoff_hz");
      l.fir.order = static_cast<int>(f.integer("order"));
      if (l.fir.order % 2 != 0) f.fail("order", "must be even (a symmetric, zero-phase kernel)");
      if (l.fir.cutoff_hz * s.sample_time_s() >= 0.5) {
        f.fail("cutoff_hz", "must lie below the Nyquist frequency of the sample time");
      }
      l.fir.window = f.enum_choice("window", kFirWindowNames);
      f.finish();
    }
    l.budget_average_s = r.number("budget_average_s");
    l.stress_mask_deg = r.number("stress_mask_deg");
    r.finish();
  }
  {
    MapReader r = top.map("output");
    s.output.timeseries = r.flag("timeseries");
    s.output.timeseries_every = static_cast<int>(r.integer("timeseries_every"));
    if (s.gps.enabled) s.output.observations = r.flag("observations");
    s.output.max_size_gb = r.number("max_size_gb");
    if (s.gps.enabled) s.output.rinex = r.flag("rinex");
    if (s.output.rinex && s.gps.recorded)
      r.fail("rinex", "writes the receiver model's observables: needs `gps.source: model`");
    r.finish();
  }
  top.finish();
  return out;
}

// The paper's disturbance applies when the scenario says nothing about disturbances.
void add_default_disturbances(YAML::Node& document) {
  if (document.IsMap() && !document["disturbances"].IsDefined()) {
    YAML::Node paper(YAML::NodeType::Map);
    paper["type"] = "sinusoid";
    document["disturbances"].push_back(paper);
  }
}

// yaml-cpp 0.7's YAML::LoadAll loops for ever on a ',' that begins a token where a document's
// node would start (", b", "!t, b", "[a] , b", "'a', b" at the top level; found by fuzzing,
// tests/fuzz/regressions/scenario): it reads the ',' as an empty document without consuming
// it, again and again, each one a node more in memory. So the documents are counted with
// yaml-cpp's own parser, which is stopped at the second: that is refused, and where it starts
// at a ',' the message says so. (A pre-scan of the text for such commas, tried first, could
// not tell them from valid YAML such as "x: run[1], b" or a plain scalar's continuation.)
class DocumentCounter final : public YAML::EventHandler {
 public:
  YAML::Mark last_start;
  void OnDocumentStart(const YAML::Mark& mark) override { last_start = mark; }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

// Throws InputError if the text holds more than one document (or a ',' that yaml-cpp reads as
// endless empty ones).
void check_one_document(const std::string& text, const std::string& origin) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentCounter counter;
  for (int documents = 0; parser.HandleNextDocument(counter);) {
    if (++documents < 2) continue;
    const YAML::Mark m = counter.last_start;
    const std::string at = origin + ":" + std::to_string(m.line + 1) + ":" +
                           std::to_string(m.column + 1) + ": error: ";
    const auto pos = static_cast<std::size_t>(std::max(m.pos, 0));
    if (pos < text.size() && text[pos] == ',')
      throw InputError(at + "YAML syntax: a ',' outside a [...] or {...} list");
    throw InputError(at + "a scenario file holds one YAML document, this is a second one");
  }
}

YAML::Node parse(const std::string& text, const std::string& origin) {
  if (const auto bad = control_character(text)) {
    throw InputError(origin + ":" + std::to_string(bad->line) + ":" + std::to_string(bad->column) +
                     ": error: a control character (" + bad->code +
                     ") in the scenario: a YAML file holds printable text only");
  }
  try {
    check_one_document(text, origin);
    if (const auto alias = find_collection_alias(text)) {
      throw InputError(origin + ":" + std::to_string(alias->alias.line + 1) + ":" +
                       std::to_string(alias->alias.column + 1) +
                       ": error: " + collection_alias_message(*alias) + " (its anchor is at line " +
                       std::to_string(alias->anchor.line + 1) + ":" +
                       std::to_string(alias->anchor.column + 1) + ")");
    }
    return YAML::Load(text);  // the first document alone: no loop over documents
  } catch (const YAML::ParserException& e) {
    throw InputError(origin + ":" + std::to_string(e.mark.line + 1) + ":" +
                     std::to_string(e.mark.column + 1) + ": error: YAML syntax: " + e.msg);
  }
}

}  // namespace

ScenarioDocument parse_scenario_document(const std::string& text, const std::string& origin,
                                         const std::vector<std::string>& overrides) {
  ScenarioDocument out{parse(text, origin), SourceMap(origin)};
  YAML::Node& document = out.document;
  if (!document.IsDefined() || document.IsNull()) {
    throw InputError(origin +
                     ":1:1: error: the scenario is empty (it needs at least name and duration_s)");
  }
  if (!document.IsMap()) {
    throw InputError(origin + ":1:1: error: a scenario must be a map of keys");
  }
  add_default_disturbances(document);
  for (const auto& argument : overrides) apply_override(document, argument, out.sources);
  return out;
}

void apply_overrides(ScenarioDocument& document, const std::vector<std::string>& overrides) {
  for (const auto& argument : overrides)
    apply_override(document.document, argument, document.sources);
}

LoadedScenario read_scenario_document(const ScenarioDocument& document) {
  return read_scenario(document.document, document.sources);
}

std::string read_scenario_file_text(const std::string& path) {
  return read_input_file(path, kMaxScenarioBytes, "scenario file");
}

LoadedScenario load_scenario_text(const std::string& text, const std::string& origin,
                                  const std::vector<std::string>& overrides) {
  return read_scenario_document(parse_scenario_document(text, origin, overrides));
}

LoadedScenario load_scenario_file(const std::string& path,
                                  const std::vector<std::string>& overrides) {
  return load_scenario_text(read_scenario_file_text(path), path, overrides);
}

std::string resolved_scenario_text(const YAML::Node& resolved) {
  YAML::Emitter emitter;
  emitter << resolved;
  return "# Resolved scenario written by gpsatt " GPSATT_VERSION
         ": every key with its value, defaults and seed\n"
         "# filled in. `gpsatt run` on this file alone reproduces the run bit for bit.\n" +
         std::string(emitter.c_str()) + "\n";
}

}  // namespace gpsatt
