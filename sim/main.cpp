// gpsatt: the command line. One small function per command: each declares its options and
// returns what runs it; main() parses, runs the command given, and maps errors to exit codes.
//
// Exit codes: 0 success; 1 the run failed (a numerical failure, reported with its simulated
// time, or a file that could not be written); 2 bad input (scenario, --set, command line, an
// output folder that cannot be made or written, or that holds another kind of result), nothing
// written; 130 interrupted (SIGINT, SIGTERM, SIGHUP), what was not finished removed.
#include <CLI/CLI.hpp>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "estimators/identification.hpp"
#include "sim/campaign/campaign.hpp"
#include "sim/campaign/mpi_world.hpp"
#include "sim/engine/integrators.hpp"
#include "sim/engine/run.hpp"
#include "sim/io/interrupt.hpp"
#include "sim/io/output_files.hpp"
#include "sim/io/yaml_reader.hpp"
#include "sim/scenario/dispersion.hpp"
#include "sim/scenario/keys.hpp"
#include "sim/scenario/scenario_loader.hpp"
#include "sim/studies/identify.hpp"
#include "sim/studies/lut.hpp"
#include "sim/studies/paper.hpp"
#include "sim/studies/report.hpp"
#include "sim/studies/tune.hpp"

namespace {

constexpr int kExitRunFailed = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitInterrupted = 130;

// A number within `bounds`, as the scenario's keys are checked (CLI11's own PositiveNumber and
// NonNegativeNumber state their range with the largest double written out in 300 digits).
CLI::Validator number_in(gpsatt::Bounds bounds) {
  const std::string range = bounds.describe();
  return CLI::Validator(
      [bounds, range](std::string& text) -> std::string {
        double v = 0.0;
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        const bool number = ec == std::errc() && end == text.data() + text.size();
        if (number && std::isfinite(v) && bounds.contains(v)) return "";
        return "must be a number " + range + ", got " + text;
      },
      "NUMBER " + range);
}

// A command: its subcommand, and what runs it once parsed (its exit code).
struct Command {
  CLI::App* app;
  std::function<int()> run;
};

// The options most commands share: the scenario, an output folder, --set and --seed.
struct ScenarioOptions {
  std::string scenario;
  std::string out;
  std::vector<std::string> overrides;
  std::string seed;

  // --seed N is --set seed=N, so it is validated like the scenario's own key.
  std::vector<std::string> overrides_with_seed() const {
    std::vector<std::string> all = overrides;
    if (!seed.empty()) all.push_back("seed=" + seed);
    return all;
  }
};

void add_set_and_seed(CLI::App* c, ScenarioOptions& o, const char* seed_help) {
  c->add_option("--set", o.overrides, "Override a key: path.to.key=value (repeatable)")
      ->allow_extra_args(false);
  c->add_option("--seed", o.seed, seed_help);
}

// --out, for every command that has it: an empty name is refused (it would be the current
// folder), as bad input before any work.
template <class Folder>
CLI::Option* add_out(CLI::App* c, Folder& out, const std::string& help) {
  const auto named = [](const std::string& value) -> std::string {
    if (!value.empty()) return "";
    return "an empty folder name: give a folder, or leave --out out for the default";
  };
  return c->add_option("--out", out, help)->check(CLI::Validator(named, ""));
}

// Under an MPI launcher only a new campaign is spread over the ranks; anything else run by
// every rank at once would do its work P times into one folder.
void refuse_under_mpi() {
  const gpsatt::MpiWorld world;
  if (world.size() > 1)
    throw gpsatt::InputError(
        "gpsatt: error: under mpirun only `gpsatt mc SCENARIO --runs N` is spread over the "
        "ranks; run sweep, merge, --resume and --replay as one process");
}

Command add_run(CLI::App& app) {
  auto o = std::make_shared<ScenarioOptions>();
  auto quiet = std::make_shared<bool>(false);
  CLI::App* c = app.add_subcommand("run", "Run one scenario and write its output folder");
  c->add_option("scenario", o->scenario, "Scenario YAML file")->required();
  add_out(c, o->out, "Output folder (default: results/<scenario name>)");
  c->add_option("--seed", o->seed, "Seed, overriding the scenario's");
  c->add_option("--set", o->overrides, "Override a key: path.to.key=value (repeatable)")
      ->allow_extra_args(false);
  c->add_flag("--quiet,-q", *quiet, "Print nothing but errors");
  return {c, [o, quiet] {
            const gpsatt::LoadedScenario loaded =
                gpsatt::load_scenario_file(o->scenario, o->overrides_with_seed());
            const std::filesystem::path folder =
                o->out.empty() ? gpsatt::default_output_folder(loaded.scenario)
                               : std::filesystem::path(o->out);
            const gpsatt::RunReport report = gpsatt::run_scenario(loaded, folder);
            if (!*quiet) std::cout << gpsatt::format_run_table(report);
            return 0;
          }};
}

Command add_validate(CLI::App& app) {
  auto o = std::make_shared<ScenarioOptions>();
  CLI::App* c =
      app.add_subcommand("validate", "Check a scenario and print it resolved, writing nothing");
  c->add_option("scenario", o->scenario, "Scenario YAML file")->required();
  add_set_and_seed(c, *o, "Seed, overriding the scenario's");
  return {c, [o] {
            // A campaign's scenario is valid if it is at every dispersion's nominal value:
            // printed there, with the distributions listed.
            const std::string text = gpsatt::read_scenario_file_text(o->scenario);
            const auto with_seed = o->overrides_with_seed();
            const auto dispersions = gpsatt::scenario_dispersions(text, o->scenario, with_seed);
            const gpsatt::LoadedScenario loaded = gpsatt::load_scenario_with_values(
                text, o->scenario, with_seed, gpsatt::nominal_values(dispersions));
            std::cout << gpsatt::resolved_scenario_text(loaded.resolved);
            for (const auto& d : dispersions)
              std::cout << "# dispersed (shown at its nominal value): " << d.path << ": "
                        << d.describe() << "\n";
            std::cerr << o->scenario << ": valid\n";
            return 0;
          }};
}

Command add_keys(CLI::App& app) {
  CLI::App* c = app.add_subcommand(
      "keys", "Print every scenario key (unit, default, range, meaning) as Markdown tables");
  return {c, [] {
            std::cout << gpsatt::scenario_reference_markdown();
            return 0;
          }};
}

Command add_identify(CLI::App& app) {
  auto dir = std::make_shared<std::string>();
  auto o = std::make_shared<gpsatt::IdentifyOptions>();
  CLI::App* c = app.add_subcommand(
      "identify", "Fit the multipath generator to a run's attitude error (Welch PSD, AR(1))");
  c->add_option("run_dir", *dir, "A run's output folder (with timeseries.csv)")->required();
  c->add_option("--column", o->column,
                "Estimate column whose error is fitted (default raw_theta_deg)");
  c->add_option("--segment", o->segment_length, "Welch segment, samples")
      ->check(CLI::Range(16, 1 << 24));
  c->add_option("--rescale", o->rescale_factor,
                "Frequency factor for the rescaled model (the paper: 14)")
      ->check(number_in(gpsatt::Bounds::positive()));
  c->add_option("--estimator", o->estimator,
                "The fit written at the top level: ml, psd_relative or psd_log")
      ->check(CLI::IsMember(gpsatt::names_of(gpsatt::kGeneratorEstimatorNames)))
      ->capture_default_str();
  c->add_option("--stationarity-s", o->stationarity_segment_s,
                "Segment length of the stationarity check, s")
      ->check(number_in(gpsatt::Bounds::positive()));
  return {c, [dir, o] {
            std::cout << gpsatt::identify_run(*dir, *o);
            return 0;
          }};
}

Command add_report(CLI::App& app) {
  auto dir = std::make_shared<std::string>();
  CLI::App* c = app.add_subcommand("report", "Figures of a run (PNG, gnuplot)");
  c->add_option("run_dir", *dir, "A run's output folder")->required();
  return {c, [dir] {
            std::cout << gpsatt::report_run(*dir, gpsatt::process_noise_sweep);
            return 0;
          }};
}

Command add_tune(CLI::App& app) {
  auto o = std::make_shared<ScenarioOptions>();
  auto protocol = std::make_shared<std::string>("paper");
  CLI::App* c = app.add_subcommand(
      "tune", "Tune the filters' process noise: paper, best_each or from_data protocol");
  c->add_option("scenario", o->scenario, "Scenario YAML file")->required();
  c->add_option("--protocol", *protocol, "paper | best_each | from_data")
      ->check(CLI::IsMember({"paper", "best_each", "from_data"}));
  add_out(c, o->out, "Output folder (default: results/<name>-tune-<protocol>)");
  add_set_and_seed(c, *o, "Seed, overriding the scenario's");
  return {c, [o, protocol] {
            const gpsatt::LoadedScenario loaded =
                gpsatt::load_scenario_file(o->scenario, o->overrides_with_seed());
            const auto p = *protocol == "paper"       ? gpsatt::TuningProtocol::paper
                           : *protocol == "best_each" ? gpsatt::TuningProtocol::best_each
                                                      : gpsatt::TuningProtocol::from_data;
            const std::filesystem::path folder =
                o->out.empty() ? std::filesystem::path("results") /
                                     (loaded.scenario.name + "-tune-" + *protocol)
                               : std::filesystem::path(o->out);
            gpsatt::check_folder_kind(folder, gpsatt::FolderKind::tune);  // before any run
            std::cout << gpsatt::tune_scenario(loaded, p, folder);
            return 0;
          }};
}

Command add_lut(CLI::App& app) {
  struct Options {
    ScenarioOptions scenario;
    gpsatt::LutCommandOptions lut;
    std::string table;
    int day = 0;
    std::vector<std::string> from;
  };
  auto o = std::make_shared<Options>();
  CLI::App* c = app.add_subcommand("lut", "The multipath look-up table: build, apply, study");
  c->require_subcommand(1);
  const auto common = [&](CLI::App* s) {
    add_out(s, o->scenario.out, "Output folder (default: results/<name>-lut-<command>)");
    add_set_and_seed(s, o->scenario, "Seed, overriding the scenario's");
  };
  CLI::App* build = c->add_subcommand("build", "Survey at the known attitude and write the tables");
  build->add_option("scenario", o->scenario.scenario, "Scenario YAML file")->required();
  build->add_option("--cells", o->lut.cells_deg, "Cell sizes, deg (default lut.cell_deg)")
      ->delimiter(',');
  build
      ->add_option("--from", o->from,
                   "Recorded survey run folders (observations.csv with the attitude known)")
      ->check(CLI::ExistingDirectory);
  common(build);
  CLI::App* apply = c->add_subcommand("apply", "Run the apply day with a table");
  apply->add_option("table", o->table, "Look-up table file (from lut build)")
      ->required()
      ->check(CLI::ExistingFile);
  apply->add_option("scenario", o->scenario.scenario, "Scenario YAML file")->required();
  apply->add_option("--day", o->day, "Day to run (default lut.apply_day)")
      ->check(CLI::Range(1, 366));
  common(apply);
  CLI::App* study = c->add_subcommand(
      "study", "Build, apply, grid study and error budget (the paper's LUT section)");
  study->add_option("scenario", o->scenario.scenario, "Scenario YAML file")->required();
  study->add_option("--cells", o->lut.cells_deg, "Cell sizes, deg (default c, 2c, 4c)")
      ->delimiter(',');
  common(study);
  return {c, [o, build, apply, study] {
            gpsatt::LutCommandOptions& l = o->lut;
            l.scenario_path = o->scenario.scenario;
            l.overrides = o->scenario.overrides_with_seed();
            l.out_dir = o->scenario.out;
            for (const auto& f : o->from) l.from_runs.emplace_back(f);
            if (build->parsed()) std::cout << gpsatt::lut_build(l);
            if (apply->parsed()) std::cout << gpsatt::lut_apply(l, o->table, o->day);
            if (study->parsed()) std::cout << gpsatt::lut_study(l);
            return 0;
          }};
}

// --shard I/N.
void read_shard(const std::string& text, gpsatt::CampaignOptions& c) {
  const auto slash = text.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no /");
    c.shard_index = std::stoi(text.substr(0, slash));
    c.shard_count = std::stoi(text.substr(slash + 1));
  } catch (const std::exception&) {
    throw gpsatt::InputError("--shard '" + text + "': error: expected I/N, e.g. 0/4");
  }
}

Command add_mc(CLI::App& app) {
  struct Options {
    ScenarioOptions scenario;
    gpsatt::CampaignOptions campaign;
    std::string resume, shard;
    std::int64_t replay = -1;
  };
  auto o = std::make_shared<Options>();
  CLI::App* c = app.add_subcommand(
      "mc", "Monte Carlo campaign: N runs with the scenario's dispersions drawn per run");
  c->add_option("scenario", o->scenario.scenario,
                "Scenario YAML file (with --replay: the campaign folder)");
  c->add_option("--runs", o->campaign.runs, "Number of runs")->check(CLI::Range(1, 100000000));
  c->add_option("--threads", o->campaign.threads, "Worker threads (default: one per core)")
      ->check(CLI::Range(1, 1024));
  add_out(c, o->scenario.out, "Campaign folder (default: results/<name>-mc)");
  add_set_and_seed(c, o->scenario, "Master seed, overriding the scenario's");
  c->add_option("--keep", o->campaign.keep,
                "Runs that keep their files in runs/IDX: none, all, or indices 0,5,7");
  c->add_option("--shard", o->shard, "Run only shard I of N (runs i with i mod N = I): I/N");
  c->add_option("--max-runs", o->campaign.max_runs,
                "Stop after this many new runs, as if interrupted (a batch slot's limit)")
      ->check(number_in(gpsatt::Bounds::non_negative()));
  c->add_option("--resume", o->resume, "Complete the interrupted campaign in this folder");
  c->add_option("--replay", o->replay, "Run run IDX of the campaign folder again, with its files")
      ->check(number_in(gpsatt::Bounds::non_negative()));
  c->add_flag("--quiet,-q", o->campaign.quiet, "No progress line");
  return {c, [o] {
            if (o->replay >= 0 || !o->resume.empty()) refuse_under_mpi();
            if (o->replay >= 0) {
              if (o->scenario.scenario.empty())
                throw gpsatt::InputError("--replay: error: give the campaign folder");
              std::cout << gpsatt::replay_campaign_run(o->scenario.scenario, o->replay);
              return 0;
            }
            gpsatt::CampaignOutcome outcome;
            if (!o->resume.empty()) {
              outcome = gpsatt::resume_campaign(o->resume, o->campaign);
            } else {
              if (o->scenario.scenario.empty())
                throw gpsatt::InputError("gpsatt mc: error: give a scenario");
              if (o->campaign.runs < 1)
                throw gpsatt::InputError("gpsatt mc: error: --runs N is required");
              if (!o->shard.empty()) read_shard(o->shard, o->campaign);
              o->campaign.scenario_path = o->scenario.scenario;
              o->campaign.overrides = o->scenario.overrides_with_seed();
              o->campaign.out = o->scenario.out;
              const gpsatt::MpiWorld world;
              outcome = gpsatt::run_campaign(o->campaign, world);
              if (world.rank() != 0) return outcome.interrupted ? kExitInterrupted : 0;
            }
            (outcome.complete ? std::cout : std::cerr) << outcome.report;
            return outcome.interrupted ? kExitInterrupted : 0;
          }};
}

Command add_sweep(CLI::App& app) {
  struct Options {
    ScenarioOptions scenario;
    gpsatt::SweepOptions sweep;
  };
  auto o = std::make_shared<Options>();
  CLI::App* c = app.add_subcommand(
      "sweep", "Parameter study: a grid of keys, each point a campaign of --runs runs");
  c->add_option("scenario", o->scenario.scenario, "Scenario YAML file")->required();
  c->add_option("--runs", o->sweep.campaign.runs, "Runs per point")
      ->required()
      ->check(CLI::Range(1, 100000000));
  c->add_option("--grid", o->sweep.grid,
                "An axis: KEY[+KEY...]=V1,V2,... or KEY=FROM:TO:COUNT (repeatable; "
                "replaces the scenario's sweep section)");
  c->add_option("--threads", o->sweep.campaign.threads, "Worker threads")
      ->check(CLI::Range(1, 1024));
  add_out(c, o->scenario.out, "Sweep folder (default: results/<name>-sweep)");
  add_set_and_seed(c, o->scenario, "Master seed, overriding the scenario's");
  c->add_flag("--quiet,-q", o->sweep.campaign.quiet, "No progress line");
  return {c, [o] {
            refuse_under_mpi();
            o->sweep.campaign.scenario_path = o->scenario.scenario;
            o->sweep.campaign.overrides = o->scenario.overrides_with_seed();
            o->sweep.campaign.out = o->scenario.out;
            std::cout << gpsatt::run_sweep(o->sweep);
            return gpsatt::interrupted() ? kExitInterrupted : 0;
          }};
}

Command add_merge(CLI::App& app) {
  auto shards = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  CLI::App* c = app.add_subcommand("merge", "Merge the shards of a campaign into one");
  c->add_option("shards", *shards, "The shards' campaign folders")->required();
  add_out(c, *out, "Merged campaign folder")->required();
  return {c, [shards, out] {
            refuse_under_mpi();
            const std::vector<std::filesystem::path> folders(shards->begin(), shards->end());
            std::cout << gpsatt::merge_campaigns(folders, *out);
            return 0;
          }};
}

Command add_paper(CLI::App& app) {
  auto o = std::make_shared<gpsatt::PaperOptions>();
  o->scenarios = GPSATT_SCENARIO_DIR;
  CLI::App* c = app.add_subcommand(
      "paper", "Reproduce the paper: every table and figure, the paper's numbers beside ours");
  add_out(c, o->out, "Output folder (default: results/paper)");
  c->add_option("--runs", o->runs,
                "Runs per campaign and per sweep point (default 20; 200 for the full study)");
  c->add_option("--threads", o->threads, "Worker threads (default: one per core)");
  c->add_option("--duration-s", o->duration_s,
                "Every run this long, the table surveyed for one day: a quick look (default: "
                "the scenarios' own, 24 h)");
  c->add_option("--seed", o->seed,
                "Every scenario's seed (the campaigns' master seed), overriding its own");
  c->add_option("--scenarios", o->scenarios,
                "The project's scenarios folder (default: the source tree's)");
  c->add_flag("--quiet,-q", o->quiet, "Print nothing but errors and the tables");
  return {c, [o] {
            std::cout << gpsatt::reproduce_paper(*o);
            return 0;
          }};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"gpsatt: closed-loop GPS attitude determination under multipath"};
  app.set_version_flag("--version", std::string("gpsatt ") + GPSATT_VERSION);
  app.require_subcommand(1);
  const std::vector<Command> commands = {add_run(app),      add_validate(app), add_keys(app),
                                         add_identify(app), add_report(app),   add_tune(app),
                                         add_lut(app),      add_mc(app),       add_sweep(app),
                                         add_merge(app),    add_paper(app)};

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }

  try {
    const gpsatt::InterruptGuard signals;
    for (const Command& c : commands)
      if (c.app->parsed()) return c.run();
    return kExitBadInput;  // not reached: one subcommand is required
  } catch (const gpsatt::Interrupted& e) {
    std::cerr << "gpsatt: " << e.what() << "; what it had not finished is removed\n";
    return kExitInterrupted;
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
