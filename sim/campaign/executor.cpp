#include "sim/campaign/executor.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

#include "sim/campaign/final_files.hpp"
#include "sim/campaign/journal.hpp"
#include "sim/campaign/work_pool.hpp"
#include "sim/engine/integrators.hpp"
#include "sim/engine/run.hpp"
#include "sim/io/input_file.hpp"
#include "sim/io/interrupt.hpp"
#include "sim/scenario/scenario_loader.hpp"

namespace gpsatt::campaign {
namespace {

// A file opened for appending and closed when it goes out of scope; close() gives the outcome.
class AppendFile {
 public:
  explicit AppendFile(const std::filesystem::path& path) : file_(std::fopen(path.c_str(), "ab")) {}
  ~AppendFile() {
    if (file_ != nullptr) std::fclose(file_);
  }
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;
  std::FILE* get() const { return file_; }
  bool close() {
    const bool ok = std::fclose(file_) == 0;
    file_ = nullptr;
    return ok;
  }

 private:
  std::FILE* file_;
};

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
      if (summary["gps"].contains(field)) out[std::string("gps.") + field] = summary["gps"][field];
  }
  if (summary.contains("snr")) out["snr.reduction_percent"] = summary["snr"]["reduction_percent"];
  return out;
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
// to the journal `journal_name` as it ends. The journal is checked against `campaign` (d but
// for an MPI rank's share of it).
Part run_part(const Definition& d, const Definition& campaign, const std::filesystem::path& folder,
              const std::string& journal_name, int threads, std::int64_t max_runs, bool show) {
  const Journal done(folder, journal_name, campaign);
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
  AppendFile journal_file(folder / journal_name);
  std::FILE* const journal = journal_file.get();
  if (journal == nullptr) throw OutputError("cannot append to " + (folder / journal_name).string());
  const auto start = std::chrono::steady_clock::now();
  std::mutex journal_mutex;  // guards the journal file, the counts and the progress line
  std::atomic<bool> write_failed{false};  // a full disk: the workers stop taking runs
  double last_print = -1.0;
  {
    InterruptGuard guard;
    run_jobs(
        todo.size(), threads,
        [&](std::size_t k) {
          std::string line;
          try {
            line = execute_run(d, todo[k], folder);
          } catch (const Interrupted&) {
            return;  // stopped at an epoch: not journalled, its files removed; run again later
          }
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
        },
        [&] { return interrupted() || write_failed.load(); });
  }
  if (show && part.finished > 0) std::fprintf(stderr, "\n");
  const bool closed = journal_file.close();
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
  const Journal done(folder, "", d);
  std::int64_t mine_done = 0;
  for (const std::int64_t i : done.runs()) mine_done += d.mine(i) ? 1 : 0;
  CampaignOutcome outcome;
  outcome.complete = mine_done == d.my_runs();
  outcome.interrupted = interrupted();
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

// A rank's journal as gathered: whole lines of the campaign, each an InputError otherwise.
void check_gathered(const std::string& text, const Definition& d,
                    const std::filesystem::path& from) {
  std::size_t start = 0, number = 1;
  for (; start < text.size(); ++number) {
    const std::size_t end = text.find('\n', start);
    const std::string place = "rank's journal " + from.string() + ":" + std::to_string(number);
    if (end == std::string::npos) throw InputError(place + ": error: a line cut short");
    const std::string problem = journal_line_problem(text.substr(start, end - start), d);
    if (!problem.empty()) throw InputError(place + ": error: " + problem);
    start = end + 1;
  }
}

}  // namespace

CampaignOutcome execute(const Definition& d, const std::filesystem::path& folder, int threads,
                        std::int64_t max_runs, bool quiet) {
  const Part part = run_part(d, d, folder, "runs.jsonl", threads, max_runs,
                             !quiet && ::isatty(STDERR_FILENO) == 1);
  return conclude(d, folder, part, 1);
}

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
    const LoadedScenario loaded = d.parsed->load({"run_index=" + std::to_string(index)}, values);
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
  // Invalid UTF-8 (in an error's text, a drawn word) replaced, so that one run cannot stop the
  // campaign by a line that cannot be written.
  return line.dump(-1, ' ', false, Json::error_handler_t::replace) + "\n";
}

// The campaign over MPI ranks: rank r runs the runs i with i mod P = r (on its threads, into
// its own journal in its folder), then every rank's journal is gathered at rank 0, which
// appends them to runs.jsonl and writes the final files: the same bytes as on one process.
// A rank's journal is removed only once rank 0 has appended it, and before rank 0 goes on.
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
    part = run_part(mine, d, folder, journal, threads, options.max_runs,
                    world.rank() == 0 && !options.quiet && ::isatty(STDERR_FILENO) == 1);
    if (world.rank() != 0) text = read_input_file(folder / journal, kUnbounded, "rank's journal");
  });
  const std::vector<std::string> texts = world.gather(text);
  on_all_ranks(world, "gathering the journals", [&] {
    if (world.rank() != 0) return;
    // Each rank checked its journal as it began; what it sends is checked again here, so that
    // nothing foreign reaches runs.jsonl.
    for (std::size_t r = 1; r < texts.size(); ++r)
      check_gathered(texts[r], d, folder / rank_journal_name(static_cast<int>(r)));
    AppendFile all_file(folder / "runs.jsonl");
    std::FILE* const all = all_file.get();
    if (all == nullptr) throw OutputError("cannot append to " + (folder / "runs.jsonl").string());
    bool ok = true;
    for (std::size_t r = 1; r < texts.size(); ++r)
      ok = ok && std::fwrite(texts[r].data(), 1, texts[r].size(), all) == texts[r].size();
    ok = std::fflush(all) == 0 && ok;
    ok = all_file.close() && ok;
    if (!ok) throw OutputError("cannot write " + (folder / "runs.jsonl").string());
  });
  // Every rank's journal is removed, now that rank 0 has appended it, before rank 0 reads the
  // folder's journals to make the final files: one that went while rank 0 read it (its lines
  // are in runs.jsonl too, and a run's second line is compared with its first) failed the
  // campaign with "cannot read runs.rankN.jsonl", now and then.
  on_all_ranks(world, "removing the ranks' journals", [&] {
    if (world.rank() == 0) return;
    std::error_code ignored;
    std::filesystem::remove(folder / journal, ignored);
  });
  if (world.rank() != 0) return {"", true, interrupted()};
  for (std::size_t r = 1; r < texts.size(); ++r)
    part.finished += static_cast<std::size_t>(std::count(texts[r].begin(), texts[r].end(), '\n'));
  return conclude(d, folder, part, world.size());
}

}  // namespace gpsatt::campaign
