// A description of every key a YAML document may hold: its path, unit, default, range or
// choices, and a one-line meaning, written once. A MapReader given a table takes each key's
// default and range from it (so the loader, its messages and the resolved document cannot
// disagree with the reference), and the reference itself is printed from it as Markdown.
//
// A path names a key from the document's top: "controller.kp_nm_per_rad"; "estimators[].a_mp"
// for a key of every entry of a list; "multipath[type=plane].phase_deg" for a key of the entries
// of one type only (MapReader::variant), which falls back to "multipath[].phase_deg".
#pragma once

#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "sim/io/yaml_reader.hpp"

namespace gpsatt {

enum class KeyType { number, integer, flag, text, choice, path, vector3, section, list };

enum class KeyDefault {
  fixed,     // the value in the table
  required,  // no default: the key must be given
  computed,  // from other keys, in code; the table says how
  none,      // absent means off (an optional file, say); the table says what
};

struct KeySpec {
  std::string path;
  KeyType type = KeyType::number;
  std::string unit;
  KeyDefault fallback = KeyDefault::fixed;
  double number = 0.0;             // fixed default of a number, integer or flag
  std::string text;                // fixed default of a text or choice; computed or none: the words
  std::array<double, 3> vector{};  // fixed default of a vector3
  Bounds bounds;
  bool computed_bounds = false;  // the range depends on other keys: `allowed` says how
  std::vector<std::string> choices;
  std::string allowed;  // what the range alone does not say ("a whole number of samples")
  std::string doc;
  double scale = 1.0;  // from the key's unit to the configuration's (SI, radians)

  // The last component of the path: the key as written in its map.
  std::string_view name() const;
  std::string default_text() const;
  std::string allowed_text() const;
};

// Keys under one heading of the reference, with the prose that introduces them.
struct KeyGroup {
  std::string title;
  std::string intro;
  std::vector<KeySpec> keys;
};

class KeyTable {
 public:
  explicit KeyTable(std::vector<KeyGroup> groups);
  // The key at this path, or nullptr.
  const KeySpec* find(std::string_view path) const;
  // The key at this path; a path not in the table is a programming error (std::logic_error).
  const KeySpec& at(std::string_view path) const;
  const std::vector<KeyGroup>& groups() const { return groups_; }
  // Every group as a Markdown section with a table: key | unit | default | allowed | meaning.
  std::string markdown() const;

 private:
  std::vector<KeyGroup> groups_;
};

// How a MapReader checks its questions against the table (a question the table contradicts
// is a programming error, std::logic_error).
[[noreturn]] void misuse(const std::string& path, const std::string& why);
Bounds resolve_bounds(const KeySpec* k, const std::optional<Bounds>& given);
void check_required(const KeySpec* k);
// The default a key takes: the table's, or the caller's where the table says it is computed
// (or there is no table).
template <class T>
T resolve_default(const KeySpec* k, const std::optional<T>& given, const T& table_value,
                  const T& none_value) {
  if (k == nullptr) {
    if (!given) throw std::logic_error("a key read without a key table needs its default");
    return *given;
  }
  switch (k->fallback) {
    case KeyDefault::fixed:
      if (given) misuse(k->path, "its default is the key table's, not one given in code");
      return table_value;
    case KeyDefault::computed:
      if (!given) misuse(k->path, "the key table says its default is computed: give it");
      return *given;
    case KeyDefault::none:
      if (given) misuse(k->path, "the key table says it has no default");
      return none_value;
    case KeyDefault::required:
      break;
  }
  misuse(k->path, "a required key is read with required_*");
}

// Entries, one call each.
namespace key {
KeySpec number(std::string path, std::string unit, double fallback, Bounds bounds, std::string doc);
KeySpec required_number(std::string path, std::string unit, Bounds bounds, std::string doc);
KeySpec computed_number(std::string path, std::string unit, std::string how, Bounds bounds,
                        std::string doc);
KeySpec integer(std::string path, std::string unit, double fallback, Bounds bounds,
                std::string doc);
KeySpec computed_integer(std::string path, std::string unit, std::string how, Bounds bounds,
                         std::string doc);
KeySpec flag(std::string path, bool fallback, std::string doc);
KeySpec text(std::string path, KeyDefault fallback, std::string text, std::string allowed,
             std::string doc);
KeySpec choice(std::string path, KeyDefault fallback, std::string text,
               std::vector<std::string> choices, std::string doc);
KeySpec file(std::string path, KeyDefault fallback, std::string text, std::string doc);
KeySpec vector3(std::string path, std::string unit, std::array<double, 3> fallback,
                std::string doc);
KeySpec computed_vector3(std::string path, std::string unit, std::string how, std::string doc);
KeySpec section(std::string path, std::string doc);
KeySpec list(std::string path, std::string fallback, std::string allowed, std::string doc);
// More words on what is allowed; or, with a computed range, all of them.
KeySpec allowing(KeySpec k, std::string allowed);
KeySpec range_computed(KeySpec k, std::string how);
}  // namespace key

}  // namespace gpsatt
