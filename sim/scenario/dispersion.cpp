#include "sim/scenario/dispersion.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

#include "models/random_streams.hpp"

namespace gpsatt {
namespace {

// Φ(x), the standard normal distribution function.
double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

// Visits every node of the document with its path in the loader's form (a.b, a[0].b). Linear
// in the document's size: the loader refuses an alias of a map or list (find_collection_alias),
// the one way a node would be reached twice, and a walk never enters a distribution.
void walk(const YAML::Node& node, const std::string& path,
          const std::function<void(const YAML::Node&, const std::string&)>& visit) {
  visit(node, path);
  if (is_dispersion_tag(node.Tag())) return;  // its parameters are not keys of the scenario
  if (node.IsMap()) {
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string key = it->first.Scalar();
      walk(it->second, path.empty() ? key : path + "." + key, visit);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      walk(node[i], path + "[" + std::to_string(i) + "]", visit);
  }
}

// Every key of a distribution's map is one of `allowed`, else the nearest is named (checked
// before any is read, so that a misspelt required key is reported as misspelt, not missing).
void check_keys(const YAML::Node& node, const std::string& path, const SourceMap& sources,
                const std::vector<std::string>& allowed) {
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    std::string nearest = allowed.front(), list;
    for (const auto& a : allowed) {
      if (edit_distance(key, a) < edit_distance(key, nearest)) nearest = a;
      list += (list.empty() ? "" : ", ") + a;
    }
    throw InputError(sources.locate(path + "." + key, it->first.Mark()) + ": error: unknown key '" +
                     key + "' in " + path + " (" + node.Tag() + "); did you mean '" + nearest +
                     "'? (valid keys: " + list + ")");
  }
}

Dispersion read_dispersion(const YAML::Node& node, const std::string& path,
                           const SourceMap& sources) {
  Dispersion d;
  d.path = path;
  const std::string tag = node.Tag().substr(1);
  const auto fail = [&](const std::string& message) {
    throw InputError(sources.locate(path, node.Mark()) + ": error: " + path + ": " + message);
  };
  if (tag == "choice") {
    d.kind = Dispersion::Kind::choice;
    // (yaml-cpp's operator= writes through a handle; reset() rebinds it.)
    YAML::Node values;
    values.reset(node);
    std::vector<double> weights;
    if (node.IsMap()) {
      check_keys(node, path, sources, {"values", "weights"});
      if (!node["values"].IsDefined()) fail("!choice needs 'values: [...]'");
      values.reset(node["values"]);
      const YAML::Node w = node["weights"];
      if (w.IsDefined()) {
        if (!w.IsSequence()) fail("weights: expected a list of numbers");
        for (std::size_t i = 0; i < w.size(); ++i) {
          double x = -1.0;
          try {
            x = w[i].as<double>();
          } catch (const YAML::Exception&) {
          }
          if (!(x >= 0.0) || !std::isfinite(x)) {
            const SourceMap::Place at =
                sources.locate_value(path + ".weights", w.Mark(), w[i].Mark());
            throw InputError(at.where + ": error: " + path +
                             ".weights: each weight must be a finite number >= 0, got '" +
                             (w[i].IsScalar() ? w[i].Scalar() : std::string("a list or map")) +
                             "'" + at.note);
          }
          weights.push_back(x);
        }
      }
    }
    if (!values.IsSequence() || values.size() == 0)
      fail("!choice needs a non-empty list of values");
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (!values[i].IsScalar()) fail("!choice values must be single values");
      d.values.push_back(values[i].Scalar());
    }
    if (weights.empty()) weights.assign(d.values.size(), 1.0);
    if (weights.size() != d.values.size())
      fail("!choice has " + std::to_string(d.values.size()) + " values but " +
           std::to_string(weights.size()) + " weights");
    double total = 0.0;
    for (double w : weights) total += w;
    if (!(total > 0.0)) fail("!choice weights must not all be 0");
    double cumulative = 0.0;
    for (double w : weights) {
      cumulative += w / total;
      d.weights.push_back(cumulative);
    }
    d.weights.back() = 1.0;
    return d;
  }
  if (!node.IsMap()) fail("!" + tag + " needs a map of its parameters, e.g. !" + tag + " {...}");
  YAML::Node scratch(YAML::NodeType::Map);
  MapReader r(node, path, sources, scratch);
  if (tag == "normal") check_keys(node, path, sources, {"mean", "std"});
  if (tag == "truncated_normal") check_keys(node, path, sources, {"mean", "std", "min", "max"});
  if (tag == "uniform" || tag == "log_uniform") check_keys(node, path, sources, {"min", "max"});
  if (tag == "normal" || tag == "truncated_normal") {
    d.kind = tag == "normal" ? Dispersion::Kind::normal : Dispersion::Kind::truncated_normal;
    d.mean = r.required_number("mean");
    d.std = r.required_number("std", Bounds::positive());
    if (d.kind == Dispersion::Kind::truncated_normal) {
      d.min = r.required_number("min");
      d.max = r.required_number("max");
      if (!(d.max > d.min)) r.fail("max", "must be greater than min");
      const double mass =
          normal_cdf((d.max - d.mean) / d.std) - normal_cdf((d.min - d.mean) / d.std);
      // The draw is by rejection from the normal: the interval must hold a fair share of it.
      if (!(mass >= 1e-3))
        r.fail("min", "[min, max] holds only " + format_double(mass) +
                          " of the normal's probability (at least 0.001 needed)");
    }
  } else if (tag == "uniform" || tag == "log_uniform") {
    d.kind = tag == "uniform" ? Dispersion::Kind::uniform : Dispersion::Kind::log_uniform;
    d.min = r.required_number(
        "min", d.kind == Dispersion::Kind::log_uniform ? Bounds::positive() : Bounds::any());
    d.max = r.required_number("max");
    if (!(d.max > d.min)) r.fail("max", "must be greater than min");
  } else {
    fail("unknown distribution '!" + tag +
         "' (normal, truncated_normal, uniform, log_uniform, choice)");
  }
  r.finish();
  return d;
}

}  // namespace

std::string Dispersion::nominal() const {
  switch (kind) {
    case Kind::normal:
      return format_double(mean);
    case Kind::truncated_normal:
      return format_double(std::clamp(mean, min, max));
    case Kind::uniform:
      return format_double(0.5 * (min + max));
    case Kind::log_uniform:
      return format_double(std::sqrt(min * max));
    case Kind::choice:
      return values.front();
  }
  return "";
}

std::string Dispersion::draw(std::uint64_t seed, std::uint64_t run_index) const {
  RandomStream stream(StreamKey{seed, run_index}, "dispersion:" + path);
  switch (kind) {
    case Kind::normal:
      return format_double(mean + std * stream.normal());
    case Kind::truncated_normal:
      // Rejection from the normal; the interval holds at least 0.001 of it (checked when
      // read), so 10⁵ tries fail with probability below e⁻¹⁰⁰.
      for (int i = 0; i < 100000; ++i) {
        const double x = mean + std * stream.normal();
        if (x >= min && x <= max) return format_double(x);
      }
      throw std::runtime_error(path + ": no draw of the truncated normal within [min, max]");
    case Kind::uniform:
      return format_double(min + (max - min) * stream.uniform());
    case Kind::log_uniform:
      return format_double(std::exp(std::log(min) + std::log(max / min) * stream.uniform()));
    case Kind::choice: {
      const double u = stream.uniform();
      for (std::size_t i = 0; i < weights.size(); ++i)
        if (u < weights[i]) return values[i];
      return values.back();
    }
  }
  return "";
}

std::string Dispersion::describe() const {
  switch (kind) {
    case Kind::normal:
      return "normal(mean " + format_double(mean) + ", std " + format_double(std) + ")";
    case Kind::truncated_normal:
      return "truncated_normal(mean " + format_double(mean) + ", std " + format_double(std) +
             ", min " + format_double(min) + ", max " + format_double(max) + ")";
    case Kind::uniform:
      return "uniform(" + format_double(min) + ", " + format_double(max) + ")";
    case Kind::log_uniform:
      return "log_uniform(" + format_double(min) + ", " + format_double(max) + ")";
    case Kind::choice: {
      std::string text = "choice(";
      for (std::size_t i = 0; i < values.size(); ++i) {
        const double w = weights[i] - (i == 0 ? 0.0 : weights[i - 1]);
        text += (i ? ", " : "") + values[i] + " p " + format_double(w);
      }
      return text + ")";
    }
  }
  return "?";
}

std::vector<Dispersion> find_dispersions(const YAML::Node& document, const SourceMap& sources) {
  std::vector<Dispersion> out;
  std::vector<YAML::Node> nodes;
  walk(document, "", [&](const YAML::Node& node, const std::string& path) {
    if (is_dispersion_tag(node.Tag())) {
      // An alias (*name) of a dispersion is the same node: one draw would land in two keys
      // while the record named two. Each key draws its own, so each is written out.
      for (std::size_t k = 0; k < nodes.size(); ++k) {
        if (nodes[k].is(node))
          throw InputError(sources.locate(path, node.Mark()) + ": error: " + path +
                           ": the same distribution node as " + out[k].path +
                           " (a YAML alias): each key draws its own, so write it out at each");
      }
      nodes.push_back(node);
      out.push_back(read_dispersion(node, path, sources));
    } else if (!node.Tag().empty() && node.Tag() != "!" && node.Tag() != "?" &&
               node.Tag().front() == '!' && node.Tag().find(':') == std::string::npos) {
      throw InputError(sources.locate(path, node.Mark()) + ": error: " + path + ": unknown tag '" +
                       node.Tag() +
                       "' (the distributions: !normal, !truncated_normal, !uniform, "
                       "!log_uniform, !choice)");
    }
  });
  return out;
}

void substitute_dispersions(YAML::Node& document, const std::vector<std::string>& values) {
  std::size_t next = 0;
  std::vector<YAML::Node> nodes;
  walk(document, "", [&](const YAML::Node& node, const std::string&) {
    if (is_dispersion_tag(node.Tag())) nodes.push_back(node);
  });
  if (nodes.size() != values.size())
    throw std::logic_error("substitute_dispersions: the document does not match its dispersions");
  for (YAML::Node& node : nodes) {
    // In place: the node keeps its mark (file, line, column) for the validation's messages.
    node = values[next++];
    node.SetTag("?");
  }
}

}  // namespace gpsatt

namespace gpsatt {

std::vector<Dispersion> scenario_dispersions(const std::string& text, const std::string& origin,
                                             const std::vector<std::string>& overrides) {
  const ScenarioDocument doc = parse_scenario_document(text, origin, overrides);
  return find_dispersions(doc.document, doc.sources);
}

std::vector<std::string> nominal_values(const std::vector<Dispersion>& dispersions) {
  std::vector<std::string> out;
  for (const Dispersion& d : dispersions) out.push_back(d.nominal());
  return out;
}

LoadedScenario load_scenario_with_values(const std::string& text, const std::string& origin,
                                         const std::vector<std::string>& overrides,
                                         const std::vector<std::string>& values) {
  ScenarioDocument doc = parse_scenario_document(text, origin, overrides);
  substitute_dispersions(doc.document, values);
  return read_scenario_document(doc);
}

ParsedScenario::ParsedScenario(std::string text, std::string origin,
                               std::vector<std::string> overrides)
    : text_(std::move(text)),
      origin_(std::move(origin)),
      overrides_(std::move(overrides)),
      parsed_(parse_scenario_document(text_, origin_, overrides_)) {}

LoadedScenario ParsedScenario::load(const std::vector<std::string>& run_overrides,
                                    const std::vector<std::string>& values) const {
  ScenarioDocument doc{YAML::Node(), parsed_.sources};
  {
    const std::lock_guard lock(mutex_);
    doc.document = YAML::Clone(parsed_.document);
  }
  try {
    apply_overrides(doc, run_overrides);
    substitute_dispersions(doc.document, values);
    return read_scenario_document(doc);
  } catch (const InputError&) {
    std::vector<std::string> all = overrides_;
    all.insert(all.end(), run_overrides.begin(), run_overrides.end());
    return load_scenario_with_values(text_, origin_, all, values);  // throws, with the place
  }
}

}  // namespace gpsatt
