#include "sim/io/yaml_reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "sim/io/key_table.hpp"

namespace gpsatt {
namespace {

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

std::string node_kind(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Null:
      return "nothing";
    case YAML::NodeType::Scalar:
      return "'" + node.Scalar() + "'";
    default:
      return "nothing";
  }
}

}  // namespace

bool Bounds::contains(double v) const {
  const bool above = lo_open ? v > lo : v >= lo;
  const bool below = hi_open ? v < hi : v <= hi;
  return above && below;
}

std::string Bounds::describe() const {
  const bool has_lo = std::isfinite(lo);
  const bool has_hi = std::isfinite(hi);
  if (has_lo && has_hi) {
    return std::string("in ") + (lo_open ? "(" : "[") + format_double(lo) + ", " +
           format_double(hi) + (hi_open ? ")" : "]");
  }
  if (has_lo) return std::string(lo_open ? "> " : ">= ") + format_double(lo);
  if (has_hi) return std::string(hi_open ? "< " : "<= ") + format_double(hi);
  return "finite";
}

std::string format_double(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

// Levenshtein distance; a dozen lines do not justify a dependency.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

MapReader::MapReader(const YAML::Node& node, std::string path, const SourceMap& sources,
                     YAML::Node resolved, const KeyTable* keys, std::string schema)
    : node_(node),
      path_(std::move(path)),
      sources_(&sources),
      resolved_(resolved),
      keys_(keys),
      schema_(std::move(schema)) {
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap()) {
    throw InputError(sources_->locate(path_, node_.Mark()) +
                     ": error: " + (path_.empty() ? "the scenario" : path_) +
                     " must be a map of keys, got " + node_kind(node_));
  }
}

std::string MapReader::key_path(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

bool MapReader::has(std::string_view key) const {
  if (!node_.IsMap()) return false;
  const YAML::Node& n = node_;
  return n[std::string(key)].IsDefined();
}

void MapReader::fail(std::string_view key, const std::string& message) const {
  if (has(key)) {
    const YAML::Node& n = node_;
    fail_value(key, n[std::string(key)], message);
  }
  const YAML::Mark mark = node_.IsDefined() ? node_.Mark() : YAML::Mark::null_mark();
  throw InputError(sources_->locate(key_path(key), mark) + ": error: " + key_path(key) + ": " +
                   message);
}

void MapReader::fail_value(std::string_view key, const YAML::Node& value,
                           const std::string& message) const {
  const YAML::Node& n = node_;
  const YAML::Mark given = n[std::string(key)].Mark();
  const YAML::Mark referrer = key_mark(node_, key);
  SourceMap::Place place = sources_->locate_value(key_path(key), referrer, value.Mark());
  // A value (or an entry of it) not through an alias is blamed where the key's value starts.
  if (place.note.empty()) place.where = sources_->locate(key_path(key), given);
  throw InputError(place.where + ": error: " + key_path(key) + ": " + message + place.note);
}

void MapReader::fail_here(const std::string& message) const {
  throw InputError(
      sources_->locate(path_, node_.IsDefined() ? node_.Mark() : YAML::Mark::null_mark()) +
      ": error: " + (path_.empty() ? "scenario" : path_) + ": " + message);
}

bool is_dispersion_tag(const std::string& tag) {
  return tag == "!normal" || tag == "!truncated_normal" || tag == "!uniform" ||
         tag == "!log_uniform" || tag == "!choice";
}

YAML::Node MapReader::scalar(std::string_view key) const {
  const YAML::Node& n = node_;
  YAML::Node value = n[std::string(key)];
  if (is_dispersion_tag(value.Tag())) {
    fail(key,
         "a distribution (" + value.Tag() +
             ") is for `gpsatt mc` and `gpsatt sweep`; a single run needs a value (e.g. --set " +
             key_path(key) + "=VALUE)");
  }
  if (!value.IsScalar()) fail(key, "expected a single value, got " + node_kind(value));
  return value;
}

void MapReader::record(std::string_view key, const std::string& value) {
  resolved_[std::string(key)] = value;
}

double MapReader::parse_number(std::string_view key, const YAML::Node& node, Bounds bounds) const {
  if (node.Tag() == "!")
    fail_value(key, node, "expected a number, got the quoted text '" + node.Scalar() + "'");
  std::string text = node.Scalar();
  const std::string folded = lower(text);
  if (folded == ".nan" || folded == "nan" || folded.find(".inf") != std::string::npos ||
      folded == "inf" || folded == "-inf" || folded == "+inf") {
    fail_value(key, node, "must be a finite number, got '" + text + "'");
  }
  if (!text.empty() && text[0] == '+') text.erase(0, 1);
  double value = 0.0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  if (result.ec == std::errc::result_out_of_range) {
    fail_value(key, node, "the number " + node.Scalar() + " is out of the range of a double");
  }
  if (result.ec != std::errc() || result.ptr != text.data() + text.size()) {
    fail_value(key, node, "expected a number, got '" + node.Scalar() + "'");
  }
  if (!std::isfinite(value))
    fail_value(key, node, "must be a finite number, got '" + node.Scalar() + "'");
  if (!bounds.contains(value)) {
    fail_value(key, node, "must be " + bounds.describe() + ", got " + node.Scalar());
  }
  return value;
}

double MapReader::number(std::string_view key, std::optional<double> fallback,
                         std::optional<Bounds> given_bounds) {
  const KeySpec* k = spec(key, KeyType::number);
  const Bounds bounds = resolve_bounds(k, given_bounds);
  double value = resolve_default(k, fallback, k ? k->number : 0.0, 0.0);
  asked_.emplace_back(key);
  if (has(key)) value = parse_number(key, scalar(key), bounds);
  record(key, format_double(value));
  return value;
}

double MapReader::required_number(std::string_view key, std::optional<Bounds> given_bounds) {
  const KeySpec* k = spec(key, KeyType::number);
  check_required(k);
  const Bounds bounds = resolve_bounds(k, given_bounds);
  asked_.emplace_back(key);
  if (!has(key)) fail(key, "missing required key '" + std::string(key) + "' (a number)");
  const double value = parse_number(key, scalar(key), bounds);
  record(key, format_double(value));
  return value;
}

std::int64_t MapReader::integer(std::string_view key, std::optional<std::int64_t> fallback,
                                std::optional<Bounds> given_bounds) {
  const KeySpec* k = spec(key, KeyType::integer);
  const Bounds bounds = resolve_bounds(k, given_bounds);
  std::int64_t value =
      resolve_default<std::int64_t>(k, fallback, k ? static_cast<std::int64_t>(k->number) : 0, 0);
  asked_.emplace_back(key);
  if (has(key)) {
    const std::string text = scalar(key).Scalar();
    const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
    if (result.ec != std::errc() || result.ptr != text.data() + text.size()) {
      fail(key, "expected a whole number, got '" + text + "'");
    }
    if (!bounds.contains(static_cast<double>(value))) {
      fail(key, "must be " + bounds.describe() + ", got " + text);
    }
  }
  record(key, std::to_string(value));
  return value;
}

std::optional<std::uint64_t> MapReader::optional_unsigned(std::string_view key) {
  spec(key, KeyType::integer);
  asked_.emplace_back(key);
  if (!has(key)) return std::nullopt;
  const std::string text = scalar(key).Scalar();
  std::uint64_t value = 0;
  const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
  if (result.ec != std::errc() || result.ptr != text.data() + text.size()) {
    fail(key, "expected a whole number >= 0, got '" + text + "'");
  }
  record(key, std::to_string(value));
  return value;
}

std::array<double, 3> MapReader::vector3(std::string_view key,
                                         std::optional<std::array<double, 3>> fallback) {
  const KeySpec* k = spec(key, KeyType::vector3);
  std::array<double, 3> value =
      resolve_default(k, fallback, k ? k->vector : std::array<double, 3>{}, {});
  asked_.emplace_back(key);
  if (has(key)) {
    const YAML::Node& n = node_;
    const YAML::Node list = n[std::string(key)];
    if (!list.IsSequence() || list.size() != 3) {
      fail(key, "expected a list of three numbers [x, y, z], got " + node_kind(list));
    }
    for (std::size_t i = 0; i < 3; ++i) {
      if (!list[i].IsScalar()) fail_value(key, list[i], "expected a list of three numbers");
      value[i] = parse_number(key, list[i], Bounds::any());
    }
  }
  YAML::Node out(YAML::NodeType::Sequence);
  out.SetStyle(YAML::EmitterStyle::Flow);
  for (const double v : value) out.push_back(format_double(v));
  resolved_[std::string(key)] = out;
  return value;
}

std::string MapReader::required_path(std::string_view key) {
  spec(key, KeyType::path);
  asked_.emplace_back(key);
  if (!has(key)) fail(key, "missing required key '" + std::string(key) + "' (a file name)");
  const std::string given = scalar(key).Scalar();
  if (given.empty()) fail(key, "must not be empty");
  std::filesystem::path path(given);
  if (path.is_relative()) path = std::filesystem::path(sources_->base_directory()) / path;
  const std::string absolute = path.lexically_normal().string();
  if (!std::filesystem::exists(absolute)) fail(key, "no such file: " + absolute);
  if (!std::filesystem::is_regular_file(absolute)) fail(key, "not a regular file: " + absolute);
  record(key, absolute);
  return absolute;
}

bool MapReader::flag(std::string_view key, std::optional<bool> fallback) {
  const KeySpec* k = spec(key, KeyType::flag);
  bool value = resolve_default(k, fallback, k ? k->number != 0.0 : false, false);
  asked_.emplace_back(key);
  if (has(key)) {
    const std::string text = lower(scalar(key).Scalar());
    if (text == "true" || text == "yes" || text == "on") {
      value = true;
    } else if (text == "false" || text == "no" || text == "off") {
      value = false;
    } else {
      fail(key, "expected true or false, got '" + scalar(key).Scalar() + "'");
    }
  }
  record(key, value ? "true" : "false");
  return value;
}

std::string MapReader::text(std::string_view key, std::optional<std::string_view> fallback) {
  const KeySpec* k = spec(key, KeyType::text);
  std::string value(
      resolve_default(k, fallback, k ? std::string_view(k->text) : std::string_view(), {}));
  asked_.emplace_back(key);
  if (has(key)) value = scalar(key).Scalar();
  record(key, value);
  return value;
}

std::string MapReader::required_text(std::string_view key) {
  check_required(spec(key, KeyType::text));
  asked_.emplace_back(key);
  if (!has(key)) fail(key, "missing required key '" + std::string(key) + "'");
  std::string value = scalar(key).Scalar();
  if (value.empty()) fail(key, "must not be empty");
  record(key, value);
  return value;
}

namespace {
std::string join_options(const std::vector<std::string>& options) {
  std::string text;
  for (const auto& o : options) text += (text.empty() ? "" : ", ") + o;
  return text;
}
}  // namespace

std::string MapReader::choice(std::string_view key, std::optional<std::string_view> fallback) {
  const KeySpec* k = spec(key, KeyType::choice);
  if (k == nullptr) throw std::logic_error("a choice is read with a key table");
  const std::vector<std::string>& options = k->choices;
  std::string value(resolve_default(k, fallback, std::string_view(k->text), {}));
  asked_.emplace_back(key);
  if (has(key)) value = scalar(key).Scalar();
  if (std::find(options.begin(), options.end(), value) == options.end()) {
    fail(key, "must be one of " + join_options(options) + ", got '" + value + "'");
  }
  record(key, value);
  return value;
}

std::string MapReader::required_choice(std::string_view key) {
  const KeySpec* k = spec(key, KeyType::choice);
  if (k == nullptr) throw std::logic_error("a choice is read with a key table");
  check_required(k);
  const std::vector<std::string>& options = k->choices;
  if (!has(key)) {
    asked_.emplace_back(key);
    fail(key,
         "missing required key '" + std::string(key) + "' (one of " + join_options(options) + ")");
  }
  asked_.emplace_back(key);
  const std::string value = scalar(key).Scalar();
  if (std::find(options.begin(), options.end(), value) == options.end()) {
    fail(key, "must be one of " + join_options(options) + ", got '" + value + "'");
  }
  record(key, value);
  return value;
}

MapReader MapReader::map(std::string_view key) {
  spec(key, KeyType::section);
  asked_.emplace_back(key);
  YAML::Node sub_resolved(YAML::NodeType::Map);
  resolved_[std::string(key)] = sub_resolved;
  // An absent section reads as an empty map (a yaml-cpp zombie node would throw on use).
  YAML::Node child;
  if (has(key)) {
    const YAML::Node& n = node_;
    child.reset(n[std::string(key)]);
  }
  if (child.IsDefined() && !child.IsNull() && !child.IsMap()) {
    fail(key, "expected a map of keys, got " + node_kind(child));
  }
  return MapReader(child, key_path(key), *sources_, resolved_[std::string(key)], keys_,
                   schema_of(key));
}

std::vector<MapReader> MapReader::list(std::string_view key, std::size_t max_entries,
                                       std::string_view what) {
  spec(key, KeyType::list);
  asked_.emplace_back(key);
  YAML::Node sequence(YAML::NodeType::Sequence);
  resolved_[std::string(key)] = sequence;
  YAML::Node resolved_sequence = resolved_[std::string(key)];
  std::vector<MapReader> items;
  if (!has(key)) return items;
  const YAML::Node& n = node_;
  const YAML::Node given = n[std::string(key)];
  if (given.IsNull()) return items;
  if (!given.IsSequence()) fail(key, "expected a list, got " + node_kind(given));
  if (given.size() > max_entries) {
    fail(key, "at most " + std::to_string(max_entries) + " " + std::string(what) +
                  " in one scenario, got " + std::to_string(given.size()));
  }
  for (std::size_t i = 0; i < given.size(); ++i) {
    const std::string item_path = key_path(key) + "[" + std::to_string(i) + "]";
    if (!given[i].IsMap()) {
      const SourceMap::Place place =
          sources_->locate_value(item_path, key_mark(node_, key), given[i].Mark());
      throw InputError(place.where + ": error: " + item_path + ": expected a map of keys, got " +
                       node_kind(given[i]) + place.note);
    }
    YAML::Node item(YAML::NodeType::Map);
    resolved_sequence.push_back(item);
    items.emplace_back(given[i], item_path, *sources_, resolved_sequence[i], keys_,
                       schema_of(key) + "[]");
  }
  return items;
}

void MapReader::finish() {
  if (!node_.IsMap()) return;
  std::map<std::string, YAML::Mark> seen;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string key = it->first.Scalar();
    const auto [first, inserted] = seen.emplace(key, it->first.Mark());
    if (!inserted) {
      throw InputError(sources_->locate(key_path(key), it->first.Mark()) + ": error: key '" + key +
                       "' given twice" + (path_.empty() ? "" : " in " + path_) +
                       " (first at line " + std::to_string(first->second.line + 1) + ")");
    }
    if (std::find(asked_.begin(), asked_.end(), key) != asked_.end()) continue;
    std::string nearest;
    std::size_t best = std::string::npos;
    for (const auto& known : asked_) {
      const std::size_t d = edit_distance(lower(key), lower(known));
      if (d < best) {
        best = d;
        nearest = known;
      }
    }
    std::string message = sources_->locate(key_path(key), it->first.Mark()) +
                          ": error: unknown key '" + key + "'" +
                          (path_.empty() ? "" : " in " + path_);
    if (!nearest.empty()) message += "; did you mean '" + nearest + "'?";
    std::vector<std::string> known = asked_;
    std::sort(known.begin(), known.end());
    message += " (valid keys: " + join_options(known) + ")";
    throw InputError(message);
  }
}

}  // namespace gpsatt
