// Monte Carlo campaigns: many runs of one scenario with its dispersed keys drawn per run, on
// all cores (std::jthread workers), in shards for a batch scheduler, or across MPI ranks.
//
// A campaign folder holds
//   campaign.json   what was asked: the scenario (path and its text's copy in campaign.yaml),
//                   the --set overrides, the master seed, the number of runs, which runs keep
//                   their files, the shard
//   runs.jsonl      the journal: one line per finished run (its index, drawn values, every
//                   metric, or its error), appended and flushed as each run ends, in any order
//   runs.csv, summary.json, failures.csv
//                   made from the journal alone, sorted by run index, once every run of the
//                   campaign is in it: so they are the same bytes whatever the thread count,
//                   the order runs finished in, the shards or ranks, or an interruption
//   timing.json     wall time, threads, host: what differs from one execution to the next
//   runs/IDX/       the files of a run that keeps them (--keep), or of a --replay
//
// Run i's random streams are keyed by (master seed, i, source) and its dispersions by (master
// seed, i, "dispersion:" + key), so its scenario.yaml (seed and run_index set) replays it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace gpsatt {

struct CampaignOptions {
  std::string scenario_path;
  std::vector<std::string> overrides;  // --set, and --seed as seed=N
  std::int64_t runs = 0;
  int threads = 0;  // 0: one per core
  std::filesystem::path out;
  std::string keep = "none";  // none | all | a list of run indices "0,5,7"
  int shard_index = 0, shard_count = 1;
  std::int64_t max_runs = -1;  // stop (as if interrupted) after this many new runs; −1: none
  bool quiet = false;
};

// What a campaign execution ended with.
struct CampaignOutcome {
  std::string report;     // the table printed
  bool complete = false;  // every run of this process's part is in the journal
  bool interrupted = false;
};

// Starts a campaign in options.out (which must not hold one). Throws InputError for bad
// input, OutputError for an unusable folder, before any run.
CampaignOutcome run_campaign(const CampaignOptions& options);
// The same spread over the ranks of an MPI world (rank 0 writes the campaign folder).
class MpiWorld;
CampaignOutcome run_campaign(const CampaignOptions& options, const MpiWorld& world);
// Completes an interrupted campaign (its own options; threads, max_runs and quiet from here).
CampaignOutcome resume_campaign(const std::filesystem::path& folder, const CampaignOptions& here);
// Runs one run of a campaign again, with all its files, into folder/runs/IDX.
std::string replay_campaign_run(const std::filesystem::path& folder, std::int64_t index);
// Merges the shards of one campaign (their journals) into `out`, with the final files.
std::string merge_campaigns(const std::vector<std::filesystem::path>& shards,
                            const std::filesystem::path& out);

// A parameter study: a grid over one or more axes, each point a campaign of the same runs
// (the same master seed, so the points share their random numbers and differ by the swept
// keys alone). An axis sets one key, or several keys together (e.g. both filters' assumed
// inertia); its values are a list or a range. From the scenario's `sweep:` section, or from
// --grid 'KEY[+KEY...]=V1,V2,...' / 'KEY=FROM:TO:COUNT' (which replaces the section).
// Writes DIR/points/NNN/ (each a campaign folder), DIR/sweep.csv (per point and metric the mean
// and its 95 % interval) and DIR/sweep_<metric>.png against the first axis; a sweep run again
// on its folder skips the finished points and completes the others.
struct SweepOptions {
  CampaignOptions campaign;
  std::vector<std::string> grid;
};
std::string run_sweep(const SweepOptions& options);

}  // namespace gpsatt
