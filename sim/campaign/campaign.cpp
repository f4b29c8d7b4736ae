#include "sim/campaign/campaign.hpp"

#include <map>
#include <optional>
#include <utility>

#include "sim/campaign/definition.hpp"
#include "sim/campaign/executor.hpp"
#include "sim/campaign/final_files.hpp"
#include "sim/campaign/folder_lock.hpp"
#include "sim/campaign/journal.hpp"
#include "sim/io/output_files.hpp"
#include "sim/scenario/scenario_loader.hpp"

namespace gpsatt {

using namespace campaign;

namespace {

struct Created {
  Definition definition;
  std::filesystem::path folder;
  FolderLock lock;  // held until the campaign's execution ends
};

// Checks the options, defines the campaign and writes its folder's campaign.yaml and
// campaign.json: what starting a campaign does on one process, or on MPI's rank 0.
Created create_campaign(const CampaignOptions& options) {
  if (options.runs < 1) throw InputError("--runs: error: a campaign needs at least 1 run");
  if (options.shard_count < 1 || options.shard_index < 0 ||
      options.shard_index >= options.shard_count)
    throw InputError("--shard: error: expected I/N with 0 <= I < N");
  check_keep(options.keep, options.runs);
  Definition d = define(options.scenario_path, read_scenario_file_text(options.scenario_path),
                        options.overrides);
  d.runs = options.runs;
  d.keep = options.keep;
  d.shard_index = options.shard_index;
  d.shard_count = options.shard_count;
  const std::filesystem::path folder =
      options.out.empty() ? std::filesystem::path("results") / (d.name + "-mc") : options.out;
  const auto refuse_if_taken = [&] {
    if (std::filesystem::exists(folder / "campaign.json"))
      throw OutputError(folder.string() +
                        " holds a campaign already: complete it with gpsatt mc --resume " +
                        folder.string() + " (as one process), or choose another --out");
  };
  refuse_if_taken();
  OutputFolder output(folder, FolderKind::campaign);
  FolderLock lock(folder);
  refuse_if_taken();  // again, now that no other gpsatt can start one there
  write_file_atomically(folder, "campaign.yaml", d.scenario_text);
  write_file_atomically(folder, "campaign.json", d.to_json().dump(2) + "\n");
  output.keep();
  return {d, folder, std::move(lock)};
}

}  // namespace

CampaignOutcome run_campaign(const CampaignOptions& options) {
  const Created c = create_campaign(options);
  return execute(c.definition, c.folder, options.threads, options.max_runs, options.quiet);
}

CampaignOutcome run_campaign(const CampaignOptions& options, const MpiWorld& world) {
  if (world.size() == 1) return run_campaign(options);
  if (options.shard_count > 1)
    throw InputError(
        "--shard: error: under mpirun the ranks are the shards; give one or the other");
  // Rank 0 defines the campaign (drawing the master seed if the scenario has none) and writes
  // its folder; every rank then takes rank 0's definition, so all draw from one seed.
  std::string json_text, yaml_text;
  std::filesystem::path folder;
  std::optional<FolderLock> lock;  // rank 0's, for the whole execution
  on_all_ranks(world, "reading the scenario", [&] {
    if (world.rank() != 0) return;
    Created c = create_campaign(options);
    folder = c.folder;
    json_text = c.definition.to_json().dump();
    yaml_text = c.definition.scenario_text;
    lock.emplace(std::move(c.lock));
  });
  json_text = world.broadcast(json_text);
  yaml_text = world.broadcast(yaml_text);
  std::string folder_text = world.broadcast(folder.string());
  folder = folder_text;
  Definition d;
  on_all_ranks(world, "preparing its folder", [&] {
    d = definition_from(Json::parse(json_text), yaml_text);
    OutputFolder output(
        folder, FolderKind::campaign);  // on every rank: a rank's journal is in its own folder
    output.keep();
  });
  return execute_mpi(d, folder, options, world);
}

CampaignOutcome resume_campaign(const std::filesystem::path& folder, const CampaignOptions& here) {
  const Definition d = read_definition(folder);
  const FolderLock lock(folder);
  // What a killed execution left half-written: its temporaries, in the folder and in runs/IDX/.
  remove_stale_temporaries(folder);
  std::error_code ignored;
  for (const auto& run : std::filesystem::directory_iterator(folder / "runs", ignored))
    remove_stale_temporaries(run.path());
  return execute(d, folder, here.threads, here.max_runs, here.quiet);
}

std::string replay_campaign_run(const std::filesystem::path& folder, std::int64_t index) {
  Definition d = read_definition(folder);
  if (index < 0 || index >= d.runs)
    throw InputError("--replay " + std::to_string(index) + ": error: the campaign has runs 0 to " +
                     std::to_string(d.runs - 1));
  d.keep = "all";
  const FolderLock lock(folder);
  const std::string line = execute_run(d, index, folder);
  const Json j = Json::parse(line);
  if (j["status"] != "ok")
    return "run " + std::to_string(index) + " failed: " + j["error"].get<std::string>() + "\n";
  return "replayed run " + std::to_string(index) + " into " +
         (folder / "runs" / std::to_string(index)).string() +
         "/: scenario.yaml (gpsatt run on it alone reproduces it) summary.json timeseries.csv\n";
}

std::string merge_campaigns(const std::vector<std::filesystem::path>& shards,
                            const std::filesystem::path& out) {
  if (shards.empty()) throw InputError("gpsatt merge: error: no shard folders given");
  Definition first = read_definition(shards.front());
  std::vector<Journal> journals;
  std::map<std::int64_t, std::size_t> owner;  // run → its shard
  for (const auto& shard : shards) {
    Definition d = read_definition(shard);
    Json a = d.to_json(), b = first.to_json();
    a.erase("shard");
    b.erase("shard");
    if (a != b || d.scenario_text != first.scenario_text)
      throw InputError(shard.string() + ": error: a shard of another campaign than " +
                       shards.front().string());
    journals.emplace_back(shard, "", d);
    for (const std::int64_t i : journals.back().runs()) {
      if (owner.contains(i))
        throw InputError(shard.string() + ": error: run " + std::to_string(i) +
                         " is in two shards");
      owner[i] = journals.size() - 1;
    }
  }
  std::string missing;
  for (std::int64_t i = 0; i < first.runs; ++i)
    if (!owner.contains(i)) missing += (missing.empty() ? "" : ", ") + std::to_string(i);
  if (!missing.empty())
    throw InputError("gpsatt merge: error: runs missing from the shards: " + missing);
  first.shard_index = 0;
  first.shard_count = 1;
  const auto refuse_if_taken = [&] {
    if (std::filesystem::exists(out / "campaign.json"))
      throw OutputError(out.string() + " holds a campaign already; choose another --out");
  };
  refuse_if_taken();
  OutputFolder output(out, FolderKind::campaign);
  const FolderLock lock(out);
  refuse_if_taken();
  // campaign.json last: a merge that fails leaves none (and removes what it wrote), so that
  // it can simply be run again.
  const std::vector<std::string> written = {"runs.jsonl",   "runs.csv",      "failures.csv",
                                            "summary.json", "campaign.yaml", "campaign.json"};
  try {
    {
      OutputFile merged(out, "runs.jsonl");
      for (const auto& [i, shard] : owner) merged.write(journals[shard].line(i).dump() + "\n");
      merged.commit();
    }
    const std::string report = write_final_files(first, Journal(out, "", first), out);
    write_file_atomically(out, "campaign.yaml", first.scenario_text);
    write_file_atomically(out, "campaign.json", first.to_json().dump(2) + "\n");
    output.keep();
    return report;
  } catch (...) {
    std::error_code ignored;
    for (const auto& f : written) std::filesystem::remove(out / f, ignored);
    throw;
  }
}

}  // namespace gpsatt
