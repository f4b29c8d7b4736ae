// gpsatt: the command line.
//
// Exit codes: 0 success; 1 the run failed (a numerical failure, reported with its simulated
// time, or a file that could not be written); 2 bad input (scenario, --set, command line, an
// output folder that cannot be made or written), nothing written.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "sim/campaign.hpp"
#include "sim/dispersion.hpp"
#include "sim/identify.hpp"
#include "sim/integrators.hpp"
#include "sim/lut.hpp"
#include "sim/mpi_world.hpp"
#include "sim/output_files.hpp"
#include "sim/paper.hpp"
#include "sim/report.hpp"
#include "sim/run.hpp"
#include "sim/scenario_loader.hpp"
#include "sim/tune.hpp"

namespace {

constexpr int kExitRunFailed = 1;
constexpr int kExitBadInput = 2;

// --seed N is --set seed=N, so it is validated like the scenario's own key.
std::vector<std::string> overrides_with_seed(std::vector<std::string> overrides,
                                             const std::string& seed) {
  if (!seed.empty()) overrides.push_back("seed=" + seed);
  return overrides;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"gpsatt: closed-loop GPS attitude determination under multipath"};
  app.set_version_flag("--version", std::string("gpsatt ") + GPSATT_VERSION);
  app.require_subcommand(1);

  std::string scenario_path;
  std::string out_dir;
  std::vector<std::string> overrides;
  std::string seed;
  bool quiet = false;

  CLI::App* run = app.add_subcommand("run", "Run one scenario and write its output folder");
  run->add_option("scenario", scenario_path, "Scenario YAML file")->required();
  run->add_option("--out", out_dir, "Output folder (default: results/<scenario name>)");
  run->add_option("--seed", seed, "Seed, overriding the scenario's");
  run->add_option("--set", overrides, "Override a key: path.to.key=value (repeatable)")
      ->allow_extra_args(false);
  run->add_flag("--quiet,-q", quiet, "Print nothing but errors");

  CLI::App* validate =
      app.add_subcommand("validate", "Check a scenario and print it resolved, writing nothing");
  validate->add_option("scenario", scenario_path, "Scenario YAML file")->required();
  validate->add_option("--set", overrides, "Override a key: path.to.key=value (repeatable)")
      ->allow_extra_args(false);
  validate->add_option("--seed", seed, "Seed, overriding the scenario's");

  std::string run_dir;
  gpsatt::IdentifyOptions identify_options;
  CLI::App* identify = app.add_subcommand(
      "identify", "Fit the multipath generator to a run's attitude error (Welch PSD, AR(1))");
  identify->add_option("run_dir", run_dir, "A run's output folder (with timeseries.csv)")
      ->required();
  identify->add_option("--column", identify_options.column,
                       "Estimate column whose error is fitted (default raw_theta_deg)");
  identify->add_option("--segment", identify_options.segment_length, "Welch segment, samples")
      ->check(CLI::Range(16, 1 << 24));
  identify
      ->add_option("--rescale", identify_options.rescale_factor,
                   "Frequency factor for the rescaled model (the paper: 14)")
      ->check(CLI::PositiveNumber);
  identify
      ->add_option("--estimator", identify_options.estimator,
                   "The fit written at the top level: ml, psd_relative or psd_log")
      ->check(CLI::IsMember({"ml", "psd_relative", "psd_log"}))
      ->capture_default_str();
  identify
      ->add_option("--stationarity-s", identify_options.stationarity_segment_s,
                   "Segment length of the stationarity check, s")
      ->check(CLI::PositiveNumber);

  CLI::App* report_command = app.add_subcommand("report", "Figures of a run (PNG, gnuplot)");
  report_command->add_option("run_dir", run_dir, "A run's output folder")->required();

  std::string protocol = "paper";
  CLI::App* tune = app.add_subcommand(
      "tune", "Tune the filters' process noise: paper, best_each or from_data protocol");
  tune->add_option("scenario", scenario_path, "Scenario YAML file")->required();
  tune->add_option("--protocol", protocol, "paper | best_each | from_data")
      ->check(CLI::IsMember({"paper", "best_each", "from_data"}));
  tune->add_option("--out", out_dir, "Output folder (default: results/<name>-tune-<protocol>)");
  tune->add_option("--set", overrides, "Override a key: path.to.key=value (repeatable)")
      ->allow_extra_args(false);
  tune->add_option("--seed", seed, "Seed, overriding the scenario's");

  CLI::App* lut = app.add_subcommand("lut", "The multipath look-up table: build, apply, study");
  lut->require_subcommand(1);
  gpsatt::LutCommandOptions lut_options;
  std::string lut_table;
  int lut_day = 0;
  std::string lut_out;
  const auto lut_common = [&](CLI::App* c) {
    c->add_option("--out", lut_out, "Output folder (default: results/<name>-lut-<command>)");
    c->add_option("--set", overrides, "Override a key: path.to.key=value (repeatable)")
        ->allow_extra_args(false);
    c->add_option("--seed", seed, "Seed, overriding the scenario's");
  };
  CLI::App* lut_build =
      lut->add_subcommand("build", "Survey at the known attitude and write the tables");
  lut_build->add_option("scenario", scenario_path, "Scenario YAML file")->required();
  lut_build->add_option("--cells", lut_options.cells_deg, "Cell sizes, deg (default lut.cell_deg)")
      ->delimiter(',');
  std::vector<std::string> lut_from;
  lut_build
      ->add_option("--from", lut_from,
                   "Recorded survey run folders (observations.csv with the attitude known)")
      ->check(CLI::ExistingDirectory);
  lut_common(lut_build);
  CLI::App* lut_apply = lut->add_subcommand("apply", "Run the apply day with a table");
  lut_apply->add_option("table", lut_table, "Look-up table file (from lut build)")
      ->required()
      ->check(CLI::ExistingFile);
  lut_apply->add_option("scenario", scenario_path, "Scenario YAML file")->required();
  lut_apply->add_option("--day", lut_day, "Day to run (default lut.apply_day)")
      ->check(CLI::Range(1, 366));
  lut_common(lut_apply);
  CLI::App* lut_study = lut->add_subcommand(
      "study", "Build, apply, grid study and error budget (the paper's LUT section)");
  lut_study->add_option("scenario", scenario_path, "Scenario YAML file")->required();
  lut_study->add_option("--cells", lut_options.cells_deg, "Cell sizes, deg (default c, 2c, 4c)")
      ->delimiter(',');
  lut_common(lut_study);

  gpsatt::CampaignOptions mc_options;
  std::string mc_resume, mc_shard;
  std::int64_t mc_replay = -1;
  CLI::App* mc = app.add_subcommand(
      "mc", "Monte Carlo campaign: N runs with the scenario's dispersions drawn per run");
  mc->add_option("scenario", scenario_path,
                 "Scenario YAML file (with --replay: the campaign folder)");
  mc->add_option("--runs", mc_options.runs, "Number of runs")->check(CLI::Range(1, 100000000));
  mc->add_option("--threads", mc_options.threads, "Worker threads (default: one per core)")
      ->check(CLI::Range(1, 1024));
  mc->add_option("--out", out_dir, "Campaign folder (default: results/<name>-mc)");
  mc->add_option("--set", overrides, "Override a key: path.to.key=value (repeatable)")
      ->allow_extra_args(false);
  mc->add_option("--seed", seed, "Master seed, overriding the scenario's");
  mc->add_option("--keep", mc_options.keep,
                 "Runs that keep their files in runs/IDX: none, all, or indices 0,5,7");
  mc->add_option("--shard", mc_shard, "Run only shard I of N (runs i with i mod N = I): I/N");
  mc->add_option("--max-runs", mc_options.max_runs,
                 "Stop after this many new runs, as if interrupted (a batch slot's limit)")
      ->check(CLI::NonNegativeNumber);
  mc->add_option("--resume", mc_resume, "Complete the interrupted campaign in this folder");
  mc->add_option("--replay", mc_replay, "Run run IDX of the campaign folder again, with its files")
      ->check(CLI::NonNegativeNumber);
  mc->add_flag("--quiet,-q", mc_options.quiet, "No progress line");

  gpsatt::SweepOptions sweep_options;
  CLI::App* sweep = app.add_subcommand(
      "sweep", "Parameter study: a grid of keys, each point a campaign of --runs runs");
  sweep->add_option("scenario", scenario_path, "Scenario YAML file")->required();
  sweep->add_option("--runs", sweep_options.campaign.runs, "Runs per point")
      ->required()
      ->check(CLI::Range(1, 100000000));
  sweep->add_option("--grid", sweep_options.grid,
                    "An axis: KEY[+KEY...]=V1,V2,... or KEY=FROM:TO:COUNT (repeatable; "
                    "replaces the scenario's sweep section)");
  sweep->add_option("--threads", sweep_options.campaign.threads, "Worker threads")
      ->check(CLI::Range(1, 1024));
  sweep->add_option("--out", out_dir, "Sweep folder (default: results/<name>-sweep)");
  sweep->add_option("--set", overrides, "Override a key: path.to.key=value (repeatable)")
      ->allow_extra_args(false);
  sweep->add_option("--seed", seed, "Master seed, overriding the scenario's");
  sweep->add_flag("--quiet,-q", sweep_options.campaign.quiet, "No progress line");

  std::vector<std::string> merge_shards;
  CLI::App* merge = app.add_subcommand("merge", "Merge the shards of a campaign into one");
  merge->add_option("shards", merge_shards, "The shards' campaign folders")->required();
  merge->add_option("--out", out_dir, "Merged campaign folder")->required();

  gpsatt::PaperOptions paper_options;
  paper_options.scenarios = GPSATT_SCENARIO_DIR;
  CLI::App* paper = app.add_subcommand(
      "paper", "Reproduce the paper: every table and figure, the paper's numbers beside ours");
  paper->add_option("--out", paper_options.out, "Output folder (default: results/paper)");
  paper->add_option("--runs", paper_options.runs,
                    "Runs per campaign and per sweep point (default 20; 200 for the full study)");
  paper->add_option("--threads", paper_options.threads, "Worker threads (default: one per core)");
  paper->add_option("--duration-s", paper_options.duration_s,
                    "Every run this long, the table surveyed for one day: a quick look (default: "
                    "the scenarios' own, 24 h)");
  paper->add_option("--seed", paper_options.seed,
                    "Every scenario's seed (the campaigns' master seed), overriding its own");
  paper->add_option("--scenarios", paper_options.scenarios,
                    "The project's scenarios folder (default: the source tree's)");
  paper->add_flag("--quiet,-q", paper_options.quiet, "Print nothing but errors and the tables");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }

  try {
    if (paper->parsed()) {
      std::cout << gpsatt::reproduce_paper(paper_options);
      return 0;
    }
    if (report_command->parsed()) {
      std::cout << gpsatt::report_run(run_dir);
      return 0;
    }
    if (identify->parsed()) {
      std::cout << gpsatt::identify_run(run_dir, identify_options);
      return 0;
    }
    if (lut->parsed()) {
      lut_options.scenario_path = scenario_path;
      lut_options.overrides = overrides_with_seed(overrides, seed);
      lut_options.out_dir = lut_out;
      for (const auto& f : lut_from) lut_options.from_runs.emplace_back(f);
      if (lut_build->parsed()) std::cout << gpsatt::lut_build(lut_options);
      if (lut_apply->parsed()) std::cout << gpsatt::lut_apply(lut_options, lut_table, lut_day);
      if (lut_study->parsed()) std::cout << gpsatt::lut_study(lut_options);
      return 0;
    }
    // Under an MPI launcher only a new campaign is spread over the ranks; anything else run
    // by every rank at once would do its work P times into one folder.
    if (sweep->parsed() || merge->parsed() ||
        (mc->parsed() && (mc_replay >= 0 || !mc_resume.empty()))) {
      const gpsatt::MpiWorld world;
      if (world.size() > 1)
        throw gpsatt::InputError(
            "gpsatt: error: under mpirun only `gpsatt mc SCENARIO --runs N` is spread over the "
            "ranks; run sweep, merge, --resume and --replay as one process");
    }
    if (sweep->parsed()) {
      sweep_options.campaign.scenario_path = scenario_path;
      sweep_options.campaign.overrides = overrides_with_seed(overrides, seed);
      sweep_options.campaign.out = out_dir;
      std::cout << gpsatt::run_sweep(sweep_options);
      return 0;
    }
    if (merge->parsed()) {
      std::vector<std::filesystem::path> folders(merge_shards.begin(), merge_shards.end());
      std::cout << gpsatt::merge_campaigns(folders, out_dir);
      return 0;
    }
    if (mc->parsed()) {
      gpsatt::CampaignOutcome outcome;
      if (mc_replay >= 0) {
        if (scenario_path.empty())
          throw gpsatt::InputError("--replay: error: give the campaign folder");
        std::cout << gpsatt::replay_campaign_run(scenario_path, mc_replay);
        return 0;
      }
      if (!mc_resume.empty()) {
        outcome = gpsatt::resume_campaign(mc_resume, mc_options);
      } else {
        if (scenario_path.empty()) throw gpsatt::InputError("gpsatt mc: error: give a scenario");
        if (mc_options.runs < 1) throw gpsatt::InputError("gpsatt mc: error: --runs N is required");
        if (!mc_shard.empty()) {
          const auto slash = mc_shard.find('/');
          try {
            if (slash == std::string::npos) throw std::invalid_argument("no /");
            mc_options.shard_index = std::stoi(mc_shard.substr(0, slash));
            mc_options.shard_count = std::stoi(mc_shard.substr(slash + 1));
          } catch (const std::exception&) {
            throw gpsatt::InputError("--shard '" + mc_shard + "': error: expected I/N, e.g. 0/4");
          }
        }
        mc_options.scenario_path = scenario_path;
        mc_options.overrides = overrides_with_seed(overrides, seed);
        mc_options.out = out_dir;
        const gpsatt::MpiWorld world;
        outcome = gpsatt::run_campaign(mc_options, world);
        if (world.rank() != 0) return outcome.interrupted ? 130 : 0;
      }
      (outcome.complete ? std::cout : std::cerr) << outcome.report;
      return outcome.interrupted ? 130 : 0;
    }
    if (validate->parsed()) {
      // A campaign's scenario is valid if it is at every dispersion's nominal value: printed
      // there, with the distributions listed.
      const std::string text = gpsatt::read_scenario_file_text(scenario_path);
      const auto with_seed = overrides_with_seed(overrides, seed);
      const auto dispersions = gpsatt::scenario_dispersions(text, scenario_path, with_seed);
      const gpsatt::LoadedScenario loaded = gpsatt::load_scenario_with_values(
          text, scenario_path, with_seed, gpsatt::nominal_values(dispersions));
      std::cout << gpsatt::resolved_scenario_text(loaded.resolved);
      for (const auto& d : dispersions)
        std::cout << "# dispersed (shown at its nominal value): " << d.path << ": " << d.describe()
                  << "\n";
      std::cerr << scenario_path << ": valid\n";
      return 0;
    }
    const gpsatt::LoadedScenario loaded =
        gpsatt::load_scenario_file(scenario_path, overrides_with_seed(overrides, seed));
    if (tune->parsed()) {
      const auto p = protocol == "paper"       ? gpsatt::TuningProtocol::paper
                     : protocol == "best_each" ? gpsatt::TuningProtocol::best_each
                                               : gpsatt::TuningProtocol::from_data;
      const std::filesystem::path folder =
          out_dir.empty()
              ? std::filesystem::path("results") / (loaded.scenario.name + "-tune-" + protocol)
              : std::filesystem::path(out_dir);
      std::cout << gpsatt::tune_scenario(loaded, p, folder);
      return 0;
    }
    const std::filesystem::path folder = out_dir.empty()
                                             ? gpsatt::default_output_folder(loaded.scenario)
                                             : std::filesystem::path(out_dir);
    const gpsatt::RunReport report = gpsatt::run_scenario(loaded, folder);
    if (!quiet) std::cout << gpsatt::format_run_table(report);
    return 0;
  } catch (const gpsatt::InputError& e) {
    std::cerr << e.what() << '\n';
    return kExitBadInput;
  } catch (const gpsatt::NumericalError& e) {
    std::fprintf(stderr, "gpsatt: run failed at t = %.9g s: %s\n", e.time_s(), e.what());
    return kExitRunFailed;
  } catch (const gpsatt::OutputError& e) {
    std::cerr << "gpsatt: error: " << e.what() << '\n';
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "gpsatt: run failed: " << e.what() << '\n';
    return kExitRunFailed;
  }
}
