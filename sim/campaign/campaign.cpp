#include "sim/campaign/campaign.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <exception>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "sim/campaign/mpi_world.hpp"
#include "sim/engine/integrators.hpp"
#include "sim/engine/run.hpp"
#include "sim/io/output_files.hpp"
#include "sim/io/statistics.hpp"
#include "sim/scenario/dispersion.hpp"
#include "sim/scenario/scenario_loader.hpp"
#include "sim/io/gnuplot.hpp"

namespace gpsatt {
namespace {

using Json = nlohmann::ordered_json;
constexpr const char* kCampaignSchema = "gpsatt.campaign.v1";

// Ctrl-C: the one piece of process-wide state, because a signal handler can reach nothing
// else. It only asks the workers to start no new run; each finished run is already in the
// journal.
std::atomic<bool> g_interrupted{false};
static_assert(std::atomic<bool>::is_always_lock_free);
extern "C" void on_interrupt(int) { g_interrupted.store(true); }

class InterruptGuard {
 public:
  InterruptGuard() {
    g_interrupted.store(false);
    previous_ = std::signal(SIGINT, on_interrupt);
    previous_term_ = std::signal(SIGTERM, on_interrupt);
  }
  ~InterruptGuard() {
    std::signal(SIGINT, previous_);
    std::signal(SIGTERM, previous_term_);
  }
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

 private:
  void (*previous_)(int) = SIG_DFL;
  void (*previous_term_)(int) = SIG_DFL;
};

std::string read_text(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError(path.string() + ": error: cannot open");
  std::stringstream buffer;
  buffer << file.rdbuf();
  return buffer.str();
}

// What defines a campaign: the same for all its shards (but "shard") and for a resume.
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

void check_keep(const std::string& keep) {
  if (keep == "all" || keep == "none") return;
  std::stringstream list(keep);
  for (std::string item; std::getline(list, item, ',');) {
    std::int64_t k = 0;
    const auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), k);
    if (item.empty() || ec != std::errc() || end != item.data() + item.size() || k < 0)
      throw InputError("--keep '" + keep + "': error: expected all, none or run indices '0,5,7'");
  }
}

// Reads and checks the scenario and its dispersions, and validates the scenario at every
// dispersion's nominal value (and at each of a choice's values), before any run.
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
  return d;
}

// A definition from its campaign.json and the scenario text (campaign.yaml).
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
  return d;
}

Definition read_definition(const std::filesystem::path& folder) {
  const std::filesystem::path file = folder / "campaign.json";
  if (!std::filesystem::exists(file))
    throw InputError(folder.string() + ": error: not a campaign folder (no campaign.json)");
  Json j;
  try {
    j = Json::parse(read_text(file));
    if (j.value("schema", "") != kCampaignSchema)
      throw InputError(file.string() + ": error: not a " + std::string(kCampaignSchema) + " file");
    return definition_from(j, read_text(folder / "campaign.yaml"));
  } catch (const Json::exception& e) {
    throw InputError(file.string() + ": error: " + e.what());
  }
}

// Every numeric leaf of the run's metrics (metrics.<name>.<field>), and a few run-level
// figures (the GPS availability and fixes, the SNR reduction), flattened to "name.field".
Json flatten_metrics(const Json& summary) {
  Json out;
  for (const auto& [name, m] : summary["metrics"].items()) {
    for (const auto& [field, v] : m.items())
      if (v.is_number()) out[name + "." + field] = v;
  }
  if (summary.contains("gps")) {
    for (const char* field : {"availability", "used_mean", "adop_mean", "wrong_fixes"})
      out[std::string("gps.") + field] = summary["gps"][field];
  }
  if (summary.contains("snr")) out["snr.reduction_percent"] = summary["snr"]["reduction_percent"];
  return out;
}

// One run, start to end, as its journal line. Never throws: a failed run is a line too.
std::string execute_run(const Definition& d, std::int64_t index,
                        const std::filesystem::path& folder) {
  Json line;
  line["run"] = index;
  line["seed"] = d.seed;
  Json drawn = Json::object();
  try {
    std::vector<std::string> values;
    for (const Dispersion& x : d.dispersions) {
      values.push_back(x.draw(d.seed, static_cast<std::uint64_t>(index)));
      drawn[x.path] = values.back();
    }
    line["drawn"] = drawn;
    std::vector<std::string> overrides = d.overrides;
    overrides.push_back("run_index=" + std::to_string(index));
    const LoadedScenario loaded =
        load_scenario_with_values(d.scenario_text, d.scenario_path, overrides, values);
    const Json summary = d.keeps(index)
                             ? run_scenario(loaded, folder / "runs" / std::to_string(index)).summary
                             : run_summary(loaded);
    Json metrics = flatten_metrics(summary);
    for (const auto& [k, v] : metrics.items()) {
      if (v.is_number_float() && !std::isfinite(v.get<double>()))
        throw std::runtime_error("the metric " + k + " is not finite (" +
                                 format_double(v.get<double>()) +
                                 ") over the run: its estimates diverged");
    }
    line["status"] = "ok";
    line["metrics"] = std::move(metrics);
    Json types = Json::object();
    for (const auto& [name, m] : summary["metrics"].items())
      if (m.contains("type")) types[name] = m["type"];
    line["types"] = types;
  } catch (const NumericalError& e) {
    char at[64];
    std::snprintf(at, sizeof at, "at t = %.9g s: ", e.time_s());
    line["drawn"] = drawn;
    line["status"] = "failed";
    line["error"] = std::string(at) + e.what();
  } catch (const std::exception& e) {
    line["drawn"] = drawn;
    line["status"] = "failed";
    line["error"] = e.what();
  }
  return line.dump() + "\n";
}

std::string rank_journal_name(int rank) { return "runs.rank" + std::to_string(rank) + ".jsonl"; }

// The journal as an index into its files (runs.jsonl, and the MPI ranks' own journals of an
// execution that did not end): where each run's line is, so that a campaign of any size is
// read back one line at a time and memory does not grow with the journal's text. A run in
// two places (a rank's journal folded into runs.jsonl) reads the same line from either.
class Journal {
 public:
  // In the file named `repair` (the one this process appends to; empty: none), a last line cut
  // by a crash is cut off, so that appends start on a fresh line (that run is then done
  // again). Other files are only read: another MPI rank may be writing its own.
  Journal(const std::filesystem::path& folder, const std::string& repair) {
    std::vector<std::string> names;
    std::error_code ignored;
    for (const auto& entry : std::filesystem::directory_iterator(folder, ignored)) {
      const std::string name = entry.path().filename().string();
      if (name.starts_with("runs.rank") && name.ends_with(".jsonl")) names.push_back(name);
    }
    std::sort(names.begin(), names.end());
    names.emplace_back("runs.jsonl");
    for (const auto& name : names) scan(folder / name, name == repair);
  }
  bool contains(std::int64_t run) const { return where_.contains(run); }
  std::size_t size() const { return where_.size(); }
  // The runs in index order.
  std::vector<std::int64_t> runs() const {
    std::vector<std::int64_t> out;
    out.reserve(where_.size());
    for (const auto& [i, at] : where_) out.push_back(i);
    return out;
  }
  Json line(std::int64_t run) const {
    const Location& at = where_.at(run);
    std::ifstream f(files_[at.file], std::ios::binary);
    f.seekg(static_cast<std::streamoff>(at.offset));
    std::string text(at.length, '\0');
    f.read(text.data(), static_cast<std::streamsize>(at.length));
    if (!f) throw OutputError("cannot read " + files_[at.file].string());
    return Json::parse(text);
  }

 private:
  struct Location {
    std::size_t file = 0;
    std::uint64_t offset = 0;
    std::size_t length = 0;
  };
  void scan(const std::filesystem::path& path, bool repair) {
    std::ifstream f(path, std::ios::binary);
    if (!f) return;
    const std::size_t id = files_.size();
    files_.push_back(path);
    std::uint64_t offset = 0, good_end = 0;
    std::string text;
    while (std::getline(f, text)) {
      if (f.eof()) break;  // no newline: a cut line
      try {
        const auto index = Json::parse(text)["run"].get<std::int64_t>();
        where_[index] = {id, offset, text.size()};
        good_end = offset + text.size() + 1;
      } catch (const Json::exception&) {
        break;
      }
      offset += text.size() + 1;
    }
    f.close();
    std::error_code ignored;
    if (repair && good_end != std::filesystem::file_size(path, ignored))
      std::filesystem::resize_file(path, good_end);
  }
  std::vector<std::filesystem::path> files_;
  std::map<std::int64_t, Location> where_;
};

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::string number_text(const Json& v) {
  if (v.is_number_integer()) return std::to_string(v.get<std::int64_t>());
  if (v.is_number_unsigned()) return std::to_string(v.get<std::uint64_t>());
  return format_double(v.get<double>());
}

Json statistics_json(const SampleStatistics& s) {
  Json j;
  j["n"] = s.n;
  for (const auto& [k, v] : {std::pair{"mean", s.mean},
                             {"std", s.std},
                             {"min", s.min},
                             {"max", s.max},
                             {"p5", s.p5},
                             {"p50", s.p50},
                             {"p95", s.p95}})
    j[k] = v;
  j["ci95_mean"] = {s.ci95_low, s.ci95_high};
  return j;
}

// runs.csv, summary.json and failures.csv from a complete journal, sorted by run index: read
// twice, a line at a time (the metrics' names, then the rows); what is kept is each metric's
// values for the percentiles, 8 bytes a run and metric.
std::string write_final_files(const Definition& d, const Journal& journal,
                              const std::filesystem::path& folder) {
  const std::vector<std::int64_t> order = journal.runs();
  std::vector<std::string> columns;  // the metrics, in order of first appearance by run
  std::set<std::string> seen;
  std::map<std::string, std::string> types;
  for (const std::int64_t i : order) {
    const Json line = journal.line(i);
    if (line["status"] != "ok") continue;
    for (const auto& [k, v] : line["metrics"].items())
      if (seen.insert(k).second) columns.push_back(k);
    for (const auto& [name, t] : line["types"].items()) types[name] = t.get<std::string>();
  }
  // The ratios' pairs, per variant with one filter of each.
  std::vector<std::array<std::string, 3>> pairs;  // variant, multipath, simple
  for (const char* variant : {"kinematic", "dynamical"}) {
    std::vector<std::string> simple, multipath;
    for (const auto& [name, t] : types) {
      if (t == std::string("simple_") + variant) simple.push_back(name);
      if (t == std::string("multipath_") + variant) multipath.push_back(name);
    }
    if (simple.size() == 1 && multipath.size() == 1)
      pairs.push_back({variant, multipath[0], simple[0]});
  }
  std::vector<std::array<std::vector<double>, 2>> paired(pairs.size());

  OutputFile csv_file(folder, "runs.csv");
  std::string csv = "run,seed,status";
  for (const Dispersion& x : d.dispersions) {
    csv += ',';
    csv += csv_field(x.path);
  }
  for (const auto& c : columns) {
    csv += ',';
    csv += csv_field(c);
  }
  csv += "\n";
  std::string failures = "run,seed,error\n";
  std::map<std::string, std::vector<double>> values;
  Json failure_list = Json::array();
  for (const std::int64_t i : order) {
    const Json line = journal.line(i);
    const bool ok = line["status"] == "ok";
    csv += std::to_string(i) + "," + std::to_string(d.seed) + "," + (ok ? "ok" : "failed");
    for (const Dispersion& x : d.dispersions) {
      const auto& drawn = line["drawn"];
      csv += ',';
      if (drawn.contains(x.path)) csv += csv_field(drawn[x.path].get<std::string>());
    }
    for (const auto& c : columns) {
      csv += ",";
      if (ok && line["metrics"].contains(c) && line["metrics"][c].is_number()) {
        csv += number_text(line["metrics"][c]);
        values[c].push_back(line["metrics"][c].get<double>());
      }
    }
    csv += "\n";
    csv_file.write(csv);
    csv.clear();
    if (ok) {
      for (std::size_t p = 0; p < pairs.size(); ++p) {
        paired[p][0].push_back(line["metrics"][pairs[p][1] + ".sigma_deg"].get<double>());
        paired[p][1].push_back(line["metrics"][pairs[p][2] + ".sigma_deg"].get<double>());
      }
    } else {
      failures += std::to_string(i) + "," + std::to_string(d.seed) + "," +
                  csv_field(line["error"].get<std::string>()) + "\n";
      failure_list.push_back({{"run", i}, {"seed", d.seed}, {"error", line["error"]}});
    }
  }
  Json summary;
  summary["schema"] = "gpsatt.campaign_summary.v1";
  summary["gpsatt_version"] = GPSATT_VERSION;
  summary["scenario"] = d.name;
  summary["seed"] = d.seed;
  summary["runs"] = d.runs;
  summary["succeeded"] = d.runs - static_cast<std::int64_t>(failure_list.size());
  summary["failed"] = failure_list.size();
  Json dispersions = Json::array();
  for (const Dispersion& x : d.dispersions)
    dispersions.push_back({{"key", x.path}, {"distribution", x.describe()}});
  summary["dispersions"] = dispersions;
  Json metrics = Json::object();
  for (const auto& c : columns) metrics[c] = statistics_json(sample_statistics(values[c]));
  summary["metrics"] = metrics;
  // The multipath filter over the simple one, per variant, where a run has one of each.
  Json ratios = Json::object();
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const RatioEstimate r = ratio_of_means(paired[p][0], paired[p][1]);
    ratios[pairs[p][0]] = {{"multipath", pairs[p][1]}, {"simple", pairs[p][2]},
                           {"metric", "sigma_deg"},    {"n", r.n},
                           {"ratio", r.ratio},         {"ci95", {r.ci95_low, r.ci95_high}}};
  }
  summary["ratio_multipath_over_simple"] = ratios;
  summary["failures"] = failure_list;
  csv_file.commit();
  write_file_atomically(folder, "failures.csv", failures);
  write_file_atomically(folder, "summary.json", summary.dump(2) + "\n");

  // The table printed: per metric the mean with its interval, and the ratios.
  std::ostringstream out;
  char row[512];
  std::snprintf(row, sizeof row, "campaign '%s', master seed %llu: %lld runs, %lld failed\n",
                d.name.c_str(), static_cast<unsigned long long>(d.seed),
                static_cast<long long>(d.runs), static_cast<long long>(failure_list.size()));
  out << row;
  std::snprintf(row, sizeof row, "  %-34s %12s %25s %12s %12s\n", "metric", "mean",
                "95 % interval of the mean", "std", "p95");
  out << row;
  for (const auto& c : columns) {
    if (!c.ends_with(".sigma_deg") && !c.starts_with("snr.") && !c.starts_with("gps.avail"))
      continue;
    const SampleStatistics s = sample_statistics(values[c]);
    std::snprintf(row, sizeof row, "  %-34s %12.6g   [%10.6g, %10.6g] %12.4g %12.6g\n", c.c_str(),
                  s.mean, s.ci95_low, s.ci95_high, s.std, s.p95);
    out << row;
  }
  for (const auto& [variant, r] : ratios.items()) {
    std::snprintf(row, sizeof row, "  ratio %s / %s (%s): %.4f [%.4f, %.4f]\n",
                  r["multipath"].get<std::string>().c_str(), r["simple"].get<std::string>().c_str(),
                  variant.c_str(), r["ratio"].get<double>(), r["ci95"][0].get<double>(),
                  r["ci95"][1].get<double>());
    out << row;
  }
  out << "wrote " << folder.string() << "/: runs.csv summary.json failures.csv runs.jsonl\n";
  return out.str();
}

std::string host_name() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return "unknown";
  return name;
}

// What one process's part of an execution did.
struct Part {
  std::size_t finished = 0;
  double wall_s = 0.0;
  int threads = 1;
};

// Runs this process's missing runs of the campaign (d.mine) on `threads` workers, appending each
// to the journal `journal_name` as it ends.
Part run_part(const Definition& d, const std::filesystem::path& folder,
              const std::string& journal_name, int threads, std::int64_t max_runs, bool show) {
  const Journal done(folder, journal_name);
  std::vector<std::int64_t> todo;
  for (std::int64_t i = 0; i < d.runs; ++i)
    if (d.mine(i) && !done.contains(i)) todo.push_back(i);
  if (max_runs >= 0 && static_cast<std::int64_t>(todo.size()) > max_runs)
    todo.resize(static_cast<std::size_t>(max_runs));
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(threads),
                                                   std::max<std::size_t>(todo.size(), 1)));
  Part part;
  part.threads = threads;
  std::FILE* journal = std::fopen((folder / journal_name).c_str(), "ab");
  if (journal == nullptr) throw OutputError("cannot append to " + (folder / journal_name).string());
  const auto start = std::chrono::steady_clock::now();
  std::atomic<std::size_t> next{0};
  std::mutex journal_mutex;  // guards the journal file, the counts and the progress line
  std::atomic<bool> write_failed{false};  // a full disk: the workers stop taking runs
  double last_print = -1.0;
  {
    InterruptGuard guard;
    std::vector<std::jthread> workers;
    for (int w = 0; w < threads; ++w) {
      workers.emplace_back([&] {
        for (;;) {
          if (g_interrupted.load() || write_failed.load()) return;
          const std::size_t k = next.fetch_add(1);
          if (k >= todo.size()) return;
          const std::string line = execute_run(d, todo[k], folder);
          const std::lock_guard lock(journal_mutex);
          if (write_failed.load()) return;
          if (std::fwrite(line.data(), 1, line.size(), journal) != line.size() ||
              std::fflush(journal) != 0) {
            write_failed = true;
            return;
          }
          ++part.finished;  // its journal line went out whole
          const double elapsed =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          if (show && (elapsed - last_print > 0.5 || part.finished == todo.size())) {
            last_print = elapsed;
            const double rate = static_cast<double>(part.finished) / std::max(elapsed, 1e-9);
            std::fprintf(stderr, "\r%zu/%zu runs, %.3g runs/s, %.0f s left   ", part.finished,
                         todo.size(), rate,
                         static_cast<double>(todo.size() - part.finished) / std::max(rate, 1e-9));
            std::fflush(stderr);
          }
        }
      });
    }
  }  // the workers join here
  if (show && part.finished > 0) std::fprintf(stderr, "\n");
  const bool closed = std::fclose(journal) == 0;
  // Not an input error: the runs journalled whole before it are kept (a line cut short is
  // dropped on reading), and --resume completes the campaign once there is room.
  if (write_failed.load() || !closed)
    throw std::runtime_error("cannot write " + (folder / journal_name).string() +
                             " (disk full?); the " +
                             std::to_string(done.runs().size() + part.finished) +
                             " runs journalled before it are kept: make room, then gpsatt mc "
                             "--resume " +
                             folder.string());
  part.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return part;
}

// After the runs: the timing, and the final files if the journal holds every run of the part.
CampaignOutcome conclude(const Definition& d, const std::filesystem::path& folder, const Part& part,
                         int ranks) {
  const Journal done(folder, "");
  std::int64_t mine_done = 0;
  for (const std::int64_t i : done.runs()) mine_done += d.mine(i) ? 1 : 0;
  CampaignOutcome outcome;
  outcome.complete = mine_done == d.my_runs();
  outcome.interrupted = g_interrupted.load();
  Json timing;
  timing["host"] = host_name();
  timing["mpi_ranks"] = ranks;
  timing["threads_per_rank"] = part.threads;
  timing["hardware_threads"] = std::thread::hardware_concurrency();
  timing["runs_this_execution"] = part.finished;
  timing["wall_time_s"] = part.wall_s;
  timing["runs_per_second"] =
      part.wall_s > 0.0 ? static_cast<double>(part.finished) / part.wall_s : 0.0;
  write_file_atomically(folder, "timing.json", timing.dump(2) + "\n");
  std::ostringstream out;
  if (!outcome.complete) {
    out << "stopped with " << mine_done << " of " << d.my_runs()
        << " runs finished (each in the journal runs.jsonl); complete it with: gpsatt mc --resume "
        << folder.string() << "\n";
    outcome.report = out.str();
    return outcome;
  }
  if (d.shard_count > 1) {
    out << "shard " << d.shard_index << "/" << d.shard_count << ": " << mine_done << " runs in "
        << (folder / "runs.jsonl").string()
        << "; merge the shards with: gpsatt merge --out DIR SHARD_DIR...\n";
    outcome.report = out.str();
    return outcome;
  }
  out << write_final_files(d, done, folder);
  char line[200];
  std::snprintf(line, sizeof line,
                "wall time %.3f s, %d rank(s) x %d thread(s) (%.3g runs/s), timing.json\n",
                part.wall_s, ranks, part.threads, timing["runs_per_second"].get<double>());
  out << line;
  outcome.report = out.str();
  return outcome;
}

CampaignOutcome execute(const Definition& d, const std::filesystem::path& folder, int threads,
                        std::int64_t max_runs, bool quiet) {
  const Part part =
      run_part(d, folder, "runs.jsonl", threads, max_runs, !quiet && ::isatty(STDERR_FILENO) == 1);
  return conclude(d, folder, part, 1);
}

// Runs `step` on every rank and agrees on its outcome before anything collective follows: if
// any rank failed, every rank throws (the failing ones their own error, the others a pointer
// to it), so that no rank is left waiting in a collective and MPI ends on every rank alike.
template <class Step>
void on_all_ranks(const MpiWorld& world, const char* what, Step&& step) {
  std::exception_ptr error;
  try {
    step();
  } catch (...) {
    error = std::current_exception();
  }
  if (world.all(!error)) return;
  if (error) std::rethrow_exception(error);
  throw OutputError(std::string("another MPI rank failed while ") + what +
                    " (its message is above); the campaign stopped on every rank");
}

// The campaign over MPI ranks: rank r runs the runs i with i mod P = r (on its threads, into
// its own journal in its folder), then every rank's journal is gathered at rank 0, which
// appends them to runs.jsonl and writes the final files: the same bytes as on one process.
// A rank's journal is removed only once rank 0 has appended it.
CampaignOutcome execute_mpi(const Definition& d, const std::filesystem::path& folder,
                            const CampaignOptions& options, const MpiWorld& world) {
  Definition mine = d;
  mine.shard_index = world.rank();
  mine.shard_count = world.size();
  const std::string journal = world.rank() == 0 ? "runs.jsonl" : rank_journal_name(world.rank());
  int threads = options.threads;
  if (threads <= 0)
    threads = std::max(1, static_cast<int>(std::thread::hardware_concurrency()) / world.size());
  Part part;
  std::string text;
  on_all_ranks(world, "running its runs", [&] {
    part = run_part(mine, folder, journal, threads, options.max_runs,
                    world.rank() == 0 && !options.quiet && ::isatty(STDERR_FILENO) == 1);
    if (world.rank() != 0) text = read_text(folder / journal);
  });
  const std::vector<std::string> texts = world.gather(text);
  on_all_ranks(world, "gathering the journals", [&] {
    if (world.rank() != 0) return;
    std::FILE* all = std::fopen((folder / "runs.jsonl").c_str(), "ab");
    if (all == nullptr) throw OutputError("cannot append to " + (folder / "runs.jsonl").string());
    bool ok = true;
    for (std::size_t r = 1; r < texts.size(); ++r)
      ok = ok && std::fwrite(texts[r].data(), 1, texts[r].size(), all) == texts[r].size();
    ok = std::fflush(all) == 0 && ok;
    ok = std::fclose(all) == 0 && ok;
    if (!ok) throw OutputError("cannot write " + (folder / "runs.jsonl").string());
  });
  if (world.rank() != 0) {
    std::error_code ignored;
    std::filesystem::remove(folder / journal, ignored);
    return {"", true, g_interrupted.load()};
  }
  for (std::size_t r = 1; r < texts.size(); ++r)
    part.finished += static_cast<std::size_t>(std::count(texts[r].begin(), texts[r].end(), '\n'));
  return conclude(d, folder, part, world.size());
}

}  // namespace

namespace {

// Checks the options, defines the campaign and writes its folder's campaign.yaml and
// campaign.json: what starting a campaign does on one process, or on MPI's rank 0.
std::pair<Definition, std::filesystem::path> create_campaign(const CampaignOptions& options) {
  if (options.runs < 1) throw InputError("--runs: error: a campaign needs at least 1 run");
  if (options.shard_count < 1 || options.shard_index < 0 ||
      options.shard_index >= options.shard_count)
    throw InputError("--shard: error: expected I/N with 0 <= I < N");
  check_keep(options.keep);
  Definition d = define(options.scenario_path, read_scenario_file_text(options.scenario_path),
                        options.overrides);
  d.runs = options.runs;
  d.keep = options.keep;
  d.shard_index = options.shard_index;
  d.shard_count = options.shard_count;
  const std::filesystem::path folder =
      options.out.empty() ? std::filesystem::path("results") / (d.name + "-mc") : options.out;
  if (std::filesystem::exists(folder / "campaign.json"))
    throw OutputError(folder.string() +
                      " holds a campaign already: complete it with gpsatt mc --resume " +
                      folder.string() + " (as one process), or choose another --out");
  OutputFolder output(folder);
  write_file_atomically(folder, "campaign.yaml", d.scenario_text);
  write_file_atomically(folder, "campaign.json", d.to_json().dump(2) + "\n");
  output.keep();
  return {d, folder};
}

}  // namespace

CampaignOutcome run_campaign(const CampaignOptions& options) {
  const auto [d, folder] = create_campaign(options);
  return execute(d, folder, options.threads, options.max_runs, options.quiet);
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
  on_all_ranks(world, "reading the scenario", [&] {
    if (world.rank() != 0) return;
    const auto [d, made] = create_campaign(options);
    folder = made;
    json_text = d.to_json().dump();
    yaml_text = d.scenario_text;
  });
  json_text = world.broadcast(json_text);
  yaml_text = world.broadcast(yaml_text);
  std::string folder_text = world.broadcast(folder.string());
  folder = folder_text;
  Definition d;
  on_all_ranks(world, "preparing its folder", [&] {
    d = definition_from(Json::parse(json_text), yaml_text);
    OutputFolder output(folder);  // on every rank: a rank's journal is in its own folder
    output.keep();
  });
  return execute_mpi(d, folder, options, world);
}

CampaignOutcome resume_campaign(const std::filesystem::path& folder, const CampaignOptions& here) {
  const Definition d = read_definition(folder);
  return execute(d, folder, here.threads, here.max_runs, here.quiet);
}

std::string replay_campaign_run(const std::filesystem::path& folder, std::int64_t index) {
  Definition d = read_definition(folder);
  if (index < 0 || index >= d.runs)
    throw InputError("--replay " + std::to_string(index) + ": error: the campaign has runs 0 to " +
                     std::to_string(d.runs - 1));
  d.keep = "all";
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
    journals.emplace_back(shard, "");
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
  if (std::filesystem::exists(out / "campaign.json"))
    throw OutputError(out.string() + " holds a campaign already; choose another --out");
  OutputFolder output(out);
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
    const std::string report = write_final_files(first, Journal(out, ""), out);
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

namespace gpsatt {
namespace {

struct Axis {
  std::string name;
  std::vector<std::string> keys;
  std::vector<std::vector<std::string>> values;  // per point, one per key
  std::vector<std::string> labels;               // per point
};

std::vector<std::string> range_values(double from, double to, std::int64_t count) {
  std::vector<std::string> out;
  for (std::int64_t i = 0; i < count; ++i) {
    const double x =
        count == 1 ? from
                   : from + (to - from) * static_cast<double>(i) / static_cast<double>(count - 1);
    out.push_back(format_double(x));
  }
  return out;
}

Axis axis_from_grid(const std::string& argument) {
  const auto fail = [&](const std::string& why) {
    throw InputError("--grid '" + argument + "': error: " + why);
  };
  const auto equals = argument.find('=');
  if (equals == std::string::npos || equals == 0) fail("expected KEY[+KEY...]=VALUES");
  Axis a;
  std::stringstream keys(argument.substr(0, equals));
  for (std::string k; std::getline(keys, k, '+');) {
    if (k.empty()) fail("an empty key");
    a.keys.push_back(k);
  }
  a.name = a.keys.front();
  const std::string values = argument.substr(equals + 1);
  std::vector<std::string> list;
  if (std::count(values.begin(), values.end(), ':') == 2) {
    double from = 0.0, to = 0.0;
    long long count = 0;
    char extra = 0;
    if (std::sscanf(values.c_str(), "%lf:%lf:%lld%c", &from, &to, &count, &extra) != 3 ||
        count < 1 || !std::isfinite(from) || !std::isfinite(to))
      fail("a range is FROM:TO:COUNT with COUNT >= 1");
    list = range_values(from, to, count);
  } else {
    std::stringstream items(values);
    for (std::string v; std::getline(items, v, ',');) {
      if (v.empty()) fail("an empty value");
      list.push_back(v);
    }
  }
  if (list.empty()) fail("no values");
  for (const auto& v : list) {
    a.values.emplace_back(a.keys.size(), v);
    a.labels.push_back(v);
  }
  return a;
}

std::vector<Axis> axes_from_section(const YAML::Node& section, const SourceMap& sources) {
  std::vector<Axis> axes;
  if (!section.IsDefined() || section.IsNull()) return axes;
  const auto fail = [&](const std::string& path, const YAML::Node& at, const std::string& why) {
    throw InputError(sources.locate(path, at.Mark()) + ": error: " + path + ": " + why);
  };
  if (!section.IsSequence()) fail("sweep", section, "expected a list of axes");
  for (std::size_t i = 0; i < section.size(); ++i) {
    const std::string path = "sweep[" + std::to_string(i) + "]";
    const YAML::Node item = section[i];
    if (!item.IsMap()) fail(path, item, "expected a map {keys, values, labels}");
    for (auto it = item.begin(); it != item.end(); ++it) {
      const std::string k = it->first.Scalar();
      if (k == "name" || k == "keys" || k == "values" || k == "labels") continue;
      std::string nearest = "keys";
      for (const char* known : {"name", "keys", "values", "labels"})
        if (edit_distance(k, known) < edit_distance(k, nearest)) nearest = known;
      throw InputError(sources.locate(path + "." + k, it->first.Mark()) + ": error: unknown key '" +
                       k + "' in " + path + "; did you mean '" + nearest +
                       "'? (valid keys: keys, labels, name, values)");
    }
    Axis a;
    const YAML::Node keys = item["keys"];
    if (!keys.IsDefined()) fail(path, item, "missing required key 'keys' (a list of keys)");
    if (keys.IsScalar()) {
      a.keys.push_back(keys.Scalar());
    } else if (keys.IsSequence() && keys.size() > 0) {
      for (std::size_t k = 0; k < keys.size(); ++k) a.keys.push_back(keys[k].Scalar());
    } else {
      fail(path + ".keys", keys, "expected a key or a list of keys");
    }
    a.name = item["name"].IsDefined() ? item["name"].Scalar() : a.keys.front();
    const YAML::Node values = item["values"];
    if (!values.IsDefined()) fail(path, item, "missing required key 'values'");
    if (values.IsMap()) {
      MapReader r(values, path + ".values", sources, YAML::Node(YAML::NodeType::Map));
      const double from = r.required_number("from"), to = r.required_number("to");
      const auto count = r.integer("count", 2, Bounds::closed(1, 10000));
      r.finish();
      for (const auto& v : range_values(from, to, count)) {
        a.values.emplace_back(a.keys.size(), v);
        a.labels.push_back(v);
      }
    } else if (values.IsSequence() && values.size() > 0) {
      for (std::size_t p = 0; p < values.size(); ++p) {
        const YAML::Node v = values[p];
        if (v.IsScalar()) {
          a.values.emplace_back(a.keys.size(), v.Scalar());
          a.labels.push_back(v.Scalar());
        } else if (v.IsSequence() && v.size() == a.keys.size()) {
          std::vector<std::string> one;
          std::string label;
          for (std::size_t k = 0; k < v.size(); ++k) {
            one.push_back(v[k].Scalar());
            label += (k ? "/" : "") + v[k].Scalar();
          }
          a.values.push_back(one);
          a.labels.push_back(label);
        } else {
          fail(path + ".values", v,
               "each value is a single value or a list of one per key (" +
                   std::to_string(a.keys.size()) + ")");
        }
      }
    } else {
      fail(path + ".values", values, "expected a list of values or {from, to, count}");
    }
    if (item["labels"].IsDefined()) {
      const YAML::Node labels = item["labels"];
      if (!labels.IsSequence() || labels.size() != a.values.size())
        fail(path + ".labels", labels,
             "expected one label per value (" + std::to_string(a.values.size()) + ")");
      for (std::size_t p = 0; p < labels.size(); ++p) a.labels[p] = labels[p].Scalar();
    }
    axes.push_back(a);
  }
  return axes;
}

}  // namespace

std::string run_sweep(const SweepOptions& options) {
  const CampaignOptions& base = options.campaign;
  if (base.runs < 1) throw InputError("--runs: error: each point needs at least 1 run");
  const std::string text = read_scenario_file_text(base.scenario_path);
  std::vector<Axis> axes;
  for (const auto& g : options.grid) axes.push_back(axis_from_grid(g));
  std::string name;
  // One master seed for every point (drawn here once if the scenario has none).
  const std::vector<std::string> base_overrides =
      define(base.scenario_path, text, base.overrides).overrides;
  {
    ScenarioDocument doc = parse_scenario_document(text, base.scenario_path, base.overrides);
    if (axes.empty()) axes = axes_from_section(doc.document["sweep"], doc.sources);
    name = doc.document["name"].IsScalar() ? doc.document["name"].Scalar() : "sweep";
  }
  if (axes.empty())
    throw InputError(base.scenario_path +
                     ": error: nothing to sweep: give --grid KEY=VALUES or a `sweep:` section");
  // The points, the first axis fastest.
  std::size_t points = 1;
  for (const Axis& a : axes) points *= a.values.size();
  const std::filesystem::path folder =
      base.out.empty() ? std::filesystem::path("results") / (name + "-sweep") : base.out;
  std::vector<CampaignOptions> campaigns;
  std::vector<std::vector<std::size_t>> coordinates;
  for (std::size_t p = 0; p < points; ++p) {
    std::vector<std::size_t> at;
    std::size_t rest = p;
    CampaignOptions o = base;
    o.overrides = base_overrides;
    for (const Axis& a : axes) {
      const std::size_t k = rest % a.values.size();
      rest /= a.values.size();
      at.push_back(k);
      for (std::size_t key = 0; key < a.keys.size(); ++key)
        o.overrides.push_back(a.keys[key] + "=" + a.values[k][key]);
    }
    char id[24];
    std::snprintf(id, sizeof id, "%03zu", p);
    o.out = folder / "points" / id;
    // Every point checked before any run: a bad value stops the sweep with nothing run; a
    // point's folder from another sweep (other runs, keys or values) is refused, not reused.
    Definition expected = define(o.scenario_path, text, o.overrides);
    expected.runs = o.runs;
    expected.keep = o.keep;
    if (std::filesystem::exists(o.out / "campaign.json")) {
      const Definition found = read_definition(o.out);
      if (found.to_json() != expected.to_json() || found.scenario_text != expected.scenario_text)
        throw OutputError((o.out).string() +
                          " holds another campaign than this sweep's point (other runs, keys, "
                          "values or scenario): choose another --out");
    }
    campaigns.push_back(o);
    coordinates.push_back(at);
  }
  OutputFolder output(folder);
  output.keep();
  std::vector<Json> summaries;
  for (std::size_t p = 0; p < points; ++p) {
    const CampaignOptions& o = campaigns[p];
    if (!std::filesystem::exists(o.out / "summary.json")) {
      const CampaignOutcome outcome = std::filesystem::exists(o.out / "campaign.json")
                                          ? resume_campaign(o.out, o)
                                          : run_campaign(o);
      if (!outcome.complete)
        return "sweep stopped at point " + std::to_string(p) + " of " + std::to_string(points) +
               "; run the same gpsatt sweep command again to complete it\n";
    }
    summaries.push_back(Json::parse(read_text(o.out / "summary.json")));
  }
  // The metrics: each estimator's and the raw attitude's 1σ, and the ratios.
  std::vector<std::string> metrics;
  for (const auto& [k, v] : summaries.front()["metrics"].items())
    if (k.ends_with(".sigma_deg")) metrics.push_back(k);
  std::vector<std::string> ratios;
  for (const auto& [k, v] : summaries.front()["ratio_multipath_over_simple"].items())
    ratios.push_back(k);
  std::string csv = "point";
  for (const Axis& a : axes) {
    csv += ',';
    csv += csv_field(a.name);
  }
  for (const auto& m : metrics) csv += "," + m + ".mean," + m + ".ci95_low," + m + ".ci95_high";
  for (const auto& r : ratios)
    csv += ",ratio_" + r + ",ratio_" + r + ".ci95_low,ratio_" + r + ".ci95_high";
  csv += ",failed\n";
  for (std::size_t p = 0; p < points; ++p) {
    const Json& s = summaries[p];
    csv += std::to_string(p);
    for (std::size_t a = 0; a < axes.size(); ++a) {
      csv += ',';
      csv += csv_field(axes[a].labels[coordinates[p][a]]);
    }
    for (const auto& m : metrics) {
      if (!s["metrics"].contains(m)) {
        csv += ",,,";
        continue;
      }
      const Json& j = s["metrics"][m];
      csv += "," + format_double(j["mean"].get<double>()) + "," +
             format_double(j["ci95_mean"][0].get<double>()) + "," +
             format_double(j["ci95_mean"][1].get<double>());
    }
    for (const auto& r : ratios) {
      if (!s["ratio_multipath_over_simple"].contains(r)) {
        csv += ",,,";
        continue;
      }
      const Json& j = s["ratio_multipath_over_simple"][r];
      csv += "," + format_double(j["ratio"].get<double>()) + "," +
             format_double(j["ci95"][0].get<double>()) + "," +
             format_double(j["ci95"][1].get<double>());
    }
    csv += "," + std::to_string(s["failed"].get<std::int64_t>()) + "\n";
  }
  write_file_atomically(folder, "sweep.csv", csv);

  // Figures against the first axis (its labels where they are not numbers), one line and band
  // per combination of the other axes.
  const Axis& x_axis = axes.front();
  bool numeric = true;
  for (const auto& l : x_axis.labels) {
    char* end = nullptr;
    std::strtod(l.c_str(), &end);
    numeric = numeric && end != l.c_str() && *end == '\0';
  }
  const std::filesystem::path data = folder / ".figures-data";
  std::filesystem::create_directories(data);
  std::ostringstream gp;
  gp << "set terminal pngcairo size 900,560 font 'sans,11' noenhanced\nset grid\n"
     << "set key outside right\nset style fill transparent solid 0.2 noborder\n";
  std::vector<std::string> figures;
  std::size_t series = points / x_axis.values.size();
  const auto plot = [&](const std::string& label, const std::string& file_stem,
                        const std::function<std::array<double, 3>(const Json&)>& value) {
    std::ostringstream cmd;
    for (std::size_t s = 0; s < series; ++s) {
      std::string title;
      for (std::size_t a = 1; a < axes.size(); ++a)
        title += (a > 1 ? ", " : "") + axes[a].name + " " +
                 axes[a].labels[coordinates[s * x_axis.values.size()][a]];
      const std::filesystem::path dat = data / (file_stem + "_" + std::to_string(s) + ".dat");
      std::ofstream f(dat);
      for (std::size_t x = 0; x < x_axis.values.size(); ++x) {
        const std::size_t p = s * x_axis.values.size() + x;
        const auto v = value(summaries[p]);
        f << (numeric ? x_axis.labels[x] : std::to_string(x)) << ' ' << format_double(v[0]) << ' '
          << format_double(v[1]) << ' ' << format_double(v[2]) << '\n';
      }
      cmd << (s ? ", " : "") << gnuplot_quote(dat) << " using 1:3:4 with filledcurves notitle lc "
          << s + 1 << ", " << gnuplot_quote(dat) << " using 1:2 with linespoints lw 2 lc " << s + 1
          << " title '" << (title.empty() ? label : title) << "'";
    }
    const std::filesystem::path png = folder / ("sweep_" + file_stem + ".png");
    gp << "set output " << gnuplot_quote(png) << "\nset title '" << label
       << ": mean over the runs, 95 % interval of the mean'\nset xlabel '" << x_axis.name
       << "'\nset ylabel '" << label << "'\nplot " << cmd.str() << "\n";
    figures.push_back(png.filename().string());
  };
  if (!numeric) {
    gp << "set xtics (";
    for (std::size_t x = 0; x < x_axis.labels.size(); ++x)
      gp << (x ? ", " : "") << "'" << x_axis.labels[x] << "' " << x;
    gp << ")\n";
  }
  for (const auto& m : metrics) {
    std::string stem = m.substr(0, m.size() - std::string(".sigma_deg").size());
    plot(m, stem, [&](const Json& s) -> std::array<double, 3> {
      if (!s["metrics"].contains(m)) return {NAN, NAN, NAN};
      const Json& j = s["metrics"][m];
      return {j["mean"].get<double>(), j["ci95_mean"][0].get<double>(),
              j["ci95_mean"][1].get<double>()};
    });
  }
  for (const auto& r : ratios) {
    plot("ratio multipath/simple, " + r, "ratio_" + r, [&](const Json& s) -> std::array<double, 3> {
      if (!s["ratio_multipath_over_simple"].contains(r)) return {NAN, NAN, NAN};
      const Json& j = s["ratio_multipath_over_simple"][r];
      return {j["ratio"].get<double>(), j["ci95"][0].get<double>(), j["ci95"][1].get<double>()};
    });
  }
  run_gnuplot(gp.str(), data);

  std::ostringstream out;
  out << "sweep '" << name << "': " << points << " points x " << base.runs << " runs\n";
  char row[256];
  std::snprintf(row, sizeof row, "  %-28s", "point");
  out << row;
  for (const auto& r : ratios) {
    std::snprintf(row, sizeof row, " %28s", ("ratio " + r + " [95 %]").c_str());
    out << row;
  }
  out << "\n";
  for (std::size_t p = 0; p < points; ++p) {
    std::string label;
    for (std::size_t a = 0; a < axes.size(); ++a)
      label += (a ? ", " : "") + axes[a].labels[coordinates[p][a]];
    std::snprintf(row, sizeof row, "  %-28s", label.c_str());
    out << row;
    for (const auto& r : ratios) {
      const Json& j = summaries[p]["ratio_multipath_over_simple"][r];
      std::snprintf(row, sizeof row, " %10.4f [%7.4f, %7.4f]", j["ratio"].get<double>(),
                    j["ci95"][0].get<double>(), j["ci95"][1].get<double>());
      out << row;
    }
    out << "\n";
  }
  out << "wrote " << folder.string() << "/: sweep.csv points/";
  for (const auto& f : figures) out << ' ' << f;
  out << "\n";
  return out.str();
}

}  // namespace gpsatt
