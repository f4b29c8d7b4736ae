#include "sim/io/key_table.hpp"

#include <set>
#include <stdexcept>

namespace gpsatt {
namespace {

std::string code(std::string_view text) {
  std::string out;
  out.reserve(text.size() + 2);
  out += '`';
  out += text;
  out += '`';
  return out;
}

// A table cell: a '|' would end it.
std::string cell(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

}  // namespace

[[noreturn]] void misuse(const std::string& path, const std::string& why) {
  throw std::logic_error("key '" + path + "': " + why);
}

// Its range: the table's, or the caller's where the table says it depends on other keys.
Bounds resolve_bounds(const KeySpec* k, const std::optional<Bounds>& given) {
  if (k == nullptr) return given.value_or(Bounds::any());
  if (k->computed_bounds != given.has_value()) {
    misuse(k->path, k->computed_bounds ? "the key table says its range is computed: give it"
                                       : "its range is the key table's, not one given in code");
  }
  return given ? *given : k->bounds;
}

void check_required(const KeySpec* k) {
  if (k != nullptr && k->fallback != KeyDefault::required)
    misuse(k->path, "the key table gives it a default: it is not required");
}

std::string MapReader::schema_of(std::string_view key) const {
  return schema_.empty() ? std::string(key) : schema_ + "." + std::string(key);
}

const KeySpec* MapReader::spec(std::string_view key, KeyType type) const {
  if (keys_ == nullptr) return nullptr;
  const KeySpec* k = nullptr;
  if (!variant_schema_.empty()) k = keys_->find(variant_schema_ + "." + std::string(key));
  if (k == nullptr) k = &keys_->at(schema_of(key));
  if (k->type != type) misuse(k->path, "read as another type than the key table's");
  return k;
}

void MapReader::check_choices(std::string_view key, const std::vector<std::string>& names) const {
  const KeySpec* k = spec(key, KeyType::choice);
  if (k != nullptr && k->choices != names) misuse(k->path, "its choices are not the enum's names");
}

void MapReader::variant(std::string_view type) {
  const std::string base =
      schema_.ends_with("[]") ? schema_.substr(0, schema_.size() - 2) : schema_;
  variant_schema_ = base + "[type=" + std::string(type) + "]";
}

void MapReader::skip(std::string_view key) {
  spec(key, KeyType::list);
  asked_.emplace_back(key);
}

std::string_view KeySpec::name() const {
  const std::string_view p(path);
  const auto cut = p.find_last_of('.');
  return cut == std::string_view::npos ? p : p.substr(cut + 1);
}

std::string KeySpec::default_text() const {
  switch (fallback) {
    case KeyDefault::required:
      return "—";
    case KeyDefault::computed:
    case KeyDefault::none:
      return text;
    case KeyDefault::fixed:
      break;
  }
  switch (type) {
    case KeyType::number:
      return format_double(number);
    case KeyType::integer:
      return std::to_string(static_cast<long long>(number));
    case KeyType::flag:
      return number != 0.0 ? "true" : "false";
    case KeyType::choice:
    case KeyType::text:
      return code(text);
    case KeyType::vector3: {
      std::string out = "[";
      for (std::size_t i = 0; i < 3; ++i) {
        if (i > 0) out += ", ";
        out += format_double(vector[i]);
      }
      return out + "]";
    }
    default:
      return text;
  }
}

std::string KeySpec::allowed_text() const {
  std::string out;
  switch (type) {
    case KeyType::number:
    case KeyType::integer:
      if (!computed_bounds) out = bounds.describe();
      break;
    case KeyType::flag:
      out = "true, false";
      break;
    case KeyType::choice:
      for (const std::string& c : choices) out += (out.empty() ? "" : ", ") + code(c);
      break;
    case KeyType::vector3:
      out = "[x, y, z]";
      break;
    default:
      break;
  }
  if (!allowed.empty()) out += (out.empty() ? "" : "; ") + allowed;
  return out;
}

KeyTable::KeyTable(std::vector<KeyGroup> groups) : groups_(std::move(groups)) {
  std::set<std::string> seen;
  for (const KeyGroup& g : groups_) {
    for (const KeySpec& k : g.keys) {
      if (!seen.insert(k.path).second) throw std::logic_error("key table: " + k.path + " twice");
    }
  }
}

const KeySpec* KeyTable::find(std::string_view path) const {
  for (const KeyGroup& g : groups_) {
    for (const KeySpec& k : g.keys)
      if (k.path == path) return &k;
  }
  return nullptr;
}

const KeySpec& KeyTable::at(std::string_view path) const {
  if (const KeySpec* k = find(path)) return *k;
  throw std::logic_error("the key '" + std::string(path) + "' is not in the key table");
}

std::string KeyTable::markdown() const {
  std::string out;
  for (const KeyGroup& g : groups_) {
    out += "\n## " + g.title + "\n\n";
    if (!g.intro.empty()) out += g.intro + "\n\n";
    out += "| key | unit | default | allowed | meaning |\n|---|---|---|---|---|\n";
    for (const KeySpec& k : g.keys) {
      out += "| " + code(k.path) + " | " + cell(k.unit) + " | " + cell(k.default_text()) + " | " +
             cell(k.allowed_text()) + " | " + cell(k.doc) + " |\n";
    }
  }
  return out;
}

namespace key {

KeySpec number(std::string path, std::string unit, double fallback, Bounds bounds,
               std::string doc) {
  KeySpec k;
  k.path = std::move(path);
  k.unit = std::move(unit);
  k.number = fallback;
  k.bounds = bounds;
  k.doc = std::move(doc);
  return k;
}

KeySpec required_number(std::string path, std::string unit, Bounds bounds, std::string doc) {
  KeySpec k = number(std::move(path), std::move(unit), 0.0, bounds, std::move(doc));
  k.fallback = KeyDefault::required;
  return k;
}

KeySpec computed_number(std::string path, std::string unit, std::string how, Bounds bounds,
                        std::string doc) {
  KeySpec k = number(std::move(path), std::move(unit), 0.0, bounds, std::move(doc));
  k.fallback = KeyDefault::computed;
  k.text = std::move(how);
  return k;
}

KeySpec integer(std::string path, std::string unit, double fallback, Bounds bounds,
                std::string doc) {
  KeySpec k = number(std::move(path), std::move(unit), fallback, bounds, std::move(doc));
  k.type = KeyType::integer;
  return k;
}

KeySpec computed_integer(std::string path, std::string unit, std::string how, Bounds bounds,
                         std::string doc) {
  KeySpec k =
      computed_number(std::move(path), std::move(unit), std::move(how), bounds, std::move(doc));
  k.type = KeyType::integer;
  return k;
}

KeySpec flag(std::string path, bool fallback, std::string doc) {
  KeySpec k = number(std::move(path), "", fallback ? 1.0 : 0.0, Bounds::any(), std::move(doc));
  k.type = KeyType::flag;
  return k;
}

KeySpec text(std::string path, KeyDefault fallback, std::string text, std::string allowed,
             std::string doc) {
  KeySpec k;
  k.path = std::move(path);
  k.type = KeyType::text;
  k.fallback = fallback;
  k.text = std::move(text);
  k.allowed = std::move(allowed);
  k.doc = std::move(doc);
  return k;
}

KeySpec choice(std::string path, KeyDefault fallback, std::string text,
               std::vector<std::string> choices, std::string doc) {
  KeySpec k = key::text(std::move(path), fallback, std::move(text), "", std::move(doc));
  k.type = KeyType::choice;
  k.choices = std::move(choices);
  return k;
}

KeySpec file(std::string path, KeyDefault fallback, std::string text, std::string doc) {
  KeySpec k =
      key::text(std::move(path), fallback, std::move(text), "an existing file", std::move(doc));
  k.type = KeyType::path;
  return k;
}

KeySpec vector3(std::string path, std::string unit, std::array<double, 3> fallback,
                std::string doc) {
  KeySpec k = number(std::move(path), std::move(unit), 0.0, Bounds::any(), std::move(doc));
  k.type = KeyType::vector3;
  k.vector = fallback;
  return k;
}

KeySpec computed_vector3(std::string path, std::string unit, std::string how, std::string doc) {
  KeySpec k = vector3(std::move(path), std::move(unit), {}, std::move(doc));
  k.fallback = KeyDefault::computed;
  k.text = std::move(how);
  return k;
}

KeySpec section(std::string path, std::string doc) {
  KeySpec k = key::text(std::move(path), KeyDefault::none, "", "", std::move(doc));
  k.type = KeyType::section;
  k.unit = "map";
  return k;
}

KeySpec list(std::string path, std::string fallback, std::string allowed, std::string doc) {
  KeySpec k = key::text(std::move(path), KeyDefault::none, std::move(fallback), std::move(allowed),
                        std::move(doc));
  k.type = KeyType::list;
  k.unit = "list";
  return k;
}

KeySpec allowing(KeySpec k, std::string allowed) {
  k.allowed = std::move(allowed);
  return k;
}

KeySpec range_computed(KeySpec k, std::string how) {
  k.computed_bounds = true;
  k.allowed = std::move(how);
  return k;
}

}  // namespace key

}  // namespace gpsatt
