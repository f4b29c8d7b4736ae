#include "sim/studies/paper.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <sstream>
#include <thread>
#include <vector>

#include "sim/campaign/campaign.hpp"
#include "sim/campaign/work_pool.hpp"
#include "sim/engine/run.hpp"
#include "sim/io/csv_table.hpp"
#include "sim/io/interrupt.hpp"
#include "sim/io/output_files.hpp"
#include "sim/io/yaml_reader.hpp"
#include "sim/scenario/scenario_loader.hpp"
#include "sim/studies/identify.hpp"
#include "sim/studies/lut.hpp"
#include "sim/studies/paper_entry.hpp"
#include "sim/studies/paper_output.hpp"
#include "sim/studies/paper_tables.hpp"
#include "sim/studies/report.hpp"

namespace gpsatt {
namespace {

using namespace paper;

// Written first: it says a folder holds a reproduction (finished or not), which a rerun replaces.
constexpr const char* kMarker = ".gpsatt-paper";

// ---- The studies ---------------------------------------------------------------------------

struct Study {
  std::string name;
  std::function<void()> run;
  double wall_s = 0.0;
};

// Runs the studies on `threads` workers (each study is one thread; campaigns are run apart).
void run_studies(std::vector<Study>& studies, int threads, bool quiet) {
  std::mutex mutex;  // guards the progress lines
  run_jobs(studies.size(), threads, [&](std::size_t k) {
    const auto start = std::chrono::steady_clock::now();
    studies[k].run();
    studies[k].wall_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!quiet) {
      const std::lock_guard lock(mutex);
      std::fprintf(stderr, "paper: %s done (%.1f s)\n", studies[k].name.c_str(), studies[k].wall_s);
    }
  });
}

void single_run(const std::filesystem::path& scenario, const std::vector<std::string>& overrides,
                const std::filesystem::path& folder, bool identify) {
  const LoadedScenario loaded = load_scenario_file(scenario.string(), overrides);
  run_scenario(loaded, folder);
  if (identify) identify_run(folder, IdentifyOptions{});
  report_run(folder);
}

// The SNR scenarios' overrides with the reflector model in place of the regions.
std::vector<std::string> with_reflector_model(std::vector<std::string> overrides) {
  overrides.push_back("receiver.software.snr.method=reflector_model");
  return overrides;
}

// Removes a reproduction's studies and files from `out` (its marker stays).
void remove_reproduction(const std::filesystem::path& out) {
  std::error_code ec;
  for (const char* d :
       {"ground", "leo", "lut", "kinematic_run", "kinematic", "dynamical", "snr_single",
        "snr_facility", "snr_facility_reflector", "snr_single_reflector_model", "inertia"})
    std::filesystem::remove_all(out / d, ec);
  for (const char* f : {"report.md", "paper.json", "timing.json"})
    std::filesystem::remove(out / f, ec);
}

// A folder for the reproduction: new, empty, or an earlier reproduction (then emptied of it).
// Whether this command made it.
bool prepare_folder(const std::filesystem::path& out) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(out, ec) && !fs::is_empty(out, ec)) {
    check_folder_kind(out, FolderKind::paper);
    if (!fs::exists(out / kMarker))
      throw InputError("gpsatt paper: error: " + out.string() +
                       " holds other files and no earlier reproduction (no " + kMarker +
                       "); choose another --out");
    remove_reproduction(out);
  }
  OutputFolder folder(out);  // made and checked writable, before any work
  write_file_atomically(out, kMarker, "gpsatt paper\n");
  folder.keep();
  return folder.created();
}

std::string reproduce_into(const PaperOptions& o);

}  // namespace

std::string reproduce_paper(const PaperOptions& o) {
  namespace fs = std::filesystem;
  if (o.runs < 2) throw InputError("gpsatt paper: error: --runs must be at least 2");
  // The identification needs two Welch segments of 4096 samples at 1 s, and a margin.
  if (!std::isfinite(o.duration_s) || (o.duration_s != 0.0 && o.duration_s < 10800.0))
    throw InputError(
        "gpsatt paper: error: --duration-s must be at least 10800 (3 h: the "
        "generator's identification needs two Welch segments), or 0 for 24 h");
  if (!o.seed.empty() &&
      (o.seed.size() > 19 || o.seed.find_first_not_of("0123456789") != std::string::npos))
    throw InputError("gpsatt paper: error: --seed must be a whole number, got '" + o.seed + "'");
  for (const char* f : {"ground_facility.yaml", "leo_filters.yaml", "lut_ground.yaml",
                        "paper_kinematic.yaml", "paper_dynamical.yaml", "snr_single_reflector.yaml",
                        "snr_facility.yaml", "inertia_mismatch.yaml"}) {
    if (!fs::exists(o.scenarios / f))
      throw InputError("gpsatt paper: error: " + (o.scenarios / f).string() +
                       " is missing: give the project's scenarios folder with --scenarios");
  }
  const bool created = prepare_folder(o.out);
  try {
    return reproduce_into(o);
  } catch (const Interrupted&) {
    // What it had not finished is removed: the studies, and the folder if it made it.
    std::error_code ignored;
    if (created) {
      std::filesystem::remove_all(o.out, ignored);
    } else {
      remove_reproduction(o.out);
    }
    throw;
  }
}

namespace {

std::string reproduce_into(const PaperOptions& o) {
  namespace fs = std::filesystem;
  const auto start = std::chrono::steady_clock::now();
  const int threads = o.threads > 0
                          ? o.threads
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::string> overrides;
  if (o.duration_s > 0) overrides.push_back("duration_s=" + format_double(o.duration_s));
  if (!o.seed.empty()) overrides.push_back("seed=" + o.seed);
  const fs::path& sc = o.scenarios;
  const fs::path& out = o.out;

  // The single runs and the table study, side by side.
  std::vector<Study> studies = {
      {"lut study (lut_ground.yaml)",
       [&] {
         LutCommandOptions l;
         l.scenario_path = (sc / "lut_ground.yaml").string();
         if (o.duration_s > 0) {
           l.overrides = {"lut.survey_days=1"};
           l.apply_duration_s = o.duration_s;
         }
         if (!o.seed.empty()) l.overrides.push_back("seed=" + o.seed);
         l.out_dir = out / "lut";
         lut_study(l);
         report_run(out / "lut");
       }},
      {"ground facility",
       [&] { single_run(sc / "ground_facility.yaml", overrides, out / "ground", false); }},
      {"LEO closed loop with the filters",
       [&] { single_run(sc / "leo_filters.yaml", overrides, out / "leo", true); }},
      {"SNR, facility",
       [&] { single_run(sc / "snr_facility.yaml", overrides, out / "snr_facility", false); }},
      {"SNR, one reflector",
       [&] { single_run(sc / "snr_single_reflector.yaml", overrides, out / "snr_single", false); }},
      {"SNR, facility, reflector model",
       [&] {
         single_run(sc / "snr_facility.yaml", with_reflector_model(overrides),
                    out / "snr_facility_reflector", false);
       }},
      {"SNR, one reflector, reflector model",
       [&] {
         single_run(sc / "snr_single_reflector.yaml", with_reflector_model(overrides),
                    out / "snr_single_reflector_model", false);
       }},
      {"kinematic filters, one run",
       [&] { single_run(sc / "paper_kinematic.yaml", overrides, out / "kinematic_run", false); }},
  };
  run_studies(studies, threads, o.quiet);

  // The campaigns and the sweep, each on all the threads.
  auto campaign = [&](const std::string& file, const fs::path& folder) {
    CampaignOptions c;
    c.scenario_path = (sc / file).string();
    c.overrides = overrides;
    c.runs = o.runs;
    c.threads = threads;
    c.out = folder;
    c.quiet = true;
    return c;
  };
  // A campaign's own failure message names `gpsatt mc --resume`; here the remedy is a rerun.
  auto run_one = [](const CampaignOptions& c, const char* what) {
    try {
      if (!run_campaign(c).complete) {
        stop_if_interrupted();
        throw std::runtime_error(std::string("the ") + what + " did not complete");
      }
    } catch (const InputError&) {
      throw;
    } catch (const OutputError&) {
      throw;
    } catch (const std::runtime_error& e) {
      std::string m = e.what();
      if (const auto cut = m.find("(disk full?)"); cut != std::string::npos)
        m = m.substr(0, cut) + "(disk full?): make room, then run gpsatt paper again";
      throw std::runtime_error(m);
    }
  };
  std::vector<Study> campaigns = {
      {"kinematic campaign",
       [&] { run_one(campaign("paper_kinematic.yaml", out / "kinematic"), "kinematic campaign"); }},
      {"dynamical campaign",
       [&] { run_one(campaign("paper_dynamical.yaml", out / "dynamical"), "dynamical campaign"); }},
      {"inertia-mismatch sweep",
       [&] {
         SweepOptions s;
         s.campaign = campaign("inertia_mismatch.yaml", out / "inertia");
         run_sweep(s);
         stop_if_interrupted();  // a sweep stopped by a signal returns, its points resumable
       }},
  };
  run_studies(campaigns, 1, o.quiet);

  const std::string span =
      o.duration_s > 0 ? format_double(o.duration_s / 3600.0) + " h" : std::string("24 h");
  const std::string seed = o.seed.empty() ? "1" : o.seed;
  const std::vector<Table> tables = {phase_table(out, span, seed),
                                     lut_table(out, span, seed),
                                     filter_table(out, false, o.runs, span, seed),
                                     filter_table(out, true, o.runs, span, seed),
                                     snr_table(out, span, seed),
                                     inertia_table(out, o.runs)};
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  write_file_atomically(out, "report.md", markdown(tables, o, wall));
  nlohmann::ordered_json timing;
  timing["wall_s"] = wall;
  timing["threads"] = threads;
  for (const auto* list : {&studies, &campaigns})
    for (const Study& s : *list) timing["studies"][s.name] = s.wall_s;
  write_file_atomically(out, "timing.json", timing.dump(2) + "\n");
  write_file_atomically(out, "paper.json", json_tables(tables, o).dump(2) + "\n");
  return "The paper reproduced (gpsatt paper --runs " + std::to_string(o.runs) + ")\n" +
         text_tables(tables) + "\nwrote " + out.string() +
         "/: report.md paper.json timing.json and a folder per study; " + fixed(wall, 0) +
         " s wall time\n";
}

}  // namespace

}  // namespace gpsatt
