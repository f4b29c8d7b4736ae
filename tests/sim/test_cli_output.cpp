// Output folders as a user meets them: a command stopped by a signal leaves nothing half
// written, a later command removes what a killed one left, a folder holding another kind of
// result is refused, and a rerun replaces its own kind whole.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <csignal>
#include <fstream>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "cli_sandbox.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using gpsatt::test::Sandbox;
using gpsatt::test::slurp;

namespace {

// Long enough never to finish within a test: each is stopped once it writes.
const char* const kLong = "name: long\nseed: 2\nduration_s: 5000000\n";
const char* const kShort = "name: short\nseed: 2\nduration_s: 100\n";

// The temporaries under a folder (.NAME.PID.partial), by path.
std::vector<fs::path> temporaries(const fs::path& folder) {
  std::vector<fs::path> found;
  std::error_code ec;  // the command may be removing what is listed
  for (fs::recursive_directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec))
    if (it->path().filename().string().ends_with(".partial")) found.push_back(it->path());
  return found;
}

// Every file under a folder with its bytes: the folder "unchanged" is this map unchanged.
std::map<std::string, std::string> contents(const fs::path& folder) {
  std::map<std::string, std::string> all;
  for (const auto& e : fs::recursive_directory_iterator(folder))
    all[fs::relative(e.path(), folder).string()] = e.is_regular_file() ? slurp(e.path()) : "/";
  return all;
}

struct Stopped {
  bool wrote = false;  // a temporary appeared under `watch` before the signal
  int exit_code = -1;  // -1: ended by the signal itself
  std::string err;
};

// Starts gpsatt with `args`, waits (60 s at most) until a temporary appears under `watch`,
// sends `signal`, and waits for the process.
// With `ignored`, the child starts with that signal ignored, as under nohup.
Stopped stop_when_writing(const Sandbox& box, const std::vector<std::string>& args,
                          const fs::path& watch, int signal, int ignored = 0) {
  const std::string err = box.path("stderr").string();
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    if (ignored != 0) ::signal(ignored, SIG_IGN);  // kept across exec
    const int fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, STDERR_FILENO);
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, STDOUT_FILENO);
    std::vector<char*> argv = {const_cast<char*>(GPSATT_EXE)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(GPSATT_EXE, argv.data());
    ::_exit(127);
  }
  Stopped s;
  int status = 0;
  for (int i = 0; i < 6000 && !s.wrote; ++i) {
    if (::waitpid(pid, &status, WNOHANG) == pid) break;  // ended by itself: not what is tested
    s.wrote = !temporaries(watch).empty();
    if (!s.wrote) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ::kill(pid, signal);
  ::waitpid(pid, &status, 0);
  s.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  s.err = slurp(err);
  return s;
}

}  // namespace

TEST_CASE("run: SIGINT, SIGTERM or SIGHUP stop it: exit 130, no temporary, its new folder gone") {
  Sandbox box;
  const std::string scenario = box.write("long.yaml", kLong).string();
  for (const auto& [signal, name] :
       {std::pair{SIGINT, "SIGINT"}, std::pair{SIGTERM, "SIGTERM"}, std::pair{SIGHUP, "SIGHUP"}}) {
    INFO(name);
    const fs::path out = box.path(std::string("new_") + name) / "nested";
    const Stopped s =
        stop_when_writing(box, {"run", scenario, "--out", out.string()}, out.parent_path(), signal);
    REQUIRE(s.wrote);
    CHECK(s.exit_code == 130);
    CHECK_THAT(s.err, Contains(std::string("interrupted by ") + name));
    CHECK_FALSE(fs::exists(out.parent_path()));  // the folders it made, and the temporaries
  }
}

TEST_CASE("run stopped by a signal in a folder that existed: the folder and its run kept") {
  Sandbox box;
  const fs::path out = box.path("o");
  REQUIRE(box.gpsatt("run " + box.write("s.yaml", kShort).string() + " -q --out " + out.string())
              .exit_code == 0);
  const auto before = contents(out);
  const Stopped s = stop_when_writing(
      box, {"run", box.write("long.yaml", kLong).string(), "--out", out.string()}, out, SIGTERM);
  REQUIRE(s.wrote);
  CHECK(s.exit_code == 130);
  CHECK(temporaries(out).empty());
  CHECK(contents(out) == before);  // the earlier run, whole
}

TEST_CASE("a later run removes the temporaries of a killed one, not those of a live process") {
  Sandbox box;
  const fs::path out = box.path("k");
  const Stopped s = stop_when_writing(
      box, {"run", box.write("long.yaml", kLong).string(), "--out", out.string()}, out, SIGKILL);
  REQUIRE(s.wrote);
  CHECK(s.exit_code == -1);
  REQUIRE(temporaries(out).size() == 1);  // what SIGKILL leaves: .timeseries.csv.PID.partial
  // One of a process still running (this test's) is another writer's: kept.
  const fs::path live = out / (".summary.json." + std::to_string(::getpid()) + ".partial");
  std::ofstream(live) << "{";
  REQUIRE(box.gpsatt("run " + box.write("s.yaml", kShort).string() + " -q --out " + out.string())
              .exit_code == 0);
  CHECK(temporaries(out) == std::vector<fs::path>{live});
  CHECK(fs::exists(out / "summary.json"));
  CHECK(fs::exists(out / "timeseries.csv"));
}

TEST_CASE(
    "mc: a signal stops the runs at their epoch, a kept run's files removed, SIGKILL then "
    "--resume leaves no temporary") {
  Sandbox box;
  const std::string scenario = box.write("long.yaml", kLong).string();
  SECTION("SIGINT: exit 130, the run stopped neither journalled nor in runs/") {
    const fs::path dir = box.path("c");
    const Stopped s = stop_when_writing(box,
                                        {"mc", scenario, "--runs", "3", "--threads", "1", "--keep",
                                         "all", "-q", "--out", dir.string()},
                                        dir / "runs", SIGINT);
    REQUIRE(s.wrote);
    CHECK(s.exit_code == 130);
    CHECK_THAT(s.err, Contains("--resume"));
    CHECK(temporaries(dir).empty());
    CHECK_FALSE(fs::exists(dir / "runs"));
    CHECK(slurp(dir / "runs.jsonl").empty());
  }
  SECTION("SIGKILL, then --resume") {
    const fs::path dir = box.path("k");
    const Stopped s = stop_when_writing(box,
                                        {"mc", scenario, "--runs", "3", "--threads", "2", "--keep",
                                         "all", "-q", "--out", dir.string()},
                                        dir / "runs", SIGKILL);
    REQUIRE(s.wrote);
    REQUIRE_FALSE(temporaries(dir / "runs").empty());
    CHECK(box.gpsatt("mc --resume " + dir.string() + " --max-runs 0 -q").exit_code == 0);
    CHECK(temporaries(dir).empty());
  }
}

TEST_CASE("a folder holding another kind of result is refused, exit 2, naming it, unchanged") {
  Sandbox box;
  const std::string s = box.write("s.yaml", kShort).string();
  const std::string lut = std::string(GPSATT_SOURCE_DIR) + "/scenarios/lut_ground.yaml";
  const fs::path run = box.path("run"), campaign = box.path("campaign"), paper = box.path("paper");
  REQUIRE(box.gpsatt("run " + s + " -q --out " + run.string()).exit_code == 0);
  REQUIRE(box.gpsatt("mc " + s + " --runs 2 -q --out " + campaign.string()).exit_code == 0);
  fs::create_directory(paper);
  std::ofstream(paper / ".gpsatt-paper") << "gpsatt paper\n";
  const auto run_files = contents(run), campaign_files = contents(campaign);
  struct Case {
    std::string args;
    const char* holds;
  };
  const std::vector<Case> cases = {
      {"mc " + s + " --runs 2 -q --out " + run.string(), "holds a run's results"},
      {"run " + s + " --out " + campaign.string(), "holds a campaign"},
      {"sweep " + s + " --runs 1 --grid seed=1,2 -q --out " + campaign.string(),
       "holds a campaign"},
      {"lut study " + lut + " --out " + run.string(), "holds a run's results"},
      {"lut build " + lut + " --out " + campaign.string(), "holds a campaign"},
      {"tune " + s + " --out " + run.string(), "holds a run's results"},
      {"merge " + campaign.string() + " --out " + run.string(), "holds a run's results"},
      {"identify " + campaign.string(), "holds a campaign"},
      {"run " + s + " --out " + paper.string(), "holds a reproduction of the paper"},
      {"paper --out " + run.string(), "holds a run's results"},
  };
  for (const Case& c : cases) {
    INFO(c.args);
    const auto r = box.gpsatt(c.args);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Contains(c.holds));
  }
  CHECK(contents(run) == run_files);
  CHECK(contents(campaign) == campaign_files);
  CHECK(contents(paper).size() == 1);
}

TEST_CASE("a rerun replaces its own kind whole: no figures or identification of the earlier run") {
  Sandbox box;
  const fs::path out = box.path("r");
  const std::string rerun = "run " +
                            box.write("rep.yaml",
                                      "name: rep\nseed: 3\nduration_s: 300\n"
                                      "estimators: [{name: kf, type: simple_kinematic}]\n")
                                .string() +
                            " -q --out " + out.string();
  REQUIRE(box.gpsatt(rerun).exit_code == 0);
  SECTION("run: identified.yaml, psd.csv and figures/ derived from the earlier data go") {
    fs::create_directory(out / "figures");
    for (const fs::path& f : {out / "identified.yaml", out / "psd.csv", out / "figures" / "x.png"})
      std::ofstream(f) << "earlier\n";
    REQUIRE(box.gpsatt(rerun).exit_code == 0);
    CHECK_FALSE(fs::exists(out / "identified.yaml"));
    CHECK_FALSE(fs::exists(out / "psd.csv"));
    CHECK_FALSE(fs::exists(out / "figures"));
    CHECK(fs::exists(out / "summary.json"));
  }
  SECTION("report: figures/ replaced, none of the earlier figures beside the new ones") {
    REQUIRE(box.gpsatt("report " + out.string()).exit_code == 0);
    std::ofstream(out / "figures" / "earlier.png") << "earlier\n";
    REQUIRE(box.gpsatt("report " + out.string()).exit_code == 0);
    CHECK_FALSE(fs::exists(out / "figures" / "earlier.png"));
    CHECK(fs::exists(out / "figures" / "fig15_estimation_errors.png"));
    CHECK(temporaries(out).empty());
  }
  SECTION("lut build: the tables of another cell size go") {
    const std::string lut = std::string(GPSATT_SOURCE_DIR) + "/scenarios/lut_ground.yaml";
    const fs::path t = box.path("t");
    const std::string build = "lut build " + lut + " --set lut.survey_days=1 --out " + t.string();
    REQUIRE(box.gpsatt(build + " --cells 2").exit_code == 0);
    REQUIRE(fs::exists(t / "lut_2deg.csv"));
    REQUIRE(box.gpsatt(build + " --cells 4").exit_code == 0);
    CHECK_FALSE(fs::exists(t / "lut_2deg.csv"));
    CHECK(fs::exists(t / "lut_4deg.csv"));
    CHECK(fs::exists(t / "build.json"));
  }
}

TEST_CASE("a sweep run again with a smaller or another grid does not mix with the earlier one") {
  Sandbox box;
  const fs::path scenario = box.write("sw.yaml", "name: sw\nseed: 1\nduration_s: 10\n");
  const std::string sweep = "sweep " + scenario.string() + " --runs 2 -q --out " +
                            box.path("sw").string() + " --grid spacecraft.inertia_kgm2=";
  REQUIRE(box.gpsatt(sweep + "100,200,300").exit_code == 0);
  const std::string csv = slurp(box.path("sw") / "sweep.csv");
  // Fewer points: the third is another sweep's, refused, the folder as it was.
  const auto fewer = box.gpsatt(sweep + "100,200");
  CHECK(fewer.exit_code == 2);
  CHECK_THAT(fewer.err, Contains("points/002 is not a point of this sweep's grid (2 points)"));
  CHECK(slurp(box.path("sw") / "sweep.csv") == csv);
  // Other values: the first point is another campaign, refused.
  const auto other = box.gpsatt(sweep + "150,250,350");
  CHECK(other.exit_code == 2);
  CHECK_THAT(other.err, Contains("holds another campaign than this sweep's point"));
  // The same grid again: its points are complete, the same table.
  REQUIRE(box.gpsatt(sweep + "100,200,300").exit_code == 0);
  CHECK(slurp(box.path("sw") / "sweep.csv") == csv);
}

TEST_CASE("a signal the command was started ignoring stays ignored (nohup)") {
  Sandbox box;
  const fs::path scenario = box.write("mid.yaml", "name: mid\nseed: 2\nduration_s: 400000\n");
  const fs::path out = box.path("mid");
  const Stopped s =
      stop_when_writing(box, {"run", scenario.string(), "--quiet", "--out", out.string()},
                        box.path(""), SIGHUP, SIGHUP);
  REQUIRE(s.wrote);
  CHECK(s.exit_code == 0);  // it ran to its end
  CHECK(fs::exists(out / "summary.json"));
  CHECK(temporaries(out).empty());
}
