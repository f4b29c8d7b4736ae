// Where each node of a scenario's document came from: the file (its line and column), or a
// --set on the command line. Also the one check that keeps every walk of a document linear:
// no alias (*name) of a map or list.
#pragma once

#include <yaml-cpp/yaml.h>

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace gpsatt {

class SourceMap {
 public:
  explicit SourceMap(std::string file) : file_(std::move(file)) {}
  // A --set put its value at `path` (the loader's form: a.b[0].c), making the maps in
  // `created` on its way. It replaces whatever an earlier --set gave at or below `path`.
  void add_override(const std::string& path, const std::string& argument,
                    const std::vector<std::string>& created = {});
  // "--set 'key=value'" if a --set gave the node at `path` or one of its ancestors, or made
  // it (the deepest such); else "file:line:column" of `mark` (line 1:1 without a mark).
  std::string locate(const std::string& path, const YAML::Mark& mark) const;
  // The same for a value read under a key (or an entry of a list) at `referrer`, whose node
  // is at `value`. A node written before what refers to it came through an alias: then the
  // place is the referrer's and `note` names the line of the value's anchor.
  struct Place {
    std::string where;
    std::string note;  // "" or " (through an alias of the value at line L:C)"
  };
  Place locate_value(const std::string& path, const YAML::Mark& referrer,
                     const YAML::Mark& value) const;
  const std::string& file() const { return file_; }
  // The folder relative file names in the scenario are taken from.
  std::string base_directory() const;

 private:
  struct Override {
    std::string path, argument;
  };
  const Override* override_of(const std::string& path) const;
  std::string at(const YAML::Mark& mark) const;

  std::string file_;
  std::vector<Override> overrides_;  // in the order given
};

// The mark of `key`'s own node (the key, not its value) in a map; null if it has none.
YAML::Mark key_mark(const YAML::Node& map, std::string_view key);

// An alias (*name) of a map or list in YAML text, the first one, with its anchor. yaml-cpp
// shares the anchored node at every alias, so anything that walks the document visits it once
// per reference: nested aliases (&a1 [*a0, *a0, ...], &a2 [*a1, ...]) grow that work tenfold a
// level, and an alias inside its own anchor (&a [*a]) makes a cycle. A scenario takes aliases
// of single values only (each expands to one value). An alias of a distribution (a map or
// list tagged !normal, !choice, ...) is left to find_dispersions, which refuses it naming both
// keys: a walk never enters a distribution.
struct CollectionAlias {
  std::string name;  // "a0" (empty if the text does not show it at the mark)
  std::string kind;  // "a map" or "a list"
  YAML::Mark alias, anchor;
};
// The text's first document is assumed to parse (yaml-cpp's ParserException otherwise).
std::optional<CollectionAlias> find_collection_alias(const std::string& text);

}  // namespace gpsatt
