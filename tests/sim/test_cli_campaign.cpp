// gpsatt mc, merge and sweep as a user runs them: the same campaign gives the same bytes
// whatever the threads, shards, ranks or interruptions; a run replays from its scenario alone.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_sandbox.hpp"

using Catch::Matchers::Contains;
using gpsatt::test::Sandbox;
using gpsatt::test::slurp;
namespace fs = std::filesystem;

namespace {

// Ten minutes of the paper's kinematic comparison with three dispersed keys: fast (the exact
// integrator) but with every part of a real campaign.
const char* const kCampaign =
    "name: mc_small\nseed: 7\nduration_s: 600\nintegrator: {method: exact}\n"
    "spacecraft: {inertia_kgm2: !normal {mean: 200, std: 10}}\n"
    "raw_attitude: {source: statistical, a_mp: 0.98, b_mp_deg: 0.0345,\n"
    "               white_noise_std_deg: !uniform {min: 0.05, max: 0.15}}\n"
    "estimators:\n"
    "  - {name: simple_kf, type: simple_kinematic, process_noise_std_deg: 0.01501,\n"
    "     measurement_noise_std_deg: 0.20}\n"
    "  - {name: multipath_kf, type: multipath_kinematic, process_noise_std_deg: 0.01501,\n"
    "     measurement_noise_std_deg: 0.10, a_mp: 0.98, b_mp_deg: !choice [0.03, 0.0345, 0.04]}\n";

void check_same(const fs::path& a, const fs::path& b) {
  for (const char* f : {"runs.csv", "summary.json", "failures.csv"}) {
    INFO(a.string() << " against " << b.string() << ": " << f);
    REQUIRE(fs::exists(a / f));
    REQUIRE(fs::exists(b / f));
    CHECK(slurp(a / f) == slurp(b / f));
  }
}

}  // namespace

TEST_CASE("mc: 1 and 2 threads, 2 merged shards and a resumed campaign give the same bytes") {
  Sandbox box;
  const auto scenario = box.write("c.yaml", kCampaign);
  const std::string s = scenario.string();
  REQUIRE(box.gpsatt("mc " + s + " --runs 12 --threads 1 -q --out " + box.path("t1").string())
              .exit_code == 0);
  REQUIRE(box.gpsatt("mc " + s + " --runs 12 --threads 2 -q --out " + box.path("t2").string())
              .exit_code == 0);
  check_same(box.path("t1"), box.path("t2"));

  for (const char* shard : {"0/2", "1/2"}) {
    const auto r = box.gpsatt("mc " + s + " --runs 12 --shard " + shard + " -q --out " +
                              box.path(std::string("s") + shard[0]).string());
    REQUIRE(r.exit_code == 0);
    CHECK_THAT(r.out, Contains("gpsatt merge"));
  }
  const auto merged = box.gpsatt("merge " + box.path("s0").string() + " " +
                                 box.path("s1").string() + " --out " + box.path("m").string());
  REQUIRE(merged.exit_code == 0);
  check_same(box.path("t1"), box.path("m"));
  // A shard alone, or a shard twice, is refused.
  CHECK(box.gpsatt("merge " + box.path("s0").string() + " --out " + box.path("m1").string())
            .exit_code == 2);
  CHECK_THAT(box.gpsatt("merge " + box.path("s0").string() + " " + box.path("s0").string() +
                        " --out " + box.path("m2").string())
                 .err,
             Contains("in two shards"));

  // Interrupted after 5 runs (a batch slot's limit), the last journal line then cut by a
  // crash; resumed twice.
  const auto stopped =
      box.gpsatt("mc " + s + " --runs 12 --max-runs 5 -q --out " + box.path("r").string());
  CHECK(stopped.exit_code == 0);
  CHECK_THAT(stopped.err, Contains("5 of 12") && Contains("--resume"));
  CHECK_FALSE(fs::exists(box.path("r") / "runs.csv"));
  {
    std::ofstream journal(box.path("r") / "runs.jsonl", std::ios::app);
    journal << "{\"run\": 9, \"status\": \"o";  // no newline: a cut line
  }
  REQUIRE(box.gpsatt("mc --resume " + box.path("r").string() + " --max-runs 4 -q").exit_code == 0);
  REQUIRE(box.gpsatt("mc --resume " + box.path("r").string() + " -q").exit_code == 0);
  check_same(box.path("t1"), box.path("r"));
  // A finished campaign's folder is not reused.
  CHECK(box.gpsatt("mc " + s + " --runs 12 -q --out " + box.path("t1").string()).exit_code == 2);
}

TEST_CASE("mc: Ctrl-C keeps every finished run, exits 130, and --resume completes it") {
  Sandbox box;
  // Runs of 24 h with CVODE (0.3 s each): SIGINT once the first run is in the journal, while
  // the other 19 are still to come (about 3 s of work on 2 threads). The wait for the journal
  // is bounded (60 s), and `kill` succeeding says the campaign was still running. A script's
  // background job starts with SIGINT ignored, which gpsatt keeps: `env --default-signal`
  // gives it back, as a terminal's Ctrl-C finds it.
  std::string day = kCampaign;
  day.replace(day.find("duration_s: 600\nintegrator: {method: exact}\n"), 44,
              "duration_s: 86400\n");
  const auto scenario = box.write("day.yaml", day);
  const fs::path dir = box.path("i");
  const std::string script =
      "( env --default-signal=INT " + std::string(GPSATT_EXE) + " mc " + scenario.string() +
      " --runs 20 --threads 2 -q --out " + dir.string() + " 2>" + box.path("err").string() +
      " & pid=$!; " + "for i in $(seq 3000); do [ -s " + (dir / "runs.jsonl").string() +
      " ] && break; sleep 0.02; done; kill -INT $pid; echo $? > " + box.path("killed").string() +
      "; wait $pid; echo $? > " + box.path("rc").string() + " )";
  REQUIRE(std::system(("bash -c '" + script + "'").c_str()) == 0);
  REQUIRE(slurp(box.path("killed")) == "0\n");  // signalled while running
  CHECK(slurp(box.path("rc")) == "130\n");
  CHECK_THAT(slurp(box.path("err")), Contains("--resume"));
  CHECK_FALSE(fs::exists(dir / "runs.csv"));
  const std::string journal = slurp(dir / "runs.jsonl");
  const auto finished = std::count(journal.begin(), journal.end(), '\n');
  CHECK(finished >= 1);
  CHECK(finished < 20);
  REQUIRE(box.gpsatt("mc --resume " + dir.string() + " -q").exit_code == 0);
  REQUIRE(box.gpsatt("mc " + scenario.string() + " --runs 20 -q --out " + box.path("u").string())
              .exit_code == 0);
  check_same(dir, box.path("u"));
}

TEST_CASE("mc: the summary's statistics, the drawn values and a replayed run") {
  Sandbox box;
  const auto scenario = box.write("c.yaml", kCampaign);
  const fs::path dir = box.path("c");
  REQUIRE(box.gpsatt("mc " + scenario.string() + " --runs 6 -q --keep 2 --out " + dir.string())
              .exit_code == 0);
  const auto summary = nlohmann::json::parse(slurp(dir / "summary.json"));
  CHECK(summary["runs"] == 6);
  CHECK(summary["failed"] == 0);
  CHECK(summary["dispersions"].size() == 3);
  const auto& m = summary["metrics"]["multipath_kf.sigma_deg"];
  CHECK(m["n"] == 6);
  CHECK(m["min"].get<double>() <= m["p5"].get<double>());
  CHECK(m["p95"].get<double>() <= m["max"].get<double>());
  CHECK(m["ci95_mean"][0].get<double>() < m["mean"].get<double>());
  CHECK(summary["ratio_multipath_over_simple"]["kinematic"]["n"] == 6);
  // runs.csv: a header and 6 rows, the drawn values as columns.
  const std::string csv = slurp(dir / "runs.csv");
  CHECK_THAT(csv, Contains("run,seed,status,spacecraft.inertia_kgm2,"
                           "raw_attitude.white_noise_std_deg,estimators[1].b_mp_deg,"));
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 7);
  // Run 2 kept its files; run 4 is replayed; each one's scenario.yaml alone reproduces it,
  // and gives the metrics of its row.
  CHECK(fs::exists(dir / "runs" / "2" / "timeseries.csv"));
  CHECK_FALSE(fs::exists(dir / "runs" / "3"));
  REQUIRE(box.gpsatt("mc " + dir.string() + " --replay 4").exit_code == 0);
  const fs::path run4 = dir / "runs" / "4";
  REQUIRE(box.gpsatt("run " + (run4 / "scenario.yaml").string() + " -q --out " +
                     box.path("again").string())
              .exit_code == 0);
  CHECK(slurp(box.path("again") / "summary.json") == slurp(run4 / "summary.json"));
  const auto replayed = nlohmann::json::parse(slurp(run4 / "summary.json"));
  std::istringstream rows(csv);
  std::string header, row;
  std::getline(rows, header);
  for (int i = 0; i <= 4; ++i) std::getline(rows, row);
  CHECK(row.rfind("4,7,ok,", 0) == 0);
  const double sigma = replayed["metrics"]["multipath_kf"]["sigma_deg"].get<double>();
  // The row's multipath_kf.sigma_deg, in the round-trip form of the journal.
  std::vector<std::string> names, cells;
  for (std::istringstream h(header); std::getline(h, header, ',');) names.push_back(header);
  for (std::istringstream r(row); std::getline(r, row, ',');) cells.push_back(row);
  const auto at = std::find(names.begin(), names.end(), "multipath_kf.sigma_deg") - names.begin();
  CHECK(std::stod(cells[static_cast<std::size_t>(at)]) == sigma);
}

TEST_CASE("mc: a failing run is in the failures table and the others finish") {
  Sandbox box;
  const auto scenario = box.write("c.yaml", kCampaign);
  // A white noise that goes negative for some draws (a third of them): those runs fail
  // validation with the key; the draws are seeded, so which ones is fixed.
  const fs::path dir = box.path("f");
  const auto r = box.gpsatt(
      "mc " + scenario.string() +
      " --runs 10 -q --set 'raw_attitude.white_noise_std_deg=!normal {mean: 0.05, std: 0.1}' "
      "--out " +
      dir.string());
  REQUIRE(r.exit_code == 0);
  const auto summary = nlohmann::json::parse(slurp(dir / "summary.json"));
  const int failed = summary["failed"].get<int>();
  CHECK(failed > 0);
  CHECK(failed < 10);
  CHECK_THAT(slurp(dir / "failures.csv"),
             Contains("run,seed,error") && Contains("raw_attitude.white_noise_std_deg: must be"));
  CHECK(summary["metrics"]["simple_kf.sigma_deg"]["n"] == 10 - failed);
}

TEST_CASE("mc: a run whose estimates diverge to NaN is a failed run, not a silent NaN") {
  Sandbox box;
  const auto scenario = box.write("c.yaml", kCampaign);
  const fs::path dir = box.path("n");
  REQUIRE(box.gpsatt("mc " + scenario.string() +
                     " --runs 6 -q --set 'estimators.0.process_noise_std_deg=!choice [0.015, "
                     "1e200]' --out " +
                     dir.string())
              .exit_code == 0);
  const auto summary = nlohmann::json::parse(slurp(dir / "summary.json"));
  CHECK(summary["failed"].get<int>() > 0);
  CHECK_THAT(slurp(dir / "failures.csv"), Contains("at t = 1 s: estimator 'simple_kf' diverged"));
  for (const auto& [name, m] : summary["metrics"].items()) {
    INFO(name);
    CHECK(std::isfinite(m["mean"].get<double>()));
  }
  // A --keep index out of range is bad input, before any run.
  CHECK(box.gpsatt("mc " + scenario.string() + " --runs 2 --keep 99999999999999999999 --out " +
                   box.path("k").string())
            .exit_code == 2);
  CHECK_FALSE(fs::exists(box.path("k")));
}

TEST_CASE("sweep: a grid of campaigns, its table and figures") {
  Sandbox box;
  const auto scenario = box.write("c.yaml", kCampaign);
  const fs::path dir = box.path("sw");
  const auto r = box.gpsatt("sweep " + scenario.string() +
                            " --runs 3 -q --grid 'estimators.0.process_noise_std_deg+"
                            "estimators.1.process_noise_std_deg=0.005:0.02:2' --out " +
                            dir.string());
  REQUIRE(r.exit_code == 0);
  const std::string csv = slurp(dir / "sweep.csv");
  CHECK_THAT(csv, Contains("point,estimators.0.process_noise_std_deg,") && Contains("\n0,0.005,") &&
                      Contains("\n1,0.02,") && Contains("ratio_kinematic"));
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 3);
  const std::string png = slurp(dir / "sweep_ratio_kinematic.png");
  REQUIRE(png.size() > 8);
  CHECK(png.substr(1, 3) == "PNG");
  // A point is the campaign of its keys: the same bytes as `gpsatt mc` with them set.
  REQUIRE(box.gpsatt("mc " + scenario.string() +
                     " --runs 3 -q --set estimators.0.process_noise_std_deg=0.02 --set "
                     "estimators.1.process_noise_std_deg=0.02 --out " +
                     box.path("p1").string())
              .exit_code == 0);
  check_same(dir / "points" / "001", box.path("p1"));
  // The same folder with other runs per point is refused, not mixed with the old points.
  const auto again = box.gpsatt("sweep " + scenario.string() +
                                " --runs 4 -q --grid 'estimators.0.process_noise_std_deg+"
                                "estimators.1.process_noise_std_deg=0.005:0.02:2' --out " +
                                dir.string());
  CHECK(again.exit_code == 2);
  CHECK_THAT(again.err, Contains("holds another campaign"));
  // Without a seed in the scenario, one master seed is drawn for every point.
  std::string unseeded = kCampaign;
  unseeded.replace(unseeded.find("seed: 7\n"), 8, "");
  const auto free_seed = box.write("u.yaml", unseeded);
  REQUIRE(box.gpsatt("sweep " + free_seed.string() +
                     " --runs 2 -q --grid estimators.0.measurement_noise_std_deg=0.1,0.3 --out " +
                     box.path("u").string())
              .exit_code == 0);
  const auto seed0 = nlohmann::json::parse(slurp(box.path("u") / "points/000/campaign.json"));
  const auto seed1 = nlohmann::json::parse(slurp(box.path("u") / "points/001/campaign.json"));
  CHECK(seed0["seed"] == seed1["seed"]);
  // Bad grids: exit 2, nothing run.
  CHECK_THAT(box.gpsatt("sweep " + scenario.string() +
                        " --runs 2 --grid 'spacecraft.inertia=1,2' "
                        "--out " +
                        box.path("bad").string())
                 .err,
             Contains("unknown key 'inertia'"));
  CHECK_FALSE(fs::exists(box.path("bad") / "points"));
}

TEST_CASE("validate: a campaign's scenario at its nominal values, the distributions listed") {
  Sandbox box;
  const auto scenario = box.write("c.yaml", kCampaign);
  const auto r = box.gpsatt("validate " + scenario.string());
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("inertia_kgm2: 200") &&
                        Contains("# dispersed (shown at its nominal value): "
                                 "spacecraft.inertia_kgm2: normal(mean 200, std 10)") &&
                        Contains("estimators[1].b_mp_deg: choice(0.03 p"));
  // and a single run of it is refused, naming the key (exit 2, nothing written)
  const auto run = box.gpsatt("run " + scenario.string() + " --out " + box.path("o").string());
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.err, Contains("c.yaml:5:28:") && Contains("gpsatt mc"));
  CHECK_FALSE(fs::exists(box.path("o")));
}

TEST_CASE("mc: a disk that fills loses no finished run, and --resume completes the same bytes") {
  Sandbox box;
  const auto scenario = box.write("c.yaml", kCampaign);
  const std::string s = scenario.string();
  REQUIRE(box.gpsatt("mc " + s + " --runs 12 -q --out " + box.path("whole").string()).exit_code ==
          0);
  REQUIRE(box.gpsatt("mc " + s + " --runs 6 -q --out " + box.path("whole6").string()).exit_code ==
          0);
  // A journal line is about 1.3 KiB, runs.csv 0.6 KiB a run, summary.json about 9.6 KiB.

  // 1. The journal fills (8 KiB: after 6 of 12 runs): exit 1, the runs journalled whole are kept,
  //    no final file exists, and --resume (room made) gives the uninterrupted campaign's bytes.
  const fs::path j = box.path("journal_full");
  const auto journal_full =
      box.gpsatt_on_small_disk(8, "mc " + s + " --runs 12 -q --out " + j.string());
  CHECK(journal_full.exit_code == 1);
  CHECK_THAT(journal_full.err, Contains("cannot write") && Contains("runs.jsonl") &&
                                   Contains("disk full?") && Contains("--resume"));
  for (const char* f : {"runs.csv", "summary.json", "failures.csv"}) CHECK_FALSE(fs::exists(j / f));
  std::ifstream journal(j / "runs.jsonl");
  int whole = 0;
  for (std::string line; std::getline(journal, line);) whole += journal.eof() ? 0 : 1;
  CHECK(whole >= 1);
  CHECK(whole < 12);
  REQUIRE(box.gpsatt("mc --resume " + j.string() + " -q").exit_code == 0);
  check_same(box.path("whole"), j);

  // 2. The journal fits (6 runs, 7.5 KiB) but summary.json does not (9 KiB): exit 1, no
  //    summary.json and no temporary left, the files before it whole; --resume writes it.
  const fs::path f = box.path("summary_full");
  const auto summary_full =
      box.gpsatt_on_small_disk(9, "mc " + s + " --runs 6 -q --out " + f.string());
  CHECK(summary_full.exit_code == 1);
  CHECK_THAT(summary_full.err, Contains("summary.json") && Contains("disk full?"));
  CHECK_FALSE(fs::exists(f / "summary.json"));
  for (const auto& entry : fs::directory_iterator(f)) {
    INFO(entry.path().string());
    CHECK(entry.path().filename().string().find(".partial") == std::string::npos);
  }
  CHECK(slurp(f / "runs.csv") == slurp(box.path("whole6") / "runs.csv"));
  REQUIRE(box.gpsatt("mc --resume " + f.string() + " -q").exit_code == 0);
  check_same(box.path("whole6"), f);
}
