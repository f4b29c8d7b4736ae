// A campaign's journal and folder taken as input: a journal that is not the campaign's is
// refused with its file, line and why, and nothing changed; one gpsatt at a time in a folder;
// options that name runs or folders that are not there.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "cli_sandbox.hpp"

using Catch::Matchers::Contains;
using gpsatt::test::Result;
using gpsatt::test::Sandbox;
using gpsatt::test::slurp;
namespace fs = std::filesystem;

namespace {

// A minute of the kinematic comparison, one dispersed key: a campaign of a few runs in a second.
const char* const kCampaign =
    "name: mc_journal\nseed: 7\nduration_s: 60\nintegrator: {method: exact}\n"
    "spacecraft: {inertia_kgm2: !normal {mean: 200, std: 10}}\n"
    "raw_attitude: {source: statistical, a_mp: 0.98, b_mp_deg: 0.0345, white_noise_std_deg: 0.1}\n"
    "estimators:\n"
    "  - {name: simple_kf, type: simple_kinematic, process_noise_std_deg: 0.01501,\n"
    "     measurement_noise_std_deg: 0.20}\n"
    "  - {name: multipath_kf, type: multipath_kinematic, process_noise_std_deg: 0.01501,\n"
    "     measurement_noise_std_deg: 0.10, a_mp: 0.98, b_mp_deg: 0.0345}\n";

// Every file under `folder` with its bytes.
std::map<std::string, std::string> contents(const fs::path& folder) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(folder))
    out[fs::relative(e.path(), folder).string()] = e.is_regular_file() ? slurp(e.path()) : "/";
  return out;
}

std::vector<std::string> lines_of(const fs::path& file) {
  std::vector<std::string> out;
  std::ifstream f(file);
  for (std::string line; std::getline(f, line);) out.push_back(line);
  return out;
}

void write_lines(const fs::path& file, const std::vector<std::string>& lines) {
  std::ofstream f(file, std::ios::binary | std::ios::trunc);
  for (const auto& l : lines) f << l << '\n';
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

void check_same_results(const fs::path& a, const fs::path& b) {
  for (const char* f : {"runs.csv", "summary.json", "failures.csv"}) {
    INFO(f);
    CHECK(slurp(a / f) == slurp(b / f));
  }
}

// An exclusive flock on FOLDER/campaign.lock while it lives, as another gpsatt would hold it.
class HeldLock {
 public:
  explicit HeldLock(const fs::path& folder)
      : fd_(::open((folder / "campaign.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644)) {
    REQUIRE(fd_ >= 0);
    REQUIRE(::flock(fd_, LOCK_EX | LOCK_NB) == 0);
  }
  ~HeldLock() { ::close(fd_); }
  HeldLock(const HeldLock&) = delete;
  HeldLock& operator=(const HeldLock&) = delete;

 private:
  int fd_;
};

}  // namespace

TEST_CASE("mc --resume: a journal line not of the campaign is refused with its line and why") {
  Sandbox box;
  const std::string s = box.write("c.yaml", kCampaign).string();
  const fs::path base = box.path("base");
  REQUIRE(box.gpsatt("mc " + s + " --runs 6 --max-runs 3 --threads 1 -q --out " + base.string())
              .exit_code == 0);
  const std::vector<std::string> journal = lines_of(base / "runs.jsonl");
  REQUIRE(journal.size() == 3);
  REQUIRE(journal[0].rfind("{\"run\":0,\"seed\":7,", 0) == 0);
  struct Case {
    const char* what;
    std::vector<std::string> lines;
    std::string file = "runs.jsonl";  // where `lines` go (runs.jsonl as it was otherwise)
    std::vector<std::string> expected;
  };
  const std::string other_metrics =
      replaced(journal[0], "\"simple_kf.sigma_deg\":0.", "\"simple_kf.sigma_deg\":1");
  const std::vector<Case> cases = {
      {"a foreign run index",
       {journal[0], journal[1], journal[2], replaced(journal[0], "\"run\":0", "\"run\":99")},
       "runs.jsonl",
       {"runs.jsonl:4: error: run 99 is not a run of this campaign (0 to 5)"}},
      {"a negative run index",
       {journal[0], replaced(journal[1], "\"run\":1", "\"run\":-1"), journal[2]},
       "runs.jsonl",
       {"runs.jsonl:2: error: run -1 is not a run of this campaign"}},
      {"a line of another seed",
       {journal[0], journal[1], journal[2], replaced(journal[0], "\"seed\":7", "\"seed\":8")},
       "runs.jsonl",
       {"runs.jsonl:4: error: seed 8 is not the campaign's master seed 7"}},
      {"a garbage middle line",
       {journal[0], "garbage", journal[1], journal[2]},
       "runs.jsonl",
       {"runs.jsonl:2: error: not a JSON line"}},
      {"a truncated middle line",
       {journal[0], journal[1].substr(0, journal[1].size() / 2), journal[2]},
       "runs.jsonl",
       {"runs.jsonl:2: error: not a JSON line"}},
      {"an empty middle line",
       {journal[0], "", journal[1]},
       "runs.jsonl",
       {"runs.jsonl:2: error:"}},
      {"a duplicate with other metrics",
       {journal[0], journal[1], journal[2], other_metrics},
       "runs.jsonl",
       {"runs.jsonl:4: error: run 0 is also at", "runs.jsonl:1 with other content"}},
      {"an unknown status",
       {journal[0], replaced(journal[1], "\"status\":\"ok\"", "\"status\":\"maybe\""), journal[2]},
       "runs.jsonl",
       {"runs.jsonl:2: error: status: expected ok or failed"}},
      {"a missing field",
       {journal[0], replaced(journal[1], "\"seed\":7,", ""), journal[2]},
       "runs.jsonl",
       {"runs.jsonl:2: error: missing field 'seed'"}},
      {"a metric that is not a number",
       {replaced(journal[0], "\"simple_kf.sigma_deg\":", "\"simple_kf.sigma_deg\":\"x\",\"y\":")},
       "runs.jsonl",
       {"runs.jsonl:1: error: metrics.simple_kf.sigma_deg: expected a number"}},
      {"a foreign line in an MPI rank's journal",
       {replaced(journal[0], "\"run\":0", "\"run\":40")},
       "runs.rank1.jsonl",
       {"runs.rank1.jsonl:1: error: run 40 is not a run of this campaign"}},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const Case& c = cases[k];
    INFO(c.what);
    const fs::path dir = box.path("case" + std::to_string(k));
    fs::copy(base, dir, fs::copy_options::recursive);
    write_lines(dir / c.file, c.lines);
    const auto before = contents(dir);
    const Result r = box.gpsatt("mc --resume " + dir.string() + " -q");
    CHECK(r.exit_code == 2);
    for (const auto& e : c.expected) CHECK_THAT(r.err, Contains(e));
    CHECK_THAT(r.err, Contains((dir / c.file).string() + ":"));
    CHECK(contents(dir) == before);
  }
}

TEST_CASE("mc --resume: a run journalled twice alike is one run, and the result is unchanged") {
  Sandbox box;
  const std::string s = box.write("c.yaml", kCampaign).string();
  REQUIRE(box.gpsatt("mc " + s + " --runs 6 -q --out " + box.path("whole").string()).exit_code ==
          0);
  const fs::path dir = box.path("twice");
  REQUIRE(box.gpsatt("mc " + s + " --runs 6 --max-runs 3 --threads 1 -q --out " + dir.string())
              .exit_code == 0);
  std::vector<std::string> journal = lines_of(dir / "runs.jsonl");
  // Run 1 again, as a rank's journal folded into runs.jsonl, and in the rank's journal too;
  // then a last line cut by a crash.
  journal.push_back(journal[1]);
  write_lines(dir / "runs.jsonl", journal);
  write_lines(dir / "runs.rank1.jsonl", {journal[1]});
  std::ofstream(dir / "runs.jsonl", std::ios::app) << journal[2].substr(0, 40);
  const Result r = box.gpsatt("mc --resume " + dir.string() + " -q");
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("6 runs, 0 failed"));
  check_same_results(box.path("whole"), dir);
}

TEST_CASE("merge: a shard whose journal holds another shard's run is refused, nothing written") {
  Sandbox box;
  const std::string s = box.write("c.yaml", kCampaign).string();
  for (const char* shard : {"0/2", "1/2"})
    REQUIRE(box.gpsatt("mc " + s + " --runs 4 -q --shard " + shard + " --out " +
                       box.path(std::string("s") + shard[0]).string())
                .exit_code == 0);
  const std::vector<std::string> zero = lines_of(box.path("s0") / "runs.jsonl");
  std::vector<std::string> one = lines_of(box.path("s1") / "runs.jsonl");
  one.push_back(zero[0]);
  write_lines(box.path("s1") / "runs.jsonl", one);
  const Result r = box.gpsatt("merge " + box.path("s0").string() + " " + box.path("s1").string() +
                              " --out " + box.path("m").string());
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Contains((box.path("s1") / "runs.jsonl").string() + ":3: error: run") &&
                        Contains("is not in this shard (1/2)"));
  CHECK_FALSE(fs::exists(box.path("m")));
}

TEST_CASE("one gpsatt at a time in a campaign folder: a second one exits 2 at once") {
  Sandbox box;
  const std::string s = box.write("c.yaml", kCampaign).string();
  const fs::path dir = box.path("c");
  REQUIRE(box.gpsatt("mc " + s + " --runs 4 --max-runs 2 -q --out " + dir.string()).exit_code == 0);
  const std::string full = box.path("full").string();
  REQUIRE(box.gpsatt("mc " + s + " --runs 2 -q --out " + full).exit_code == 0);
  fs::create_directory(box.path("empty"));
  {
    const HeldLock held(dir);
    const HeldLock held_empty(box.path("empty"));
    const auto before = contents(dir);
    const auto start = std::chrono::steady_clock::now();
    const Result resume = box.gpsatt("mc --resume " + dir.string() + " -q");
    const double waited =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    CHECK(resume.exit_code == 2);
    CHECK_THAT(resume.err, Contains(dir.string() + ": error: another gpsatt holds this campaign "
                                                   "folder (campaign.lock)"));
    CHECK(waited < 10.0);  // refused, not waited for
    const Result replay = box.gpsatt("mc " + dir.string() + " --replay 1");
    CHECK(replay.exit_code == 2);
    CHECK_THAT(replay.err, Contains("another gpsatt holds"));
    CHECK(contents(dir) == before);
    // A new campaign, a merge and a sweep into a folder held.
    const std::string empty = box.path("empty").string();
    for (const std::string& args :
         {"mc " + s + " --runs 2 -q --out " + empty, "merge " + full + " --out " + empty,
          "sweep " + s +
              " --runs 1 -q --grid estimators.0.measurement_noise_std_deg=0.1,0.2 "
              "--out " +
              empty}) {
      INFO(args);
      const Result r = box.gpsatt(args);
      CHECK(r.exit_code == 2);
      CHECK_THAT(r.err, Contains(empty + ": error: another gpsatt holds"));
      CHECK(contents(box.path("empty")).size() == 1);  // the lock file alone
    }
  }
  // Released: it resumes, and leaves no lock file.
  REQUIRE(box.gpsatt("mc --resume " + dir.string() + " -q").exit_code == 0);
  CHECK(fs::exists(dir / "summary.json"));
  CHECK_FALSE(fs::exists(dir / "campaign.lock"));
}

TEST_CASE(
    "mc --keep beyond the runs, --out '' and --grid beyond its cap: exit 2, nothing written") {
  Sandbox box;
  const std::string s = box.write("c.yaml", kCampaign).string();
  const std::string good = box.write("g.yaml", "name: g\nseed: 1\nduration_s: 10\n").string();
  for (const char* keep : {"99", "0,2", "1,2,3"}) {
    INFO(keep);
    const Result r =
        box.gpsatt("mc " + s + " --runs 2 --keep " + keep + " --out " + box.path("k").string());
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Contains("--keep '" + std::string(keep) + "': error: run") &&
                          Contains("is not a run of the campaign (runs 0 to 1)"));
    CHECK_FALSE(fs::exists(box.path("k")));
  }
  // --out '': every command with --out refuses it, writing nothing (here: the current folder).
  const auto before = contents(box.path(""));
  for (const std::string& args :
       {"run " + good, "mc " + s + " --runs 2 -q", "sweep " + s + " --runs 1 --grid seed=1,2",
        "merge " + box.path("a").string(), "tune " + good, "lut build " + good, "lut study " + good,
        std::string("paper --runs 1")}) {
    INFO(args);
    const Result r = box.gpsatt_inside(args + " --out ''");
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Contains("--out") && Contains("an empty folder name"));
    CHECK_FALSE(fs::exists(box.path("results")));
  }
  auto after = contents(box.path(""));
  after.erase("stdout");
  after.erase("stderr");
  auto expected = before;
  expected.erase("stdout");
  expected.erase("stderr");
  CHECK(after == expected);
  // A range's count beyond the sweep section's cap, by --grid as by the section.
  const Result grid = box.gpsatt("sweep " + s +
                                 " --runs 1 --grid estimators.0.measurement_noise_std_deg=0.1:0.2:"
                                 "10001 --out " +
                                 box.path("sw").string());
  CHECK(grid.exit_code == 2);
  CHECK_THAT(grid.err, Contains("COUNT from 1 to 10000"));
  CHECK_FALSE(fs::exists(box.path("sw")));
  const std::string section = std::string(kCampaign) +
                              "sweep:\n  - keys: estimators.0.measurement_noise_std_deg\n"
                              "    values: {from: 0.1, to: 0.2, count: 10001}\n";
  const Result in_section = box.gpsatt("sweep " + box.write("s.yaml", section).string() +
                                       " --runs 1 --out " + box.path("sw").string());
  CHECK(in_section.exit_code == 2);
  CHECK_THAT(in_section.err, Contains("s.yaml:14:") && Contains("count"));
  CHECK_FALSE(fs::exists(box.path("sw")));
}
