#include "sim/campaign/definition.hpp"

#include <algorithm>
#include <sstream>

#include "sim/io/input_file.hpp"
#include "sim/scenario/scenario_loader.hpp"

namespace gpsatt::campaign {

void check_keep(const std::string& keep, std::int64_t runs) {
  if (keep == "all" || keep == "none") return;
  std::stringstream list(keep);
  for (std::string item; std::getline(list, item, ',');) {
    std::int64_t k = 0;
    const auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), k);
    if (item.empty() || ec != std::errc() || end != item.data() + item.size() || k < 0)
      throw InputError("--keep '" + keep + "': error: expected all, none or run indices '0,5,7'");
    if (k >= runs)
      throw InputError("--keep '" + keep + "': error: run " + std::to_string(k) +
                       " is not a run of the campaign (runs 0 to " + std::to_string(runs - 1) +
                       ")");
  }
}

Definition define(const std::string& path, const std::string& text,
                  std::vector<std::string> overrides) {
  Definition d;
  d.scenario_path = std::filesystem::absolute(path).lexically_normal().string();
  d.scenario_text = text;
  d.dispersions = scenario_dispersions(text, path, overrides);
  const std::vector<std::string> nominal = nominal_values(d.dispersions);
  const LoadedScenario loaded = load_scenario_with_values(text, path, overrides, nominal);
  for (std::size_t k = 0; k < d.dispersions.size(); ++k) {
    for (std::size_t v = 1; v < d.dispersions[k].values.size(); ++v) {
      std::vector<std::string> values = nominal;
      values[k] = d.dispersions[k].values[v];
      (void)load_scenario_with_values(text, path, overrides, values);
    }
  }
  d.seed = loaded.scenario.seed;
  d.name = loaded.scenario.name;
  // The master seed fixed in the definition (drawn once if the scenario had none).
  const std::string fixed = "seed=" + std::to_string(d.seed);
  if (std::find(overrides.begin(), overrides.end(), fixed) == overrides.end())
    overrides.push_back(fixed);
  d.overrides = overrides;
  d.parsed = std::make_shared<const ParsedScenario>(d.scenario_text, d.scenario_path, d.overrides);
  return d;
}

Definition definition_from(const Json& j, const std::string& text) {
  std::vector<std::string> overrides = j["overrides"].get<std::vector<std::string>>();
  // The scenario's text is the copy; its relative paths are from where it was.
  Definition d;
  d.dispersions = scenario_dispersions(text, j["scenario_path"].get<std::string>(), overrides);
  d.scenario_path = j["scenario_path"].get<std::string>();
  d.scenario_text = text;
  d.overrides = overrides;
  d.seed = j["seed"].get<std::uint64_t>();
  d.name = j["scenario"].get<std::string>();
  d.runs = j["runs"].get<std::int64_t>();
  d.keep = j["keep"].get<std::string>();
  d.shard_index = j["shard"][0].get<int>();
  d.shard_count = j["shard"][1].get<int>();
  d.parsed = std::make_shared<const ParsedScenario>(d.scenario_text, d.scenario_path, d.overrides);
  return d;
}

Definition read_definition(const std::filesystem::path& folder) {
  const std::filesystem::path file = folder / "campaign.json";
  if (!std::filesystem::exists(file))
    throw InputError(folder.string() + ": error: not a campaign folder (no campaign.json)");
  Json j;
  try {
    j = Json::parse(read_input_file(file, kMaxJsonBytes, "campaign file"));
    if (j.value("schema", "") != kCampaignSchema)
      throw InputError(file.string() + ": error: not a " + std::string(kCampaignSchema) + " file");
    return definition_from(
        j, read_input_file(folder / "campaign.yaml", kMaxScenarioBytes, "campaign's scenario"));
  } catch (const Json::exception& e) {
    throw InputError(file.string() + ": error: " + e.what());
  }
}

}  // namespace gpsatt::campaign
