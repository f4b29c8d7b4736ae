// What defines a Monte Carlo campaign (the same for all its shards, but "shard", and for a
// resume), read from the scenario or from a campaign folder's campaign.json and campaign.yaml.
#pragma once

#include <charconv>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "sim/scenario/dispersion.hpp"

namespace gpsatt::campaign {

using Json = nlohmann::ordered_json;
inline constexpr const char* kCampaignSchema = "gpsatt.campaign.v1";

struct Definition {
  std::string scenario_path;  // absolute: relative file names in the scenario are from there
  std::string scenario_text;
  std::vector<std::string> overrides;  // with seed=M last
  std::uint64_t seed = 0;
  std::string name;
  std::int64_t runs = 0;
  std::string keep = "none";
  int shard_index = 0, shard_count = 1;
  std::vector<Dispersion> dispersions;
  // The scenario parsed once, from which each run's is copied (scenario_text, path, overrides).
  std::shared_ptr<const ParsedScenario> parsed;

  Json to_json() const {
    Json j;
    j["schema"] = kCampaignSchema;
    j["scenario"] = name;
    j["scenario_path"] = scenario_path;
    j["overrides"] = overrides;
    j["seed"] = seed;
    j["runs"] = runs;
    j["keep"] = keep;
    j["shard"] = {shard_index, shard_count};
    Json d = Json::array();
    for (const Dispersion& x : dispersions)
      d.push_back({{"key", x.path}, {"distribution", x.describe()}});
    j["dispersions"] = d;
    return j;
  }
  bool keeps(std::int64_t run) const {
    if (keep == "all") return true;
    if (keep == "none") return false;
    std::stringstream list(keep);
    for (std::string item; std::getline(list, item, ',');) {
      std::int64_t k = -1;
      std::from_chars(item.data(), item.data() + item.size(), k);  // checked by check_keep
      if (k == run) return true;
    }
    return false;
  }
  bool mine(std::int64_t run) const { return run % shard_count == shard_index; }
  std::int64_t my_runs() const {
    std::int64_t n = 0;
    for (std::int64_t i = 0; i < runs; ++i) n += mine(i) ? 1 : 0;
    return n;
  }
};

// Refuses a --keep that is not all, none or a list of run indices of the campaign's `runs`.
void check_keep(const std::string& keep, std::int64_t runs);
// Reads and checks the scenario and its dispersions, and validates the scenario at every
// dispersion's nominal value (and at each of a choice's values), before any run.
Definition define(const std::string& path, const std::string& text,
                  std::vector<std::string> overrides);
// A definition from its campaign.json and the scenario text (campaign.yaml).
Definition definition_from(const Json& j, const std::string& text);
// The definition of the campaign in `folder`; InputError if it holds none.
Definition read_definition(const std::filesystem::path& folder);

}  // namespace gpsatt::campaign
