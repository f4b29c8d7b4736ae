// Reading YAML into typed values with the location of every mistake.
//
// A MapReader is asked for each key it knows; what it was given but never asked for is an
// unknown key, reported with the nearest known one. Given a key table (sim/io/key_table.hpp),
// it takes each key's default, range and choices from the table; without one (a small map
// such as a distribution's parameters) the caller gives them. Every value read, defaults
// included, is written into a "resolved" tree, so the resolved scenario that a run writes out
// reproduces the run alone.
#pragma once

#include <yaml-cpp/yaml.h>

#include <array>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "estimators/enum_names.hpp"
#include "sim/io/errors.hpp"
#include "sim/io/source_map.hpp"

namespace gpsatt {

struct Bounds {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  static constexpr Bounds any() { return {}; }
  static constexpr Bounds positive() {
    return {0.0, std::numeric_limits<double>::infinity(), true, false};
  }
  static constexpr Bounds non_negative() { return {0.0, std::numeric_limits<double>::infinity()}; }
  static constexpr Bounds closed(double a, double b) { return {a, b, false, false}; }
  static constexpr Bounds open(double a, double b) { return {a, b, true, true}; }
  static constexpr Bounds at_least(double a) {
    return {a, std::numeric_limits<double>::infinity()};
  }
  bool contains(double v) const;
  std::string describe() const;
};

// Shortest text that reads back as the same double (std::to_chars round-trip form).
std::string format_double(double value);

// A tag that makes a scalar a distribution (!normal, !truncated_normal, !uniform, !log_uniform,
// !choice): a campaign's dispersion, which a single run refuses (sim/dispersion.hpp).
bool is_dispersion_tag(const std::string& tag);

// The edit distance used to suggest the nearest valid key.
std::size_t edit_distance(std::string_view a, std::string_view b);

template <class E, std::size_t N>
std::vector<std::string> names_of(const std::array<EnumName<E>, N>& names) {
  std::vector<std::string> out;
  for (const EnumName<E>& n : names) out.emplace_back(n.name);
  return out;
}
// The value of a name already checked to be one of the table's.
template <class E, std::size_t N>
E value_named(const std::array<EnumName<E>, N>& names, std::string_view name) {
  for (const EnumName<E>& n : names)
    if (name == n.name) return n.value;
  return names.front().value;
}

class KeyTable;
struct KeySpec;
enum class KeyType;

class MapReader {
 public:
  // `node` may be undefined or null (an absent optional section): it reads as an empty map.
  // With `keys`, every key asked for is looked up in the table under `schema` (the section's
  // path there: "controller", "estimators[]").
  MapReader(const YAML::Node& node, std::string path, const SourceMap& sources, YAML::Node resolved,
            const KeyTable* keys = nullptr, std::string schema = "");

  // A default is given here only where the table says it is computed (or without a table);
  // a range only where the table says it depends on other keys (or without a table, where
  // none means any finite value). Anything else is a programming error (std::logic_error).
  double number(std::string_view key, std::optional<double> fallback = {},
                std::optional<Bounds> bounds = {});
  double required_number(std::string_view key, std::optional<Bounds> bounds = {});
  std::int64_t integer(std::string_view key, std::optional<std::int64_t> fallback = {},
                       std::optional<Bounds> bounds = {});
  bool flag(std::string_view key, std::optional<bool> fallback = {});
  std::string text(std::string_view key, std::optional<std::string_view> fallback = {});
  std::string required_text(std::string_view key);
  // Among the table's choices (in its order, as messages list them).
  std::string choice(std::string_view key, std::optional<std::string_view> fallback = {});
  std::string required_choice(std::string_view key);
  // The same among an enum's names (its table beside the enum, which the key table's choices
  // must equal), returned as the enum.
  template <class E, std::size_t N>
  E enum_choice(std::string_view key, const std::array<EnumName<E>, N>& names) {
    check_choices(key, names_of(names));
    return value_named(names, choice(key));
  }
  // Where the key table says the default is computed: this one.
  template <class E, std::size_t N>
  E enum_choice(std::string_view key, const std::array<EnumName<E>, N>& names, E fallback) {
    check_choices(key, names_of(names));
    return value_named(names, choice(key, name_of(names, fallback)));
  }
  template <class E, std::size_t N>
  E required_enum(std::string_view key, const std::array<EnumName<E>, N>& names) {
    check_choices(key, names_of(names));
    return value_named(names, required_choice(key));
  }
  std::optional<std::uint64_t> optional_unsigned(std::string_view key);
  // A list of three numbers, e.g. a position [x, y, z].
  std::array<double, 3> vector3(std::string_view key,
                                std::optional<std::array<double, 3>> fallback = {});
  // A file name, relative to the scenario file's folder; recorded as an absolute path.
  std::string required_path(std::string_view key);

  MapReader map(std::string_view key);
  // An optional list of maps (absent: empty).
  // At most `max_entries` of them: more is an error at the key, naming `what` ("disturbances").
  std::vector<MapReader> list(std::string_view key,
                              std::size_t max_entries = std::numeric_limits<std::size_t>::max(),
                              std::string_view what = "entries");

  // The entry of a list is of this type: its keys are looked up under "list[type=TYPE]" first.
  void variant(std::string_view type);

  bool has(std::string_view key) const;
  // A key this reader accepts but another part reads (e.g. `sweep`, for gpsatt sweep).
  void skip(std::string_view key);
  // Reports the first key that was given but never asked for. Call after every question.
  void finish();

  [[noreturn]] void fail(std::string_view key, const std::string& message) const;
  [[noreturn]] void fail_here(const std::string& message) const;
  // The same for `value`, the key's node or an entry of it: one that came through an alias
  // is blamed at the key, with the line of the alias's anchor too.
  [[noreturn]] void fail_value(std::string_view key, const YAML::Node& value,
                               const std::string& message) const;

  const std::string& path() const { return path_; }

 private:
  std::string key_path(std::string_view key) const;
  YAML::Node scalar(std::string_view key) const;  // the key's node, checked to be a scalar
  void record(std::string_view key, const std::string& value);
  double parse_number(std::string_view key, const YAML::Node& node, Bounds bounds) const;
  // The key's entry in the table (nullptr without a table), checked to be of this type.
  const KeySpec* spec(std::string_view key, KeyType type) const;
  void check_choices(std::string_view key, const std::vector<std::string>& names) const;
  std::string schema_of(std::string_view key) const;

  YAML::Node node_;
  std::string path_;
  const SourceMap* sources_;
  YAML::Node resolved_;
  std::vector<std::string> asked_;
  const KeyTable* keys_ = nullptr;
  std::string schema_;
  std::string variant_schema_;
};

}  // namespace gpsatt
