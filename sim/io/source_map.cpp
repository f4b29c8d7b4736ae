#include "sim/io/source_map.hpp"

#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <filesystem>
#include <sstream>

#include "sim/io/yaml_reader.hpp"

namespace gpsatt {
namespace {

// The path that holds `path` ("a.b[0]" holds "a.b[0].c", "a.b" holds "a.b[0]"); "" at the top.
std::string parent_of(const std::string& path) {
  const auto cut = path.find_last_of(".[");
  return cut == std::string::npos ? std::string() : path.substr(0, cut);
}

bool at_or_below(const std::string& path, const std::string& ancestor) {
  return path == ancestor || path.starts_with(ancestor + ".") || path.starts_with(ancestor + "[");
}

std::string line_column(const YAML::Mark& mark) {
  return std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

// Records each anchor of the first document and stops at the first alias of a collection
// that is not a distribution.
class AliasFinder final : public YAML::EventHandler {
 public:
  explicit AliasFinder(const std::string& text) : text_(&text) {}
  std::optional<CollectionAlias> found;

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    remember(anchor, mark, "", false);
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    if (found || anchor >= anchors_.size() || anchors_[anchor].kind.empty()) return;
    CollectionAlias a{name_at(mark), anchors_[anchor].kind, mark, anchors_[anchor].mark};
    found = a;
  }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                const std::string&) override {
    remember(anchor, mark, "", false);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    remember(anchor, mark, "a list", is_dispersion_tag(tag));
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    remember(anchor, mark, "a map", is_dispersion_tag(tag));
  }
  void OnMapEnd() override {}

 private:
  struct Anchor {
    YAML::Mark mark;
    std::string kind;  // empty: a single value, or a distribution
  };
  void remember(YAML::anchor_t anchor, const YAML::Mark& mark, const std::string& kind,
                bool distribution) {
    if (anchor == YAML::NullAnchor) return;
    if (anchor >= anchors_.size()) anchors_.resize(anchor + 1);
    anchors_[anchor] = {mark, distribution ? std::string() : kind};
  }
  // The alias's name as written at its mark ("*a0" gives "a0").
  std::string name_at(const YAML::Mark& mark) const {
    const auto pos = static_cast<std::size_t>(std::max(mark.pos, 0));
    if (pos >= text_->size() || (*text_)[pos] != '*') return "";
    const auto end = text_->find_first_of(" \t\r\n,[]{}", pos + 1);
    return text_->substr(pos + 1, end == std::string::npos ? std::string::npos : end - pos - 1);
  }
  const std::string* text_;
  std::vector<Anchor> anchors_;
};

}  // namespace

void SourceMap::add_override(const std::string& path, const std::string& argument,
                             const std::vector<std::string>& created) {
  std::erase_if(overrides_, [&](const Override& o) { return at_or_below(o.path, path); });
  for (const std::string& c : created) overrides_.push_back({c, argument});
  overrides_.push_back({path, argument});
}

const SourceMap::Override* SourceMap::override_of(const std::string& path) const {
  // The deepest path that a --set gave or made, from `path` up: below it the file has nothing
  // of its own (a --set replaces what it sets, and makes only what was not there).
  for (std::string p = path;; p = parent_of(p)) {
    for (auto o = overrides_.rbegin(); o != overrides_.rend(); ++o)
      if (o->path == p) return &*o;
    if (p.empty()) return nullptr;
  }
}

std::string SourceMap::at(const YAML::Mark& mark) const {
  return file_ + ":" + (mark.is_null() ? std::string("1:1") : line_column(mark));
}

std::string SourceMap::locate(const std::string& path, const YAML::Mark& mark) const {
  if (const Override* o = override_of(path)) return "--set '" + o->argument + "'";
  return at(mark);
}

SourceMap::Place SourceMap::locate_value(const std::string& path, const YAML::Mark& referrer,
                                         const YAML::Mark& value) const {
  if (const Override* o = override_of(path)) return {"--set '" + o->argument + "'", ""};
  if (!referrer.is_null() && !value.is_null() && value.pos < referrer.pos)
    return {at(referrer), " (through an alias of the value at line " + line_column(value) + ")"};
  return {at(value), ""};
}

std::string SourceMap::base_directory() const {
  const std::filesystem::path file(file_);
  if (file_.empty() || file_.front() == '<' || !file.has_parent_path()) {
    return std::filesystem::current_path().string();
  }
  return std::filesystem::absolute(file.parent_path()).string();
}

YAML::Mark key_mark(const YAML::Node& map, std::string_view key) {
  if (!map.IsMap()) return YAML::Mark::null_mark();
  for (auto it = map.begin(); it != map.end(); ++it)
    if (it->first.IsScalar() && it->first.Scalar() == key) return it->first.Mark();
  return YAML::Mark::null_mark();
}

std::optional<CollectionAlias> find_collection_alias(const std::string& text) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  AliasFinder finder(text);
  parser.HandleNextDocument(finder);
  return finder.found;
}

}  // namespace gpsatt
