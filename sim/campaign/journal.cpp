#include "sim/campaign/journal.hpp"

#include <algorithm>
#include <fstream>
#include <limits>

#include "sim/io/errors.hpp"
#include "sim/io/input_file.hpp"

namespace gpsatt::campaign {
namespace {

// A JSON integer as a run index, if it is one that fits.
bool as_index(const Json& v, std::int64_t& out) {
  if (v.is_number_unsigned()) {
    if (v.get<std::uint64_t>() >
        static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
      return false;
    out = static_cast<std::int64_t>(v.get<std::uint64_t>());
    return true;
  }
  if (!v.is_number_integer()) return false;
  out = v.get<std::int64_t>();
  return true;
}

std::string problem_of(const Json& j, const Definition& d) {
  if (!j.is_object()) return "not a JSON object";
  for (const auto& [key, value] : j.items()) {
    if (key != "run" && key != "seed" && key != "drawn" && key != "status" && key != "metrics" &&
        key != "types" && key != "error")
      return "unknown field '" + key + "'";
  }
  for (const char* key : {"run", "seed", "drawn", "status"})
    if (!j.contains(key)) return std::string("missing field '") + key + "'";
  std::int64_t run = -1;
  if (!as_index(j["run"], run))
    return "run: expected a run index (an integer), got " + j["run"].dump();
  if (run < 0 || run >= d.runs)
    return "run " + std::to_string(run) + " is not a run of this campaign (0 to " +
           std::to_string(d.runs - 1) + ")";
  if (!d.mine(run))
    return "run " + std::to_string(run) + " is not in this shard (" +
           std::to_string(d.shard_index) + "/" + std::to_string(d.shard_count) + ")";
  const Json& seed = j["seed"];
  if (!seed.is_number_unsigned() || seed.get<std::uint64_t>() != d.seed)
    return "seed " + seed.dump() + " is not the campaign's master seed " + std::to_string(d.seed) +
           " (a line of another campaign)";
  const Json& drawn = j["drawn"];
  if (!drawn.is_object()) return "drawn: expected an object";
  for (const auto& item : drawn.items()) {
    const std::string& key = item.key();  // not a structured binding: the lambda below takes it
    if (!item.value().is_string()) return "drawn." + key + ": expected a string";
    if (std::none_of(d.dispersions.begin(), d.dispersions.end(),
                     [&](const Dispersion& x) { return x.path == key; }))
      return "drawn." + key + ": not a dispersed key of this campaign";
  }
  const Json& status = j["status"];
  if (status == "failed") {
    if (!j.contains("error") || !j["error"].is_string())
      return "a failed run needs its error (a string)";
    if (j.contains("metrics") || j.contains("types")) return "a failed run has no metrics";
    return "";
  }
  if (status != "ok") return "status: expected ok or failed, got " + status.dump();
  if (j.contains("error")) return "a run that is ok has no error";
  if (drawn.size() != d.dispersions.size()) return "drawn: expected every dispersed key";
  if (!j.contains("metrics") || !j["metrics"].is_object()) return "metrics: expected an object";
  if (!j.contains("types") || !j["types"].is_object()) return "types: expected an object";
  const Json& metrics = j["metrics"];
  for (const auto& [key, value] : metrics.items())
    if (!value.is_number()) return "metrics." + key + ": expected a number";
  for (const auto& [name, type] : j["types"].items()) {
    if (!type.is_string()) return "types." + name + ": expected a string";
    if (!metrics.contains(name + ".sigma_deg"))
      return "metrics: no " + name + ".sigma_deg for the estimator " + name;
  }
  return "";
}

// The line parsed into `j`, and why it is not one of d's (empty if it is).
std::string parse_line(const std::string& text, const Definition& d, Json& j) {
  try {
    j = Json::parse(text);
  } catch (const Json::exception& e) {
    return std::string("not a JSON line (") + e.what() + ")";
  }
  return problem_of(j, d);
}

}  // namespace

std::string journal_line_problem(const std::string& text, const Definition& d) {
  Json j;
  return parse_line(text, d, j);
}

Journal::Journal(const std::filesystem::path& folder, const std::string& repair,
                 const Definition& d) {
  std::vector<std::string> names;
  std::error_code ignored;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ignored)) {
    const std::string name = entry.path().filename().string();
    if (name.starts_with("runs.rank") && name.ends_with(".jsonl")) names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  names.emplace_back("runs.jsonl");
  std::uint64_t cut_at = 0;
  bool cut = false;
  for (const auto& name : names) {
    const std::filesystem::path path = folder / name;
    const std::uint64_t whole = scan(path, d);
    if (name == repair && std::filesystem::exists(path, ignored) &&
        whole != std::filesystem::file_size(path, ignored)) {
      cut = true;
      cut_at = whole;
    }
  }
  // Only once every line is checked: a journal refused is left as it was.
  if (cut) std::filesystem::resize_file(folder / repair, cut_at);
}

std::vector<std::int64_t> Journal::runs() const {
  std::vector<std::int64_t> out;
  out.reserve(where_.size());
  for (const auto& [i, at] : where_) out.push_back(i);
  return out;
}

std::string Journal::text_at(const Location& at) const {
  std::ifstream f(files_[at.file], std::ios::binary);
  f.seekg(static_cast<std::streamoff>(at.offset));
  std::string text(at.length, '\0');
  f.read(text.data(), static_cast<std::streamsize>(at.length));
  if (!f) throw OutputError("cannot read " + files_[at.file].string());
  return text;
}

std::string Journal::place_of(const Location& at) const {
  return files_[at.file].string() + ":" + std::to_string(at.line);
}

std::string Journal::place(std::int64_t run) const { return place_of(where_.at(run)); }

Json Journal::line(std::int64_t run) const { return Json::parse(text_at(where_.at(run))); }

std::uint64_t Journal::scan(const std::filesystem::path& path, const Definition& d) {
  check_input_file(path, kUnbounded, "campaign journal");  // read a line at a time
  std::ifstream f(path, std::ios::binary);
  if (!f) return 0;
  const std::size_t id = files_.size();
  files_.push_back(path);
  std::uint64_t offset = 0;
  std::string text;
  for (std::size_t number = 1; std::getline(f, text); ++number) {
    if (f.eof()) break;  // no newline: a cut line
    const Location here{id, offset, text.size(), number};
    Json j;
    const std::string problem = parse_line(text, d, j);
    if (!problem.empty())
      throw InputError(place_of(here) + ": error: " + problem + "; remove or mend that line");
    const std::int64_t run = j["run"].get<std::int64_t>();
    const auto [it, added] = where_.try_emplace(run, here);
    if (!added && Json::parse(text_at(it->second)) != j)
      throw InputError(place_of(here) + ": error: run " + std::to_string(run) + " is also at " +
                       place_of(it->second) +
                       " with other content: two results for one run; remove the wrong line");
    offset += text.size() + 1;
  }
  return offset;
}

}  // namespace gpsatt::campaign
